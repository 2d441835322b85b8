#pragma once
// Verlet list with a skin over the interaction range (a + D0 for wet grains, a for dry ones),
// rebuilt only when some pair's separation could have changed by more than the skin since the
// last build: twice the largest non-affine displacement, plus the affine shear drift across the
// list radius (gammadot * elapsed time * radius), plus the servo's change of L2 across it.
#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "wetgran/cell/lees_edwards_cell.hpp"
#include "wetgran/neighbor/cell_list.hpp"
#include "wetgran/state/pair_store.hpp"
#include "wetgran/state/particles.hpp"

namespace wetgran {

class VerletList {
 public:
  VerletList() = default;
  /// range: largest centre distance at which a pair can interact (a + D0), in a; skin in a.
  VerletList(double range, double skin) : range_(range), skin_(skin) {}

  [[nodiscard]] double radius() const { return range_ + skin_; }
  [[nodiscard]] double skin() const { return skin_; }
  [[nodiscard]] long builds() const { return builds_; }
  /// Pairs with history that fell out of the list at a rebuild (must stay 0; a diagnostic).
  [[nodiscard]] long lost_history() const { return lost_history_; }

  /// Rebuild pairs from the current positions, carrying each surviving pair's history. The
  /// search runs on `threads` threads; the list is the same for any count.
  void build(const Particles& grains, const LeesEdwardsCell& cell, double time, PairStore& pairs,
             int threads = 1);

  /// Add one step's non-affine displacement (v - gammadot (x_2 - L2/2) e_1) dt of every grain;
  /// returns the largest single-step displacement of any grain, NaN if any is NaN (a blow-up
  /// diagnostic: fastest_grain says which grain). Also keeps the largest displacement since the
  /// build, for needs_rebuild. Any thread count gives the same result.
  double track(const Particles& grains, const LeesEdwardsCell& cell, double dt, int threads = 1);
  /// track() inside a parallel region of at most `threads` threads that the caller runs:
  /// start_tracking(threads) before it, track_block(...) by each thread t on its grains [a0, a1)
  /// (the blocks covering every grain once), finish_tracking() after it for the largest step.
  void start_tracking(int threads) { largest_.assign(static_cast<std::size_t>(threads < 1 ? 1 : threads), Largest{}); }
  void track_block(const Particles& grains, const LeesEdwardsCell& cell, double dt, std::size_t a0,
                   std::size_t a1, std::size_t t);
  double finish_tracking() { return combine_tracking(); }
  /// The grain whose step, as track() took it with these grains and cell, is the largest (the
  /// first such), or the first whose step is NaN. A second pass, for the rare blow-up report:
  /// track() itself keeps no index, so that its loop vectorises.
  [[nodiscard]] static std::size_t fastest_grain(const Particles& grains, const LeesEdwardsCell& cell,
                                                 double dt);

  [[nodiscard]] bool needs_rebuild(const LeesEdwardsCell& cell, double time) const;

  /// State needed to resume exactly (checkpoints).
  struct Tracking {
    std::vector<Vec3> displacement;
    double build_time = 0.0;
    double build_L2 = 1.0;
    long builds = 0;
  };
  [[nodiscard]] Tracking tracking() const {
    return {displacement_, build_time_, build_L2_, builds_};
  }
  void restore(const Tracking& t) {
    displacement_ = t.displacement;
    largest_displacement2_ = 0.0;
    for (const Vec3& u : displacement_) largest_displacement2_ = std::max(largest_displacement2_, norm2(u));
    build_time_ = t.build_time;
    build_L2_ = t.build_L2;
    builds_ = t.builds;
  }

 private:
  double range_ = 1.0;
  double skin_ = 0.1;
  std::vector<Vec3> displacement_;
  double largest_displacement2_ = 0.0;  ///< max over grains of |displacement|^2
  double build_time_ = 0.0;
  double build_L2_ = 1.0;
  long builds_ = 0;
  long lost_history_ = 0;
  PairIndices scratch_;
  PairStore spare_;  ///< the arrays of the list before the last build, reused by the next one
  /// Per-thread results of track(): maxima are exact, so their order does not matter. NaN if
  /// any grain's was.
  struct Largest {
    double step2 = 0.0, displacement2 = 0.0;
  };
  std::vector<Largest> largest_;
  /// The per-thread results of track() combined: the largest step.
  double combine_tracking();
};

/// The non-affine step of a grain over dt, as track() and fastest_grain() take it. (Written per
/// component: a copy of the whole Vec3 would keep the loop of track() from vectorising.)
inline Vec3 non_affine_step(const Vec3& velocity, const Vec3& position, double gammadot, double centre,
                            double dt) {
  return Vec3{(velocity.x - gammadot * (position.y - centre)) * dt, velocity.y * dt, velocity.z * dt};
}

inline void VerletList::track_block(const Particles& grains, const LeesEdwardsCell& cell, double dt,
                                    std::size_t a0, std::size_t a1, std::size_t t) {
  const double gammadot = cell.shear_rate();
  const double centre = 0.5 * cell.L2();
  // The maxima are taken on the bits: for doubles >= 0 (squares) their order as unsigned
  // integers is that of the values, and any NaN orders above every number. An integer maximum
  // with no index kept is a loop the compiler vectorises; a running maximum of doubles with
  // the index of its grain is not.
  std::uint64_t step2 = 0, displacement2 = 0;
  const Vec3* velocity = grains.velocity.data();
  const Vec3* position = grains.position.data();
  Vec3* displacement = displacement_.data();
  for (std::size_t a = a0; a < a1; ++a) {
    const Vec3 step = non_affine_step(velocity[a], position[a], gammadot, centre, dt);
    displacement[a] += step;
    step2 = std::max(step2, std::bit_cast<std::uint64_t>(norm2(step)));
    displacement2 = std::max(displacement2, std::bit_cast<std::uint64_t>(norm2(displacement[a])));
  }
  largest_[t] = Largest{std::bit_cast<double>(step2), std::bit_cast<double>(displacement2)};
}

inline double VerletList::track(const Particles& grains, const LeesEdwardsCell& cell, double dt, int threads) {
  const std::size_t n = grains.size();
  const int T = threads < 1 ? 1 : threads;
  start_tracking(T);  // a member: no allocation in the step
#pragma omp parallel num_threads(T) if (T > 1)
  {
    const int t = T > 1 ? omp_get_thread_num() : 0;
    const int team = T > 1 ? omp_get_num_threads() : 1;  // the team granted may be smaller than T
    track_block(grains, cell, dt, n * t / team, n * (t + 1) / team, static_cast<std::size_t>(t));
  }
  return finish_tracking();
}

/// Carry the history of pairs present in both lists from `old_pairs` into `pairs`, whose (i, j)
/// are already set, sorted, and clear it for the others: every history array of `pairs` is
/// written. Returns the number of pairs with history absent from the new list. On `threads`
/// threads, each on a range of the new list merged with its span of the old one: the same store
/// and count on any count.
std::size_t carry_history(const PairStore& old_pairs, PairStore& pairs, int threads = 1);

}  // namespace wetgran
