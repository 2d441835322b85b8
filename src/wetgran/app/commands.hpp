#pragma once
// The subcommands of the wetgran program; each registers itself on the CLI11 app and records its
// exit code for main.
#include <CLI/CLI.hpp>

namespace wetgran {

void add_run_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_report_command(CLI::App& app);
/// `packing --from RUN --out FILE`: a run's state as the start of another (packing_command.cpp).
void add_packing_command(CLI::App& app);
/// `sweep plan|run` and `analyze`: launchers of the Python sweep tools (sweep_command.cpp).
void add_sweep_commands(CLI::App& app);

void set_exit_code(int code);
int exit_code();

}  // namespace wetgran
