// The pair loop's touch test works on the squared distance (no root for pairs that do not touch);
// it must decide exactly as MODEL.md 3's h = d - a <= 0 does, down to the last bit at h = 0, and
// the deepest contact it reports must be the one the gaps give.
// Units: a = 1, m = 1, P = 1; lengths a.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wetgran/interact/pair_forces.hpp"

namespace wetgran {
namespace {

TEST(TouchThreshold, DecidesAsTheGapOnEveryDoubleNearTheBoundary) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> diameter(0.3, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double a = trial == 0 ? 1.0 : diameter(rng);
    const double t = largest_square_with_root_at_most(a);
    ASSERT_LE(std::sqrt(t) - a, 0.0) << "a = " << a;
    ASSERT_GT(std::sqrt(std::nextafter(t, 2.0 * t)) - a, 0.0) << "a = " << a;
    // Every double within 64 ulps of a^2, on both sides: the same verdict as the gap.
    double x = a * a;
    for (int k = 0; k < 64; ++k) x = std::nextafter(x, 0.0);
    for (int k = 0; k < 128; ++k, x = std::nextafter(x, 2.0 * x))
      ASSERT_EQ(x <= t, std::sqrt(x) - a <= 0.0) << "a = " << a << " x = " << x;
  }
}

// Two grains on a line along 1, at centre distance 1 + k ulp(3) (positions 2 and 3 + k ulp).
PairLoopResult run_pair_at(double x_j, PairStore& pairs, double capillary_range) {
  const LeesEdwardsCell cell(8.0, 8.0, 8.0);
  Particles grains;
  grains.resize(2);
  grains.position[0] = {2.0, 4.0, 4.0};
  grains.position[1] = {x_j, 4.0, 4.0};
  pairs.resize(1);
  pairs.i[0] = 0;
  pairs.j[0] = 1;
  PairLoopInput in;
  in.contact = HertzMindlin::from_material(8400.0, 0.3, 0.3, 0.98);
  in.bridge_rule = BridgeRule{capillary_range, true};
  in.dt = 1e-4;
  InteractionEvents events;
  PairLoopResult result;
  if (capillary_range > 0.0)
    compute_pair_forces(in, Maugis{1.0, 1e-3}, cell, grains, pairs, events, result);
  else
    compute_pair_forces(in, NoCapillarity{}, cell, grains, pairs, events, result);
  return result;
}

TEST(TouchThreshold, GrainsAtExactlyOneDiameterTouchAndOneUlpFurtherDoNot) {
  for (const double range : {0.0, 0.1}) {  // dry, then wet (bridges form at touch only)
    SCOPED_TRACE(range > 0.0 ? "wet" : "dry");
    PairStore at_contact;
    run_pair_at(3.0, at_contact, range);
    EXPECT_TRUE(at_contact.flags[0] & PairFlag::touching);
    EXPECT_EQ(at_contact.normal_elastic[0], 0.0) << "h = 0: touching, with no deflection yet";

    PairStore apart;
    run_pair_at(std::nextafter(3.0, 4.0), apart, range);
    EXPECT_FALSE(apart.flags[0] & PairFlag::touching);
    EXPECT_FALSE(apart.flags[0] & PairFlag::bridged) << "no bridge without a touch (hysteresis)";
  }
}

TEST(TouchThreshold, TheDeepestContactIsReportedWithItsDeflection) {
  // Three grains in a row: pair (0,1) overlaps by 0.01, pair (1,2) by 0.02, pair (0,2) is apart.
  const LeesEdwardsCell cell(8.0, 8.0, 8.0);
  Particles grains;
  grains.resize(3);
  grains.position[0] = {1.0, 4.0, 4.0};
  grains.position[1] = {1.99, 4.0, 4.0};
  grains.position[2] = {2.97, 4.0, 4.0};
  PairStore pairs;
  pairs.resize(3);
  const std::uint32_t i[3] = {0, 0, 1}, j[3] = {1, 2, 2};
  for (int k = 0; k < 3; ++k) pairs.i[k] = i[k], pairs.j[k] = j[k];
  PairLoopInput in;
  in.contact = HertzMindlin::from_material(8400.0, 0.3, 0.3, 0.98);
  in.dt = 1e-4;
  InteractionEvents events;
  PairLoopResult result;
  compute_pair_forces(in, NoCapillarity{}, cell, grains, pairs, events, result);
  EXPECT_EQ(result.deepest_pair, 2u);
  EXPECT_NEAR(result.largest_deflection, 0.02, 1e-12);
  EXPECT_FALSE(pairs.flags[1] & PairFlag::touching);
}

}  // namespace
}  // namespace wetgran
