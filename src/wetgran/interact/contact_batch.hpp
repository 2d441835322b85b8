#pragma once
// A batch of contacts in structure-of-arrays form, and the contact law applied to all of them in
// two loops that the compiler vectorises (the law is branch-free, hertz_mindlin.hpp). The pair loop
// (pair_forces.hpp) gathers the touching pairs of a stretch of the pair list into a batch, runs
// the law on it, and scatters the forces back: gathers and scatters are indexed and stay scalar,
// the arithmetic of the law, which is most of the work, runs several contacts per instruction.
#include <cstddef>
#include <cstdint>

#include "wetgran/interact/batch_virial.hpp"
#include "wetgran/interact/hertz_mindlin.hpp"

namespace wetgran {

struct ContactBatch {
  static constexpr std::size_t capacity = 64;  // ~20 KB: the batch stays in L1
  std::size_t size = 0;
  // Gathered by the pair loop.
  std::uint32_t pair[capacity], i[capacity], j[capacity];
  double dx[capacity], dy[capacity], dz[capacity];  ///< r_i - r_j (nearest image), a
  double dist[capacity];                             ///< |d|, a
  double dvx[capacity], dvy[capacity], dvz[capacity];  ///< v_i - v_j, image and dilation corrected
  double wx[capacity], wy[capacity], wz[capacity];     ///< w_i + w_j
  double ftx[capacity], fty[capacity], ftz[capacity];  ///< stored F_T, updated in place
  double previous[capacity];                           ///< delta at the last step, updated in place
  double capillary[capacity];                          ///< F_cap of a bridged contact, else 0
  // Between the two loops of evaluate_contacts: the unit normal and mu F_N^e.
  double nx[capacity], ny[capacity], nz[capacity], limit[capacity];
  // Results (force and torque on i; j gets -f and the same torque).
  double fx[capacity], fy[capacity], fz[capacity];
  double tx[capacity], ty[capacity], tz[capacity];
  double normal_elastic[capacity], normal_viscous[capacity];
};

/// The contact law on every contact of the batch: forces, torques, new history, and the virial
/// added to `virial`. The contact point is at d/2 from each centre (hertz_mindlin.hpp).
/// Two loops, the law's steps 1-3 (HertzMindlin::trial) then Coulomb's cap and the forces: the
/// law is a long chain of divisions and roots, and a loop body as long as the whole law
/// leaves the core's reordering window less than one iteration to overlap; two shorter bodies
/// let it run several contacts' chains at once.
/// GCC vectorises the loops by itself given -fno-math-errno and -fno-trapping-math (CMakeLists);
/// an `omp simd` pragma would privatise the Vec3 temporaries into per-lane arrays and defeat it.
/// flatten: the law must be inlined into the loops for them to vectorise, whatever the caller.
[[gnu::flatten]] inline void evaluate_contacts(const HertzMindlin& contact, double dt, ContactBatch& b,
                              BatchVirial& virial) {
  const std::size_t size = b.size;
  for (std::size_t c = 0; c < size; ++c) {
    const double dist = b.dist[c];
    const Vec3 n = Vec3{b.dx[c], b.dy[c], b.dz[c]} * (1.0 / dist);
    const Vec3 spin_sum{b.wx[c], b.wy[c], b.wz[c]};
    const Vec3 v_rel = Vec3{b.dvx[c], b.dvy[c], b.dvz[c]} - (0.5 * dist) * cross(spin_sum, n);
    const double delta = contact.diameter - dist;
    const TrialContact t = contact.trial(delta, n, v_rel, 0.5 * dot(spin_sum, n), dt,
                                         ContactHistory{Vec3{b.ftx[c], b.fty[c], b.ftz[c]}, b.previous[c]});
    b.nx[c] = n.x;
    b.ny[c] = n.y;
    b.nz[c] = n.z;
    b.ftx[c] = t.tangential.x;
    b.fty[c] = t.tangential.y;
    b.ftz[c] = t.tangential.z;
    b.limit[c] = t.limit;
    b.normal_elastic[c] = t.normal_elastic;
    b.normal_viscous[c] = t.normal_viscous;
    b.previous[c] = delta;
  }
  double v00 = 0, v01 = 0, v02 = 0, v10 = 0, v11 = 0, v12 = 0, v20 = 0, v21 = 0, v22 = 0;
  for (std::size_t c = 0; c < size; ++c) {
    const Vec3 n{b.nx[c], b.ny[c], b.nz[c]};
    const ContactForces cf = HertzMindlin::coulomb(
        TrialContact{Vec3{b.ftx[c], b.fty[c], b.ftz[c]}, b.normal_elastic[c], b.normal_viscous[c], b.limit[c]});
    b.ftx[c] = cf.tangential.x;
    b.fty[c] = cf.tangential.y;
    b.ftz[c] = cf.tangential.z;
    const Vec3 f = (cf.normal_elastic + cf.normal_viscous + b.capillary[c]) * n + cf.tangential;
    const Vec3 t = (-0.5 * b.dist[c]) * cross(n, cf.tangential);
    b.fx[c] = f.x;
    b.fy[c] = f.y;
    b.fz[c] = f.z;
    b.tx[c] = t.x;
    b.ty[c] = t.y;
    b.tz[c] = t.z;
    const Vec3 d{b.dx[c], b.dy[c], b.dz[c]};
    v00 += f.x * d.x; v01 += f.x * d.y; v02 += f.x * d.z;
    v10 += f.y * d.x; v11 += f.y * d.y; v12 += f.y * d.z;
    v20 += f.z * d.x; v21 += f.z * d.y; v22 += f.z * d.z;
  }
  virial.v00 += v00; virial.v01 += v01; virial.v02 += v02;
  virial.v10 += v10; virial.v11 += v11; virial.v12 += v12;
  virial.v20 += v20; virial.v21 += v21; virial.v22 += v22;
}

}  // namespace wetgran
