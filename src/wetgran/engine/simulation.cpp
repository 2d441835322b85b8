#include "wetgran/engine/simulation.hpp"

#include <omp.h>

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

/// sigma_22 as the servo sees it (MODEL.md 4, in P): virial and kinetic part, sum_a m v_2^2 (the
/// mean flow is along 1, so v_2 is all fluctuation).
double servo_sigma_22(double virial_22, double v2_squared, double volume) {
  return (virial_22 + Particles::mass * v2_squared) / volume;
}

/// The cell's part of a step's opening half: the servo's half kick under sigma_22, then L2 and the
/// image offset over dt. Returns y_scale = L2_new / L2_old (1, the offset alone, without servo).
double open_cell_step(StressServo& servo, LeesEdwardsCell& cell, bool servo_on, double sigma_22, double dt) {
  if (!servo_on) {
    cell.advance(dt);
    return 1.0;
  }
  servo.kick(sigma_22, cell.L1() * cell.L3(), 0.5 * dt);
  const double L2_new = cell.L2() + servo.rate() * dt;
  const double y_scale = L2_new / cell.L2();
  cell.advance(0.5 * dt);  // image offset advances at gammadot L2 at mid-step
  cell.set_L2(L2_new);
  cell.advance(0.5 * dt);
  return y_scale;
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
  const double kinetic = sum_over_blocks(grains_.size(), options_.threads,
                                         [this](std::size_t a0, std::size_t a1) { return sum_v2_squared(grains_, a0, a1); });
  return servo_sigma_22(virial_[1][1], kinetic, cell_.volume());
}

template <class BlockWork>
void Simulation::compute_forces(ForceParts parts, const BlockWork& block_work) {
  PairLoopInput in{model_.contact, model_.bridge_rule, dt_, time(),
                   options_.servo ? servo_.rate() / cell_.L2() : 0.0, parts == ForceParts::record};
  PairLoopResult result;
  std::visit(
      [&](const auto& law) { pair_loop_.run(in, law, cell_, grains_, pairs_, events_, result, block_work); },
      model_.capillary);
  std::memcpy(virial_, result.virial, sizeof virial_);
  largest_deflection_ = result.largest_deflection;
  deepest_pair_ = result.deepest_pair;
  force_parts_current_ = parts == ForceParts::record;
}

void Simulation::blow_up(const std::string& what, std::size_t index) const {
  // Reported by id: indices change at every rebuild (spatial renumbering); ids are the snapshots'.
  const std::size_t grain = grains_.id[index];
  std::ostringstream msg;
  msg << "numerical blow-up at step " << steps_ << " (strain " << strain() << "), grain " << grain << ": " << what
      << "; the time step dt = " << dt_ << " is likely too large for this stiffness and P* (raise time_step.safety)";
  throw NumericalBlowUp(steps_, grain, msg.str());
}

void Simulation::check_largest_step(double largest_step) const {
  // fastest_grain needs the velocities that track() saw, before the closing kick.
  if (!(largest_step <= 0.5 * verlet_.skin()))
    blow_up(std::isfinite(largest_step) ? "moved more than half the Verlet skin in one step"
                                        : "non-finite position or velocity",
            VerletList::fastest_grain(grains_, cell_, dt_));
}

void Simulation::check_overlaps() const {
  if (largest_deflection_ > options_.max_deflection)
    blow_up("overlap " + std::to_string(largest_deflection_) + " a exceeds " + std::to_string(options_.max_deflection) +
                " a",
            pairs_.i[deepest_pair_]);
}

void Simulation::rebuild_neighbors(double time) {
  if (options_.spatial_sort) renumber_along_bins(grains_, pairs_, cell_, verlet_.radius());
  verlet_.build(grains_, cell_, time, pairs_, options_.threads);
}

void Simulation::step(ForceParts parts) {
  if (options_.threads > 1) return step_on_threads(parts);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const double half = 0.5 * dt_;
  kick(grains_, half);
  const double y_scale = open_cell_step(servo_, cell_, options_.servo, options_.servo ? measured_sigma_22() : 0.0, dt_);
  drift(grains_, cell_, dt_, y_scale);
  const auto t1 = clock::now();
  const double largest_step = verlet_.track(grains_, cell_, dt_);
  ++steps_;
  if (verlet_.needs_rebuild(cell_, time())) rebuild_neighbors(time());
  const auto t2 = clock::now();
  compute_forces(parts);
  const auto t3 = clock::now();
  check_largest_step(largest_step);
  check_overlaps();
  kick(grains_, half);
  if (options_.servo) servo_.kick(measured_sigma_22(), cell_.L1() * cell_.L3(), half);
  const auto t4 = clock::now();
  const auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
  timers_.integrate += seconds(t1 - t0) + seconds(t4 - t3);
  timers_.neighbor += seconds(t2 - t1);
  timers_.pairs += seconds(t3 - t2);
}

// The same step in two parallel regions, each thread on its block of grains of the pair loop
// (ThreadedPairLoop::block_begin): (1) kick, v_2^2 sum, servo and cell, drift and tracking; (2)
// the pair loop, then the closing kick and its v_2^2 sum. A region costs ~2x a barrier here, and
// a kick on the core whose pair loop wrote the forces reads them from its own cache
// (docs/performance.md). Every thread finds the servo's and the cell's move itself from the
// blocks' sums of v_2^2 (exact in any order, sum_v2_squared): one barrier, and the same bits as
// thread 0's, which the members take after the region.
void Simulation::step_on_threads(ForceParts parts) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const int T = options_.threads;
  const double half = 0.5 * dt_;
  const std::size_t n = grains_.size();
  block_sums_.assign(static_cast<std::size_t>(T), 0.0);
  const auto total = [this] {
    double sum = 0.0;
    for (double b : block_sums_) sum += b;
    return sum;
  };
  verlet_.start_tracking(T);
  StressServo servo_after = servo_;
  LeesEdwardsCell cell_after = cell_;
#pragma omp parallel num_threads(T)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num()), team = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t a0 = pair_loop_.block_begin(n, t, team), a1 = pair_loop_.block_begin(n, t + 1, team);
    kick_block(grains_, half, a0, a1);
    double sigma_22 = 0.0;
    if (options_.servo) {
      block_sums_[t] = sum_v2_squared(grains_, a0, a1);
#pragma omp barrier
      sigma_22 = servo_sigma_22(virial_[1][1], total(), cell_.volume());
    }
    StressServo servo = servo_;
    LeesEdwardsCell cell = cell_;
    const double y_scale = open_cell_step(servo, cell, options_.servo, sigma_22, dt_);
    drift_block(grains_, cell, dt_, y_scale, a0, a1);
    verlet_.track_block(grains_, cell, dt_, a0, a1, t);
    if (t == 0) {
      servo_after = servo;
      cell_after = cell;
    }
  }
  servo_ = servo_after;
  cell_ = cell_after;
  const double largest_step = verlet_.finish_tracking();
  const auto t1 = clock::now();
  ++steps_;
  check_largest_step(largest_step);  // here: the closing kick is in the pair loop's region
  if (verlet_.needs_rebuild(cell_, time())) rebuild_neighbors(time());
  const auto t2 = clock::now();
  block_sums_.assign(static_cast<std::size_t>(T), 0.0);
  double closing_kick_seconds = 0.0;  // thread 0's, counted as integration
  compute_forces(parts, [&](std::size_t a0, std::size_t a1, std::size_t t) {
    const auto start = clock::now();
    kick_block(grains_, half, a0, a1);
    if (options_.servo) block_sums_[t] = sum_v2_squared(grains_, a0, a1);
    if (t == 0) closing_kick_seconds = std::chrono::duration<double>(clock::now() - start).count();
  });
  const auto t3 = clock::now();
  check_overlaps();
  if (options_.servo) servo_.kick(servo_sigma_22(virial_[1][1], total(), cell_.volume()), cell_.L1() * cell_.L3(), half);
  const auto t4 = clock::now();
  const auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
  timers_.integrate += seconds(t1 - t0) + closing_kick_seconds + seconds(t4 - t3);
  timers_.neighbor += seconds(t2 - t1);
  timers_.pairs += seconds(t3 - t2) - closing_kick_seconds;
}

}  // namespace wetgran
