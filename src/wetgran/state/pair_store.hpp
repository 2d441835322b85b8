#pragma once
// The neighbour pairs (half list, i < j) and everything a pair carries from step to step: contact
// history, bridge state, birth times. Stored in the list's order, structure of arrays, and carried
// explicitly across neighbour-list rebuilds by neighbor/verlet_list.cpp (carry_history).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wetgran/model/vec3.hpp"

namespace wetgran {

enum PairFlag : std::uint8_t {
  touching = 1,  ///< h <= 0 at the last step: a contact
  bridged = 2,   ///< carries a liquid bridge
};

struct PairStore {
  std::vector<std::uint32_t> i, j;          ///< grain indices, i < j
  // History (survives rebuilds).
  std::vector<Vec3> tangential_force;       ///< stored elastic F_T on i, a^2 P
  std::vector<double> previous_deflection;  ///< delta at the last step, a
  std::vector<std::uint8_t> flags;          ///< PairFlag bits
  std::vector<double> contact_birth;        ///< time of first touch, t0
  std::vector<double> bridge_birth;         ///< time of bridge formation, t0
  // Force parts of the last step that recorded them (engine/simulation.hpp, ForceParts): read by
  // the observers and snapshots, never by the dynamics.
  std::vector<double> normal_elastic;       ///< F_N^e, a^2 P (0 if not touching)
  std::vector<double> normal_viscous;       ///< F_N^v after the clip, a^2 P
  std::vector<double> capillary;            ///< F_cap <= 0, a^2 P (0 if not bridged)

  [[nodiscard]] std::size_t size() const { return i.size(); }

  /// f(array) for every per-pair array: the one list of them (resize, renumbering).
  template <class F>
  void for_each_array(F&& f) {
    f(i), f(j), f(tangential_force), f(previous_deflection), f(flags), f(contact_birth), f(bridge_birth);
    f(normal_elastic), f(normal_viscous), f(capillary);
  }

  void resize(std::size_t n) {
    for_each_array([n](auto& v) { v.resize(n); });
  }

  [[nodiscard]] bool has_history(std::size_t k) const { return flags[k] != 0; }
};

}  // namespace wetgran
