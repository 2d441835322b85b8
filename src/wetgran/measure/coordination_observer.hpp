#pragma once
// Coordination beyond the interacting pairs (MODEL.md 4): z(h), the mean number of neighbours at
// gap <= h for h = 0 ... 0.2 a (coordination_curve.hpp), time-averaged over the window, and two
// time-series columns, z(D0) and the fraction z_d / (z(D0) - z_c) of the near neighbours
// (0 < h <= D0) that carry a bridge.
//
// The Verlet list is complete only up to the interaction range, so the gaps come from a search
// of radius a + max(0.2 a, D0) (neighbor/cell_list.hpp find_pairs) at each sample, on the run's
// threads (it was the costliest observer of a 2-thread run, run on one). A cell too small for that
// radius (min(L1, L2, L3) / 2 below it) gets NaN beyond the reachable gap.
#include <string>
#include <vector>

#include "wetgran/engine/simulation.hpp"
#include "wetgran/measure/blocking.hpp"
#include "wetgran/measure/steady_window.hpp"
#include "wetgran/neighbor/cell_list.hpp"

namespace wetgran {

struct CoordinationResult {
  long first_row = 0;
  std::size_t samples = 0;
  std::vector<double> h;             ///< gap grid, a
  std::vector<BlockingEstimate> z;   ///< z(h) per grid point
};

class CoordinationObserver {
 public:
  /// D0: rupture distance (a; 0 when dry); h_max, points: the grid of coordination_gap_grid.
  CoordinationObserver(double D0, const SteadyWindowRule& rule, double h_max = 0.2,
                       std::size_t points = 41);

  /// z_D0 = z(D0); z_d_ratio = z_d / (z(D0) - z_c), 0 when no pair has 0 < h <= D0 (always when
  /// dry, D0 = 0).
  [[nodiscard]] static std::vector<std::string> columns() { return {"z_D0", "z_d_ratio"}; }

  void sample(const Simulation& sim, long row, std::vector<double>& row_values);

  struct Accumulators {
    RowTable steady;  ///< z(h) per grid point, rows that may be in the window
  };
  [[nodiscard]] const Accumulators& accumulators() const { return acc_; }
  [[nodiscard]] Accumulators& accumulators() { return acc_; }

  [[nodiscard]] CoordinationResult result(long first_row) const;
  [[nodiscard]] const std::vector<double>& grid() const { return grid_; }

 private:
  double D0_;
  SteadyWindowRule rule_;
  std::vector<double> grid_;
  Accumulators acc_;
  PairIndices scratch_;
  std::vector<double> gaps_;
};

}  // namespace wetgran
