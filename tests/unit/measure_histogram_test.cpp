// Binned pdf with explicit edges (MODEL.md 4 force and lifetime distributions): normalisation,
// edge conventions, a uniform sample, exact merging and re-binning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "wetgran/measure/histogram.hpp"

namespace wetgran {
namespace {

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double integral(const Histogram& h) {
  const std::vector<double> p = h.pdf();
  double s = 0.0;
  for (std::size_t b = 0; b < h.bins(); ++b) s += p[b] * h.width(b);
  return s;
}

TEST(MeasureHistogram, PdfIntegratesToOneOverCountedSamples) {
  std::mt19937_64 rng(1);
  std::vector<double> x(5000);
  for (double& v : x) v = -1.0 + 4.0 * uniform(rng) * uniform(rng);  // some outside [0, 2.5]
  const std::vector<double> edges{0.0, 0.1, 0.15, 0.5, 1.0, 2.5};    // non-uniform widths
  const Histogram h = histogram(x, edges);
  EXPECT_NEAR(integral(h), 1.0, 1e-12);
  std::size_t inside = 0, below = 0, above = 0;
  for (double v : x) {
    inside += (v >= 0.0 && v <= 2.5);
    below += (v < 0.0);
    above += (v > 2.5);
  }
  EXPECT_EQ(h.counted(), static_cast<double>(inside));
  EXPECT_EQ(h.underflow, static_cast<double>(below));
  EXPECT_EQ(h.overflow, static_cast<double>(above));
  EXPECT_GT(below, 0u);
  EXPECT_GT(above, 0u);
  // Each bin's pdf is its count over (counted * width).
  const std::vector<double> p = h.pdf();
  for (std::size_t b = 0; b < h.bins(); ++b)
    EXPECT_DOUBLE_EQ(p[b], h.counts[b] / (h.counted() * h.width(b)));
  // Empty: all zeros, not NaN.
  const Histogram e = make_histogram(edges);
  for (double v : e.pdf()) EXPECT_EQ(v, 0.0);
}

TEST(MeasureHistogram, UniformSampleHasAFlatPdf) {
  // U(0,1) in 20 bins: each count is binomial(n, 1/20), so pdf_b = 1 within
  // 4 sqrt((1 - 1/20) / (n / 20)).
  std::mt19937_64 rng(2);
  const std::size_t n = 100000;
  std::vector<double> x(n);
  for (double& v : x) v = uniform(rng);
  const Histogram h = histogram(x, uniform_bin_edges(0.0, 1.0, 20));
  const double tol = 4.0 * std::sqrt((1.0 - 0.05) / (static_cast<double>(n) * 0.05));
  for (double p : h.pdf()) EXPECT_NEAR(p, 1.0, tol);
  EXPECT_EQ(h.underflow + h.overflow, 0.0);
}

TEST(MeasureHistogram, EdgeConventions) {
  const Histogram base = make_histogram(uniform_bin_edges(0.0, 3.0, 3));  // [0,1) [1,2) [2,3]
  const auto bin_of = [&](double x) {
    Histogram h = base;
    h.add(x);
    for (std::size_t b = 0; b < h.bins(); ++b)
      if (h.counts[b] > 0) return static_cast<int>(b);
    if (h.underflow > 0) return -1;
    if (h.overflow > 0) return 3;
    return -2;  // not binned (NaN)
  };
  EXPECT_EQ(bin_of(0.0), 0);  // lowest edge belongs to the first bin
  EXPECT_EQ(bin_of(1.0), 1);  // interior edge: the bin above
  EXPECT_EQ(bin_of(std::nextafter(1.0, 0.0)), 0);
  EXPECT_EQ(bin_of(3.0), 2);  // top edge: the last bin is closed
  EXPECT_EQ(bin_of(std::nextafter(3.0, 4.0)), 3);
  EXPECT_EQ(bin_of(std::nextafter(0.0, -1.0)), -1);
  EXPECT_EQ(bin_of(std::numeric_limits<double>::infinity()), 3);
  EXPECT_EQ(bin_of(-std::numeric_limits<double>::infinity()), -1);
  EXPECT_EQ(bin_of(std::nan("")), -2);
  Histogram h = base;
  h.add(std::nan(""));
  EXPECT_EQ(h.invalid, 1u);

  const std::vector<double> e = uniform_bin_edges(0.1, 0.7, 3);
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e.front(), 0.1);
  EXPECT_EQ(e.back(), 0.7);
  EXPECT_THROW((void)uniform_bin_edges(1.0, 1.0, 3), std::invalid_argument);
  EXPECT_THROW((void)uniform_bin_edges(0.0, 1.0, 0), std::invalid_argument);
  EXPECT_THROW((void)make_histogram(std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_THROW((void)make_histogram(std::vector<double>{0.0, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW((void)make_histogram(std::vector<double>{0.0, std::nan("")}), std::invalid_argument);
}

TEST(MeasureHistogram, BinLookupIsTheBinarySearchOnEvenAndUnevenEdges) {
  std::mt19937_64 rng(11);
  std::vector<double> uneven{-2.0};
  for (int k = 0; k < 300; ++k) uneven.push_back(uneven.back() + 1e-3 + 0.5 * uniform(rng) * uniform(rng) * uniform(rng));
  for (const std::vector<double>& edges :
       {uniform_bin_edges(-12.0, 51.0, 3150), uniform_bin_edges(0.0, 25.0, 1250), uneven}) {
    const Histogram h = make_histogram(edges);
    std::vector<double> samples;
    for (int k = 0; k < 20000; ++k) samples.push_back(edges.front() + (edges.back() - edges.front()) * uniform(rng));
    for (std::size_t k = 0; k + 1 < edges.size(); ++k) {  // every edge but the top, and its neighbours
      samples.push_back(edges[k]);
      samples.push_back(std::nextafter(edges[k], edges.back()));
      if (k > 0) samples.push_back(std::nextafter(edges[k], edges.front()));
    }
    samples.push_back(std::nextafter(edges.back(), edges.front()));
    for (double x : samples) {
      const auto expected = static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), x) - edges.begin()) - 1;
      ASSERT_EQ(h.bin_below_top(x), expected) << "x = " << x << ", " << edges.size() << " edges";
    }
  }
}

TEST(MeasureHistogram, WeightsMergeAndRebinAreExact) {
  std::mt19937_64 rng(3);
  std::vector<double> a(700), b(300), w(700);
  for (double& v : a) v = 2.0 * uniform(rng) - 0.2;
  for (double& v : b) v = 2.0 * uniform(rng) + 0.1;
  for (double& v : w) v = 0.5 + uniform(rng);
  const std::vector<double> edges = uniform_bin_edges(0.0, 2.0, 40);

  // Merging two histograms is binning the concatenated samples.
  std::vector<double> ab = a;
  ab.insert(ab.end(), b.begin(), b.end());
  const Histogram m = merge(histogram(a, edges), histogram(b, edges));
  const Histogram all = histogram(ab, edges);
  EXPECT_EQ(m.counts, all.counts);
  EXPECT_EQ(m.underflow, all.underflow);
  EXPECT_EQ(m.overflow, all.overflow);
  EXPECT_THROW((void)merge(m, histogram(a, uniform_bin_edges(0.0, 2.0, 20))),
               std::invalid_argument);

  // Re-binning onto every 4th edge equals binning directly on the coarse edges.
  std::vector<double> coarse;
  for (std::size_t k = 0; k < edges.size(); k += 4) coarse.push_back(edges[k]);
  const Histogram r = rebin(all, coarse);
  const Histogram direct = histogram(ab, coarse);
  EXPECT_EQ(r.counts, direct.counts);
  EXPECT_EQ(r.counted(), all.counted());
  EXPECT_NEAR(integral(r), 1.0, 1e-12);
  // A narrower range moves the outer bins to under/overflow.
  const std::vector<double> narrow{edges[4], edges[10], edges[20]};
  const Histogram rn = rebin(all, narrow);
  double low = all.underflow, high = all.overflow;
  for (std::size_t k = 0; k < 4; ++k) low += all.counts[k];
  for (std::size_t k = 20; k < all.bins(); ++k) high += all.counts[k];
  EXPECT_EQ(rn.underflow, low);
  EXPECT_EQ(rn.overflow, high);
  EXPECT_EQ(rn.counted() + rn.underflow + rn.overflow,
            all.counted() + all.underflow + all.overflow);
  const std::vector<double> not_edges{0.0, 0.33};
  EXPECT_THROW((void)rebin(all, not_edges), std::invalid_argument);

  // Weighted: counts are sums of weights.
  const Histogram hw = histogram(a, edges, w);
  double inside = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k] >= 0.0 && a[k] <= 2.0) inside += w[k];
  EXPECT_NEAR(hw.counted(), inside, 1e-9);
  EXPECT_NEAR(integral(hw), 1.0, 1e-12);
  const std::vector<double> negative{-1.0};
  const std::vector<double> one{0.5};
  EXPECT_THROW((void)histogram(one, edges, negative), std::invalid_argument);
  EXPECT_THROW((void)histogram(a, edges, negative), std::invalid_argument);
}

}  // namespace
}  // namespace wetgran
