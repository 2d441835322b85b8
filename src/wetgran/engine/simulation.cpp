#include "wetgran/engine/simulation.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "wetgran/engine/numerical_blow_up.hpp"
#include "wetgran/integrate/time_step.hpp"
#include "wetgran/integrate/velocity_verlet.hpp"
#include "wetgran/neighbor/spatial_order.hpp"
#include "wetgran/state/grain_blocks.hpp"

namespace wetgran {
namespace {

StressServo make_servo(const SimulationParameters& p, const LeesEdwardsCell& cell) {
  // M_L = mass N (I_ref / I)^2, eta_L = damping L1 L3 P / (gammadot L2) (BarostatParameters;
  // P = 1): both the relaxation and the inertia of the servo take fixed numbers of strain units.
  const double inertia_scale =
      p.shear.I > 0.0 ? std::pow(BarostatParameters::reference_I / p.shear.I, 2) : 1.0;
  const double mass = p.barostat.mass * p.system.N * inertia_scale;
  const double damping =
      p.shear.I > 0.0 ? p.barostat.damping * cell.L1() * cell.L3() / (p.shear.I * cell.L2()) : 0.0;
  return StressServo(mass, damping, 1.0);
}

}  // namespace

double time_step_of(const SimulationParameters& params) {
  if (params.time_step.dt > 0.0) return params.time_step.dt;
  const HertzMindlin contact = HertzMindlin::from_material(params.material.kappa, params.material.nu,
                                                           params.material.mu, params.material.zeta);
  return contact_time_step(contact, params.capillary.F0(), params.time_step.safety);
}

Simulation::Simulation(const SimulationParameters& params, Particles grains, LeesEdwardsCell cell,
                       SimulationOptions options)
    : params_(params),
      options_(options),
      model_(InteractionModel::from(params.material, params.capillary)),
      grains_(std::move(grains)),
      cell_(cell),
      verlet_(model_.range(), params.neighbor.skin),
      pair_loop_(options.threads),
      dt_(time_step_of(params)) {
  servo_ = make_servo(params_, cell_);
  const double gammadot = params.shear.I;  // I = gammadot sqrt(m/(aP)); reduced units
  cell_.set_shear_rate(gammadot);
  const double centre = 0.5 * cell_.L2();
  for (std::size_t a = 0; a < grains_.size() && options_.affine_start; ++a) {
    grains_.velocity[a] = Vec3{gammadot * (grains_.position[a].y - centre), 0.0, 0.0};
    grains_.spin[a] = Vec3{};
  }
  rebuild_neighbors(0.0);
  compute_forces();
}

Simulation::Simulation(const SimulationParameters& params, SimulationState state,
                       SimulationOptions options)
    : params_(params),
      options_(options),
      model_(InteractionModel::from(params.material, params.capillary)),
      grains_(std::move(state.grains)),
      cell_(state.cell),
      verlet_(model_.range(), params.neighbor.skin),
      pairs_(std::move(state.pairs)),
      pair_loop_(options.threads),
      dt_(time_step_of(params)),
      steps_(state.steps) {
  servo_ = StressServo(make_servo(params_, cell_).mass(), state.servo_damping, 1.0);
  servo_.set_rate(state.servo_rate);
  verlet_.restore(state.tracking);
  std::memcpy(virial_, state.virial, sizeof virial_);
  force_parts_current_ = state.force_parts_current;
}

void require_current_force_parts(const Simulation& sim, const char* reader) {
  if (!sim.force_parts_current())
    throw std::logic_error(std::string(reader) + " at step " + std::to_string(sim.steps()) +
                           ", a step that skipped the pair force parts (step with ForceParts::record)");
}

SimulationState Simulation::state() const {
  SimulationState s{grains_, cell_, pairs_, verlet_.tracking(), servo_.rate(), servo_.damping(), steps_, {}};
  std::memcpy(s.virial, virial_, sizeof virial_);
  s.force_parts_current = force_parts_current_;
  return s;
}

double Simulation::measured_sigma_22() const {
  // The mean flow is along 1, so v_2 is all fluctuation.
  const Vec3* v = grains_.velocity.data();
  const double kinetic = sum_over_grains(grains_.size(), options_.threads, [v](std::size_t a) { return v[a].y * v[a].y; });
  return (virial_[1][1] + Particles::mass * kinetic) / cell_.volume();
}

void Simulation::kick_grains_and_servo(double half, double area) {
  if (!options_.servo) {
    kick(grains_, half, options_.threads);
  } else if (options_.threads <= 1) {  // two loops: the kick alone vectorises
    kick(grains_, half, options_.threads);
    servo_.kick(measured_sigma_22(), area, half);
  } else {  // one parallel region instead of two; the same sums as measured_sigma_22
    const double v2_squared = kick_summing_v2_squared(grains_, half, options_.threads);
    servo_.kick((virial_[1][1] + Particles::mass * v2_squared) / cell_.volume(), area, half);
  }
}

void Simulation::compute_forces(ForceParts parts) {
  PairLoopInput in{model_.contact, model_.bridge_rule, dt_, time(),
                   options_.servo ? servo_.rate() / cell_.L2() : 0.0, parts == ForceParts::record};
  PairLoopResult result;
  std::visit(
      [&](const auto& law) { pair_loop_.run(in, law, cell_, grains_, pairs_, events_, result); },
      model_.capillary);
  std::memcpy(virial_, result.virial, sizeof virial_);
  largest_deflection_ = result.largest_deflection;
  deepest_pair_ = result.deepest_pair;
  force_parts_current_ = parts == ForceParts::record;
}

void Simulation::check_health(double largest_step) const {
  // Reported by id: indices change at every rebuild (spatial renumbering); ids are the snapshots'.
  const auto cause = [&](const std::string& what, std::size_t index) {
    const std::size_t grain = grains_.id[index];
    std::ostringstream msg;
    msg << "numerical blow-up at step " << steps_ << " (strain " << strain() << "), grain "
        << grain << ": " << what
        << "; the time step dt = " << dt_
        << " is likely too large for this stiffness and P* (raise time_step.safety)";
    throw NumericalBlowUp(steps_, grain, msg.str());
  };
  if (!(largest_step <= 0.5 * verlet_.skin()))
    cause(std::isfinite(largest_step) ? "moved more than half the Verlet skin in one step"
                                      : "non-finite position or velocity",
          VerletList::fastest_grain(grains_, cell_, dt_));
  if (largest_deflection_ > options_.max_deflection)
    cause("overlap " + std::to_string(largest_deflection_) + " a exceeds " +
              std::to_string(options_.max_deflection) + " a",
          pairs_.i[deepest_pair_]);
}

void Simulation::rebuild_neighbors(double time) {
  if (options_.spatial_sort) renumber_grains(spatial_order(grains_.position, cell_, verlet_.radius()), grains_, pairs_);
  verlet_.build(grains_, cell_, time, pairs_, options_.threads);
}

void Simulation::step(ForceParts parts) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const double half = 0.5 * dt_;
  const double area = cell_.L1() * cell_.L3();
  kick_grains_and_servo(half, area);
  double y_scale = 1.0;
  if (options_.servo) {
    const double L2_new = cell_.L2() + servo_.rate() * dt_;
    y_scale = L2_new / cell_.L2();
    cell_.advance(0.5 * dt_);  // image offset advances at gammadot L2 at mid-step
    cell_.set_L2(L2_new);
    cell_.advance(0.5 * dt_);
  } else {
    cell_.advance(dt_);
  }
  double largest_step = 0.0;
  auto t1 = t0;
  if (options_.threads <= 1) {  // two loops: the drift alone vectorises
    drift(grains_, cell_, dt_, y_scale);
    t1 = clock::now();
    largest_step = verlet_.track(grains_, cell_, dt_);
  } else {  // one parallel region instead of two, the same bits (timed as integration)
    largest_step = verlet_.track(grains_, cell_, dt_, options_.threads, Drift(grains_, cell_, dt_, y_scale));
    t1 = clock::now();
  }
  ++steps_;
  if (verlet_.needs_rebuild(cell_, time())) rebuild_neighbors(time());
  const auto t2 = clock::now();
  compute_forces(parts);
  const auto t3 = clock::now();
  check_health(largest_step);
  kick_grains_and_servo(half, area);
  const auto t4 = clock::now();
  const auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
  timers_.integrate += seconds(t1 - t0) + seconds(t4 - t3);
  timers_.neighbor += seconds(t2 - t1);
  timers_.pairs += seconds(t3 - t2);
}

}  // namespace wetgran
