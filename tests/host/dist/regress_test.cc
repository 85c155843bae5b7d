// vrc regress in one process: the sweep file and its refusals, the cases it
// makes, the result files as cases finish, --resume and --rerun-failed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/core/error.h"
#include "host/dist/sweep.h"
#include "tests/host/cli_util.h"
#include "tests/host/test_util.h"

namespace vrc::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ErrorOf(const std::string& text) {
  try {
    host::ExpandSweep(host::ParseSweep(text, "s.json"), "s.json");
  } catch (const host::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Sweep, CasesInAFixedOrderCoresAndFaultsOnlyForRtl) {
  const auto cases = host::ExpandSweep(
      host::ParseSweep(R"({"volumes": ["sphere:8", "blobs:6:2"], "engines": ["rtl", "systemc"],
                           "cores": ["single", "interleaved"], "bits": [8, 12],
                           "dirs": ["+x", "-z"], "faults": ["none", "flip:a:3@10"]})",
                       "s.json"),
      "s.json");
  // Per volume: rtl 2 cores x 2 bits x 2 dirs x 2 faults + systemc 2 bits x 2 dirs.
  ASSERT_EQ(cases.size(), 2u * (16 + 4));
  EXPECT_EQ(cases[0].Id(), "sphere:8|auto|rtl|single|8|trunc|+x|none");
  EXPECT_EQ(cases[1].Id(), "sphere:8|auto|rtl|single|8|trunc|+x|flip:a:3@10");
  EXPECT_EQ(cases[2].Id(), "sphere:8|auto|rtl|single|8|trunc|-z|none");
  EXPECT_EQ(cases[16].Id(), "sphere:8|auto|systemc|single|8|trunc|+x|none");
  EXPECT_EQ(cases[20].Id(), "blobs:6:2|auto|rtl|single|8|trunc|+x|none");
  for (size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(cases[i].index, static_cast<int>(i));
}

TEST(Sweep, RefusedBeforeAnyCaseNamingFieldAndValue) {
  const std::pair<const char*, const char*> bad[] = {
      {R"({"volumes": ["sphere:8"], "colours": ["red"]})", "unknown field \"colours\""},
      {R"({"volumes": ["sphere:8"], "bits": []})", "bits []: an empty list"},
      {R"({"volumes": []})", "volumes []: an empty list"},
      {R"({"volumes": ["sphere:8"], "bits": ["twelve"]})", "bits \"twelve\": expected whole"},
      {R"({"volumes": ["sphere:8"], "dirs": "+x"})", "dirs \"+x\": expected a list"},
      {R"({"volumes": ["sphere:8"], "engines": ["maximum"]})", "engines \"maximum\""},
      {R"({"volumes": ["sphere:8"], "bits": [17]})", "bits 17"},
      {R"({"volumes": ["sphere:8"], "engines": ["systemc"], "bits": [10]})",
       "engines \"systemc\" with bits 10"},
      {R"({"volumes": ["sphere:8"], "cores": ["triple"]})", "triple"},
      {R"({"volumes": ["cube:8"]})", "volumes \"cube:8\""},
      {R"({"volumes": ["sphere:1"]})", "volumes \"sphere:1\""},
      {R"({"volumes": ["/nonexistent/v.vdt"]})", "/nonexistent/v.vdt\": no such file"},
      {R"({"volumes": ["sphere:8"], "maps": ["none.vmt"]})", "maps \"none.vmt\""},
      {R"({"volumes": ["sphere:8"], "dirs": ["+w"]})", "+w"},
      {R"({"volumes": ["sphere:8"], "faults": ["flip:q:3@1"]})", "flip:q:3@1"},
      {R"({"volumes": ["sphere:8"], "bits": [8], "faults": ["flip:a:9@1"]})",
       "faults \"flip:a:9@1\": bit outside the 8-bit register"},
      {R"({"maps": ["auto"]})", "volumes: missing"},
      {R"([1, 2])", "expected an object"},
      {R"({"volumes": )", "not JSON"},
  };
  for (const auto& [text, want] : bad) {
    const std::string e = ErrorOf(text);
    EXPECT_NE(e.find(want), std::string::npos) << text << "\n  gave: " << e;
    EXPECT_NE(e.find("s.json"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

json Results(const std::string& dir) { return json::parse(Slurp(dir + "/results.json")); }

TEST(Regress, ResultFilesJsonAndJunitOneCaseEach) {
  TempDir t;
  WriteText(t.File("s.json"), R"({"volumes": ["sphere:12", "blobs:10:4"], "bits": [8, 12],
      "engines": ["rtl", "systemc"], "dirs": ["+y", "-x"],
      "faults": ["none", "flip:a:2@30", "flip:a:2@999999"]})");
  const CliResult r = RunVrc("regress " + t.File("s.json") + " --out " + t.File("out") +
                             " --threads 2", t.path());
  // The fault beyond every render's samples never strikes: those fail.
  EXPECT_EQ(r.code, 1) << r.err;
  const json j = Results(t.File("out"));
  ASSERT_EQ(j["cases"].size(), 2u * (2 * 2 * 3 + 2 * 2));
  EXPECT_EQ(j["finished"], j["cases"].size());
  int failed = 0, caught = 0;
  for (size_t i = 0; i < j["cases"].size(); ++i) {
    const json& c = j["cases"][i];
    EXPECT_EQ(c["index"], i);
    const std::string id = c["id"];
    if (id.find("@999999") != std::string::npos) {
      EXPECT_EQ(c["status"], "fail") << id;
      EXPECT_NE(c["message"].get<std::string>().find("never struck"), std::string::npos);
      ++failed;
    } else if (id.find("@30") != std::string::npos) {
      EXPECT_EQ(c["status"], "pass") << c.dump();
      EXPECT_NE(c["message"].get<std::string>().find("caught at pixel"), std::string::npos);
      EXPECT_TRUE(c["pixel"].is_array());
      EXPECT_TRUE(c["sample"].is_number());
      ++caught;
    } else {
      EXPECT_EQ(c["status"], "pass") << c.dump();
      EXPECT_EQ(c["message"], "identical");
    }
  }
  EXPECT_EQ(failed, 8);
  EXPECT_EQ(caught, 8);
  EXPECT_EQ(j["failed"], failed);
  EXPECT_TRUE(j["schema"].is_number_integer());
  EXPECT_TRUE(j["version"].is_string());
  const std::string xml = Slurp(t.File("out/results.xml"));
  EXPECT_NE(xml.find("<testsuite name=\"vrc regress\" tests=\"32\" failures=\"8\""),
            std::string::npos) << xml.substr(0, 300);
  size_t n = 0;
  for (size_t at = xml.find("<testcase "); at != std::string::npos; at = xml.find("<testcase ", at + 1)) ++n;
  EXPECT_EQ(n, 32u);
  EXPECT_NE(xml.find("<failure message=\"fault flip:a:2@999999 never struck"), std::string::npos);
  EXPECT_NE(r.out.find("32 cases, 8 failed"), std::string::npos) << r.out;
}

TEST(Regress, ResumeKeepsFinishedCasesAndRerunFailedRunsOnlyThose) {
  TempDir t;
  const std::string out = " --out " + t.File("out") + " --no-progress";
  // A first run of part of the sweep stands for a run killed half way.
  CliResult r = RunVrc("regress --volumes sphere:10 --bits 8,12 --dirs +x" + out, t.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const json first = Results(t.File("out"));
  r = RunVrc("regress --volumes sphere:10 --bits 8,12 --dirs +x,-y --faults none,flip:a:2@999999 "
             "--resume" + out, t.path());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("2 of 8 cases from"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("6 to run"), std::string::npos) << r.err;
  json j = Results(t.File("out"));
  ASSERT_EQ(j["cases"].size(), 8u);
  // The two earlier cases are kept as they were (their seconds too).
  EXPECT_EQ(j["cases"][0]["seconds"], first["cases"][0]["seconds"]);
  EXPECT_EQ(j["failed"], 4);
  r = RunVrc("regress --volumes sphere:10 --bits 8,12 --dirs +x,-y --faults none,flip:a:2@999999 "
             "--rerun-failed" + out, t.path());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("4 of 8 cases from"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("4 to run"), std::string::npos) << r.err;
  j = Results(t.File("out"));
  EXPECT_EQ(j["cases"].size(), 8u);
  EXPECT_EQ(j["failed"], 4);
}

TEST(Regress, ACaseThatCannotRunStopsTheRunAndKeepsTheFinished) {
  TempDir t;
  ASSERT_EQ(RunVrc("generate sphere --size 10 -o " + t.File("good.vdt"), t.path()).code, 0);
  ASSERT_EQ(RunVrc("generate sphere --size 10 -o " + t.File("bad.vdt"), t.path()).code, 0);
  {
    std::fstream f(t.File("bad.vdt"), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-3, std::ios::end);
    f.put('\x07');
  }
  const CliResult r = RunVrc("regress --volumes " + t.File("good.vdt") + "," + t.File("bad.vdt") +
                             " --bits 8,12 --threads 1 --no-progress --out " + t.File("out"),
                             t.path());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.vdt: checksum"), std::string::npos) << r.err;
  const json j = Results(t.File("out"));
  EXPECT_EQ(j["cases"].size(), 2u);  // both of good.vdt
  EXPECT_EQ(j["cases_in_sweep"], 4);
}

}  // namespace
}  // namespace vrc::test
