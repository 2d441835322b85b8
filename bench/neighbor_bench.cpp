// Micro-benchmarks of the neighbour-list rebuild, which runs every ~65 steps (docs/performance.md):
// the cell-list search, the spatial renumbering, and the whole VerletList::build with the carry of
// history, on 1 and 2 threads. N = 4000 grains at the solid fraction of the sheared dry workload,
// list radius 1.1 a (range 1 + skin 0.1), in a cell with a Lees-Edwards offset. Items are grains.
//   build-native/wetgran_bench --benchmark_filter=Rebuild
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

#include "wetgran/neighbor/cell_list.hpp"
#include "wetgran/neighbor/spatial_order.hpp"
#include "wetgran/neighbor/verlet_list.hpp"

using namespace wetgran;

namespace {

constexpr double list_radius = 1.1;

struct Configuration {
  Particles grains;
  LeesEdwardsCell cell;
};

/// An FCC lattice at solid fraction 0.58, jittered by up to 0.05 a: each grain has its forward
/// neighbours at 1.08 a, within the list radius, as in the sheared packing (~6 listed pairs per
/// grain). `cells` unit cells per side, 4 grains each.
Configuration dense_configuration(int cells) {
  const double side = std::cbrt(4.0 * (std::numbers::pi / 6.0) / 0.58);
  const double L = cells * side;
  Configuration c{Particles{}, LeesEdwardsCell(L, L, L)};
  c.cell.set_image_offset(0.37 * L);
  c.grains.resize(static_cast<std::size_t>(4 * cells * cells * cells));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::size_t a = 0;
  for (int x = 0; x < cells; ++x)
    for (int y = 0; y < cells; ++y)
      for (int z = 0; z < cells; ++z)
        for (const auto& b : basis) {
          const auto wrap = [L](double u) { return u - L * std::floor(u / L); };
          c.grains.position[a++] = Vec3{wrap((x + b[0] + 0.25) * side + jitter(rng)),
                                        wrap((y + b[1] + 0.25) * side + jitter(rng)),
                                        wrap((z + b[2] + 0.25) * side + jitter(rng))};
        }
  return c;
}

void items(benchmark::State& state, const Configuration& c) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * c.grains.size()));
}

void BM_RebuildFindPairs(benchmark::State& state) {
  const Configuration c = dense_configuration(10);
  PairIndices out;
  for (auto _ : state) {
    find_pairs(c.grains.position, c.cell, list_radius, out, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(out.i.data());
  }
  state.counters["pairs"] = static_cast<double>(out.i.size());
  items(state, c);
}
BENCHMARK(BM_RebuildFindPairs)->Arg(1)->Arg(2)->UseRealTime();

void BM_RebuildRenumber(benchmark::State& state) {
  // The grains are already in bin order, as they are at every rebuild but the first.
  Configuration c = dense_configuration(10);
  VerletList verlet(1.0, list_radius - 1.0);
  PairStore pairs;
  renumber_grains(spatial_order(c.grains.position, c.cell, list_radius), c.grains, pairs);
  verlet.build(c.grains, c.cell, 0.0, pairs);
  for (auto _ : state) {
    const auto new_index = renumber_grains(spatial_order(c.grains.position, c.cell, list_radius), c.grains, pairs);
    benchmark::DoNotOptimize(new_index.data());
  }
  items(state, c);
}
BENCHMARK(BM_RebuildRenumber)->UseRealTime();

void BM_RebuildVerletList(benchmark::State& state) {
  // The whole build: search, then the carry of every pair's history from the previous list.
  Configuration c = dense_configuration(10);
  VerletList verlet(1.0, list_radius - 1.0);
  PairStore pairs;
  const int threads = static_cast<int>(state.range(0));
  verlet.build(c.grains, c.cell, 0.0, pairs, threads);
  for (auto _ : state) {
    verlet.build(c.grains, c.cell, 0.0, pairs, threads);
    benchmark::DoNotOptimize(pairs.i.data());
  }
  items(state, c);
}
BENCHMARK(BM_RebuildVerletList)->Arg(1)->Arg(2)->UseRealTime();

}  // namespace
