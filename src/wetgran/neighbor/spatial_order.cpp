#include "wetgran/neighbor/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "wetgran/neighbor/bins.hpp"

namespace wetgran {
namespace {

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  // The permuted copy goes into the memory of the previous call's array of this type (swapped
  // out): fresh arrays at every rebuild would cost a page fault per 4 KiB.
  static thread_local std::vector<T> out;
  out.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

}  // namespace

std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& position, const LeesEdwardsCell& cell,
                                         double bin_width) {
  const int nx = std::max(1, static_cast<int>(std::floor(cell.L1() / bin_width)));
  const int ny = std::max(1, static_cast<int>(std::floor(cell.L2() / bin_width)));
  const int nz = std::max(1, static_cast<int>(std::floor(cell.L3() / bin_width)));
  const double wx = cell.L1() / nx, wy = cell.L2() / ny, wz = cell.L3() / nz;
  std::vector<std::uint32_t> bin(position.size());
  for (std::size_t a = 0; a < position.size(); ++a) {
    const Vec3& r = position[a];
    bin[a] = static_cast<std::uint32_t>((bin_of(r.y, wy, ny) * nz + bin_of(r.z, wz, nz)) * nx + bin_of(r.x, wx, nx));
  }
  // A counting sort: stable within a bin, and O(N) (it runs at every list rebuild).
  std::vector<std::uint32_t> next(static_cast<std::size_t>(nx) * ny * nz + 1, 0);
  for (std::uint32_t b : bin) ++next[b + 1];
  std::partial_sum(next.begin(), next.end(), next.begin());
  std::vector<std::uint32_t> order(position.size());
  for (std::size_t a = 0; a < position.size(); ++a) order[next[bin[a]]++] = static_cast<std::uint32_t>(a);
  return order;
}

std::vector<std::uint32_t> renumber_grains(const std::vector<std::uint32_t>& order, Particles& grains,
                                           PairStore& pairs) {
  std::vector<std::uint32_t> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = static_cast<std::uint32_t>(k);
  grains.for_each_array([&](auto& v) { permute(v, order); });

  const std::size_t n = pairs.size();
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t i = new_index[pairs.i[k]], j = new_index[pairs.j[k]];
    if (i > j) {
      std::swap(i, j);
      pairs.tangential_force[k] = -pairs.tangential_force[k];
    }
    pairs.i[k] = i;
    pairs.j[k] = j;
  }
  // Sorted by (i, j): a counting sort by i, then each grain's few partners by j. Keys are unique,
  // so this is the one order any sort gives, in O(pairs) instead of O(pairs log pairs).
  std::vector<std::uint32_t> first(order.size() + 1, 0);
  for (std::size_t k = 0; k < n; ++k) ++first[pairs.i[k] + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  std::vector<std::uint32_t> by_key(n), fill(first.begin(), first.end() - 1);
  for (std::size_t k = 0; k < n; ++k) by_key[fill[pairs.i[k]]++] = static_cast<std::uint32_t>(k);
  for (std::size_t a = 0; a < order.size(); ++a) {
    const auto by_j = [&](std::uint32_t p, std::uint32_t q) { return pairs.j[p] < pairs.j[q]; };
    std::sort(by_key.begin() + first[a], by_key.begin() + first[a + 1], by_j);
  }
  pairs.for_each_array([&](auto& v) { permute(v, by_key); });
  return new_index;
}

}  // namespace wetgran
