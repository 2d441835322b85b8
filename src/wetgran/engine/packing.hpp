#pragma once
// The initial state (MODEL.md 2): a random gas of frictionless dry grains compressed isotropically
// to the pressure P, giving a random dense packing near random close packing (Phi ~ 0.64).
#include <cstdint>
#include <functional>

#include "wetgran/cell/lees_edwards_cell.hpp"
#include "wetgran/model/parameters.hpp"
#include "wetgran/state/particles.hpp"

namespace wetgran {

struct Packing {
  Particles grains;
  LeesEdwardsCell cell;
  double pressure = 0.0;  ///< p = tr(sigma)/3 reached, in P
  long steps = 0;         ///< steps of the compression
};

/// N non-overlapping grains at random in a cell L1 x L2 x L3 with L1 = L3, L2 = aspect L1, at
/// solid fraction phi (random sequential addition; phi must stay below ~0.35).
Packing random_gas(int N, double phi, double aspect, std::uint64_t seed);

/// Solid fraction N pi a^3 / (6 L1 L2 L3).
double solid_fraction(std::size_t N, const LeesEdwardsCell& cell);

/// How compress_isotropically runs. Either choice gives the same compression to round-off (which
/// the chaos of the gas then amplifies into another packing of the same protocol). It runs on one
/// thread: a packing must not depend on the thread count of the run that makes it.
struct CompressionOptions {
  bool spatial_sort = true;  ///< renumber the grains along the cell-list bins at each rebuild
};

/// Compress isotropically, frictionless and dry, until p = P within the tolerance and the grains
/// are at rest. progress(phi, p, kinetic) is called every 200 steps (may be empty); kinetic is
/// the kinetic pressure, which must fall below 1e-2 x tolerance. The packing's grains end in
/// the order of the bins, with ids equal to their indices (as load_packing gives them).
void compress_isotropically(const SimulationParameters& params, Packing& packing,
                            const std::function<void(double, double, double)>& progress = {},
                            const CompressionOptions& options = {});

}  // namespace wetgran
