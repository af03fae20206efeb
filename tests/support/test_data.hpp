#pragma once
/// \file Where tests find the shared benchmark data (../shared/data or $SITENAV_DATA).
#include <cstdlib>
#include <filesystem>
#include <string>

namespace sitenav::test {

/// The data folder, or an empty path when it is absent (tests then GTEST_SKIP()).
inline std::filesystem::path dataDir() {
  if (const char* env = std::getenv("SITENAV_DATA"); env && *env) {
    std::filesystem::path p(env);
    return std::filesystem::is_directory(p) ? p : std::filesystem::path();
  }
  std::filesystem::path p = std::filesystem::path(SITENAV_SOURCE_DIR) / ".." / "shared" / "data";
  return std::filesystem::is_directory(p) ? p : std::filesystem::path();
}

inline std::filesystem::path sourceDir() { return SITENAV_SOURCE_DIR; }
inline std::string cliPath() { return SITENAV_CLI_PATH; }

}  // namespace sitenav::test
