#pragma once
// The grains of the micro-benchmarks: N = 4 cells^3 at the solid fraction of the sheared dry
// workload, in a cell with a Lees-Edwards offset.
#include <cmath>
#include <numbers>
#include <random>

#include "wetgran/cell/lees_edwards_cell.hpp"
#include "wetgran/state/particles.hpp"

namespace wetgran::bench {

struct Configuration {
  Particles grains;
  LeesEdwardsCell cell;
};

/// An FCC lattice at solid fraction 0.58, jittered by up to 0.05 a: each grain has its forward
/// neighbours at 1.08 a, within the list radius, as in the sheared packing (~6 listed pairs per
/// grain). `cells` unit cells per side, 4 grains each.
inline Configuration dense_configuration(int cells) {
  const double side = std::cbrt(4.0 * (std::numbers::pi / 6.0) / 0.58);
  const double L = cells * side;
  Configuration c{Particles{}, LeesEdwardsCell(L, L, L)};
  c.cell.set_image_offset(0.37 * L);
  c.grains.resize(static_cast<std::size_t>(4 * cells * cells * cells));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::size_t a = 0;
  for (int x = 0; x < cells; ++x)
    for (int y = 0; y < cells; ++y)
      for (int z = 0; z < cells; ++z)
        for (const auto& b : basis) {
          const auto wrap = [L](double u) { return u - L * std::floor(u / L); };
          c.grains.position[a++] = Vec3{wrap((x + b[0] + 0.25) * side + jitter(rng)),
                                        wrap((y + b[1] + 0.25) * side + jitter(rng)),
                                        wrap((z + b[2] + 0.25) * side + jitter(rng))};
        }
  return c;
}

}  // namespace wetgran::bench
