// Oracle tests of the Verlet list (neighbor/verlet_list.hpp): a build holds exactly the pairs of a
// brute-force search at the list radius (range + skin); a rebuild carries the whole history of
// every surviving pair (carry_history), starts new pairs empty, and counts the pairs with history
// that fell out; while needs_rebuild() is false, no pair within the interaction range is missing
// from the list, in a sheared Lees-Edwards cell whose height varies. Lengths in a, times in t0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "wetgran/neighbor/verlet_list.hpp"

namespace wetgran {
namespace {

using Key = std::pair<std::uint32_t, std::uint32_t>;

double le_distance2(const Vec3& ri, const Vec3& rj, const LeesEdwardsCell& c) {
  double best = std::numeric_limits<double>::infinity();
  for (int ky = -1; ky <= 1; ++ky)
    for (int kx = -2; kx <= 2; ++kx)  // raw dx - ky offset lies in (-2 L1, 2 L1)
      for (int kz = -1; kz <= 1; ++kz) {
        const double dx = ri.x - rj.x - ky * c.image_offset() - kx * c.L1();
        const double dy = ri.y - rj.y - ky * c.L2();
        const double dz = ri.z - rj.z - kz * c.L3();
        best = std::min(best, dx * dx + dy * dy + dz * dz);
      }
  return best;
}

/// Whether some Lees-Edwards image of j is closer to i than radius (brute force over the
/// images, with cheap rejections along 2 and 3 first).
bool within(const Vec3& ri, const Vec3& rj, const LeesEdwardsCell& c, double radius) {
  for (int ky = -1; ky <= 1; ++ky) {
    const double dy = ri.y - rj.y - ky * c.L2();
    if (std::abs(dy) >= radius) continue;
    for (int kz = -1; kz <= 1; ++kz) {
      const double dz = ri.z - rj.z - kz * c.L3();
      if (std::abs(dz) >= radius) continue;
      for (int kx = -2; kx <= 2; ++kx) {
        const double dx = ri.x - rj.x - ky * c.image_offset() - kx * c.L1();
        if (dx * dx + dy * dy + dz * dz < radius * radius) return true;
      }
    }
  }
  return false;
}

std::set<Key> pairs_within(const Particles& g, const LeesEdwardsCell& c, double radius) {
  std::set<Key> out;
  for (std::uint32_t a = 0; a < g.size(); ++a)
    for (std::uint32_t b = a + 1; b < g.size(); ++b)
      if (le_distance2(g.position[a], g.position[b], c) < radius * radius) out.insert({a, b});
  return out;
}

std::set<Key> keys(const PairStore& p) {
  std::set<Key> out;
  for (std::size_t k = 0; k < p.size(); ++k) out.insert({p.i[k], p.j[k]});
  return out;
}

Particles random_grains(int n, const LeesEdwardsCell& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles g;
  g.resize(n);
  for (int k = 0; k < n; ++k) g.position[k] = {c.L1() * u(rng), c.L2() * u(rng), c.L3() * u(rng)};
  return g;
}

/// The history a pair carries (everything carry_history must copy).
struct History {
  Vec3 ft;
  double previous_deflection;
  std::uint8_t flags;
  double contact_birth, bridge_birth, normal_elastic, normal_viscous, capillary;
  bool operator==(const History&) const = default;
};
History history_of(const PairStore& p, std::size_t k) {
  return {p.tangential_force[k], p.previous_deflection[k], p.flags[k],          p.contact_birth[k],
          p.bridge_birth[k],     p.normal_elastic[k],      p.normal_viscous[k], p.capillary[k]};
}

TEST(VerletListOracle, BuildFindsExactlyThePairsWithinTheListRadius) {
  std::mt19937_64 rng(4);
  for (double offset : {0.0, 3.0, 8.9999}) {
    LeesEdwardsCell cell(9.0, 7.3, 8.0);
    cell.set_image_offset(offset);
    const Particles g = random_grains(400, cell, rng);
    VerletList list(1.1, 0.15);
    EXPECT_DOUBLE_EQ(list.radius(), 1.25);
    PairStore pairs;
    list.build(g, cell, 0.0, pairs);
    EXPECT_EQ(keys(pairs), pairs_within(g, cell, 1.25)) << "offset " << offset;
    EXPECT_EQ(keys(pairs).size(), pairs.size());  // no duplicates
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      EXPECT_LT(pairs.i[k], pairs.j[k]);
      EXPECT_FALSE(pairs.has_history(k));  // a first build starts every pair empty
    }
    EXPECT_EQ(list.builds(), 1);
    EXPECT_EQ(list.lost_history(), 0);
  }
}

// Rebuild after random moves: surviving pairs keep all their history fields, new pairs start
// empty (the store reuses the arrays of the list before, full of old history), and lost_history
// counts exactly the old pairs with history (flags != 0) that left; on 1, 2 and 3 threads.
void rebuild_carries_history_and_counts_lost_pairs(int threads) {
  SCOPED_TRACE(::testing::Message() << threads << " threads");
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  LeesEdwardsCell cell(9.0, 7.3, 8.0);
  cell.set_image_offset(2.2);
  Particles grains = random_grains(350, cell, rng);
  VerletList list(1.1, 0.1);
  PairStore pairs;
  list.build(grains, cell, 0.0, pairs, threads);

  long expected_lost = 0;
  for (int round = 0; round < 4; ++round) {
    // Give every pair a distinct random history; about a third carry none (flags 0).
    std::map<Key, History> before;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const std::uint8_t flags = static_cast<std::uint8_t>(k % 3 == 0 ? 0 : 1 + k % 3);
      pairs.flags[k] = flags;
      pairs.tangential_force[k] = {g(rng), g(rng), g(rng)};
      pairs.previous_deflection[k] = 1e-3 * u(rng);
      pairs.contact_birth[k] = u(rng);
      pairs.bridge_birth[k] = u(rng);
      pairs.normal_elastic[k] = u(rng);
      pairs.normal_viscous[k] = u(rng);
      pairs.capillary[k] = -u(rng);
      before[{pairs.i[k], pairs.j[k]}] = history_of(pairs, k);
    }
    // Random moves of up to 0.3 a, wrapped (offset advanced too).
    cell.set_shear_rate(0.2);
    cell.advance(0.5);
    for (std::size_t a = 0; a < grains.size(); ++a) {
      grains.position[a] += 0.17 * Vec3{g(rng), g(rng), g(rng)};
      cell.wrap(grains.position[a], grains.velocity[a]);
    }
    list.build(grains, cell, 1.0 + round, pairs, threads);
    const std::set<Key> now = keys(pairs);
    ASSERT_EQ(now, pairs_within(grains, cell, list.radius()));
    std::size_t carried = 0, fresh = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto it = before.find({pairs.i[k], pairs.j[k]});
      if (it != before.end()) {
        EXPECT_EQ(history_of(pairs, k), it->second) << pairs.i[k] << "-" << pairs.j[k];
        ++carried;
      } else {
        EXPECT_EQ(history_of(pairs, k), (History{Vec3{}, 0.0, 0, 0.0, 0.0, 0.0, 0.0, 0.0}));
        ++fresh;
      }
    }
    for (const auto& [key, h] : before)
      if (!now.count(key) && h.flags != 0) ++expected_lost;
    EXPECT_EQ(list.lost_history(), expected_lost) << "round " << round;
    EXPECT_GT(carried, 0u);
    EXPECT_GT(fresh, 0u);
  }
  EXPECT_GT(expected_lost, 0);
  EXPECT_EQ(list.builds(), 5);
}

TEST(VerletListOracle, RebuildCarriesHistoryAndCountsLostPairs) {
  for (int threads : {1, 2, 3}) rebuild_carries_history_and_counts_lost_pairs(threads);
}

// carry_history on hand-made stores: interleaved keys, pairs only in the old list, pairs only in
// the new one, stale history in the new store's arrays; on 1 to 7 threads (ranges of one pair,
// and empty ones), and with an empty new or old list.
TEST(VerletListOracle, CarryHistoryByHand) {
  PairStore old_pairs;
  const std::vector<Key> old_keys = {{0, 1}, {0, 5}, {1, 2}, {2, 3}, {4, 9}, {7, 8}};
  old_pairs.resize(old_keys.size());
  for (std::size_t k = 0; k < old_keys.size(); ++k) {
    old_pairs.i[k] = old_keys[k].first;
    old_pairs.j[k] = old_keys[k].second;
    old_pairs.flags[k] = k == 2 ? 0 : PairFlag::touching;  // (1, 2) carries no history
    old_pairs.tangential_force[k] = {1.0 * k, 2.0, 3.0};
    old_pairs.contact_birth[k] = 10.0 + k;
  }
  const std::vector<Key> new_keys = {{0, 2}, {0, 5}, {1, 3}, {2, 3}, {5, 6}, {7, 8}};
  for (int threads = 1; threads <= 7; ++threads) {
    SCOPED_TRACE(::testing::Message() << threads << " threads");
    PairStore pairs;
    pairs.resize(new_keys.size());
    for (std::size_t k = 0; k < new_keys.size(); ++k) {
      pairs.i[k] = new_keys[k].first;
      pairs.j[k] = new_keys[k].second;
      pairs.flags[k] = PairFlag::touching;  // stale: must be overwritten
      pairs.tangential_force[k] = {-7.0, -7.0, -7.0};
      pairs.capillary[k] = -7.0;
    }
    // Lost with history: (0, 1), (4, 9); (1, 2) is gone but had none.
    EXPECT_EQ(carry_history(old_pairs, pairs, threads), 2u);
    EXPECT_EQ(pairs.tangential_force[1], (Vec3{1.0, 2.0, 3.0}));  // (0, 5) from old index 1
    EXPECT_EQ(pairs.contact_birth[1], 11.0);
    EXPECT_EQ(pairs.tangential_force[3], (Vec3{3.0, 2.0, 3.0}));  // (2, 3) from old index 3
    EXPECT_EQ(pairs.tangential_force[5], (Vec3{5.0, 2.0, 3.0}));  // (7, 8) from old index 5
    EXPECT_EQ(pairs.flags[5], PairFlag::touching);
    for (std::size_t k : {0u, 2u, 4u}) {
      EXPECT_EQ(pairs.flags[k], 0);
      EXPECT_EQ(pairs.tangential_force[k], Vec3{});
      EXPECT_EQ(pairs.capillary[k], 0.0);
    }
    PairStore none;
    EXPECT_EQ(carry_history(old_pairs, none, threads), 5u);  // every old pair with history lost
    EXPECT_EQ(carry_history(none, pairs, threads), 0u);
    for (std::size_t k = 0; k < pairs.size(); ++k) EXPECT_FALSE(pairs.has_history(k));
  }
}

// While needs_rebuild() says no, the list must contain every pair within the interaction range.
// Grains move with the affine shear profile plus random fluctuations, the image offset advances,
// grains wrap through the Lees-Edwards faces, and L2 breathes (2-coordinates rescaled affinely).
// Three regimes, so that each term of the rebuild criterion is the one that matters in one of
// them: fluctuation-dominated, shear-dominated (small fluctuations: only the affine drift term
// gammadot t radius triggers rebuilds in time), dilation-dominated (grains at rest, only L2
// changes).
void follow_sheared_list(double gammadot, double fluctuation, double L2_amplitude, double L2_rate,
                         std::uint64_t seed) {
  SCOPED_TRACE(::testing::Message() << "gammadot " << gammadot << " fluctuation " << fluctuation
                                    << " L2 amplitude " << L2_amplitude);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double range = 1.1, skin = 0.12, dt = 0.01;
  const double L2_0 = 7.3;
  LeesEdwardsCell cell(9.0, L2_0, 8.0);
  cell.set_shear_rate(gammadot);
  cell.set_image_offset(1.0);
  Particles grains = random_grains(300, cell, rng);
  for (std::size_t a = 0; a < grains.size(); ++a)
    grains.velocity[a] = Vec3{gammadot * (grains.position[a].y - 0.5 * L2_0), 0.0, 0.0} +
                         fluctuation * Vec3{g(rng), g(rng), g(rng)};
  VerletList list(range, skin);
  PairStore pairs;
  list.build(grains, cell, 0.0, pairs);
  int checks = 0;
  for (int step = 1; step <= 400; ++step) {
    const double t = step * dt;
    for (std::size_t a = 0; a < grains.size(); ++a) grains.position[a] += dt * grains.velocity[a];
    cell.advance(dt);
    const double L2_old = cell.L2(), L2_new = L2_0 * (1.0 + L2_amplitude * std::sin(L2_rate * t));
    cell.set_L2(L2_new);
    for (std::size_t a = 0; a < grains.size(); ++a) {
      grains.position[a].y *= L2_new / L2_old;
      cell.wrap(grains.position[a], grains.velocity[a]);
    }
    list.track(grains, cell, dt);
    if (list.needs_rebuild(cell, t)) {
      list.build(grains, cell, t, pairs);
      continue;
    }
    std::vector<char> listed(grains.size() * grains.size(), 0);
    for (std::size_t k = 0; k < pairs.size(); ++k)
      listed[pairs.i[k] * grains.size() + pairs.j[k]] = 1;
    for (std::uint32_t a = 0; a < grains.size(); ++a)
      for (std::uint32_t b = a + 1; b < grains.size(); ++b)
        if (within(grains.position[a], grains.position[b], cell, range)) {
          ASSERT_TRUE(listed[a * grains.size() + b])
              << "step " << step << ": pair " << a << "-" << b << " within range but not listed";
        }
    ++checks;
  }
  EXPECT_GT(list.builds(), 5);
  EXPECT_GT(checks, 100);
}

TEST(VerletListOracle, NoInteractingPairMissedBetweenRebuilds) {
  follow_sheared_list(0.5, 0.3, 0.03, 0.5, 21);  // fluctuations dominate
  follow_sheared_list(1.0, 0.01, 0.0, 0.0, 22);  // affine shear drift dominates
  follow_sheared_list(0.0, 0.0, 0.15, 3.0, 23);  // L2 changes only
}

}  // namespace
}  // namespace wetgran
