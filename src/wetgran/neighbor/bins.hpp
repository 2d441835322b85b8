#pragma once
// Binning of coordinates, shared by the cell list and the spatial renumbering (which must agree:
// the renumbering orders grains bin by bin so that the cell list's scan walks memory in order).
#include <cmath>

namespace wetgran {

/// Bin of a coordinate in [0, L): clamped, not wrapped, so that a grain a hair below L (where
/// x / width rounds up to count) stays in the top bin, next to its images across the face.
inline int bin_of(double x, double width, int count) {
  const int b = static_cast<int>(std::floor(x / width));
  return b < 0 ? 0 : (b >= count ? count - 1 : b);
}

}  // namespace wetgran
