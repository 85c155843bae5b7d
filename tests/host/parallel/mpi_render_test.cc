// SPDX-License-Identifier: MIT
// `mpirun -n N vrc render ...` on this machine's loopback: the accumulators
// of one process for every engine, what --json says of the ranks, a bad run
// that writes nothing, and ranks that hold only their part of a volume.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "tests/host/cli_util.h"
#include "tests/host/test_util.h"

namespace vrc::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool HaveMpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }

// vrc under mpirun with N ranks, loopback only (shared memory between the
// ranks, the launcher's own channel on lo).
CliResult Mpirun(int n, const std::string& args, const std::string& tmp) {
  return RunVrcWith("mpirun --allow-run-as-root --oversubscribe --mca btl self,vader "
                    "--mca oob_tcp_if_include lo -n " + std::to_string(n) + " ",
                    args, tmp);
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json LastJson(const std::string& out) {
  const size_t at = out.rfind("\n{");
  return nlohmann::json::parse(at == std::string::npos ? out : out.substr(at + 1));
}

class MpiRender : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveMpirun()) {
      GTEST_SKIP() << "mpirun not found: install openmpi-bin and libopenmpi-dev "
                      "(scripts/install-deps.sh does)";
    }
    const CliResult g = RunVrc("generate sphere --dims 40,33,27 -o " + t.File("s.vdt"), t.path());
    ASSERT_EQ(g.code, 0) << g.err;
  }
  // One process and N ranks give the same accumulator bytes; the ranks'
  // --json adds up.
  void ExpectSame(const std::string& opts, int ranks) {
    SCOPED_TRACE(opts + " with " + std::to_string(ranks) + " ranks");
    const CliResult one = RunVrc("render " + t.File("s.vdt") + " " + opts +
                                 " --json --accum-out " + t.File("one.raw"), t.path());
    ASSERT_EQ(one.code, 0) << one.err;
    const CliResult many = Mpirun(ranks, "render " + t.File("s.vdt") + " " + opts +
                                  " --json --accum-out " + t.File("many.raw"), t.path());
    ASSERT_EQ(many.code, 0) << many.err;
    const std::string a = Slurp(t.File("one.raw")), b = Slurp(t.File("many.raw"));
    ASSERT_FALSE(a.empty());
    EXPECT_TRUE(a == b) << "the accumulators differ";
    const nlohmann::json j1 = LastJson(one.out), jn = LastJson(many.out);
    EXPECT_EQ(jn["ranks"], ranks);
    ASSERT_EQ(jn["samples_per_rank"].size(), static_cast<size_t>(ranks));
    uint64_t sum = 0;
    for (const auto& s : jn["samples_per_rank"]) sum += s.get<uint64_t>();
    EXPECT_EQ(sum, jn["samples_visited"].get<uint64_t>());
    EXPECT_EQ(jn["samples_total"], j1["samples_total"]);
    EXPECT_EQ(jn["width"], j1["width"]);
    EXPECT_EQ(jn["height"], j1["height"]);
    EXPECT_EQ(jn["window"], j1["window"]);  // the automatic map of the whole volume
    EXPECT_FALSE(j1.contains("ranks"));
    EXPECT_EQ(jn["schema"], j1["schema"]);
    EXPECT_TRUE(jn["schema"].is_number_integer());
    EXPECT_EQ(jn["version"], j1["version"]);
  }
  TempDir t;
};

TEST_F(MpiRender, SoftwareEngineEveryDirectionTwoRanks) {
  for (const char* d : {"+x", "-x", "+y", "-y", "+z", "-z"}) ExpectSame(std::string("--dir ") + d, 2);
}

TEST_F(MpiRender, BoxesWidthsRoundingsAndMoreRanksThanRows) {
  ExpectSame("--bits 9 --rounding nearest --bbox 3:30,4:31,2:20 --dir -z", 3);
  ExpectSame("--bits 16 --no-skip --bbox 0:40,10:12,0:27 --dir +z", 4);  // two rows, four ranks
  ExpectSame("--ert-threshold 0.6 --dir +y", 4);
}

TEST_F(MpiRender, RtlBothCoresAndSystemcOneBoardARank) {
  ExpectSame("--engine rtl --dir +x", 2);
  ExpectSame("--engine rtl --core interleaved --dir -y", 2);
  ExpectSame("--engine systemc --bbox 5:35,0:33,3:24", 2);
}

TEST_F(MpiRender, OtherFormatsAreReadWholeByEachRank) {
  const CliResult e = RunVrc("export " + t.File("s.vdt") + " -o " + t.File("s.nrrd"), t.path());
  ASSERT_EQ(e.code, 0) << e.err;
  const CliResult one = RunVrc("render " + t.File("s.nrrd") + " --dir -x --accum-out " +
                               t.File("one.raw"), t.path());
  const CliResult two = Mpirun(2, "render " + t.File("s.nrrd") + " --dir -x --accum-out " +
                                  t.File("two.raw"), t.path());
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_TRUE(Slurp(t.File("one.raw")) == Slurp(t.File("two.raw")));
}

TEST_F(MpiRender, MaximumQualityGivesThePictureOfOneProcess) {
  // No integers here: the double-precision image, through the same picture.
  ASSERT_EQ(RunVrc("render " + t.File("s.vdt") + " --quality maximum -o " + t.File("one.png"),
                   t.path()).code, 0);
  const CliResult two = Mpirun(2, "render " + t.File("s.vdt") + " --quality maximum -o " +
                                      t.File("two.png"), t.path());
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_TRUE(Slurp(t.File("one.png")) == Slurp(t.File("two.png")));
}

TEST_F(MpiRender, MipSplitsShadingIsOneProcess) {
  // A MIP ray lies in one rank's rows: the accumulators of one process.
  ASSERT_EQ(RunVrc("render " + t.File("s.vdt") + " --mode mip --dir -y --accum-out " +
                       t.File("m1.raw"), t.path()).code, 0);
  const CliResult two = Mpirun(2, "render " + t.File("s.vdt") + " --mode mip --dir -y --accum-out " +
                                      t.File("m2.raw"), t.path());
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_TRUE(Slurp(t.File("m1.raw")) == Slurp(t.File("m2.raw")));
  // A gradient at a rank's edge reads its neighbour's voxels; the values
  // image is not gathered.
  const int before = CountFiles(t.path());
  for (const char* opts : {"--shade", "--gradient-opacity edges", "--mode mip --values-out v.raw"}) {
    const CliResult r = Mpirun(2, "render " + t.File("s.vdt") + " " + opts + " -o " +
                                      t.File("x.png"), t.path());
    EXPECT_EQ(r.code, 2) << opts << ": " << r.err;
    EXPECT_NE(r.err.find("one process only"), std::string::npos) << r.err;
  }
  EXPECT_EQ(CountFiles(t.path()), before);
}

TEST_F(MpiRender, FailuresSayOnceAndWriteNothing) {
  const int before = CountFiles(t.path());
  CliResult r = Mpirun(3, "render " + t.File("none.vdt") + " -o " + t.File("x.png"), t.path());
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(r.err.find("none.vdt: open: no such file"),
            r.err.rfind("none.vdt: open: no such file")) << r.err;
  EXPECT_NE(r.err.find("none.vdt"), std::string::npos) << r.err;
  // Bad usage: every rank refuses it, rank 0 alone says so (the others wait
  // for its line before they exit, so the launcher cannot cut it off).
  r = Mpirun(3, "render " + t.File("s.vdt") + " --threds 2", t.path());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("did you mean --threads?"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("did you mean"), r.err.rfind("did you mean")) << r.err;
  r = Mpirun(2, "render " + t.File("s.vdt") + " --engine rtl --trace " + t.File("w.fst"),
             t.path());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--trace: one process only"), std::string::npos) << r.err;
  r = Mpirun(2, "render " + t.File("s.vdt") + " --view 30,20 -o " + t.File("x.png"), t.path());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--view 30,20: one process only"), std::string::npos) << r.err;
  // A corrupted voxel: rank 0's read of the whole file catches it.
  {
    std::fstream f(t.File("s.vdt"), std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-101, std::ios::end);
    const char b = static_cast<char>(f.get());
    f.seekp(-101, std::ios::end);
    f.put(static_cast<char>(b ^ 0x10));
  }
  r = Mpirun(2, "render " + t.File("s.vdt") + " -o " + t.File("x.png"), t.path());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("checksum"), std::string::npos) << r.err;
  EXPECT_EQ(CountFiles(t.path()), before);
}

// Four ranks of a 768 MiB volume: each holds its quarter, read straight
// from the file, and stays below a third of the volume at its peak.
TEST_F(MpiRender, EachRankHoldsOnlyItsPart) {
  const std::string big = t.File("big.vdt");
  ASSERT_EQ(RunVrc("generate sphere --dims 512,768,1024 -o " + big, t.path()).code, 0);
  const uint64_t volume_bytes = fs::file_size(big);
  const CliResult r = Mpirun(4, "render " + big + " --dir +x --json -o " + t.File("big.png"),
                             t.path());
  fs::remove(big);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = LastJson(r.out);
  ASSERT_EQ(j["peak_rss_per_rank"].size(), 4u);
  for (const auto& p : j["peak_rss_per_rank"]) {
    EXPECT_GT(p.get<uint64_t>(), volume_bytes / 5) << "a rank that holds less than its part?";
    EXPECT_LT(p.get<uint64_t>(), volume_bytes / 3) << j.dump();
  }
  std::printf("volume %.0f MiB; peak per rank (MiB):", volume_bytes / 1048576.0);
  for (const auto& p : j["peak_rss_per_rank"]) std::printf(" %.0f", p.get<uint64_t>() / 1048576.0);
  std::printf("\n");
}


// The same sweep at 1, 2 and 4 ranks: the same result files, case for case
// (but each case's seconds).
json ResultsWithoutTimes(const std::string& dir) {
  json j = nlohmann::json::parse(Slurp(dir + "/results.json"));
  for (json& c : j["cases"]) c.erase("seconds");
  return j;
}

TEST(MpiRegress, ResultFilesTheSameAtAnyRankCount) {
  if (!HaveMpirun()) GTEST_SKIP() << "mpirun not found: install openmpi-bin (scripts/install-deps.sh)";
  TempDir t;
  const std::string sweep = "regress --volumes sphere:14,blobs:12:5 --bits 8,12 --roundings "
                            "trunc,nearest --dirs +x,-z --engines rtl,systemc --cores "
                            "single,interleaved --faults none,flip:a:2@40 --no-progress --out ";
  const CliResult one = RunVrc(sweep + t.File("one") + " --threads 1", t.path());
  ASSERT_EQ(one.code, 0) << one.err;
  const json base = ResultsWithoutTimes(t.File("one"));
  ASSERT_EQ(base["cases"].size(), 2u * (2 * 2 * 2 * 2 * 2 + 2 * 2 * 2));
  for (int n : {2, 4}) {
    const std::string dir = t.File("n" + std::to_string(n));
    const CliResult r = Mpirun(n, sweep + dir, t.path());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(ResultsWithoutTimes(dir), base) << n << " ranks";
    EXPECT_NE(r.err.find("on " + std::to_string(n) + " ranks"), std::string::npos) << r.err;
  }
}

// Views and --coverage at 1 and 2 ranks: the same cases, and each rank's
// coverage files merge by rank 0 into the same counts.
TEST(MpiRegress, ViewsAndCoverageTheSameAtOneAndTwoRanks) {
  if (!HaveMpirun()) GTEST_SKIP() << "mpirun not found: install openmpi-bin (scripts/install-deps.sh)";
  ASSERT_EQ(std::system("command -v verilator_coverage >/dev/null 2>&1"), 0)
      << "verilator_coverage not found: install verilator (scripts/install-deps.sh)";
  TempDir t;
  const std::string sweep = "regress --volumes sphere:12,blobs:10:3 --roundings trunc,nearest "
                            "--dirs +x --views '30,20;-60,45' --coverage --no-progress --out ";
  const CliResult one = RunVrc(sweep + t.File("one") + " --threads 1", t.path());
  ASSERT_EQ(one.code, 0) << one.err;
  const CliResult two = Mpirun(2, sweep + t.File("two"), t.path());
  ASSERT_EQ(two.code, 0) << two.err;
  json a = ResultsWithoutTimes(t.File("one")), b = ResultsWithoutTimes(t.File("two"));
  ASSERT_EQ(a["cases"].size(), 2u * 2 * 3);
  EXPECT_EQ(a["cases"], b["cases"]);
  EXPECT_EQ(a["coverage"]["cases"], 12);
  for (const char* k : {"cases", "points", "kinds", "files", "cover_points", "never_hit"}) {
    EXPECT_EQ(a["coverage"][k], b["coverage"][k]) << k;
  }
  EXPECT_GT(a["coverage"]["points"]["covered"].get<uint64_t>(), 0u);
}

TEST(MpiRegress, ARankThatFailsStopsTheRunNamingRankAndCase) {
  if (!HaveMpirun()) GTEST_SKIP() << "mpirun not found: install openmpi-bin (scripts/install-deps.sh)";
  TempDir t;
  ASSERT_EQ(RunVrc("generate sphere --size 10 -o " + t.File("bad.vdt"), t.path()).code, 0);
  {
    std::fstream f(t.File("bad.vdt"), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-3, std::ios::end);
    f.put('\x07');
  }
  const CliResult r = Mpirun(2, "regress --volumes sphere:10," + t.File("bad.vdt") +
                                    " --bits 8,12,16 --no-progress --out " + t.File("out"),
                             t.path());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bad.vdt: checksum"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", case "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rank "), std::string::npos) << r.err;
  const json j = nlohmann::json::parse(Slurp(t.File("out/results.json")));
  for (const json& c : j["cases"]) {
    EXPECT_EQ(c["id"].get<std::string>().rfind("sphere:10|", 0), 0u) << c.dump();
    EXPECT_EQ(c["status"], "pass");
  }
}

}  // namespace
}  // namespace vrc::test
