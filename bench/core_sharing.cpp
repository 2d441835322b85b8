// Whether this machine's first two logical CPUs are two cores, or two hardware threads of one
// core (SMT), or one CPU shared in time: the bound on any 2-thread speed-up (bench/run records
// it next to the workload figures; docs/performance.md). Two integer kernels, each timed alone
// and on two threads at once:
// - throughput-bound: 8 independent xorshift chains, ~4x more ready work than the ALU ports can
//   issue. Two SMT threads share the ports: each runs at about half speed. Two cores: full.
// - latency-bound: 1 chain, whose dependent operations leave most ports idle. Two SMT threads
//   fill each other's idle ports: each runs at about full speed. A CPU shared in time: half.
// The file is compiled without auto-vectorisation (bench/CMakeLists.txt): vector chains would
// change which of the two bounds a kernel hits from one -march to another.
// A third figure is what a 2-thread step pays for every cache line that both threads use (the
// grains at the blocks' interface, the deferred force shares): the time for one line to move
// from one CPU to the other, from a ping-pong of one atomic between two threads. On a VM it
// depends on where the host placed the two vCPUs (one core, one die, two dies).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <utility>

namespace {

using Clock = std::chrono::steady_clock;

template <int Chains>
std::uint64_t xorshift_chains(std::uint64_t seed, long iterations) {
  std::array<std::uint64_t, Chains> x{};
  for (int c = 0; c < Chains; ++c) x[c] = seed + 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(c + 1);
  for (long n = 0; n < iterations; ++n)
    for (int c = 0; c < Chains; ++c) {
      x[c] ^= x[c] << 13;
      x[c] ^= x[c] >> 7;
      x[c] ^= x[c] << 17;
    }
  std::uint64_t folded = 0;
  for (int c = 0; c < Chains; ++c) folded ^= x[c];
  return folded;
}

/// Seconds for one run of `kernel` alone, and for each of two at once (the slower of the two).
template <class Kernel>
std::pair<double, double> alone_and_together(Kernel kernel) {
  const auto seconds = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  volatile std::uint64_t sink = 0;  // keeps the kernels' results, so that they are computed
  double alone = 1e300;
  for (int round = 0; round < 3; ++round) {  // the best of 3: the least disturbed by other load
    const auto t0 = Clock::now();
    sink = sink ^ kernel(round);
    alone = std::min(alone, seconds(t0));
  }
  double together = 1e300;
  for (int round = 0; round < 3; ++round) {
    double first = 0.0, second = 0.0;
    std::uint64_t out_first = 0, out_second = 0;
    std::thread other([&] {
      const auto t0 = Clock::now();
      out_second = kernel(round + 7);
      second = seconds(t0);
    });
    const auto t0 = Clock::now();
    out_first = kernel(round + 3);
    first = seconds(t0);
    other.join();
    sink = sink ^ out_first ^ out_second;
    together = std::min(together, std::max(first, second));
  }
  return {alone, together};
}

/// Nanoseconds for a cache line to move from one thread's CPU to the other's: the best of 3
/// rounds of `volleys` round trips of a counter, each a write by one thread that the other waits
/// for, so two moves of the line.
double line_transfer_ns(long volleys) {
  struct alignas(64) Line {
    std::atomic<long> ball{0};
  };
  double best = 1e300;
  for (int round = 0; round < 3; ++round) {
    Line line;
    std::thread other([&] {
      for (long n = 0; n < volleys; ++n) {
        while (line.ball.load(std::memory_order_acquire) != 2 * n + 1) {
        }
        line.ball.store(2 * n + 2, std::memory_order_release);
      }
    });
    const auto t0 = Clock::now();
    for (long n = 0; n < volleys; ++n) {
      line.ball.store(2 * n + 1, std::memory_order_release);
      while (line.ball.load(std::memory_order_acquire) != 2 * n + 2) {
      }
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    other.join();
    best = std::min(best, seconds / (2.0 * static_cast<double>(volleys)) * 1e9);
  }
  return best;
}

}  // namespace

int main() {
  // ~0.2 s per run alone on a 2 GHz core.
  const auto [throughput_alone, throughput_together] =
      alone_and_together([](int seed) { return xorshift_chains<8>(static_cast<std::uint64_t>(seed), 30'000'000); });
  const auto [latency_alone, latency_together] =
      alone_and_together([](int seed) { return xorshift_chains<1>(static_cast<std::uint64_t>(seed), 60'000'000); });
  const double transfer_ns = line_transfer_ns(100'000);
  const double throughput_slowdown = throughput_together / throughput_alone;
  const double latency_slowdown = latency_together / latency_alone;
  const char* verdict = throughput_slowdown < 1.3 ? "separate cores"
                        : latency_slowdown < 1.3  ? "two hardware threads of one core (SMT)"
                                                  : "one CPU shared in time";
  fmt::print(
      "{{\"hardware_threads\": {}, \"throughput_slowdown\": {:.3f}, \"latency_slowdown\": {:.3f}, "
      "\"two_threads\": \"{}\", \"line_transfer_ns\": {:.0f}}}\n",
      std::thread::hardware_concurrency(), throughput_slowdown, latency_slowdown, verdict, transfer_ns);
}
