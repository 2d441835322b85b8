#include "wetgran/io/summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "wetgran/engine/dynamics_revision.hpp"
#include "wetgran/measure/blocking.hpp"

namespace wetgran {

std::size_t first_steady_row(const TimeSeries& series, double strain_discarded) {
  const std::size_t strain = series.column("strain");
  std::size_t r = 0;
  while (r < series.rows() && series.values()[r * series.columns().size() + strain] < strain_discarded - 1e-12)
    ++r;
  return r;
}

namespace {

nlohmann::json entry_of(const BlockingEstimate& e, double mean) {
  nlohmann::json entry;
  entry["mean"] = std::isfinite(mean) ? nlohmann::json(mean) : nlohmann::json(nullptr);
  entry["error"] = std::isfinite(e.error) ? nlohmann::json(e.error) : nlohmann::json(nullptr);
  entry["blocks"] = e.blocks;
  entry["plateau"] = e.plateau;
  return entry;
}

bool has_column(const TimeSeries& series, const std::string& name) {
  const auto& c = series.columns();
  return std::find(c.begin(), c.end(), name) != c.end();
}

/// R = -<a>/<b> over the steady rows, the ratio of the steady stresses that MODEL.md 4 defines
/// (mu* = -sigma_12/sigma_22, beta = -sigma^cap_22/sigma_22), not the mean of the rows' ratios
/// -a_k/b_k: that one is biased upward by about the relative variance of b (a servo whose sigma_22
/// scattered by 15 % of P raised it by ~0.5 %, a banded flow's by a factor of 3;
/// docs/measurements_math.md). Its error is the blocking error of the linearised series
/// -(a_k + R b_k) / <b>, whose mean is 0 and whose fluctuations are those of the estimate.
nlohmann::json ratio_of_means(const TimeSeries& series, const std::string& a, const std::string& b,
                              std::size_t first) {
  const std::vector<double> x = series.column_values(series.column(a), first);
  const std::vector<double> y = series.column_values(series.column(b), first);
  double sx = 0.0, sy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
  }
  const double n = static_cast<double>(x.size());
  const double mean_b = sy / n;
  const double ratio = -sx / sy;
  std::vector<double> linear(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) linear[k] = -(x[k] + ratio * y[k]) / mean_b;
  return entry_of(blocking_estimate(linear), ratio);
}

/// The columns that are ratios of two stresses (MODEL.md 4): summarised by ratio_of_means.
struct StressRatio {
  const char* name;
  const char* numerator;
  const char* denominator;
};
constexpr StressRatio stress_ratios[] = {{"mu", "sigma_xy", "sigma_yy"}, {"beta", "sigma_yy_cap", "sigma_yy"}};

/// The ratio that column `name` holds, if the series has both of its stresses.
const StressRatio* stress_ratio_of(const TimeSeries& series, const std::string& name) {
  for (const StressRatio& r : stress_ratios)
    if (name == r.name && has_column(series, r.numerator) && has_column(series, r.denominator)) return &r;
  return nullptr;
}

}  // namespace

nlohmann::json make_summary(const TimeSeries& series, const RunFacts& facts) {
  nlohmann::json s;
  const std::size_t first = first_steady_row(series, facts.strain_discarded);
  s["strain_discarded"] = facts.strain_discarded;
  s["transient_auto"] = facts.transient_auto;
  s["steps"] = facts.steps;
  s["dt"] = facts.dt;
  s["N"] = facts.N;
  s["packing_phi"] = facts.packing_phi;
  s["dynamics_revision"] = dynamics_revision;  // a resume across revisions is refused: one for the run
  s["wall_seconds"] = facts.wall_seconds;
  s["particle_steps_per_second"] =
      facts.wall_seconds > 0 ? static_cast<double>(facts.N) * static_cast<double>(facts.steps) / facts.wall_seconds
                             : 0.0;
  s["steady_rows"] = series.rows() - first;
  bool all_plateau = true;
  const bool steady = series.rows() > first;
  for (std::size_t c = 0; c < series.columns().size(); ++c) {
    const std::string& name = series.columns()[c];
    if (name == "strain" || name == "time") continue;
    if (const StressRatio* ratio = stress_ratio_of(series, name); ratio && steady) {
      s[name] = ratio_of_means(series, ratio->numerator, ratio->denominator, first);
      continue;
    }
    const BlockingEstimate e = blocking_estimate(series.column_values(c, first));
    s[name] = entry_of(e, e.mean);
  }
  for (const std::string& name : series.columns())
    if (name != "strain" && name != "time") all_plateau = all_plateau && s[name].value("plateau", false);
  // A series too short for a blocking plateau is flagged, not hidden.
  s["errors_reliable"] = all_plateau;
  return s;
}

void write_summary(const std::filesystem::path& file, const nlohmann::json& summary) {
  std::ofstream out(file, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << summary.dump(2) << "\n";
}

}  // namespace wetgran
