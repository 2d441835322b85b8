// The per-grain passes of velocity-Verlet as the step runs them (integrate/velocity_verlet.hpp):
// the drift in stretches must give the bits of a move then a wrap per grain, wherever grains
// cross faces (a stretch with one crossing, grains far outside, a NaN); the servo's sum of v_2^2
// in partial sums must be the sum to round-off, and exact where every partial sum is.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "support/random_grains.hpp"
#include "wetgran/integrate/velocity_verlet.hpp"

using namespace wetgran;

namespace {

LeesEdwardsCell sheared_cell() {
  LeesEdwardsCell cell(7.0, 6.0, 5.0);
  cell.set_shear_rate(0.3);
  cell.set_image_offset(2.5);
  return cell;
}

/// Grains spread through the cell, some within one step of a face, moving fast enough to cross.
Particles grains_near_faces(std::size_t n, const LeesEdwardsCell& cell, unsigned seed) {
  Particles g = wetgran::testing::random_moving_grains(n, cell, seed, 2.0);
  // One grain of each kind at its face, in different stretches of 64.
  g.position[5] = Vec3{cell.L1() - 1e-4, 1.0, 1.0};     // leaves through +1
  g.velocity[5] = Vec3{1.0, 0.0, 0.0};
  g.position[70] = Vec3{1.0, 1e-4, 1.0};                // leaves through -2: Lees-Edwards shift
  g.velocity[70] = Vec3{0.0, -1.0, 0.0};
  g.position[140] = Vec3{1.0, cell.L2() - 1e-4, 1e-5};  // leaves through +2 and -3 at once
  g.velocity[140] = Vec3{0.0, 1.0, -1.0};
  g.position[200] = Vec3{-3.5 * cell.L1(), 9.0 * cell.L2(), 2.2 * cell.L3()};  // several periods out
  g.position[260].y = std::numeric_limits<double>::quiet_NaN();
  return g;
}

bool same_bits(const Vec3& p, const Vec3& q) { return std::memcmp(&p, &q, sizeof p) == 0; }

/// The drift as one grain at a time: move, rescale, wrap (MODEL.md 3.3 and 2).
void reference_drift(Particles& g, const LeesEdwardsCell& cell, double dt, double y_scale) {
  const double gain = cell.shear_rate() * (y_scale - 1.0), old_centre = 0.5 * cell.L2() / y_scale;
  for (std::size_t a = 0; a < g.size(); ++a) {
    g.position[a] += dt * g.velocity[a];
    g.velocity[a].x += gain * (g.position[a].y - old_centre);
    g.position[a].y *= y_scale;
    cell.wrap(g.position[a], g.velocity[a]);
  }
}

}  // namespace

TEST(IntegratorPasses, DriftInStretchesGivesTheBitsOfAMoveThenAWrapPerGrain) {
  const LeesEdwardsCell cell = sheared_cell();
  for (const double y_scale : {1.0, 1.0 + 3e-5}) {
    for (const int threads : {1, 2}) {
      Particles stretched = grains_near_faces(301, cell, 7);  // 4 full stretches and a partial one
      Particles one_by_one = stretched;
      drift(stretched, cell, 1e-3, y_scale, threads);
      reference_drift(one_by_one, cell, 1e-3, y_scale);
      int crossed = 0;
      const Particles start = grains_near_faces(301, cell, 7);
      for (std::size_t a = 0; a < stretched.size(); ++a) {
        ASSERT_TRUE(same_bits(stretched.position[a], one_by_one.position[a])) << "grain " << a;
        ASSERT_TRUE(same_bits(stretched.velocity[a], one_by_one.velocity[a])) << "grain " << a;
        crossed += std::abs(stretched.position[a].x - start.position[a].x) > 1.0;
      }
      EXPECT_GE(crossed, 2) << "the case must wrap grains";
      EXPECT_GE(stretched.position[200].x, 0.0);
      EXPECT_LT(stretched.position[200].x, cell.L1());
      EXPECT_LT(stretched.position[70].y, cell.L2());
      EXPECT_GT(stretched.position[70].y, 0.5 * cell.L2());  // came in through the top face
      EXPECT_TRUE(std::isnan(stretched.position[260].y));
    }
  }
}

TEST(IntegratorPasses, SumOfV2SquaredIsTheSumToItsResolutionAndTheSameOverAnyBlocks) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  Particles g;
  g.resize(1003);
  for (auto& u : g.velocity) u = Vec3{v(rng), v(rng), v(rng)};
  const double resolution = std::ldexp(1.0, -32);
  for (const auto& [a0, a1] : {std::pair<std::size_t, std::size_t>{0, 1003}, {5, 998}, {17, 20}, {9, 9}}) {
    double sum = 0.0;
    for (std::size_t a = a0; a < a1; ++a) sum += g.velocity[a].y * g.velocity[a].y;
    // Each grain's v_2^2 rounded to the nearest multiple of 2^-32, and nothing else.
    EXPECT_NEAR(sum_v2_squared(g, a0, a1), sum, 0.5 * resolution * static_cast<double>(a1 - a0) + 1e-15 * sum)
        << a0 << ".." << a1;
  }
  // Multiples of 2^-32 add up exactly: blocks cut anywhere give the whole sum bit for bit (the
  // threads' blocks follow the pair loop's moving split).
  const double whole = sum_v2_squared(g, 0, g.size());
  for (const std::size_t cut : {1u, 8u, 500u, 1002u}) {
    EXPECT_EQ(sum_v2_squared(g, 0, cut) + sum_v2_squared(g, cut, g.size()), whole) << "cut " << cut;
    EXPECT_EQ(sum_v2_squared(g, 0, cut / 2) + sum_v2_squared(g, cut / 2, cut) + sum_v2_squared(g, cut, g.size()), whole);
  }
  // Multiples of the resolution come back exactly; every grain is counted once: the last
  // grain counted twice or skipped would move the sum by 1e6.
  std::uniform_int_distribution<int> k(-9, 9);
  double exact = 0.0;
  for (auto& u : g.velocity) {
    u.y = k(rng);
    exact += u.y * u.y;
  }
  EXPECT_EQ(sum_v2_squared(g, 0, g.size()), exact);
  const double last = g.velocity[1002].y;
  g.velocity[1002].y = 1e3;
  EXPECT_EQ(sum_v2_squared(g, 0, g.size()), exact - last * last + 1e6);
}
