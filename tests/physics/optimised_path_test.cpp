// The product's pair loop (compare-and-subtract images, hoisted parameters, threads)
// against the straightforward reference kept in tests/support: the same trajectories to
// round-off over a few hundred steps, dry and wet, on 1 and 2 threads, across neighbour-list
// rebuilds and Lees-Edwards wraps; and on any thread count and any split of the pairs among
// the threads, the 1-thread loop's bits.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "support/reference_pair_forces.hpp"
#include "support/test_systems.hpp"
#include "wetgran/engine/simulation.hpp"
#include "wetgran/integrate/velocity_verlet.hpp"
#include "wetgran/interact/threaded_pair_loop.hpp"
#include "wetgran/neighbor/verlet_list.hpp"

using namespace wetgran;
using wetgran::testing::small_packing;
using wetgran::testing::small_parameters;

namespace {

/// A fixed-L2 sheared system stepped by hand, so that the pair loop can be swapped.
struct Stepper {
  Particles grains;
  LeesEdwardsCell cell;
  PairStore pairs;
  VerletList verlet;
  InteractionEvents events;
  InteractionModel model;
  double dt;
  long steps = 0;
  int wraps = 0;

  Stepper(const SimulationParameters& p, const Packing& packing)
      : grains(packing.grains), cell(packing.cell), verlet(1.0 + p.capillary.rupture_distance(), p.neighbor.skin),
        model(InteractionModel::from(p.material, p.capillary)), dt(time_step_of(p)) {
    cell.set_shear_rate(p.shear.I);
    for (std::size_t a = 0; a < grains.size(); ++a)
      grains.velocity[a] = Vec3{p.shear.I * (grains.position[a].y - 0.5 * cell.L2()), 0, 0};
    events.enabled = true;
    verlet.build(grains, cell, 0.0, pairs);
  }

  template <class Loop>
  void step(Loop&& loop) {
    kick(grains, 0.5 * dt);
    cell.advance(dt);
    std::vector<double> y(grains.size());
    for (std::size_t a = 0; a < y.size(); ++a) y[a] = grains.position[a].y;
    drift(grains, cell, dt, 1.0);
    for (std::size_t a = 0; a < y.size(); ++a) wraps += std::abs(grains.position[a].y - y[a]) > 0.5 * cell.L2();
    ++steps;
    verlet.track(grains, cell, dt);
    if (verlet.needs_rebuild(cell, steps * dt)) verlet.build(grains, cell, steps * dt, pairs);
    PairLoopInput in{model.contact, model.bridge_rule, dt, steps * dt, 0.0};
    PairLoopResult result;
    std::visit([&](const auto& law) { loop(in, law, *this, result); }, model.capillary);
    kick(grains, 0.5 * dt);
  }
};

void compare(double Pstar, int threads) {
  SimulationParameters p = small_parameters(300, Pstar, 0.3);
  p.material.kappa = 2000.0;  // softer grains: more motion per step, more rebuilds and wraps
  const Packing& packing = small_packing(300);
  Stepper reference(p, packing), product(p, packing);
  ThreadedPairLoop loop(threads);
  for (int s = 0; s < 1500; ++s) {
    reference.step([](const PairLoopInput& in, const auto& law, Stepper& st, PairLoopResult& r) {
      clear_forces(st.grains);
      r = PairLoopResult{};
      reference::reference_pair_forces(in, law, st.cell, st.grains, st.pairs, st.events, r);
    });
    product.step([&](const PairLoopInput& in, const auto& law, Stepper& st, PairLoopResult& r) {
      loop.run(in, law, st.cell, st.grains, st.pairs, st.events, r);
    });
  }
  ASSERT_GT(product.verlet.builds(), 3) << "must cross neighbour-list rebuilds";
  ASSERT_GT(product.wraps, 0) << "must cross Lees-Edwards faces";
  ASSERT_EQ(product.pairs.size(), reference.pairs.size());
  double worst = 0.0;
  for (std::size_t a = 0; a < product.grains.size(); ++a) {
    worst = std::max(worst, norm(product.cell.minimum_image(product.grains.position[a] - reference.grains.position[a])));
    worst = std::max(worst, norm(product.grains.velocity[a] - reference.grains.velocity[a]));
  }
  // Chaotic dynamics amplify round-off by ~e^(t/t_c); after 1500 steps the trajectories must
  // still agree to ~1e-10 a (a wrong image, history or force would show at order 1e-3 and more).
  EXPECT_LT(worst, 1e-9) << "Pstar " << Pstar << ", threads " << threads;
  std::size_t differing_flags = 0;
  for (std::size_t k = 0; k < product.pairs.size(); ++k) differing_flags += product.pairs.flags[k] != reference.pairs.flags[k];
  EXPECT_EQ(differing_flags, 0u);
  EXPECT_EQ(product.events.ended.size(), reference.events.ended.size());
}

/// The state after `steps` steps of the product's loop on `threads` threads whose shares of the
/// pairs are set from `shares` in turn, every 37 steps, and rebalanced every `window` runs in
/// between.
Stepper sheared_with_shares(double Pstar, int threads, const std::vector<std::vector<double>>& shares, int window,
                            int steps) {
  SimulationParameters p = small_parameters(300, Pstar, 0.3);
  p.material.kappa = 2000.0;  // softer grains: more motion per step, more rebuilds and wraps
  Stepper product(p, small_packing(300));
  ThreadedPairLoop loop(threads, window);
  for (int s = 0; s < steps; ++s) {
    if (!shares.empty() && s % 37 == 0) loop.set_shares(shares[static_cast<std::size_t>(s / 37) % shares.size()]);
    product.step([&](const PairLoopInput& in, const auto& law, Stepper& st, PairLoopResult& r) {
      loop.run(in, law, st.cell, st.grains, st.pairs, st.events, r);
    });
  }
  return product;
}

/// Every grain's and pair's state the same, bit for bit.
void expect_same_bits(const Stepper& one, const Stepper& other, const std::string& label) {
  ASSERT_EQ(one.pairs.size(), other.pairs.size()) << label;
  for (std::size_t a = 0; a < one.grains.size(); ++a) {
    ASSERT_EQ(other.grains.position[a], one.grains.position[a]) << "grain " << a << label;
    ASSERT_EQ(other.grains.velocity[a], one.grains.velocity[a]) << "grain " << a << label;
    ASSERT_EQ(other.grains.spin[a], one.grains.spin[a]) << "grain " << a << label;
    ASSERT_EQ(other.grains.force[a], one.grains.force[a]) << "grain " << a << label;
    ASSERT_EQ(other.grains.torque[a], one.grains.torque[a]) << "grain " << a << label;
  }
  for (std::size_t k = 0; k < one.pairs.size(); ++k) {
    ASSERT_EQ(other.pairs.tangential_force[k], one.pairs.tangential_force[k]) << "pair " << k << label;
    ASSERT_EQ(other.pairs.previous_deflection[k], one.pairs.previous_deflection[k]) << "pair " << k << label;
    ASSERT_EQ(other.pairs.flags[k], one.pairs.flags[k]) << "pair " << k << label;
  }
  ASSERT_EQ(other.events.ended.size(), one.events.ended.size()) << label;
}

/// Each grain's force is summed in the order of the pair loop's walk on any split (PairSplit),
/// so every split and thread count gives the 1-thread run's bits.
void expect_any_split_gives_the_one_thread_bits(double Pstar) {
  const int steps = 1500;  // as compare(): enough for rebuilds and wraps
  const Stepper one = sheared_with_shares(Pstar, 1, {}, 1 << 30, steps);
  ASSERT_GT(one.verlet.builds(), 2) << "must cross neighbour-list rebuilds";
  ASSERT_GT(one.wraps, 0) << "must cross Lees-Edwards faces";
  // Halves; cuts anywhere, moving during the run; a thread with a tenth of the pairs; 3 and 5
  // threads, whose grains are touched by up to three threads; the balancing at work every 3 runs.
  const std::vector<std::pair<int, std::vector<std::vector<double>>>> splits = {
      {2, {{0.5, 0.5}}},
      {2, {{0.13, 0.87}, {0.9, 0.1}, {0.61, 0.39}}},
      {3, {{0.2, 0.5, 0.3}, {0.6, 0.1, 0.3}}},
      {5, {{0.1, 0.3, 0.1, 0.3, 0.2}}},
      {2, {}},
  };
  for (const auto& [threads, shares] : splits) {
    const std::string label = ", " + std::to_string(threads) + " threads, " + std::to_string(shares.size()) + " splits";
    const Stepper other = sheared_with_shares(Pstar, threads, shares, shares.empty() ? 3 : 1 << 30, steps);
    ASSERT_NO_FATAL_FAILURE(expect_same_bits(one, other, label));
  }
}

/// A wet system sheared for 200 steps, for single force evaluations by ThreadedPairLoop.
struct ShearedSystem {
  SimulationParameters p = small_parameters(300, 1.0, 0.3);
  Simulation sim{p, small_packing(300).grains, small_packing(300).cell};
  InteractionModel model = InteractionModel::from(p.material, p.capillary);
  PairLoopInput in;
  ShearedSystem() {
    for (int s = 0; s < 200; ++s) sim.step();
    in = PairLoopInput{model.contact, model.bridge_rule, time_step_of(p), sim.time(), 0.0};
  }
  /// The forces of loop on a copy of the grains whose forces hold stale values, which must not
  /// survive.
  void evaluate(ThreadedPairLoop& loop, Particles& grains, PairStore& pairs, PairLoopResult& result) {
    grains = sim.grains();
    pairs = sim.pairs();
    for (Vec3& f : grains.force) f = Vec3{1e9, 1e9, 1e9};
    InteractionEvents events;
    std::visit([&](const auto& law) { loop.run(in, law, sim.cell(), grains, pairs, events, result); }, model.capillary);
  }
};

/// `other`'s forces, torques and virial are `one`'s, bit for bit: each grain's force is summed
/// in the same order on any thread count (PairSplit). A pair left out or a stale force differs
/// by a whole contact force, or by 1e9.
void expect_same_forces(const Particles& one, const PairLoopResult& r1, const Particles& other, const PairLoopResult& r,
                        const std::string& label) {
  for (std::size_t a = 0; a < one.size(); ++a) {
    ASSERT_EQ(other.force[a], one.force[a]) << "grain " << a << label;
    ASSERT_EQ(other.torque[a], one.torque[a]) << "grain " << a << label;
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(r.virial[i][j], r1.virial[i][j]) << label;
}

}  // namespace

TEST(OptimisedPath, DryOneThreadMatchesReference) { compare(std::numeric_limits<double>::infinity(), 1); }
TEST(OptimisedPath, DryTwoThreadsMatchReference) { compare(std::numeric_limits<double>::infinity(), 2); }
TEST(OptimisedPath, WetOneThreadMatchesReference) { compare(1.0, 1); }
TEST(OptimisedPath, WetTwoThreadsMatchReference) { compare(1.0, 2); }

TEST(OptimisedPath, TwoThreadsGiveTheSameRunTwice) {
  // For a given thread count the result is deterministic, bit for bit.
  SimulationParameters p = small_parameters(300, 1.0, 0.3);
  SimulationOptions options;
  options.threads = 2;
  Simulation a(p, small_packing(300).grains, small_packing(300).cell, options);
  Simulation b(p, small_packing(300).grains, small_packing(300).cell, options);
  for (int s = 0; s < 400; ++s) {
    a.step();
    b.step();
  }
  for (std::size_t g = 0; g < a.grains().size(); ++g) ASSERT_EQ(a.grains().position[g], b.grains().position[g]);
}

TEST(OptimisedPath, ThreadsNotGrantedByOpenMPLeaveNoPairOut) {
  // A 2-thread loop inside an active parallel region (nesting off) gets a team of one: it must
  // still compute every pair and clear every force, like the 1-thread loop.
  ShearedSystem system;
  Particles one, starved;
  PairStore pairs_one, pairs_starved;
  PairLoopResult r1, r2;
  ThreadedPairLoop loop1(1), loop2(2);
  system.evaluate(loop1, one, pairs_one, r1);
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    system.evaluate(loop2, starved, pairs_starved, r2);
  }
  omp_set_max_active_levels(levels);
  // Bit for bit, though the team of one runs the loop's deferring instance: the arithmetic that
  // a compiler may fuse differently in two instances is out of line (add_pair_virials).
  ASSERT_NO_FATAL_FAILURE(expect_same_forces(one, r1, starved, r2, ", a team of one"));
}

TEST(OptimisedPath, EachThreadsTimeInThePairLoopAddsUp) {
  // Every thread of the team times its chunk and its wait, and the times add up over runs; the
  // 1-thread loop keeps none.
  ShearedSystem system;
  Particles grains;
  PairStore pairs;
  PairLoopResult result;
  ThreadedPairLoop loop1(1), loop2(2);
  system.evaluate(loop1, grains, pairs, result);
  EXPECT_TRUE(loop1.thread_times().empty());
  system.evaluate(loop2, grains, pairs, result);
  const auto once = loop2.thread_times();
  ASSERT_EQ(once.size(), 2u);
  for (const auto& t : once) {
    EXPECT_GT(t.pairs, 0.0);
    EXPECT_GE(t.wait, 0.0);
  }
  for (int k = 0; k < 3; ++k) system.evaluate(loop2, grains, pairs, result);
  const auto four = loop2.thread_times();
  ASSERT_EQ(four.size(), 2u);
  for (std::size_t u = 0; u < 2; ++u) {
    EXPECT_GT(four[u].pairs, once[u].pairs) << "thread " << u;
    EXPECT_GE(four[u].wait, once[u].wait) << "thread " << u;
  }
}

TEST(OptimisedPath, AnyThreadCountGivesTheOneThreadForcesBitForBit) {
  // Each thread's shares on later blocks' grains are added by their owners, after their own:
  // with 3 and 5 threads, shares cross more than one block.
  ShearedSystem system;
  Particles one;
  PairStore pairs_one;
  PairLoopResult r1;
  ThreadedPairLoop loop1(1);
  system.evaluate(loop1, one, pairs_one, r1);
  for (int threads : {2, 3, 5}) {
    Particles many;
    PairStore pairs_many;
    PairLoopResult r;
    ThreadedPairLoop loop(threads);
    system.evaluate(loop, many, pairs_many, r);
    ASSERT_NO_FATAL_FAILURE(expect_same_forces(one, r1, many, r, ", threads " + std::to_string(threads)));
    EXPECT_EQ(r.largest_deflection, r1.largest_deflection);
    for (std::size_t k = 0; k < pairs_one.size(); ++k) {
      ASSERT_EQ(pairs_many.flags[k], pairs_one.flags[k]) << "pair " << k;
      ASSERT_EQ(pairs_many.tangential_force[k], pairs_one.tangential_force[k]) << "pair " << k;
    }
  }
}

TEST(OptimisedPath, AnySplitOfTheWetPairsGivesTheOneThreadBits) { expect_any_split_gives_the_one_thread_bits(1.0); }
TEST(OptimisedPath, AnySplitOfTheDryPairsGivesTheOneThreadBits) {
  expect_any_split_gives_the_one_thread_bits(std::numeric_limits<double>::infinity());
}
