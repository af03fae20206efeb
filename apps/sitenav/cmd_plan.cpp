// Placeholder until the plan subcommand lands; replaced by its implementation.
#include <iostream>

#include "commands.hpp"

namespace sitenav::cli {

void addPlanCommand(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand("plan", "(not available in this build yet)");
  sub->callback([&run] {
    run = [] {
      std::cerr << "sitenav plan: not available in this build yet\n";
      return 2;
    };
  });
}

}  // namespace sitenav::cli
