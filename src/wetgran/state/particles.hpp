#pragma once
// The grains, as a structure of arrays. All grains have diameter a = 1 and mass m = 1 (MODEL.md 1).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wetgran/model/vec3.hpp"

namespace wetgran {

struct Particles {
  std::vector<Vec3> position;  ///< in [0, L1) x [0, L2) x [0, L3), in a
  std::vector<Vec3> velocity;  ///< total (lab) velocity, in a/t0
  std::vector<Vec3> spin;      ///< angular velocity, in 1/t0
  std::vector<Vec3> force;     ///< total force, in a^2 P
  std::vector<Vec3> torque;    ///< total torque, in a^3 P
  std::vector<std::uint32_t> id;  ///< stable identity (grains may be reordered for locality)

  static constexpr double mass = 1.0;                ///< m
  static constexpr double diameter = 1.0;            ///< a
  static constexpr double moment_of_inertia = 0.1;   ///< m a^2 / 10

  [[nodiscard]] std::size_t size() const { return position.size(); }

  /// f(array) for every per-grain array: the one list of them (resize, renumbering).
  template <class F>
  void for_each_array(F&& f) {
    f(position), f(velocity), f(spin), f(force), f(torque), f(id);
  }

  void resize(std::size_t n) {
    for_each_array([n](auto& v) { v.resize(n); });
    for (std::size_t k = 0; k < n; ++k) id[k] = static_cast<std::uint32_t>(k);
  }
};

}  // namespace wetgran
