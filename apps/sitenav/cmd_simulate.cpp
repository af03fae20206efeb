// Placeholder until the simulate subcommand lands; replaced by its implementation.
#include <iostream>

#include "commands.hpp"

namespace sitenav::cli {

void addSimulateCommand(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand("simulate", "(not available in this build yet)");
  sub->callback([&run] {
    run = [] {
      std::cerr << "sitenav simulate: not available in this build yet\n";
      return 2;
    };
  });
}

}  // namespace sitenav::cli
