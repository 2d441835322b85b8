#include "wetgran/measure/coordination_observer.hpp"

#include <algorithm>
#include <cmath>

#include "wetgran/measure/coordination_curve.hpp"
#include "wetgran/measure/interaction_counts.hpp"

namespace wetgran {

CoordinationObserver::CoordinationObserver(double D0, const SteadyWindowRule& rule, double h_max,
                                           std::size_t points)
    : D0_(D0), rule_(rule), grid_(coordination_gap_grid(h_max, points)) {
  acc_.steady.width = grid_.size();
}

void CoordinationObserver::sample(const Simulation& sim, long row, std::vector<double>& row_values) {
  const Particles& g = sim.grains();
  const LeesEdwardsCell& cell = sim.cell();
  const double a = Particles::diameter;
  const double wanted = std::max(grid_.back(), D0_);
  // find_pairs needs radius < min(L)/2; pairs at distance < radius are found, so a hair above
  // a + wanted catches every gap <= wanted.
  const double limit = 0.5 * std::min({cell.L1(), cell.L2(), cell.L3()}) * (1.0 - 1e-9);
  const double radius = std::min(a + wanted + 1e-9, limit);
  const double reach = radius - a;  // gaps up to here are complete (strictly below)
  scratch_.i.clear();
  scratch_.j.clear();
  find_pairs(g.position, cell, radius, scratch_, sim.threads());  // the same list on any count
  gaps_.clear();
  for (std::size_t k = 0; k < scratch_.i.size(); ++k)
    gaps_.push_back(norm(cell.minimum_image(g.position[scratch_.i[k]] - g.position[scratch_.j[k]])) - a);
  std::vector<double> z = coordination_curve(gaps_, g.size(), grid_);
  for (std::size_t k = 0; k < grid_.size(); ++k)
    if (grid_[k] >= reach) z[k] = std::nan("");

  const double N = static_cast<double>(g.size());
  const auto near = static_cast<double>(std::count_if(gaps_.begin(), gaps_.end(), [&](double h) { return h <= D0_; }));
  const double z_D0 = D0_ < reach ? 2.0 * near / N : std::nan("");
  const InteractionCounts counts = count_interactions(sim.pairs(), g.size());
  const double denominator = z_D0 - counts.z_c;
  row_values.push_back(z_D0);
  row_values.push_back(std::isnan(z_D0) ? z_D0 : denominator > 0.0 ? counts.z_d / denominator : 0.0);

  if (rule_.may_be_steady(row, sim.strain())) acc_.steady.add(row, z);
}

CoordinationResult CoordinationObserver::result(long first_row) const {
  CoordinationResult r;
  r.first_row = first_row;
  r.samples = acc_.steady.count_from(first_row);
  r.h = grid_;
  for (std::size_t k = 0; k < grid_.size(); ++k) r.z.push_back(blocking_estimate(acc_.steady.column(k, first_row)));
  return r;
}

}  // namespace wetgran
