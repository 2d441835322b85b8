// The standard workloads of docs/performance.md (dry, wet, large), timed the way a user runs
// them: the whole step (neighbour search, forces, integration, servo) plus every observer of the
// default [measure] at the default interval, as `wetgran run` samples them, from a steady sheared
// state. Prints one JSON line.
//   wetgran_workload --workload dry|wet|large [--steps 20000] [--threads 1] [--cache DIR] [--skin 0.1]
//                    [--trace FILE]
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <vector>

#include "wetgran/engine/packing.hpp"
#include "wetgran/engine/simulation.hpp"
#include "wetgran/io/checkpoint.hpp"
#include "wetgran/measure/observer_set.hpp"

using namespace wetgran;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"wetgran workload benchmark"};
  std::string workload = "dry";
  long steps = 20000;
  int threads = 1;
  double warmup_strain = 3.0;
  std::string cache = "bench-cache";
  double skin = SimulationParameters{}.neighbor.skin;
  std::string trace_path;
  app.add_option("--workload", workload, "dry | wet | large")->check(CLI::IsMember({"dry", "wet", "large"}));
  app.add_option("--steps", steps, "timed steps");
  app.add_option("--threads", threads, "threads");
  app.add_option("--warmup-strain", warmup_strain, "shear strain before timing (from the packing)");
  app.add_option("--cache", cache, "directory of the prepared steady states");
  app.add_option("--skin", skin, "Verlet skin in a, for the timed steps (the steady state is prepared at the default)")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--trace", trace_path,
                 "write one line per timed step to this file: step, its wall time in us (the step alone, not the "
                 "observers' sample after it), 1 if the observers sampled it, then per "
                 "thread (2 or more threads) its time in the pair loop and its wait at the barrier after it, in us "
                 "(what a window's means hide; the speed printed then includes the trace's own cost)");
  CLI11_PARSE(app, argc, argv);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> trace(nullptr, &std::fclose);
  if (!trace_path.empty()) {
    trace.reset(std::fopen(trace_path.c_str(), "w"));
    if (!trace) {
      fmt::print(stderr, "--trace: cannot write {}\n", trace_path);
      return 1;
    }
  }

  SimulationParameters p;
  p.system.N = workload == "large" ? 32000 : 4000;
  p.capillary.Pstar = workload == "dry" ? std::numeric_limits<double>::infinity() : 1.0;
  p.shear.I = 0.1;
  fs::create_directories(cache);
  const fs::path steady = fs::path(cache) / fmt::format("steady_{}_{}.bin", workload, p.system.N);
  SimulationState state;
  if (fs::exists(steady)) {
    state = load_checkpoint(steady).state;
  } else {
    const fs::path packing_file = fs::path(cache) / fmt::format("packing_{}.bin", p.system.N);
    Packing packing;
    if (fs::exists(packing_file)) {
      packing = load_packing(packing_file);
    } else {
      packing = random_gas(p.system.N, 0.3, 1.0, 1);
      compress_isotropically(p, packing);
      save_packing(packing_file, packing);
    }
    Simulation sim(p, packing.grains, packing.cell);
    while (sim.strain() < warmup_strain) sim.step();
    save_checkpoint(steady, Checkpoint{"", sim.state(), {}, {}, {}, {}});
    state = sim.state();
  }
  p.neighbor.skin = skin;
  SimulationOptions options;
  options.threads = threads;
  Simulation sim(p, std::move(state), options);
  // As `wetgran run` does with the default [measure]: the pair loop records the ends of contacts
  // and bridges for the lifetimes, and every observer samples at output.every.
  ObserverSet observers(p);
  sim.events().enabled = p.measure.lifetimes;
  long row = 0;
  const double every = p.output.every;
  long samples = static_cast<long>(sim.strain() / every) + 1;
  const long builds_before = sim.verlet_list().builds();  // the count goes on from the checkpoint
  const auto thread_times_before = sim.pair_loop_thread_times();
  const auto t0 = std::chrono::steady_clock::now();
  for (long s = 0; s < steps; ++s) {
    // As a run does: only the steps that are sampled record the pairs' force parts.
    const bool sampled = sim.strain_after_step() >= samples * every;
    std::vector<ThreadedPairLoop::ThreadTime> before;
    std::chrono::steady_clock::time_point started;
    if (trace) {
      before = sim.pair_loop_thread_times();
      started = std::chrono::steady_clock::now();
    }
    sim.step(sampled ? ForceParts::record : ForceParts::skip);
    if (trace) {
      const double us = 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      fmt::print(trace.get(), "{} {:.2f} {:d}", s, us, sampled ? 1 : 0);
      const auto after = sim.pair_loop_thread_times();
      for (std::size_t u = 0; u < after.size(); ++u) {
        const ThreadedPairLoop::ThreadTime b = u < before.size() ? before[u] : ThreadedPairLoop::ThreadTime{};
        fmt::print(trace.get(), " {:.2f} {:.2f}", 1e6 * (after[u].pairs - b.pairs), 1e6 * (after[u].wait - b.wait));
      }
      fmt::print(trace.get(), "\n");
    }
    if (sampled) {
      (void)observers.sample(sim, row++, sim.events().ended);
      ++samples;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& t = sim.timers();
  const ObserverCost& cost = observers.cost();  // each observer's share of the step, as fractions
  // Each thread's share of the pair loop and its wait at the barrier, per step, in us (empty on
  // 1 thread): how unequal the two CPUs were during the run.
  std::vector<double> thread_pairs_us, thread_wait_us;
  const auto thread_times = sim.pair_loop_thread_times();
  for (std::size_t u = 0; u < thread_times.size(); ++u) {
    const ThreadedPairLoop::ThreadTime before = u < thread_times_before.size() ? thread_times_before[u] : ThreadedPairLoop::ThreadTime{};
    thread_pairs_us.push_back(1e6 * (thread_times[u].pairs - before.pairs) / static_cast<double>(steps));
    thread_wait_us.push_back(1e6 * (thread_times[u].wait - before.wait) / static_cast<double>(steps));
  }
  fmt::print(
      "{{\"workload\": \"{}\", \"N\": {}, \"threads\": {}, \"steps\": {}, \"seconds\": {:.4f}, "
      "\"particle_steps_per_second\": {:.4g}, \"skin\": {}, \"pairs\": {}, \"builds\": {}, "
      "\"fraction\": {{\"neighbor\": {:.3f}, \"pairs\": {:.3f}, \"integrate\": {:.3f}, \"observers\": {:.3f}, "
      "\"other\": {:.3f}}}, \"samples\": {}, "
      "\"observer_fraction\": {{\"time_series\": {:.4f}, \"stress_parts\": {:.4f}, \"coordination\": {:.4f}, "
      "\"profiles\": {:.4f}, \"distributions\": {:.4f}, \"lifetimes\": {:.4f}, \"clusters\": {:.4f}}}, "
      "\"thread_pairs_us\": [{:.2f}], \"thread_wait_us\": [{:.2f}]}}\n",
      workload, p.system.N, threads, steps, seconds, static_cast<double>(p.system.N) * steps / seconds,
      skin, sim.pairs().size(), sim.verlet_list().builds() - builds_before, t.neighbor / seconds, t.pairs / seconds, t.integrate / seconds,
      cost.total() / seconds, 1.0 - (t.neighbor + t.pairs + t.integrate + cost.total()) / seconds, row,
      cost.time_series / seconds, cost.stress_parts / seconds, cost.coordination / seconds, cost.profiles / seconds,
      cost.distributions / seconds, cost.lifetimes / seconds, cost.clusters / seconds,
      fmt::join(thread_pairs_us, ", "), fmt::join(thread_wait_us, ", "));
}
