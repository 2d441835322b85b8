// Micro-benchmark of the contact law on a batch of contacts (interact/contact_batch.hpp), the
// vectorised part of the pair loop, apart from its gathers and scatters: a quarter of the dry
// step on 1 thread, bound by its chains of divisions and roots (docs/performance.md). A batch
// of 64 contacts of the dry workload (kappa = 8400, deflections ~1e-3 a, stored tangential
// forces, half of them unloading) is evaluated again and again in L1. The law is branch-free,
// so its cost does not depend on which contacts slide. Items are contacts.
//   build-native/wetgran_bench --benchmark_filter=ContactLaw
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "wetgran/interact/contact_batch.hpp"

using namespace wetgran;

namespace {

ContactBatch dry_workload_batch() {
  ContactBatch b;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), deflection(2e-4, 2e-3);
  std::normal_distribution<double> fluctuation(0.0, 0.01), force(0.0, 0.05);
  b.size = ContactBatch::capacity;
  for (std::size_t c = 0; c < b.size; ++c) {
    Vec3 n{unit(rng), unit(rng), unit(rng)};
    n *= 1.0 / std::sqrt(norm2(n));
    const double delta = deflection(rng);
    b.pair[c] = static_cast<std::uint32_t>(c);
    b.i[c] = static_cast<std::uint32_t>(2 * c);
    b.j[c] = static_cast<std::uint32_t>(2 * c + 1);
    b.dist[c] = 1.0 - delta;
    b.dx[c] = b.dist[c] * n.x;
    b.dy[c] = b.dist[c] * n.y;
    b.dz[c] = b.dist[c] * n.z;
    b.dvx[c] = fluctuation(rng);
    b.dvy[c] = fluctuation(rng);
    b.dvz[c] = fluctuation(rng);
    b.wx[c] = fluctuation(rng);
    b.wy[c] = fluctuation(rng);
    b.wz[c] = fluctuation(rng);
    Vec3 ft{force(rng), force(rng), force(rng)};
    ft -= dot(ft, n) * n;
    b.ftx[c] = ft.x;
    b.fty[c] = ft.y;
    b.ftz[c] = ft.z;
    b.previous[c] = c % 2 ? delta * 1.01 : delta * 0.99;
    b.capillary[c] = 0.0;
  }
  return b;
}

void BM_ContactLaw(benchmark::State& state) {
  const HertzMindlin contact = HertzMindlin::from_material(8400.0, 0.3, 0.3, 1.0);
  const ContactBatch start = dry_workload_batch();
  ContactBatch batch = start;
  BatchVirial virial;
  for (auto _ : state) {
    evaluate_contacts(contact, 1e-3, batch, virial);
    benchmark::DoNotOptimize(batch.fx);
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(virial);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * batch.size));
}
BENCHMARK(BM_ContactLaw);

}  // namespace
