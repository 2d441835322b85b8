#include "wetgran/neighbor/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <omp.h>

#include "wetgran/neighbor/bins.hpp"

namespace wetgran {
namespace {

void all_pairs(const std::vector<Vec3>& position, const LeesEdwardsCell& cell, double radius,
               PairIndices& out) {
  const double r2 = radius * radius;
  const auto n = static_cast<std::uint32_t>(position.size());
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = a + 1; b < n; ++b)
      if (norm2(cell.minimum_image(position[a] - position[b])) < r2) {
        out.i.push_back(a);
        out.j.push_back(b);
      }
}

/// A bin index at most one bin outside [0, count), brought back in: a compare, not a division
/// (integer divisions were the bulk of the search's time).
int wrap_once(int b, int count) { return b < 0 ? b + count : (b >= count ? b - count : b); }

}  // namespace

void find_pairs(const std::vector<Vec3>& position, const LeesEdwardsCell& cell, double radius,
                PairIndices& out, int threads, std::span<const std::uint32_t> like) {
  out.i.clear();
  out.j.clear();
  const int nx = static_cast<int>(std::floor(cell.L1() / radius));
  const int ny = static_cast<int>(std::floor(cell.L2() / radius));
  const int nz = static_cast<int>(std::floor(cell.L3() / radius));
  if (nx < 3 || ny < 3 || nz < 3) {
    all_pairs(position, cell, radius, out);
    return;
  }
  const double wx = cell.L1() / nx, wy = cell.L2() / ny, wz = cell.L3() / nz;
  const int nbins = nx * ny * nz;
  const auto n = static_cast<std::uint32_t>(position.size());

  // Counting sort of the grains into bins: head[b] .. head[b+1] indexes `sorted`.
  std::vector<int> bin(n);
  std::vector<std::uint32_t> head(static_cast<std::size_t>(nbins) + 1, 0), sorted(n);
  for (std::uint32_t a = 0; a < n; ++a) {
    const Vec3& r = position[a];
    bin[a] = (bin_of(r.y, wy, ny) * nz + bin_of(r.z, wz, nz)) * nx + bin_of(r.x, wx, nx);
    ++head[bin[a] + 1];
  }
  std::partial_sum(head.begin(), head.end(), head.begin());
  std::vector<std::uint32_t> fill(head.begin(), head.end() - 1);
  for (std::uint32_t a = 0; a < n; ++a) sorted[fill[bin[a]]++] = a;

  const double r2 = radius * radius;
  // The pairs (a, c > a) of grains a in [a_begin, a_end), appended to `part` in (a, c) order.
  const auto scan = [&](std::uint32_t a_begin, std::uint32_t a_end, PairIndices& part) {
    std::vector<std::uint32_t> found;
    for (std::uint32_t a = a_begin; a < a_end; ++a) {
      const Vec3& r = position[a];
      const int by = bin_of(r.y, wy, ny), bz = bin_of(r.z, wz, nz);
      found.clear();
      for (int dy = -1; dy <= 1; ++dy) {
        const int row = by + dy;
        // Rows across the top (bottom) face hold images displaced by +offset (-offset) along x:
        // grains there are within reach if their own x is near r.x -/+ offset.
        const int crossing = row >= ny ? 1 : (row < 0 ? -1 : 0);
        const double x_centre = r.x - crossing * cell.image_offset();
        const int row_w = wrap_once(row, ny);
        const int bx_lo = static_cast<int>(std::floor((x_centre - radius) / wx));
        const int bx_hi = static_cast<int>(std::floor((x_centre + radius) / wx));  // bx_lo + 0..2
        const int bx_first = ((bx_lo % nx) + nx) % nx;
        for (int dz = -1; dz <= 1; ++dz) {
          const int row_slab = (row_w * nz + wrap_once(bz + dz, nz)) * nx;
          for (int k = 0, bx = bx_first; k <= bx_hi - bx_lo; ++k, bx = bx + 1 == nx ? 0 : bx + 1) {
            const int b = row_slab + bx;
            // A bin's grains are in index order (the counting sort is stable): those up to a
            // are skipped at once, and the whole bin when its last one is, as are the bins
            // before a's own in the bin order that the run renumbers the grains along.
            const std::uint32_t s_end = head[b + 1];
            std::uint32_t s = head[b];
            if (s == s_end || sorted[s_end - 1] <= a) continue;
            while (sorted[s] <= a) ++s;
            for (; s < s_end; ++s) {
              const std::uint32_t c = sorted[s];
              int image_y = 0;
              if (norm2(cell.nearest_image_in_cell(r - position[c], image_y)) < r2) found.push_back(c);
            }
          }
        }
      }
      std::sort(found.begin(), found.end());
      for (std::uint32_t c : found) {
        part.i.push_back(a);
        part.j.push_back(c);
      }
    }
  };
  if (threads <= 1) {
    scan(0, n, out);
    return;
  }
  // Each thread scans a contiguous block of grains into its own list; the lists joined in block
  // order are the one-thread list. The buffers belong to the calling thread and are reused.
  static thread_local std::vector<PairIndices> buffer;
  std::vector<PairIndices>& part = buffer;
  part.resize(static_cast<std::size_t>(threads));
  std::size_t team = 1;
#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    team = static_cast<std::size_t>(omp_get_num_threads());
    part[t].i.clear();
    part[t].j.clear();
    // Block t's first grain: at an equal share of `like`'s pairs (any cut gives the same list).
    const auto first = [&](std::size_t u) -> std::uint32_t {
      if (u == 0) return 0;
      if (u >= team) return n;
      if (like.empty()) return static_cast<std::uint32_t>(n * u / team);
      return std::min(n, like[like.size() * u / team]);
    };
    scan(first(t), first(t + 1), part[t]);  // like is sorted: the blocks follow each other
  }
  for (std::size_t t = 0; t < team; ++t) {
    out.i.insert(out.i.end(), part[t].i.begin(), part[t].i.end());
    out.j.insert(out.j.end(), part[t].j.begin(), part[t].j.end());
  }
}

}  // namespace wetgran
