// Build-time generator of src/planning/free_space_defaults.hpp's tables: computes the four
// free-space heuristic tables of the default costs (SearchConfig{}, 4 m blocks) with the
// library's own FreeSpaceTable and writes them, with the lookup, as C++ source.
//   gen_free_space_tables OUT.cpp
#include <cstdio>
#include <string>

#include "../src/planning/free_space_defaults.hpp"
#include "planning/heuristic.hpp"

namespace sitenav::detail {
// The generator itself computes every table (heuristic.cpp asks this first).
const std::vector<float>* precomputedFreeSpaceTable(int, int) { return nullptr; }
}  // namespace sitenav::detail

int main(int argc, char** argv) {
  using namespace sitenav;
  if (argc != 2) {
    std::fprintf(stderr, "usage: gen_free_space_tables OUT.cpp\n");
    return 2;
  }
  const std::string tmp = std::string(argv[1]) + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "gen_free_space_tables: %s: cannot write\n", tmp.c_str());
    return 2;
  }
  std::fprintf(f, "// Generated at build time by tools/gen_free_space_tables.cpp: do not edit.\n");
  std::fprintf(f,
               "#include \"planning/free_space_defaults.hpp\"\n\nnamespace sitenav::detail "
               "{\nnamespace {\n");
  const SearchConfig defaults;
  for (int parity : {0, 1})
    for (int gear : {1, -1}) {
      const FreeSpaceTable t(defaults, detail::kPrecomputedBlockLength, parity, gear,
                             FreeSpaceTable::kMargin);
      std::fprintf(f, "const std::vector<float> kTable%d%c = {", parity, gear > 0 ? 'F' : 'B');
      for (std::size_t i = 0; i < t.values().size(); ++i)
        // Hexadecimal floats: exact, and valid C++17 literals with the f suffix.
        std::fprintf(f, "%s%af,", i % 8 == 0 ? "\n    " : " ", static_cast<double>(t.values()[i]));
      std::fprintf(f, "};\n");
    }
  std::fprintf(
      f,
      "}  // namespace\n\n"
      "const std::vector<float>* precomputedFreeSpaceTable(int parity, int arrival_gear) {\n"
      "  if (parity == 0) return arrival_gear > 0 ? &kTable0F : &kTable0B;\n"
      "  if (parity == 1) return arrival_gear > 0 ? &kTable1F : &kTable1B;\n"
      "  return nullptr;\n"
      "}\n\n}  // namespace sitenav::detail\n");
  if (std::fclose(f) != 0 || std::rename(tmp.c_str(), argv[1]) != 0) {
    std::fprintf(stderr, "gen_free_space_tables: %s: cannot write\n", argv[1]);
    return 2;
  }
  return 0;
}
