// `wetgran packing --from RUN --out FILE`: a run's last checkpoint as a packing for
// packing.file, so that another run starts from that sheared state (engine/packing_at_rest.hpp).
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>

#include "wetgran/app/commands.hpp"
#include "wetgran/engine/packing_at_rest.hpp"
#include "wetgran/io/checkpoint.hpp"

namespace wetgran {
namespace {

struct PackingArgs {
  std::string from;
  std::string out;
  bool force = false;
};

int write_packing(const PackingArgs& args) {
  namespace fs = std::filesystem;
  const fs::path checkpoint = fs::is_directory(args.from) ? fs::path(args.from) / "checkpoint.bin" : fs::path(args.from);
  if (!fs::exists(checkpoint)) {
    std::fprintf(stderr, "wetgran packing: --from %s: no checkpoint at %s (a run directory or its checkpoint.bin)\n",
                 args.from.c_str(), checkpoint.c_str());
    return 1;
  }
  if (fs::exists(args.out) && !args.force) {
    std::fprintf(stderr, "wetgran packing: --out %s exists; use --force to overwrite it\n", args.out.c_str());
    return 1;
  }
  try {
    const Checkpoint c = load_checkpoint(checkpoint);
    const Packing packing = packing_at_rest(c.state);
    if (fs::path(args.out).has_parent_path()) fs::create_directories(fs::path(args.out).parent_path());
    save_packing(args.out, packing);
    std::printf("%s\n", fmt::format("wetgran packing: {} grains from {} (shear step {}), L2 = {:.6g}, "
                                    "Phi = {:.5f}, p = {:.4g} P at rest -> {}",
                                    packing.grains.size(), checkpoint.string(), c.state.steps,
                                    packing.cell.L2(), solid_fraction(packing.grains.size(), packing.cell),
                                    packing.pressure, args.out)
                            .c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wetgran packing: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

void add_packing_command(CLI::App& app) {
  auto args = std::make_shared<PackingArgs>();
  CLI::App* cmd = app.add_subcommand(
      "packing",
      "Save a run's last checkpoint as a packing (grains at rest, no pair history) for packing.file: "
      "another run then starts from that sheared state");
  cmd->add_option("--from", args->from, "Run directory (its checkpoint.bin) or checkpoint file")->required();
  cmd->add_option("--out", args->out, "Packing file to write")->required();
  cmd->add_flag("--force", args->force, "Overwrite --out if it exists");
  cmd->callback([args] { set_exit_code(write_packing(*args)); });
}

}  // namespace wetgran
