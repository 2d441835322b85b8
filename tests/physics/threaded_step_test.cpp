// Simulation::step on several threads (two parallel regions, the pair loop's blocks of grains,
// the servo found by every thread from the blocks' sums) against the 1-thread step: the same
// trajectory, cell height and servo rate bit for bit across neighbour-list rebuilds, with and
// without the servo, and on 7 threads, whose pairs' shares cross several blocks; the pair
// loop's split moves with the threads' measured speeds all along (ThreadedPairLoop).
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_systems.hpp"
#include "wetgran/engine/simulation.hpp"

using namespace wetgran;
using wetgran::testing::small_packing;
using wetgran::testing::small_parameters;

namespace {

Simulation sheared(const SimulationParameters& p, int threads, bool servo) {
  SimulationOptions options;
  options.threads = threads;
  options.servo = servo;
  return Simulation(p, small_packing(300).grains, small_packing(300).cell, options);
}

/// The first grain whose get(., a) differs by a bit between the runs, or -1.
template <class Get>
long first_differing(const Simulation& one, const Simulation& many, Get get) {
  for (std::size_t a = 0; a < one.grains().size(); ++a)
    if (!(get(many, a) == get(one, a))) return static_cast<long>(a);
  return -1;
}

void compare_with_one_thread(int threads, bool servo) {
  const SimulationParameters p = small_parameters(300, 1.0, 0.3);
  Simulation one = sheared(p, 1, servo), many = sheared(p, threads, servo);
  for (int s = 0; s < 600; ++s) {
    one.step();
    many.step();
  }
  ASSERT_GT(one.verlet_list().builds(), 2) << "the test must cross neighbour-list rebuilds";
  ASSERT_EQ(one.verlet_list().builds(), many.verlet_list().builds());
  // Each grain's force is summed in the order of the pair loop's walk on any split (PairSplit),
  // and each v_2^2 is rounded so that its sums are exact: nothing depends on the thread count,
  // not even round-off.
  EXPECT_EQ(first_differing(one, many, [](const Simulation& s, std::size_t a) { return s.grains().position[a]; }), -1);
  EXPECT_EQ(first_differing(one, many, [](const Simulation& s, std::size_t a) { return s.grains().velocity[a]; }), -1);
  EXPECT_EQ(first_differing(one, many, [](const Simulation& s, std::size_t a) { return s.grains().spin[a]; }), -1);
  EXPECT_EQ(many.cell().L2(), one.cell().L2());
  EXPECT_EQ(many.cell().image_offset(), one.cell().image_offset());
  if (servo) {
    ASSERT_NE(one.servo_rate(), 0.0) << "the servo must move the cell in this test";
    EXPECT_EQ(many.servo_rate(), one.servo_rate());
    EXPECT_EQ(many.measured_sigma_22(), one.measured_sigma_22());
  } else {
    EXPECT_EQ(many.cell().L2(), small_packing(300).cell.L2());
  }
}

}  // namespace

TEST(ThreadedStep, TwoThreadsFollowTheOneThreadStepWithServo) { compare_with_one_thread(2, true); }
TEST(ThreadedStep, TwoThreadsFollowTheOneThreadStepAtFixedHeight) { compare_with_one_thread(2, false); }
// 300 grains on 7 threads: blocks of ~40 grains, shares crossing several blocks.
TEST(ThreadedStep, SevenThreadsFollowTheOneThreadStep) { compare_with_one_thread(7, true); }

TEST(ThreadedStep, TimersCountEveryPartOfTheStep) {
  // The closing kick runs inside the pair loop's region and is moved from its timer to the
  // integration's: neither may end up negative or empty.
  const SimulationParameters p = small_parameters(300, 1.0, 0.3);
  Simulation sim = sheared(p, 2, true);
  for (int s = 0; s < 300; ++s) sim.step();
  EXPECT_GT(sim.timers().pairs, 0.0);
  EXPECT_GT(sim.timers().integrate, 0.0);
  EXPECT_GT(sim.timers().neighbor, 0.0);
}
