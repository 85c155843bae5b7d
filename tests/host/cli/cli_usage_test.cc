// SPDX-License-Identifier: MIT
// `vrc` itself: --version, help, a misspelt command or option named with
// the closest one, and the exit codes every command shares (0 done, 1
// differs or failed, 2 bad usage).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "host/cli/suggest.h"
#include "tests/host/cli_util.h"

namespace vrc {
namespace {

class Usage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vrc_usage_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  test::CliResult Run(const std::string& args) { return test::RunVrc(args, dir_.string()); }
  std::filesystem::path dir_;
};

TEST_F(Usage, VersionNamesTheToolsItWasBuiltWith) {
  for (const char* args : {"--version", "version"}) {
    const test::CliResult r = Run(args);
    EXPECT_EQ(r.code, 0) << args << r.err;
    EXPECT_EQ(r.out.rfind(std::string("vrc ") + VRC_TEST_VERSION + "\n", 0), 0u) << r.out;
    EXPECT_NE(r.out.find(std::string("Verilator ") + VRC_TEST_VERILATOR), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("SystemC 2."), std::string::npos) << r.out;
  }
}

TEST_F(Usage, HelpListsCommandsAndExitCodes) {
  test::CliResult r = Run("help");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("render"), std::string::npos);
  EXPECT_NE(r.out.find("Exit codes: 0 done; 1 "), std::string::npos) << r.out;
  r = Run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("2 bad usage"), std::string::npos) << r.out;
  r = Run("help render");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("--engine"), std::string::npos) << r.out;
  r = Run("help rendr");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "vrc help: unknown command 'rendr'\n");
}

TEST_F(Usage, AMisspeltCommandIsNamedWithTheClosest) {
  test::CliResult r = Run("rendr x.vdt");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "vrc: unknown command 'rendr'; did you mean 'render'? (vrc --help lists the commands)\n");
  r = Run("comapre");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean 'compare'?"), std::string::npos) << r.err;
  r = Run("zzzzzzzz");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "vrc: unknown command 'zzzzzzzz' (vrc --help lists the commands)\n");
  r = Run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.OneLineError()) << r.err;
}

TEST_F(Usage, AnUnknownOptionIsNamedWithTheClosest) {
  const test::CliResult r = Run("render x.vdt --thread 2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(r.OneLineError()) << r.err;
  EXPECT_NE(r.err.find("vrc render: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--thread"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean --threads?"), std::string::npos) << r.err;
}

TEST_F(Usage, BadUsageIsTwoAndAFailureOne) {
  // A malformed option value: bad usage.
  test::CliResult r = Run("generate sphere --size abc -o " + (dir_ / "s.vdt").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(r.OneLineError()) << r.err;
  // An engine request the registry refuses: bad usage too.
  r = Run("render " + (dir_ / "missing.vdt").string() + " --bits 9 --quality standard");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(r.OneLineError()) << r.err;
  // A file that is not there: the command failed.
  r = Run("info " + (dir_ / "missing.vdt").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(r.OneLineError()) << r.err;
}

// vrc bench's "only" flags pick one part of the bench; two that contradict
// are bad usage, named in one line, before anything is measured or written.
TEST_F(Usage, BenchOnlyFlagsThatContradictAreRefused) {
  const std::string out = (dir_ / "bench_out").string();
  for (const char* other : {"--views-only", "--no-views", "--raycast-only", "--fresh-only"}) {
    const test::CliResult r =
        Run(std::string("bench --raycast-rtl-only ") + other + " --out " + out);
    EXPECT_EQ(r.code, 2) << other << ": " << r.err;
    EXPECT_TRUE(r.OneLineError()) << r.err;
    EXPECT_NE(r.err.find("--raycast-rtl-only: contradicts"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << other;
  }
}

TEST(Suggest, EditDistanceCountsSwapsAsOne) {
  EXPECT_EQ(cli::EditDistance("render", "render"), 0);
  EXPECT_EQ(cli::EditDistance("rendr", "render"), 1);
  EXPECT_EQ(cli::EditDistance("comapre", "compare"), 1);
  EXPECT_EQ(cli::EditDistance("abc", ""), 3);
  EXPECT_EQ(cli::EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(cli::Closest("histgram", {"histogram", "import", "info"}), "histogram");
  EXPECT_EQ(cli::Closest("xyz", {"render", "info"}), "");
}

}  // namespace
}  // namespace vrc
