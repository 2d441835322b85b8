// wetgran: the command-line program. Subcommands: run, demo, report, packing, sweep, analyze (see --help).
#include <CLI/CLI.hpp>

#include "wetgran/app/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "wetgran: discrete-element simulation of wet granular materials (frictional Hertz-Mindlin spheres with "
      "pendular capillary bridges) in steady simple shear, in a Lees-Edwards cell under controlled normal stress.\n"
      "Units are reduced (grain diameter a, mass m, pressure P, time sqrt(m/(aP))); see docs/."};
  app.require_subcommand(1);
  wetgran::add_run_command(app);
  wetgran::add_demo_command(app);
  wetgran::add_report_command(app);
  wetgran::add_packing_command(app);
  wetgran::add_sweep_commands(app);
  CLI11_PARSE(app, argc, argv);
  return wetgran::exit_code();
}
