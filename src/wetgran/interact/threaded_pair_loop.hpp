#pragma once
// The pair loop on several threads (OpenMP), conflict-free without buffers: the pair list (sorted
// by i, with j > i) is cut into contiguous chunks of about equal length, one per thread, at grain
// boundaries, so that thread t's pairs have their i in a block of grains [first_t, first_t+1)
// that only t touches. t clears and adds into its own block directly; its pairs' shares on grains
// j of later blocks are deferred (ForeignGrains) and added by their owner after the loop, in
// thread and pair order. So no thread waits before the loop, no buffer of forces is cleared or
// summed, and the result depends on the thread count only through the order of the sums on the
// grains near block ends (round-off), identical from run to run for a given count.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "wetgran/interact/pair_forces.hpp"

namespace wetgran {

/// First pair of chunk u of `team` chunks of the pair list (sorted by i): about n_pairs u / team,
/// moved up to the first pair of its grain i.
inline std::size_t pair_chunk_begin(const PairStore& pairs, std::size_t u, std::size_t team) {
  const std::size_t n_pairs = pairs.size();
  std::size_t k = n_pairs * u / team;
  while (k > 0 && k < n_pairs && pairs.i[k] == pairs.i[k - 1]) ++k;
  return k;
}

/// First grain of block u of `team`: the grains whose pairs (as i) are in chunk u, and the grains
/// without pairs before the next chunk's first. The integrator's per-grain passes use the same
/// blocks on several threads (Simulation), so that each grain's forces, written by one core in
/// the pair loop, are kicked by that core. A function of the list only: a resumed run has them.
inline std::size_t pair_block_begin(const PairStore& pairs, std::size_t n_grains, std::size_t u,
                                    std::size_t team) {
  if (u == 0) return 0;
  if (u >= team) return n_grains;
  const std::size_t k = pair_chunk_begin(pairs, u, team);
  return k < pairs.size() ? pairs.i[k] : n_grains;
}

/// No per-block work after the pair loop (ThreadedPairLoop::run).
struct NoBlockWork {
  void operator()(std::size_t, std::size_t, std::size_t) const {}
};

class ThreadedPairLoop {
 public:
  explicit ThreadedPairLoop(int threads = 1) : threads_(threads < 1 ? 1 : threads) {}
  [[nodiscard]] int threads() const { return threads_; }

  /// One thread's wall time in the loop since the loop was made, in s: its chunk of the pairs,
  /// and its wait at the barrier for the slowest thread (what unequal CPUs cost a fixed split).
  struct ThreadTime {
    double pairs = 0.0;
    double wait = 0.0;
  };
  /// One per thread on several threads (a thread OpenMP did not grant keeps zeros); empty on 1.
  [[nodiscard]] std::vector<ThreadTime> thread_times() const {
    std::vector<ThreadTime> times;
    for (const ThreadOwn& o : own_) times.push_back(o.time);
    return times;
  }

  /// Clears grains.force and grains.torque, then runs the pair loop over every pair. Then
  /// block_work(g0, g1, t) on each thread t for its block of grains [g0, g1) (pair_block_begin),
  /// whose forces are then final: per-grain work in the same parallel region, on the core that
  /// wrote them (on 1 thread: block_work(0, n, 0) after the loop).
  template <class Law, class BlockWork = NoBlockWork>
  void run(const PairLoopInput& in, const Law& law, const LeesEdwardsCell& cell, Particles& grains,
           PairStore& pairs, InteractionEvents& events, PairLoopResult& result,
           const BlockWork& block_work = {}) {
    const int T = threads_;
    const std::size_t n_grains = grains.size(), n_pairs = pairs.size();
    if (T == 1) {
      for (std::size_t a = 0; a < n_grains; ++a) grains.force[a] = grains.torque[a] = Vec3{};
      compute_pair_forces(in, law, cell, grains, pairs, events, result);
      block_work(std::size_t{0}, n_grains, std::size_t{0});
      return;
    }
    own_.resize(static_cast<std::size_t>(T));
    for (ThreadOwn& o : own_) {
      o.ended.clear();
      o.partial = PairLoopResult{};
    }
#pragma omp parallel num_threads(T)
    {
      // The team OpenMP granted (fewer than T under OMP_THREAD_LIMIT or OMP_DYNAMIC): all the work
      // is split over it. Every thread finds every cut itself: no thread waits for another.
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto team = static_cast<std::size_t>(omp_get_num_threads());
      const std::size_t begin = pair_chunk_begin(pairs, t, team);
      const std::size_t end = t + 1 < team ? pair_chunk_begin(pairs, t + 1, team) : n_pairs;
      const std::size_t g0 = pair_block_begin(pairs, n_grains, t, team);
      const std::size_t g1 = pair_block_begin(pairs, n_grains, t + 1, team);
      for (std::size_t a = g0; a < g1; ++a) grains.force[a] = grains.torque[a] = Vec3{};
      ThreadOwn& own = own_[t];
      own.deferred.clear();
      const auto started = std::chrono::steady_clock::now();
      pair_forces_range<Law, true>(in, law, cell, grains, pairs, begin, end, grains.force.data(), grains.torque.data(),
                        events.enabled ? &own.ended : nullptr, own.partial,
                        ForeignGrains{static_cast<std::uint32_t>(g1), &own.deferred});
      const auto finished = std::chrono::steady_clock::now();
#pragma omp barrier
      own.time.pairs += std::chrono::duration<double>(finished - started).count();
      own.time.wait += std::chrono::duration<double>(std::chrono::steady_clock::now() - finished).count();
      for (std::size_t u = 0; u < t; ++u)
        for (const DeferredForce& d : own_[u].deferred)
          if (d.grain >= g0 && d.grain < g1) {
            grains.force[d.grain] -= d.force;
            grains.torque[d.grain] += d.torque;
          }
      block_work(g0, g1, t);
    }
    result = PairLoopResult{};
    for (std::size_t t = 0; t < static_cast<std::size_t>(T); ++t) {
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) result.virial[p][q] += own_[t].partial.virial[p][q];
      if (own_[t].partial.largest_deflection > result.largest_deflection) {
        result.largest_deflection = own_[t].partial.largest_deflection;
        result.deepest_pair = own_[t].partial.deepest_pair;
      }
      if (events.enabled) events.ended.insert(events.ended.end(), own_[t].ended.begin(), own_[t].ended.end());
    }
  }

 private:
  int threads_;
  /// What one thread writes during the loop, on cache lines of its own: the vectors' ends move
  /// at every push_back (hundreds of deferred shares a step), and adjacent vectors of two
  /// threads on one line would send it from core to core at every push.
  struct alignas(64) ThreadOwn {
    std::vector<DeferredForce> deferred;  ///< shares on later blocks' grains
    std::vector<InteractionEnd> ended;    ///< contact and bridge ends
    PairLoopResult partial;
    ThreadTime time;
  };
  std::vector<ThreadOwn> own_;
};

}  // namespace wetgran
