// The profile, coordination, cluster and force-distribution observers, and the observer set's
// checkpoint blob, on scripted states with answers written in the test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numeric>
#include <vector>

#include "wetgran/engine/simulation.hpp"
#include "wetgran/io/binary_file.hpp"
#include "wetgran/io/observer_state.hpp"
#include "wetgran/measure/observer_set.hpp"
#include "support/random_grains.hpp"

namespace wetgran {
namespace {

constexpr double dt = 0.01;

SimulationParameters scripted_parameters(std::size_t N) {
  SimulationParameters p;
  p.system.N = static_cast<int>(N);
  p.time_step.dt = dt;
  p.shear.I = 0.5;
  p.shear.strain = 1.0;
  p.shear.transient = 0.0;
  p.output.every = 0.05;
  return p;
}

Simulation scripted(const SimulationParameters& p, Particles grains, LeesEdwardsCell cell, PairStore pairs,
                    long steps = 0, int threads = 1) {
  cell.set_shear_rate(p.shear.I);
  SimulationState s;
  s.tracking.displacement.resize(grains.size());
  s.grains = std::move(grains);
  s.cell = cell;
  s.pairs = std::move(pairs);
  s.steps = steps;
  SimulationOptions options{false};
  options.threads = threads;
  return Simulation(p, std::move(s), options);
}

/// Pairs (2k, 2k+1) far apart from each other in a 12^3 cell, pair k along x with gap gaps[k].
struct PairsAlongX {
  Particles grains;
  PairStore pairs;
};
PairsAlongX pairs_along_x(const std::vector<double>& gaps) {
  PairsAlongX s;
  s.grains.resize(2 * gaps.size());
  s.pairs.resize(gaps.size());
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    const double x = 1.0, y = 1.0 + 3.0 * static_cast<double>(k % 4), z = 1.0 + 3.0 * static_cast<double>(k / 4);
    s.grains.position[2 * k] = {x, y, z};
    s.grains.position[2 * k + 1] = {x + 1.0 + gaps[k], y, z};
    s.pairs.i[k] = static_cast<std::uint32_t>(2 * k);
    s.pairs.j[k] = static_cast<std::uint32_t>(2 * k + 1);
  }
  return s;
}

TEST(ObserverScripted, CoordinationCurveAndNearNeighbourRatio) {
  // Gaps -0.01 (a contact), 0.029 (bridged), 0.08 (not bridged), 0.15, 0.3 (beyond the grid).
  PairsAlongX s = pairs_along_x({-0.01, 0.029, 0.08, 0.15, 0.3});
  s.pairs.flags = {PairFlag::touching | PairFlag::bridged, PairFlag::bridged, 0, 0, 0};
  SimulationParameters p = scripted_parameters(s.grains.size());
  const Simulation sim = scripted(p, s.grains, LeesEdwardsCell(12.0, 12.0, 12.0), s.pairs);
  CoordinationObserver o(0.1, SteadyWindowRule::fixed(0.0));
  std::vector<double> row;
  o.sample(sim, 0, row);
  const double N = 10.0;
  ASSERT_EQ(row.size(), 2u);
  EXPECT_DOUBLE_EQ(row[0], 2.0 * 3.0 / N) << "z(D0): gaps -0.01, 0.029, 0.08 are <= D0 = 0.1";
  // z_d / (z(D0) - z_c) = (2/N) / (6/N - 2/N): one of the two near neighbours is bridged.
  EXPECT_DOUBLE_EQ(row[1], 0.5);
  const CoordinationResult r = o.result(0);
  ASSERT_EQ(r.h.size(), 41u);
  const auto z_at = [&](double h) {
    for (std::size_t k = 0; k < r.h.size(); ++k)
      if (std::abs(r.h[k] - h) < 1e-12) return r.z[k].mean;
    ADD_FAILURE() << "no grid point " << h;
    return 0.0;
  };
  EXPECT_DOUBLE_EQ(z_at(0.0), 0.2);
  EXPECT_DOUBLE_EQ(z_at(0.025), 0.2);
  EXPECT_DOUBLE_EQ(z_at(0.03), 0.4);
  EXPECT_DOUBLE_EQ(z_at(0.1), 0.6);
  EXPECT_DOUBLE_EQ(z_at(0.2), 0.8) << "0.3 is beyond the grid";
}

TEST(ObserverScripted, CoordinationSearchOnTheRunsThreadsFindsTheOneThreadGaps) {
  // 900 grains at random in a 12^3 cell: the search of radius 1.2 has 10 bins a side, and its
  // 2-thread path splits the grains into two blocks whose lists are joined.
  const LeesEdwardsCell cell(12.0, 12.0, 12.0);
  const Particles grains = testing::random_moving_grains(900, cell, 7);
  const SimulationParameters p = scripted_parameters(grains.size());
  std::vector<std::vector<double>> rows;
  std::vector<CoordinationResult> results;
  for (int threads : {1, 2}) {
    const Simulation sim = scripted(p, grains, cell, PairStore{}, 0, threads);
    ASSERT_EQ(sim.threads(), threads);
    CoordinationObserver o(0.1, SteadyWindowRule::fixed(0.0));
    rows.emplace_back();
    o.sample(sim, 0, rows.back());
    results.push_back(o.result(0));
  }
  EXPECT_EQ(rows[0], rows[1]);
  ASSERT_EQ(results[0].z.size(), results[1].z.size());
  for (std::size_t k = 0; k < results[0].z.size(); ++k)
    EXPECT_EQ(results[0].z[k].mean, results[1].z[k].mean) << "h = " << results[0].h[k];
  // Not an empty curve: grains placed at random overlap, ~2.2 neighbours each at gap <= 0 and
  // ~3.8 at gap <= 0.2 a (number density 900 / 12^3 times the volumes of spheres of radius 1, 1.2).
  EXPECT_GT(results[0].z.front().mean, 0.0);
  EXPECT_GT(results[0].z.back().mean, results[0].z.front().mean);
}

TEST(ObserverScripted, ClustersOfOldBridges) {
  // A chain 0-1-2 (bridges 1.5 and 0.2 strain old), a pair 3-4 (0.05 old), grain 5 alone (its
  // pair with 4 is not bridged). gammadot = 0.5, time = 10 t0.
  SimulationParameters p = scripted_parameters(6);
  Particles g;
  g.resize(6);
  for (std::size_t a = 0; a < 6; ++a) g.position[a] = {1.0 + 0.95 * static_cast<double>(a), 1.0, 1.0};
  PairStore pairs;
  pairs.resize(4);
  pairs.i = {0, 1, 3, 4};
  pairs.j = {1, 2, 4, 5};
  pairs.flags = {PairFlag::bridged, PairFlag::bridged, PairFlag::bridged, PairFlag::touching};
  const double time = 1000 * dt;
  pairs.bridge_birth = {time - 1.5 / 0.5, time - 0.2 / 0.5, time - 0.05 / 0.5, 0.0};
  const Simulation sim = scripted(p, g, LeesEdwardsCell(8.0, 8.0, 8.0), pairs, 1000);
  ClusterObserver o(0.5, SteadyWindowRule::fixed(0.0));
  o.sample(sim, 0);
  const ClusterResult r = o.result(0);
  ASSERT_EQ(r.tau_cl.size(), 13u);
  for (std::size_t k = 0; k < r.tau_cl.size(); ++k) {
    const double tau = r.tau_cl[k];
    // Sizes: {3, 2, 1} below 0.05, {3, 1, 1, 1} up to 0.2, {2, 1, 1, 1, 1} up to 1.5, all 1 beyond.
    const double want = tau <= 0.05 ? (9.0 + 4.0 + 1.0) / 6.0
                        : tau <= 0.2 ? (9.0 + 3.0) / 6.0
                        : tau <= 1.5 ? (4.0 + 4.0) / 6.0
                                     : 1.0;
    EXPECT_NEAR(r.mass_averaged_size[k].mean, want, 1e-12) << "tau_cl " << tau;
    EXPECT_EQ(r.percolating[k], 0.0);
  }
}

TEST(ObserverScripted, ForcePdfsNormalisedBySampleMeanAndByF0) {
  // Contacts with F_N 1 and 3, a distant pair with F_N = F_cap = -0.4: <F_N> = 3.6 / 3 = 1.2.
  PairsAlongX s = pairs_along_x({-0.01, -0.02, 0.05});
  s.pairs.flags = {PairFlag::touching | PairFlag::bridged, PairFlag::touching | PairFlag::bridged, PairFlag::bridged};
  s.pairs.normal_elastic = {1.5, 3.0, 0.0};
  s.pairs.normal_viscous = {0.5, 0.5, 0.0};
  s.pairs.capillary = {-1.0, -0.5, -0.4};
  SimulationParameters p = scripted_parameters(s.grains.size());
  const Simulation sim = scripted(p, s.grains, LeesEdwardsCell(12.0, 12.0, 12.0), s.pairs);
  ForceDistributionObserver o(1.0, SteadyWindowRule::fixed(0.0));
  o.sample(sim, 0);
  const ForceDistributions d = o.result(0);
  EXPECT_EQ(d.samples, 1);
  EXPECT_DOUBLE_EQ(d.F_N_mean, 1.2);
  EXPECT_DOUBLE_EQ(d.F_Ne_mean, 2.25);
  const auto find = [&](const std::string& name) -> const Histogram& {
    for (std::size_t h = 0; h < d.names.size(); ++h)
      if (d.names[h] == name) return d.histograms[h];
    throw std::runtime_error("no pdf " + name);
  };
  const auto count_at = [](const Histogram& h, double x) {
    for (std::size_t b = 0; b < h.bins(); ++b)
      if (x >= h.edges[b] && x < h.edges[b + 1]) return h.counts[b];
    return -1.0;
  };
  EXPECT_EQ(find("normal_all_by_mean").counted(), 3.0);
  EXPECT_EQ(count_at(find("normal_all_by_mean"), 1.0 / 1.2), 1.0);
  EXPECT_EQ(count_at(find("normal_contact_by_mean"), 3.0 / 1.2), 1.0);
  EXPECT_EQ(find("normal_contact_by_mean").counted(), 2.0);
  EXPECT_EQ(count_at(find("normal_distant_by_mean"), -0.4 / 1.2), 1.0);
  EXPECT_EQ(count_at(find("normal_distant_by_F0"), -0.4), 1.0);
  EXPECT_EQ(count_at(find("normal_all_by_F0"), 3.0), 1.0);
  EXPECT_EQ(count_at(find("normal_elastic_by_mean"), 1.5 / 2.25), 1.0);
  EXPECT_EQ(count_at(find("normal_elastic_by_mean"), 3.0 / 2.25), 1.0);
  const std::vector<double> pdf = find("normal_all_by_mean").pdf();
  double integral = 0.0;
  for (std::size_t b = 0; b < pdf.size(); ++b) integral += pdf[b] * find("normal_all_by_mean").width(b);
  EXPECT_NEAR(integral, 1.0, 1e-12);

  ForceDistributionObserver dry(0.0, SteadyWindowRule::fixed(0.0));
  EXPECT_EQ(dry.names(), (std::vector<std::string>{"normal_all_by_mean", "normal_contact_by_mean",
                                                   "normal_elastic_by_mean"}))
      << "dry: no F0, no distant interactions";
}

TEST(ObserverScripted, ProfilesOfARigidTranslation) {
  // Every grain moves at the same velocity and none crosses a face normal to 2 (centres in
  // [0.5, 5.5] of L2 = 6), so no part carries an image's velocity: v^s is uniform and
  // Delta = 1 - 1/n^2 exactly (localization.hpp), here with n = 10 slices. Two samples.
  SimulationParameters p = scripted_parameters(44);
  Particles g;
  g.resize(44);
  for (std::size_t a = 0; a < 44; ++a) {
    g.position[a] = {0.5 + 1.1 * static_cast<double>(a % 5), 0.5 + 0.5 * static_cast<double>(a % 11),
                     0.5 + 1.1 * static_cast<double>(a / 9)};
    g.velocity[a] = {0.7, 0.0, 0.0};
  }
  const Simulation sim = scripted(p, g, LeesEdwardsCell(6.0, 6.0, 6.0), PairStore{});
  ProfileObserver o(10, 0.1, SteadyWindowRule::fixed(0.0));
  std::vector<double> row;
  o.sample(sim, 0, row);
  o.sample(sim, 1, row);
  ASSERT_EQ(row.size(), 2u);
  EXPECT_NEAR(row[0], 1.0 - 1e-2, 1e-12);
  const ProfileResult r = o.result(0, p.shear.I);
  EXPECT_EQ(r.samples, 2u);
  EXPECT_DOUBLE_EQ(r.L2_mean, 6.0);
  double phi = 0.0;
  for (std::size_t s = 0; s < 10; ++s) {
    phi += r.solid_fraction[s].mean / 10.0;
    EXPECT_NEAR(r.velocity[s].mean, 0.7, 1e-12) << "slice " << s;
  }
  EXPECT_NEAR(phi, 44.0 * M_PI / 6.0 / 216.0, 1e-12) << "the slices hold every grain's volume";
  EXPECT_NEAR(r.Delta_of_mean, 0.99, 1e-12);
  EXPECT_EQ(r.instants.size(), 1u) << "strain 0 only: instants every 0.1 strain";
}

TEST(ObserverScripted, ProfileSlicesAtTheFacesCarryTheImageVelocity) {
  // gammadot = 0.5, L2 = 6: grain 0 at x_2 = 0.2 moves with the flow, v_1 = 0.5 (0.2 - 3) = -1.4;
  // its part below x_2 = 0 is its image's, above the top face, moving at -1.4 + 0.5 * 6 = 1.6.
  // Grain 1 in the middle. (slice_profiles alone would give the top slices -1.4.)
  LeesEdwardsCell cell(6.0, 6.0, 6.0);
  cell.set_shear_rate(0.5);
  Particles g;
  g.resize(2);
  g.position[0] = {1.0, 0.2, 1.0};
  g.velocity[0] = {-1.4, 0.0, 0.0};
  g.position[1] = {3.0, 3.0, 3.0};
  g.velocity[1] = {0.0, 0.0, 0.0};
  const SliceProfiles s = lees_edwards_slice_profiles(g, cell, 100);
  int bottom = 0, top = 0;
  for (std::size_t k = 0; k < 100; ++k) {
    if (!(s.solid_fraction[k] > 0.0)) continue;
    if (s.centre(k) < 1.0) {
      EXPECT_NEAR(s.velocity[k], -1.4, 1e-12) << "slice " << k;
      ++bottom;
    } else if (s.centre(k) > 5.0) {
      EXPECT_NEAR(s.velocity[k], 1.6, 1e-12) << "slice " << k;
      ++top;
    }
  }
  EXPECT_EQ(bottom, 12);  // [0, 0.7): 11.67 slices of 0.06
  EXPECT_EQ(top, 5);      // [5.7, 6)
}

TEST(ObserverScripted, CheckpointBlobRestoresEveryAccumulator) {
  PairsAlongX s = pairs_along_x({-0.01, 0.03, 0.08});
  s.pairs.flags = {PairFlag::touching | PairFlag::bridged, PairFlag::bridged, 0};
  s.pairs.normal_elastic = {1.0, 0.0, 0.0};
  s.pairs.capillary = {-1.0, -0.5, 0.0};
  SimulationParameters p = scripted_parameters(s.grains.size());
  p.shear.transient_auto = true;
  ObserverSet a(p);
  std::vector<InteractionEnd> ended;
  for (long r = 0; r < 4; ++r) {
    const Simulation sim = scripted(p, s.grains, LeesEdwardsCell(12.0, 12.0, 12.0), s.pairs, 10 * r);
    ended = {{InteractionEnd::contact, 0, 1, 0.0, 0.1 * static_cast<double>(r)}};
    (void)a.sample(sim, r, ended);
  }
  const std::vector<char> blob = save_observer_state(a);
  ObserverSet b(p);
  load_observer_state(blob, b);
  EXPECT_EQ(save_observer_state(b), blob);
  // Bitwise (the sparse cell has empty slices, whose NaN velocities compare unequal as numbers).
  const auto& va = a.profiles->accumulators().steady.values;
  const auto& vb = b.profiles->accumulators().steady.values;
  ASSERT_EQ(va.size(), vb.size());
  EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0);
  EXPECT_EQ(b.lifetimes->accumulators().blocks.size(), a.lifetimes->accumulators().blocks.size());
  EXPECT_EQ(b.distributions->accumulators().sums.blocks, a.distributions->accumulators().sums.blocks);

  // Refused: truncated, other flags, other window rule.
  EXPECT_THROW(load_observer_state(std::span(blob).first(blob.size() - 1), b), BinaryFileError);
  SimulationParameters other = p;
  other.measure.clusters = false;
  ObserverSet c(other);
  EXPECT_THROW(load_observer_state(blob, c), BinaryFileError);
  other = p;
  other.shear.transient_auto = false;
  ObserverSet d(other);
  EXPECT_THROW(load_observer_state(blob, d), BinaryFileError);
  EXPECT_THROW(load_observer_state(std::vector<char>{}, d), BinaryFileError);
}

}  // namespace
}  // namespace wetgran
