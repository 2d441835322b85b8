// VerletList::track: the blow-up diagnostic (largest single-step move) and the rebuild criterion
// must not depend on the thread count, a NaN velocity must be reported wherever it sits in the
// grain order, and fastest_grain must name the grain (the first NaN one, if any).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/random_grains.hpp"
#include "wetgran/neighbor/verlet_list.hpp"

using namespace wetgran;

TEST(VerletTrack, AnyThreadCountFindsTheSameFastestGrainAndRebuildDecision) {
  LeesEdwardsCell cell(10.0, 10.0, 10.0);
  cell.set_shear_rate(0.1);
  const Particles grains = wetgran::testing::random_moving_grains(1001, cell, 3);
  VerletList one(1.0, 0.1), two(1.0, 0.1);
  PairStore pairs_one, pairs_two;
  one.build(grains, cell, 0.0, pairs_one);
  two.build(grains, cell, 0.0, pairs_two);
  for (int step = 1; step <= 20; ++step) {
    const double s1 = one.track(grains, cell, 1e-3, 1);
    const double s2 = two.track(grains, cell, 1e-3, 2);
    ASSERT_EQ(s1, s2);
    ASSERT_EQ(one.needs_rebuild(cell, step * 1e-3), two.needs_rebuild(cell, step * 1e-3));
  }
  // The largest step is that of the fastest grain, by brute force.
  std::size_t fastest = 0;
  double largest = 0.0;
  for (std::size_t a = 0; a < grains.size(); ++a) {
    Vec3 s = grains.velocity[a];
    s.x -= 0.1 * (grains.position[a].y - 5.0);
    if (norm(s * 1e-3) > largest) {
      largest = norm(s * 1e-3);
      fastest = a;
    }
  }
  EXPECT_NEAR(one.track(grains, cell, 1e-3, 1), largest, 1e-15);
  EXPECT_EQ(VerletList::fastest_grain(grains, cell, 1e-3), fastest);
}

TEST(VerletTrack, NaNVelocityIsReportedWithItsGrainOnAnyThreadCount) {
  LeesEdwardsCell cell(10.0, 10.0, 10.0);
  for (std::size_t victim : {std::size_t{0}, std::size_t{500}, std::size_t{1000}}) {
    Particles grains = wetgran::testing::random_moving_grains(1001, cell, 5);
    grains.velocity[victim].y = std::nan("");
    for (int threads : {1, 2}) {
      VerletList list(1.0, 0.1);
      PairStore pairs;
      list.build(grains, cell, 0.0, pairs);
      const double largest = list.track(grains, cell, 1e-3, threads);
      EXPECT_TRUE(std::isnan(largest)) << "victim " << victim << ", threads " << threads;
    }
    EXPECT_EQ(VerletList::fastest_grain(grains, cell, 1e-3), victim);
    grains.velocity[(victim + 1) % grains.size()].x = std::nan("");  // the first NaN is the one named
    EXPECT_EQ(VerletList::fastest_grain(grains, cell, 1e-3), std::min(victim, (victim + 1) % grains.size()));
  }
}
