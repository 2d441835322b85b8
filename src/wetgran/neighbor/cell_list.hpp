#pragma once
// Pairs of grains closer than a list radius, found through a cell list that follows the
// Lees-Edwards images (for rows of bins across the faces normal to 2, the bins scanned along x are
// shifted by the image offset).
#include <cstdint>
#include <span>
#include <vector>

#include "wetgran/cell/lees_edwards_cell.hpp"
#include "wetgran/model/vec3.hpp"

namespace wetgran {

struct PairIndices {
  std::vector<std::uint32_t> i, j;  ///< i < j, sorted by (i, j)
};

/// All pairs (i < j) whose nearest-image distance is below radius, sorted by (i, j).
/// Uses bins of size >= radius; falls back to an all-pairs search when the cell is too small to
/// hold three bins in some direction. Requires radius < min(L1, L2, L3)/2. On several threads
/// the list is the same. `like`, if not empty, is the sorted i of a list like the one to find (the
/// previous build's): the threads' blocks of grains are then cut at equal shares of its pairs,
/// not of the grains (the first block holds the pairs across both of its faces, the last none).
void find_pairs(const std::vector<Vec3>& position, const LeesEdwardsCell& cell, double radius,
                PairIndices& out, int threads = 1, std::span<const std::uint32_t> like = {});

}  // namespace wetgran
