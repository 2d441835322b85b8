#include "wetgran/measure/observer_set.hpp"

#include <chrono>

#include "wetgran/measure/stress.hpp"
#include "wetgran/measure/time_series_row.hpp"

namespace wetgran {
namespace {

/// Adds the wall time since the last lap to a cost entry.
class Lap {
 public:
  void operator()(double& into) {
    const auto now = std::chrono::steady_clock::now();
    into += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

ObserverSettings ObserverSettings::from(const SimulationParameters& p) {
  ObserverSettings s;
  s.measure = p.measure;
  s.gammadot = p.shear.I;  // I = gammadot sqrt(m/(aP)); reduced units
  s.F0 = p.capillary.F0();
  s.D0 = p.capillary.rupture_distance();
  s.dt = time_step_of(p);
  s.profile_every = p.output.profile_every;
  s.window = p.shear.transient_auto
                 ? SteadyWindowRule::automatic_for(p.shear.strain, p.output.every, s.gammadot * s.dt)
                 : SteadyWindowRule::fixed(p.shear.transient);
  return s;
}

ObserverSet::ObserverSet(const ObserverSettings& s) : settings_(s) {
  const MeasureParameters& m = s.measure;
  if (m.stress_parts) stress_parts.emplace();
  if (m.coordination) coordination.emplace(s.D0, s.window);
  if (m.profiles) profiles.emplace(s.slices, s.profile_every, s.window);
  if (m.distributions) distributions.emplace(s.F0, s.window);
  if (m.lifetimes) lifetimes.emplace(s.gammadot, s.dt, s.window);
  if (m.clusters) clusters.emplace(s.gammadot, s.window);
}

std::vector<std::string> ObserverSet::columns() const {
  std::vector<std::string> c = time_series_columns(settings_.measure);
  if (coordination)
    for (auto& name : CoordinationObserver::columns()) c.push_back(name);
  if (profiles)
    for (auto& name : ProfileObserver::columns()) c.push_back(name);
  return c;
}

std::vector<double> ObserverSet::sample(const Simulation& sim, long row, std::vector<InteractionEnd>& ended) {
  require_current_force_parts(sim, "an observers' sample");
  Lap lap;
  const StressParts stress = measure_stress(sim.grains(), sim.pairs(), sim.cell());
  std::vector<double> values = observe_row(sim, settings_.measure, stress);
  lap(cost_.time_series);
  if (stress_parts) {
    stress_parts->sample(sim, row, stress);
    lap(cost_.stress_parts);
  }
  if (coordination) {
    coordination->sample(sim, row, values);
    lap(cost_.coordination);
  }
  if (profiles) {
    profiles->sample(sim, row, values);
    lap(cost_.profiles);
  }
  if (distributions) {
    distributions->sample(sim, row);
    lap(cost_.distributions);
  }
  if (lifetimes) {
    lifetimes->sample(sim, row);
    lifetimes->record(ended);
    lap(cost_.lifetimes);
  }
  if (clusters) {
    clusters->sample(sim, row);
    lap(cost_.clusters);
  }
  return values;
}

void ObserverSet::record_ends(std::vector<InteractionEnd>& ended) {
  if (!lifetimes) return;
  Lap lap;
  lifetimes->record(ended);
  lap(cost_.lifetimes);
}

ObserverResults ObserverSet::results(const Simulation& sim, long cut) const {
  ObserverResults r;
  r.cut = cut;
  if (stress_parts) r.stress_parts = stress_parts->table();
  if (profiles) r.profiles = profiles->result(cut, settings_.gammadot);
  if (coordination) r.coordination = coordination->result(cut);
  if (distributions) r.distributions = distributions->result(cut);
  if (lifetimes) r.lifetimes = lifetimes->result(sim, cut);
  if (clusters) r.clusters = clusters->result(cut);
  return r;
}

}  // namespace wetgran
