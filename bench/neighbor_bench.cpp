// Micro-benchmarks of the neighbour-list rebuild, which runs every ~225 steps of the dry workload (docs/performance.md):
// the cell-list search, the spatial renumbering, and the whole VerletList::build with the carry of
// history, on 1 and 2 threads. N = 4000 grains at the solid fraction of the sheared dry workload,
// list radius 1.1 a (range 1 + skin 0.1), in a cell with a Lees-Edwards offset. Items are grains.
//   build-native/wetgran_bench --benchmark_filter=Rebuild
#include <benchmark/benchmark.h>

#include "dense_configuration.hpp"
#include "wetgran/neighbor/cell_list.hpp"
#include "wetgran/neighbor/spatial_order.hpp"
#include "wetgran/neighbor/verlet_list.hpp"

using namespace wetgran;
using wetgran::bench::Configuration;
using wetgran::bench::dense_configuration;

namespace {

constexpr double list_radius = 1.1;

void items(benchmark::State& state, const Configuration& c) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * c.grains.size()));
}

void find_pairs_of(benchmark::State& state, const Configuration& c) {
  PairIndices out;
  for (auto _ : state) {
    find_pairs(c.grains.position, c.cell, list_radius, out, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(out.i.data());
  }
  state.counters["pairs"] = static_cast<double>(out.i.size());
  items(state, c);
}

void BM_RebuildFindPairs(benchmark::State& state) { find_pairs_of(state, dense_configuration(10)); }
BENCHMARK(BM_RebuildFindPairs)->Arg(1)->Arg(2)->UseRealTime();

void BM_RebuildFindPairsInBinOrder(benchmark::State& state) {
  // The grains in bin order, as they are at every rebuild of a run (Simulation renumbers first).
  Configuration c = dense_configuration(10);
  PairStore no_pairs;
  renumber_along_bins(c.grains, no_pairs, c.cell, list_radius);
  find_pairs_of(state, c);
}
BENCHMARK(BM_RebuildFindPairsInBinOrder)->Arg(1)->Arg(2)->UseRealTime();

void BM_RebuildRenumber(benchmark::State& state) {
  // The grains are already in bin order, as they are at every rebuild but the first.
  Configuration c = dense_configuration(10);
  VerletList verlet(1.0, list_radius - 1.0);
  PairStore pairs;
  renumber_along_bins(c.grains, pairs, c.cell, list_radius);
  verlet.build(c.grains, c.cell, 0.0, pairs);
  for (auto _ : state) {
    const auto new_index = renumber_along_bins(c.grains, pairs, c.cell, list_radius);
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
