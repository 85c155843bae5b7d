// SPDX-License-Identifier: MIT
// vrc regress in one process: the sweep file and its refusals, the cases it
// makes, the result files as cases finish, --resume and --rerun-failed, views,
// and --coverage's merged Verilator coverage.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/core/error.h"
#include "host/core/view.h"
#include "host/parallel/sweep.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/io/generate.h"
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

TEST(Sweep, ViewsAfterTheDirectionsTheirNameInTheId) {
  const auto cases = host::ExpandSweep(
      host::ParseSweep(R"({"volumes": ["sphere:8"], "engines": ["rtl", "software"],
                           "dirs": ["+x"], "views": ["30,20", "-45,10"],
                           "faults": ["none", "flip:a:3@10"]})",
                       "s.json"),
      "s.json");
  // rtl 3 orientations x 2 faults + software 3 orientations.
  ASSERT_EQ(cases.size(), 3u * 2 + 3);
  EXPECT_EQ(cases[0].Id(), "sphere:8|auto|rtl|single|12|trunc|+x|none");
  EXPECT_EQ(cases[2].Id(), "sphere:8|auto|rtl|single|12|trunc|view:30,20|none");
  EXPECT_EQ(cases[2].view, "30,20");
  EXPECT_EQ(cases[2].dir, "");
  EXPECT_EQ(cases[5].Id(), "sphere:8|auto|rtl|single|12|trunc|view:-45,10|flip:a:3@10");
  EXPECT_EQ(cases[8].Id(), "sphere:8|auto|software|single|12|trunc|view:-45,10|none");
  // Views alone: no +z besides them; neither: +z alone.
  const auto only = host::ExpandSweep(
      host::ParseSweep(R"({"volumes": ["sphere:8"], "views": ["10,80"]})", "s.json"), "s.json");
  ASSERT_EQ(only.size(), 1u);
  EXPECT_EQ(only[0].view, "10,80");
  const auto none =
      host::ExpandSweep(host::ParseSweep(R"({"volumes": ["sphere:8"]})", "s.json"), "s.json");
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].dir, "+z");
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
      {R"({"volumes": ["sphere:8"], "views": ["30"]})", "views '30'"},
      {R"({"volumes": ["sphere:8"], "views": ["north,10"]})", "views 'north,10'"},
      {R"({"volumes": ["sphere:8"], "views": ["30,nan"]})", "views"},
      {R"({"volumes": ["sphere:8"], "views": "30,20"})", "views \"30,20\": expected a list"},
      {R"({"volumes": ["sphere:8"], "views": [30]})", "views 30: expected strings"},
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

TEST(Sweep, ShadesAndModesInnermostTheImpossiblePairsLeftOut) {
  const host::Sweep s = host::ParseSweep(
      R"({"volumes": ["sphere:8"], "engines": ["software", "rtl", "systemc"],
          "cores": ["single"], "dirs": ["+x"],
          "shades": ["off", "on+light=-90,0+two-sided", "go=edges"],
          "modes": ["composite", "mip"]})",
      "s.json");
  const auto cases = host::ExpandSweep(s, "s.json");
  // software: off x 2 modes + 2 shaded composite; rtl single: no shading
  // stage, off x 2 modes; systemc single (the 1998 board): the same.
  ASSERT_EQ(cases.size(), 4u + 2 + 2);
  EXPECT_EQ(host::CountCases(s), cases.size());
  EXPECT_EQ(cases[0].Id(), "sphere:8|auto|software|single|12|trunc|+x|none");
  EXPECT_EQ(cases[1].Id(), "sphere:8|auto|software|single|12|trunc|+x|none|mode:mip");
  EXPECT_EQ(cases[2].Id(),
            "sphere:8|auto|software|single|12|trunc|+x|none|shade:on+light=-90,0+two-sided");
  EXPECT_EQ(cases[3].Id(), "sphere:8|auto|software|single|12|trunc|+x|none|shade:go=edges");
  EXPECT_EQ(cases[3].shade, "go=edges");
  EXPECT_EQ(cases[4].Id(), "sphere:8|auto|rtl|single|12|trunc|+x|none");
  EXPECT_EQ(cases[5].mode, "mip");
  EXPECT_EQ(cases[6].Id(), "sphere:8|auto|systemc|single|12|trunc|+x|none");
  EXPECT_EQ(cases[7].mode, "mip");
  // Spec terms, as the options they stand for.
  const host::ShadeText t = host::ParseShadeSpec("on+material=0.1,0.2,0.3,4+go=strong", "x");
  EXPECT_TRUE(t.shade);
  EXPECT_EQ(t.material, "0.1,0.2,0.3,4");
  EXPECT_EQ(t.gradient_opacity, "strong");
  EXPECT_FALSE(t.two_sided);
  const std::pair<const char*, const char*> bad[] = {
      {R"({"volumes": ["sphere:8"], "shades": ["shiny"]})", "shades \"shiny\": term 'shiny'"},
      {R"({"volumes": ["sphere:8"], "shades": ["on+on"]})", "'on' twice"},
      {R"({"volumes": ["sphere:8"], "shades": ["on=1"]})", "term 'on=1'"},
      {R"({"volumes": ["sphere:8"], "shades": ["light=-90,0"]})", "--light '-90,0': needs --shade"},
      {R"({"volumes": ["sphere:8"], "shades": ["on+light=nan,0"]})", "--light 'nan,0'"},
      {R"({"volumes": ["sphere:8"], "shades": ["on+material=2,0,0,1"]})", "ka 2"},
      {R"({"volumes": ["sphere:8"], "shades": ["go=sharp"]})", "--gradient-opacity 'sharp'"},
      {R"({"volumes": ["sphere:8"], "shades": ["off+on"]})", "term 'off'"},
      {R"({"volumes": ["sphere:8"], "shades": []})", "shades []: an empty list"},
      {R"({"volumes": ["sphere:8"], "modes": ["max"]})", "modes 'max'"},
  };
  for (const auto& [text, want] : bad) {
    const std::string e = ErrorOf(text);
    EXPECT_NE(e.find(want), std::string::npos) << text << "\n  gave: " << e;
    EXPECT_NE(e.find("s.json"), std::string::npos) << e;
  }
}

// The improved core's stage faults go only where they can strike: fd, fs,
// ag, rs with its composited cases, m with its MIP / MinIP ones, never on
// the 1998 core; CountCases says the same.
TEST(Sweep, StageFaultsOnlyOnTheImprovedCoreAndTheirModes) {
  const host::Sweep s = host::ParseSweep(
      R"({"volumes": ["sphere:8"], "engines": ["rtl"], "cores": ["single", "improved"],
          "dirs": ["+x"], "faults": ["none", "flip:ag:1@3", "flip:m:2@3"],
          "shades": ["off", "on"], "modes": ["composite", "mip"]})",
      "s.json");
  const auto cases = host::ExpandSweep(s, "s.json");
  // single: none x (off x 2 modes); improved: none x (off x 2 + on), ag x
  // (off, on) composite, m x off mip.
  ASSERT_EQ(cases.size(), 2u + 3 + 2 + 1);
  EXPECT_EQ(host::CountCases(s), cases.size());
  for (const host::Case& c : cases) {
    if (c.fault == "flip:m:2@3") {
      EXPECT_EQ(c.mode, "mip") << c.Id();
    }
    if (c.fault == "flip:ag:1@3") {
      EXPECT_EQ(c.mode, "composite") << c.Id();
    }
    if (c.fault != "none") {
      EXPECT_EQ(c.core, "improved") << c.Id();
    }
  }
  EXPECT_NE(ErrorOf(R"({"volumes": ["sphere:8"], "faults": ["stuck1:fd:1@3"]})").find("flips only"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"volumes": ["sphere:8"], "faults": ["flip:fs:8@3"]})").find("8-bit"),
            std::string::npos);
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

json Results(const std::string& dir) { return json::parse(Slurp(dir + "/results.json")); }

TEST(Regress, ShadedAndMipCasesRunAndPass) {
  TempDir d;
  const CliResult r = RunVrc("regress --volumes sphere:10 --engines software --dirs +x --views 30,20 "
                             "--shades 'off;on+light=-90,0;go=soft' --modes composite,minip "
                             "--no-progress --out " + d.File("out"),
                             d.path());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const json res = Results(d.File("out"));
  // 2 orientations x (off x 2 modes + 2 shaded).
  ASSERT_EQ(res["cases"].size(), 8u) << res.dump();
  int shaded = 0, minip = 0;
  for (const json& c : res["cases"]) {
    EXPECT_EQ(c["status"], "pass") << c.dump();
    const std::string id = c["id"];
    shaded += id.find("|shade:") != std::string::npos;
    minip += id.find("|mode:minip") != std::string::npos;
  }
  EXPECT_EQ(shaded, 4);
  EXPECT_EQ(minip, 2);
}

// The rtl engine's improved core has the shading stage and the modes: its
// shaded cases are in the sweep beside the single core's unshaded ones, and
// pass, as does a fault in its stage caught at its pixel.
TEST(Regress, TheImprovedRtlCoreShadesInTheSweep) {
  TempDir d;
  const CliResult r =
      RunVrc("regress --volumes sphere:10 --engines rtl --cores single,improved --dirs +x "
             "--views 30,20 --shades 'off;on+two-sided' --modes composite,mip "
             "--faults none,flip:ag:5@150 --no-progress --out " + d.File("out"),
             d.path());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const json res = Results(d.File("out"));
  int improved_shaded = 0, single_shaded = 0, improved = 0, stage_fault = 0;
  for (const json& c : res["cases"]) {
    EXPECT_EQ(c["status"], "pass") << c.dump();
    const std::string id = c["id"];
    const bool imp = id.find("|rtl|improved|") != std::string::npos;
    const bool shaded = id.find("|shade:") != std::string::npos;
    improved += imp;
    improved_shaded += imp && shaded;
    single_shaded += !imp && shaded;
    stage_fault += id.find("flip:ag") != std::string::npos;
  }
  EXPECT_GT(improved, 0) << res.dump();
  EXPECT_GT(improved_shaded, 0) << res.dump();
  EXPECT_EQ(single_shaded, 0) << res.dump();
  EXPECT_GT(stage_fault, 0) << res.dump();
}

TEST(Regress, MipOnTheRtlBoardWithAFaultCaughtAtItsPixel) {
  TempDir d;
  const CliResult r = RunVrc("regress --volumes sphere:10 --engines rtl --dirs +x --views 30,20 "
                             "--modes mip,minip --faults none,flip:a:3@40 --no-progress --out " +
                                 d.File("out"),
                             d.path());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const json res = Results(d.File("out"));
  ASSERT_EQ(res["cases"].size(), 8u) << res.dump();
  int caught = 0;
  for (const json& c : res["cases"]) {
    EXPECT_EQ(c["status"], "pass") << c.dump();
    const std::string msg = c["message"];
    caught += msg.find("caught at pixel") != std::string::npos;
  }
  EXPECT_EQ(caught, 4);
}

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

// A view case renders at its view: its samples are that view's inside
// samples of the volume (not +y's), every engine agrees with the software
// engine there, and a fault at a view is caught at its pixel and sample.
TEST(Regress, ViewCasesRenderAtTheirViewAndCatchFaultsThere) {
  TempDir t;
  const CliResult r = RunVrc(
      "regress --volumes sphere:12,blobs:10:4 --bits 8,12 --engines rtl,systemc --dirs +y "
      "--views '30,20;-60,45' --faults none,flip:a:2@30 --threads 2 --no-progress --out " +
          t.File("out"),
      t.path());
  EXPECT_EQ(r.code, 0) << r.err;
  const json j = Results(t.File("out"));
  // Per volume: rtl 2 bits x 3 orientations x 2 faults, systemc 2 bits x 3.
  ASSERT_EQ(j["cases"].size(), 2u * (12 + 6));
  host::SphereOptions so;
  so.dims = {12, 12, 12};
  host::BlobsOptions bo;
  bo.dims = {10, 10, 10};
  bo.seed = 4;
  const host::Volume sphere = host::GenerateSphere(so), blobs = host::GenerateBlobs(bo);
  int views = 0, view_faults = 0;
  for (const json& c : j["cases"]) {
    const std::string id = c["id"];
    EXPECT_EQ(c["status"], "pass") << c.dump();
    const size_t at = id.find("|view:");
    if (at == std::string::npos) continue;
    ++views;
    const std::string view = id.substr(at + 6, id.find('|', at + 1) - at - 6);
    const host::Volume& vol = id.rfind("sphere", 0) == 0 ? sphere : blobs;
    const host::ViewGeometry geo(vol, host::ParseView(view), host::BBox::Whole(vol));
    EXPECT_EQ(c["samples_total"], geo.SamplesInside()) << id;
    EXPECT_NE(c["samples_total"], uint64_t{vol.dim(0)} * vol.dim(1) * vol.dim(2)) << id;
    if (id.find("flip:a:2@30") != std::string::npos) {
      ++view_faults;
      EXPECT_NE(c["message"].get<std::string>().find("caught at pixel"), std::string::npos);
      EXPECT_TRUE(c["sample"].is_number()) << c.dump();
    } else {
      EXPECT_EQ(c["message"], "identical");
    }
  }
  EXPECT_EQ(views, 2 * (2 * 2 * 2 + 2 * 2));
  EXPECT_EQ(view_faults, 2 * 2 * 2);
}

TEST(Regress, ABadViewIsRefusedBeforeAnyCaseRuns) {
  TempDir t;
  const CliResult r = RunVrc("regress --volumes sphere:8 --views '30,20;east,5' --out " +
                                 t.File("out"),
                             t.path());
  EXPECT_NE(r.code, 0);
  EXPECT_TRUE(r.OneLineError()) << r.err;
  EXPECT_NE(r.err.find("views 'east,5'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(t.File("out")));
}

// The points of a Verilator coverage file, counted here: (hit, total).
std::pair<uint64_t, uint64_t> CountPoints(const std::string& dat) {
  std::ifstream in(dat);
  std::string line;
  uint64_t hit = 0, total = 0;
  while (std::getline(in, line)) {
    if (line.rfind("C '", 0) != 0) continue;
    ++total;
    hit += std::stoull(line.substr(line.rfind("' ") + 2)) > 0;
  }
  return {hit, total};
}

// The count of the line or branch point of `file` (under rtl/) whose lines
// (its "l" to the end of its span "S") hold `line`: -1 when none does.
int64_t LinePointCount(const std::string& dat, const std::string& file, int line) {
  std::ifstream in(dat);
  std::string l;
  while (std::getline(in, l)) {
    if (l.rfind("C '", 0) != 0 || l.find("/rtl/" + file + "\x01") == std::string::npos) continue;
    if (l.find("\x02v_line/") == std::string::npos &&
        l.find("\x02v_branch/") == std::string::npos) {
      continue;
    }
    if (l.find("\x01o\x02else\x01") != std::string::npos) continue;  // the branch not taken
    const auto field = [&l](const std::string& key) {
      const size_t at = l.find("\x01" + key + "\x02");
      if (at == std::string::npos) return std::string();
      const size_t from = at + key.size() + 2;
      return l.substr(from, l.find_first_of("\x01'", from) - from);
    };
    const std::string first = field("l"), span = field("S");
    if (first.empty()) continue;
    const int lo = std::stoi(first);
    const int hi = span.find('-') != std::string::npos ? std::stoi(span.substr(span.find('-') + 1))
                   : span.empty()                      ? lo
                                                       : std::stoi(span);
    if (lo <= line && line <= hi) return std::stoll(l.substr(l.rfind("' ") + 2));
  }
  return -1;
}

// The line of rtl/FILE that holds `text` (1-based), 0 when none.
int SourceLine(const std::string& file, const std::string& text) {
  std::ifstream in(std::string(VRC_SOURCE_DIR_DEFAULT) + "/rtl/" + file);
  std::string l;
  for (int n = 1; std::getline(in, l); ++n) {
    if (l.find(text) != std::string::npos) return n;
  }
  return 0;
}

bool Contains(const json& list, const std::string& s) {
  for (const json& x : list) {
    if (x == s) return true;
  }
  return false;
}

TEST(RegressCoverage, MergedCountsGrowWithASecondRoundingAndMatchVerilatorCoverage) {
  ASSERT_EQ(std::system("command -v verilator_coverage >/dev/null 2>&1"), 0)
      << "verilator_coverage not found: install verilator (scripts/install-deps.sh)";
  TempDir t;
  const std::string sweep = "regress --volumes sphere:12 --dirs +x --views '30,20' --no-progress "
                            "--coverage --out ";
  const CliResult one = RunVrc(sweep + t.File("one"), t.path());
  ASSERT_EQ(one.code, 0) << one.err;
  const CliResult two = RunVrc(sweep + t.File("two") + " --roundings trunc,nearest", t.path());
  ASSERT_EQ(two.code, 0) << two.err;
  const json c1 = Results(t.File("one"))["coverage"], c2 = Results(t.File("two"))["coverage"];
  EXPECT_EQ(c1["cases"], 2);
  EXPECT_EQ(c2["cases"], 4);
  const std::string m1 = t.File("one/coverage/merged.dat"), m2 = t.File("two/coverage/merged.dat");
  ASSERT_TRUE(fs::exists(m1));
  EXPECT_TRUE(fs::is_directory(t.File("one/coverage/annotated")));
  // The summary is the merged file's, point for point.
  const auto [hit1, total1] = CountPoints(m1);
  const auto [hit2, total2] = CountPoints(m2);
  EXPECT_EQ(c1["points"]["covered"], hit1);
  EXPECT_EQ(c1["points"]["total"], total1);
  EXPECT_EQ(c2["points"]["covered"], hit2);
  EXPECT_GT(total1, 500u);  // line, toggle and cover points of the whole of vrc_top
  // The opacity accumulator's register takes A + w at every sample.
  const int acc_line = SourceLine("vrc_opacity_acc.sv", "acc_q <= acc_sum;");
  ASSERT_GT(acc_line, 0);
  EXPECT_GT(LinePointCount(m1, "vrc_opacity_acc.sv", acc_line), 0) << "line " << acc_line;
  // Rounding to nearest reaches what truncation cannot: the same points,
  // more of them covered, the rounding cover points hit only then.
  EXPECT_EQ(total2, total1);
  EXPECT_GT(hit2, hit1);
  const std::string round_up = "vrc.vrc_top.u_datapath.u_opacity.cov_round_up";
  EXPECT_TRUE(Contains(c1["never_hit"], round_up)) << c1["never_hit"].dump();
  EXPECT_FALSE(Contains(c2["never_hit"], round_up)) << c2["never_hit"].dump();
  EXPECT_GT(c2["cover_points"].value(round_up, uint64_t{0}), 0u);
  const std::string alpha_zero = "vrc.vrc_top.u_datapath.u_opacity.cov_alpha_zero";
  EXPECT_GT(c1["cover_points"].value(alpha_zero, uint64_t{0}), 0u);
  // What verilator_coverage itself says of the merged file.
  const std::string log = t.File("annotate.log");
  // (The one vrc ran: the models' Verilator's, whose files these are.)
  const std::string tool_path = c2["verilator_coverage"]["tool"];
  ASSERT_EQ(std::system((tool_path + " --annotate " + t.File("ann") +
                         " --annotate-min 1 " + m2 + " > " + log + " 2>&1").c_str()),
            0);
  const std::string said = Slurp(log);
  const json& tool = c2["verilator_coverage"];
  ASSERT_TRUE(tool["annotated_lines"].is_object()) << said;
  const std::string figure = std::to_string(tool["annotated_lines"]["covered"].get<uint64_t>()) +
                             "/" + std::to_string(tool["annotated_lines"]["total"].get<uint64_t>());
  std::string squeezed;  // 5.050 pads its figures: "( 2/ 2)"
  for (char ch : said) {
    if (ch != ' ') squeezed += ch;
  }
  EXPECT_NE(squeezed.find("(" + figure + ")"), std::string::npos) << figure << "\n" << said;
  if (tool.contains("summary")) {  // Verilator 5.050 and later: by kind
    for (const auto& [kind, v] : c2["kinds"].items()) {
      EXPECT_EQ(tool["summary"].value(kind, json()), v) << kind << "\n" << said;
    }
  }
  EXPECT_NE(one.out.find("regress: coverage of 2 cases: " + std::to_string(hit1) + "/" +
                         std::to_string(total1)),
            std::string::npos)
      << one.out;
  EXPECT_NE(one.out.find("never hit"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find(round_up), std::string::npos) << one.out;
}

TEST(RegressCoverage, WhatHasNoCoverageModelIsRefusedBeforeAnyCaseRuns) {
  TempDir t;
  std::vector<std::pair<std::string, std::string>> bad = {
      {"--engines systemc", "engines \"systemc\": only the rtl engine"},
      {"--cores interleaved", "cores \"interleaved\": only the single and the ray-casting core"},
      {"--faults flip:a:2@3", "faults \"flip:a:2@3\""},
  };
  // A width with a model but no coverage model, when the build has one.
  const std::vector<int> cov = host::RtlCoverageWidths();
  for (int b : host::RtlWidths()) {
    if (std::find(cov.begin(), cov.end(), b) != cov.end()) continue;
    bad.push_back({"--bits " + std::to_string(b),
                   "bits " + std::to_string(b) + ": no coverage model of that width"});
    break;
  }
  for (const auto& [opts, want] : bad) {
    const CliResult r = RunVrc("regress --volumes sphere:8 --coverage " + opts +
                                   " --out " + t.File("out"),
                               t.path());
    EXPECT_NE(r.code, 0) << opts;
    EXPECT_TRUE(r.OneLineError()) << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(t.File("out"))) << opts;
  }
}

}  // namespace
}  // namespace vrc::test
