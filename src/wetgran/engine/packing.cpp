#include "wetgran/engine/packing.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "wetgran/integrate/time_step.hpp"
#include "wetgran/integrate/velocity_verlet.hpp"
#include "wetgran/interact/pair_forces.hpp"
#include "wetgran/neighbor/spatial_order.hpp"
#include "wetgran/neighbor/verlet_list.hpp"

namespace wetgran {

double solid_fraction(std::size_t N, const LeesEdwardsCell& cell) {
  return static_cast<double>(N) * M_PI / 6.0 / cell.volume();
}

Packing random_gas(int N, double phi, double aspect, std::uint64_t seed) {
  const double volume = N * M_PI / 6.0 / phi;
  const double L1 = std::cbrt(volume / aspect);
  Packing packing;
  packing.cell = LeesEdwardsCell(L1, aspect * L1, L1);
  packing.grains.resize(static_cast<std::size_t>(N));

  // Bins of width >= a: a new grain can only overlap grains in its own and adjacent bins.
  const LeesEdwardsCell& cell = packing.cell;
  const int nb[3] = {std::max(1, static_cast<int>(cell.L1())), std::max(1, static_cast<int>(cell.L2())),
                     std::max(1, static_cast<int>(cell.L3()))};
  std::vector<std::vector<int>> bins(static_cast<std::size_t>(nb[0] * nb[1] * nb[2]));
  const auto bin_index = [&](int bx, int by, int bz) {
    bx = (bx % nb[0] + nb[0]) % nb[0];
    by = (by % nb[1] + nb[1]) % nb[1];
    bz = (bz % nb[2] + nb[2]) % nb[2];
    return static_cast<std::size_t>((by * nb[2] + bz) * nb[0] + bx);
  };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const long max_attempts = 1000L * N + 100000;
  long attempts = 0;
  for (int placed = 0; placed < N;) {
    if (++attempts > max_attempts)
      throw std::runtime_error("random_gas: could not place the grains; lower packing.initial_phi");
    const Vec3 r{unit(rng) * cell.L1(), unit(rng) * cell.L2(), unit(rng) * cell.L3()};
    const int b[3] = {static_cast<int>(r.x / cell.L1() * nb[0]), static_cast<int>(r.y / cell.L2() * nb[1]),
                      static_cast<int>(r.z / cell.L3() * nb[2])};
    bool free = true;
    for (int dx = -1; dx <= 1 && free; ++dx)
      for (int dy = -1; dy <= 1 && free; ++dy)
        for (int dz = -1; dz <= 1 && free; ++dz)
          for (int other : bins[bin_index(b[0] + dx, b[1] + dy, b[2] + dz)])
            if (norm2(cell.minimum_image(r - packing.grains.position[other])) < 1.0) {
              free = false;
              break;
            }
    if (!free) continue;
    packing.grains.position[placed] = r;
    bins[bin_index(b[0], b[1], b[2])].push_back(placed);
    ++placed;
  }
  return packing;
}

void compress_isotropically(const SimulationParameters& params, Packing& packing,
                            const std::function<void(double, double, double)>& progress,
                            const CompressionOptions& options) {
  // Frictionless, dry: the contact law alone, with the run's stiffness and damping.
  const HertzMindlin contact =
      HertzMindlin::from_material(params.material.kappa, params.material.nu, 0.0, params.material.zeta);
  const double dt = contact_time_step(contact, 0.0, params.time_step.safety);
  const double tolerance = params.packing.tolerance;
  const double max_rate = params.packing.compression_rate;
  Particles& grains = packing.grains;
  LeesEdwardsCell& cell = packing.cell;
  cell.set_shear_rate(0.0);
  VerletList verlet(1.0, params.neighbor.skin);
  PairStore pairs;
  InteractionEvents events;
  PairLoopInput in{contact, BridgeRule{0.0, true}, dt, 0.0, 0.0};
  PairLoopResult result;
  const NoCapillarity dry;

  const auto pressure = [&](double& kinetic) {
    double ke = 0.0;
    for (const Vec3& v : grains.velocity) ke += norm2(v);
    kinetic = Particles::mass * ke / (3.0 * cell.volume());
    return (result.virial[0][0] + result.virial[1][1] + result.virial[2][2]) / (3.0 * cell.volume()) +
           kinetic;
  };
  // Renumbered along the bins at each rebuild, as Simulation does: in the gas's random order a
  // grain's partners lie anywhere in arrays that at large N exceed the L2 cache (1.53x per step
  // at N = 32 000, docs/performance.md).
  const auto rebuild = [&](double time) {
    if (options.spatial_sort) renumber_along_bins(grains, pairs, cell, verlet.radius());
    verlet.build(grains, cell, time, pairs);
  };
  rebuild(0.0);
  clear_forces(grains);
  compute_pair_forces(in, dry, cell, grains, pairs, events, result);

  const long max_steps = 50'000'000;
  int settled_checks = 0;
  bool holding = false;
  for (long step = 1; step <= max_steps; ++step) {
    double kinetic = 0.0;
    const double p = pressure(kinetic);
    // First-order servo on the volume: full rate in the gas, slowing down as p approaches P. Once
    // p is within half the tolerance the volume is held, so that the grains come to rest, until p
    // leaves the tolerance. Compressing on at a rate ~ (1 - p), however small, keeps the grains
    // rearranging: at N = 32 000 the kinetic pressure then stalls near 3e-5 P, above the
    // 1e-2 x tolerance that ends the compression. (A hold without the latch chatters at its edge.)
    holding = holding ? std::abs(1.0 - p) <= tolerance : std::abs(1.0 - p) < 0.5 * tolerance;
    const double rate = holding ? 0.0 : -max_rate * std::clamp(1.0 - p, -1.0, 1.0);
    const double scale = std::exp(rate * dt);
    kick(grains, 0.5 * dt);
    for (Vec3& r : grains.position) r *= scale;
    cell.set_lengths(cell.L1() * scale, cell.L2() * scale, cell.L3() * scale);
    drift(grains, cell, dt, 1.0);
    verlet.track(grains, cell, dt);
    in.time = step * dt;
    if (verlet.needs_rebuild(cell, in.time)) rebuild(in.time);
    clear_forces(grains);
    compute_pair_forces(in, dry, cell, grains, pairs, events, result);
    kick(grains, 0.5 * dt);
    if (step % 200 == 0) {
      const double p_now = pressure(kinetic);
      if (progress) progress(solid_fraction(grains.size(), cell), p_now, kinetic);
      const bool settled = std::abs(p_now - 1.0) < tolerance && kinetic < 1e-2 * tolerance;
      settled_checks = settled ? settled_checks + 1 : 0;
      if (settled_checks >= 5) {
        packing.pressure = p_now;
        packing.steps = step;
        for (Vec3& v : grains.velocity) v = Vec3{};
        // Ids in index order, as load_packing gives them: a run from this packing and one from
        // its file are the same run.
        for (std::size_t a = 0; a < grains.size(); ++a) grains.id[a] = static_cast<std::uint32_t>(a);
        return;
      }
    }
  }
  throw std::runtime_error("compress_isotropically: no equilibrium reached at P; check material parameters");
}

}  // namespace wetgran
