#pragma once
/// \file Runs the sitenav CLI in a shell for end-to-end tests: exit code, stdout and stderr.
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "support/temp_files.hpp"
#include "support/test_data.hpp"

namespace sitenav::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `sitenav ARGS` (ARGS as a shell would split them), its output kept in files of `folder`.
inline CliRun runCliIn(const std::string& folder, const std::string& args) {
  const std::string out = folder + "/stdout.txt", err = folder + "/stderr.txt";
  std::string cmd = "'";  // built piecewise: GCC 12 warns (-Wrestrict) on one long chain
  cmd += cliPath();
  cmd += "' ";
  cmd += args;
  cmd += " >'";
  cmd += out;
  cmd += "' 2>'";
  cmd += err;
  cmd += "' </dev/null";
  const int rc = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// runCliIn with the output files in a TempDir.
inline CliRun runCli(const TempDir& dir, const std::string& args) {
  return runCliIn(dir.path(""), args);
}

/// An ASCII `.grid` of `cols` x `rows` cells of 1 m, fenced; `fill(col, row_from_top)` adds more.
template <class F>
std::string fencedGrid(int cols, int rows, F&& fill) {
  std::string g = "sitenav-grid\nresolution 1\norigin 0 0\nmap\n";
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const bool fence = c == 0 || r == 0 || c == cols - 1 || r == rows - 1;
      g += fence || fill(c, r) ? '#' : '.';
    }
    g += '\n';
  }
  return g;
}

}  // namespace sitenav::test
