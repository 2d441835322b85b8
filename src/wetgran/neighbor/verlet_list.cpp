#include "wetgran/neighbor/verlet_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <omp.h>

namespace wetgran {

std::size_t carry_history(const PairStore& old_pairs, PairStore& pairs) {
  std::size_t lost = 0;
  std::size_t k = 0;
  const std::size_t n_new = pairs.size();
  for (std::size_t o = 0; o < old_pairs.size(); ++o) {
    const auto key_old = std::make_pair(old_pairs.i[o], old_pairs.j[o]);
    while (k < n_new && std::make_pair(pairs.i[k], pairs.j[k]) < key_old) ++k;
    if (k < n_new && std::make_pair(pairs.i[k], pairs.j[k]) == key_old) {
      pairs.tangential_force[k] = old_pairs.tangential_force[o];
      pairs.previous_deflection[k] = old_pairs.previous_deflection[o];
      pairs.flags[k] = old_pairs.flags[o];
      pairs.contact_birth[k] = old_pairs.contact_birth[o];
      pairs.bridge_birth[k] = old_pairs.bridge_birth[o];
      pairs.normal_elastic[k] = old_pairs.normal_elastic[o];
      pairs.normal_viscous[k] = old_pairs.normal_viscous[o];
      pairs.capillary[k] = old_pairs.capillary[o];
    } else if (old_pairs.has_history(o)) {
      ++lost;
    }
  }
  return lost;
}

void VerletList::build(const Particles& grains, const LeesEdwardsCell& cell, double time,
                       PairStore& pairs, int threads) {
  find_pairs(grains.position, cell, radius(), scratch_, threads);
  // The new list goes into the previous build's arrays: fresh ones would cost a page fault per
  // 4 KiB at every rebuild.
  PairStore& fresh = spare_;
  fresh.clear_to(scratch_.i.size());
  fresh.i = scratch_.i;
  fresh.j = scratch_.j;
  lost_history_ += static_cast<long>(carry_history(pairs, fresh));
  std::swap(pairs, fresh);
  displacement_.assign(grains.size(), Vec3{});
  largest_displacement2_ = 0.0;
  build_time_ = time;
  build_L2_ = cell.L2();
  ++builds_;
}

double VerletList::combine_tracking() {
  const auto largest = [](double a, double b) { return std::isnan(a) || std::isnan(b) ? a + b : std::max(a, b); };
  Largest all;
  for (const Largest& p : largest_) {
    all.displacement2 = largest(all.displacement2, p.displacement2);
    all.step2 = largest(all.step2, p.step2);
  }
  largest_displacement2_ = all.displacement2;
  return std::sqrt(all.step2);
}

std::size_t VerletList::fastest_grain(const Particles& grains, const LeesEdwardsCell& cell, double dt) {
  const double gammadot = cell.shear_rate(), centre = 0.5 * cell.L2();
  std::size_t fastest = 0;
  double largest2 = 0.0;
  for (std::size_t a = 0; a < grains.size(); ++a) {
    const double s2 = norm2(non_affine_step(grains.velocity[a], grains.position[a], gammadot, centre, dt));
    if (std::isnan(s2)) return a;
    if (s2 > largest2) {
      largest2 = s2;
      fastest = a;
    }
  }
  return fastest;
}

bool VerletList::needs_rebuild(const LeesEdwardsCell& cell, double time) const {
  const double largest2 = largest_displacement2_;
  const double affine = std::abs(cell.shear_rate()) * (time - build_time_) * radius();
  const double dilation = std::abs(cell.L2() / build_L2_ - 1.0) * radius();
  return 2.0 * std::sqrt(largest2) + affine + dilation > skin_;
}

}  // namespace wetgran
