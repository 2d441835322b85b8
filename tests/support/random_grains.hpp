#pragma once
// Grains placed uniformly at random in a cell, each with a velocity uniform in [-speed, speed]^3
// (positions and velocities drawn grain by grain, in that order, from one seed).
#include <random>

#include "wetgran/cell/lees_edwards_cell.hpp"
#include "wetgran/state/particles.hpp"

namespace wetgran::testing {

inline Particles random_moving_grains(std::size_t n, const LeesEdwardsCell& cell, unsigned seed, double speed = 1.0) {
  Particles g;
  g.resize(n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), v(-speed, speed);
  for (std::size_t a = 0; a < n; ++a) {
    g.position[a] = Vec3{u(rng) * cell.L1(), u(rng) * cell.L2(), u(rng) * cell.L3()};
    g.velocity[a] = Vec3{v(rng), v(rng), v(rng)};
  }
  return g;
}

}  // namespace wetgran::testing
