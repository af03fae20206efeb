// Writes the held-out manoeuvres (planning/site_generator.hpp generateManoeuvre) of a seed range
// as ASCII maps and query CSVs for scripts/heldout-eval.sh, which plans them with the CLI.
// Usage: heldout_export OUT_DIR FIRST_SEED LAST_SEED [QUERIES_PER_YARD]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "sitenav/core/vehicle.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/query_csv.hpp"
#include "sitenav/planning/planning_map.hpp"
#include "sitenav/planning/site_generator.hpp"

using namespace sitenav;

namespace {

void writeQuery(std::ofstream& csv, const Pose2& s, const Pose2& g) {
  char line[256];
  std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", s.x, s.y, rad2deg(s.yaw), g.x,
                g.y, rad2deg(g.yaw));
  csv << line;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: heldout_export OUT_DIR FIRST_SEED LAST_SEED [QUERIES_PER_YARD]\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  const std::uint64_t first = std::strtoull(argv[2], nullptr, 10),
                      last = std::strtoull(argv[3], nullptr, 10);
  const std::size_t per_yard = argc > 4 ? std::strtoul(argv[4], nullptr, 10) : 10;
  std::filesystem::create_directories(out);
  std::ofstream manifest(out / "manifest.csv");
  manifest << "family,seed,map,queries\n";
  for (ManoeuvreFamily f : {ManoeuvreFamily::ParallelMove, ManoeuvreFamily::Bay,
                            ManoeuvreFamily::DeadEnd, ManoeuvreFamily::Yard}) {
    for (std::uint64_t seed = first; seed <= last; ++seed) {
      const Manoeuvre m = generateManoeuvre(f, seed);
      const std::string stem = std::string(toString(f)) + "_" + std::to_string(seed);
      std::ofstream(out / (stem + ".grid")) << toAsciiGrid(m.map);
      std::ofstream csv(out / (stem + ".csv"));
      csv << io::kQueryCsvHeader << '\n';
      writeQuery(csv, m.start, m.goal);
      if (f == ManoeuvreFamily::Yard && per_yard > 1) {
        // More queries on the same yard: the batch mode's site is prepared once for them.
        const PlanningMap pm(m.map, VehicleParams{});
        for (const auto& [s, g] : generateQueries(pm, per_yard - 1, 30.0, 1000.0, seed * 7919))
          writeQuery(csv, s, g);
      }
      manifest << toString(f) << ',' << seed << ',' << stem << ".grid," << stem << ".csv\n";
    }
  }
  std::printf("heldout_export: seeds %llu..%llu in %s\n", static_cast<unsigned long long>(first),
              static_cast<unsigned long long>(last), out.string().c_str());
  return 0;
}
