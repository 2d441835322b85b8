#include "wetgran/measure/time_series_row.hpp"

#include <cmath>
#include <iterator>
#include <span>

#include "wetgran/engine/packing.hpp"
#include "wetgran/measure/fabric.hpp"
#include "wetgran/measure/interaction_counts.hpp"
#include "wetgran/measure/pair_geometry.hpp"
#include "wetgran/measure/stress.hpp"

namespace wetgran {
namespace {

constexpr const auto& components = stress_components;
// The parts of the time-series columns: all but the total.
constexpr std::span<const NamedStressPart> parts{named_stress_parts + 1, std::size(named_stress_parts) - 1};

void push_fabric(std::vector<double>& row, const FabricTensor& f) {
  for (double v : {f.F11, f.F22, f.F33, f.F12, f.F13, f.F23}) row.push_back(v);
}

}  // namespace

NormalForceMeans normal_force_means(const Simulation& sim) {
  const PairStore& pairs = sim.pairs();
  double sum_fn = 0.0, sum_fnh_d = 0.0;
  long n = 0, n_d = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (pairs.flags[k] == 0) continue;
    const double fn = pairs.normal_elastic[k] + pairs.normal_viscous[k] + pairs.capillary[k];
    sum_fn += fn;
    ++n;
    if (!(pairs.flags[k] & PairFlag::touching)) {
      sum_fnh_d += fn * pair_geometry(sim.grains(), sim.cell(), pairs.i[k], pairs.j[k]).gap;
      ++n_d;
    }
  }
  NormalForceMeans m;
  if (n > 0) m.F_N = sum_fn / static_cast<double>(n);
  if (n_d > 0) m.F_N_h_d = sum_fnh_d / static_cast<double>(n_d);
  const double N = static_cast<double>(sim.grains().size());
  const double phi = solid_fraction(sim.grains().size(), sim.cell());
  const double z = 2.0 * static_cast<double>(n) / N, z_d = 2.0 * static_cast<double>(n_d) / N;
  // MODEL.md 4 with a = 1: each pair's F_ij . r_ij = F_N (a + h), and N/Omega = 6 Phi / (pi a^3).
  m.p_check = phi * z * m.F_N / M_PI + phi * z_d * m.F_N_h_d / M_PI;
  return m;
}

std::vector<std::string> time_series_columns(const MeasureParameters& measure) {
  std::vector<std::string> c = {"strain", "time", "L2", "phi"};
  for (const auto& comp : components) c.push_back(std::string("sigma_") + comp.name);
  for (const char* name : {"p", "mu", "N1", "N2", "z_c", "z_d", "z", "rattlers", "kinetic_fraction",
                           "F_N_mean", "F_N_h_d_mean", "p_check_error"})
    c.emplace_back(name);
  if (measure.stress_parts) {
    c.emplace_back("beta");
    for (const auto& part : parts)
      for (const auto& comp : {components[0], components[1], components[2], components[3]})
        c.push_back(std::string("sigma_") + comp.name + "_" + part.name);
  }
  if (measure.fabric)
    for (const char* set : {"c", "d"})
      for (const auto& comp : components) c.push_back(std::string("F_") + set + "_" + comp.name);
  return c;
}

std::vector<double> observe_row(const Simulation& sim, const MeasureParameters& measure) {
  return observe_row(sim, measure, measure_stress(sim.grains(), sim.pairs(), sim.cell()));
}

std::vector<double> observe_row(const Simulation& sim, const MeasureParameters& measure,
                                const StressParts& s) {
  require_current_force_parts(sim, "a time-series row");
  const InteractionCounts z = count_interactions(sim.pairs(), sim.grains().size());
  const Tensor& t = s.total;
  std::vector<double> row = {sim.strain(), sim.time(), sim.cell().L2(),
                             solid_fraction(sim.grains().size(), sim.cell())};
  for (const auto& comp : components) row.push_back(t[comp.a][comp.b]);
  const double p = (t[0][0] + t[1][1] + t[2][2]) / 3.0;
  row.push_back(p);
  row.push_back(-t[0][1] / t[1][1]);  // mu* = -sigma_12 / sigma_22
  row.push_back(t[0][0] - t[1][1]);   // N1 = sigma_11 - sigma_22, in P
  row.push_back(t[1][1] - t[2][2]);   // N2 = sigma_22 - sigma_33
  row.push_back(z.z_c);
  row.push_back(z.z_d);
  row.push_back(z.z_c + z.z_d);
  row.push_back(z.rattler_fraction);
  row.push_back(t[0][1] != 0.0 ? s.kinetic[0][1] / t[0][1] : 0.0);
  const NormalForceMeans f = normal_force_means(sim);
  row.push_back(f.F_N);
  row.push_back(f.F_N_h_d);
  row.push_back(p != 0.0 ? (f.p_check - p) / p : 0.0);
  if (measure.stress_parts) {
    row.push_back(-s.capillary[1][1] / t[1][1]);  // beta = -sigma^cap_22 / sigma_22
    for (const auto& part : parts)
      for (const auto& comp : {components[0], components[1], components[2], components[3]})
        row.push_back((s.*(part.tensor))[comp.a][comp.b]);
  }
  if (measure.fabric) {
    std::vector<Vec3> contact, distant;
    const PairStore& pairs = sim.pairs();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if (pairs.flags[k] == 0) continue;
      const Vec3 r = sim.cell().minimum_image(sim.grains().position[pairs.i[k]] - sim.grains().position[pairs.j[k]]);
      ((pairs.flags[k] & PairFlag::touching) ? contact : distant).push_back(r);
    }
    push_fabric(row, fabric_tensor(contact));  // F^c
    push_fabric(row, fabric_tensor(distant));  // F^d
  }
  return row;
}

}  // namespace wetgran
