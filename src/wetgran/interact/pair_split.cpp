#include "wetgran/interact/pair_split.hpp"

#include <algorithm>
#include <cmath>

namespace wetgran {

void PairSplit::plan(const PairStore& pairs, std::size_t n_grains, const std::vector<double>& shares) {
  n_grains_ = n_grains;
  const std::size_t T = std::max<std::size_t>(1, shares.size()), n_pairs = pairs.size();
  cut_.assign(T + 1, n_pairs);
  block_.assign(T + 1, n_grains);
  cut_[0] = block_[0] = 0;
  const std::size_t granule = pair_walk_block(n_pairs);  // every cut a whole block of the walk
  double cumulative = 0.0;
  for (std::size_t t = 1; t < T; ++t) {
    cumulative += shares[t - 1];
    const double blocks = std::round(cumulative * static_cast<double>(n_pairs) / static_cast<double>(granule));
    cut_[t] = std::clamp(static_cast<std::size_t>(std::max(0.0, blocks)) * granule, cut_[t - 1], n_pairs);
    // The first i of the thread's pairs (j > i): no later thread's pair touches an earlier
    // block; an earlier thread's pair has an i in a later block only where the cut falls
    // inside that grain's pairs.
    block_[t] = std::max(block_[t - 1], cut_[t] < n_pairs ? std::size_t{pairs.i[cut_[t]]} : n_grains);
  }
}

std::vector<double> balanced_shares(const std::vector<double>& shares, const std::vector<double>& pairs,
                                    const std::vector<double>& seconds) {
  const std::size_t T = shares.size();
  if (T < 2 || pairs.size() != T || seconds.size() != T) return shares;
  std::vector<double> speed(T);
  double total_speed = 0.0;
  for (std::size_t t = 0; t < T; ++t) {
    if (!(pairs[t] > 0.0) || !(seconds[t] > 0.0)) return shares;
    speed[t] = pairs[t] / seconds[t];
    total_speed += speed[t];
  }
  const double floor = 0.1 / static_cast<double>(T);
  std::vector<double> next(T);
  double sum = 0.0;
  for (std::size_t t = 0; t < T; ++t) {
    next[t] = std::max(floor, 0.5 * (shares[t] + speed[t] / total_speed));
    sum += next[t];
  }
  for (double& s : next) s /= sum;
  return next;
}

}  // namespace wetgran
