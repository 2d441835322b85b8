// z(h) = 2 #{pairs with gap <= h} / N (MODEL.md 4) against hand counts and a brute-force count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "wetgran/measure/coordination_curve.hpp"

namespace wetgran {
namespace {

TEST(MeasureCoordinationCurve, DefaultGridRunsFromZeroToAFifthOfADiameter) {
  const std::vector<double> h = coordination_gap_grid();
  ASSERT_EQ(h.size(), 41u);
  EXPECT_EQ(h.front(), 0.0);
  EXPECT_DOUBLE_EQ(h.back(), 0.2);
  for (std::size_t k = 1; k < h.size(); ++k) EXPECT_NEAR(h[k] - h[k - 1], 0.005, 1e-15);
  EXPECT_THROW((void)coordination_gap_grid(0.2, 1), std::invalid_argument);
}

TEST(MeasureCoordinationCurve, HandCountedPairs) {
  // N = 4 grains, six pairs: two contacts (an overlap and an exact touch), then gaps 0.003, 0.05,
  // 0.15 and one beyond the grid.
  const std::vector<double> gaps{0.15, -0.01, 0.3, 0.0, 0.003, 0.05};
  const std::vector<double> h{0.0, 0.002, 0.004, 0.1, 0.2};
  const std::vector<double> z = coordination_curve(gaps, 4, h);
  EXPECT_EQ(z,
            (std::vector<double>{2.0 * 2 / 4, 2.0 * 2 / 4, 2.0 * 3 / 4, 2.0 * 4 / 4, 2.0 * 5 / 4}));
  EXPECT_EQ(coordination_curve({}, 10, h), std::vector<double>(h.size(), 0.0));
}

TEST(MeasureCoordinationCurve, NonDecreasingAndContactsAtZero) {
  std::mt19937_64 rng(8);
  const auto u = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const std::size_t N = 1000;
  std::vector<double> gaps(3500);
  for (double& g : gaps) g = -0.01 + 0.3 * u() * u();  // denser near contact, like a packing
  const std::vector<double> h = coordination_gap_grid();
  const std::vector<double> z = coordination_curve(gaps, N, h);
  for (std::size_t k = 1; k < z.size(); ++k) EXPECT_GE(z[k], z[k - 1]);
  for (std::size_t k = 0; k < h.size(); ++k) {
    std::size_t within = 0;
    for (double g : gaps) within += (g <= h[k]);
    EXPECT_DOUBLE_EQ(z[k], 2.0 * static_cast<double>(within) / static_cast<double>(N)) << h[k];
  }
  std::size_t contacts = 0;
  for (double g : gaps) contacts += (g <= 0.0);
  EXPECT_GT(contacts, 0u);
  EXPECT_DOUBLE_EQ(z[0], 2.0 * static_cast<double>(contacts) / static_cast<double>(N));
}

TEST(MeasureCoordinationCurve, AnyGridOrderAndGapsOnTheGridPoints) {
  // A grid out of order, with a repeated point and a point below every gap; gaps that fall exactly
  // on grid points count there (<=), as in a brute-force count.
  const std::vector<double> h{0.1, -0.5, 0.0, 0.1, 0.02, 0.2};
  std::vector<double> gaps{0.1, 0.0, 0.02, 0.2, -0.01, 0.1 + 1e-17, 0.2000000001, 0.05, 0.0};
  std::mt19937_64 rng(3);
  for (int k = 0; k < 200; ++k) gaps.push_back(-0.02 + 0.25 * static_cast<double>(rng() >> 11) * 0x1.0p-53);
  const std::size_t N = 150;
  const std::vector<double> z = coordination_curve(gaps, N, h);
  ASSERT_EQ(z.size(), h.size());
  for (std::size_t k = 0; k < h.size(); ++k) {
    std::size_t within = 0;
    for (double g : gaps) within += (g <= h[k]);
    EXPECT_EQ(z[k], 2.0 * static_cast<double>(within) / static_cast<double>(N)) << "h = " << h[k];
  }
  EXPECT_EQ(z[1], 0.0) << "no gap at or below -0.5";
  EXPECT_EQ(z[0], z[3]) << "the repeated point";
}

TEST(MeasureCoordinationCurve, RejectsBadInput) {
  const std::vector<double> h{0.0};
  const std::vector<double> gaps{0.1, std::nan("")};
  EXPECT_THROW((void)coordination_curve(gaps, 4, h), std::invalid_argument);
  EXPECT_THROW((void)coordination_curve({}, 0, h), std::invalid_argument);
}

}  // namespace
}  // namespace wetgran
