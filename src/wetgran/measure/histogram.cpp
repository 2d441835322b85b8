#include "wetgran/measure/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace wetgran {
namespace {

void check_edges(std::span<const double> edges) {
  if (edges.size() < 2) throw std::invalid_argument("histogram: need at least two bin edges");
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (!std::isfinite(edges[k]))
      throw std::invalid_argument("histogram: bin edges must be finite");
    if (k > 0 && !(edges[k] > edges[k - 1]))
      throw std::invalid_argument("histogram: bin edges must be strictly increasing");
  }
}

// Index of the edge equal to x, or edges.size() if x is not an edge.
std::size_t edge_index(const std::vector<double>& edges, double x) {
  const auto it = std::lower_bound(edges.begin(), edges.end(), x);
  return (it != edges.end() && *it == x) ? static_cast<std::size_t>(it - edges.begin())
                                         : edges.size();
}

}  // namespace

double Histogram::counted() const { return std::accumulate(counts.begin(), counts.end(), 0.0); }

std::vector<double> Histogram::pdf() const {
  std::vector<double> p(bins(), 0.0);
  const double total = counted();
  if (total <= 0.0) return p;
  for (std::size_t b = 0; b < bins(); ++b) p[b] = counts[b] / (total * width(b));
  return p;
}

void Histogram::add(double x, double w) {
  if (std::isnan(x)) {
    ++invalid;
    return;
  }
  if (x < edges.front()) {
    underflow += w;
  } else if (x > edges.back()) {
    overflow += w;
  } else if (x == edges.back()) {
    counts.back() += w;  // closed last bin
  } else {
    counts[bin_below_top(x)] += w;
  }
}

std::size_t Histogram::bin_below_top(double x) const {
  // The bin b with edges[b] <= x < edges[b+1]. First a guess from the mean bin width, checked
  // and moved by at most one bin: for the evenly spaced edges the observers use (thousands of
  // bins, ~10^4 samples a sample step) that is the answer without a search. Uneven edges fall
  // back to the binary search. Either way, the same bin.
  const std::size_t n = bins();
  const double guess = (x - edges.front()) / (edges.back() - edges.front()) * static_cast<double>(n);
  std::size_t b = std::min(n - 1, static_cast<std::size_t>(guess));
  if (x < edges[b]) {
    if (b > 0 && edges[b - 1] <= x) return b - 1;
  } else if (x < edges[b + 1]) {
    return b;
  } else if (b + 2 < edges.size() && x < edges[b + 2]) {
    return b + 1;
  }
  // upper_bound gives the first edge > x, so x lies in [edges[b], edges[b+1]).
  const auto it = std::upper_bound(edges.begin(), edges.end(), x);
  return static_cast<std::size_t>(it - edges.begin()) - 1;
}

Histogram make_histogram(std::span<const double> edges) {
  check_edges(edges);
  Histogram h;
  h.edges.assign(edges.begin(), edges.end());
  h.counts.assign(edges.size() - 1, 0.0);
  return h;
}

std::vector<double> uniform_bin_edges(double lo, double hi, std::size_t bins) {
  if (bins == 0 || !(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument("uniform_bin_edges: need bins >= 1 and finite lo < hi");
  std::vector<double> e(bins + 1);
  // lo + (hi - lo) k / bins rather than repeated addition: no accumulated round-off, exact ends.
  for (std::size_t k = 0; k <= bins; ++k)
    e[k] = lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(bins);
  e.back() = hi;
  return e;
}

Histogram histogram(std::span<const double> samples, std::span<const double> edges,
                    std::span<const double> weights) {
  if (!weights.empty() && weights.size() != samples.size())
    throw std::invalid_argument("histogram: one weight per sample, or none");
  Histogram h = make_histogram(edges);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double w = weights.empty() ? 1.0 : weights[k];
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("histogram: weights must be finite and non-negative");
    h.add(samples[k], w);
  }
  return h;
}

Histogram merge(const Histogram& a, const Histogram& b) {
  if (a.edges != b.edges) throw std::invalid_argument("histogram merge: different bin edges");
  Histogram m = a;
  for (std::size_t k = 0; k < m.bins(); ++k) m.counts[k] += b.counts[k];
  m.underflow += b.underflow;
  m.overflow += b.overflow;
  m.invalid += b.invalid;
  return m;
}

Histogram rebin(const Histogram& h, std::span<const double> new_edges) {
  Histogram r = make_histogram(new_edges);
  std::vector<std::size_t> at(new_edges.size());
  for (std::size_t k = 0; k < new_edges.size(); ++k) {
    at[k] = edge_index(h.edges, new_edges[k]);
    if (at[k] == h.edges.size())
      throw std::invalid_argument("histogram rebin: new edges must be a subset of the old ones");
  }
  r.underflow = h.underflow;
  r.overflow = h.overflow;
  r.invalid = h.invalid;
  for (std::size_t b = 0; b < at.front(); ++b) r.underflow += h.counts[b];
  for (std::size_t b = at.back(); b < h.bins(); ++b) r.overflow += h.counts[b];
  for (std::size_t k = 0; k + 1 < at.size(); ++k)
    for (std::size_t b = at[k]; b < at[k + 1]; ++b) r.counts[k] += h.counts[b];
  return r;
}

}  // namespace wetgran
