#pragma once
// How the pair loop's threads share the pair list, so that the forces do not depend on the
// share: thread t takes the pairs [cut(t), cut(t+1)), cut at whole blocks of the pair loop's
// walk (the same stretches, batches and per-pair arithmetic on any split), and owns the grains
// [block(t), block(t+1)) from the first grain i of its pairs on. The loop walks the blocks from
// the last to the first, on one thread as on several: each grain's force is then summed from
// the later threads' shares to the earlier ones', which is what a thread that adds into its own
// block and leaves its shares on later blocks to their owners gives (ThreadedPairLoop). So the
// cuts may follow the threads' measured speeds (balanced_shares) without changing a bit of the
// run.
#include <cstddef>
#include <vector>

#include "wetgran/interact/pair_forces.hpp"
#include "wetgran/state/pair_store.hpp"

namespace wetgran {

class PairSplit {
 public:
  /// Splits `pairs` (sorted by i) among shares.size() threads, thread t taking about shares[t]
  /// of the pairs (the shares sum to 1). In the arrays of the last split: no allocation in the
  /// step.
  void plan(const PairStore& pairs, std::size_t n_grains, const std::vector<double>& shares);

  [[nodiscard]] std::size_t threads() const { return cut_.empty() ? 0 : cut_.size() - 1; }
  [[nodiscard]] std::size_t n_grains() const { return n_grains_; }
  /// First pair of thread t (t <= threads(): cut(threads()) is the pair count).
  [[nodiscard]] std::size_t cut(std::size_t t) const { return cut_[t]; }
  /// First grain of thread t's block (block(threads()) is the grain count).
  [[nodiscard]] std::size_t block(std::size_t t) const { return block_[t]; }

 private:
  std::size_t n_grains_ = 0;
  std::vector<std::size_t> cut_, block_;
};

/// The shares that would give each thread the same time, from each one's pairs and seconds over
/// the last window, moved half way from `shares` (a window's time is noisy, and a cut that moves
/// takes grains to the other core's cache once). No share goes below a tenth of an equal one.
/// `shares` is returned unchanged if a thread had no pairs or no measurable time.
std::vector<double> balanced_shares(const std::vector<double>& shares, const std::vector<double>& pairs,
                                    const std::vector<double>& seconds);

}  // namespace wetgran
