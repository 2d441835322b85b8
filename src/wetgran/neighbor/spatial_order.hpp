#pragma once
// Grains renumbered along the bins of the cell list (direction 2 slowest, 1 fastest) at
// neighbour-list rebuilds, so that the partners j of the pairs of grain i lie a few hundred
// indices from i instead of anywhere: the pair loop's random reads of positions, velocities and
// spins then hit the L1/L2 caches (docs/performance.md). Grains keep their stable id; the pair
// store is renumbered with them, history included.
#include <cstdint>
#include <vector>

#include "wetgran/cell/lees_edwards_cell.hpp"
#include "wetgran/state/pair_store.hpp"
#include "wetgran/state/particles.hpp"

namespace wetgran {

/// The order of the grains by bin of size >= bin_width (stable within a bin): order[new] = old.
std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& position, const LeesEdwardsCell& cell,
                                         double bin_width);

/// Renumber grains to `order` (order[new] = old) and the pairs with them. A pair whose indices
/// swap keeps i < j by exchanging its ends, which reverses the stored tangential force (it acts
/// on i). The pair store stays sorted by (i, j). Returns the inverse map: new index of each old.
std::vector<std::uint32_t> renumber_grains(const std::vector<std::uint32_t>& order, Particles& grains,
                                           PairStore& pairs);

/// renumber_grains(spatial_order(...)): grains and pairs into the order of the bins of size
/// >= bin_width, as a run and the compression do before each list rebuild.
inline std::vector<std::uint32_t> renumber_along_bins(Particles& grains, PairStore& pairs, const LeesEdwardsCell& cell,
                                                      double bin_width) {
  return renumber_grains(spatial_order(grains.position, cell, bin_width), grains, pairs);
}

}  // namespace wetgran
