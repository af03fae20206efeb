// Placeholder until the route subcommand lands; replaced by its implementation.
#include <iostream>

#include "commands.hpp"

namespace sitenav::cli {

void addRouteCommand(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand("route", "(not available in this build yet)");
  sub->callback([&run] {
    run = [] {
      std::cerr << "sitenav route: not available in this build yet\n";
      return 2;
    };
  });
}

}  // namespace sitenav::cli
