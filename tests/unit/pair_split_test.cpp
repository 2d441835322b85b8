// PairSplit and balanced_shares: the cuts fall on whole blocks of the pair loop's walk near the
// asked shares, each thread's pairs touch no earlier thread's grains, and the balance moves the
// shares toward equal times.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "wetgran/interact/pair_split.hpp"

using namespace wetgran;

namespace {

/// n_pairs pairs among n_grains grains, sorted by (i, j), j > i, as the Verlet list keeps them.
PairStore random_pairs(std::size_t n_grains, std::size_t n_pairs, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::uint32_t> grain(0, static_cast<std::uint32_t>(n_grains - 1));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> keys;
  while (keys.size() < n_pairs) {
    const std::uint32_t a = grain(rng), b = grain(rng);
    if (a != b) keys.emplace_back(std::min(a, b), std::max(a, b));
    if (keys.size() == n_pairs) {
      std::sort(keys.begin(), keys.end());
      keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    }
  }
  PairStore pairs;
  pairs.resize(keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k) {
    pairs.i[k] = keys[k].first;
    pairs.j[k] = keys[k].second;
  }
  return pairs;
}

}  // namespace

TEST(PairSplit, CutsFallOnWholeBlocksOfTheWalkNearTheShares) {
  const PairStore pairs = random_pairs(4000, 40000, 1);
  const std::size_t n = pairs.size(), block = pair_walk_block(n);
  ASSERT_EQ(block % ContactBatch::capacity, 0u);
  ASSERT_LE(block, n / 32) << "cuts finer than 1/32 of the list";
  const std::vector<double> shares = {0.13, 0.5, 0.37};
  PairSplit split;
  split.plan(pairs, 4000, shares);
  ASSERT_EQ(split.threads(), 3u);
  EXPECT_EQ(split.cut(0), 0u);
  EXPECT_EQ(split.cut(3), n);
  double cumulative = 0.0;
  for (std::size_t t = 1; t < 3; ++t) {
    cumulative += shares[t - 1];
    EXPECT_EQ(split.cut(t) % block, 0u) << "cut " << t;
    EXPECT_LE(std::abs(static_cast<double>(split.cut(t)) - cumulative * static_cast<double>(n)), 0.5 * block) << "cut " << t;
    EXPECT_LE(split.cut(t - 1), split.cut(t));
  }
}

TEST(PairSplit, NoThreadsPairTouchesAnEarlierBlock) {
  // The owner of a grain adds its own shares first, then the earlier threads' deferred ones:
  // a later thread must never reach back into an earlier block.
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const PairStore pairs = random_pairs(1000, 6000 + 777 * seed, seed);
    for (const std::vector<double>& shares :
         {std::vector<double>{0.5, 0.5}, {0.05, 0.95}, {0.9, 0.1}, {0.2, 0.3, 0.1, 0.4}}) {
      PairSplit split;
      split.plan(pairs, 1000, shares);
      EXPECT_EQ(split.block(0), 0u);
      EXPECT_EQ(split.block(split.threads()), 1000u);
      for (std::size_t t = 0; t < split.threads(); ++t) {
        EXPECT_LE(split.block(t), split.block(t + 1));
        for (std::size_t k = split.cut(t); k < split.cut(t + 1); ++k) {
          ASSERT_GE(pairs.i[k], split.block(t)) << "thread " << t << ", pair " << k;
          ASSERT_GT(pairs.j[k], pairs.i[k]);
        }
        // Its block starts at its first pair's i: the grains below are the earlier threads'.
        if (split.cut(t) < pairs.size() && split.cut(t) < split.cut(t + 1)) {
          EXPECT_EQ(split.block(t), pairs.i[split.cut(t)]) << "thread " << t;
        }
      }
    }
  }
}

TEST(PairSplit, AListShorterThanABlockGoesToOneThread) {
  // 300 pairs, blocks of 512: half of the list rounds to no block at all.
  const PairStore pairs = random_pairs(100, 300, 7);
  ASSERT_GT(pair_walk_block(pairs.size()), pairs.size());
  PairSplit split;
  split.plan(pairs, 100, {0.5, 0.5});
  EXPECT_EQ(split.cut(1), 0u);
  EXPECT_EQ(split.cut(2), pairs.size());
  EXPECT_EQ(split.block(1), pairs.i[0]);
  EXPECT_EQ(split.block(2), 100u);
}

TEST(BalancedShares, MoveHalfWayTowardEqualTimes) {
  // Equal speeds keep equal shares.
  const std::vector<double> equal = balanced_shares({0.5, 0.5}, {1000, 1000}, {2.0, 2.0});
  EXPECT_DOUBLE_EQ(equal[0], 0.5);
  EXPECT_DOUBLE_EQ(equal[1], 0.5);
  // Thread 1 twice as fast: equal times at 1/3 and 2/3; half way there from 1/2.
  const std::vector<double> faster = balanced_shares({0.5, 0.5}, {1000, 1000}, {2.0, 1.0});
  EXPECT_NEAR(faster[0], 0.5 * (0.5 + 1.0 / 3.0), 1e-15);
  EXPECT_NEAR(faster[1], 0.5 * (0.5 + 2.0 / 3.0), 1e-15);
  // Repeated on times that follow the shares, the shares settle where the times are equal.
  std::vector<double> shares = {0.5, 0.5};
  const double speed[2] = {1.0, 3.0};
  for (int window = 0; window < 60; ++window) {
    const std::vector<double> pairs = {1e4 * shares[0], 1e4 * shares[1]};
    shares = balanced_shares(shares, pairs, {pairs[0] / speed[0], pairs[1] / speed[1]});
  }
  EXPECT_NEAR(shares[0], 0.25, 1e-9);
  EXPECT_NEAR(shares[0] / speed[0], shares[1] / speed[1], 1e-9);
}

TEST(BalancedShares, KeepEveryThreadSomeWorkAndIgnoreEmptyWindows) {
  // Thread 0 at 1/19 000 of thread 1's speed: half way would be 0.025; the floor of a tenth of
  // an equal share (0.05) holds it, the shares still adding up to 1.
  const std::vector<double> lopsided = balanced_shares({0.05, 0.95}, {50, 9500}, {100.0, 1.0});
  EXPECT_NEAR(lopsided[0], 0.05 / (0.05 + 0.5 * (0.95 + 1.0)), 1e-4);
  EXPECT_NEAR(lopsided[0] + lopsided[1], 1.0, 1e-15);
  // No time or no pairs measured for a thread (a short list, a team OpenMP did not grant): as
  // they were.
  EXPECT_EQ(balanced_shares({0.3, 0.7}, {100, 200}, {0.0, 1.0}), (std::vector<double>{0.3, 0.7}));
  EXPECT_EQ(balanced_shares({0.3, 0.7}, {0, 200}, {1.0, 1.0}), (std::vector<double>{0.3, 0.7}));
  EXPECT_EQ(balanced_shares({1.0}, {100}, {1.0}), (std::vector<double>{1.0}));
}
