// sitenav — construction-site navigation for an autonomous wheeled excavator.
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "sitenav/io/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sitenav: plan, draw and simulate pose-to-pose drives of a construction machine"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for all subcommands");
  sitenav::cli::Runner run;
  sitenav::cli::addRouteCommand(app, run);
  sitenav::cli::addPlanCommand(app, run);
  sitenav::cli::addSimulateCommand(app, run);
  sitenav::cli::addDemoCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "sitenav: " << e.what() << " (see --help)\n";
    return 2;
  }
  if (!run) {
    std::cerr << "sitenav: no subcommand chosen (see --help)\n";
    return 2;
  }
  try {
    return run();
  } catch (const sitenav::InputError& e) {
    std::cerr << "sitenav: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sitenav: internal error: " << e.what() << '\n';
    return 3;
  }
}
