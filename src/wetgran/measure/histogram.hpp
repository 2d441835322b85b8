#pragma once
// A binned probability density kept as explicit bin edges and raw (possibly weighted) counts, so
// that histograms from several snapshots or runs can be merged and re-binned exactly before the
// pdf is formed (MODEL.md 4: force distributions, lifetime pdfs). Bin b is the half-open interval
// [edges[b], edges[b+1]); the last bin also holds its upper edge (numpy's convention), so a sample
// equal to the largest edge is counted rather than lost as overflow.
#include <cstddef>
#include <span>
#include <vector>

namespace wetgran {

struct Histogram {
  std::vector<double> edges;   ///< bins() + 1 strictly increasing finite edges, unit of the samples
  std::vector<double> counts;  ///< summed weight of the samples in each bin (1 per plain sample)
  double underflow = 0.0;      ///< summed weight of samples below edges.front()
  double overflow = 0.0;       ///< summed weight of samples above edges.back()
  std::size_t invalid = 0;     ///< NaN samples: never binned, never normalised

  [[nodiscard]] std::size_t bins() const { return counts.size(); }
  [[nodiscard]] double width(std::size_t b) const { return edges[b + 1] - edges[b]; }
  [[nodiscard]] double centre(std::size_t b) const { return 0.5 * (edges[b] + edges[b + 1]); }
  /// Weight inside [edges.front(), edges.back()]: the normalisation of pdf().
  [[nodiscard]] double counted() const;
  /// pdf_b = counts_b / (counted() width_b), so that sum_b pdf_b width_b = 1 over the counted
  /// samples (under/overflow excluded). All zeros when nothing was counted.
  [[nodiscard]] std::vector<double> pdf() const;
  /// Bin one sample of weight w >= 0 (w = 1 for a plain count).
  void add(double x, double w = 1.0);
  /// The bin b with edges[b] <= x < edges[b+1], for edges.front() <= x < edges.back().
  [[nodiscard]] std::size_t bin_below_top(double x) const;
};

/// An empty histogram on the given edges; throws std::invalid_argument unless there are at least
/// two edges, all finite and strictly increasing.
Histogram make_histogram(std::span<const double> edges);

/// bins + 1 evenly spaced edges from lo to hi (lo < hi, bins >= 1); the end points are exact.
std::vector<double> uniform_bin_edges(double lo, double hi, std::size_t bins);

/// Histogram of samples on edges. weights is empty (every sample counts 1) or holds one
/// non-negative weight per sample.
Histogram histogram(std::span<const double> samples, std::span<const double> edges,
                    std::span<const double> weights = {});

/// Sum of two histograms on identical edges (e.g. two snapshots); throws if the edges differ.
Histogram merge(const Histogram& a, const Histogram& b);

/// The same samples on coarser edges. Every new edge must be one of h's edges (so the result is
/// exact); bins of h below or above the new range move to underflow or overflow. One caveat of the
/// closed last bin: samples lying exactly on a new top edge that is interior to h were in h's bin
/// above it and go to overflow.
Histogram rebin(const Histogram& h, std::span<const double> new_edges);

}  // namespace wetgran
