// Micro-benchmarks of the per-grain passes of a step, outside the pair loop: the half kick, the
// servo's sum of v_2^2, the drift and the displacement tracking of the Verlet list, on 1 and 2
// threads (docs/performance.md). N = 4000 grains (second argument 10: within one core's L2 here)
// or 32 000 (20: the large workload's size, whose arrays do not fit) in shear flow with velocity
// fluctuations, forces and torques of the order of a contact's. Items are grains.
//   build-native/wetgran_bench --benchmark_filter=Pass
#include <benchmark/benchmark.h>

#include <random>

#include "dense_configuration.hpp"
#include "wetgran/integrate/velocity_verlet.hpp"
#include "wetgran/neighbor/verlet_list.hpp"
#include "wetgran/state/grain_blocks.hpp"

using namespace wetgran;
using wetgran::bench::Configuration;

namespace {

constexpr double dt = 1e-3, shear_rate = 0.1;

/// 4 cells^3 grains.
Configuration moving_grains(const benchmark::State& state) {
  Configuration c = wetgran::bench::dense_configuration(static_cast<int>(state.range(1)));
  c.cell.set_shear_rate(shear_rate);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> u(0.0, 0.01), f(0.0, 1.0);
  for (std::size_t a = 0; a < c.grains.size(); ++a) {
    c.grains.velocity[a] = Vec3{shear_rate * (c.grains.position[a].y - 0.5 * c.cell.L2()) + u(rng), u(rng), u(rng)};
    c.grains.spin[a] = Vec3{u(rng), u(rng), u(rng)};
    c.grains.force[a] = Vec3{f(rng), f(rng), f(rng)};
    c.grains.torque[a] = 0.1 * Vec3{f(rng), f(rng), f(rng)};
  }
  return c;
}

void items(benchmark::State& state, const Configuration& c) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * c.grains.size()));
}

int threads_of(const benchmark::State& state) { return static_cast<int>(state.range(0)); }

// Kicks alternate in sign so that the velocities stay where they are.
void BM_PassKick(benchmark::State& state) {
  Configuration c = moving_grains(state);
  double h = 0.5 * dt;
  for (auto _ : state) {
    kick(c.grains, h, threads_of(state));
    h = -h;
    benchmark::DoNotOptimize(c.grains.velocity.data());
  }
  items(state, c);
}
BENCHMARK(BM_PassKick)->ArgsProduct({{1, 2}, {10, 20}})->UseRealTime();

void BM_PassSumV2Squared(benchmark::State& state) {
  const Configuration c = moving_grains(state);
  for (auto _ : state) {
    const double sum = sum_over_blocks(c.grains.size(), threads_of(state),
                                       [&](std::size_t a0, std::size_t a1) { return sum_v2_squared(c.grains, a0, a1); });
    benchmark::DoNotOptimize(sum);
  }
  items(state, c);
}
BENCHMARK(BM_PassSumV2Squared)->ArgsProduct({{1, 2}, {10, 20}})->UseRealTime();

// The kick and the v_2^2 sum of a step on several threads: two loops in one region, each
// thread on its block (Simulation::step_on_threads).
void BM_PassKickThenSumV2Squared(benchmark::State& state) {
  Configuration c = moving_grains(state);
  double h = 0.5 * dt;
  for (auto _ : state) {
    const double sum = sum_over_blocks(c.grains.size(), threads_of(state), [&](std::size_t a0, std::size_t a1) {
      kick_block(c.grains, h, a0, a1);
      return sum_v2_squared(c.grains, a0, a1);
    });
    h = -h;
    benchmark::DoNotOptimize(sum);
  }
  items(state, c);
}
BENCHMARK(BM_PassKickThenSumV2Squared)->ArgsProduct({{1, 2}, {10, 20}})->UseRealTime();

// Drift forward and back: the grains stay in place (wraps included, where a grain is at a face).
void BM_PassDrift(benchmark::State& state) {
  Configuration c = moving_grains(state);
  double step = dt;
  for (auto _ : state) {
    drift(c.grains, c.cell, step, 1.0, threads_of(state));
    step = -step;
    benchmark::DoNotOptimize(c.grains.position.data());
  }
  items(state, c);
}
BENCHMARK(BM_PassDrift)->ArgsProduct({{1, 2}, {10, 20}})->UseRealTime();

void BM_PassTrack(benchmark::State& state) {
  Configuration c = moving_grains(state);
  VerletList verlet(1.0, 0.1);
  PairStore pairs;
  verlet.build(c.grains, c.cell, 0.0, pairs);
  for (auto _ : state) {
    const double largest = verlet.track(c.grains, c.cell, dt, threads_of(state));
    benchmark::DoNotOptimize(largest);
  }
  items(state, c);
}
BENCHMARK(BM_PassTrack)->ArgsProduct({{1, 2}, {10, 20}})->UseRealTime();

void BM_PassDriftAndTrack(benchmark::State& state) {  // one after the other, as in a step
  Configuration c = moving_grains(state);
  VerletList verlet(1.0, 0.1);
  PairStore pairs;
  verlet.build(c.grains, c.cell, 0.0, pairs);
  double step = dt;
  for (auto _ : state) {
    drift(c.grains, c.cell, step, 1.0, threads_of(state));
    const double largest = verlet.track(c.grains, c.cell, dt, threads_of(state));
    step = -step;
    benchmark::DoNotOptimize(largest);
  }
  items(state, c);
}
BENCHMARK(BM_PassDriftAndTrack)->ArgsProduct({{1, 2}, {10, 20}})->UseRealTime();

}  // namespace
