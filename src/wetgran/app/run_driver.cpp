#include "wetgran/app/run_driver.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "wetgran/app/progress.hpp"
#include "wetgran/engine/dynamics_revision.hpp"
#include "wetgran/engine/numerical_blow_up.hpp"
#include "wetgran/engine/packing.hpp"
#include "wetgran/engine/simulation.hpp"
#include "wetgran/io/binary_file.hpp"
#include "wetgran/io/checkpoint.hpp"
#include "wetgran/io/config.hpp"
#include "wetgran/io/observer_files.hpp"
#include "wetgran/io/observer_state.hpp"
#include "wetgran/io/summary.hpp"
#include "wetgran/io/timeseries.hpp"
#include "wetgran/io/vtk_writer.hpp"
#include "wetgran/measure/observer_set.hpp"
#include "wetgran/measure/steady_state.hpp"

namespace wetgran {
namespace {

namespace fs = std::filesystem;
volatile std::sig_atomic_t stop_requested = 0;

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Sample index k is due at strain k * every (a relative tolerance absorbs round-off in strain).
bool due(double strain, long k, double every) { return strain >= k * every * (1.0 - 1e-12); }

Packing prepare_packing(const SimulationParameters& p, const fs::path& out) {
  const fs::path file = p.packing.file.empty() ? out / "packing.bin" : fs::path(p.packing.file);
  if (!p.packing.file.empty() && fs::exists(file)) {
    Packing packing = load_packing(file);
    if (packing.grains.size() != static_cast<std::size_t>(p.system.N))
      throw RunError(fmt::format("packing.file {} holds {} grains, but system.N = {}", file.string(),
                                 packing.grains.size(), p.system.N));
    return packing;
  }
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  Packing packing = random_gas(p.system.N, p.packing.initial_phi, p.system.aspect, p.system.seed);
  // The compression ends when the grains come to rest at P: the conditions are shown, and the
  // time elapsed, since no time left can be foreseen.
  Progress progress("packing: phi", 0.0, EndEstimate::unknown);
  const double tolerance = p.packing.tolerance;
  long calls = 0;
  compress_isotropically(p, packing, [&](double phi, double pressure, double kinetic) {
    ++calls;
    progress.update(phi, calls * 200, calls * 200.0 * p.system.N,
                    fmt::format("p/P {:.4f} (ends within {:.0e} of 1)  kinetic/P {:.1e} (ends below {:.1e})",
                                pressure, tolerance, kinetic, 1e-2 * tolerance));
  });
  progress.finish();
  save_packing(file, packing);
  return packing;
}

struct Outputs {
  fs::path dir;
  fs::path timeseries() const { return dir / "timeseries.csv"; }
  fs::path checkpoint() const { return dir / "checkpoint.bin"; }
  fs::path summary() const { return dir / "summary.json"; }
  fs::path snapshots() const { return dir / "snapshots"; }
};

void write_snapshot(const Simulation& sim, const Outputs& out, long index, PvdIndex& grains_pvd,
                    PvdIndex& pairs_pvd) {
  require_current_force_parts(sim, "a snapshot");
  fs::create_directories(out.snapshots());
  const std::string g = fmt::format("grains_{:05}.vtu", index), c = fmt::format("interactions_{:05}.vtu", index);
  write_grains_vtu(out.snapshots() / g, sim.grains(), sim.pairs());
  write_interactions_vtu(out.snapshots() / c, sim.grains(), sim.pairs(), sim.cell());
  grains_pvd.add(sim.strain(), "snapshots/" + g);
  pairs_pvd.add(sim.strain(), "snapshots/" + c);
}

}  // namespace

void request_stop() { stop_requested = 1; }

int execute_run(const RunRequest& request) {
  const SimulationParameters& p = request.params;
  const Outputs out{request.out};
  const bool tty = isatty(fileno(stderr)) != 0;
  try {
    std::optional<Simulation> sim;
    SimulationOptions options;
    options.servo = p.barostat.enabled;
    options.threads = request.threads;
    RunProgress progress;
    ObserverSet observers(p);
    TimeSeries series(observers.columns());
    double packing_phi = 0.0;
    const std::string config_text = resolved_config(p);
    if (request.resume) {
      Checkpoint c = load_checkpoint(out.checkpoint());
      if (c.dynamics_revision != dynamics_revision)
        throw RunError(fmt::format(
            "{} was written by a wetgran of dynamics revision {}; this one integrates revision {}, "
            "and continuing would splice two dynamics into one trajectory; refusing to resume "
            "(start the run again; in a sweep: wetgran sweep run --restart-refused)",
            out.checkpoint().string(), c.dynamics_revision, dynamics_revision));
      // Compared by value: the checkpoint's config is resolved again with this version's key docs,
      // so that a reworded doc comment does not refuse a resume.
      if (resolved_config(parse_config(c.config, out.checkpoint().string() + " (its config)")) != config_text)
        throw RunError(out.dir.string() + "/config.toml differs from the config of the checkpoint; refusing to resume");
      if (c.columns != series.columns()) throw RunError("checkpoint time-series columns differ from this version's");
      series = TimeSeries(c.columns, std::move(c.rows));
      load_observer_state(c.observers, observers);
      progress = c.progress;
      sim.emplace(p, std::move(c.state), options);
      series.write_csv(out.timeseries());
      const fs::path packing_file = p.packing.file.empty() ? out.dir / "packing.bin" : fs::path(p.packing.file);
      if (fs::exists(packing_file)) {
        const Packing packing = load_packing(packing_file);
        packing_phi = solid_fraction(packing.grains.size(), packing.cell);
      }
      if (tty) std::fprintf(stderr, "resuming %s at strain %.4f\n", out.dir.c_str(), sim->strain());
    } else {
      if (fs::exists(out.dir) && !fs::is_empty(out.dir) && !request.force)
        throw RunError(fmt::format("output directory {} exists and is not empty; use --force to overwrite it, "
                                   "or --resume to continue it",
                                   out.dir.string()));
      if (request.force && fs::exists(out.dir)) {
        for (const char* f : {"timeseries.csv", "summary.json", "checkpoint.bin", "grains.pvd", "interactions.pvd"})
          fs::remove(out.dir / f);
        fs::remove_all(out.snapshots());
        for (const std::string& f : observer_output_names()) fs::remove_all(out.dir / f);
      }
      fs::create_directories(out.dir);
      std::ofstream(out.dir / "config.toml") << config_text;
      Packing packing = prepare_packing(p, out.dir);
      packing_phi = solid_fraction(packing.grains.size(), packing.cell);
      sim.emplace(p, std::move(packing.grains), packing.cell, options);
      series.write_csv(out.timeseries());
    }
    // Contact and bridge ends are recorded for the lifetime observer, identically after a resume.
    sim->events().enabled = p.measure.lifetimes;
    const double gammadot = p.shear.I;
    if (tty)
      std::fprintf(stderr, "N = %d, P* = %g, I = %g: dt = %.4g t0 (%.0f steps per strain unit), packing Phi = %.4f\n",
                   p.system.N, p.capillary.Pstar, p.shear.I, sim->dt(), 1.0 / (gammadot * sim->dt()),
                   packing_phi > 0 ? packing_phi : solid_fraction(sim->grains().size(), sim->cell()));

    PvdIndex grains_pvd(out.dir / "grains.pvd"), pairs_pvd(out.dir / "interactions.pvd");
    if (request.resume) {
      grains_pvd.load(static_cast<std::size_t>(progress.snapshots));
      pairs_pvd.load(static_cast<std::size_t>(progress.snapshots));
    }
    const auto checkpoint = [&] {
      // The engine's list of ends is not part of its state: drain it into the observers first.
      observers.record_ends(sim->events().ended);
      Checkpoint c{config_text, sim->state(), progress, series.columns(), series.values(),
                   save_observer_state(observers)};
      save_checkpoint(out.checkpoint(), c);
    };
    const auto sample = [&] {
      while (due(sim->strain(), progress.samples, p.output.every)) {
        series.add_row(observers.sample(*sim, progress.samples, sim->events().ended));
        series.append_last_row(out.timeseries());
        ++progress.samples;
      }
    };
    long last_snapshot_step = -1;
    const auto snapshot = [&] {
      write_snapshot(*sim, out, progress.snapshots++, grains_pvd, pairs_pvd);
      last_snapshot_step = sim->steps();
    };
    const auto snapshot_due_at = [&](double strain) {
      return p.output.snapshot_every > 0 ? due(strain, progress.snapshots, p.output.snapshot_every)
                                         : progress.snapshots == 0;
    };
    const auto snapshot_due = [&] { return snapshot_due_at(sim->strain()); };

    stop_requested = 0;
    std::signal(SIGINT, [](int) { request_stop(); });
    std::signal(SIGTERM, [](int) { request_stop(); });
    if (!request.resume) {
      sample();
      if (snapshot_due()) snapshot();
      progress.checkpoints = 1;  // checkpoint k is due at strain k * checkpoint_every
      checkpoint();
    }
    Progress bar("strain", p.shear.strain);
    const long start_steps = sim->steps();
    const auto wall_start = std::chrono::steady_clock::now();
    const double wall_before = progress.shear_wall_seconds;
    const auto wall_now = [&] {
      return wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    };
    const double end = p.shear.strain * (1.0 - 1e-12);
    while (sim->strain() < end) {
      // A signal that arrives during a step is handled after the next one, which records.
      const bool stopping = stop_requested;
      // Steps after which something reads the pairs' force parts (samples, snapshots, the end's
      // observers, checkpoints) record them; the others skip them (ForceParts).
      const double next = sim->strain_after_step();
      const bool read_after = stopping || next >= end || next >= request.stop_at ||
                              due(next, progress.samples, p.output.every) || snapshot_due_at(next) ||
                              due(next, progress.checkpoints, p.output.checkpoint_every);
      sim->step(read_after ? ForceParts::record : ForceParts::skip);
      sample();
      if (snapshot_due()) snapshot();
      if (due(sim->strain(), progress.checkpoints, p.output.checkpoint_every)) {
        ++progress.checkpoints;
        progress.shear_wall_seconds = wall_now();
        checkpoint();
      }
      if (sim->strain() >= request.stop_at && sim->strain() < end) {
        bar.finish();
        progress.shear_wall_seconds = wall_now();
        checkpoint();
        std::fprintf(stderr, "stopped at strain %.4f (--stop-at): checkpoint written; continue with: wetgran run --resume %s\n",
                     sim->strain(), out.dir.c_str());
        return 0;
      }
      if (stopping) {
        bar.finish();
        progress.shear_wall_seconds = wall_now();
        checkpoint();
        std::fprintf(stderr, "interrupted at strain %.4f: checkpoint written; continue with: wetgran run --resume %s\n",
                     sim->strain(), out.dir.c_str());
        return 130;
      }
      if ((sim->steps() & 255) == 0) {
        const long done = sim->steps() - start_steps;
        bar.update(sim->strain(), done, static_cast<double>(done) * p.system.N,
                   fmt::format("mu* {:.3f} Phi {:.4f}", series.rows() ? series.values()[series.values().size() - series.columns().size() + series.column("mu")] : 0.0,
                               solid_fraction(sim->grains().size(), sim->cell())));
      }
    }
    bar.finish();
    progress.shear_wall_seconds = wall_now();
    if (last_snapshot_step != sim->steps()) snapshot();
    checkpoint();

    RunFacts facts;
    facts.transient_auto = p.shear.transient_auto;
    facts.strain_discarded = p.shear.transient;
    if (p.shear.transient_auto) {
      const std::size_t row = steady_state_start(
          {series.column_values(series.column("phi")), series.column_values(series.column("mu"))});
      facts.strain_discarded = series.rows() ? series.values()[row * series.columns().size()] : 0.0;
    }
    facts.steps = sim->steps();
    facts.dt = sim->dt();
    facts.wall_seconds = progress.shear_wall_seconds;
    facts.N = sim->grains().size();
    facts.packing_phi = packing_phi;
    nlohmann::json summary = make_summary(series, facts);
    summary["lost_history_pairs"] = sim->verlet_list().lost_history();
    summary["neighbor_builds"] = sim->verlet_list().builds();
    {
      // The observers' results over the same window as the summary's means.
      const auto finish_start = std::chrono::steady_clock::now();
      observers.record_ends(sim->events().ended);
      const auto cut = static_cast<long>(first_steady_row(series, facts.strain_discarded));
      const ObserverResults results = observers.results(*sim, cut);
      write_observer_files(out.dir, results);
      observers.cost().finish +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - finish_start).count();
      add_observer_summary(summary, results, observers.cost(), series);
    }
    write_summary(out.summary(), summary);

    const auto stat = [&](const char* name, int digits) {
      const auto& e = summary[name];
      if (e["mean"].is_null()) return fmt::format("{} = n/a", name);
      // A mean without a blocking plateau is flagged where it is printed: its error is a lower bound.
      return fmt::format("{} = {:.{}f} +- {:.{}f}{}", name, e["mean"].get<double>(), digits,
                         e["error"].get<double>(), digits, e.value("plateau", false) ? "" : "*");
    };
    bool printed_plateau = true;
    for (const char* name : {"mu", "phi", "z_c", "z_d"}) printed_plateau = printed_plateau && summary[name].value("plateau", false);
    std::printf("wetgran: %s: %s, %s, %s, %s (steady strain %.3g after %.3g discarded%s; %.3g particle-steps/s)\n",
                out.dir.c_str(), stat("mu", 4).c_str(), stat("phi", 4).c_str(), stat("z_c", 3).c_str(),
                stat("z_d", 3).c_str(), sim->strain() - facts.strain_discarded, facts.strain_discarded,
                printed_plateau ? "" : "; *: no blocking plateau, the error is a lower bound",
                summary["particle_steps_per_second"].get<double>());
    return 0;
  } catch (const NumericalBlowUp& e) {
    std::fprintf(stderr, "\nwetgran: %s\nthe last good checkpoint is %s\n", e.what(), out.checkpoint().c_str());
    return 3;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "wetgran: %s\n", e.what());
    return 1;
  } catch (const BinaryFileError& e) {
    std::fprintf(stderr, "wetgran: %s\n", e.what());
    return 1;
  } catch (const RunError& e) {
    std::fprintf(stderr, "wetgran: %s\n", e.what());
    return 1;
  }
}

}  // namespace wetgran
