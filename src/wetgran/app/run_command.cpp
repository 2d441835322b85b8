#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

#include "wetgran/app/commands.hpp"
#include "wetgran/app/run_driver.hpp"
#include "wetgran/io/config.hpp"

namespace wetgran {
namespace {

int code = 0;

/// The built-in demo: wet (P* = 1), I = 0.1, N = 1000, 4 strain units (1.5 discarded).
constexpr const char* demo_config = R"(
[system]
N = 1000
seed = 1
[capillary]
Pstar = 1.0
V = 1e-3
law = "maugis"
hysteresis = true
[shear]
I = 0.1
strain = 4.0
transient = 1.5
[output]
every = 0.02
checkpoint_every = 1.0
snapshot_every = 1.0
)";

/// OMP_NUM_THREADS if set (batch systems set it), else 1.
int default_threads() {
  const char* env = std::getenv("OMP_NUM_THREADS");
  const int n = env ? std::atoi(env) : 1;
  return n >= 1 ? n : 1;
}

struct RunArgs {
  std::string config;
  std::vector<std::string> overrides;
  std::string out;
  std::string resume;
  bool force = false;
  double stop_at = std::numeric_limits<double>::infinity();
  int threads = default_threads();
};

}  // namespace

void set_exit_code(int c) { code = c; }
int exit_code() { return code; }

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Run one simulation from a TOML config (or resume one)");
  run->add_option("config", args->config, "Config file (TOML); keys and ranges: wetgran run --help-config");
  run->add_option("--set", args->overrides, "Override a config key: --set section.key=value (repeatable)");
  run->add_option("--out", args->out, "Output directory (default: run-<config name>)");
  run->add_option("--resume", args->resume,
                  "Continue the run in this output directory from its last checkpoint (bitwise identical)");
  run->add_flag("--force", args->force, "Overwrite an existing, non-empty output directory");
  run->add_option("--threads", args->threads,
                  "Threads of the step (default: OMP_NUM_THREADS, else 1); the run is the same, bit for "
                  "bit, on any count, and may be resumed on another")
      ->check(CLI::Range(1, 256));
  run->add_option("--stop-at", args->stop_at,
                  "Stop with a checkpoint once this strain is reached (e.g. the end of a batch slot); "
                  "continue later with --resume");
  run->add_flag_callback(
      "--help-config", [] {
        std::printf("Config keys (section.key, allowed values, default, meaning):\n%s", config_reference().c_str());
        std::exit(0);
      },
      "List every config key with its allowed range and default, then exit");
  run->footer(
      "Output directory: config.toml (resolved), timeseries.csv, summary.json, checkpoint.bin, packing.bin,\n"
      "stress_parts.csv, profiles.csv, profiles_t.csv, coordination_h.csv, distributions/*.csv, lifetimes.csv,\n"
      "clusters.csv (docs/measurements.md), grains.pvd / interactions.pvd with snapshots/*.vtu (ParaView).\n"
      "Ctrl-C writes a checkpoint and stops.\n"
      "Exit codes: 0 done, 1 bad input, 3 numerical blow-up, 130 interrupted.");
  run->callback([args] {
    try {
      RunRequest request;
      request.stop_at = args->stop_at;
      request.threads = args->threads;
      if (!args->resume.empty()) {
        if (!args->config.empty() || !args->overrides.empty())
          throw ConfigError("--resume DIR takes the config from DIR/config.toml; give no CONFIG or --set");
        request.out = args->resume;
        request.params = load_config(request.out / "config.toml");
        request.resume = true;
      } else {
        if (args->config.empty()) throw ConfigError("give a CONFIG file (or --resume DIR); see wetgran run --help");
        request.params = load_config(args->config, args->overrides);
        request.out = args->out.empty() ? "run-" + std::filesystem::path(args->config).stem().string() : args->out;
        request.force = args->force;
      }
      set_exit_code(execute_run(request));
    } catch (const ConfigError& e) {
      std::fprintf(stderr, "wetgran: %s\n", e.what());
      set_exit_code(1);
    }
  });
}

void add_demo_command(CLI::App& app) {
  auto out = std::make_shared<std::string>("demo-output");
  auto overrides = std::make_shared<std::vector<std::string>>();
  CLI::App* demo = app.add_subcommand(
      "demo", "Run the built-in demo case: wet grains (P* = 1, Maugis), I = 0.1, N = 1000, 4 strain units");
  demo->add_option("--out", *out, "Output directory (overwritten)")->capture_default_str();
  demo->add_option("--set", *overrides, "Override a config key: --set section.key=value");
  demo->callback([out, overrides] {
    try {
      RunRequest request;
      request.params = parse_config(demo_config, "built-in demo config", *overrides);
      request.out = *out;
      request.force = true;
      set_exit_code(execute_run(request));
    } catch (const ConfigError& e) {
      std::fprintf(stderr, "wetgran: %s\n", e.what());
      set_exit_code(1);
    }
  });
}

}  // namespace wetgran
