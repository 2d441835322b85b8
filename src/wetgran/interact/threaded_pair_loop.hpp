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
#include <vector>

#include "wetgran/interact/pair_forces.hpp"

namespace wetgran {

class ThreadedPairLoop {
 public:
  explicit ThreadedPairLoop(int threads = 1) : threads_(threads < 1 ? 1 : threads) {}
  [[nodiscard]] int threads() const { return threads_; }

  /// Clears grains.force and grains.torque, then runs the pair loop over every pair.
  template <class Law>
  void run(const PairLoopInput& in, const Law& law, const LeesEdwardsCell& cell, Particles& grains,
           PairStore& pairs, InteractionEvents& events, PairLoopResult& result) {
    const int T = threads_;
    const std::size_t n_grains = grains.size(), n_pairs = pairs.size();
    if (T == 1) {
      for (std::size_t a = 0; a < n_grains; ++a) grains.force[a] = grains.torque[a] = Vec3{};
      compute_pair_forces(in, law, cell, grains, pairs, events, result);
      return;
    }
    deferred_.resize(static_cast<std::size_t>(T));
    ended_.resize(static_cast<std::size_t>(T));
    for (auto& e : ended_) e.clear();
    partial_.assign(static_cast<std::size_t>(T), PairLoopResult{});
#pragma omp parallel num_threads(T)
    {
      // The team OpenMP granted (fewer than T under OMP_THREAD_LIMIT or OMP_DYNAMIC): all the work
      // is split over it. Every thread finds every cut itself: no thread waits for another.
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto team = static_cast<std::size_t>(omp_get_num_threads());
      const auto cut = [&](std::size_t u) {  // first pair of chunk u: the first of its grain i
        std::size_t k = n_pairs * u / team;
        while (k > 0 && k < n_pairs && pairs.i[k] == pairs.i[k - 1]) ++k;
        return k;
      };
      const auto first = [&](std::size_t u, std::size_t k) -> std::size_t {  // first grain of block u
        return u == 0 ? 0 : u >= team ? n_grains : k < n_pairs ? pairs.i[k] : n_grains;
      };
      const std::size_t begin = cut(t), end = t + 1 < team ? cut(t + 1) : n_pairs;
      const std::size_t g0 = first(t, begin), g1 = first(t + 1, end);
      for (std::size_t a = g0; a < g1; ++a) grains.force[a] = grains.torque[a] = Vec3{};
      deferred_[t].clear();
      pair_forces_range<Law, true>(in, law, cell, grains, pairs, begin, end, grains.force.data(), grains.torque.data(),
                        events.enabled ? &ended_[t] : nullptr, partial_[t],
                        ForeignGrains{static_cast<std::uint32_t>(g1), &deferred_[t]});
#pragma omp barrier
      for (std::size_t u = 0; u < t; ++u)
        for (const DeferredForce& d : deferred_[u])
          if (d.grain >= g0 && d.grain < g1) {
            grains.force[d.grain] -= d.force;
            grains.torque[d.grain] += d.torque;
          }
    }
    result = PairLoopResult{};
    for (std::size_t t = 0; t < static_cast<std::size_t>(T); ++t) {
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) result.virial[p][q] += partial_[t].virial[p][q];
      if (partial_[t].largest_deflection > result.largest_deflection) {
        result.largest_deflection = partial_[t].largest_deflection;
        result.deepest_pair = partial_[t].deepest_pair;
      }
      if (events.enabled) events.ended.insert(events.ended.end(), ended_[t].begin(), ended_[t].end());
    }
  }

 private:
  int threads_;
  std::vector<std::vector<DeferredForce>> deferred_;  ///< per thread, shares on later blocks' grains
  std::vector<std::vector<InteractionEnd>> ended_;
  std::vector<PairLoopResult> partial_;
};

}  // namespace wetgran
