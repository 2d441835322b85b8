// Spec tests of the renumbering of grains along the cell-list bins (neighbor/spatial_order.hpp):
// spatial_order is a permutation that sorts the grains by bin (direction 2 slowest, then 3, then
// 1 fastest; stable within a bin), renumber_grains carries every grain's data and every pair's
// history with the grains' ids, and the pair loop gives the same physics on the renumbered state:
// the same forces and torques on each grain (by id) to round-off, and, pair by pair, the same
// contact forces bit for bit (a pair whose ends swapped sees d, n, V and F_T negated, and each of
// those negations is exact in floating point).
// Units: a = 1, m = 1, P = 1; forces a^2 P, lengths a, times t0.
#include "wetgran/neighbor/spatial_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <utility>
#include <variant>
#include <vector>

#include "support/test_systems.hpp"
#include "wetgran/engine/interaction_model.hpp"
#include "wetgran/engine/simulation.hpp"
#include "wetgran/integrate/velocity_verlet.hpp"
#include "wetgran/interact/pair_forces.hpp"
#include "wetgran/neighbor/verlet_list.hpp"

namespace wetgran {
namespace {

using wetgran::testing::small_packing;
using wetgran::testing::small_parameters;

bool is_permutation_of_indices(const std::vector<std::uint32_t>& order, std::size_t n) {
  if (order.size() != n) return false;
  std::vector<int> seen(n, 0);
  for (std::uint32_t o : order) {
    if (o >= n || seen[o]++) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// spatial_order

// A 10 x 10 x 10 cell with bin width 2: 5 bins of width 2 along each direction, bin index
// (b2 * 5 + b3) * 5 + b1. The expected order is worked out by hand below.
TEST(SpatialOrder, OrdersGrainsByBinWithDirectionTwoSlowestAndOneFastest) {
  const LeesEdwardsCell cell(10.0, 10.0, 10.0);
  const std::vector<Vec3> position = {
      {1.0, 1.0, 1.0},    // 0: bins (0,0,0) -> 0
      {9.5, 0.5, 0.5},    // 1: (4,0,0) -> 4
      {0.5, 0.5, 3.0},    // 2: (0,0,1) -> 5: one step along 3 outranks four along 1
      {0.5, 3.0, 0.5},    // 3: (0,1,0) -> 25: one step along 2 outranks everything along 3
      {2.0, 0.0, 0.0},    // 4: (1,0,0) -> 1: a grain on a bin face belongs to the upper bin
      {1.5, 0.2, 1.9},    // 5: bin 0, after grain 0 (stable within a bin)
      {5.0, 9.99, 9.99},  // 6: (2,4,4) -> 122, the last bin row
      {0.1, 1.99, 0.1},   // 7: bin 0, after 0 and 5
      {3.9, 0.1, 9.0},    // 8: (1,0,4) -> 21, before grain 3 in bin 25
      {0.0, 2.0, 0.0},    // 9: (0,1,0) -> 25, after grain 3
  };
  const std::vector<std::uint32_t> expected = {0, 5, 7, 4, 1, 2, 8, 3, 9, 6};
  EXPECT_EQ(spatial_order(position, cell, 2.0), expected);
}

// Bins are at least bin_width wide: L / floor(L / width). With L1 = 10 and width 3 there are
// 3 bins of width 10/3 along 1, so x = 3.2 is still in bin 0 (it would be bin 1 with width 3)
// and x = 3.4 in bin 1.
TEST(SpatialOrder, BinsAreStretchedToFillTheCell) {
  const LeesEdwardsCell cell(10.0, 10.0, 10.0);
  const std::vector<Vec3> position = {{3.4, 0.5, 0.5}, {3.2, 0.5, 0.5}, {9.9, 0.5, 0.5}, {6.6, 0.5, 0.5}};
  // Bins along 1: 3.4 -> 1, 3.2 -> 0, 9.9 -> 2, 6.6 -> 1 (6.6 < 20/3).
  const std::vector<std::uint32_t> expected = {1, 0, 3, 2};
  EXPECT_EQ(spatial_order(position, cell, 3.0), expected);
}

// A cell thinner than the bin width along 2 has a single bin there: the order is then set by
// directions 3 and 1 alone, whatever the 2-coordinates.
TEST(SpatialOrder, ThinDirectionHasOneBin) {
  const LeesEdwardsCell cell(10.0, 1.5, 10.0);
  const std::vector<Vec3> position = {{5.0, 1.4, 5.0}, {5.0, 0.1, 5.0}, {1.0, 1.4, 5.0}, {5.0, 0.7, 1.0}};
  // Bins (b1, b3): (2,2), (2,2), (0,2), (2,0) -> 12, 12, 10, 2.
  const std::vector<std::uint32_t> expected = {3, 2, 0, 1};
  EXPECT_EQ(spatial_order(position, cell, 2.0), expected);
}

// Many random grains in a non-cubic cell: every index once, and the bins (computed here from
// the rule: width L / floor(L / w) per direction, index (b2 n3 + b3) n1 + b1) never decrease
// along the order; within a bin the original indices increase (stable sort).
TEST(SpatialOrder, IsAPermutationSortedByBin) {
  const LeesEdwardsCell cell(7.3, 11.1, 5.9);
  const double width = 1.2;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> position(2000);
  for (Vec3& r : position) r = Vec3{u(rng) * cell.L1(), u(rng) * cell.L2(), u(rng) * cell.L3()};
  const std::vector<std::uint32_t> order = spatial_order(position, cell, width);
  ASSERT_TRUE(is_permutation_of_indices(order, position.size()));

  const int n1 = static_cast<int>(cell.L1() / width), n2 = static_cast<int>(cell.L2() / width),
            n3 = static_cast<int>(cell.L3() / width);  // 6, 9, 4
  const auto bin = [&](const Vec3& r) {
    const int b1 = static_cast<int>(r.x / (cell.L1() / n1)), b2 = static_cast<int>(r.y / (cell.L2() / n2)),
              b3 = static_cast<int>(r.z / (cell.L3() / n3));
    return (b2 * n3 + b3) * n1 + b1;
  };
  for (std::size_t k = 1; k < order.size(); ++k) {
    const int before = bin(position[order[k - 1]]), here = bin(position[order[k]]);
    ASSERT_LE(before, here) << "at rank " << k;
    if (before == here) {
      ASSERT_LT(order[k - 1], order[k]) << "stable within a bin, rank " << k;
    }
  }
  // The sort is not trivial: most grains move.
  std::size_t moved = 0;
  for (std::size_t k = 0; k < order.size(); ++k) moved += order[k] != k;
  EXPECT_GT(moved, order.size() / 2);
}

// ---------------------------------------------------------------------------------------------
// renumber_grains on a hand-made store

/// Five grains with distinct data and non-trivial ids, six pairs with distinct history.
struct HandMadeSystem {
  Particles grains;
  PairStore pairs;

  HandMadeSystem() {
    grains.resize(5);
    for (std::uint32_t a = 0; a < 5; ++a) {
      const double s = a + 1.0;
      grains.position[a] = Vec3{s, 2 * s, 3 * s};
      grains.velocity[a] = Vec3{-s, 0.5 * s, 0.25 * s};
      grains.spin[a] = Vec3{0.1 * s, -0.2 * s, 0.3 * s};
      grains.force[a] = Vec3{10 * s, 11 * s, 12 * s};
      grains.torque[a] = Vec3{-10 * s, -11 * s, -12 * s};
      grains.id[a] = 100 + 7 * a;  // ids already differ from indices (an earlier renumbering)
    }
    const std::vector<std::pair<std::uint32_t, std::uint32_t>> ij = {{0, 1}, {0, 3}, {1, 2}, {1, 4}, {2, 3}, {3, 4}};
    const std::uint8_t flags[] = {PairFlag::touching, PairFlag::bridged, PairFlag::touching | PairFlag::bridged, 0,
                                  PairFlag::touching, PairFlag::touching | PairFlag::bridged};
    pairs.resize(ij.size());
    for (std::size_t k = 0; k < ij.size(); ++k) {
      const double s = k + 1.0;
      pairs.i[k] = ij[k].first;
      pairs.j[k] = ij[k].second;
      pairs.tangential_force[k] = Vec3{s, -(s + 1), 0.5 * s};
      pairs.previous_deflection[k] = 1e-3 * s;
      pairs.flags[k] = flags[k];
      pairs.contact_birth[k] = 10 + s;
      pairs.bridge_birth[k] = 20 + s;
      pairs.normal_elastic[k] = 30 + s;
      pairs.normal_viscous[k] = 40 + s;
      pairs.capillary[k] = -(50 + s);
    }
  }
};

/// Key of a pair by the ids of its grains, smaller id first.
std::pair<std::uint32_t, std::uint32_t> id_key(const Particles& g, const PairStore& p, std::size_t k) {
  const std::uint32_t a = g.id[p.i[k]], b = g.id[p.j[k]];
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

/// The stored tangential force acts on grain i; this is the force on the smaller-id grain.
Vec3 force_on_smaller_id(const Particles& g, const PairStore& p, std::size_t k) {
  return g.id[p.i[k]] < g.id[p.j[k]] ? p.tangential_force[k] : -p.tangential_force[k];
}

/// Every pair of `after` is the pair of `before` with the same grain ids, history included, and
/// the tangential force acts on the same grain; the store is sorted by (i, j) with i < j.
/// Returns the number of pairs whose ends were exchanged.
std::size_t expect_pairs_follow_ids(const Particles& grains_before, const PairStore& before,
                                    const Particles& grains_after, const PairStore& after) {
  EXPECT_EQ(after.size(), before.size());
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> old_of;
  for (std::size_t k = 0; k < before.size(); ++k) old_of[id_key(grains_before, before, k)] = k;
  std::size_t swapped = 0;
  for (std::size_t k = 0; k < after.size(); ++k) {
    EXPECT_LT(after.i[k], after.j[k]) << "pair " << k;
    if (k > 0) {
      EXPECT_LT(std::make_pair(after.i[k - 1], after.j[k - 1]), std::make_pair(after.i[k], after.j[k]))
          << "store sorted by (i, j) at " << k;
    }
    const auto it = old_of.find(id_key(grains_after, after, k));
    if (it == old_of.end()) {
      ADD_FAILURE() << "pair " << k << " joins grains that were not a pair";
      continue;
    }
    const std::size_t o = it->second;
    EXPECT_EQ(after.flags[k], before.flags[o]);
    EXPECT_EQ(after.previous_deflection[k], before.previous_deflection[o]);
    EXPECT_EQ(after.contact_birth[k], before.contact_birth[o]);
    EXPECT_EQ(after.bridge_birth[k], before.bridge_birth[o]);
    EXPECT_EQ(after.normal_elastic[k], before.normal_elastic[o]);
    EXPECT_EQ(after.normal_viscous[k], before.normal_viscous[o]);
    EXPECT_EQ(after.capillary[k], before.capillary[o]);
    EXPECT_EQ(force_on_smaller_id(grains_after, after, k), force_on_smaller_id(grains_before, before, o))
        << "the tangential force must keep acting on the same grain, pair " << k;
    swapped += grains_after.id[after.i[k]] != grains_before.id[before.i[o]];
  }
  return swapped;
}

TEST(RenumberGrains, GrainDataMovesToTheNewIndex) {
  const HandMadeSystem before;
  HandMadeSystem after;
  const std::vector<std::uint32_t> order = {4, 2, 0, 3, 1};  // order[new] = old
  const std::vector<std::uint32_t> new_index = renumber_grains(order, after.grains, after.pairs);
  const std::vector<std::uint32_t> expected_new_index = {2, 4, 1, 3, 0};  // the inverse of order
  ASSERT_EQ(new_index, expected_new_index);
  for (std::size_t old = 0; old < 5; ++old) {
    const std::size_t k = new_index[old];
    EXPECT_EQ(after.grains.position[k], before.grains.position[old]);
    EXPECT_EQ(after.grains.velocity[k], before.grains.velocity[old]);
    EXPECT_EQ(after.grains.spin[k], before.grains.spin[old]);
    EXPECT_EQ(after.grains.force[k], before.grains.force[old]);
    EXPECT_EQ(after.grains.torque[k], before.grains.torque[old]);
    EXPECT_EQ(after.grains.id[k], before.grains.id[old]);
  }
}

// The pairs, worked out by hand with new_index = {2, 4, 1, 3, 0}:
//   old (0,1) -> (2,4)   old (0,3) -> (2,3)   old (2,3) -> (1,3)       ends kept
//   old (1,2) -> (4,1) = (1,4)   old (1,4) -> (4,0) = (0,4)   old (3,4) -> (3,0) = (0,3)   swapped
// sorted: (0,3) (0,4) (1,3) (1,4) (2,3) (2,4) = old pairs 5, 3, 4, 2, 1, 0; old pairs 2, 3, 5
// have their ends swapped, so their stored F_T (on the new i, the old j) is reversed.
TEST(RenumberGrains, PairsFollowTheirGrainsAndSwappedEndsReverseTheTangentialForce) {
  const HandMadeSystem before;
  HandMadeSystem after;
  renumber_grains({4, 2, 0, 3, 1}, after.grains, after.pairs);
  const std::vector<std::uint32_t> i = {0, 0, 1, 1, 2, 2}, j = {3, 4, 3, 4, 3, 4};
  EXPECT_EQ(after.pairs.i, i);
  EXPECT_EQ(after.pairs.j, j);
  const std::size_t old_of_new[] = {5, 3, 4, 2, 1, 0};
  const bool swapped[] = {true, true, false, true, false, false};
  for (std::size_t k = 0; k < 6; ++k) {
    const std::size_t o = old_of_new[k];
    const Vec3 expected = swapped[k] ? -before.pairs.tangential_force[o] : before.pairs.tangential_force[o];
    EXPECT_EQ(after.pairs.tangential_force[k], expected) << "new pair " << k;
    EXPECT_EQ(after.pairs.previous_deflection[k], before.pairs.previous_deflection[o]);
    EXPECT_EQ(after.pairs.flags[k], before.pairs.flags[o]);
  }
  EXPECT_EQ(expect_pairs_follow_ids(before.grains, before.pairs, after.grains, after.pairs), 3u);
}

// Renumbering by a permutation and then by its inverse restores the store exactly: swapping the
// ends twice negates the tangential force twice (exact).
TEST(RenumberGrains, InversePermutationRestoresTheStore) {
  const HandMadeSystem before;
  HandMadeSystem after;
  const std::vector<std::uint32_t> inverse = renumber_grains({4, 2, 0, 3, 1}, after.grains, after.pairs);
  renumber_grains(inverse, after.grains, after.pairs);  // order[new] = old: the first map's inverse
  EXPECT_EQ(after.grains.id, before.grains.id);
  EXPECT_EQ(after.grains.position, before.grains.position);
  EXPECT_EQ(after.pairs.i, before.pairs.i);
  EXPECT_EQ(after.pairs.j, before.pairs.j);
  EXPECT_EQ(after.pairs.tangential_force, before.pairs.tangential_force);
  EXPECT_EQ(after.pairs.capillary, before.pairs.capillary);
}

// ---------------------------------------------------------------------------------------------
// The pair loop on a renumbered sheared packing

/// A sheared packing after `steps` steps, its grains in a random order (ids = indices) kept by
/// the run (spatial_sort off), so that the spatial order is far from the identity and many pairs
/// with tangential history swap ends. (compress_isotropically leaves its grains in bin order.)
SimulationState sheared_state(const SimulationParameters& p, int steps) {
  Particles grains = small_packing(300).grains;
  std::vector<std::uint32_t> shuffled(grains.size());
  std::iota(shuffled.begin(), shuffled.end(), 0u);
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(5));
  PairStore no_pairs;
  renumber_grains(shuffled, grains, no_pairs);
  std::iota(grains.id.begin(), grains.id.end(), 0u);
  SimulationOptions options;
  options.spatial_sort = false;
  Simulation sim(p, grains, small_packing(300).cell, options);
  for (int s = 0; s < steps; ++s) sim.step();
  return sim.state();
}

struct Evaluation {
  Particles grains;
  PairStore pairs;
  PairLoopResult result;
  InteractionEvents events;
};

Evaluation evaluate(const SimulationParameters& p, const SimulationState& s, Particles grains, PairStore pairs) {
  const InteractionModel model = InteractionModel::from(p.material, p.capillary);
  // A non-zero dilation rate (the servo's) so that the affine correction of v_i - v_j is exercised.
  const PairLoopInput in{model.contact, model.bridge_rule, time_step_of(p), (s.steps + 1) * time_step_of(p),
                         s.servo_rate / s.cell.L2()};
  Evaluation e{std::move(grains), std::move(pairs), {}, {}};
  e.events.enabled = true;
  clear_forces(e.grains);
  std::visit([&](const auto& law) { compute_pair_forces(in, law, s.cell, e.grains, e.pairs, e.events, e.result); },
             model.capillary);
  return e;
}

void check_pair_loop_invariance(double Pstar) {
  const SimulationParameters p = small_parameters(300, Pstar, 0.3);
  const SimulationState s = sheared_state(p, 300);
  ASSERT_EQ(s.grains.id[0], 0u);
  ASSERT_EQ(s.grains.id[299], 299u);  // original numbering

  std::size_t with_history = 0;
  for (std::size_t k = 0; k < s.pairs.size(); ++k) with_history += norm2(s.pairs.tangential_force[k]) > 0.0;
  ASSERT_GT(with_history, 100u) << "contacts must carry tangential history";

  const VerletList verlet(InteractionModel::from(p.material, p.capillary).range(), p.neighbor.skin);
  const std::vector<std::uint32_t> order = spatial_order(s.grains.position, s.cell, verlet.radius());
  ASSERT_TRUE(is_permutation_of_indices(order, s.grains.size()));
  Particles sorted_grains = s.grains;
  PairStore sorted_pairs = s.pairs;
  const std::vector<std::uint32_t> new_index = renumber_grains(order, sorted_grains, sorted_pairs);
  // The history travelled with the ids, and many contacts with history swapped ends.
  const std::size_t swapped = expect_pairs_follow_ids(s.grains, s.pairs, sorted_grains, sorted_pairs);
  EXPECT_GT(swapped, with_history / 10);

  const Evaluation original = evaluate(p, s, s.grains, s.pairs);
  const Evaluation sorted = evaluate(p, s, sorted_grains, sorted_pairs);

  // Per grain: the same contributions summed in another order (round-off only). Forces per
  // contact are ~ a^2 P (1 + F0); a grain has ~6 of them.
  const double scale = 1.0 + p.capillary.F0();
  double worst_force = 0.0, worst_torque = 0.0;
  for (std::size_t a = 0; a < s.grains.size(); ++a) {
    const std::size_t k = new_index[a];
    ASSERT_EQ(sorted.grains.id[k], original.grains.id[a]);
    worst_force = std::max(worst_force, norm(sorted.grains.force[k] - original.grains.force[a]));
    worst_torque = std::max(worst_torque, norm(sorted.grains.torque[k] - original.grains.torque[a]));
  }
  EXPECT_LT(worst_force, 1e-12 * scale);
  EXPECT_LT(worst_torque, 1e-12 * scale);

  // Per pair: every operand of the law is exactly negated or unchanged when the ends swap, so
  // each pair's new history and forces are the same bits (F_T on the same grain).
  const std::size_t swapped_again = expect_pairs_follow_ids(original.grains, original.pairs, sorted.grains, sorted.pairs);
  EXPECT_EQ(swapped_again, swapped);

  // The virial: f_a d_b of a swapped pair is (-f_a)(-d_b), the same bits; only the order of the
  // sum over pairs changes: round-off of a sum of ~1e3 terms (a few 1e-16 of the trace is observed).
  const double virial_scale = std::abs(original.result.virial[0][0]) + std::abs(original.result.virial[1][1]) +
                              std::abs(original.result.virial[2][2]);
  ASSERT_GT(virial_scale, 0.0);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(sorted.result.virial[a][b], original.result.virial[a][b], 1e-14 * virial_scale)
          << "virial " << a << b;
  EXPECT_EQ(sorted.result.largest_deflection, original.result.largest_deflection);
  EXPECT_EQ(sorted.events.ended.size(), original.events.ended.size());

  // What Simulation::rebuild_neighbors does next: rebuild the Verlet list on the renumbered
  // grains. No pair with history may be lost.
  VerletList rebuilt(verlet);
  PairStore rebuilt_pairs = sorted_pairs;
  rebuilt.build(sorted_grains, s.cell, 0.0, rebuilt_pairs);
  EXPECT_EQ(rebuilt.lost_history(), 0);
  const Evaluation after_rebuild = evaluate(p, s, sorted_grains, rebuilt_pairs);
  double worst_after_rebuild = 0.0;
  for (std::size_t a = 0; a < s.grains.size(); ++a)
    worst_after_rebuild = std::max(worst_after_rebuild,
                                   norm(after_rebuild.grains.force[new_index[a]] - original.grains.force[a]));
  EXPECT_LT(worst_after_rebuild, 1e-12 * scale);
}

TEST(RenumberGrains, WetShearedPackingHasTheSameForcesByGrainId) { check_pair_loop_invariance(1.0); }
TEST(RenumberGrains, DryShearedPackingHasTheSameForcesByGrainId) {
  check_pair_loop_invariance(std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace wetgran
