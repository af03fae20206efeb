// `sitenav demo` end to end: exits 0, prints its summary and writes its pictures.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sitenav/grid/demo_site.hpp"
#include "support/cli_run.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

CliRun runCli(const std::string& args, const fs::path& tmp) {
  const auto r = sitenav::test::runCliIn(tmp.string(), args);
  return {r.code, r.out, r.err};
}

class DemoCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (sitenav::test::cliPath().empty()) GTEST_SKIP() << "CLI not built";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    tmp_ = fs::temp_directory_path() /
           ("sitenav_demo_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
  }
  void TearDown() override {
    if (!tmp_.empty()) fs::remove_all(tmp_);
  }
  fs::path tmp_;
};

bool isPng(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  char magic[8] = {};
  f.read(magic, 8);
  return f && std::string(magic + 1, 3) == "PNG";
}

}  // namespace

TEST_F(DemoCli, ExitsZeroAndWritesPictures) {
  const fs::path dir = tmp_ / "pictures" / "nested";  // created by the demo
  const CliRun r = runCli("demo --out-dir '" + dir.string() + "'", tmp_);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const fs::path route = dir / "demo_route.png";
  ASSERT_TRUE(fs::exists(route));
  EXPECT_TRUE(isPng(route));
  EXPECT_GT(fs::file_size(route), 1000u);
  // A plan and a drive picture per task.
  for (const sitenav::DemoTask& t : sitenav::demoTasks()) {
    for (const std::string kind : {"plan", "sim"}) {
      const fs::path p = dir / ("demo_" + kind + "_" + t.name + ".png");
      EXPECT_TRUE(fs::exists(p)) << p;
      EXPECT_TRUE(isPng(p)) << p;
    }
  }
  // Every picture the demo names on stdout exists and is a PNG.
  int pictures = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".png") {
      ++pictures;
      EXPECT_TRUE(isPng(e.path())) << e.path();
      EXPECT_NE(r.out.find(e.path().filename().string()), std::string::npos) << e.path();
    }
  }
  EXPECT_EQ(pictures, 1 + 2 * static_cast<int>(sitenav::demoTasks().size()));
  // The summary names the site and every task.
  EXPECT_NE(r.out.find("200 x 120"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("long_drive"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("parallel_move"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("every task reached"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("NOT every task"), std::string::npos) << r.out;
}

TEST_F(DemoCli, OutDirThatIsAFileIsExitTwo) {
  const fs::path file = tmp_ / "a_file";
  std::ofstream(file) << "x";
  const CliRun r = runCli("demo --out-dir '" + file.string() + "'", tmp_);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--out-dir"), std::string::npos) << r.err;
}

TEST_F(DemoCli, HelpWorks) {
  const CliRun r = runCli("demo --help", tmp_);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--out-dir"), std::string::npos) << r.out;
}
