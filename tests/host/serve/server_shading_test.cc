// SPDX-License-Identifier: MIT
// The viewer's shading fields (issue 28, docs/SERVE.md): refused with the
// field and the value where `vrc render` refuses the option, accepted and
// carried into the render (the picture changes, the result says how it was
// shaded, the `cli` line names the options), and /api/info's lists.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "host/core/shade_options.h"
#include "host/engines/registry.h"
#include "host/serve/cache.h"
#include "tests/host/serve/server_fixture.h"

namespace vrc::host {
namespace {

// The scene's volume, gray, at an angle, software at 12 bits.
json Body(json extra = json::object()) {
  json b = {{"volume", "vol.vdt"},
            {"map", {{"preset", "gray"}}},
            {"engine", "software"},
            {"view", {{"az", 30}, {"el", -15}}}};
  for (auto it = extra.begin(); it != extra.end(); ++it)
    b[it.key()] = it.value();
  return b;
}

std::string Cli(const json& result) {
  std::string s;
  for (const json& a : result["cli"])
    s += (s.empty() ? "" : " ") + a.get<std::string>();
  return s;
}

TEST_F(ServerTest, ShadingFieldsOutOfRangeAreRefusedNamingFieldAndValue) {
  struct Case {
    json fields;
    std::string param, value, why;
    int status = 400;
  };
  const std::vector<Case> cases = {
      {{{"shade", "yes"}}, "shade", "\"yes\"", "expected true or false"},
      {{{"shade", true}, {"material", {{"ka", 2}}}},
       "material",
       "{\"ka\":2}",
       "ka 2 must be in 0 .. 1"},
      {{{"shade", true}, {"material", {{"kd", -0.5}}}},
       "material",
       "{\"kd\":-0.5}",
       "kd -0.5 must be in 0 .. 1"},
      {{{"shade", true}, {"material", {{"p", 0.5}}}},
       "material",
       "{\"p\":0.5}",
       "p 0.5 must be in 1 .. 128"},
      {{{"shade", true}, {"material", {{"p", 129}}}},
       "material",
       "{\"p\":129}",
       "p 129 must be in 1 .. 128"},
      {{{"shade", true}, {"material", {{"shine", 3}}}},
       "material.shine",
       "3",
       "unknown parameter"},
      {{{"shade", true}, {"material", {1, 2, 3, 4}}},
       "material",
       "[1,2,3,4]",
       "expected a JSON object"},
      {{{"shade", true}, {"light", {{"az", 10}}}}, "light.el", "", "required"},
      {{{"shade", true}, {"light", {{"az", "east"}, {"el", 0}}}},
       "light.az",
       "\"east\"",
       "expected a number"},
      {{{"light", {{"az", 10}, {"el", 20}}}},
       "light",
       "{\"az\":10,\"el\":20}",
       "needs shade"},
      {{{"material", {{"ka", 0.1}}}},
       "material",
       "{\"ka\":0.1}",
       "needs shade"},
      {{{"two_sided", true}}, "two_sided", "true", "needs shade"},
      {{{"mode", "max"}}, "mode", "max", "expected composite, mip or minip"},
      {{{"mode", "mip"}, {"shade", true}},
       "shade",
       "true",
       "not with mode mip"},
      {{{"mode", "minip"}, {"gradient_opacity", "edges"}},
       "gradient_opacity",
       "edges",
       "not with mode minip"},
      {{{"gradient_opacity", "fuzzy"}},
       "gradient_opacity",
       "fuzzy",
       "not a preset"},
      {{{"gradient_opacity", "../go.csv"}},
       "gradient_opacity",
       "../go.csv",
       ""},
      {{{"gradient_opacity", "none.csv"}},
       "gradient_opacity",
       "none.csv",
       "no such file",
       404},
      {{{"engine", "rtl"}, {"shade", true}},
       "shade",
       "true",
       "has no shading stage"},
      {{{"engine", "rtl"}, {"gradient_opacity", "soft"}},
       "gradient_opacity",
       "soft",
       "has no shading stage"},
  };
  for (const Case& c : cases) {
    auto [status, j] = Post("/api/render", Body(c.fields));
    EXPECT_EQ(status, c.status) << c.fields.dump() << " " << j.dump();
    EXPECT_EQ(j.value("param", ""), c.param)
        << c.fields.dump() << " " << j.dump();
    EXPECT_EQ(j.value("value", ""), c.value)
        << c.fields.dump() << " " << j.dump();
    const std::string error = j.value("error", "");
    EXPECT_EQ(error.rfind("parameter '" + c.param + "' ", 0), 0u) << error;
    EXPECT_NE(error.find(c.why), std::string::npos)
        << c.fields.dump() << " " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    // The viewer names its fields, never the command's options.
    EXPECT_EQ(error.find("--"), std::string::npos) << error;
  }
}

// A gradient-opacity CSV with a hole is refused with its line and value,
// named relative to the root; a whole one is taken and named in the cli.
TEST_F(ServerTest, GradientOpacityCsvUnderTheRoot) {
  {
    std::ofstream f(scene_.root.File("holes.csv"));
    f << "M,factor\n";
    for (int m = 0; m < 256; ++m) {
      if (m != 77) f << m << "," << (m < 40 ? 0.0 : 1.0) << "\n";
    }
  }
  auto [status, j] =
      Post("/api/render", Body({{"gradient_opacity", "holes.csv"}}));
  EXPECT_EQ(status, 400) << j.dump();
  EXPECT_EQ(j.value("param", ""), "gradient_opacity");
  const std::string error = j.value("error", "");
  EXPECT_NE(error.find("holes.csv: M 77: missing"), std::string::npos) << error;
  EXPECT_EQ(error.find(scene_.root.path()), std::string::npos) << error;
  {
    std::ofstream f(scene_.root.File("go.csv"));
    for (int m = 0; m < 256; ++m) f << m << "," << (m < 40 ? 0.0 : 1.0) << "\n";
  }
  const json done = RenderDone(Body({{"gradient_opacity", "go.csv"}}));
  EXPECT_EQ(done["result"]["gradient_opacity"], "go.csv") << done.dump();
  EXPECT_NE(Cli(done["result"]).find("--gradient-opacity go.csv"),
            std::string::npos)
      << Cli(done["result"]);
  const json plain = RenderDone(Body());
  EXPECT_NE(Accum(done["id"]).data, Accum(plain["id"]).data)
      << "opacity 0 below M = 40 leaves the picture as it was";
}

TEST_F(ServerTest, ShadingFieldsChangeThePictureAndAreReported) {
  const json plain = RenderDone(Body());
  const AccumImage unshaded = Accum(plain["id"]);
  EXPECT_EQ(plain["result"]["mode"], "composite") << plain["result"].dump();
  EXPECT_EQ(plain["result"]["shade"], false);
  EXPECT_EQ(Cli(plain["result"]).find("--shade"), std::string::npos);
  EXPECT_EQ(Cli(plain["result"]).find("--mode"), std::string::npos);

  // The headlight: the light is the viewer (the result's light direction is
  // minus the rays of the picture's frame, as far as the view's Q16 integers
  // D, which V is made of, hold them: 1 / 65536).
  const json head = RenderDone(Body({{"shade", true}}));
  const json& hr = head["result"];
  ASSERT_EQ(hr["shade"], true) << hr.dump();
  EXPECT_EQ(hr["light"]["headlight"], true);
  const AccumImage headlit = Accum(head["id"]);
  EXPECT_NE(headlit.data, unshaded.data);
  const json& d = hr["frame"]["d"];
  const double n =
      std::hypot(d[0].get<double>(), d[1].get<double>(), d[2].get<double>());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(hr["light"]["direction"][i].get<double>(),
                -d[i].get<double>() / n, 1e-4)
        << hr["light"].dump() << " frame " << hr["frame"].dump();
  }
  EXPECT_NE(Cli(hr).find("--shade"), std::string::npos) << Cli(hr);
  EXPECT_EQ(Cli(hr).find("--light"), std::string::npos) << Cli(hr);

  // A light, a material and two-sided: each named in the cli as typed, the
  // light where a camera at those angles would sit.
  const json lit = RenderDone(
      Body({{"shade", true},
            {"light", {{"az", 120.5}, {"el", 12.25}}},
            {"material", {{"ka", 0.1}, {"kd", 0.8}, {"ks", 0.45}, {"p", 33}}},
            {"two_sided", true}}));
  const json& lr = lit["result"];
  EXPECT_NE(
      Cli(lr).find(
          "--shade --light 120.5,12.25 --material 0.1,0.8,0.45,33 --two-sided"),
      std::string::npos)
      << Cli(lr);
  EXPECT_EQ(lr["light"]["az"], 120.5) << lr.dump();
  EXPECT_EQ(lr["light"]["el"], 12.25);
  const std::array<double, 3> want =
      LightFromAngles(120.5, 12.25, DefaultUp(scene_.vol));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(lr["light"]["direction"][i].get<double>(), want[i], 1e-12)
        << lr["light"].dump();
  }
  EXPECT_EQ(lr["material"],
            json({{"ka", 0.1}, {"kd", 0.8}, {"ks", 0.45}, {"p", 33}}));
  EXPECT_EQ(lr["two_sided"], true);
  EXPECT_NE(Accum(lit["id"]).data, headlit.data);

  // MIP and MinIP: another picture each, named by --mode.
  const json mip = RenderDone(Body({{"mode", "mip"}}));
  const json minip = RenderDone(Body({{"mode", "minip"}}));
  EXPECT_EQ(mip["result"]["mode"], "mip");
  EXPECT_NE(Cli(mip["result"]).find("--mode mip"), std::string::npos)
      << Cli(mip["result"]);
  EXPECT_NE(Cli(minip["result"]).find("--mode minip"), std::string::npos);
  EXPECT_NE(Accum(mip["id"]).data, unshaded.data);
  EXPECT_NE(Accum(mip["id"]).data, Accum(minip["id"]).data);
  // "composite" is the default, said by no option.
  const json composite = RenderDone(Body({{"mode", "composite"}}));
  EXPECT_EQ(Accum(composite["id"]).data, unshaded.data);
  EXPECT_EQ(Cli(composite["result"]), Cli(plain["result"]));
}

// The analysis of a shaded view sets shaded renders against the shaded
// double-precision one: other figures than the unshaded view's.
TEST_F(ServerTest, AnalysisOfAShadedView) {
  auto rows = [&](json extra) {
    json body = Body(std::move(extra));
    body["bits_from"] = 8;
    body["bits_to"] = 9;
    auto [status, j] = Post("/api/analysis", body);
    EXPECT_EQ(status, 202) << j.dump();
    const json done = Wait(j.value("job", ""), 60);
    EXPECT_EQ(done["state"], "done") << done.dump();
    return done["result"]["rows"];
  };
  const json plain = rows(json::object());
  const json shaded =
      rows({{"shade", true}, {"light", {{"az", 40}, {"el", 30}}}});
  ASSERT_EQ(plain.size(), 4u) << plain.dump();
  ASSERT_EQ(shaded.size(), 4u) << shaded.dump();
  EXPECT_NE(plain, shaded);
}

// The badge of a shaded view: compared on an RTL core with a shading stage
// when the build has one, else it says there is nothing to compare.
TEST_F(ServerTest, BadgeOfAShadedView) {
  auto [status, j] = Post("/api/compare", Body({{"shade", true}, {"light", {{"az", 30}, {"el", 10}}}}));
  ASSERT_EQ(status, 202) << j.dump();
  const json done = Wait(j.value("job", ""), 120);
  ASSERT_EQ(done["state"], "done") << done.dump();
  const json& r = done["result"];
  bool stage = false;
  for (const CoreInfo& c : FindEngine("rtl")->cores) stage = stage || EngineShades("rtl", c.name);
  if (stage) {
    EXPECT_EQ(r["available"], true) << r.dump();
    EXPECT_EQ(r["equal"], true) << r.dump();
    EXPECT_TRUE(EngineShades("rtl", r["rtl"]["core"].get<std::string>())) << r.dump();
  } else {
    EXPECT_EQ(r["available"], false) << r.dump();
    EXPECT_NE(r.value("message", "").find("has no shading stage"), std::string::npos) << r.dump();
  }
}

// The viewer keeps the last shaded volume's gradients (a dragged light
// renders one volume many times), within their byte bound.
TEST(VolumeCacheGradients, KeptForTheLastVolumeWithinTheBound) {
  Scene s;
  serve::VolumeCache cache(fs::canonical(s.root.path()), 2);
  const auto vol = cache.Get(fs::canonical(s.root.File("vol.vdt")).string());
  const auto deep = cache.Get(fs::canonical(s.root.File("sub/deep.vdt")).string());
  const uint64_t bytes = vol->size() * 12;
  EXPECT_EQ(cache.Gradients(vol, bytes - 1), nullptr);
  const auto g = cache.Gradients(vol, bytes);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(cache.Gradients(vol, bytes), g);  // kept, not rebuilt
  const GradientVolume want(*vol, 1);
  for (uint64_t i = 0; i < vol->size(); i += 97) EXPECT_EQ(g->At(i), want.At(i)) << i;
  const auto h = cache.Gradients(deep, uint64_t{1} << 30);
  ASSERT_NE(h, nullptr);
  EXPECT_NE(h, g);
  EXPECT_TRUE(h->Fits(*deep));
  EXPECT_NE(cache.Gradients(vol, bytes), g);  // the last volume's only
}

// The page builds its lists from /api/info: the modes, the presets, the
// default material, and which engines and cores shade.
TEST_F(ServerTest, InfoSaysWhatShades) {
  const auto [status, info] = Get("/api/info");
  ASSERT_EQ(status, 200);
  const json& s = info["shading"];
  EXPECT_EQ(s["modes"], json({"composite", "mip", "minip"})) << s.dump();
  EXPECT_EQ(s["gradient_opacity_presets"], json(GradientOpacityPresets()));
  const Material m;
  EXPECT_EQ(s["material"],
            json({{"ka", m.ka}, {"kd", m.kd}, {"ks", m.ks}, {"p", m.p}}));
  bool software = false;
  for (const json& e : info["engine_table"]) {
    ASSERT_TRUE(e.contains("shading")) << e.dump();
    if (e["name"] == "software") software = e["shading"].get<bool>();
    for (const json& c : e["cores"]) {
      ASSERT_TRUE(c.contains("shading")) << c.dump();
      // The 1998 core and the interleaved one have no shading stage.
      if (c["name"] == "single" || c["name"] == "interleaved") {
        EXPECT_FALSE(c["shading"]) << c.dump();
      }
    }
  }
  EXPECT_TRUE(software);
}

}  // namespace
}  // namespace vrc::host
