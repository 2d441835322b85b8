// Spec tests of the capillary force laws and the bridge rule, MODEL.md 3.2. Expectations are the
// MODEL.md formulas written out here. Units: forces in a^2 P, lengths in a, volumes in a^3;
// F0 = pi Gamma a = a^2 P / P*.
#include "wetgran/interact/capillary_laws.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace wetgran {
namespace {

constexpr double kA = 1.0;
constexpr double kV = 1e-3;          // meniscus volume, a^3
constexpr double kF0 = 1.0 / 0.436;  // F0 at P* = 0.436, a^2 P
const double kD0 = std::cbrt(kV);    // rupture distance V^(1/3) = 0.1 a

// Derjaguin approximation for equal spheres of radius R = a/2 (docs/model-notes.md):
// F = -F0 [1 - 1/sqrt(1 + 2V/(pi R h^2))].
double maugis_by_hand(double F0, double V, double h) {
  if (h <= 0.0) return -F0;
  const double R = kA / 2.0;
  return -F0 * (1.0 - 1.0 / std::sqrt(1.0 + 2.0 * V / (M_PI * R * h * h)));
}

double soulie_by_hand(double F0, double V, double h) {
  const double R = kA / 2.0, vr = V / (R * R * R), gamma = F0 / (M_PI * kA);
  const double A = -1.1 * std::pow(vr, -0.53);
  const double B = -0.0082 * std::log(vr) + 0.48;
  const double C = 0.0018 * std::log(vr) + 0.078;
  return -M_PI * gamma * R * (std::exp(A * std::max(h, 0.0) / R + B) + C);
}

double willett_by_hand(double F0, double V, double h) {
  const double R = kA / 2.0, gamma = F0 / (M_PI * kA);
  const double s = std::max(h, 0.0) / 2.0 / std::sqrt(V / R);
  return -2.0 * M_PI * R * gamma / (1.0 + 2.1 * s + 10.0 * s * s);
}

TEST(Maugis, MinusF0AtAndBelowContact) {
  const Maugis law{kF0, kV};
  EXPECT_EQ(law.force(0.0), -kF0);
  EXPECT_EQ(law.force(-1e-3), -kF0);
  EXPECT_EQ(law.force(-0.2), -kF0);
}

TEST(Maugis, ClosedFormAtChosenGaps) {
  const Maugis law{kF0, kV};
  // h = 0.05: 2V/(pi R h^2) = 0.509296, 1/sqrt(1.509296) = 0.813983 -> F = -0.186017 F0.
  EXPECT_NEAR(law.force(0.05) / kF0, -0.186017, 1e-5);
  for (double h : {1e-4, 1e-3, 0.01, 0.03, 0.05, 0.08, kD0}) {
    EXPECT_NEAR(law.force(h), maugis_by_hand(kF0, kV, h), 1e-14) << "h = " << h;
  }
  for (double V : {1e-6, 2e-4, 5e-3, 1e-2}) {
    const Maugis other{2.0, V};
    const double h = 0.5 * std::cbrt(V);
    EXPECT_NEAR(other.force(h), maugis_by_hand(2.0, V, h), 1e-14) << "V = " << V;
  }
}

// Continuous at h = 0: F(h) + F0 = F0 / sqrt(1 + 2V/(pi R h^2)) ~ F0 h sqrt(pi R / (2V)).
TEST(Maugis, ContinuousAtContact) {
  const Maugis law{kF0, kV};
  for (double h : {1e-12, 1e-9, 1e-7, 1e-5}) {
    const double jump = law.force(h) - law.force(0.0);
    const double expected = kF0 * h * std::sqrt(M_PI * (kA / 2.0) / (2.0 * kV));
    EXPECT_GE(jump, 0.0);
    EXPECT_NEAR(jump, expected, 1e-3 * expected + 1e-15) << "h = " << h;
  }
}

TEST(CapillaryLaws, AttractiveAndWeakeningWithGap) {
  const Maugis m{kF0, kV};
  const Soulie s{kF0, kV};
  const Willett w{kF0, kV};
  double previous[3] = {-1e300, -1e300, -1e300};
  for (int k = 0; k <= 200; ++k) {
    const double h = kD0 * k / 200.0;
    const double f[3] = {m.force(h), s.force(h), w.force(h)};
    for (int law = 0; law < 3; ++law) {
      EXPECT_LT(f[law], 0.0) << "law " << law << " h " << h;
      EXPECT_GE(f[law], previous[law]) << "law " << law << " h " << h;
      previous[law] = f[law];
    }
  }
}

TEST(Soulie, ClosedFormAndTwelvePercentBelowMaugisAtContact) {
  const Soulie law{kF0, kV};
  // vr = V/R^3 = 8e-3: B = 0.519592, C = 0.069309, F = -(F0/2)(e^B + C) = -0.875325 F0.
  EXPECT_NEAR(law.force(0.0) / kF0, -0.8753254239734312, 1e-12);
  EXPECT_NEAR(law.force(0.0), soulie_by_hand(kF0, kV, 0.0), 1e-14);
  const double ratio = law.force(0.0) / Maugis{kF0, kV}.force(0.0);
  EXPECT_GT(ratio, 0.86);  // "about 12% below Maugis at contact for V = 1e-3 a^3"
  EXPECT_LT(ratio, 0.90);
  // Overlapping grains feel the contact value.
  EXPECT_EQ(law.force(-1e-3), law.force(0.0));
  for (double h : {1e-3, 0.01, 0.05, kD0}) {
    EXPECT_NEAR(law.force(h), soulie_by_hand(kF0, kV, h), 1e-14) << "h = " << h;
  }
  for (double V : {1e-6, 2e-4, 5e-3, 1e-2}) {
    const Soulie other{2.0, V};
    for (double h : {0.0, 0.5 * std::cbrt(V)})
      EXPECT_NEAR(other.force(h), soulie_by_hand(2.0, V, h), 1e-13) << "V = " << V;
  }
}

TEST(Willett, MinusF0AtContactAndClosedFormAtGaps) {
  const Willett law{kF0, kV};
  // -2 pi R Gamma = -2 pi (a/2) F0/(pi a) = -F0.
  EXPECT_NEAR(law.force(0.0), -kF0, 1e-14);
  EXPECT_NEAR(law.force(-1e-3), -kF0, 1e-14);
  // h = 0.05: s = 0.025/sqrt(2e-3) = 0.559017, denominator 1 + 1.173936 + 3.125 = 5.298936.
  EXPECT_NEAR(law.force(0.05) / kF0, -1.0 / 5.298936, 1e-6);
  for (double h : {1e-4, 0.01, 0.05, kD0}) {
    EXPECT_NEAR(law.force(h), willett_by_hand(kF0, kV, h), 1e-14) << "h = " << h;
  }
}

// The pair loop gives every contact force(0) (pair_forces.hpp): each law must be exactly that at
// every overlap, for every meniscus volume of the study.
TEST(CapillaryLaws, ExactlyTheContactValueAtEveryOverlap) {
  for (double V : {1e-6, 2e-4, 1e-3, 5e-3, 1e-2}) {
    const Maugis m{kF0, V};
    const Soulie s{kF0, V};
    const Willett w{kF0, V};
    for (double h : {-0.0, -1e-300, -1e-12, -1e-6, -1e-3, -0.05, -0.3}) {
      EXPECT_EQ(m.force(h), m.force(0.0)) << "Maugis, V = " << V << ", h = " << h;
      EXPECT_EQ(s.force(h), s.force(0.0)) << "Soulie, V = " << V << ", h = " << h;
      EXPECT_EQ(w.force(h), w.force(0.0)) << "Willett, V = " << V << ", h = " << h;
    }
  }
}

TEST(BridgeRule, HystereticBridgeFormsOnTouchingAndBreaksBeyondD0) {
  const BridgeRule rule{kD0, true};
  // Approach from far to h = D0/2: never touched, no bridge.
  bool bridged = false;
  for (double h = 0.3; h >= 0.5 * kD0; h -= 0.01 * kD0) {
    bridged = rule.bridged_after(bridged, h);
    EXPECT_FALSE(bridged) << "h = " << h;
  }
  bridged = rule.bridged_after(bridged, 0.5 * kD0);
  EXPECT_FALSE(bridged);
  // Push to contact: a bridge forms at h <= 0 (h = 0 counts as touching).
  EXPECT_TRUE(rule.bridged_after(false, 0.0));
  EXPECT_TRUE(rule.bridged_after(false, -1e-4));
  bridged = rule.bridged_after(bridged, -1e-4);
  EXPECT_TRUE(bridged);
  // Pull out to D0: kept all the way, including h = D0 exactly.
  for (int k = 0; k <= 100; ++k) {
    const double h = kD0 * k / 100.0;
    bridged = rule.bridged_after(bridged, h);
    EXPECT_TRUE(bridged) << "h = " << h;
  }
  EXPECT_TRUE(rule.bridged_after(true, kD0));
  // Just beyond D0: broken, and it stays broken on coming back inside D0.
  bridged = rule.bridged_after(bridged, kD0 * (1.0 + 1e-12));
  EXPECT_FALSE(bridged);
  EXPECT_FALSE(rule.bridged_after(bridged, 0.5 * kD0));
  EXPECT_FALSE(rule.bridged_after(true, 2.0 * kD0));
}

TEST(BridgeRule, WithoutHysteresisBridgeExistsWheneverWithinD0) {
  const BridgeRule rule{kD0, false};
  EXPECT_TRUE(rule.bridged_after(false, 0.5 * kD0));
  EXPECT_TRUE(rule.bridged_after(false, kD0));
  EXPECT_TRUE(rule.bridged_after(false, -1e-3));
  EXPECT_TRUE(rule.bridged_after(true, 0.5 * kD0));
  EXPECT_FALSE(rule.bridged_after(false, kD0 * (1.0 + 1e-12)));
  EXPECT_FALSE(rule.bridged_after(true, kD0 * (1.0 + 1e-12)));
}

}  // namespace
}  // namespace wetgran
