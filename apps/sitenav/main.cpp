// sitenav — construction-site navigation for an autonomous wheeled excavator.
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "sitenav/io/error.hpp"

#ifndef SITENAV_VERSION
#define SITENAV_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"sitenav: plan, draw and simulate pose-to-pose drives of a construction machine"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for all subcommands");
  bool version = false;  // handled before parsing; listed here for --help
  app.add_flag("--version", version, "Print the version and exit");
  sitenav::cli::Runner run;
  sitenav::cli::addRouteCommand(app, run);
  sitenav::cli::addPlanCommand(app, run);
  sitenav::cli::addSimulateCommand(app, run);
  sitenav::cli::addDemoCommand(app, run);
  // Before CLI11: a version request, and a first word that is no subcommand (CLI11 would only
  // say that a subcommand is required).
  if (argc >= 2 && std::strcmp(argv[1], "--version") == 0) {
    std::cout << "sitenav " << SITENAV_VERSION << '\n';
    return 0;
  }
  if (argc >= 2 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "sitenav: unknown subcommand '" << argv[1] << "' (expected one of: " << names
                << "; see --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::string what = e.what();
    if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
      // "The following arguments were not expected: 1 --star": name the unknown option.
      std::istringstream words(
          what.substr(what.find(':') == std::string::npos ? 0 : what.find(':') + 1));
      std::string w, option, other;
      while (words >> w) {
        if (w.size() > 1 && w[0] == '-' && option.empty())
          option = w;
        else if (other.empty())
          other = w;
      }
      what = !option.empty() ? "unknown option '" + option.substr(0, option.find('=')) + "'"
                             : "unexpected argument '" + other + "'";
    }
    std::cerr << "sitenav: " << what << " (see --help)\n";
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
  } catch (const std::bad_alloc&) {
    // Every input is bounded (docs/FORMATS.md, "Limits"); running out of memory anyway is a bug.
    std::cerr << "sitenav: internal error: out of memory (please report the input)\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "sitenav: internal error: " << e.what() << '\n';
    return 3;
  }
}
