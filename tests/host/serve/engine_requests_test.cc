// SPDX-License-Identifier: MIT
// One request, every front end: `vrc render`, `vrc compare` and the viewer
// refuse the same bad engine request with the engine registry's one message
// (each spelling the field its own way), and `vrc render --json` and the
// viewer's render result carry the same statistics.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "host/engines/registry.h"
#include "host/core/map_table.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/core/view_world.h"
#include "host/io/image.h"
#include "host/io/load_volume.h"
#include "host/serve/server.h"
#include "host/core/volume.h"
#include "tests/host/cli_util.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

using json = nlohmann::json;

class EngineRequests : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(vrc::test::Seed());
    SaveVdt(vrc::test::RandomVolume(rng, 20, 12, 10, 8), root_.File("vol.vdt"));
    SaveVmt(PresetMap("gray", 8), root_.File("gray.vmt"));
    ServerOptions o;
    o.root = root_.path();
    o.port = 0;
    o.quiet = true;
    server_ = std::make_unique<Server>(o);
    port_ = server_->Bind();
    ASSERT_GT(port_, 0);
    thread_ = std::thread([this] { server_->Listen(); });
  }
  void TearDown() override {
    server_->Stop();
    thread_.join();
  }

  // POSTs as this test's client (its token fetched at the first request).
  std::pair<int, json> Post(const std::string& path, const json& body) const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    if (client_.empty() && path != "/api/session") {
      client_ = Post("/api/session", json::object()).second.value("client", "");
    }
    if (!client_.empty()) c.set_default_headers({{"X-Vrc-Client", client_}});
    for (int i = 0; i < 200; ++i) {
      auto r = c.Post(path.c_str(), body.dump(), "application/json");
      if (r) return {r->status, json::parse(r->body, nullptr, false)};
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return {0, json()};
  }

  json RenderResultOf(const json& body, std::string* job = nullptr) const {
    auto [status, j] = Post("/api/render", body);
    if (job) *job = j.value("job", "");
    EXPECT_EQ(status, 202) << j.dump();
    httplib::Client c("127.0.0.1", port_);
    c.set_default_headers({{"X-Vrc-Client", client_}});
    const std::string q = "/api/job?id=" + j.value("job", "");
    for (int i = 0; i < 3000; ++i) {
      auto r = c.Get(q.c_str());
      if (r && r->status == 200) {
        const json s = json::parse(r->body);
        if (s["state"] != "running") return s["result"];
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "the render did not finish";
    return json();
  }

  // The job's picture, decoded (through a file: ReadImage reads files).
  RgbImage JobImage(const std::string& job) const {
    httplib::Client c("127.0.0.1", port_);
    c.set_default_headers({{"X-Vrc-Client", client_}});
    auto r = c.Get(("/api/job/image?id=" + job).c_str());
    EXPECT_TRUE(r && r->status == 200) << job;
    const std::string path = root_.File("job.png");
    {
      std::ofstream f(path, std::ios::binary);
      if (r) f << r->body;
    }
    return ReadImage(path);
  }

  test::CliResult Vrc(const std::string& args) const {
    return test::RunVrc(args, root_.path());
  }
  std::string Files() const {
    return root_.File("vol.vdt") + " --map " + root_.File("gray.vmt");
  }

  test::TempDir root_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
  int port_ = 0;
  mutable std::string client_;  // the token of POST /api/session
};

TEST_F(EngineRequests, SameBadRequestSameErrorEverywhere) {
  struct Case {
    std::string cli;  // the options of vrc render / compare
    json body;        // the viewer's fields
    EngineRequest request;
    bool compare;  // vrc compare has the options too
  };
  auto req = [](const std::string& engine, const std::string& quality, int bits,
                const std::string& rounding = "trunc") {
    EngineRequest r;
    r.engine = engine;
    r.quality = quality;
    r.bits = bits;
    r.rounding = rounding;
    return r;
  };
  const std::vector<Case> cases = {
      {"--bits 17", {{"bits", 17}}, req("software", "", 17), true},
      {"--quality standard --bits 9",
       {{"quality", "standard"}, {"bits", 9}},
       req("software", "standard", 9),
       false},
      {"--quality custom",
       {{"quality", "custom"}},
       req("software", "custom", 0),
       false},
      {"--quality best",
       {{"quality", "best"}},
       req("software", "best", 0),
       false},
      {"--engine gpu", {{"engine", "gpu"}}, req("gpu", "", 0), false},
      {"--rounding up",
       {{"rounding", "up"}},
       req("software", "", 0, "up"),
       true},
      {"--quality maximum --engine rtl",
       {{"quality", "maximum"}, {"engine", "rtl"}},
       req("rtl", "maximum", 0),
       false},
      {"--quality maximum --bits 12",
       {{"quality", "maximum"}, {"bits", 12}},
       req("software", "maximum", 12),
       false},
  };
  for (const Case& c : cases) {
    std::string cli_message, field, value, reason;
    try {
      ResolveEngine(c.request);
      ADD_FAILURE() << c.cli << ": the registry accepted it";
      continue;
    } catch (const RequestError& e) {
      cli_message = e.what();
      field = e.field();
      value = e.value();
      reason = e.Reason("");
    }
    const test::CliResult r = Vrc("render " + Files() + " " + c.cli);
    EXPECT_NE(r.code, 0) << c.cli;
    EXPECT_EQ(r.err, "vrc: " + cli_message + "\n") << c.cli;
    if (c.compare) {
      const test::CliResult cr = Vrc("compare " + Files() + " " + c.cli);
      EXPECT_NE(cr.code, 0) << c.cli;
      EXPECT_EQ(cr.err, "vrc: " + cli_message + "\n") << c.cli;
    }
    json body = c.body;
    body["volume"] = "vol.vdt";
    body["map"] = {{"preset", "gray"}};
    auto [status, j] = Post("/api/render", body);
    EXPECT_EQ(status, 400) << body.dump();
    EXPECT_EQ(j.value("error", ""),
              "parameter '" + field + "' '" + value + "': " + reason)
        << c.cli;
    EXPECT_EQ(j.value("param", ""), field);
  }
}

// What the registry's StatsJson gives, from the command and from the viewer.
TEST_F(EngineRequests, RenderAndViewerReportTheSameStatistics) {
  ASSERT_TRUE(RtlWidthAvailable(10)) << "no 10-bit RTL model in this build";
  for (const std::string engine : {"software", "rtl"}) {
    const test::CliResult r =
        Vrc("render " + Files() + " --engine " + engine +
            " --bits 10 --rounding nearest --dir -y --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const json cli = json::parse(r.out);
    const json view = RenderResultOf({{"volume", "vol.vdt"},
                                      {"map", {{"path", "gray.vmt"}}},
                                      {"engine", engine},
                                      {"bits", 10},
                                      {"rounding", "nearest"},
                                      {"dir", "-y"}});
    // Timings and (with several boards) the board clocks vary run to run.
    for (const char* k :
         {"engine", "quality", "bits", "rounding", "dir", "bbox", "width",
          "height", "skip", "lossy", "samples_total", "samples_visited"}) {
      EXPECT_EQ(cli[k], view[k]) << engine << " " << k;
    }
    EXPECT_EQ(cli["engine"], engine);
    EXPECT_EQ(cli["bits"], 10);
    EXPECT_EQ(cli["bbox"], "0:20,0:12,0:10");
    std::vector<std::string> cli_only, view_only;
    for (auto it = cli.begin(); it != cli.end(); ++it) {
      if (!view.contains(it.key())) cli_only.push_back(it.key());
    }
    for (auto it = view.begin(); it != view.end(); ++it) {
      if (!cli.contains(it.key())) view_only.push_back(it.key());
    }
    // What only one of them has is its own: the command's map and file
    // names and the stamp of every --json (host/core/json_stamp.h), the
    // viewer's picture size, `vrc render` arguments and its view (an axis
    // direction's basis too, the angles null).
    EXPECT_EQ(cli_only, (std::vector<std::string>{"map", "schema", "version", "window"}))
        << engine;
    EXPECT_EQ(view_only,
              (std::vector<std::string>{"basis", "cli", "fixed_point", "frame", "image_height",
                                        "image_width", "map_cli", "view", "volume"}))
        << engine;
    EXPECT_EQ(view["basis"], json({{"u", {65536, 0, 0}}, {"v", {0, 0, 65536}},
                                   {"d", {0, -65536, 0}}}));
    EXPECT_TRUE(view["view"].is_null());

    // At an angle: the same basis, image place and samples as --view.
    const test::CliResult ra =
        Vrc("render " + Files() + " --engine " + engine +
            " --bits 10 --rounding nearest --view 30,-15 --json");
    ASSERT_EQ(ra.code, 0) << ra.err;
    const json cli_a = json::parse(ra.out);
    const json view_a = RenderResultOf({{"volume", "vol.vdt"},
                                        {"map", {{"path", "gray.vmt"}}},
                                        {"engine", engine},
                                        {"bits", 10},
                                        {"rounding", "nearest"},
                                        {"view", {{"az", 30}, {"el", -15}}}});
    for (const char* k :
         {"engine", "dir", "basis", "u_lo", "v_lo", "samples_inside", "width",
          "height", "samples_total", "samples_visited"}) {
      EXPECT_EQ(cli_a[k], view_a[k]) << engine << " " << k;
    }
    EXPECT_FALSE(cli_a["basis"].is_null());
    EXPECT_EQ(view_a["view"], json({{"az", 30}, {"el", -15}}));
    if (engine == "rtl") {
      EXPECT_EQ(cli["bus_writes"], view["bus_writes"]);
      EXPECT_EQ(cli["core"], "single");
      EXPECT_GT(view["modeled_seconds"].get<double>(), 0);
    }
  }
}

// The page's "reproduce" line: the render's map_cli (and the `vrc map
// preset` command it names for a preset) with its cli, run in the root, give
// the viewer's picture; an edited map names no file until it is saved.
TEST_F(EngineRequests, ReproduceCommandNamesTheMapUsedAndGivesThePicture) {
  const json base = {{"volume", "vol.vdt"}, {"engine", "software"},
                     {"bits", 10}, {"view", {{"az", 30}, {"el", -15}}},
                     {"background", {10, 20, 30}}};
  struct Case {
    json map;
    std::vector<std::string> args;
    std::string prepare;
  };
  const std::vector<Case> cases = {
      {{{"path", "gray.vmt"}}, {"--map", "gray.vmt"}, ""},
      {{{"preset", "spectral"}},
       {"--map", "spectral.vmt"},
       "vrc map preset spectral --bits 8 -o spectral.vmt"},
      {{{"preset", "bone"}, {"window", {40, 200}}},
       {"--map", "bone-40-200.vmt"},
       "vrc map preset bone --from vol.vdt --window 40:200 -o bone-40-200.vmt"},
  };
  const std::string in_root = "cd '" + root_.path() + "' && ";
  for (const Case& c : cases) {
    json body = base;
    body["map"] = c.map;
    std::string job;
    const json r = RenderResultOf(body, &job);
    const json& m = r["map_cli"];
    EXPECT_EQ(m["args"], json(c.args)) << m.dump();
    EXPECT_EQ(m.value("prepare", ""), c.prepare) << m.dump();
    EXPECT_FALSE(m.contains("edited")) << m.dump();
    std::string cmd;
    for (const json& a : r["cli"]) cmd += " " + a.get<std::string>();
    for (const std::string& a : c.args) cmd += " " + a;
    const std::string prep =
        c.prepare.empty() ? "" : test::VrcBin() + c.prepare.substr(3) + " && ";
    const test::CliResult out =
        test::RunVrcWith(in_root + prep, "render vol.vdt" + cmd + " -o cli.png", root_.path());
    ASSERT_EQ(out.code, 0) << c.map.dump() << ": " << out.err;
    const RgbImage want = ReadImage(root_.File("cli.png")), got = JobImage(job);
    EXPECT_EQ(got.width, want.width) << c.map.dump();
    EXPECT_EQ(got.data, want.data) << c.map.dump();
  }
  // Edited curves: no file holds them (MAP.vmt stands for one), until the
  // page saves them under a name.
  json edited = base;
  edited["map"] = {{"preset", "gray"},
                   {"edits", {{"a", {{0, 0}, {255, 90}}}, {"r", {{0, 255}}}}}};
  std::string job;
  const json r = RenderResultOf(edited, &job);
  EXPECT_EQ(r["map_cli"]["edited"], "ra") << r["map_cli"].dump();
  EXPECT_EQ(r["map_cli"]["args"], json({"--map", "MAP.vmt"}));
  EXPECT_FALSE(r["map_cli"].contains("prepare"));
  auto [status, saved] = Post("/api/map/save", {{"path", "edited.vmt"}, {"bits", 8},
                                                {"map", edited["map"]}});
  ASSERT_EQ(status, 200) << saved.dump();
  std::string cmd;
  for (const json& a : r["cli"]) cmd += " " + a.get<std::string>();
  const test::CliResult out = test::RunVrcWith(
      in_root, "render vol.vdt" + cmd + " --map edited.vmt -o cli.png", root_.path());
  ASSERT_EQ(out.code, 0) << out.err;
  const RgbImage want = ReadImage(root_.File("cli.png")), got = JobImage(job);
  EXPECT_EQ(got.data, want.data);
  // And the gray preset's own picture differs (the edits matter).
  json plain = base;
  plain["map"] = {{"preset", "gray"}};
  std::string plain_job;
  RenderResultOf(plain, &plain_job);
  EXPECT_NE(JobImage(plain_job).data, got.data);
}

// The shading fields: the command's option and the viewer's field refused
// for the same reason (the viewer spelling the fields its own way), and the
// `cli` of an accepted request rendering the viewer's picture exactly.
TEST_F(EngineRequests, ShadingRefusedForTheCommandsReasons) {
  struct Case {
    std::string cli;
    json body;
  };
  const std::vector<Case> cases = {
      {"--shade --material 2,0.7,0.3,20", {{"shade", true}, {"material", {{"ka", 2}}}}},
      {"--shade --material 0.2,0.7,0.3,200", {{"shade", true}, {"material", {{"p", 200}}}}},
      {"--light 10,20", {{"light", {{"az", 10}, {"el", 20}}}}},
      {"--two-sided", {{"two_sided", true}}},
      {"--mode brightest", {{"mode", "brightest"}}},
      {"--mode mip --shade", {{"mode", "mip"}, {"shade", true}}},
      {"--mode minip --gradient-opacity soft", {{"mode", "minip"}, {"gradient_opacity", "soft"}}},
      {"--gradient-opacity fuzzy", {{"gradient_opacity", "fuzzy"}}},
  };
  auto spelled = [](std::string s) {
    for (const auto& [option, field] : std::vector<std::pair<std::string, std::string>>{
             {"--gradient-opacity", "gradient_opacity"}, {"--two-sided", "two_sided"},
             {"--", ""}}) {
      for (size_t at = s.find(option); at != std::string::npos; at = s.find(option, at)) {
        s.replace(at, option.size(), field);
      }
    }
    return s;
  };
  for (const Case& c : cases) {
    const test::CliResult r = Vrc("render " + Files() + " " + c.cli + " -o x.png");
    EXPECT_EQ(r.code, 2) << c.cli << ": " << r.err;
    ASSERT_TRUE(r.OneLineError()) << c.cli << ": " << r.err;
    // "vrc: OPTION 'TEXT': why" or "vrc: OPTION: why".
    const std::string err = r.err.substr(0, r.err.size() - 1);
    const size_t quoted = err.find("': ");
    const std::string cli_why =
        err.substr(quoted != std::string::npos ? quoted + 3 : err.find(": ", 5) + 2);
    json body = c.body;
    body["volume"] = "vol.vdt";
    body["map"] = {{"preset", "gray"}};
    auto [status, j] = Post("/api/render", body);
    EXPECT_EQ(status, 400) << body.dump();
    const std::string error = j.value("error", "");
    const std::string head = "parameter '" + j.value("param", "") + "' '" + j.value("value", "") + "': ";
    ASSERT_EQ(error.rfind(head, 0), 0u) << error;
    EXPECT_EQ(error.substr(head.size()), spelled(cli_why)) << c.cli << " | " << r.err;
  }
}

TEST_F(EngineRequests, ShadedReproduceCommandGivesThePicture) {
  const json angle = {{"az", 30}, {"el", -15}};
  const std::vector<json> cases = {
      {{"shade", true}, {"view", angle}},
      {{"shade", true}, {"view", angle}, {"light", {{"az", 120}, {"el", 20}}},
       {"material", {{"ka", 0.05}, {"kd", 0.9}, {"ks", 0.6}, {"p", 7.5}}}, {"two_sided", true}},
      {{"shade", true}, {"dir", "+x"}, {"up", {0, 0, 1}}, {"light", {{"az", -45}, {"el", 10}}}},
      {{"shade", true}, {"view", angle}, {"aspect", false}, {"light", {{"az", 60}, {"el", -30}}}},
      {{"shade", true}, {"view", angle}, {"quality", "maximum"}},
      {{"gradient_opacity", "edges"}, {"view", angle}, {"rounding", "nearest"}},
      {{"mode", "mip"}, {"dir", "-y"}},
      {{"mode", "minip"}, {"view", angle}, {"bits", 10}},
      // A named view of an oriented volume: the light's angles are
      // anatomical, as the view's; a dragged world frame: --view AZ,0 --up.
      {{"shade", true}, {"volume", "turned.nrrd"}, {"view", {{"name", "anterior"}}},
       {"light", {{"az", 40}, {"el", -30}}}},
      {{"shade", true}, {"volume", "turned.nrrd"}, {"view", {{"name", "left"}}}},
      {{"shade", true}, {"view", {{"frame", {{"u", {0, 0, -1}}, {"v", {0, 1, 0}}, {"d", {1, 0, 0}}}}}},
       {"light", {{"az", 100}, {"el", 25}}}},
  };
  // An oriented volume, its axes turned a quarter about superior.
  {
    std::mt19937 rng(vrc::test::Seed());
    std::ofstream f(root_.File("turned.nrrd"), std::ios::binary);
    f << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 12 10\nencoding: raw\n"
         "space: right-anterior-superior\n"
         "space directions: (0,1,0) (-1,0,0) (0,0,1)\n\n";
    for (int i = 0; i < 16 * 12 * 10; ++i) f << static_cast<char>(rng() % 256);
  }
  const std::string in_root = "cd '" + root_.path() + "' && ";
  for (const json& c : cases) {
    json body = c;
    if (!body.contains("volume")) body["volume"] = "vol.vdt";
    body["map"] = {{"path", "gray.vmt"}};
    std::string job;
    const json r = RenderResultOf(body, &job);
    ASSERT_TRUE(r.contains("cli")) << c.dump() << ": " << r.dump();
    if (c.contains("light") && c["view"].contains("name")) {
      // The light where the anatomical angles put it, in the volume's axes.
      const Volume vol = LoadVolume(root_.File("turned.nrrd"));
      const WorldFrame ras = FrameFromAngles(c["light"]["az"].get<double>(),
                                             c["light"]["el"].get<double>(), {0, 0, 1});
      const WorldFrame lit = InVoxelAxes(ras, vol.orientation);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(r["light"]["direction"][i].get<double>(), -lit.d[i], 1e-12) << r["light"].dump();
      }
      EXPECT_EQ(r["view"]["name"], c["view"]["name"]) << r["view"].dump();
    }
    std::string cmd;
    for (const json& a : r["cli"]) cmd += " " + a.get<std::string>();
    const test::CliResult out = test::RunVrcWith(
        in_root, "render " + body["volume"].get<std::string>() + " --map gray.vmt" + cmd + " -o cli.png",
        root_.path());
    ASSERT_EQ(out.code, 0) << c.dump() << ": " << cmd << ": " << out.err;
    const RgbImage want = ReadImage(root_.File("cli.png")), got = JobImage(job);
    EXPECT_EQ(got.width, want.width) << cmd;
    EXPECT_EQ(got.data, want.data) << cmd;
    // The fields mattered: without them, another picture.
    json plain = body;
    for (const char* k : {"shade", "light", "material", "two_sided", "gradient_opacity", "mode"}) {
      plain.erase(k);
    }
    std::string plain_job;
    RenderResultOf(plain, &plain_job);
    EXPECT_NE(JobImage(plain_job).data, got.data) << cmd;
  }
}

}  // namespace
}  // namespace vrc::host
