// libFuzzer: the batch query CSV of `sitenav plan --queries`.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "sitenav/io/error.hpp"
#include "sitenav/io/query_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const auto& q : sitenav::io::parseQueryCsv(text, "fuzz.csv"))
      if (!(std::abs(q.start.x) <= 1e7 && std::abs(q.goal.y) <= 1e7 && std::isfinite(q.goal.yaw) &&
            q.line >= 2))
        __builtin_trap();
  } catch (const sitenav::InputError&) {
  }
  return 0;
}
