#include "wetgran/neighbor/verlet_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ranges>
#include <utility>

#include <omp.h>

namespace wetgran {

namespace {

/// A pair's (i, j) as one number with the order of the store's sort.
std::uint64_t pair_key(const PairStore& pairs, std::size_t k) { return std::uint64_t{pairs.i[k]} << 32 | pairs.j[k]; }

/// carry_history for the new pairs [k0, k1), whose keys' span holds exactly the old pairs [o0, o1).
std::size_t carry_range(const PairStore& old_pairs, PairStore& pairs, std::size_t k0, std::size_t k1, std::size_t o0,
                        std::size_t o1) {
  std::size_t lost = 0, o = o0;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint64_t key = pair_key(pairs, k);
    for (; o < o1 && pair_key(old_pairs, o) < key; ++o) lost += old_pairs.has_history(o);
    if (o < o1 && pair_key(old_pairs, o) == key) {
      pairs.tangential_force[k] = old_pairs.tangential_force[o];
      pairs.previous_deflection[k] = old_pairs.previous_deflection[o];
      pairs.flags[k] = old_pairs.flags[o];
      pairs.contact_birth[k] = old_pairs.contact_birth[o];
      pairs.bridge_birth[k] = old_pairs.bridge_birth[o];
      pairs.normal_elastic[k] = old_pairs.normal_elastic[o];
      pairs.normal_viscous[k] = old_pairs.normal_viscous[o];
      pairs.capillary[k] = old_pairs.capillary[o];
      ++o;
    } else {
      pairs.tangential_force[k] = {};
      pairs.previous_deflection[k] = {};
      pairs.flags[k] = {};
      pairs.contact_birth[k] = {};
      pairs.bridge_birth[k] = {};
      pairs.normal_elastic[k] = {};
      pairs.normal_viscous[k] = {};
      pairs.capillary[k] = {};
    }
  }
  for (; o < o1; ++o) lost += old_pairs.has_history(o);
  return lost;
}

}  // namespace

std::size_t carry_history(const PairStore& old_pairs, PairStore& pairs, int threads) {
  const std::size_t n_new = pairs.size(), n_old = old_pairs.size();
  // The old pairs from the first whose key is not below new pair k's: where a range starting at
  // k begins in the old list.
  const auto old_from = [&](std::size_t k) -> std::size_t {
    if (k >= n_new) return n_old;
    const std::uint64_t key = pair_key(pairs, k);
    return *std::ranges::partition_point(std::views::iota(std::size_t{0}, n_old),
                                         [&](std::size_t o) { return pair_key(old_pairs, o) < key; });
  };
  const int T = threads < 1 ? 1 : threads;
  std::size_t lost = 0;  // an integer sum: the same in any order
#pragma omp parallel num_threads(T) if (T > 1) reduction(+ : lost)
  {
    const auto t = static_cast<std::size_t>(T > 1 ? omp_get_thread_num() : 0);
    const auto team = static_cast<std::size_t>(T > 1 ? omp_get_num_threads() : 1);
    const std::size_t k0 = n_new * t / team, k1 = n_new * (t + 1) / team;
    // The first range starts at the old list's start, the last ends at its end: old pairs
    // before the first new key or after the last are lost, and counted.
    lost += carry_range(old_pairs, pairs, k0, k1, t == 0 ? 0 : old_from(k0), t + 1 == team ? n_old : old_from(k1));
  }
  return lost;
}

void VerletList::build(const Particles& grains, const LeesEdwardsCell& cell, double time,
                       PairStore& pairs, int threads) {
  find_pairs(grains.position, cell, radius(), scratch_, threads, pairs.i);
  // The new list goes into the previous build's arrays (fresh ones would cost a page fault per
  // 4 KiB at every rebuild): (i, j) swapped in from the search's (refilled at the next build),
  // the other arrays sized, then every one of them written by carry_history.
  PairStore& fresh = spare_;
  std::swap(fresh.i, scratch_.i);
  std::swap(fresh.j, scratch_.j);
  fresh.resize(fresh.i.size());
  lost_history_ += static_cast<long>(carry_history(pairs, fresh, threads));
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
