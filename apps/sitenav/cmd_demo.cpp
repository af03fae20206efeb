// Placeholder until the demo subcommand lands; replaced by its implementation.
#include <iostream>

#include "commands.hpp"

namespace sitenav::cli {

void addDemoCommand(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand("demo", "(not available in this build yet)");
  sub->callback([&run] {
    run = [] {
      std::cerr << "sitenav demo: not available in this build yet\n";
      return 2;
    };
  });
}

}  // namespace sitenav::cli
