#pragma once
// The pair loop on several threads (OpenMP), conflict-free: the pair list is cut into contiguous
// chunks, one per thread; thread 0 accumulates into the grains' force and torque arrays, the
// others into their own buffers, which are then added in thread order. The result depends on the
// thread count only through the grouping of these sums (round-off), and is identical from run to
// run for a given count.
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
    force_.resize(static_cast<std::size_t>(T));
    torque_.resize(static_cast<std::size_t>(T));
    ended_.resize(static_cast<std::size_t>(T));
    lowest_.assign(static_cast<std::size_t>(T), n_grains);  // threads not granted touch nothing
    for (auto& e : ended_) e.clear();
    partial_.assign(static_cast<std::size_t>(T), PairLoopResult{});
    // Each thread clears and finally sums the forces of its own block of grains (the same blocks
    // as the integrator's), so that grain data moves between cores only for pairs that straddle
    // two blocks. Thread u > 0 adds into a buffer that it needs only from the lowest grain of its
    // pairs on: pairs are sorted by i, and j > i.
#pragma omp parallel num_threads(T)
    {
      // The team OpenMP granted (fewer than T under OMP_THREAD_LIMIT or OMP_DYNAMIC): all the work
      // is split over it.
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto team = static_cast<std::size_t>(omp_get_num_threads());
      const std::size_t begin = n_pairs * t / team, end = n_pairs * (t + 1) / team;
      const std::size_t g0 = n_grains * t / team, g1 = n_grains * (t + 1) / team;
      for (std::size_t a = g0; a < g1; ++a) grains.force[a] = grains.torque[a] = Vec3{};
      Vec3* f = grains.force.data();
      Vec3* tq = grains.torque.data();
      if (t > 0) {
        force_[t].resize(n_grains);
        torque_[t].resize(n_grains);
        lowest_[t] = begin < end ? pairs.i[begin] : n_grains;
        for (std::size_t a = lowest_[t]; a < n_grains; ++a) force_[t][a] = torque_[t][a] = Vec3{};
        f = force_[t].data();
        tq = torque_[t].data();
      }
#pragma omp barrier
      pair_forces_range(in, law, cell, grains, pairs, begin, end, f, tq, events.enabled ? &ended_[t] : nullptr,
                        partial_[t]);
#pragma omp barrier
      for (std::size_t u = 1; u < team; ++u)
        for (std::size_t a = std::max(g0, lowest_[u]); a < g1; ++a) {
          grains.force[a] += force_[u][a];
          grains.torque[a] += torque_[u][a];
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
  std::vector<std::vector<Vec3>> force_, torque_;
  std::vector<std::vector<InteractionEnd>> ended_;
  std::vector<PairLoopResult> partial_;
  std::vector<std::size_t> lowest_;  ///< lowest grain touched by each thread's pairs
};

}  // namespace wetgran
