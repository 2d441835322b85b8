#include "wetgran/neighbor/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wetgran {
namespace {

int bin_of(double x, double width, int count) {
  const int b = static_cast<int>(std::floor(x / width));
  return b < 0 ? 0 : (b >= count ? count - 1 : b);
}

template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v = std::move(out);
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
  std::vector<std::uint32_t> order(position.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t p, std::uint32_t q) { return bin[p] < bin[q]; });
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
  std::vector<std::uint32_t> by_key(n);
  std::iota(by_key.begin(), by_key.end(), 0u);
  std::sort(by_key.begin(), by_key.end(), [&](std::uint32_t p, std::uint32_t q) {
    return pairs.i[p] != pairs.i[q] ? pairs.i[p] < pairs.i[q] : pairs.j[p] < pairs.j[q];
  });
  pairs.for_each_array([&](auto& v) { permute(v, by_key); });
  return new_index;
}

}  // namespace wetgran
