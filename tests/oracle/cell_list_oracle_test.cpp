// Oracle test of the cell list (neighbor/cell_list.hpp, find_pairs): for random configurations it
// must return exactly the pairs of an all-pairs O(N^2) search, written here, that takes the minimum
// distance over the Lees-Edwards images (j shifted by (ky offset + kx L1, ky L2, kz L3)) --
// at several image offsets (0, L1/3, close to L1, ...), cell heights, aspect ratios and radii,
// including cells too small for three bins (the all-pairs fallback), and grains crowded against
// the faces normal to 2, and with the grains numbered along 2 as a run renumbers them; and on
// several threads the same list, pair for pair. Lengths in a.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "wetgran/neighbor/cell_list.hpp"

namespace wetgran {
namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

/// Squared distance between i and the nearest Lees-Edwards image of j.
double le_distance2(const Vec3& ri, const Vec3& rj, double L1, double L2, double L3,
                    double offset) {
  double best = std::numeric_limits<double>::infinity();
  for (int ky = -1; ky <= 1; ++ky) {
    const double dy = ri.y - rj.y - ky * L2;
    for (int kx = -2; kx <= 2; ++kx) {  // raw dx - ky offset lies in (-2 L1, 2 L1)
      const double dx = ri.x - rj.x - ky * offset - kx * L1;
      for (int kz = -1; kz <= 1; ++kz) {
        const double dz = ri.z - rj.z - kz * L3;
        best = std::min(best, dx * dx + dy * dy + dz * dz);
      }
    }
  }
  return best;
}

struct Oracle {
  PairSet within;      ///< pairs closer than the radius (by a margin)
  PairSet borderline;  ///< pairs within round-off of the radius: either answer is right
};

Oracle brute_force(const std::vector<Vec3>& r, double L1, double L2, double L3, double offset,
                   double radius) {
  Oracle o;
  const double r2 = radius * radius, margin = 1e-9 * r2;
  for (std::uint32_t a = 0; a < r.size(); ++a)
    for (std::uint32_t b = a + 1; b < r.size(); ++b) {
      const double d2 = le_distance2(r[a], r[b], L1, L2, L3, offset);
      if (std::abs(d2 - r2) <= margin)
        o.borderline.insert({a, b});
      else if (d2 < r2)
        o.within.insert({a, b});
    }
  return o;
}

struct Case {
  double L1, L2, L3, offset, radius;
  int n;
  bool crowd_faces;  ///< put half the grains within one radius of y = 0 or y = L2
  std::string name() const {
    return "L=(" + std::to_string(L1) + "," + std::to_string(L2) + "," + std::to_string(L3) +
           ") offset=" + std::to_string(offset) + " radius=" + std::to_string(radius) +
           " n=" + std::to_string(n) + (crowd_faces ? " crowded" : "");
  }
};

std::vector<Vec3> random_positions(const Case& c, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> r(c.n);
  for (int k = 0; k < c.n; ++k) {
    double y = c.L2 * u(rng);
    if (c.crowd_faces && k % 2 == 0)
      y = k % 4 == 0 ? c.radius * u(rng) : c.L2 - c.radius * u(rng) * (1.0 - 1e-15);
    r[k] = {c.L1 * u(rng), std::min(y, std::nextafter(c.L2, 0.0)), c.L3 * u(rng)};
  }
  // A few grains exactly on the lower faces.
  if (c.n > 3) {
    r[1].y = 0.0;
    r[3].x = 0.0;
    r[3].z = 0.0;
  }
  return r;
}

/// ordered: grains numbered along 2, then 3, then 1, as a run's renumbering leaves them (most
/// neighbour bins then hold only lower or only higher indices).
void check_case(const Case& c, std::uint64_t seed, bool ordered = false) {
  SCOPED_TRACE(c.name() + " seed=" + std::to_string(seed) + (ordered ? " ordered" : ""));
  ASSERT_LT(c.radius, 0.5 * std::min({c.L1, c.L2, c.L3})) << "find_pairs precondition";
  std::vector<Vec3> r = random_positions(c, seed);
  if (ordered)
    std::sort(r.begin(), r.end(), [](const Vec3& p, const Vec3& q) {
      return std::make_tuple(p.y, p.z, p.x) < std::make_tuple(q.y, q.z, q.x);
    });
  LeesEdwardsCell cell(c.L1, c.L2, c.L3);
  cell.set_image_offset(c.offset);
  PairIndices found;
  find_pairs(r, cell, c.radius, found);
  ASSERT_EQ(found.i.size(), found.j.size());

  // Sorted by (i, j), i < j, no duplicates.
  for (std::size_t k = 0; k < found.i.size(); ++k) {
    ASSERT_LT(found.i[k], found.j[k]);
    if (k > 0) {
      ASSERT_LT(std::make_pair(found.i[k - 1], found.j[k - 1]),
                std::make_pair(found.i[k], found.j[k]));
    }
  }
  const Oracle o = brute_force(r, c.L1, c.L2, c.L3, c.offset, c.radius);
  PairSet got;
  for (std::size_t k = 0; k < found.i.size(); ++k)
    if (!o.borderline.count({found.i[k], found.j[k]})) got.insert({found.i[k], found.j[k]});
  std::vector<std::pair<std::uint32_t, std::uint32_t>> missing, extra;
  std::set_difference(o.within.begin(), o.within.end(), got.begin(), got.end(),
                      std::back_inserter(missing));
  std::set_difference(got.begin(), got.end(), o.within.begin(), o.within.end(),
                      std::back_inserter(extra));
  EXPECT_TRUE(missing.empty()) << missing.size() << " pairs missed, first (" << missing[0].first
                               << ", " << missing[0].second << ")";
  EXPECT_TRUE(extra.empty()) << extra.size() << " spurious pairs, first (" << extra[0].first << ", "
                             << extra[0].second << ")";
  EXPECT_GT(o.within.size(), 0u);

  // On several threads (each scans a block of grains) the list is the same, pair for pair,
  // with the blocks cut at equal grain counts, at equal shares of the list's own pairs, or at
  // shares of lists that put every cut at the first or past the last grain.
  const std::vector<std::uint32_t> at_first(found.i.size(), 0u), past_last(7, static_cast<std::uint32_t>(r.size() + 5));
  const std::array<std::span<const std::uint32_t>, 4> cuts = {std::span<const std::uint32_t>{}, found.i, at_first,
                                                               past_last};
  for (int threads : {2, 3})
    for (std::size_t cut = 0; cut < cuts.size(); ++cut) {
      PairIndices threaded;
      find_pairs(r, cell, c.radius, threaded, threads, cuts[cut]);
      EXPECT_EQ(threaded.i, found.i) << threads << " threads, cut " << cut;
      EXPECT_EQ(threaded.j, found.j) << threads << " threads, cut " << cut;
    }
}

TEST(CellListOracle, MatchesBruteForceAtSeveralOffsets) {
  const double L1 = 10.0;
  for (double offset : {0.0, L1 / 3.0, 0.5, 1.1, 4.99, 5.0, 7.3, L1 - 1e-9, L1 - 0.3}) {
    check_case({L1, 10.0, 10.0, offset, 1.1, 700, false}, 1);
    check_case({L1, 10.0, 10.0, offset, 1.1, 700, true}, 2);
  }
}

TEST(CellListOracle, MatchesBruteForceWithGrainsNumberedInSpace) {
  std::uint64_t seed = 50;
  for (double offset : {0.0, 10.0 / 3.0, 9.999}) {
    check_case({10.0, 10.0, 10.0, offset, 1.1, 700, true}, seed++, true);
    check_case({10.0, 7.3, 8.0, offset, 1.25, 500, false}, seed++, true);
  }
}

TEST(CellListOracle, MatchesBruteForceForCellHeightsAndAspectRatios) {
  // L2 not a multiple of the radius, tall, flat, long cells; exactly 3 bins in a direction.
  const Case cases[] = {
      {10.0, 7.3, 8.0, 2.7, 1.1, 500, true},    {6.0, 15.0, 6.0, 2.0, 1.1, 500, true},
      {12.0, 5.0, 8.0, 4.0, 1.1, 450, true},    {20.0, 4.0, 7.0, 6.66, 1.2, 500, true},
      {3.4, 9.0, 9.0, 1.13, 1.1, 300, true},    {9.0, 3.35, 9.0, 3.0, 1.1, 300, true},
      {9.0, 9.0, 3.35, 8.9, 1.1, 300, true},    {3.4, 3.4, 3.4, 1.1, 1.1, 60, true},
      {11.5, 12.5, 6.5, 11.4, 1.1, 900, false}, {8.0, 6.1, 9.3, 0.0, 1.1, 400, true},
  };
  std::uint64_t seed = 10;
  for (const Case& c : cases) check_case(c, seed++);
}

TEST(CellListOracle, MatchesBruteForceForSeveralRadii) {
  std::uint64_t seed = 100;
  for (double radius : {1.0, 1.05, 1.1, 1.25, 1.6, 2.3})
    for (double offset : {0.0, 10.0 / 3.0, 9.999})
      check_case({10.0, 9.0, 11.0, offset, radius, 500, true}, seed++);
}

// Cells too small to hold three bins of size >= radius in some direction: the all-pairs fallback.
TEST(CellListOracle, MatchesBruteForceInTheAllPairsFallback) {
  const Case cases[] = {
      {10.0, 3.0, 10.0, 3.3, 1.1, 300, true},  // ny = 2
      {2.5, 9.0, 9.0, 1.2, 1.1, 200, true},    // nx = 2
      {9.0, 9.0, 2.3, 8.7, 1.1, 200, true},    // nz = 2
      {2.3, 2.3, 2.3, 0.77, 1.1, 20, true},    // everything small
      {6.0, 3.2, 6.0, 5.9, 1.5, 100, true},    // larger radius
  };
  std::uint64_t seed = 200;
  for (const Case& c : cases) check_case(c, seed++);
}

// A grain within one ulp of the top face, y = nextafter(L2, 0) (a legal position in [0, L2)):
// with L2 = 7.3 and radius 1.1 there are 6 rows of width 1.2166666666666666 and
// floor(y / width) rounds to 6, one past the last row. Its neighbours just below it
// (same x) and just above it through the face (x shifted by -offset) are real pairs.
//
// This failed on the engine before commit 9d1deeb: bin_of folded row 6 into row 0, and the
// Lees-Edwards shift `crossing * image_offset()` was then decided from that folded row, so the
// grain was treated as a bottom-row grain and both pairs were missed when offset != 0. (Fixed by
// clamping the bin of an in-range coordinate to count - 1.)
TEST(CellListOracle, GrainWithinAnUlpOfTheTopFace) {
  const double L1 = 10.0, L2 = 7.3, L3 = 10.0, radius = 1.1, offset = 3.0;
  const double y_top = std::nextafter(L2, 0.0);
  ASSERT_LT(y_top, L2);
  std::vector<Vec3> r = {
      {5.0, y_top, 5.0},         // 0: within an ulp of the top face
      {5.0, L2 - 0.5, 5.0},      // 1: directly below it, distance 0.5
      {5.0 - offset, 0.3, 5.0},  // 2: above it through the face (image at x = 5), distance 0.3
      {1.0, 3.0, 1.0},           // 3: far from everything
  };
  LeesEdwardsCell cell(L1, L2, L3);
  cell.set_image_offset(offset);
  PairIndices found;
  find_pairs(r, cell, radius, found);
  PairSet got;
  for (std::size_t k = 0; k < found.i.size(); ++k) got.insert({found.i[k], found.j[k]});
  const Oracle o = brute_force(r, L1, L2, L3, offset, radius);
  ASSERT_TRUE(o.within.count({0, 1}) && o.within.count({0, 2}));
  EXPECT_EQ(got, o.within);
  EXPECT_TRUE(got.count({0, 1})) << "missed the neighbour below";
  EXPECT_TRUE(got.count({0, 2})) << "missed the neighbour across the top face";
}

}  // namespace
}  // namespace wetgran
