// SPDX-License-Identifier: MIT
// The shading options as every front end takes them (host/core/shade_options.h):
// --light, --material, the gradient-opacity presets and CSV, the checks of
// --mode against the rest, the light's direction in the view's frame, and
// the ShadeSetup's spacing.
#include "host/core/shade_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "host/core/error.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

// Runs f, which must throw E; returns the message.
template <typename E, typename F>
std::string Thrown(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw another type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

bool Has(const std::string& s, const std::string& needle) {
  return s.find(needle) != std::string::npos;
}

TEST(ShadeOptions, LightIsTwoFiniteNumbers) {
  const auto l = ParseLight("-90,12.5");
  EXPECT_EQ(l[0], -90);
  EXPECT_EQ(l[1], 12.5);
  for (const char* bad : {"", "1", "1,2,3", "nan,0", "0,inf", "x,1", "1,", ",1", "1e999,0"}) {
    const std::string m = Thrown<UsageError>([&] { ParseLight(bad); });
    EXPECT_TRUE(Has(m, "--light '" + std::string(bad) + "'")) << bad << ": " << m;
  }
}

TEST(ShadeOptions, MaterialRanges) {
  const Material m = ParseMaterial("0,1,0.5,128");
  EXPECT_EQ(m.ka, 0);
  EXPECT_EQ(m.kd, 1);
  EXPECT_EQ(m.ks, 0.5);
  EXPECT_EQ(m.p, 128);
  EXPECT_EQ(ParseMaterial("0.1,0.2,0.3,1").p, 1);
  EXPECT_EQ(MaterialText(Material{}), "0.2,0.7,0.3,20");
  const struct {
    const char* text;
    const char* why;
  } bad[] = {{"1.5,0.7,0.3,20", "ka 1.5"}, {"0.2,-0.1,0.3,20", "kd -0.1"},
             {"0.2,0.7,1.01,20", "ks 1.01"}, {"0.2,0.7,0.3,0.5", "p 0.5"},
             {"0.2,0.7,0.3,129", "p 129"},   {"0.2,0.7,0.3", "4 finite"},
             {"nan,0.7,0.3,20", "4 finite"},     {"0.2,0.7,0.3,20,1", "4 finite"}};
  for (const auto& b : bad) {
    const std::string msg = Thrown<UsageError>([&] { ParseMaterial(b.text); });
    EXPECT_TRUE(Has(msg, "--material '" + std::string(b.text) + "'")) << msg;
    EXPECT_TRUE(Has(msg, b.why)) << b.text << ": " << msg;
  }
}

TEST(ShadeOptions, PresetTables) {
  EXPECT_TRUE(GradientOpacityPreset("none").empty());
  const auto e = GradientOpacityPreset("edges");
  const auto s = GradientOpacityPreset("strong");
  const auto f = GradientOpacityPreset("soft");
  ASSERT_EQ(e.size(), 256u);
  ASSERT_EQ(s.size(), 256u);
  ASSERT_EQ(f.size(), 256u);
  // The tables docs/CLI.md gives.
  const int edges[][2] = {{0, 0}, {1, 4}, {10, 40}, {31, 124}, {32, 128}, {255, 128}};
  for (const auto& p : edges) EXPECT_EQ(e[p[0]], p[1]) << "edges M " << p[0];
  const int strong[][2] = {{0, 0}, {15, 0}, {16, 0}, {17, 2}, {40, 48}, {79, 126}, {80, 128},
                           {255, 128}};
  for (const auto& p : strong) EXPECT_EQ(s[p[0]], p[1]) << "strong M " << p[0];
  const int soft[][2] = {{0, 64}, {1, 66}, {31, 126}, {32, 128}, {200, 128}};
  for (const auto& p : soft) EXPECT_EQ(f[p[0]], p[1]) << "soft M " << p[0];
  for (int m = 1; m < 256; ++m) {  // each ramps up, never down
    EXPECT_GE(e[m], e[m - 1]);
    EXPECT_GE(s[m], s[m - 1]);
    EXPECT_GE(f[m], f[m - 1]);
  }
  const std::string msg = Thrown<UsageError>([] { GradientOpacityPreset("edge"); });
  EXPECT_TRUE(Has(msg, "--gradient-opacity 'edge'")) << msg;
  EXPECT_TRUE(Has(msg, "strong")) << msg;
}

class CsvTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = dir_.File(name);
    std::ofstream(p) << text;
    return p;
  }
  // Rows M,factor for every M, factor f(M).
  template <typename F>
  std::string Rows(F f, int skip = -1, int twice = -1) {
    std::string t;
    for (int m = 0; m < 256; ++m) {
      if (m == skip) continue;
      t += std::to_string(m) + "," + f(m) + "\n";
      if (m == twice) t += std::to_string(m) + "," + f(m) + "\n";
    }
    return t;
  }
  test::TempDir dir_;
};

TEST_F(CsvTest, FactorsRoundToTheNearest128th) {
  // Out of order, with a header, a comment and blank lines.
  std::string text = "# a table\nM,factor\n\n";
  for (int m = 255; m >= 0; --m) {
    const char* f = m == 0 ? "0" : m == 1 ? "0.5" : m == 2 ? "0.3" : m == 3 ? "0.00390625"
                  : m == 4 ? "0.0039" : m == 5 ? "1" : "0.75";
    text += std::to_string(m) + ", " + f + "\r\n";
  }
  const auto t = GradientOpacityTable(Write("go.csv", text));
  ASSERT_EQ(t.size(), 256u);
  EXPECT_EQ(t[0], 0);
  EXPECT_EQ(t[1], 64);
  EXPECT_EQ(t[2], 38);  // 38.4
  EXPECT_EQ(t[3], 1);   // 0.5 + 0.5: up
  EXPECT_EQ(t[4], 0);   // 0.4992
  EXPECT_EQ(t[5], 128);
  EXPECT_EQ(t[200], 96);
}

TEST_F(CsvTest, BadFilesNameTheFileLineAndValue) {
  const auto half = [](int) { return std::string("0.5"); };
  struct Bad {
    std::string text, needle;
  };
  const Bad bad[] = {
      {Rows(half, 17), "M 17: missing"},
      {Rows(half, -1, 40), ":42: M 40: repeats line 41"},
      {Rows([](int m) { return std::string(m == 9 ? "1.5" : "0.5"); }), ":10: factor 1.5"},
      {Rows([](int m) { return std::string(m == 9 ? "-0.01" : "0.5"); }), ":10: factor -0.01"},
      {Rows([](int m) { return std::string(m == 3 ? "abc" : "0.5"); }), ":4: factor 'abc'"},
      {Rows([](int m) { return std::string(m == 3 ? "nan" : "0.5"); }), ":4: factor 'nan'"},
      {"0,0.5,1\n", ":1: columns 3"},
      {"256,0.5\n", ":1: M '256'"},
      {"1.5,0.5\n", ":1: M '1.5'"},
      {"", "M 0: missing"},
  };
  int k = 0;
  for (const Bad& b : bad) {
    const std::string p = Write("bad" + std::to_string(k++) + ".csv", b.text);
    // A bad value of --gradient-opacity (exit 2): the option, the file.
    const std::string msg = Thrown<UsageError>([&] { GradientOpacityTable(p); });
    EXPECT_EQ(msg.rfind("--gradient-opacity: " + p, 0), 0u) << msg;
    // The loader itself says the same as a file error (exit 1 alone).
    EXPECT_EQ(Thrown<Error>([&] { LoadGradientOpacityCsv(p); }),
              msg.substr(std::string("--gradient-opacity: ").size()));
    EXPECT_TRUE(Has(msg, b.needle)) << b.needle << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  // A missing file is as bad a value, named.
  const std::string missing = dir_.File("none.csv");
  const std::string msg = Thrown<UsageError>([&] { GradientOpacityTable(missing); });
  EXPECT_EQ(msg.rfind("--gradient-opacity: " + missing, 0), 0u) << msg;
}

TEST(ShadeOptions, ModeExcludesShadingAndEarlyStops) {
  ShadeText t;
  EXPECT_EQ(ParseShadeRequest(t).mode, RenderMode::kComposite);
  EXPECT_FALSE(ParseShadeRequest(t).active());
  t.mode = "minip";
  EXPECT_EQ(ParseShadeRequest(t).mode, RenderMode::kMinip);
  t.mode = "MIP";
  EXPECT_TRUE(Has(Thrown<UsageError>([&] { ParseShadeRequest(t); }), "--mode 'MIP'"));
  t.mode = "mip";
  t.shade = true;
  EXPECT_TRUE(Has(Thrown<UsageError>([&] { ParseShadeRequest(t); }), "--shade: not with --mode mip"));
  t.shade = false;
  t.gradient_opacity = "edges";
  EXPECT_TRUE(Has(Thrown<UsageError>([&] { ParseShadeRequest(t); }),
                  "--gradient-opacity 'edges': not with --mode mip"));
  t.gradient_opacity.clear();
  t.ert_threshold = 0.9;
  EXPECT_TRUE(Has(Thrown<UsageError>([&] { ParseShadeRequest(t); }), "--ert-threshold 0.9"));
  t = ShadeText{};
  t.light = "10,20";
  EXPECT_TRUE(Has(Thrown<UsageError>([&] { ParseShadeRequest(t); }), "--light '10,20': needs --shade"));
  t.light.clear();
  t.two_sided = true;
  EXPECT_TRUE(Has(Thrown<UsageError>([&] { ParseShadeRequest(t); }), "--two-sided"));
  t.shade = true;
  t.light = "10,20";
  t.material = "0.1,0.2,0.3,4";
  t.gradient_opacity = "strong";
  const ShadeRequest r = ParseShadeRequest(t);
  EXPECT_TRUE(r.active());
  ASSERT_TRUE(r.light.has_value());
  EXPECT_EQ((*r.light)[1], 20);
  EXPECT_EQ(r.material.p, 4);
  EXPECT_TRUE(r.two_sided);
  EXPECT_EQ(r.fg, GradientOpacityPreset("strong"));
  // Gradient opacity alone shades nothing but is active.
  ShadeText g;
  g.gradient_opacity = "edges";
  EXPECT_TRUE(ParseShadeRequest(g).active());
  EXPECT_FALSE(ParseShadeRequest(g).shade);
}

void ExpectNear(const std::array<double, 3>& got, const std::array<double, 3>& want) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
}

TEST(ShadeOptions, LightDirectionIsMinusTheViewOfItsAngles) {
  const Vec3 up = {0, -1, 0};  // an unoriented volume's
  const double h = std::sqrt(0.5);
  ExpectNear(LightFromAngles(0, 0, up), {0, 0, -1});    // where --view 0,0 looks from
  ExpectNear(LightFromAngles(-90, 0, up), {1, 0, 0});   // from +x
  ExpectNear(LightFromAngles(90, 0, up), {-1, 0, 0});
  ExpectNear(LightFromAngles(-45, 0, up), {h, 0, -h});  // DATAPATH's anchor light
  ExpectNear(LightFromAngles(0, 90, up), {0, 1, 0});    // rays towards up: lit from below
  EXPECT_TRUE(Has(Thrown<UsageError>([&] { LightFromAngles(NAN, 0, up); }), "--light"));
}

TEST(ShadeOptions, SetupSpacingAndLightFollowTheView) {
  Volume vol(4, 4, 4, 8);
  vol.spacing = {2, 1, 1};
  ShadeText t;
  t.shade = true;
  t.light = "-90,0";
  const ShadeRequest r = ParseShadeRequest(t);
  ViewChoice angles;
  angles.kind = ViewChoice::Kind::kAngles;
  auto s = MakeShadeSetup(r, vol, angles, true);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->shade);
  EXPECT_EQ(s->spacing, (std::array<double, 3>{2, 1, 1}));
  ASSERT_TRUE(s->light.has_value());
  ExpectNear(*s->light, {1, 0, 0});
  EXPECT_EQ(MakeShadeSetup(r, vol, angles, false)->spacing, (std::array<double, 3>{1, 1, 1}));
  // An up of +x turns the light's frame: az -90 about +x.
  angles.up = Vec3{1, 0, 0};
  ExpectNear(*MakeShadeSetup(r, vol, angles, true)->light, {0, 1, 0});
  // --basis: voxel space, the up minus its V.
  ViewChoice basis;
  basis.kind = ViewChoice::Kind::kBasis;
  basis.basis.v = {0, 0, 65536};
  basis.basis.d = {0, -65536, 0};
  s = MakeShadeSetup(r, vol, basis, true);
  EXPECT_EQ(s->spacing, (std::array<double, 3>{1, 1, 1}));
  ExpectNear(*s->light, LightFromAngles(-90, 0, {0, 0, -1}));
  // A headlight: no direction of its own.
  ShadeText head;
  head.shade = true;
  EXPECT_FALSE(MakeShadeSetup(ParseShadeRequest(head), vol, ViewChoice{}, true)->light);
  // Nothing asked: no setup.
  EXPECT_EQ(MakeShadeSetup(ParseShadeRequest(ShadeText{}), vol, ViewChoice{}, true), nullptr);
}

}  // namespace
}  // namespace vrc::host
