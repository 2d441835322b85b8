#pragma once
// One simulation of steady simple shear in the stress-controlled Lees-Edwards cell. A step is:
// kick (grains and servo), drift (grains, L2, image offset), neighbour list if needed, pair forces,
// kick (grains and servo). The engine knows nothing of output; observers read its state through the const accessors.
#include <cstddef>
#include <string>
#include <vector>

#include "wetgran/cell/lees_edwards_cell.hpp"
#include "wetgran/cell/stress_servo.hpp"
#include "wetgran/engine/interaction_model.hpp"
#include "wetgran/interact/threaded_pair_loop.hpp"
#include "wetgran/model/parameters.hpp"
#include "wetgran/neighbor/verlet_list.hpp"
#include "wetgran/state/interaction_events.hpp"
#include "wetgran/state/pair_store.hpp"
#include "wetgran/state/particles.hpp"

namespace wetgran {

/// Everything that evolves: what a checkpoint holds.
struct SimulationState {
  Particles grains;
  LeesEdwardsCell cell;
  PairStore pairs;
  VerletList::Tracking tracking;
  double servo_rate = 0.0;   ///< dL2/dt
  double servo_damping = 0.0;  ///< eta_L, fixed at the start of the shear
  long steps = 0;            ///< steps since shear started
  double virial[3][3] = {};  ///< of the last force evaluation
  /// The pair store's force parts (F_N^e, F_N^v, F_cap) are those of the last step (ForceParts).
  bool force_parts_current = true;
};

/// Whether a step writes each contact's force parts (F_N^e, F_N^v, F_cap) into the pair store.
/// Only observers and snapshots read them, and only at their sampling steps: a run skips them on
/// the other steps (a few per cent of the step). Forces, history and trajectories are the same
/// bits either way.
enum class ForceParts { record, skip };

struct SimulationOptions {
  bool servo = true;             ///< false: L2 fixed (tests, fixed-volume comparisons)
  double max_deflection = 0.05;  ///< an overlap beyond this (in a) is a blow-up
  bool affine_start = true;      ///< start from v = gammadot (x_2 - L2/2) e_1, w = 0 (false: keep given)
  int threads = 1;               ///< threads of the pair loop; results agree to round-off
  /// Renumber the grains along the cell-list bins at each neighbour-list rebuild (locality of
  /// the pair loop; neighbor/spatial_order.hpp). Grains keep their ids either way.
  bool spatial_sort = true;
};

/// Wall time spent in each part of the step, in s (docs/performance.md).
struct StepTimers {
  double neighbor = 0.0;   ///< displacement tracking and list rebuilds
  double pairs = 0.0;      ///< the pair loop
  double integrate = 0.0;  ///< kicks, drift, servo
};

class Simulation {
 public:
  /// Starts from a prepared packing with shear rate I: affine velocity profile and zero spins
  /// (unless options.affine_start is false).
  Simulation(const SimulationParameters& params, Particles grains, LeesEdwardsCell cell,
             SimulationOptions options = {});
  /// Resumes from a checkpointed state, bit for bit.
  Simulation(const SimulationParameters& params, SimulationState state,
             SimulationOptions options = {});

  void step(ForceParts parts = ForceParts::record);
  /// strain() after the next step, bit for bit: for deciding whether that step must record.
  [[nodiscard]] double strain_after_step() const {
    return cell_.shear_rate() * (static_cast<double>(steps_ + 1) * dt_);
  }
  /// False after a step that skipped the force parts: pairs() then holds older ones.
  [[nodiscard]] bool force_parts_current() const { return force_parts_current_; }

  [[nodiscard]] const Particles& grains() const { return grains_; }
  [[nodiscard]] const PairStore& pairs() const { return pairs_; }
  [[nodiscard]] const LeesEdwardsCell& cell() const { return cell_; }
  [[nodiscard]] const InteractionModel& model() const { return model_; }
  [[nodiscard]] const VerletList& verlet_list() const { return verlet_; }
  [[nodiscard]] double dt() const { return dt_; }
  /// Threads of the step (SimulationOptions): observers may use them between steps.
  [[nodiscard]] int threads() const { return options_.threads; }
  [[nodiscard]] long steps() const { return steps_; }
  [[nodiscard]] double time() const { return static_cast<double>(steps_) * dt_; }
  [[nodiscard]] double strain() const { return cell_.shear_rate() * time(); }
  [[nodiscard]] double servo_rate() const { return servo_.rate(); }
  /// sum over pairs of F_ij,a r_ij,b at the last force evaluation, a^3 P.
  [[nodiscard]] const double (&virial() const)[3][3] { return virial_; }
  /// sigma_22 (kinetic part with the half-step velocities), as seen by the servo; in P.
  [[nodiscard]] double measured_sigma_22() const;

  /// Record contact and bridge ends for lifetime statistics; the observer drains the list.
  [[nodiscard]] InteractionEvents& events() { return events_; }

  [[nodiscard]] SimulationState state() const;
  [[nodiscard]] const StepTimers& timers() const { return timers_; }
  /// Each thread's time in its share of the pair loop and at its barrier (empty on 1 thread).
  [[nodiscard]] std::vector<ThreadedPairLoop::ThreadTime> pair_loop_thread_times() const {
    return pair_loop_.thread_times();
  }

 private:
  /// The pair loop; then block_work(a0, a1, t) per thread on its block (ThreadedPairLoop::run).
  template <class BlockWork = NoBlockWork>
  void compute_forces(ForceParts parts = ForceParts::record, const BlockWork& block_work = {});
  /// step() on options_.threads > 1 threads, in two parallel regions.
  void step_on_threads(ForceParts parts);
  /// Renumbers the grains (options_.spatial_sort) and rebuilds the Verlet list.
  void rebuild_neighbors(double time);
  /// Throw NumericalBlowUp if a grain moved more than half the skin in the step (or is not finite).
  void check_largest_step(double largest_step) const;
  /// Throw NumericalBlowUp if an overlap of the last force evaluation exceeds max_deflection.
  void check_overlaps() const;
  [[noreturn]] void blow_up(const std::string& what, std::size_t index) const;

  SimulationParameters params_;
  SimulationOptions options_;
  InteractionModel model_;
  Particles grains_;
  LeesEdwardsCell cell_;
  StressServo servo_;
  VerletList verlet_;
  PairStore pairs_;
  ThreadedPairLoop pair_loop_;
  InteractionEvents events_;
  double dt_ = 0.0;
  long steps_ = 0;
  double virial_[3][3] = {};
  double largest_deflection_ = 0.0;
  std::size_t deepest_pair_ = 0;
  bool force_parts_current_ = true;
  StepTimers timers_;
  std::vector<double> block_sums_;  ///< per thread, sum of v_2^2 over its block (step_on_threads)
};

/// Throws std::logic_error naming `reader` unless the pair store holds the force parts of the
/// last step (ForceParts): a guard for the code that reads them.
void require_current_force_parts(const Simulation& sim, const char* reader);

/// The time step of a run: params.time_step.dt if set, else MODEL.md 3.3.
double time_step_of(const SimulationParameters& params);

}  // namespace wetgran
