// A checkpointed and resumed simulation continues bit for bit like an uninterrupted one, on 1
// thread and on 2 (whose step cuts the grains into blocks by the pair list, which the checkpoint
// holds, and sums the servo's v_2^2 over them).
#include <gtest/gtest.h>

#include <filesystem>

#include "support/test_systems.hpp"
#include "wetgran/engine/simulation.hpp"
#include "wetgran/io/checkpoint.hpp"

using namespace wetgran;
using wetgran::testing::small_packing;
using wetgran::testing::small_parameters;

namespace {

void resume_continues_bitwise(int threads) {
  SimulationParameters p = small_parameters(250, 1.0, 0.3);
  const Packing& packing = small_packing(250);
  SimulationOptions options;
  options.threads = threads;
  Simulation straight(p, packing.grains, packing.cell, options);
  Simulation first(p, packing.grains, packing.cell, options);
  for (int s = 0; s < 1500; ++s) {
    straight.step();
    first.step();
  }
  const auto file = std::filesystem::temp_directory_path() / "wetgran_resume_test.bin";
  save_checkpoint(file, Checkpoint{"config", first.state(), {}, {"a"}, {1.0}, {}});
  Checkpoint c = load_checkpoint(file);
  std::filesystem::remove(file);
  Simulation resumed(p, std::move(c.state), options);
  for (int s = 0; s < 1500; ++s) {
    straight.step();
    resumed.step();
  }
  ASSERT_GT(straight.verlet_list().builds(), 3) << "the test must cross neighbour-list rebuilds";
  ASSERT_EQ(straight.grains().size(), resumed.grains().size());
  for (std::size_t a = 0; a < straight.grains().size(); ++a) {
    EXPECT_EQ(straight.grains().position[a], resumed.grains().position[a]) << "grain " << a;
    EXPECT_EQ(straight.grains().velocity[a], resumed.grains().velocity[a]) << "grain " << a;
    EXPECT_EQ(straight.grains().spin[a], resumed.grains().spin[a]) << "grain " << a;
  }
  EXPECT_EQ(straight.cell().L2(), resumed.cell().L2());
  EXPECT_EQ(straight.cell().image_offset(), resumed.cell().image_offset());
  EXPECT_EQ(straight.pairs().tangential_force, resumed.pairs().tangential_force);
}

}  // namespace

TEST(Resume, CheckpointedRunContinuesBitwise) { resume_continues_bitwise(1); }
TEST(Resume, CheckpointedRunOnTwoThreadsContinuesBitwise) { resume_continues_bitwise(2); }
