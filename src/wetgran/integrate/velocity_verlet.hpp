#pragma once
// Velocity-Verlet for translations and rotations of the grains (MODEL.md 3.3): kick by half a
// step, drift a whole step, forces, kick by half a step.
#include "wetgran/cell/lees_edwards_cell.hpp"
#include "wetgran/state/grain_blocks.hpp"
#include "wetgran/state/particles.hpp"

namespace wetgran {

/// Half kick of grains [a0, a1): a thread's block inside a parallel region, or all of them.
inline void kick_block(Particles& grains, double half_dt, std::size_t a0, std::size_t a1) {
  const double cv = half_dt / Particles::mass;
  const double cw = half_dt / Particles::moment_of_inertia;
  Vec3* v = grains.velocity.data();
  Vec3* w = grains.spin.data();
  const Vec3* f = grains.force.data();
  const Vec3* t = grains.torque.data();
  for (std::size_t a = a0; a < a1; ++a) {
    v[a] += cv * f[a];
    w[a] += cw * t[a];
  }
}

/// sum of v_2^2 over grains [a0, a1): the kinetic part of sigma_22 for the servo. A loop of its
/// own: fused into the kick's, neither vectorises.
inline double sum_v2_squared(const Particles& grains, std::size_t a0, std::size_t a1) {
  const Vec3* v = grains.velocity.data();
  double sum = 0.0;
  for (std::size_t a = a0; a < a1; ++a) sum += v[a].y * v[a].y;
  return sum;
}

// Kick and drift are independent per grain: any thread count gives the same bits.
inline void kick(Particles& grains, double half_dt, int threads = 1) {
  for_each_block(grains.size(), threads,
                 [&](std::size_t a0, std::size_t a1) { kick_block(grains, half_dt, a0, a1); });
}

/// x += v dt, then the affine rescaling of the 2-coordinates by the servo (y *= L2_new / L2_old)
/// and the wrap into the cell with Lees-Edwards shifts. `cell` already holds the new L2.
///
/// The rescaling carries the mean flow with it: v_1 gains gammadot (y_new - y_old) - gammadot
/// (L2_new - L2_old) / 2, so that the fluctuating velocity v_1 - gammadot (x_2 - L2/2) is
/// unchanged. Moving the grains without it leaves the old profile, of slope gammadot L2_old /
/// L2_new, in a cell whose images move at gammadot L2_new: a velocity jump of gammadot dL2 at
/// the Lees-Edwards face that only momentum diffusion removes, over tens of strain units at
/// I ~ 0.5 (a dilute, fast-sheared layer pinned at x_2 = 0, docs/reproduction.md).
///
/// Drift is the per-grain step, so that another per-grain pass can share its loop (the
/// displacement tracking does on several threads: one loop instead of two).
struct Drift {
  Drift(Particles& grains, const LeesEdwardsCell& cell, double dt, double y_scale)
      : r(grains.position.data()),
        v(grains.velocity.data()),
        box(cell),
        dt(dt),
        y_scale(y_scale),
        profile_gain(cell.shear_rate() * (y_scale - 1.0)),
        old_centre(0.5 * cell.L2() / y_scale) {}
  void operator()(std::size_t a) const {
    r[a] += dt * v[a];
    v[a].x += profile_gain * (r[a].y - old_centre);
    r[a].y *= y_scale;
    box.wrap(r[a], v[a]);
  }
  Vec3* r;
  Vec3* v;
  LeesEdwardsCell box;
  double dt, y_scale, profile_gain, old_centre;
};

inline void drift(Particles& grains, const LeesEdwardsCell& cell, double dt, double y_scale,
                  int threads = 1) {
  for_each_grain(grains.size(), threads, Drift(grains, cell, dt, y_scale));
}

inline void clear_forces(Particles& grains) {
  for (std::size_t a = 0; a < grains.size(); ++a) {
    grains.force[a] = Vec3{};
    grains.torque[a] = Vec3{};
  }
}

}  // namespace wetgran
