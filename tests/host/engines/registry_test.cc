// SPDX-License-Identifier: MIT
// The one engine registry (host/engines/registry.h): each bad request refused
// with its literal message, good ones resolved to the engine that renders,
// and the statistics JSON's fields.
#include "host/engines/registry.h"
#include "host/core/shade_options.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <string>
#include <vector>

#include "host/io/generate.h"
#include "host/core/map_table.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/engines/rtl/rtl_imp_engine.h"
#include "host/engines/rtl/rtl_rc_engine.h"
#include "host/engines/systemc/systemc_rc_engine.h"

namespace vrc::host {
namespace {

// What ResolveEngine throws for `r` (empty: nothing).
std::string Refusal(const EngineRequest& r, std::string* viewer = nullptr) {
  try {
    ResolveEngine(r);
  } catch (const RequestError& e) {
    if (viewer) *viewer = e.Message("");
    return e.what();
  }
  return "";
}

EngineRequest Req(const std::string& engine, const std::string& quality,
                  int bits) {
  EngineRequest r;
  r.engine = engine;
  r.quality = quality;
  r.bits = bits;
  return r;
}

TEST(EngineRegistry, RefusesEachBadRequestWithItsMessage) {
  struct Case {
    EngineRequest request;
    std::string cli, viewer;
  };
  std::vector<Case> cases;
  auto add = [&](EngineRequest r, const std::string& cli,
                 const std::string& viewer) {
    cases.push_back({std::move(r), cli, viewer});
  };
  add(Req("software", "", 17), "--bits 17: must be 8 .. 16",
      "bits 17: must be 8 .. 16");
  add(Req("software", "", 7), "--bits 7: must be 8 .. 16",
      "bits 7: must be 8 .. 16");
  add(Req("software", "standard", 9),
      "--bits 9: quality standard is 12 bits; use --quality custom",
      "bits 9: quality standard is 12 bits; use quality custom");
  add(Req("software", "custom", 0), "--quality custom: needs --bits 8 .. 16",
      "quality custom: needs bits 8 .. 16");
  add(Req("software", "maximum", 12),
      "--bits 12: quality maximum is double precision, it has no bits",
      "bits 12: quality maximum is double precision, it has no bits");
  add(Req("software", "best", 0),
      "--quality best: expected standard, maximum or custom",
      "quality best: expected standard, maximum or custom");
  add(Req("gpu", "", 0), "--engine gpu: expected software, rtl or systemc",
      "engine gpu: expected software, rtl or systemc");
  add(Req("rtl", "maximum", 0),
      "--engine rtl: quality maximum is double precision and has no rtl engine",
      "engine rtl: quality maximum is double precision and has no rtl engine");
  add(Req("systemc", "maximum", 0),
      "--engine systemc: quality maximum is double precision and has no "
      "systemc engine",
      "engine systemc: quality maximum is double precision and has no systemc "
      "engine");
  EngineRequest r = Req("software", "", 0);
  r.rounding = "up";
  add(r, "--rounding up: expected trunc or nearest",
      "rounding up: expected trunc or nearest");
  r = Req("rtl", "", 0);
  r.core = "dual";
  add(r, "--core dual: expected single, interleaved, improved or raycast",
      "core dual: expected single, interleaved, improved or raycast");
  r = Req("software", "", 0);
  r.core = "interleaved";
  add(r,
      "--core interleaved: only --engine rtl and --engine systemc have cores "
      "(got --engine software)",
      "core interleaved: only engine rtl and engine systemc have cores (got "
      "engine software)");
  r = Req("systemc", "", 0);
  r.core = "interleaved";
  add(r, "--core interleaved: expected single, improved or raycast",
      "core interleaved: expected single, improved or raycast");
  r = Req("rtl", "", 0);
  r.core = "paper";
  add(r, "--core paper: expected single, interleaved, improved or raycast",
      "core paper: expected single, interleaved, improved or raycast");
  r = Req("systemc", "", 0);
  r.board = "improved";
  r.core = "single";
  add(r, "--board improved: is --core improved, not --core single",
      "board improved: is core improved, not core single");
  r = Req("systemc", "", 0);
  r.board = "fast";
  add(r, "--board fast: expected paper or improved",
      "board fast: expected paper or improved");
  r = Req("rtl", "", 0);
  r.board = "improved";
  add(r, "--board improved: only the systemc engine models boards",
      "board improved: only the systemc engine models boards");
  r = Req("software", "", 0);
  r.rtl.trace_path = "x.fst";
  add(r, "--trace x.fst: only the rtl engine has waveforms",
      "trace x.fst: only the rtl engine has waveforms");
  r = Req("systemc", "", 0);
  r.rtl.inject = true;
  add(r, "--inject-fault: only the rtl engine has registers to fault",
      "inject-fault: only the rtl engine has registers to fault");
  for (const Case& c : cases) {
    std::string viewer;
    EXPECT_EQ(Refusal(c.request, &viewer), c.cli);
    EXPECT_EQ(viewer, c.viewer);
  }
}

TEST(EngineRegistry, ResolvesQualityBitsAndEngine) {
  EngineChoice c = ResolveEngine(EngineRequest{});
  EXPECT_EQ(c.engine, "software");
  EXPECT_EQ(c.quality, "standard");
  EXPECT_EQ(c.datapath.bits, 12);
  EXPECT_EQ(c.datapath.rounding, Rounding::kTrunc);
  EXPECT_TRUE(c.notice.empty());

  EngineRequest r = Req("software", "", 10);
  r.rounding = "nearest";
  c = ResolveEngine(r);
  EXPECT_EQ(c.quality, "custom");
  EXPECT_EQ(c.datapath.bits, 10);
  EXPECT_EQ(c.datapath.rounding, Rounding::kNearest);

  c = ResolveEngine(Req("software", "maximum", 0));
  EXPECT_EQ(c.engine, "maximum");
  EXPECT_TRUE(c.maximum);
  EXPECT_EQ(MakeRenderer(c)->name(), "maximum");

  ASSERT_TRUE(RtlWidthAvailable(12)) << "no 12-bit RTL model in this build";
  r = Req("rtl", "", 0);
  r.core = "interleaved";
  c = ResolveEngine(r);
  EXPECT_EQ(c.engine, "rtl");
  EXPECT_EQ(c.rtl.core, "interleaved");
  EXPECT_EQ(MakeRenderer(c)->name(), "rtl");
  EXPECT_EQ(MakeRenderer(Req("systemc", "", 0))->name(), "systemc");
  r = Req("systemc", "", 0);
  r.core = "raycast";
  c = ResolveEngine(r);
  EXPECT_EQ(c.core, "raycast");
  EXPECT_EQ(MakeRenderer(c)->name(), "systemc");
  EXPECT_EQ(MakeRenderer(Req("software", "", 0))->name(), "software");
  // Each hardware engine's default core is its first; the software engine
  // has none ("single", the old default everywhere, is taken as none).
  EXPECT_EQ(ResolveEngine(Req("rtl", "", 0)).core, "single");
  EXPECT_EQ(ResolveEngine(Req("systemc", "", 0)).core, "single");
  EXPECT_EQ(ResolveEngine(Req("software", "", 0)).core, "");
  r = Req("software", "", 0);
  r.core = "single";
  EXPECT_EQ(ResolveEngine(r).core, "");
  // The deprecated --board is the systemc engine's core.
  r = Req("systemc", "", 0);
  r.board = "improved";
  EXPECT_EQ(ResolveEngine(r).core, "improved");
  r.board = "paper";
  EXPECT_EQ(ResolveEngine(r).core, "single");
  r.board.clear();
  r.core = "improved";
  EXPECT_EQ(ResolveEngine(r).core, "improved");
}

TEST(EngineRegistry, OneTableOfEnginesAndCores) {
  std::string names;
  for (const EngineInfo& e : Engines()) {
    names += e.name + ":";
    for (const CoreInfo& c : e.cores) names += " " + c.name;
    names += ";";
  }
  EXPECT_EQ(names, "software:;rtl: single interleaved improved raycast;systemc: single improved raycast;");
  EXPECT_EQ(EngineNames(), "software, rtl or systemc");
  ASSERT_NE(FindEngine("rtl"), nullptr);
  EXPECT_EQ(FindEngine("gpu"), nullptr);
  EXPECT_TRUE(FindEngine("rtl")->probes);
  EXPECT_FALSE(FindEngine("systemc")->concurrent);
  // The JSON /api/info serves: the same names, and the widths this binary
  // has built for each core (the registry's, not a copy).
  const nlohmann::json j = EnginesJson();
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0]["name"], "software");
  EXPECT_EQ(j[0]["widths"].size(), 9u);  // 8 .. 16
  EXPECT_EQ(j[1]["cores"][0]["name"], "single");
  EXPECT_EQ(j[1]["cores"][0]["widths"].get<std::vector<int>>(), RtlWidths());
  EXPECT_EQ(j[1]["cores"][1]["name"], "interleaved");
  EXPECT_EQ(j[1]["cores"][2]["name"], "improved");
  EXPECT_EQ(j[1]["cores"][2]["widths"].get<std::vector<int>>(), RtlImprovedWidths());
  EXPECT_EQ(j[1]["cores"][3]["name"], "raycast");
  EXPECT_EQ(j[1]["cores"][3]["widths"].get<std::vector<int>>(), RtlRaycastWidths());
  EXPECT_EQ(j[2]["cores"][1]["name"], "improved");
  EXPECT_EQ(j[2]["cores"][2]["name"], "raycast");
  EXPECT_EQ(j[2]["cores"][2]["widths"].get<std::vector<int>>(), SystemcRaycastWidths());
  EXPECT_TRUE(j[2]["cores"][2]["shading"].get<bool>());  // the shared render flow shades
  EXPECT_FALSE(j[2]["concurrent"].get<bool>());
  // Which shade (issue 28): software, and the improved core alone of the
  // cores, on either engine; an engine shades when any of its cores does.
  EXPECT_TRUE(j[0]["shading"].get<bool>());
  EXPECT_TRUE(j[1]["shading"].get<bool>());
  EXPECT_FALSE(j[1]["cores"][0]["shading"].get<bool>());
  EXPECT_FALSE(j[1]["cores"][1]["shading"].get<bool>());
  EXPECT_TRUE(j[1]["cores"][2]["shading"].get<bool>());
  EXPECT_TRUE(j[1]["cores"][3]["shading"].get<bool>());
  EXPECT_FALSE(j[2]["cores"][0]["shading"].get<bool>());
  EXPECT_TRUE(j[2]["cores"][1]["shading"].get<bool>());
  EXPECT_TRUE(j[2]["shading"].get<bool>());
  // The CLI's and the viewer's check (host/core/shade_options) says the same
  // of every engine and core as this table.
  for (const nlohmann::json& e : j) {
    const std::string engine = e["name"].get<std::string>();
    if (!e.contains("cores") || e["cores"].empty()) {
      EXPECT_EQ(EngineShades(engine, ""), e["shading"].get<bool>()) << engine;
      continue;
    }
    for (const nlohmann::json& c : e["cores"]) {
      EXPECT_EQ(EngineShades(engine, c["name"].get<std::string>()), c["shading"].get<bool>())
          << engine << " " << c["name"];
    }
  }
  // The help texts list every engine and core.
  for (const char* w : {"software:", "rtl:", "systemc:"}) {
    EXPECT_NE(EngineHelp().find(w), std::string::npos) << w;
  }
  for (const char* w : {"single:", "interleaved:", "improved:", "raycast:"}) {
    EXPECT_NE(CoreHelp().find(w), std::string::npos) << w;
  }
}

// Which engines and cores have the shading stage (docs/DATAPATH.md
// "Shading"): /api/info serves the table's word for each, EngineShades's.
TEST(EngineRegistry, SaysWhichCoresShade) {
  const nlohmann::json j = EnginesJson();
  ASSERT_EQ(j[0]["name"], "software");
  EXPECT_EQ(j[0]["shading"], true);
  ASSERT_EQ(j[1]["name"], "rtl");
  bool any = false;
  for (const auto& c : j[1]["cores"]) {
    const std::string core = c["name"];
    EXPECT_EQ(c["shading"].get<bool>(), EngineShades("rtl", core)) << core;
    any = any || c["shading"].get<bool>();
    // The 1998 core and the interleaved one have none.
    if (core == "single" || core == "interleaved") {
      EXPECT_FALSE(c["shading"]) << core;
    }
  }
  EXPECT_EQ(j[1]["shading"].get<bool>(), any);
  EXPECT_TRUE(any) << "the improved core shades";
}

TEST(EngineRegistry, RtlWithoutAModelFallsBackUnlessStrict) {
  ::setenv("VRC_RTL_WIDTHS", "8,16", 1);
  EngineRequest r = Req("rtl", "", 0);
  r.rtl.trace_path = "x.fst";
  const EngineChoice c = ResolveEngine(r);
  r.strict = true;
  const std::string strict = Refusal(r);
  ::unsetenv("VRC_RTL_WIDTHS");
  EXPECT_EQ(c.engine, "software");
  EXPECT_EQ(c.notice, "no RTL model for 12 bits; rendering in software");
  EXPECT_TRUE(c.rtl.trace_path.empty());  // nothing of the rtl engine goes on
  EXPECT_EQ(strict, "--strict: no RTL model is built for --bits 12");
}

TEST(EngineRegistry, StatsJsonHasTheFieldsOfEachEngine) {
  SphereOptions so;
  so.dims = {16, 16, 16};
  const Volume vol = GenerateSphere(so);
  const MapTable map = PresetMap("gray", 16);
  RenderParams p;
  p.dir = ParseDirection("-y", "dir");
  const auto keys = [](const nlohmann::json& j) {
    std::string s;
    for (auto it = j.begin(); it != j.end(); ++it) s += it.key() + " ";
    return s;
  };
  const std::string common =
      "bbox bits dir engine height lossy quality rounding samples_per_second "
      "samples_total samples_visited seconds skip width ";
  for (const std::string engine : {"software", "rtl", "systemc"}) {
    const EngineChoice c = ResolveEngine(Req(engine, "", 0));
    const RenderParams vp = Validate(vol, map, p);
    const RenderResult res = MakeRenderer(c)->Render(vol, map, vp);
    const nlohmann::json j = StatsJson(c, vp, res);
    EXPECT_EQ(j["engine"], engine);
    EXPECT_EQ(j["bbox"], "0:16,0:16,0:16");
    EXPECT_EQ(j["dir"], "-y");
    EXPECT_EQ(j["bits"], 12);
    EXPECT_EQ(j["samples_total"], 4096u);
    if (engine == "software") {
      EXPECT_EQ(keys(j), common);
    }
    if (engine == "rtl") {
      EXPECT_EQ(keys(j),
                "bbox bits bus_reads bus_writes core cycles dir engine height "
                "lossy model_flavour modeled_seconds quality rounding "
                "samples_per_second samples_total samples_visited seconds skip "
                "width ");
      EXPECT_EQ(j["core"], "single");
      EXPECT_EQ(j["model_flavour"], "render");
    }
    if (engine == "systemc") {
      EXPECT_EQ(keys(j),
                "bbox bits board bus_reads bus_writes core cycles dir engine "
                "height lossy modeled_seconds quality rounding "
                "samples_per_second samples_total samples_visited seconds skip "
                "width ");
      EXPECT_EQ(j["core"], "single");
      EXPECT_EQ(j["board"], "paper");
    }
  }
  const EngineChoice m = ResolveEngine(Req("software", "maximum", 0));
  const RenderParams vp = Validate(vol, map, p);
  const nlohmann::json j =
      StatsJson(m, vp, MakeRenderer(m)->Render(vol, map, vp));
  EXPECT_EQ(keys(j), common);
  EXPECT_TRUE(j["bits"].is_null());
  EXPECT_TRUE(j["rounding"].is_null());
  EXPECT_EQ(j["quality"], "maximum");
}

// The one early-stop rule (docs/DATAPATH.md): A = ONE with skipping, the lossy
// threshold rounded up, never without either.
TEST(EngineRegistry, EarlyStopIsOneRule) {
  RenderParams p;
  p.datapath.bits = 12;  // ONE = 2048
  p.skip = true;
  EXPECT_EQ(StopRule(p).at, 2048u);
  EXPECT_EQ(StopRule(p).opacity, 1.0);
  EXPECT_TRUE(StopRule(p).checks());
  EXPECT_FALSE(StopRule(p).lossy);
  p.skip = false;
  EXPECT_EQ(StopRule(p).at, 2049u);
  EXPECT_FALSE(StopRule(p).checks());
  p.ert_threshold = 0.5;
  EXPECT_EQ(StopRule(p).at, 1024u);
  EXPECT_EQ(StopRule(p).opacity, 0.5);
  EXPECT_TRUE(StopRule(p).checks());
  EXPECT_TRUE(StopRule(p).lossy);
  p.ert_threshold = 0.3;  // 614.4 -> 615
  EXPECT_EQ(StopRule(p).at, 615u);
  p.ert_threshold = 1.0;
  EXPECT_EQ(StopRule(p).at, 2048u);
  EXPECT_FALSE(StopRule(p).lossy);
}

}  // namespace
}  // namespace vrc::host
