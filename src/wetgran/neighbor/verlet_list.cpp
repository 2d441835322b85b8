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

double VerletList::combine_tracking(std::size_t& fastest) {
  // Combined in grain order, as one thread would have found them.
  Largest all;
  for (const Largest& p : largest_) {
    all.displacement2 = std::max(all.displacement2, p.displacement2);
    if (p.step2 > all.step2) {
      all.step2 = p.step2;
      all.fastest = p.fastest;
    }
    all.first_nan = std::min(all.first_nan, p.first_nan);
  }
  largest_displacement2_ = all.displacement2;
  if (all.first_nan != std::numeric_limits<std::size_t>::max()) {
    fastest = all.first_nan;
    return std::numeric_limits<double>::quiet_NaN();
  }
  fastest = all.fastest;
  return std::sqrt(all.step2);
}

bool VerletList::needs_rebuild(const LeesEdwardsCell& cell, double time) const {
  const double largest2 = largest_displacement2_;
  const double affine = std::abs(cell.shear_rate()) * (time - build_time_) * radius();
  const double dilation = std::abs(cell.L2() / build_L2_ - 1.0) * radius();
  return 2.0 * std::sqrt(largest2) + affine + dilation > skin_;
}

}  // namespace wetgran
