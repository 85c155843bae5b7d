// SPDX-License-Identifier: MIT
// `vrc serve`'s JSON API: files only under the root, every parameter checked,
// renders equal to the engines' own, jobs that report progress and cancel,
// and a server that outlives a burst of hostile requests.
#include "tests/host/serve/server_fixture.h"

#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <string>
#include <vector>

namespace vrc::host {
namespace {


TEST(ServerPaths, ResolvesFilesInsideTheRoot) {
  Scene s;
  const std::string canon_root = fs::canonical(s.root.path()).string();
  EXPECT_EQ(ResolveUnderRoot(s.root.path(), "vol.vdt", "path"), canon_root + "/vol.vdt");
  EXPECT_EQ(ResolveUnderRoot(s.root.path(), "sub/deep.vdt", "path"),
            canon_root + "/sub/deep.vdt");
  // A symlink that stays inside is followed.
  EXPECT_EQ(ResolveUnderRoot(s.root.path(), "alias.vdt", "path"), canon_root + "/vol.vdt");
}

TEST(ServerPaths, RefusesEveryEscape) {
  Scene s;
  const std::vector<std::string> bad = {
      "",
      "../vol.vdt",
      "sub/../../vol.vdt",
      "sub/../vol.vdt",  // ".." at all, even when it would stay inside
      "/etc/passwd",
      s.root.File("vol.vdt"),  // absolute, even inside
      "./vol.vdt",
      "sub//deep.vdt",
      "escape.vdt",        // symlink to a file outside
      "outdir/secret.vdt", // through a symlinked folder
      std::string("vol.vdt\0.png", 12),
      "sub\\deep.vdt",
      "vol.vdt/",
      "sub",  // a folder
      "nothere.vdt",
  };
  for (const std::string& p : bad) {
    EXPECT_THROW(ResolveUnderRoot(s.root.path(), p, "path"), Error) << "'" << p << "'";
    try {
      ResolveUnderRoot(s.root.path(), p, "path");
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("parameter 'path'"), std::string::npos)
          << e.what();
    }
  }
}

TEST(ServerPaths, NewFilesOnlyInsideWithTheirExtension) {
  Scene s;
  const std::string canon_root = fs::canonical(s.root.path()).string();
  EXPECT_EQ(ResolveNewUnderRoot(s.root.path(), "new.vmt", "path", ".vmt"),
            canon_root + "/new.vmt");
  EXPECT_EQ(ResolveNewUnderRoot(s.root.path(), "sub/new.vmt", "path", ".vmt"),
            canon_root + "/sub/new.vmt");
  for (const std::string p : {"../new.vmt", "new.txt", "nodir/new.vmt", "outdir/new.vmt",
                              "/tmp/new.vmt", "sub/../new.vmt", "escape.vdt"}) {
    EXPECT_THROW(ResolveNewUnderRoot(s.root.path(), p, "path", ".vmt"), Error) << p;
  }
  fs::create_symlink(s.outside.File("x.vmt"), s.root.File("link.vmt"));
  EXPECT_THROW(ResolveNewUnderRoot(s.root.path(), "link.vmt", "path", ".vmt"), Error);
}



TEST_F(ServerTest, ServesThePageFromTheBinary) {
  auto c = Client();
  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(r->body.find("id=\"map-canvas\""), std::string::npos);
  EXPECT_NE(r->body.find("<script type=\"module\" src=\"/app.js\">"), std::string::npos);
  // Nothing is fetched from elsewhere.
  EXPECT_EQ(r->body.find("http://"), std::string::npos);
  EXPECT_EQ(r->body.find("https://"), std::string::npos);
  EXPECT_NE(r->get_header_value("Content-Security-Policy").find("default-src 'self'"),
            std::string::npos);
  auto js = c.Get("/app.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_NE(js->body.find("window.vrcTest"), std::string::npos);
  // app.js is a module; every module it imports, and each of theirs, is
  // embedded too (a file missing from host/serve/CMakeLists.txt's list
  // would leave the page blank), as JavaScript, and fetches nothing else.
  std::set<std::string> seen = {"/app.js"};
  std::vector<std::string> todo = {js->body};
  const std::regex import_re(R"(from '(/[a-z]+\.js)')");
  while (!todo.empty()) {
    const std::string text = todo.back();
    todo.pop_back();
    EXPECT_EQ(text.find("http://"), std::string::npos);
    EXPECT_EQ(text.find("https://"), std::string::npos);
    for (std::sregex_iterator m(text.begin(), text.end(), import_re), end; m != end; ++m) {
      const std::string path = (*m)[1];
      if (!seen.insert(path).second) continue;
      auto mod = c.Get(path);
      ASSERT_TRUE(mod) << path;
      EXPECT_EQ(mod->status, 200) << path;
      EXPECT_EQ(mod->get_header_value("Content-Type"), "text/javascript; charset=utf-8") << path;
      todo.push_back(mod->body);
    }
  }
  EXPECT_GE(seen.size(), 6u);
  EXPECT_TRUE(seen.count("/view.js") && seen.count("/render.js") && seen.count("/mapedit.js"));
  auto css = c.Get("/style.css");
  ASSERT_TRUE(css);
  EXPECT_EQ(css->status, 200);
  auto missing = c.Get("/etc/passwd");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_NE(missing->body.find("\"error\""), std::string::npos);
}

TEST_F(ServerTest, InfoCarriesTheVersionAndSchema) {
  const auto [status, info] = Get("/api/info");
  ASSERT_EQ(status, 200);
  EXPECT_EQ(info.value("version", ""), host::VrcVersion());
  EXPECT_EQ(info.value("schema", 0), host::kJsonSchema);
  EXPECT_EQ(info.value("name", ""), "vrc serve");
}

// The page builds its engine and core lists from /api/info: the registry's
// table, the engines whose renders run at once (not systemc's one kernel).
TEST_F(ServerTest, InfoServesTheRegistrysEngineTable) {
  const auto [status, info] = Get("/api/info");
  ASSERT_EQ(status, 200);
  std::string names;
  for (const json& e : info["engine_table"]) {
    names += e["name"].get<std::string>() + ":";
    for (const json& c : e["cores"]) names += " " + c["name"].get<std::string>();
    names += ";";
  }
  EXPECT_EQ(names, "software:;rtl: single interleaved improved raycast;");
  EXPECT_EQ(info["engines"], json({"software", "rtl"}));
  EXPECT_EQ(info["rtl_widths"].get<std::vector<int>>(), RtlWidths());
}

// A request's core reaches the engine: the interleaved core renders the
// software engine's accumulators and says so; a core the engine lacks is
// refused with the registry's message.
TEST_F(ServerTest, RenderTakesTheCoreOfTheEngine) {
  ASSERT_TRUE(RtlInterleavedWidthAvailable(12));
  const json body = {{"volume", "vol.vdt"}, {"map", {{"path", "gray.vmt"}}},
                     {"engine", "rtl"},     {"core", "interleaved"},
                     {"dir", "+z"},         {"bbox", "0:7,0:5,0:9"}};
  const json done = RenderDone(body);
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["result"]["core"], "interleaved");
  const json cli = done["result"]["cli"];
  ASSERT_GE(cli.size(), 4u) << cli.dump();
  EXPECT_EQ(json(std::vector<json>(cli.begin(), cli.begin() + 4)),
            json({"--engine", "rtl", "--core", "interleaved"}));
  RenderParams p;
  p.bbox = ParseBBox("0:7,0:5,0:9", scene_.vol, "bbox");
  const RenderResult want =
      MakeSoftwareRenderer()->Render(scene_.vol, PresetMap("gray", 8), p);
  EXPECT_EQ(Accum(done["id"].get<std::string>()).data, want.accum.data);
  json bad = body;
  bad["core"] = "dual";
  auto [status, j] = Post("/api/render", bad);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(j.value("error", ""),
            "parameter 'core' 'dual': expected single, interleaved, improved or raycast")
      << j.dump();
}

TEST_F(ServerTest, ListsOnlyFilesInsideTheRoot) {
  auto [status, j] = Get("/api/files");
  ASSERT_EQ(status, 200) << j.dump();
  std::vector<std::string> vols, maps;
  for (const json& v : j["volumes"]) vols.push_back(v["path"]);
  for (const json& m : j["maps"]) maps.push_back(m["path"]);
  EXPECT_EQ(vols, (std::vector<std::string>{"alias.vdt", "sub/deep.vdt", "vol.vdt"}));
  EXPECT_EQ(maps, (std::vector<std::string>{"gray.vmt"}));
}

TEST_F(ServerTest, OpensAVolumeAndItsHistogram) {
  auto [status, j] = Get("/api/volume?path=vol.vdt");
  ASSERT_EQ(status, 200) << j.dump();
  EXPECT_EQ(j["dims"], json({24, 20, 16}));
  EXPECT_EQ(j["bits"], 8);
  const VolumeStats st = ComputeStats(scene_.vol);
  EXPECT_EQ(j["min"], st.min);
  EXPECT_EQ(j["max"], st.max);
  auto [hs, h] = Get("/api/histogram?path=vol.vdt&bins=16");
  ASSERT_EQ(hs, 200) << h.dump();
  ASSERT_EQ(h["bins"].size(), 16u);
  // Bin 3 holds values 48 .. 63: count them here.
  uint64_t n = 0;
  for (uint64_t i = 0; i < scene_.vol.size(); ++i) {
    n += scene_.vol.data()[i] >= 48 && scene_.vol.data()[i] <= 63;
  }
  EXPECT_EQ(h["bins"][3], json({48, 63, n}));
  EXPECT_EQ(h["total"], scene_.vol.size());
}

// The page shows the file's values: value = stored * value_scale + value_offset.
TEST_F(ServerTest, VolumeGivesTheFilesValues) {
  Volume ct(4, 4, 4, 16);
  for (uint64_t i = 0; i < ct.size(); ++i) ct.data()[i] = uint16_t(31744 + 100 * i);
  ct.provenance.source_type = "i16";
  ct.provenance.offset = 32768;  // int16 -1024 .. 5276, stored + 32768
  SaveVdt(ct, scene_.root.File("ct.vdt"));
  auto [status, j] = Get("/api/volume?path=ct.vdt");
  ASSERT_EQ(status, 200) << j.dump();
  EXPECT_EQ(j["min"], 31744);  // stored, as before
  EXPECT_EQ(j["value_scale"], 1.0);
  EXPECT_EQ(j["value_offset"], -32768.0);
  EXPECT_EQ(j["value_min"], -1024.0);
  EXPECT_EQ(j["value_max"], -1024.0 + 6300);
  EXPECT_EQ(j["value_whole"], true);
  auto [vs, v] = Get("/api/volume?path=vol.vdt");  // generated: the identity
  ASSERT_EQ(vs, 200);
  EXPECT_EQ(v["value_offset"], 0.0);
  EXPECT_EQ(v["value_min"], v["min"]);
}

TEST_F(ServerTest, RenderEqualsTheEngineWithTheEditedMap) {
  const json edits = {{"a", {{0, 0}, {100, 20}, {255, 128}}}, {"g", {{0, 255}, {255, 0}}}};
  const json body = {{"volume", "vol.vdt"},
                     {"map", {{"path", "gray.vmt"}, {"edits", edits}}},
                     {"quality", "custom"}, {"bits", 10}, {"rounding", "nearest"},
                     {"dir", "-x"}, {"bbox", "2:20,1:19,3:15"}};
  const json done = RenderDone(body);
  ASSERT_EQ(done["state"], "done");
  const AccumImage got = Accum(done["id"].get<std::string>());

  MapTable m = PresetMap("gray", 8);
  SetCurve(m, MapComponent::kA, {{0, 0}, {100, 20}, {255, 128}});
  SetCurve(m, MapComponent::kG, {{0, 255}, {255, 0}});
  RenderParams p;
  p.dir = ParseDirection("-x", "dir");
  p.datapath = {10, Rounding::kNearest};
  p.bbox = ParseBBox("2:20,1:19,3:15", scene_.vol, "bbox");
  const RenderResult want = MakeSoftwareRenderer()->Render(scene_.vol, m, p);
  ASSERT_EQ(got.width, want.accum.width);
  ASSERT_EQ(got.height, want.accum.height);
  EXPECT_EQ(got.bits, 10);
  EXPECT_EQ(got.data, want.accum.data);
  // -x looks along x: the image is the y-z face.
  EXPECT_EQ(done["result"]["width"], 20);
  EXPECT_EQ(done["result"]["height"], 16);
  EXPECT_EQ(done["result"]["bits"], 10);
  EXPECT_EQ(done["result"]["samples_total"], want.stats.samples_total);

  // Without the edits the picture is a different one.
  json plain = body;
  plain["map"] = {{"path", "gray.vmt"}};
  const json other = RenderDone(plain);
  EXPECT_NE(Accum(other["id"].get<std::string>()).data, got.data);
}

// The basis of a result as the nine integers' vectors.
ViewBasis BasisOf(const json& j) {
  ViewBasis b;
  b.u = j.at("u").get<Q16Vec>();
  b.v = j.at("v").get<Q16Vec>();
  b.d = j.at("d").get<Q16Vec>();
  return b;
}

TEST_F(ServerTest, AnyViewRendersTheEnginesPictureAndReportsItsBasis) {
  const json body = {{"volume", "vol.vdt"}, {"map", {{"preset", "spectral"}}},
                     {"quality", "custom"}, {"bits", 11}, {"scale", 1},
                     {"view", {{"az", 33.5}, {"el", -20.25}}}};
  const json done = RenderDone(body);
  ASSERT_EQ(done["state"], "done") << done.dump();
  const json& r = done["result"];
  const ViewBasis want_basis = BasisFromAngles(33.5, -20.25);
  EXPECT_EQ(BasisOf(r["basis"]), want_basis) << r["basis"].dump();
  EXPECT_FALSE(want_basis == serve::AxisBasis(ParseDirection("+z", "dir")));
  EXPECT_EQ(r["view"], json({{"az", 33.5}, {"el", -20.25}}));
  EXPECT_TRUE(r["dir"].is_null());
  const AccumImage got = Accum(done["id"].get<std::string>());

  RenderParams p;
  p.view = want_basis;
  p.datapath = {11, Rounding::kTrunc};
  const RenderResult want = MakeSoftwareRenderer()->Render(scene_.vol, PresetMap("spectral", 8), p);
  const ViewGeometry geo(scene_.vol, want_basis, BBox::Whole(scene_.vol));
  ASSERT_EQ(got.width, geo.width());
  ASSERT_EQ(got.height, geo.height());
  EXPECT_EQ(got.data, want.accum.data);
  EXPECT_EQ(r["width"], geo.width());
  EXPECT_EQ(r["height"], geo.height());
  // No spacing stretch at an angle: the picture is the render's size.
  EXPECT_EQ(r["image_width"], geo.width());
  EXPECT_EQ(r["image_height"], geo.height());
  EXPECT_EQ(r["samples_inside"], geo.SamplesInside());
  // The command line that gives the same picture names the view.
  const auto cli = r["cli"].get<std::vector<std::string>>();
  const auto at = std::find(cli.begin(), cli.end(), "--view");
  ASSERT_NE(at, cli.end()) << r["cli"].dump();
  EXPECT_EQ(*(at + 1), "33.5,-20.25");
  EXPECT_EQ(std::find(cli.begin(), cli.end(), "--dir"), cli.end());

  // Another angle is another picture.
  json other = body;
  other["view"] = {{"az", -150}, {"el", 45}};
  const json done2 = RenderDone(other);
  EXPECT_EQ(BasisOf(done2["result"]["basis"]), BasisFromAngles(-150, 45));
  EXPECT_NE(Accum(done2["id"].get<std::string>()).data, got.data);
}

// docs/DATAPATH.md "A finer step": the viewer's "step" is vrc render's
// --step: the stepped basis, the map's opacity corrected, the reproduce
// line; out of range or at an axis, a 400 naming it.
TEST_F(ServerTest, AFinerStepIsTheCommandsStep) {
  const json body = {{"volume", "vol.vdt"}, {"map", {{"preset", "spectral"}}}, {"scale", 1},
                     {"view", {{"az", 30}, {"el", 20}}}, {"step", 0.5}};
  const json done = RenderDone(body);
  ASSERT_EQ(done["state"], "done") << done.dump();
  const json& r = done["result"];
  const ViewBasis want_basis =
      VoxelBasis(FrameFromAngles(30, 20, {0, -1, 0}), scene_.vol.spacing, true, "--view", 0.5);
  const ViewBasis got_basis = BasisOf(r["basis"]);
  EXPECT_EQ(got_basis.u, want_basis.u) << r["basis"].dump();
  EXPECT_EQ(got_basis.v, want_basis.v) << r["basis"].dump();
  EXPECT_EQ(got_basis.d, (Q16Vec{15396, -11207, 26667})) << r["basis"].dump();
  RenderParams p;
  p.view = want_basis;
  const RenderResult want =
      MakeSoftwareRenderer()->Render(scene_.vol, StepOpacityMap(PresetMap("spectral", 8), 0.5), p);
  EXPECT_EQ(Accum(done["id"].get<std::string>()).data, want.accum.data);
  const auto cli = r["cli"].get<std::vector<std::string>>();
  const auto at = std::find(cli.begin(), cli.end(), "--step");
  ASSERT_NE(at, cli.end()) << r["cli"].dump();
  EXPECT_EQ(*(at + 1), "0.5");
  json one = body;
  one.erase("step");
  EXPECT_NE(Accum(RenderDone(one)["id"].get<std::string>()).data, want.accum.data);
  for (const json& bad : {json(0.01), json(2), json("x")}) {
    json b = body;
    b["step"] = bad;
    auto [code, err] = Post("/api/render", b);
    EXPECT_EQ(code, 400) << err.dump();
    EXPECT_NE(err.dump().find("step"), std::string::npos) << err.dump();
  }
  json axis = {{"volume", "vol.vdt"}, {"map", {{"preset", "spectral"}}}, {"dir", "+x"}, {"step", 0.5}};
  auto [code, err] = Post("/api/render", axis);
  EXPECT_EQ(code, 400) << err.dump();
  EXPECT_NE(err.dump().find("step"), std::string::npos) << err.dump();
  EXPECT_NE(err.dump().find("needs a view"), std::string::npos) << err.dump();
}

// docs/DATAPATH.md "World-space views": the viewer's views are world views, derived from
// the angles, the up and the spacing as vrc render derives them; a dragged
// frame is rendered as the angles and up it stands for; every result says
// the world frame of its picture.
TEST_F(ServerTest, ViewsAreWorldViewsOfTheSpacing) {
  Volume v = scene_.vol;
  v.spacing = {1, 1, 2};
  SaveVdt(v, scene_.root.File("w112.vdt"));
  const json base = {{"volume", "w112.vdt"}, {"map", {{"preset", "spectral"}}}, {"scale", 1}};
  json b = base;
  b["view"] = {{"az", 30}, {"el", 20}};
  const json done = RenderDone(b);
  const ViewBasis want = VoxelBasis(FrameFromAngles(30, 20, {0, -1, 0}), v.spacing, true);
  EXPECT_EQ(BasisOf(done["result"]["basis"]).v, want.v);
  EXPECT_EQ(BasisOf(done["result"]["basis"]).d, want.d);
  EXPECT_EQ(done["result"]["basis"]["u"], json({56756, 0, -16384}));
  EXPECT_EQ(done["result"]["extent"]["v"], json(want.ev));
  RenderParams p;
  p.view = want;
  const RenderResult r = MakeSoftwareRenderer()->Render(v, PresetMap("spectral", 8), p);
  EXPECT_EQ(Accum(done["id"].get<std::string>()).data, r.accum.data);
  const WorldFrame f = FrameFromAngles(30, 20, {0, -1, 0});
  for (int a = 0; a < 3; ++a) {
    EXPECT_DOUBLE_EQ(done["result"]["frame"]["d"][a].get<double>(), f.d[a]);
  }

  // The frame of a view with up +z, sent back as a dragged frame: the same
  // picture, and the cli that gives it.
  b["view"] = {{"az", 30}, {"el", 20}, {"up", {0, 0, 1}}};
  const json up = RenderDone(b);
  EXPECT_EQ(up["result"]["basis"]["u"][2], 0);
  const json frame = up["result"]["frame"];
  b["view"] = {{"frame", frame}};
  const json dragged = RenderDone(b);
  EXPECT_EQ(dragged["result"]["basis"], up["result"]["basis"]);
  EXPECT_EQ(Accum(dragged["id"].get<std::string>()).data, Accum(up["id"].get<std::string>()).data);
  const auto cli = dragged["result"]["cli"].get<std::vector<std::string>>();
  const auto at = std::find(cli.begin(), cli.end(), "--up");
  ASSERT_NE(at, cli.end()) << dragged["result"]["cli"].dump();

  // An axis picture turned to an up: +x with up -y is az 90's frame.
  json axis = base;
  axis["dir"] = "+x";
  axis["up"] = {0, -1, 0};
  const json ax = RenderDone(axis);
  EXPECT_EQ(ax["result"]["frame"]["u"], json({0.0, 0.0, -1.0}));
  EXPECT_EQ(ax["result"]["frame"]["v"], json({0.0, 1.0, 0.0}));

  // Bad views: one line naming the field.
  auto refused = [&](const json& body, const std::string& param) {
    auto [status, j] = Post("/api/render", body);
    EXPECT_EQ(status, 400) << j.dump();
    EXPECT_NE(j.dump().find(param), std::string::npos) << j.dump();
  };
  b["view"] = {{"name", "anterior"}};
  refused(b, "view.name");  // no orientation
  b["view"] = {{"az", 0}, {"el", 0}, {"up", {0, 0, 0}}};
  refused(b, "view.up");
  b["view"] = {{"frame", {{"u", {1, 0, 0}}, {"v", {0, -1, 0}}, {"d", {0, 0, 1}}}}};
  refused(b, "view.frame");  // left-handed
  fs::remove(scene_.root.File("w112.vdt"));
}

TEST_F(ServerTest, ViewZeroZeroIsPlusZAndAxesReportTheirBasis) {
  const json base = {{"volume", "vol.vdt"}, {"map", {{"preset", "spectral"}}}, {"scale", 1}};
  json zero = base;
  zero["view"] = {{"az", 0}, {"el", 0}};
  const json a = RenderDone(zero);
  json plus_z = base;
  plus_z["dir"] = "+z";
  const json b = RenderDone(plus_z);
  EXPECT_EQ(Accum(a["id"].get<std::string>()).data, Accum(b["id"].get<std::string>()).data);
  const ViewBasis identity{};
  EXPECT_EQ(BasisOf(a["result"]["basis"]), identity);
  EXPECT_EQ(BasisOf(b["result"]["basis"]), identity);
  EXPECT_TRUE(b["result"]["view"].is_null());
  EXPECT_EQ(b["result"]["dir"], "+z");
  // Each axis reports the basis whose view render is its render, integer
  // for integer.
  const MapTable map = PresetMap("spectral", 8);
  for (const Direction d : AllDirections()) {
    json axis = base;
    axis["dir"] = d.Name();
    const json done = RenderDone(axis);
    const ViewBasis reported = BasisOf(done["result"]["basis"]);
    EXPECT_EQ(reported, serve::AxisBasis(d)) << d.Name();
    RenderParams p;
    p.view = reported;
    p.axis_views = false;  // the general view path (the axis path is --dir's own)
    const RenderResult as_view = MakeSoftwareRenderer()->Render(scene_.vol, map, p);
    const AccumImage got = Accum(done["id"].get<std::string>());
    EXPECT_EQ(got.width, as_view.accum.width) << d.Name();
    EXPECT_EQ(got.height, as_view.accum.height) << d.Name();
    EXPECT_EQ(got.data, as_view.accum.data) << d.Name();
  }
}

TEST_F(ServerTest, JobWaitAnswersWhenTheJobEnds) {
  auto [s, j] = Post("/api/render", {{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}}});
  ASSERT_EQ(s, 202) << j.dump();
  const std::string id = j["job"].get<std::string>();
  // One request, answered once the tiny render is done (well within 2 s).
  auto [ws, w] = Get("/api/job?id=" + id + "&wait=2000");
  EXPECT_EQ(ws, 200) << w.dump();
  EXPECT_EQ(w["state"], "done") << w.dump();
  auto [bs, bj] = Get("/api/job?id=" + id + "&wait=2001");
  EXPECT_EQ(bs, 400);
  EXPECT_EQ(bj.value("param", ""), "wait") << bj.dump();
  // The guard stands before it as before any route: a forged Host is refused
  // at once, a view posted under one too.
  httplib::Headers evil = {{"Host", "evil.example:80"}};
  auto g = Client().Get(("/api/job?id=" + id + "&wait=2000").c_str(), evil);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->status, 403);
  auto gp = Client().Post("/api/render", evil,
                          json({{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}},
                                {"view", {{"az", 10}, {"el", 10}}}})
                              .dump(),
                          "application/json");
  ASSERT_TRUE(gp);
  EXPECT_EQ(gp->status, 403);
  auto [ns, nj] = Get("/api/job?id=" + id + "&wait=-1");
  EXPECT_EQ(ns, 400);
  EXPECT_EQ(nj.value("param", ""), "wait") << nj.dump();
}

TEST_F(ServerTest, ImageIsTheDisplayOfTheRender) {
  const json body = {{"volume", "vol.vdt"}, {"map", {{"preset", "spectral"}}},
                     {"scale", 2}, {"background", {0, 0, 255}}, {"finish", "over"}};
  const json done = RenderDone(body);
  ASSERT_EQ(done["state"], "done");
  EXPECT_EQ(done["result"]["image_width"], 48);
  EXPECT_EQ(done["result"]["image_height"], 40);
  auto r = Client().Get(("/api/job/image?id=" + done["id"].get<std::string>()).c_str());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  ASSERT_GT(r->body.size(), 8u);
  EXPECT_EQ(r->body.substr(1, 3), "PNG");
  TempDir t;
  {
    std::ofstream f(t.File("got.png"), std::ios::binary);
    f << r->body;
  }
  RenderParams p;
  const RenderResult want = MakeSoftwareRenderer()->Render(scene_.vol, PresetMap("spectral", 8), p);
  DisplayOptions d;
  d.scale = 2;
  d.background = {0, 0, 1};
  WriteImage(Display(want, d), t.File("want.png"));
  const RgbImage a = ReadImage(t.File("got.png")), b = ReadImage(t.File("want.png"));
  EXPECT_EQ(a.width, 48u);
  EXPECT_EQ(a.data, b.data);
  // The cli field reproduces it with `vrc render`.
  const json cli = done["result"]["cli"];
  EXPECT_NE(std::find(cli.begin(), cli.end(), "--background"), cli.end()) << cli.dump();
}

TEST_F(ServerTest, MaximumQualityHasAnImageButNoAccumulators) {
  const json done = RenderDone({{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}},
                                {"quality", "maximum"}});
  ASSERT_EQ(done["state"], "done");
  EXPECT_EQ(done["result"]["engine"], "maximum");
  EXPECT_EQ(done["result"]["fixed_point"], false);
  auto [status, j] = Get("/api/job/accum?id=" + done["id"].get<std::string>());
  EXPECT_EQ(status, 404);
  EXPECT_NE(j["error"].get<std::string>().find("no accumulators"), std::string::npos);
}

TEST_F(ServerTest, MapEndpointGivesThePresetsControlPoints) {
  auto [status, j] = Post("/api/map", {{"bits", 8}, {"map", {{"preset", "gray"}}}});
  ASSERT_EQ(status, 200) << j.dump();
  std::vector<std::vector<uint32_t>> want;
  for (const ControlPoint& p : PresetCurve("gray", MapComponent::kA, 8)) {
    want.push_back({p.value, p.level});
  }
  EXPECT_EQ(j["points"]["a"], json(want));
  EXPECT_EQ(j["exact"]["a"], true);
  EXPECT_EQ(j["max"]["a"], 128);
  // From a file, the corners found give the table exactly.
  auto [fs_, f] = Post("/api/map", {{"bits", 8}, {"map", {{"path", "gray.vmt"}}}});
  ASSERT_EQ(fs_, 200) << f.dump();
  for (const char* c : {"r", "g", "b", "a"}) EXPECT_EQ(f["exact"][c], true) << c << f["points"].dump();
  // Few points, not one an entry: the 8-bit gray opacity ramp climbs 8 levels
  // over 192 entries, so its rounding steps need a corner each (about 18).
  EXPECT_LE(f["points"]["a"].size(), 32u);
  // A table no handful of points can give is still drawn, sampled.
  std::mt19937 rng(scene_.seed);
  SaveVmt(vrc::test::RandomMap(rng, 8), scene_.root.File("noise.vmt"));
  auto [ns, n] = Post("/api/map", {{"bits", 8}, {"map", {{"path", "noise.vmt"}}}});
  ASSERT_EQ(ns, 200) << n.dump();
  EXPECT_EQ(n["curves"]["a"].size(), 256u);
}

TEST_F(ServerTest, SavesTheEditedMapInsideTheRootOnly) {
  const json spec = {{"preset", "gray"}, {"edits", {{"a", {{0, 128}, {255, 0}}}}}};
  auto [status, j] = Post("/api/map/save", {{"path", "sub/edited.vmt"}, {"bits", 8}, {"map", spec}});
  ASSERT_EQ(status, 200) << j.dump();
  MapTable want = PresetMap("gray", 8);
  SetCurve(want, MapComponent::kA, {{0, 128}, {255, 0}});
  EXPECT_EQ(LoadVmt(scene_.root.File("sub/edited.vmt")).entries(), want.entries());
  auto [again, ja] = Post("/api/map/save", {{"path", "sub/edited.vmt"}, {"bits", 8}, {"map", spec}});
  EXPECT_EQ(again, 400) << ja.dump();
  EXPECT_NE(ja["error"].get<std::string>().find("overwrite"), std::string::npos);
  auto [esc, je] = Post("/api/map/save", {{"path", "../x.vmt"}, {"bits", 8}, {"map", spec}});
  EXPECT_EQ(esc, 400);
  EXPECT_FALSE(fs::exists(fs::path(scene_.root.path()).parent_path() / "x.vmt"));
}

// Each bad request: the status and the parameter its error names.
struct BadRequest {
  json body;
  int status;
  std::string param;
  std::string says;
};

TEST_F(ServerTest, EveryBadParameterGetsAClearError) {
  const json ok = {{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}}};
  auto with = [&](const std::string& k, const json& v) {
    json b = ok;
    b[k] = v;
    return b;
  };
  const std::vector<BadRequest> cases = {
      {with("bits", 17), 400, "bits", "8 .. 16"},
      {with("bits", "12"), 400, "bits", "integer"},
      {with("dir", "+w"), 400, "dir", "+x"},
      {with("engine", "gpu"), 400, "engine", "software"},
      {with("rounding", "up"), 400, "rounding", "trunc"},
      {with("quality", "best"), 400, "quality", "standard"},
      {with("bbox", "0:99,0:20,0:16"), 400, "", "bbox"},
      {with("bbox", "garbage"), 400, "", "bbox"},
      {with("scale", 0), 400, "scale", "(0, 16]"},
      {with("scale", 1000), 400, "scale", "(0, 16]"},
      {with("background", {300, 0, 0}), 400, "background", "[0, 255]"},
      {with("background", {1, 2}), 400, "background", "3 numbers"},
      {with("center", "1,2"), 400, "center", "2 numbers"},
      {with("colour", "red"), 400, "colour", "unknown parameter"},
      {with("volume", "../vol.vdt"), 400, "volume", "inside the root"},
      {with("volume", "/etc/passwd"), 400, "volume", ".vdt"},
      {with("volume", "escape.vdt"), 400, "volume", "outside the root"},
      {with("volume", "nothere.vdt"), 404, "volume", "no such file"},
      {with("volume", 5), 400, "volume", "string"},
      {with("map", json::object()), 400, "map", "path or preset"},
      {with("map", {{"preset", "neon"}}), 400, "map.preset", "unknown preset"},
      {with("map", {{"path", "../gray.vmt"}}), 400, "map.path", "inside the root"},
      {with("map", {{"preset", "gray"}, {"edits", {{"a", {{5, 0}, {3, 10}}}}}}), 400,
       "map.edits.a[1]", "increasing"},
      {with("map", {{"preset", "gray"}, {"edits", {{"a", {{5, 129}}}}}}), 400,
       "map.edits.a[0]", "0 .. 128"},
      {with("map", {{"preset", "gray"}, {"edits", {{"a", {{256, 0}}}}}}), 400,
       "map.edits.a[0]", "0 .. 255"},
      {with("map", {{"preset", "gray"}, {"edits", {{"x", {{0, 0}}}}}}), 400,
       "map.edits.x", "unknown parameter"},
      {[&] {
         json b = with("quality", "maximum");
         b["engine"] = "rtl";
         return b;
       }(),
       400, "engine", "no rtl engine"},
      {json::array({1, 2}), 400, "body", "object"},
      {json({{"map", {{"preset", "gray"}}}}), 400, "volume", "required"},
      // The dragged view: az, el in degrees, numbers in range, alone.
      {with("view", {{"az", "10"}, {"el", 0}}), 400, "view.az", "expected a number"},
      {with("view", {{"az", true}, {"el", 0}}), 400, "view.az", "expected a number"},
      {with("view", {{"az", 400}, {"el", 0}}), 400, "view.az", "[-360, 360]"},
      {with("view", {{"az", -360.5}, {"el", 0}}), 400, "view.az", "[-360, 360]"},
      {with("view", {{"az", 0}, {"el", 91}}), 400, "view.el", "[-90, 90]"},
      {with("view", {{"az", 0}, {"el", -90.01}}), 400, "view.el", "[-90, 90]"},
      {with("view", {{"az", 0}}), 400, "view.el", "required"},
      {with("view", {{"el", 0}}), 400, "view.az", "required"},
      {with("view", {{"az", 0}, {"el", 0}, {"roll", 1}}), 400, "view.roll", "unknown parameter"},
      {with("view", "30,10"), 400, "view", "expected a JSON object"},
      {with("view", {30, 10}), 400, "view", "expected a JSON object"},
      {[&] {
         json b = with("view", {{"az", 30}, {"el", 10}});
         b["dir"] = "+x";
         return b;
       }(),
       400, "view", "not both"},
  };
  for (const BadRequest& c : cases) {
    auto [status, j] = Post("/api/render", c.body);
    EXPECT_EQ(status, c.status) << c.body.dump() << " -> " << j.dump();
    ASSERT_TRUE(j.is_object() && j.contains("error")) << j.dump();
    const std::string err = j["error"];
    if (!c.param.empty()) {
      EXPECT_EQ(j.value("param", ""), c.param) << err;
      EXPECT_NE(err.find("'" + c.param + "'"), std::string::npos) << err;
    }
    EXPECT_NE(err.find(c.says), std::string::npos) << c.body.dump() << " -> " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
    // The badge and the analysis read a view the same way.
    if (c.param.rfind("view", 0) == 0) {
      auto [cs, cj] = Post("/api/compare", c.body);
      EXPECT_EQ(cs, 400) << cj.dump();
      EXPECT_EQ(cj.value("param", ""), c.param) << cj.dump();
      auto [as, aj] = Post("/api/analysis", c.body);
      EXPECT_EQ(as, 400) << aj.dump();
      EXPECT_EQ(aj.value("param", ""), c.param) << aj.dump();
    }
  }
  EXPECT_EQ(server_->kept_jobs(), 0);
}

TEST_F(ServerTest, MalformedRequestsAreRefusedNotCrashedOn) {
  auto [s1, j1] = PostRaw("/api/render", "{\"volume\": ");
  EXPECT_EQ(s1, 400);
  EXPECT_NE(j1["error"].get<std::string>().find("invalid JSON"), std::string::npos);
  auto [s2, j2] = PostRaw("/api/render", std::string(100, '[') + std::string(100, ']'));
  EXPECT_EQ(s2, 400);
  EXPECT_NE(j2["error"].get<std::string>().find("nested"), std::string::npos);
  auto [s3, j3] = PostRaw("/api/render", "{}", "text/plain");
  EXPECT_EQ(s3, 415);
  // A body above the cap is refused (read and dropped, never stored).
  const std::string big = RawExchange(
      port_, "POST /api/render HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
             "application/json\r\nContent-Length: " + std::to_string(5u << 20) +
             "\r\n\r\n" + std::string(5u << 20, ' '),
      false);
  EXPECT_EQ(big.rfind("HTTP/1.1 413", 0), 0u) << big.substr(0, 80);
  for (const std::string q : {"/api/job?id=abc", "/api/job?id=-1", "/api/job?id=",
                              "/api/job?id=1&id=2", "/api/job?idx=1",
                              "/api/histogram?path=vol.vdt&bins=0",
                              "/api/histogram?path=vol.vdt&bins=99999999999999999999",
                              "/api/volume?path=%2e%2e%2fvol.vdt",
                              "/api/volume?path=..%2Fvol.vdt",
                              "/api/volume?path=vol.vdt%00.png",
                              "/api/volume?path=%2Fetc%2Fpasswd", "/api/volume"}) {
    auto [s, j] = Get(q);
    EXPECT_EQ(s, 400) << q << " -> " << j.dump();
    EXPECT_TRUE(j.contains("error")) << q;
  }
  auto [s5, j5] = Get("/api/job?id=" + std::string(32, '0'));
  EXPECT_EQ(s5, 404);
}

TEST_F(ServerTest, RefusesOtherHostNames) {
  httplib::Headers h = {{"Host", "evil.example:80"}};
  auto r = Client().Get("/api/info", h);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(r->body.find("refused"), std::string::npos);
  httplib::Headers ok = {{"Host", "localhost:" + std::to_string(port_)}};
  auto r2 = Client().Get("/api/info", ok);
  ASSERT_TRUE(r2);
  EXPECT_EQ(r2->status, 200);
}

// A server whose jobs crawl: every progress report waits a little.
class SlowServerTest : public ServerTest {
 protected:
  void SetUp() override {
    ServerOptions o;
    o.max_running_jobs = 2;
    o.progress_observer = [this](const std::string&, double f) {
      reports_.fetch_add(1);
      last_ = f;
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    };
    Start(o);
  }
  std::atomic<int> reports_{0};
  std::atomic<double> last_{0};
};

TEST_F(SlowServerTest, ProgressIsReportedAndCancelStopsTheRender) {
  // 80 rows of a 80^3 volume: five progress reports of 16 rows each.
  std::mt19937 rng(scene_.seed);
  SaveVdt(vrc::test::RandomVolume(rng, 80, 80, 80, 8), scene_.root.File("big.vdt"));
  auto [status, j] = Post("/api/render", {{"volume", "big.vdt"}, {"map", {{"preset", "gray"}}}});
  ASSERT_EQ(status, 202) << j.dump();
  const std::string id = j["job"];
  // Wait for the first report, then cancel.
  for (int i = 0; i < 500 && reports_ == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(reports_.load(), 0);
  auto [ps, pj] = Get("/api/job?id=" + id);
  EXPECT_EQ(pj["state"], "running");
  EXPECT_GT(pj["progress"].get<double>(), 0);
  EXPECT_LT(pj["progress"].get<double>(), 1);
  auto [cs, cj] = Post("/api/job/cancel?id=" + id, json::object());
  EXPECT_EQ(cs, 200) << cj.dump();
  const json end = Wait(id);
  EXPECT_EQ(end["state"], "cancelled");
  // It stopped early: far fewer reports than a whole render gives.
  EXPECT_LT(last_.load(), 0.9);
  auto [is, ij] = Get("/api/job/image?id=" + id);
  EXPECT_EQ(is, 409);
}

TEST_F(SlowServerTest, LimitsTheJobsRunningAtOnce) {
  std::mt19937 rng(scene_.seed);
  SaveVdt(vrc::test::RandomVolume(rng, 64, 64, 64, 8), scene_.root.File("big.vdt"));
  const json body = {{"volume", "big.vdt"}, {"map", {{"preset", "gray"}}}};
  std::vector<std::string> ids;
  for (int i = 0; i < 2; ++i) {
    auto [s, j] = Post("/api/render", body);
    ASSERT_EQ(s, 202) << j.dump();
    ids.push_back(j["job"]);
  }
  auto [s3, j3] = Post("/api/render", body);
  EXPECT_EQ(s3, 429) << j3.dump();
  EXPECT_NE(j3["error"].get<std::string>().find("too many jobs"), std::string::npos);
  EXPECT_EQ(server_->running_jobs(), 2);
  for (const std::string& id : ids) Post("/api/job/cancel?id=" + id, json::object());
  for (const std::string& id : ids) EXPECT_EQ(Wait(id)["state"], "cancelled");
  auto [s4, j4] = Post("/api/render", body);
  EXPECT_EQ(s4, 202) << j4.dump();
  Post("/api/job/cancel?id=" + j4["job"].get<std::string>(), json::object());
  Wait(j4["job"]);
}

TEST_F(SlowServerTest, AnalysisCanBeCancelled) {
  auto [s, j] = Post("/api/analysis", {{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}}});
  ASSERT_EQ(s, 202) << j.dump();
  for (int i = 0; i < 500 && reports_ == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  Post("/api/job/cancel?id=" + j["job"].get<std::string>(), json::object());
  const json end = Wait(j["job"]);
  EXPECT_EQ(end["state"], "cancelled");
  EXPECT_LT(end["progress"].get<double>(), 0.5);
}

TEST_F(ServerTest, AnalysisGivesErrorsFallingWithBitsAndAPlot) {
  auto [s, j] = Post("/api/analysis", {{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}},
                                       {"bits_from", 8}, {"bits_to", 14}});
  ASSERT_EQ(s, 202) << j.dump();
  const json end = Wait(j["job"], 60);
  ASSERT_EQ(end["state"], "done") << end.dump();
  const json rows = end["result"]["rows"];
  ASSERT_EQ(rows.size(), 14u);
  EXPECT_EQ(rows[0]["bits"], 8);
  EXPECT_EQ(rows[0]["rounding"], "trunc");
  // Six more bits of accumulator: the error falls by far more than half.
  EXPECT_GT(rows[0]["er_percent"].get<double>(), 4 * rows[6]["er_percent"].get<double>())
      << rows.dump();
  EXPECT_GT(rows[0]["er_percent"].get<double>(), 0);
  auto r = Client().Get(("/api/job/image?id=" + j["job"].get<std::string>()).c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body.substr(1, 3), "PNG");
  auto [bs, bj] = Post("/api/analysis", {{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}},
                                         {"bits_from", 12}, {"bits_to", 9}});
  EXPECT_EQ(bs, 400) << bj.dump();

  // At an angle: the analysis of that view, as host/analysis gives it.
  auto [vs, vj] = Post("/api/analysis", {{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}},
                                         {"bits_from", 8}, {"bits_to", 10},
                                         {"view", {{"az", -40}, {"el", 25}}}});
  ASSERT_EQ(vs, 202) << vj.dump();
  const json vend = Wait(vj["job"], 60);
  ASSERT_EQ(vend["state"], "done") << vend.dump();
  EXPECT_EQ(BasisOf(vend["result"]["basis"]), BasisFromAngles(-40, 25));
  AnalysisOptions o;
  o.view = BasisFromAngles(-40, 25);
  o.min_bits = 8;
  o.max_bits = 10;
  const json want = AnalysisJson(Analyze(scene_.vol, PresetMap("gray", 8), o));
  json got_rows = vend["result"]["rows"], want_rows = want["rows"];
  ASSERT_EQ(got_rows.size(), 6u);
  for (json* rows : {&got_rows, &want_rows}) {
    for (json& row : *rows) row.erase("seconds");  // timings vary
  }
  EXPECT_EQ(got_rows, want_rows);
}

TEST_F(ServerTest, BadgeComparesRtlAndSoftwareAccumulators) {
  ASSERT_TRUE(RtlWidthAvailable(12)) << "no 12-bit RTL model built into this binary";
  auto [s, j] = Post("/api/compare", {{"volume", "vol.vdt"}, {"map", {{"preset", "spectral"}}},
                                      {"dir", "+y"}});
  ASSERT_EQ(s, 202) << j.dump();
  const json end = Wait(j["job"], 60);
  ASSERT_EQ(end["state"], "done") << end.dump();
  EXPECT_EQ(end["result"]["available"], true);
  EXPECT_EQ(end["result"]["equal"], true) << end.dump();
  EXPECT_EQ(end["result"]["pixels"], 24 * 16);
  EXPECT_EQ(end["result"]["differing"], 0);
  EXPECT_EQ(end["result"]["rtl"]["engine"], "rtl");
  EXPECT_GT(end["result"]["rtl"]["bus_writes"].get<uint64_t>(), 0u);
  // At an angle both engines render the one view: its basis, equal integers.
  auto [vs, vj] = Post("/api/compare", {{"volume", "vol.vdt"}, {"map", {{"preset", "spectral"}}},
                                        {"view", {{"az", 30}, {"el", 15}}}});
  ASSERT_EQ(vs, 202) << vj.dump();
  const json vend = Wait(vj["job"], 60);
  ASSERT_EQ(vend["state"], "done") << vend.dump();
  const ViewBasis at_angle = BasisFromAngles(30, 15);
  EXPECT_EQ(vend["result"]["equal"], true) << vend.dump();
  EXPECT_EQ(BasisOf(vend["result"]["basis"]), at_angle);
  EXPECT_EQ(BasisOf(vend["result"]["software"]["basis"]), at_angle);
  EXPECT_EQ(BasisOf(vend["result"]["rtl"]["basis"]), at_angle);
  const ViewGeometry geo(scene_.vol, at_angle, BBox::Whole(scene_.vol));
  EXPECT_EQ(vend["result"]["pixels"], geo.pixels());
  EXPECT_GT(vend["result"]["rtl"]["samples_inside"].get<uint64_t>(), 0u);
  // Maximum quality has nothing to compare.
  auto [ms, mj] = Post("/api/compare", {{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}},
                                        {"quality", "maximum"}});
  ASSERT_EQ(ms, 202);
  const json mend = Wait(mj["job"]);
  EXPECT_EQ(mend["result"]["available"], false);
}

TEST_F(ServerTest, SurvivesABurstOfConcurrentMalformedRequests) {
  const unsigned seed = scene_.seed;
  // Warm up (thread pool, caches) before the baseline is taken.
  RenderDone({{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}}});
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const int fds0 = OpenFds();
  const long rss0 = RssKiB();

  std::atomic<int> answered{0}, server_errors{0};
  auto worker = [&](int t) {
    std::mt19937 rng(seed + static_cast<unsigned>(t));
    for (int i = 0; i < 25; ++i) {
      const int kind = static_cast<int>(rng() % 10);
      std::string garbage(static_cast<size_t>(rng() % 2000), '\0');
      for (char& c : garbage) c = static_cast<char>(rng());
      if (kind == 0) {
        RawExchange(port_, garbage, rng() % 2, 1);
      } else if (kind == 1) {
        // Claims a huge body, sends a little, hangs up.
        RawExchange(port_,
                    "POST /api/render HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
                    "application/json\r\nContent-Length: 99999999999\r\n\r\n{\"vol",
                    true);
      } else if (kind == 2) {
        RawExchange(port_, "GET /" + std::string(20000, 'a') + " HTTP/1.1\r\n\r\n", true);
      } else if (kind == 3) {
        std::string h = "GET /api/info HTTP/1.1\r\n";
        for (int k = 0; k < 300; ++k) h += "X-" + std::to_string(k) + ": " + garbage.substr(0, 40) + "\r\n";
        RawExchange(port_, h + "\r\n", true);
      } else {
        httplib::Client c("127.0.0.1", port_);
        c.set_read_timeout(10, 0);
        auto record = [&](const httplib::Result& r) {
          if (!r) return;
          ++answered;
          if (r->status >= 500) {
            ++server_errors;
            std::printf("kind %d: %d %s\n", kind, r->status, r->body.substr(0, 200).c_str());
          }
        };
        if (kind == 4) {
          record(c.Post("/api/render", garbage, "application/json"));
        } else if (kind == 5) {
          record(c.Post("/api/render", std::string(5u << 20, '{'), "application/json"));
        } else if (kind == 6) {
          std::string q;
          for (unsigned char ch : garbage.substr(0, 64)) {
            char hex[4];
            std::snprintf(hex, sizeof hex, "%%%02X", ch);
            q += hex;
          }
          record(c.Get(("/api/volume?path=" + q).c_str()));
        } else if (kind == 7) {
          record(c.Post("/api/render",
                        json({{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}},
                              {"bits", static_cast<int>(rng() % 40)},
                              {"dir", std::vector<std::string>{"+x", "-y", "+q"}[rng() % 3]}}).dump(),
                        "application/json"));
        } else if (kind == 8) {
          record(c.Get(("/api/job?id=" + std::to_string(rng() % 50)).c_str()));  // not ids: 400
        } else {
          record(c.Post("/api/map",
                        json({{"bits", 8}, {"map", {{"path", "../../etc/passwd"}}}}).dump(),
                        "application/json"));
        }
      }
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (int t = 0; t < 16; ++t) threads.emplace_back(worker, t);
  for (auto& t : threads) t.join();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("burst: 400 requests in %.2f s, %d answered over HTTP\n", secs, answered.load());
  EXPECT_GT(answered.load(), 100);
  EXPECT_EQ(server_errors.load(), 0);

  // Still correct afterwards.
  const json done = RenderDone({{"volume", "vol.vdt"}, {"map", {{"preset", "gray"}}},
                                {"dir", "+x"}});
  ASSERT_EQ(done["state"], "done");
  RenderParams p;
  p.dir = ParseDirection("+x", "dir");
  EXPECT_EQ(Accum(done["id"].get<std::string>()).data,
            MakeSoftwareRenderer()->Render(scene_.vol, PresetMap("gray", 8), p).accum.data);
  // Every job the burst started has ended; none is held beyond the limit.
  for (int i = 0; i < 300 && server_->running_jobs() > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(server_->running_jobs(), 0);
  EXPECT_LE(server_->kept_jobs(), ServerOptions{}.max_kept_jobs);
  // Connections are closed again (keep-alive ones time out within 2 s).
  int fds = OpenFds();
  for (int i = 0; i < 60 && fds > fds0 + 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    fds = OpenFds();
  }
  EXPECT_LE(fds, fds0 + 2) << "file descriptors before " << fds0 << ", after " << fds;
  const long rss = RssKiB();
  EXPECT_LT(rss - rss0, 200 * 1024) << "RSS grew from " << rss0 << " to " << rss << " KiB";
}

// Issue 15: the viewer opens any importable file, fits a map to it on open,
// shows its orientation, and draws spacing-true pictures.
TEST_F(ServerTest, OpensNrrdWithFittedMapOrientationAndSpacing) {
  std::string data(9 * 7 * 2, '\0');
  for (size_t i = 0; i < data.size(); ++i) data[i] = char(i % 9 < 4 ? 20 : 220);
  {
    std::ofstream f(scene_.root.File("aniso.nrrd"), std::ios::binary);
    f << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 9 7 2\nencoding: raw\n"
         "space: left-posterior-superior\n"
         "space directions: (-1,0,0) (0,-3,0) (0,0,1)\n\n"
      << data;
  }
  auto [fs_, files] = Get("/api/files");
  bool listed = false;
  for (const json& v : files["volumes"]) listed = listed || v["path"] == "aniso.nrrd";
  EXPECT_TRUE(listed) << files.dump();
  auto [status, info] = Get("/api/volume?path=aniso.nrrd");
  ASSERT_EQ(status, 200) << info.dump();
  EXPECT_EQ(info["fit"]["orientation"]["codes"], "RAS");  // LPS -x, -y: RAS
  EXPECT_EQ(info["fit"]["orientation"]["oblique"], false);
  EXPECT_EQ(info["fit"]["auto_window"]["lo"], 20);
  EXPECT_EQ(info["fit"]["auto_window"]["hi"], 220);
  EXPECT_EQ(info["spacing"], json({1.0, 3.0, 1.0}));
  // The fitted map: gray over 20:220; the picture is 9 x 21 (y spacing 3).
  const json body = {{"volume", "aniso.nrrd"},
                     {"map", {{"preset", "gray"}, {"window", {20, 220}}}}};
  const json done = RenderDone(body);
  EXPECT_EQ(done["result"]["width"], 9);
  EXPECT_EQ(done["result"]["height"], 7);
  EXPECT_EQ(done["result"]["image_width"], 9);
  EXPECT_EQ(done["result"]["image_height"], 21);
  const AccumImage a = Accum(done["id"].get<std::string>());
  ASSERT_EQ(a.width, 9u);
  EXPECT_EQ(a.at(1, 3).a, 0u);  // value 20: at LO, transparent
  EXPECT_GT(a.at(6, 3).a, 0u);  // value 220: shown
  json flat = body;
  flat["aspect"] = false;
  EXPECT_EQ(RenderDone(flat)["result"]["image_height"], 7);
  auto [bad, err] = Post("/api/render", {{"volume", "aniso.nrrd"},
                                         {"map", {{"preset", "gray"}, {"window", {20, 300}}}}});
  EXPECT_EQ(bad, 400) << err.dump();
  EXPECT_NE(err.dump().find("map.window"), std::string::npos) << err.dump();
}

}  // namespace
}  // namespace vrc::host
