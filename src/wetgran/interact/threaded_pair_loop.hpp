#pragma once
// The pair loop on several threads (OpenMP), conflict-free without force buffers, and with the
// same bits as on one thread: the pair list is split by a PairSplit (pair_split.hpp), at whole
// blocks of the loop's walk, into a range per thread, with a block of grains per thread. Thread t clears and
// adds into its own block directly; its shares on later blocks' grains are deferred
// (ForeignGrains) and added by their owner after the loop. The loop walks the list from its end
// (pair_forces_range), so that a grain's own block's shares come first in the one-thread sum
// too, then the earlier threads' in turn: the owner adds the deferred shares from the nearest
// earlier thread to the first. Nothing depends on where the cuts fall, so they follow the
// threads' measured speeds (balanced_shares, every balance_window runs): on a host whose two
// vCPUs run at unequal speeds for seconds at a time (docs/performance.md), fixed halves would
// run at the slower one's pace.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "wetgran/interact/pair_forces.hpp"
#include "wetgran/interact/pair_split.hpp"
#include "wetgran/state/grain_blocks.hpp"

namespace wetgran {

/// No per-block work after the pair loop (ThreadedPairLoop::run).
struct NoBlockWork {
  void operator()(std::size_t, std::size_t, std::size_t) const {}
};

class ThreadedPairLoop {
 public:
  /// Runs between two rebalancings of the split: long enough that a window's times are not
  /// noise (~10 ms at N = 4000), short against the seconds that this host's vCPU speeds last.
  static constexpr int default_balance_window = 64;

  explicit ThreadedPairLoop(int threads = 1, int balance_window = default_balance_window)
      : threads_(threads < 1 ? 1 : threads),
        balance_window_(std::max(1, balance_window)),
        shares_(static_cast<std::size_t>(threads_), 1.0 / threads_) {}
  [[nodiscard]] int threads() const { return threads_; }

  /// One thread's wall time in the loop since the loop was made, in s: its range of the pairs,
  /// and its wait at the barrier for the slowest thread (what unequal CPUs cost a split).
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

  /// Sets each thread's share of the pairs in the next runs (one per thread, positive, summing to
  /// 1; equal at first): the balancing goes on from them.
  void set_shares(const std::vector<double>& shares) {
    if (shares.size() == shares_.size()) shares_ = shares;
  }
  /// First grain of thread t's block of `team` threads for n grains: the last run's, if it had
  /// that team and grain count (the per-grain passes then run on the core that wrote the
  /// grains' forces), else n t / team.
  [[nodiscard]] std::size_t block_begin(std::size_t n, std::size_t t, std::size_t team) const {
    if (split_.threads() == team && split_.n_grains() == n) return split_.block(t);
    return wetgran::block_begin(n, t, team);
  }

  /// Clears grains.force and grains.torque, then runs the pair loop over every pair. Then
  /// block_work(g0, g1, t) on each thread t for its block of grains [g0, g1) (block_begin),
  /// whose forces are then final: per-grain work in the same parallel region, on the core that
  /// wrote them (on 1 thread: block_work(0, n, 0) after the loop).
  template <class Law, class BlockWork = NoBlockWork>
  void run(const PairLoopInput& in, const Law& law, const LeesEdwardsCell& cell, Particles& grains,
           PairStore& pairs, InteractionEvents& events, PairLoopResult& result,
           const BlockWork& block_work = {}) {
    const int T = threads_;
    const std::size_t n_grains = grains.size();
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
    split_.plan(pairs, n_grains, shares_);
    std::atomic_ref<int>(virial_turn_).store(T - 1);
#pragma omp parallel num_threads(T)
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const auto team = static_cast<std::size_t>(omp_get_num_threads());
      if (team != static_cast<std::size_t>(T)) {
        // The team OpenMP granted (fewer than T under OMP_THREAD_LIMIT or OMP_DYNAMIC): all the
        // work in equal shares over it (the same bits: no split changes them).
#pragma omp single
        {
          split_.plan(pairs, n_grains, std::vector<double>(team, 1.0 / static_cast<double>(team)));
          std::atomic_ref<int>(virial_turn_).store(static_cast<int>(team) - 1);
        }
      }
      const std::size_t begin = split_.cut(t), end = split_.cut(t + 1);
      const std::size_t g0 = split_.block(t), g1 = split_.block(t + 1);
      for (std::size_t a = g0; a < g1; ++a) grains.force[a] = grains.torque[a] = Vec3{};
      ThreadOwn& own = own_[t];
      own.deferred.clear();
      own.stretch_virials.clear();
      const auto started = std::chrono::steady_clock::now();
      pair_forces_range<Law, true>(in, law, cell, grains, pairs, begin, end, grains.force.data(),
                                   grains.torque.data(), events.enabled ? &own.ended : nullptr, own.partial,
                                   ForeignGrains{static_cast<std::uint32_t>(g1), &own.deferred}, &own.stretch_virials);
      const auto finished = std::chrono::steady_clock::now();
#pragma omp barrier
      const auto resumed = std::chrono::steady_clock::now();
      const double pair_seconds = std::chrono::duration<double>(finished - started).count();
      own.time.pairs += pair_seconds;
      own.time.wait += std::chrono::duration<double>(resumed - finished).count();
      // The earlier threads' shares, from the nearest one back: the one-thread loop's order.
      for (std::size_t u = t; u-- > 0;)
        for (const DeferredForce& d : own_[u].deferred)
          if (d.grain >= g0 && d.grain < g1) {
            grains.force[d.grain] -= d.force;
            if (d.with_torque) grains.torque[d.grain] += d.torque;
          }
      block_work(g0, g1, t);
      // The balance weighs the pairs alone. The work after the barrier (an owner's sums of the
      // earlier threads' shares, the closing kick) cannot move to another thread: weighing it
      // would give the thread with more of it fewer pairs, and so a wait at the barrier.
      own.window_pairs += static_cast<double>(end - begin);
      own.window_seconds += pair_seconds;
      // The virial in the one-thread loop's order: the last thread's stretches first. Each
      // thread takes over the sum from the next one (T - 1 waits for nobody, and 0 comes last).
      while (std::atomic_ref<int>(virial_turn_).load(std::memory_order_acquire) != static_cast<int>(t))
        std::this_thread::yield();  // more threads than CPUs: the one to wait for may need this one's
      BatchVirial sum = t + 1 < team ? own_[t + 1].virial_sum : BatchVirial{};
      for (const BatchVirial& v : own.stretch_virials) sum += v;
      own.virial_sum = sum;
      std::atomic_ref<int>(virial_turn_).store(static_cast<int>(t) - 1, std::memory_order_release);
    }
    result = PairLoopResult{};
    add_virial(result.virial, own_[0].virial_sum);
    // Ends of contacts and bridges, and the deepest contact, in the one-thread loop's order.
    for (std::size_t u = split_.threads(); u-- > 0;) {
      if (own_[u].partial.largest_deflection > result.largest_deflection) {
        result.largest_deflection = own_[u].partial.largest_deflection;
        result.deepest_pair = own_[u].partial.deepest_pair;
      }
      if (events.enabled) events.ended.insert(events.ended.end(), own_[u].ended.begin(), own_[u].ended.end());
    }
    if (++runs_in_window_ >= balance_window_) rebalance(split_.threads() == static_cast<std::size_t>(T));
  }

 private:
  /// New shares from the window's times (if the whole team ran it), and a new window.
  void rebalance(bool whole_team) {
    std::vector<double> pairs_done, seconds;
    for (ThreadOwn& o : own_) {
      pairs_done.push_back(o.window_pairs);
      seconds.push_back(o.window_seconds);
      o.window_pairs = o.window_seconds = 0.0;
    }
    if (whole_team) shares_ = balanced_shares(shares_, pairs_done, seconds);
    runs_in_window_ = 0;
  }

  int threads_;
  int balance_window_;
  int runs_in_window_ = 0;
  std::vector<double> shares_;
  PairSplit split_;
  /// The thread whose turn it is to add its stretches' virials (through std::atomic_ref: a
  /// member std::atomic would make the loop, and the Simulation that holds it, immovable).
  alignas(64) int virial_turn_ = 0;
  /// What one thread writes during the loop, on cache lines of its own: the vectors' ends move
  /// at every push_back (hundreds of deferred shares a step), and adjacent vectors of two
  /// threads on one line would send it from core to core at every push.
  struct alignas(64) ThreadOwn {
    std::vector<DeferredForce> deferred;      ///< shares on later blocks' grains
    std::vector<BatchVirial> stretch_virials;  ///< per stretch, in the loop's order
    std::vector<InteractionEnd> ended;        ///< contact and bridge ends
    PairLoopResult partial;
    BatchVirial virial_sum;  ///< this and the later threads' stretches
    ThreadTime time;
    double window_pairs = 0.0, window_seconds = 0.0;  ///< since the last rebalancing
  };
  std::vector<ThreadOwn> own_;
};

}  // namespace wetgran
