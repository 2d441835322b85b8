// Renumbering the grains along the cell-list bins at neighbour-list rebuilds
// (SimulationOptions::spatial_sort, neighbor/spatial_order.hpp) is a relabelling only: matched
// by grain id, a sorted and an unsorted run of the same sheared packing follow the same
// trajectory to round-off (only the order of the force sums differs), carry the same contact
// history, record the same contact and bridge ends, and the servo sees the same sigma_22.
// Wet (P* = 1) and dry, across several rebuilds and Lees-Edwards wraps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>
#include <utility>
#include <vector>

#include "support/test_systems.hpp"
#include "wetgran/engine/packing.hpp"
#include "wetgran/engine/simulation.hpp"

using namespace wetgran;
using wetgran::testing::small_packing;
using wetgran::testing::small_parameters;

namespace {

using Key = std::pair<std::uint32_t, std::uint32_t>;

/// Key of pair k by the ids of its grains, smaller id first.
Key id_key(const Particles& g, const PairStore& p, std::size_t k) {
  const std::uint32_t a = g.id[p.i[k]], b = g.id[p.j[k]];
  return a < b ? Key{a, b} : Key{b, a};
}

/// The stored tangential force acts on grain i; this is the force on the smaller-id grain.
Vec3 force_on_smaller_id(const Particles& g, const PairStore& p, std::size_t k) {
  return g.id[p.i[k]] < g.id[p.j[k]] ? p.tangential_force[k] : -p.tangential_force[k];
}

/// Contact and bridge ends with ids ordered, sorted: comparable between numberings.
std::vector<std::tuple<int, std::uint32_t, std::uint32_t, double, double>> normalised(
    const std::vector<InteractionEnd>& ended) {
  std::vector<std::tuple<int, std::uint32_t, std::uint32_t, double, double>> out;
  for (const InteractionEnd& e : ended)
    out.emplace_back(static_cast<int>(e.kind), std::min(e.i, e.j), std::max(e.i, e.j), e.birth, e.death);
  std::sort(out.begin(), out.end());
  return out;
}

void compare_sorted_and_unsorted(double Pstar) {
  SimulationParameters p = small_parameters(300, Pstar, 0.3);
  p.material.kappa = 2000.0;  // softer grains: a larger time step, more motion per step, more rebuilds
  const Packing& packing = small_packing(300);
  SimulationOptions sort_on, sort_off;
  sort_on.spatial_sort = true;
  sort_off.spatial_sort = false;
  Simulation sorted(p, packing.grains, packing.cell, sort_on);
  Simulation unsorted(p, packing.grains, packing.cell, sort_off);
  sorted.events().enabled = unsorted.events().enabled = true;
  const std::vector<std::uint32_t> ids_at_start = sorted.grains().id;

  const std::size_t N = unsorted.grains().size();
  std::vector<double> y_before(N);
  int wraps = 0;
  for (int s = 0; s < 800; ++s) {
    for (std::size_t a = 0; a < N; ++a) y_before[a] = unsorted.grains().position[a].y;
    sorted.step();
    unsorted.step();
    for (std::size_t a = 0; a < N; ++a)
      wraps += std::abs(unsorted.grains().position[a].y - y_before[a]) > 0.5 * unsorted.cell().L2();
  }
  ASSERT_GT(sorted.verlet_list().builds(), 2) << "must cross neighbour-list rebuilds";
  ASSERT_EQ(sorted.verlet_list().builds(), unsorted.verlet_list().builds());
  EXPECT_GT(wraps, 0) << "should cross Lees-Edwards faces";
  EXPECT_EQ(sorted.verlet_list().lost_history(), 0);
  EXPECT_EQ(unsorted.verlet_list().lost_history(), 0);

  // The unsorted run keeps the packing's numbering; the sorted one was renumbered, and renumbered
  // again at later rebuilds as grains moved between bins.
  std::vector<std::uint32_t> identity(N);
  std::iota(identity.begin(), identity.end(), 0u);
  ASSERT_EQ(unsorted.grains().id, identity);
  EXPECT_NE(sorted.grains().id, identity);
  EXPECT_NE(sorted.grains().id, ids_at_start) << "rebuilds must re-sort";
  std::vector<std::uint32_t> ids = sorted.grains().id;
  std::sort(ids.begin(), ids.end());
  ASSERT_EQ(ids, identity) << "ids must stay a permutation";

  // Grain by grain. Chaotic dynamics amplify the round-off of the reordered sums, but over 800
  // steps (0.8 t0) differences stay near 1e-13 a; a history following the wrong grain, a flipped
  // F_T or a wrong image would show at 1e-4 a and more.
  double worst_position = 0.0, worst_velocity = 0.0, worst_spin = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    const std::uint32_t g = sorted.grains().id[k];
    worst_position = std::max(
        worst_position, norm(sorted.cell().minimum_image(sorted.grains().position[k] - unsorted.grains().position[g])));
    worst_velocity = std::max(worst_velocity, norm(sorted.grains().velocity[k] - unsorted.grains().velocity[g]));
    worst_spin = std::max(worst_spin, norm(sorted.grains().spin[k] - unsorted.grains().spin[g]));
  }
  EXPECT_LT(worst_position, 1e-9) << "Pstar " << Pstar;
  EXPECT_LT(worst_velocity, 1e-9) << "Pstar " << Pstar;
  EXPECT_LT(worst_spin, 1e-8) << "Pstar " << Pstar;  // spins: torques / (m a^2 / 10), ten times larger

  // Pair by pair, by grain ids: the same interactions with the same history.
  std::map<Key, std::size_t> unsorted_pair;
  for (std::size_t k = 0; k < unsorted.pairs().size(); ++k)
    if (unsorted.pairs().flags[k] != 0) unsorted_pair[id_key(unsorted.grains(), unsorted.pairs(), k)] = k;
  std::size_t interacting = 0;
  double worst_ft = 0.0;
  for (std::size_t k = 0; k < sorted.pairs().size(); ++k) {
    if (sorted.pairs().flags[k] == 0) continue;
    ++interacting;
    const auto it = unsorted_pair.find(id_key(sorted.grains(), sorted.pairs(), k));
    if (it == unsorted_pair.end()) {
      ADD_FAILURE() << "an interaction present only in the sorted run";
      continue;
    }
    const std::size_t u = it->second;
    EXPECT_EQ(sorted.pairs().flags[k], unsorted.pairs().flags[u]);
    EXPECT_EQ(sorted.pairs().contact_birth[k], unsorted.pairs().contact_birth[u]);
    if (sorted.pairs().flags[k] & PairFlag::bridged) {
      EXPECT_EQ(sorted.pairs().bridge_birth[k], unsorted.pairs().bridge_birth[u]);
    }
    worst_ft = std::max(worst_ft, norm(force_on_smaller_id(sorted.grains(), sorted.pairs(), k) -
                                       force_on_smaller_id(unsorted.grains(), unsorted.pairs(), u)));
  }
  EXPECT_EQ(interacting, unsorted_pair.size());
  EXPECT_GT(interacting, N);
  // F_T ~ mu a^2 P; K_T ~ 1e3 a P turns the ~1e-13 a of position difference into ~1e-10 of
  // force (3e-11 is observed).
  EXPECT_LT(worst_ft, 1e-9);

  EXPECT_EQ(normalised(sorted.events().ended), normalised(unsorted.events().ended));
  EXPECT_FALSE(sorted.events().ended.empty());

  // The macroscopic state: the servo's cell height and stress (P = 1; sigma_22 ~ 2-3 here, the
  // runs are young). Differences of ~1e-13 P are observed; a wrongly carried history would move
  // sigma_22 by ~1e-3 P and more.
  EXPECT_NEAR(sorted.cell().L2(), unsorted.cell().L2(), 1e-12 * unsorted.cell().L2());
  EXPECT_NEAR(sorted.measured_sigma_22(), unsorted.measured_sigma_22(), 1e-10);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(sorted.virial()[a][b], unsorted.virial()[a][b], 1e-10 * unsorted.cell().volume())
          << "virial " << a << b;
}

/// The gas of random_gas(300) after `steps` steps of compress_isotropically (stopped through its
/// progress call, made every 200 steps).
Packing compressed_for(int steps, bool spatial_sort) {
  SimulationParameters p = small_parameters(300, std::numeric_limits<double>::infinity(), 0.1);
  p.material.kappa = 2000.0;  // as above: more motion per step, more rebuilds
  Packing packing = random_gas(300, 0.3, 1.0, 3);
  struct Stop {};
  int calls = 0;
  try {
    compress_isotropically(
        p, packing, [&](double, double, double) {
          if (++calls * 200 >= steps) throw Stop{};
        },
        CompressionOptions{spatial_sort});
    ADD_FAILURE() << "the compression ended before step " << steps;
  } catch (const Stop&) {
  }
  return packing;
}

}  // namespace

// The compression renumbers its grains too (the gas is in random order): the same compression,
// grain by grain. A wrong image, a history on the wrong pair or a renumbering that loses a
// grain's velocity would show at 1e-4 a and more.
TEST(SpatialSort, CompressionIsTheSameByGrainId) {
  const int steps = 4000;
  const Packing sorted = compressed_for(steps, true), unsorted = compressed_for(steps, false);
  const std::size_t N = unsorted.grains.size();
  std::vector<std::uint32_t> identity(N);
  std::iota(identity.begin(), identity.end(), 0u);
  ASSERT_EQ(unsorted.grains.id, identity);
  ASSERT_NE(sorted.grains.id, identity) << "the compression must renumber";
  double worst_position = 0.0, worst_velocity = 0.0, largest_speed = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    const std::uint32_t g = sorted.grains.id[k];
    worst_position = std::max(worst_position, norm(sorted.cell.minimum_image(sorted.grains.position[k] -
                                                                             unsorted.grains.position[g])));
    worst_velocity = std::max(worst_velocity, norm(sorted.grains.velocity[k] - unsorted.grains.velocity[g]));
    largest_speed = std::max(largest_speed, norm(unsorted.grains.velocity[g]));
  }
  EXPECT_GT(largest_speed, 1e-3) << "the grains must be moving";
  EXPECT_NEAR(sorted.cell.L1(), unsorted.cell.L1(), 1e-12 * unsorted.cell.L1()) << "the servo saw another p";
  EXPECT_LT(worst_position, 1e-9);
  EXPECT_LT(worst_velocity, 1e-9);
}

TEST(SpatialSort, WetRunIsTheSameByGrainId) { compare_sorted_and_unsorted(1.0); }
TEST(SpatialSort, DryRunIsTheSameByGrainId) { compare_sorted_and_unsorted(std::numeric_limits<double>::infinity()); }
