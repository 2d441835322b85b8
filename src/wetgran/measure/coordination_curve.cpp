#include "wetgran/measure/coordination_curve.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace wetgran {

std::vector<double> coordination_gap_grid(double h_max, std::size_t points) {
  if (points < 2 || !(h_max > 0.0))
    throw std::invalid_argument("coordination_gap_grid: need h_max > 0 and at least 2 points");
  std::vector<double> h(points);
  for (std::size_t k = 0; k < points; ++k)
    h[k] = h_max * static_cast<double>(k) / static_cast<double>(points - 1);
  return h;
}

std::vector<double> coordination_curve(std::span<const double> gaps, std::size_t N,
                                       std::span<const double> h) {
  if (N == 0) throw std::invalid_argument("coordination_curve: N must be positive");
  // Each gap is counted in the first point of the sorted grid at or above it (lower_bound), so
  // the counts summed up to point k are #{gaps <= h_k}, the contact rule h <= 0 inclusive. A
  // search in the few grid points per gap instead of a sort of the gaps (~1 ms a sample at
  // N = 4000, a third of the observer's cost); integer counts, so the same z as a sort gives.
  std::vector<std::size_t> order(h.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) { return h[p] < h[q]; });
  std::vector<double> sorted_h(h.size());
  for (std::size_t k = 0; k < h.size(); ++k) sorted_h[k] = h[order[k]];
  std::vector<std::size_t> first_at_or_above(h.size() + 1, 0);  // the last slot: beyond the grid
  for (double g : gaps) {
    if (std::isnan(g)) throw std::invalid_argument("coordination_curve: NaN gap");
    ++first_at_or_above[static_cast<std::size_t>(std::lower_bound(sorted_h.begin(), sorted_h.end(), g) - sorted_h.begin())];
  }
  std::vector<double> z(h.size());
  std::size_t within = 0;
  for (std::size_t k = 0; k < h.size(); ++k) {
    within += first_at_or_above[k];
    z[order[k]] = 2.0 * static_cast<double>(within) / static_cast<double>(N);
  }
  return z;
}

}  // namespace wetgran
