#pragma once
// A run's state as the start of another run (wetgran packing --from): the usual protocol for a
// flow whose start from the isotropic packing is itself the question, e.g. a cohesive flow at
// small I that a violent start-up splits into bands (docs/reproduction.md, session 11).
#include "wetgran/engine/packing.hpp"
#include "wetgran/engine/simulation.hpp"

namespace wetgran {

/// The grains where `state` has them, in its cell (Lees-Edwards offset included), at rest: the
/// new run imposes its own affine profile, like on a fresh packing. The pair history (tangential
/// springs, bridges) is not a packing's: the new run forms bridges on contact again. Its pressure
/// is that of the interactions, tr(virial) / (3 V): a packing at rest has no kinetic part.
inline Packing packing_at_rest(const SimulationState& state) {
  Packing packing{state.grains, state.cell, 0.0, state.steps};
  for (auto& v : packing.grains.velocity) v = Vec3{};
  for (auto& w : packing.grains.spin) w = Vec3{};
  for (auto& f : packing.grains.force) f = Vec3{};
  for (auto& t : packing.grains.torque) t = Vec3{};
  packing.pressure = (state.virial[0][0] + state.virial[1][1] + state.virial[2][2]) / (3.0 * state.cell.volume());
  return packing;
}

}  // namespace wetgran
