// Steps that skip the pairs' force parts (F_N^e, F_N^v, F_cap; ForceParts::skip) leave the
// dynamics bit for bit as they are, a recorded step after skipped ones gives every pair the parts
// of always recording, and the readers of the parts refuse a state whose parts are stale.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "support/test_systems.hpp"
#include "wetgran/engine/simulation.hpp"
#include "wetgran/io/checkpoint.hpp"
#include "wetgran/measure/time_series_row.hpp"

using namespace wetgran;
using wetgran::testing::small_packing;
using wetgran::testing::small_parameters;

namespace {

void expect_same_dynamics(const Simulation& a, const Simulation& b, int step) {
  ASSERT_EQ(a.pairs().size(), b.pairs().size()) << "step " << step;
  for (std::size_t g = 0; g < a.grains().size(); ++g) {
    ASSERT_EQ(a.grains().position[g], b.grains().position[g]) << "step " << step << " grain " << g;
    ASSERT_EQ(a.grains().velocity[g], b.grains().velocity[g]) << "step " << step << " grain " << g;
    ASSERT_EQ(a.grains().spin[g], b.grains().spin[g]) << "step " << step << " grain " << g;
  }
  for (std::size_t k = 0; k < a.pairs().size(); ++k) {
    ASSERT_EQ(a.pairs().flags[k], b.pairs().flags[k]) << "step " << step << " pair " << k;
    ASSERT_EQ(a.pairs().tangential_force[k], b.pairs().tangential_force[k]) << "step " << step << " pair " << k;
  }
  ASSERT_EQ(a.cell().L2(), b.cell().L2()) << "step " << step;
}

/// Number of pairs with a force part although they are not in the interaction it belongs to
/// (F_N^e, F_N^v without touching, F_cap without a bridge): what a recorded step after skipped
/// ones relies on, since it writes only the parts of contacts and bridges.
std::size_t parts_without_interaction(const Simulation& sim) {
  const PairStore& pairs = sim.pairs();
  std::size_t n = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const bool touching = pairs.flags[k] & PairFlag::touching, bridged = pairs.flags[k] & PairFlag::bridged;
    n += (!touching && (pairs.normal_elastic[k] != 0.0 || pairs.normal_viscous[k] != 0.0)) ||
         (!bridged && pairs.capillary[k] != 0.0);
  }
  return n;
}

/// Number of pairs whose force parts differ between a and b.
std::size_t differing_parts(const Simulation& a, const Simulation& b) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.pairs().size(); ++k)
    n += a.pairs().normal_elastic[k] != b.pairs().normal_elastic[k] ||
         a.pairs().normal_viscous[k] != b.pairs().normal_viscous[k] ||
         a.pairs().capillary[k] != b.pairs().capillary[k];
  return n;
}

void compare_with_always_recording(double Pstar, int threads) {
  // Sheared under the servo long enough for neighbour-list rebuilds, contacts and bridges
  // forming and ending between two recorded steps.
  SimulationParameters p = small_parameters(300, Pstar, 0.3);
  SimulationOptions options;
  options.threads = threads;
  Simulation always(p, small_packing(300).grains, small_packing(300).cell, options);
  Simulation sometimes(p, small_packing(300).grains, small_packing(300).cell, options);
  const long builds_before = sometimes.verlet_list().builds();
  std::size_t stale_seen = 0;
  for (int s = 1; s <= 600; ++s) {
    const bool record = s % 50 == 0;
    always.step();
    sometimes.step(record ? ForceParts::record : ForceParts::skip);
    expect_same_dynamics(always, sometimes, s);
    ASSERT_EQ(sometimes.force_parts_current(), record) << "step " << s;
    ASSERT_EQ(parts_without_interaction(sometimes), 0u) << "step " << s;
    if (record)
      ASSERT_EQ(differing_parts(always, sometimes), 0u) << "step " << s;
    else
      stale_seen += differing_parts(always, sometimes);
  }
  EXPECT_GT(sometimes.verlet_list().builds(), builds_before + 1);
  EXPECT_GT(stale_seen, 0u) << "skipped steps wrote the parts anyway";
}

}  // namespace

TEST(ForceParts, DrySkippingChangesNoTrajectoryAndARecordedStepRestoresThem) {
  compare_with_always_recording(std::numeric_limits<double>::infinity(), 1);
}
TEST(ForceParts, WetSkippingChangesNoTrajectoryAndARecordedStepRestoresThem) {
  compare_with_always_recording(1.0, 1);
}
TEST(ForceParts, WetOnTwoThreadsSkippingChangesNoTrajectory) { compare_with_always_recording(1.0, 2); }

TEST(ForceParts, ReadersRefuseStaleParts) {
  SimulationParameters p = small_parameters(300, 1.0, 0.3);
  Simulation sim(p, small_packing(300).grains, small_packing(300).cell);
  EXPECT_TRUE(sim.force_parts_current());  // a new simulation has evaluated its forces once
  const auto file = std::filesystem::temp_directory_path() / "wetgran_force_parts_test.bin";
  sim.step(ForceParts::skip);
  EXPECT_THROW((void)observe_row(sim, p.measure), std::logic_error);
  EXPECT_THROW(save_checkpoint(file, Checkpoint{"config", sim.state(), {}, {}, {}, {}}), std::logic_error);
  EXPECT_FALSE(std::filesystem::exists(file));
  sim.step(ForceParts::record);
  EXPECT_NO_THROW((void)observe_row(sim, p.measure));
  save_checkpoint(file, Checkpoint{"config", sim.state(), {}, {}, {}, {}});
  // A resumed simulation takes the checkpoint's parts as its last step's.
  Simulation resumed(p, load_checkpoint(file).state);
  EXPECT_TRUE(resumed.force_parts_current());
  std::filesystem::remove(file);
}
