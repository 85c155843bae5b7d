// SPDX-License-Identifier: MIT
// `vrc render --shade / --mode` end to end (docs/DATAPATH.md "Shading",
// docs/CLI.md): the accumulators are the software engine's with the
// ShadeSetup the options describe; a sphere lit from +x is bright on its +x
// side and dark on its -x side; --values-out holds each ray's extreme value;
// the JSON's fields; bad options and files refused in one line with nothing
// written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "host/core/map_table.h"
#include "host/core/shade_options.h"
#include "host/core/strings.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/view_world.h"
#include "host/core/volume.h"
#include "host/engines/renderer.h"
#include "tests/host/cli_util.h"
#include "tests/host/test_util.h"

namespace vrc::test {
namespace {

// A solid ball of value 200 in a 0 background (8 bits), and a map that
// makes it opaque white.
host::Volume Ball(uint32_t n, double radius) {
  host::Volume v(n, n, n, 8);
  const double c = (n - 1) / 2.0;
  for (uint32_t z = 0; z < n; ++z)
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x) {
        const double r = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
        v.at(x, y, z) = r <= radius ? 200 : 0;
      }
  return v;
}

host::MapTable OpaqueAbove(uint32_t threshold) {
  host::MapTable m(8);
  for (uint32_t i = 0; i < 256; ++i) {
    m.set_entry(i, i >= threshold ? host::PackEntry(255, 255, 255, 128) : 0);
  }
  return m;
}

class CliShade : public ::testing::Test {
 public:
  void SetUp() override {
    std::mt19937 rng(Seed());
    vol_ = RandomVolume(rng, 13, 11, 9, 8);
    map_ = RandomMap(rng, 8);
    host::SaveVdt(vol_, dir_.File("v.vdt"));
    host::SaveVmt(map_, dir_.File("m.vmt"));
  }
  std::string Render(const std::string& extra) {
    return "render " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt") + " " + extra;
  }
  std::vector<uint16_t> ReadRaw(const std::string& name, size_t n) {
    std::ifstream in(dir_.File(name), std::ios::binary);
    std::vector<uint16_t> got(n);
    in.read(reinterpret_cast<char*>(got.data()), static_cast<std::streamsize>(n * 2));
    EXPECT_EQ(in.gcount(), static_cast<std::streamsize>(n * 2)) << name;
    EXPECT_EQ(in.peek(), EOF) << name << ": longer than " << n << " values";
    return got;
  }
  void ExpectRefused(const std::string& args, const std::string& needle, int code = 2) {
    const int before = CountFiles(dir_.path());
    const CliResult r = RunVrc(args + " -o " + dir_.File("out.png") + " --accum-out " +
                                   dir_.File("out.raw"),
                               dir_.path());
    EXPECT_EQ(r.code, code) << args << ": " << r.err;
    EXPECT_TRUE(r.OneLineError()) << args << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(CountFiles(dir_.path()), before) << args;
  }
  // The shading the options ask for, as the command builds it.
  std::shared_ptr<const host::ShadeSetup> Setup(const host::ShadeText& t, const host::Volume& vol,
                                                const host::ViewChoice& req) {
    return host::MakeShadeSetup(host::ParseShadeRequest(t), vol, req, true);
  }
  TempDir dir_;
  host::Volume vol_;
  host::MapTable map_;
};

TEST_F(CliShade, AccumulatorsAreTheEnginesWithTheOptionsShading) {
  struct Case {
    std::string args;
    host::ShadeText t;
    bool view;
  };
  host::ShadeText lit;
  lit.shade = true;
  lit.light = "-60,25";
  host::ShadeText full = lit;
  full.material = "0.05,0.9,0.6,64";
  full.two_sided = true;
  full.gradient_opacity = "strong";
  host::ShadeText head;
  head.shade = true;
  host::ShadeText go;
  go.gradient_opacity = "edges";
  const Case cases[] = {
      {"--shade", head, false},
      {"--shade --light -60,25", lit, false},
      {"--shade --light -60,25 --material 0.05,0.9,0.6,64 --two-sided --gradient-opacity strong",
       full, false},
      {"--gradient-opacity edges", go, false},
      {"--shade --light -60,25", lit, true},
      {"--shade", head, true},
      {"--shade --light -60,25 --material 0.05,0.9,0.6,64 --two-sided --gradient-opacity strong",
       full, true},
  };
  auto engine = host::MakeSoftwareRenderer();
  int k = 0;
  for (const Case& c : cases) {
    const std::string raw = "a" + std::to_string(k++) + ".raw";
    const std::string view = c.view ? " --view 35,-20" : " --dir -y";
    const CliResult r =
        RunVrc(Render(c.args + view + " --bits 11 --rounding nearest --accum-out " + dir_.File(raw)),
               dir_.path());
    ASSERT_EQ(r.code, 0) << c.args << ": " << r.err;
    host::RenderParams p;
    host::ViewChoice req;
    if (c.view) {
      req = host::ParseViewRequest("35,-20", "", "", false, "+z", false);
      p.view = host::ResolveView(req, vol_, true);
    } else {
      p.dir = host::ParseDirection("-y", "--dir");
    }
    p.datapath = {11, host::Rounding::kNearest};
    p.shade = Setup(c.t, vol_, req);
    const host::RenderResult want = engine->Render(vol_, map_, p);
    EXPECT_EQ(ReadRaw(raw, want.accum.data.size()), want.accum.data) << c.args << view;
    // And the shading changed something: not the unshaded render.
    p.shade = nullptr;
    EXPECT_NE(engine->Render(vol_, map_, p).accum.data, want.accum.data) << c.args << view;
  }
}

// DATAPATH's "done when": a sphere lit from +x is bright on its +x side and
// dark on its -x side.
TEST_F(CliShade, ABallLitFromPlusXIsBrightThereAndDarkOpposite) {
  const uint32_t n = 33;
  host::SaveVdt(Ball(n, 12), dir_.File("ball.vdt"));
  host::SaveVmt(OpaqueAbove(100), dir_.File("ball.vmt"));
  const auto red = [&](const std::string& light, uint32_t x) {
    const std::string raw = dir_.File("ball" + light + ".raw");
    const CliResult r = RunVrc("render " + dir_.File("ball.vdt") + " --map " +
                                   dir_.File("ball.vmt") + " --dir +z --shade" +
                                   (light.empty() ? "" : " --light " + light) +
                                   " --accum-out " + raw,
                               dir_.path());
    EXPECT_EQ(r.code, 0) << r.err;
    std::ifstream in(raw, std::ios::binary);
    std::vector<uint16_t> a(n * n * 4);
    in.read(reinterpret_cast<char*>(a.data()), static_cast<std::streamsize>(a.size() * 2));
    const uint32_t y = n / 2;
    return static_cast<int>(a[(y * n + x) * 4]);  // Cr of pixel (x, y), 12 bits
  };
  const uint32_t plus = n / 2 + 8, minus = n / 2 - 8;
  // From +x: the +x side lit (diffuse and more), the -x side at ambient ka
  // = 0.2 of full white, 4095: 0.2 * 4095 = 819 (one-sided: Fd = Q(0.2) =
  // 26, 26/128 of 255 before compositing).
  const int lit = red("-90,0", plus), dark = red("-90,0", minus);
  EXPECT_GT(lit, 2500) << "lit side " << lit;
  EXPECT_LT(dark, 900) << "dark side " << dark;
  EXPECT_GT(dark, 700) << "ambient, not black: " << dark;
  // From -x the other way round; a headlight alike on both sides.
  EXPECT_GT(red("90,0", minus), 2500);
  EXPECT_LT(red("90,0", plus), 900);
  // (Within the direction index's quantisation: a cell takes a direction
  // on its edge to the upper side, so mirrored normals may fall in cells
  // not quite mirrored; 1.88 degrees at worst, some 4 of 128 in Fd.)
  EXPECT_NEAR(red("", plus), red("", minus), 160);
  EXPECT_GT(red("", plus), 2000);
}

TEST_F(CliShade, MipValuesAreEachRaysLargestSample) {
  for (const std::string mode : {"mip", "minip"}) {
    const bool max = mode == "mip";
    for (bool view : {false, true}) {
      const std::string raw = dir_.File(mode + (view ? "v" : "d") + ".raw");
      const CliResult r = RunVrc(Render("--mode " + mode + (view ? " --view 30,20" : " --dir +x") +
                                        " --bits 10 --values-out " + raw + " --accum-out " +
                                        dir_.File("acc.raw") + " --json"),
                                 dir_.path());
      ASSERT_EQ(r.code, 0) << mode << ": " << r.err;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_EQ(j["mode"], mode);
      EXPECT_EQ(j["shade"], false);
      const uint32_t w = j["width"], h = j["height"];
      const std::vector<uint16_t> m = ReadRaw(std::filesystem::path(raw).filename(), size_t{w} * h);
      const std::vector<uint16_t> acc = ReadRaw("acc.raw", size_t{w} * h * 4);
      host::RenderParams p;
      host::Datapath dp{10, host::Rounding::kTrunc};
      std::unique_ptr<host::ViewGeometry> geo;
      std::unique_ptr<host::ViewRays> rays;
      host::RayGeometry g(vol_, host::ParseDirection("+x", "--dir"), host::BBox::Whole(vol_));
      if (view) {
        geo = std::make_unique<host::ViewGeometry>(vol_, host::BasisFromAngles(30, 20),
                                                   host::BBox::Whole(vol_));
        rays = std::make_unique<host::ViewRays>(vol_, *geo, nullptr);
      }
      int rays_with_samples = 0;
      for (uint32_t v = 0; v < h; ++v) {
        for (uint32_t u = 0; u < w; ++u) {
          std::vector<uint16_t> s;
          if (view) {
            rays->Samples(u, v, &s);
          } else {
            const uint16_t* ray = vol_.data() + g.FirstSample(u, v);
            for (uint32_t i = 0; i < g.samples_per_ray(); ++i) s.push_back(ray[i * g.Step()]);
          }
          const uint16_t want =
              s.empty() ? 0 : max ? *std::max_element(s.begin(), s.end()) : *std::min_element(s.begin(), s.end());
          rays_with_samples += !s.empty();
          ASSERT_EQ(m[v * w + u], want) << mode << " view " << view << " pixel (" << u << ", " << v << ")";
          // The pixel: one sample of m's entry on a cleared ray.
          host::Accum a;
          if (!s.empty()) dp.Sample(a, map_.entry(want));
          const uint16_t* got = &acc[(v * w + u) * 4];
          EXPECT_EQ(host::Accum({got[0], got[1], got[2], got[3]}), a) << "pixel " << u << "," << v;
        }
      }
      EXPECT_GT(rays_with_samples, 50);
      // The header beside it.
      std::ifstream hdr(dir_.File(mode + (view ? "v" : "d") + ".nhdr"));
      std::stringstream text;
      text << hdr.rdbuf();
      EXPECT_NE(text.str().find("sizes: " + std::to_string(w) + " " + std::to_string(h)),
                std::string::npos)
          << text.str();
      EXPECT_NE(text.str().find("type: uint16"), std::string::npos) << text.str();
      EXPECT_NE(text.str().find("data file: " + std::filesystem::path(raw).filename().string()),
                std::string::npos)
          << text.str();
    }
  }
  // To standard output: the raw values alone.
  const CliResult r = RunVrc(Render("--mode mip --dir +z --values-out -"), dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.size(), size_t{13} * 11 * 2);
}

// Without --map a MIP's automatic map is the gray window made opaque, so a
// ray whose largest value lies above the window is white and fully opaque
// (A = ONE); a composite render keeps the gray preset's low opacity.
TEST_F(CliShade, MipWithoutAMapIsOpaque) {
  host::SaveVdt(Ball(17, 6), dir_.File("ball.vdt"));
  const std::string acc = dir_.File("acc.raw");
  CliResult r = RunVrc("render " + dir_.File("ball.vdt") + " --mode mip --dir +z --bits 12 "
                       "--accum-out " + acc, dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<uint16_t> a = ReadRaw("acc.raw", size_t{17} * 17 * 4);
  const uint16_t* centre = &a[(8 * 17 + 8) * 4];
  EXPECT_EQ(centre[3], 2048) << "A of the centre ray";
  EXPECT_GT(centre[0], 0);
  const uint16_t* corner = &a[0];
  EXPECT_EQ(corner[3], 0) << "a ray through the background only";
  r = RunVrc("render " + dir_.File("ball.vdt") + " --dir +z --bits 12 --accum-out " + acc,
             dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  a = ReadRaw("acc.raw", size_t{17} * 17 * 4);
  EXPECT_LT(a[(8 * 17 + 8) * 4 + 3], 2048) << "composite keeps the gray preset's opacity";
}

TEST_F(CliShade, JsonHasTheShadingFields) {
  CliResult r = RunVrc(Render("--shade --light -90,0 --two-sided --gradient-opacity soft --json"),
                       dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["schema"], 2);
  EXPECT_EQ(j["mode"], "composite");
  EXPECT_EQ(j["shade"], true);
  EXPECT_EQ(j["light"]["headlight"], false);
  EXPECT_EQ(j["light"]["az"], -90);
  EXPECT_EQ(j["light"]["el"], 0);
  EXPECT_NEAR(j["light"]["direction"][0].get<double>(), 1, 1e-12);
  EXPECT_NEAR(j["light"]["direction"][1].get<double>(), 0, 1e-12);
  EXPECT_NEAR(j["light"]["direction"][2].get<double>(), 0, 1e-12);
  EXPECT_EQ(j["material"]["ka"], 0.2);
  EXPECT_EQ(j["material"]["p"], 20);
  EXPECT_EQ(j["two_sided"], true);
  EXPECT_EQ(j["gradient_opacity"], "soft");
  // A headlight at --dir +x: the light is the viewer's direction, -x.
  r = RunVrc(Render("--shade --dir +x --material 0.1,0.5,0.25,8 --json"), dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["light"]["headlight"], true);
  EXPECT_TRUE(j["light"]["az"].is_null());
  EXPECT_EQ(j["light"]["direction"], (std::vector<double>{-1, 0, 0}));
  EXPECT_EQ(j["material"]["ks"], 0.25);
  EXPECT_EQ(j["two_sided"], false);
  // Nothing asked: the fields say so.
  r = RunVrc(Render("--json"), dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["shade"], false);
  EXPECT_TRUE(j["light"].is_null());
  EXPECT_TRUE(j["material"].is_null());
  EXPECT_EQ(j["gradient_opacity"], "none");
  EXPECT_EQ(j["mode"], "composite");
}

// --light AZ,EL is in the angles of --view: at the view's own angles (and
// up) the light sits at the camera, the headlight's direction.
TEST_F(CliShade, ALightAtTheViewsAnglesIsTheHeadlight) {
  for (const std::string view : {"--view 30,20", "--view -75,40 --up +z", "--view 120,-10 --up 1,1,0"}) {
    const std::string angles = view.substr(7, view.find(' ', 7) == std::string::npos
                                                  ? std::string::npos
                                                  : view.find(' ', 7) - 7);
    CliResult r = RunVrc(Render(view + " --shade --json"), dir_.path());
    ASSERT_EQ(r.code, 0) << view << ": " << r.err;
    const auto head = nlohmann::json::parse(r.out)["light"]["direction"];
    r = RunVrc(Render(view + " --shade --light " + angles + " --json"), dir_.path());
    ASSERT_EQ(r.code, 0) << view << ": " << r.err;
    const auto lit = nlohmann::json::parse(r.out)["light"]["direction"];
    for (int i = 0; i < 3; ++i) {
      // The viewer's direction is that of the Q16 basis: to its rounding.
      EXPECT_NEAR(lit[i].get<double>(), head[i].get<double>(), 1e-4) << view << " " << i;
    }
    // And the opposite angles light from behind.
    r = RunVrc(Render(view + " --shade --light " +
                      host::Num(std::stod(angles) + 180) + "," +
                      host::Num(-std::stod(angles.substr(angles.find(',') + 1))) + " --json"),
               dir_.path());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto back = nlohmann::json::parse(r.out)["light"]["direction"];
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i].get<double>(), -head[i].get<double>(), 1e-4);
  }
}

TEST_F(CliShade, BadOptionsAndFilesAreRefusedWithoutOutput) {
  ExpectRefused(Render("--shade --light nan,0"), "--light 'nan,0'");
  ExpectRefused(Render("--shade --light 30"), "--light '30'");
  ExpectRefused(Render("--light 30,0"), "needs --shade");
  ExpectRefused(Render("--two-sided"), "--two-sided");
  ExpectRefused(Render("--shade --material 0.2,0.7,0.3"), "--material");
  ExpectRefused(Render("--shade --material 0.2,0.7,1.3,20"), "ks 1.3");
  ExpectRefused(Render("--shade --material 0.2,0.7,0.3,200"), "p 200");
  ExpectRefused(Render("--gradient-opacity sharp"), "--gradient-opacity 'sharp'");
  ExpectRefused(Render("--mode max"), "--mode 'max'");
  ExpectRefused(Render("--mode mip --shade"), "--shade");
  ExpectRefused(Render("--mode minip --gradient-opacity edges"), "--gradient-opacity");
  ExpectRefused(Render("--mode mip --ert-threshold 0.9"), "--ert-threshold");
  ExpectRefused(Render("--values-out " + dir_.File("m.raw")), "--values-out");
  ExpectRefused(Render("--mode mip --values-out " + dir_.File("m.png")), "--values-out");
  ExpectRefused(Render("--mode mip --values-out " + dir_.path()), "--values-out");
  ExpectRefused(Render("--mode mip --values-out " + dir_.File("out.raw")), "same file");
  ExpectRefused(Render("--shade --engine rtl --core single --strict"), "--core improved");
  ExpectRefused(Render("--gradient-opacity edges --engine rtl --core interleaved --strict"),
                "--core improved");
  // A bad CSV is a bad value of the option (docs/DATAPATH.md "Bad input"):
  // exit 2, one line naming the option, the file, its line and the value.
  std::string rows;
  for (int m = 0; m < 256; ++m) rows += std::to_string(m) + "," + (m == 7 ? "1.25" : "1") + "\n";
  std::ofstream(dir_.File("go.csv")) << rows;
  ExpectRefused(Render("--gradient-opacity " + dir_.File("go.csv")),
                "--gradient-opacity: " + dir_.File("go.csv") + ":8: factor 1.25: must be in 0 .. 1");
  std::ofstream(dir_.File("short.csv")) << "0,1\n1,1\n";
  ExpectRefused(Render("--gradient-opacity " + dir_.File("short.csv")),
                "--gradient-opacity: " + dir_.File("short.csv") + ": M 2: missing");
  std::ofstream(dir_.File("neg.csv")) << "0,-0.5\n";
  ExpectRefused(Render("--gradient-opacity " + dir_.File("neg.csv")), "neg.csv:1: factor -0.5");
  // One that is not there, too; so on every command that takes the option.
  ExpectRefused(Render("--gradient-opacity " + dir_.File("none.csv")),
                "--gradient-opacity: " + dir_.File("none.csv"));
  for (const std::string& cmd :
       {"orbit " + dir_.File("v.vdt") + " --frames 2 -o " + dir_.File("o"),
        "compare " + dir_.File("v.vdt") + " --engine rtl --core improved"}) {
    const CliResult r = RunVrc(cmd + " --map " + dir_.File("m.vmt") + " --gradient-opacity " +
                                   dir_.File("go.csv"),
                               dir_.path());
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.err;
    EXPECT_TRUE(r.OneLineError()) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("--gradient-opacity: " + dir_.File("go.csv") + ":8: factor 1.25"),
              std::string::npos)
        << cmd << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_.File("o"))) << cmd;
  }
  // A good one is taken, and gives the preset's render when it is the preset.
  rows.clear();
  for (int m = 0; m < 256; ++m) rows += std::to_string(m) + "," + host::Num(std::min(1.0, m / 32.0)) + "\n";
  std::ofstream(dir_.File("edges.csv")) << rows;
  ASSERT_EQ(RunVrc(Render("--gradient-opacity " + dir_.File("edges.csv") + " --accum-out " +
                          dir_.File("c.raw")),
                   dir_.path())
                .code,
            0);
  ASSERT_EQ(RunVrc(Render("--gradient-opacity edges --accum-out " + dir_.File("p.raw")),
                   dir_.path())
                .code,
            0);
  EXPECT_EQ(ReadRaw("c.raw", 13 * 11 * 4), ReadRaw("p.raw", 13 * 11 * 4));
}

TEST_F(CliShade, CompareTakesTheModesAndNamesTheExtremeValue) {
  const std::string base = "compare " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt");
  CliResult r = RunVrc(base + " --mode mip", dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("identical: 143 pixels in 1 direction, B 12, trunc, mip"), std::string::npos)
      << r.out;
  r = RunVrc(base + " --mode minip --view 30,20 --json", dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["mode"], "minip");
  // A fault in a MIP ray: the pixel, both engines' m and its entry; no
  // samples to follow.
  r = RunVrc(base + " --mode mip --no-skip --inject-fault flip:a:3@5", dir_.path());
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("mip value m: rtl "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("one sample of its extreme value"), std::string::npos) << r.out;
  // The boards without a shading stage: refused, naming the core that has one.
  r = RunVrc(base + " --shade", dir_.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--core improved"), std::string::npos) << r.err;
  r = RunVrc(base + " --engine systemc --shade", dir_.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--core improved"), std::string::npos) << r.err;
  // The SystemC improved board shades and has the modes: identical.
  r = RunVrc(base + " --engine systemc --core improved --shade --light 60,20", dir_.path());
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("identical: 143 pixels"), std::string::npos) << r.out;
  r = RunVrc(base + " --engine systemc --core improved --mode minip --view 30,20", dir_.path());
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = RunVrc(base + " --engine systemc --mode mip", dir_.path());
  EXPECT_EQ(r.code, 0) << r.out << r.err;
}

TEST_F(CliShade, OrbitAndAnalyzeTakeTheShading) {
  // Orbit frame k is vrc render --view (360 k / N),EL with the same light.
  CliResult r = RunVrc("orbit " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt") +
                           " --frames 4 --el 15 --shade --light -60,25 --accum-dir " +
                           dir_.File("acc") + " -o " + dir_.File("frames") + " --json",
                       dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["frames"].size(), 4u);
  EXPECT_EQ(j["frames"][1]["shade"], true);
  r = RunVrc(Render("--view 90,15 --shade --light -60,25 --accum-out " + dir_.File("f1.raw")),
             dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const uint32_t w = j["frames"][1]["width"], h = j["frames"][1]["height"];
  EXPECT_EQ(ReadRaw("acc/frame_0001.raw", size_t{w} * h * 4), ReadRaw("f1.raw", size_t{w} * h * 4));
  // The light is fixed in the world, a headlight turns with the camera.
  EXPECT_EQ(j["frames"][0]["light"]["direction"], j["frames"][3]["light"]["direction"]);
  r = RunVrc("orbit " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt") +
                 " --frames 4 --shade -o " + dir_.File("frames2") + " --json",
             dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_NE(j["frames"][0]["light"]["direction"], j["frames"][1]["light"]["direction"]);
  // Analyze: every row's error is of a shaded render.
  r = RunVrc("analyze " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt") +
                 " --shade --min-bits 12 --max-bits 12 --json",
             dir_.path());
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["shade"], true);
  ASSERT_EQ(j["rows"].size(), 2u);
  const CliResult plain = RunVrc("analyze " + dir_.File("v.vdt") + " --map " + dir_.File("m.vmt") +
                                     " --min-bits 12 --max-bits 12 --json",
                                 dir_.path());
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_NE(nlohmann::json::parse(plain.out)["rows"][0]["er_percent"], j["rows"][0]["er_percent"]);
  EXPECT_LT(j["rows"][0]["er_percent"].get<double>(), 10.0);
}

}  // namespace
}  // namespace vrc::test
