// Spec tests of the capillary part of the pair loop (MODEL.md 3.2): bridges are a state of the pair
// (hysteresis), forces vanish beyond the rupture distance D0, dry grains have no bridges. Two
// grains in a large cell, moved step by step along x; grain 0 is on the +x side so n = +x.
// Units: a = 1, forces in a^2 P, lengths in a, times in t0.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "wetgran/interact/pair_forces.hpp"

namespace wetgran {
namespace {

constexpr double kV = 1e-3;        // meniscus volume, a^3
constexpr double kF0 = 1.0;        // P* = 1
const double kD0 = std::cbrt(kV);  // rupture distance, a
const double kEtilde = std::pow(8400.0, 1.5);

double hertz_force(double delta) { return kEtilde / 3.0 * std::pow(delta, 1.5); }
double maugis_by_hand(double h) {
  return h <= 0.0 ? -kF0 : -kF0 * (1.0 - 1.0 / std::sqrt(1.0 + 2.0 * kV / (M_PI * 0.5 * h * h)));  // R = a/2
}

struct TwoGrains {
  LeesEdwardsCell cell{10.0, 10.0, 10.0};
  Particles grains;
  PairStore pairs;
  InteractionEvents events;
  PairLoopResult result;
  PairLoopInput in;

  explicit TwoGrains(bool hysteresis) {
    grains.resize(2);
    pairs.resize(1);
    pairs.i[0] = 0;
    pairs.j[0] = 1;
    grains.position[1] = {5.0, 5.0, 5.0};
    in.contact = HertzMindlin::from_material(8400.0, 0.3, 0.3, 0.98);
    in.bridge_rule = BridgeRule{kD0, hysteresis};
    in.dt = 1e-4;
    events.enabled = true;
  }
  /// Gap as the pair loop sees it (same floating-point operations on the same positions).
  [[nodiscard]] double gap() const { return (grains.position[0].x - grains.position[1].x) - 1.0; }
  void place_at_gap(double h) { grains.position[0] = {6.0 + h, 5.0, 5.0}; }

  template <class Law>
  Vec3 evaluate(const Law& law) {
    for (std::size_t k = 0; k < 2; ++k) grains.force[k] = grains.torque[k] = Vec3{};
    compute_pair_forces(in, law, cell, grains, pairs, events, result);
    in.time += in.dt;
    return grains.force[0];
  }
};

// Pair brought from far to D0/2 has no bridge; pushed to contact it gets one; it keeps it while
// pulled out to D0 and loses it just beyond.
TEST(PairForcesCapillary, HysteresisStepByStep) {
  TwoGrains s(true);
  const Maugis law{kF0, kV};
  const int n_approach = 60;
  for (int k = 0; k <= n_approach; ++k) {
    s.place_at_gap(0.3 + (0.5 * kD0 - 0.3) * k / n_approach);
    const Vec3 f = s.evaluate(law);
    EXPECT_EQ(f.x, 0.0) << "approach, h = " << s.gap();
    EXPECT_EQ(s.pairs.flags[0], 0);
  }
  // Push to contact.
  double touch_time = -1.0;
  const int n_push = 40;
  for (int k = 1; k <= n_push; ++k) {
    s.place_at_gap(0.5 * kD0 + (-3e-3 - 0.5 * kD0) * k / n_push);
    const double h = s.gap();
    const double t = s.in.time;
    const Vec3 f = s.evaluate(law);
    if (h > 0.0) {
      EXPECT_EQ(f.x, 0.0) << "push, h = " << h;
    } else {
      if (touch_time < 0.0) touch_time = t;
      EXPECT_EQ(s.pairs.flags[0], PairFlag::touching | PairFlag::bridged);
      EXPECT_NEAR(f.x, hertz_force(-h) - kF0, 1e-9) << "push, h = " << h;
      EXPECT_EQ(s.pairs.bridge_birth[0], touch_time);
      EXPECT_EQ(s.pairs.contact_birth[0], touch_time);
    }
  }
  ASSERT_GE(touch_time, 0.0);
  EXPECT_LT(touch_time, s.in.time - 1.5 * s.in.dt) << "several contact steps expected";
  EXPECT_TRUE(s.events.ended.empty());
  // Pull out to D0 (just inside): the bridge holds, the force is Maugis at the gap.
  const int n_pull = 80;
  bool contact_end_seen = false;
  for (int k = 1; k <= n_pull; ++k) {
    s.place_at_gap(-3e-3 + (kD0 * (1.0 - 1e-9) + 3e-3) * k / n_pull);
    const double h = s.gap();
    const double t = s.in.time;
    const Vec3 f = s.evaluate(law);
    const double expected = (h <= 0.0 ? hertz_force(-h) : 0.0) + maugis_by_hand(h);
    EXPECT_NEAR(f.x, expected, 1e-9) << "pull, h = " << h;
    if (h > 0.0) {
      EXPECT_LT(f.x, 0.0) << "a distant interaction attracts";
    }
    EXPECT_TRUE(s.pairs.flags[0] & PairFlag::bridged) << "pull, h = " << h;
    if (h > 0.0 && !contact_end_seen) {
      contact_end_seen = true;
      ASSERT_EQ(s.events.ended.size(), 1u);
      EXPECT_EQ(s.events.ended[0].kind, InteractionEnd::contact);
      EXPECT_EQ(s.events.ended[0].birth, touch_time);
      EXPECT_EQ(s.events.ended[0].death, t);
    }
  }
  EXPECT_TRUE(contact_end_seen);
  EXPECT_LT(s.evaluate(law).x, 0.0);  // still bridged at D0 (1 - 1e-9)
  // Just beyond D0: no bridge, no force, and a bridge-end event.
  s.place_at_gap(kD0 * (1.0 + 1e-9));
  const double rupture_time = s.in.time;
  EXPECT_EQ(s.evaluate(law).x, 0.0);
  EXPECT_EQ(s.pairs.flags[0], 0);
  ASSERT_EQ(s.events.ended.size(), 2u);
  EXPECT_EQ(s.events.ended[1].kind, InteractionEnd::bridge);
  EXPECT_EQ(s.events.ended[1].birth, touch_time);
  EXPECT_EQ(s.events.ended[1].death, rupture_time);
  // Coming back to D0/2 without touching: still no bridge.
  s.place_at_gap(0.5 * kD0);
  EXPECT_EQ(s.evaluate(law).x, 0.0);
  EXPECT_EQ(s.pairs.flags[0], 0);
}

TEST(PairForcesCapillary, WithoutHysteresisBridgedWheneverWithinD0) {
  TwoGrains s(false);
  const Maugis law{kF0, kV};
  const int n = 60;
  for (int k = 0; k <= n; ++k) {
    s.place_at_gap(0.3 + (0.5 * kD0 - 0.3) * k / n);
    const double h = s.gap();
    const Vec3 f = s.evaluate(law);
    if (h > kD0 * (1.0 + 1e-12)) {
      EXPECT_EQ(f.x, 0.0) << "h = " << h;
    } else if (h <= kD0 * (1.0 - 1e-12)) {
      EXPECT_NEAR(f.x, maugis_by_hand(h), 1e-12) << "h = " << h;
      EXPECT_EQ(s.pairs.flags[0], PairFlag::bridged);
    }
  }
  EXPECT_NEAR(s.evaluate(law).x, maugis_by_hand(0.5 * kD0), 1e-12);
  s.place_at_gap(kD0 * (1.0 + 1e-9));
  EXPECT_EQ(s.evaluate(law).x, 0.0);
  EXPECT_EQ(s.pairs.flags[0], 0);
}

// Beyond D0 every law gives exactly zero force, torque and virial, with or without hysteresis;
// just inside D0 a bridged pair feels the law's value.
template <class Law, class ByHand>
void check_cut_at_rupture_distance(const Law& law, ByHand by_hand, bool hysteresis) {
  TwoGrains s(hysteresis);
  s.place_at_gap(-2e-4);
  s.evaluate(law);
  ASSERT_TRUE(s.pairs.flags[0] & PairFlag::bridged);
  s.place_at_gap(kD0 * (1.0 - 1e-9));
  EXPECT_NEAR(s.evaluate(law).x, by_hand(s.gap()), 1e-12);
  for (double h : {kD0 * (1.0 + 1e-9), 1.2 * kD0, 2.0 * kD0, 1.0}) {
    s.place_at_gap(h);
    const Vec3 f = s.evaluate(law);
    EXPECT_EQ(f, Vec3{}) << "h = " << h;
    EXPECT_EQ(s.grains.force[1], Vec3{});
    EXPECT_EQ(s.grains.torque[0], Vec3{});
    EXPECT_EQ(s.pairs.capillary[0], 0.0);
    EXPECT_EQ(s.pairs.flags[0], 0);
    for (auto& row : s.result.virial)
      for (double v : row) EXPECT_EQ(v, 0.0);
  }
}

TEST(PairForcesCapillary, ZeroForceBeyondRuptureDistanceForEveryLaw) {
  const double R = 0.5, vr = kV / (R * R * R), gamma = kF0 / M_PI;
  auto soulie = [&](double h) {
    const double A = -1.1 * std::pow(vr, -0.53), B = -0.0082 * std::log(vr) + 0.48,
                 C = 0.0018 * std::log(vr) + 0.078;
    return -M_PI * gamma * R * (std::exp(A * h / R + B) + C);
  };
  auto willett = [&](double h) {
    const double s = 0.5 * h / std::sqrt(kV / R);
    return -2.0 * M_PI * R * gamma / (1.0 + 2.1 * s + 10.0 * s * s);
  };
  for (bool hysteresis : {true, false}) {
    SCOPED_TRACE(hysteresis ? "hysteresis" : "no hysteresis");
    check_cut_at_rupture_distance(Maugis{kF0, kV}, maugis_by_hand, hysteresis);
    check_cut_at_rupture_distance(Soulie{kF0, kV}, soulie, hysteresis);
    check_cut_at_rupture_distance(Willett{kF0, kV}, willett, hysteresis);
  }
}

// At h = 0 exactly the grains touch (delta = 0, no elastic force) and are bridged: F = -F0.
TEST(PairForcesCapillary, ExactlyTouchingGrainsFeelMinusF0) {
  for (bool hysteresis : {true, false}) {
    TwoGrains s(hysteresis);
    s.place_at_gap(0.0);
    ASSERT_EQ(s.gap(), 0.0);
    EXPECT_EQ(s.evaluate(Maugis{kF0, kV}).x, -kF0);
    EXPECT_EQ(s.pairs.flags[0], PairFlag::touching | PairFlag::bridged);
    EXPECT_EQ(s.evaluate(Willett{kF0, kV}).x, -kF0);
  }
}

TEST(PairForcesCapillary, DryGrainsHaveNoBridges) {
  TwoGrains s(true);
  s.in.bridge_rule = BridgeRule{0.0, true};  // dry: D0 = 0 (CapillaryParameters::dry)
  const NoCapillarity dry;
  s.place_at_gap(-1e-3);
  EXPECT_NEAR(s.evaluate(dry).x, hertz_force(1e-3), 1e-9);
  EXPECT_EQ(s.pairs.flags[0], PairFlag::touching);
  for (double h : {0.0, 1e-6, 0.5 * kD0}) {
    s.place_at_gap(h);
    EXPECT_EQ(s.evaluate(dry).x, 0.0);
    EXPECT_EQ(s.pairs.flags[0] & PairFlag::bridged, 0);
  }
}

// A step that skips the force parts (PairLoopInput::record_force_parts) still clears the F_cap of
// a bridge that breaks on it, since a later recorded step writes only bridged pairs'. The break
// is placed within the loop's range, |r| = 1 + D0 in floating point, where the rounded gap
// exceeds D0: the one place where a bridge ends without leaving the range.
TEST(PairForcesCapillary, ABridgeBrokenOnASkippedStepLeavesNoCapillaryForce) {
  TwoGrains s(true);
  const Maugis law{kF0, kV};
  s.grains.position[1] = {1.0, 5.0, 5.0};
  s.grains.position[0] = {1.997, 5.0, 5.0};
  s.evaluate(law);
  ASSERT_EQ(s.pairs.flags[0], PairFlag::touching | PairFlag::bridged);
  s.grains.position[0] = {2.05, 5.0, 5.0};
  s.evaluate(law);
  ASSERT_EQ(s.pairs.flags[0], PairFlag::bridged);
  EXPECT_NEAR(s.pairs.capillary[0], maugis_by_hand(s.gap()), 1e-12);  // recorded
  s.in.record_force_parts = false;
  s.grains.position[0] = {2.1, 5.0, 5.0};
  const double dx = s.grains.position[0].x - s.grains.position[1].x;
  ASSERT_LE(dx * dx, (1.0 + kD0) * (1.0 + kD0)) << "the pair must be within the range";
  ASSERT_GT(s.gap(), kD0) << "and beyond D0";
  EXPECT_EQ(s.evaluate(law).x, 0.0);
  EXPECT_EQ(s.pairs.flags[0], 0);
  EXPECT_EQ(s.pairs.capillary[0], 0.0);
  ASSERT_EQ(s.events.ended.size(), 2u);
  EXPECT_EQ(s.events.ended[1].kind, InteractionEnd::bridge);
}

}  // namespace
}  // namespace wetgran
