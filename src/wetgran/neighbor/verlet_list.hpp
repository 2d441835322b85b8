#pragma once
// Verlet list with a skin over the interaction range (a + D0 for wet grains, a for dry ones),
// rebuilt only when some pair's separation could have changed by more than the skin since the
// last build: twice the largest non-affine displacement, plus the affine shear drift across the
// list radius (gammadot * elapsed time * radius), plus the servo's change of L2 across it.
#include <algorithm>
#include <cstddef>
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

  /// Rebuild pairs from the current positions, carrying each surviving pair's history.
  void build(const Particles& grains, const LeesEdwardsCell& cell, double time, PairStore& pairs);

  /// Add one step's non-affine displacement (v - gammadot (x_2 - L2/2) e_1) dt of every grain;
  /// returns the largest single-step displacement of any grain (a blow-up diagnostic) and the
  /// grain that made it. Also keeps the largest displacement since the build, for needs_rebuild.
  /// Any thread count gives the same result.
  double track(const Particles& grains, const LeesEdwardsCell& cell, double dt,
               std::size_t& fastest, int threads = 1);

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
  /// Per-thread results of track(), combined in thread order.
  struct Largest {
    double step2 = 0.0, displacement2 = 0.0;
    std::size_t fastest = 0;
    std::size_t first_nan = std::numeric_limits<std::size_t>::max();  ///< a NaN velocity: blow-up
  };
  std::vector<Largest> largest_;
};

/// Carry the history of pairs present in both lists from `old_pairs` into `pairs`, whose (i, j)
/// are already set, sorted; returns the number of pairs with history absent from the new list.
std::size_t carry_history(const PairStore& old_pairs, PairStore& pairs);

}  // namespace wetgran
