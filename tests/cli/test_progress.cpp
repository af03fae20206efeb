// Monte Carlo progress when stderr is no terminal (a log, a pipe): one line per tenth of the
// runs with the count, the rate and the time left, and no carriage returns.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <vector>

#include "support/cli_run.hpp"

namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(ProgressCli, ALineEveryTenthWithRateAndTimeLeft) {
  if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
  sitenav::test::TempDir dir;
  const std::string scenario =
      (sitenav::test::sourceDir() / "scenarios/paper/fig11_forward_open.yaml").string();
  const auto r = sitenav::test::runCli(
      dir, "simulate " + scenario + " --runs 20 --threads 2 -o " + dir.path("mc.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  const std::regex line(R"(sitenav simulate: (\d+)/20 runs \((\d+) %\), [0-9.]+ runs/s, .+ left)");
  std::vector<int> done;
  for (const std::string& l : lines(r.err)) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, line)) << "unexpected line: " << l;
    done.push_back(std::stoi(m[1]));
    EXPECT_EQ(std::stoi(m[2]), done.back() * 100 / 20);
  }
  // Ten lines, at 2, 4, ..., 20 runs.
  ASSERT_EQ(done.size(), 10u) << r.err;
  for (std::size_t k = 0; k < done.size(); ++k) EXPECT_EQ(done[k], 2 * static_cast<int>(k + 1));
  EXPECT_NE(lines(r.err).back().find("0 s left"), std::string::npos);
}

TEST(ProgressCli, OneRunPrintsNoProgress) {
  if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
  sitenav::test::TempDir dir;
  const std::string scenario =
      (sitenav::test::sourceDir() / "scenarios/paper/fig11_forward_open.yaml").string();
  const auto r = sitenav::test::runCli(dir, "simulate " + scenario);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
}

}  // namespace

// On a terminal (a pseudo-terminal made by util-linux `script`): one line rewritten in place.
TEST(ProgressCli, OnATerminalOneLineRewrittenInPlace) {
  if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
  if (std::system("command -v script >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no `script` to make a terminal";
  sitenav::test::TempDir dir;
  const std::string scenario =
      (sitenav::test::sourceDir() / "scenarios/paper/fig11_forward_open.yaml").string();
  std::string inner = "'";
  inner += sitenav::test::cliPath();
  inner += "' simulate '";
  inner += scenario;
  inner += "' --runs 20 --threads 2";
  const std::string out = dir.path("tty.txt");
  std::string cmd = "script -qec \"";
  cmd += inner;
  cmd += "\" /dev/null > '";
  cmd += out;
  cmd += "' 2>&1 </dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string text = sitenav::test::slurp(out);
  EXPECT_NE(text.find("\r20/20 runs (100 %), "), std::string::npos) << text;
  EXPECT_NE(text.find("runs/s, 0 s left"), std::string::npos) << text;
  EXPECT_EQ(text.find("sitenav simulate: "), std::string::npos) << "the log form on a terminal:\n"
                                                                << text;
}
