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

/// The kinetic part of sigma_22 for the servo: sum of v_2^2 over grains [a0, a1), in a^2/t0^2,
/// each grain's v_2^2 rounded to a multiple of 2^-32 (by adding and subtracting 2^20: the
/// rounding that doubles do). Sums of such multiples below 2^21 are exact in doubles, in any
/// order: any blocks of grains, on any thread count, give the same bits, and a thread's block
/// needs no chain of partial sums with the next one's. The rounding, ~1e-10 of a typical v_2^2,
/// is far below what the servo can feel. Summed in 8 partial sums for the vector registers (an
/// order that no longer matters). Out of line: one body for every caller, so that a multiply-add
/// fused in one caller and not in another cannot round a grain's term two ways.
[[gnu::noinline]] inline double sum_v2_squared(const Particles& grains, std::size_t a0, std::size_t a1) {
  constexpr std::size_t lanes = 8;
  // x + 2^20 - 2^20 is x rounded to a multiple of 2^(20-52) for 0 <= x < 2^20; the compiler may
  // not fold it (no -ffast-math, CMakeLists).
  constexpr double rounder = 1048576.0;
  const Vec3* v = grains.velocity.data();
  double part[lanes] = {};
  std::size_t a = a0;
  for (; a + lanes <= a1; a += lanes)
    for (std::size_t l = 0; l < lanes; ++l) part[l] += (v[a + l].y * v[a + l].y + rounder) - rounder;
  for (std::size_t l = 0; a < a1; ++a, ++l) part[l] += (v[a].y * v[a].y + rounder) - rounder;
  return ((part[0] + part[1]) + (part[2] + part[3])) + ((part[4] + part[5]) + (part[6] + part[7]));
}

// Kick and drift are independent per grain: any thread count gives the same bits.
inline void kick(Particles& grains, double half_dt, int threads = 1) {
  for_each_block(grains.size(), threads,
                 [&](std::size_t a0, std::size_t a1) { kick_block(grains, half_dt, a0, a1); });
}

/// x += v dt for grains [a0, a1), then the affine rescaling of the 2-coordinates by the servo
/// (y *= L2_new / L2_old) and the wrap into the cell with Lees-Edwards shifts. `cell` already
/// holds the new L2.
///
/// The rescaling carries the mean flow with it: v_1 gains gammadot (y_new - y_old) - gammadot
/// (L2_new - L2_old) / 2, so that the fluctuating velocity v_1 - gammadot (x_2 - L2/2) is
/// unchanged. Moving the grains without it leaves the old profile, of slope gammadot L2_old /
/// L2_new, in a cell whose images move at gammadot L2_new: a velocity jump of gammadot dL2 at
/// the Lees-Edwards face that only momentum diffusion removes, over tens of strain units at
/// I ~ 0.5 (a dilute, fast-sheared layer pinned at x_2 = 0, docs/reproduction.md).
///
/// In stretches of 64 grains: the arithmetic of a stretch in one loop without branches, with an
/// or of the "outside the cell" tests, which the compiler vectorises; then the wraps of that
/// stretch, only if a grain has left the cell (a step takes few grains across a face, so most
/// stretches have none). wrap leaves a grain inside the cell as it is: the same bits as a wrap
/// after every grain's move, without its branches in the hot loop.
inline void drift_block(Particles& grains, const LeesEdwardsCell& cell, double dt, double y_scale,
                        std::size_t a0, std::size_t a1) {
  constexpr std::size_t stretch = 64;
  // Locals: stores through the grains' arrays (double) could alias the cell's members and force
  // their reload at every grain, which keeps the loop scalar. The flag is an int: an or of bools
  // is not vectorised.
  const double gain = cell.shear_rate() * (y_scale - 1.0), old_centre = 0.5 * cell.L2() / y_scale;
  const double L1 = cell.L1(), L2 = cell.L2(), L3 = cell.L3();
  Vec3* r = grains.position.data();
  Vec3* v = grains.velocity.data();
  for (std::size_t s0 = a0; s0 < a1; s0 += stretch) {
    const std::size_t s1 = s0 + stretch < a1 ? s0 + stretch : a1;
    int outside = 0;
    for (std::size_t a = s0; a < s1; ++a) {
      Vec3 x = r[a] + dt * v[a];
      v[a].x += gain * (x.y - old_centre);
      x.y *= y_scale;
      r[a] = x;
      outside |= (x.x < 0.0) | (x.x >= L1) | (x.y < 0.0) | (x.y >= L2) | (x.z < 0.0) | (x.z >= L3);
    }
    if (outside)
      for (std::size_t a = s0; a < s1; ++a) cell.wrap(r[a], v[a]);
  }
}

inline void drift(Particles& grains, const LeesEdwardsCell& cell, double dt, double y_scale,
                  int threads = 1) {
  for_each_block(grains.size(), threads,
                 [&](std::size_t a0, std::size_t a1) { drift_block(grains, cell, dt, y_scale, a0, a1); });
}

inline void clear_forces(Particles& grains) {
  for (std::size_t a = 0; a < grains.size(); ++a) {
    grains.force[a] = Vec3{};
    grains.torque[a] = Vec3{};
  }
}

}  // namespace wetgran
