// SPDX-License-Identifier: MIT
// host/analysis/sample_shading: a ray's samples with what shading makes of
// each, against the contract's anchors (docs/DATAPATH.md "Shading") and,
// composited sample by sample, against the software engine's shaded render
// of the same pixel (along an axis and at a view, skipping on and off).
#include "host/analysis/sample_shading.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "host/core/error.h"
#include "host/core/shade_options.h"
#include "host/core/view.h"
#include "host/core/view_world.h"
#include "host/engines/renderer.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

std::shared_ptr<const ShadeSetup> Shading(bool two_sided, const std::string& go = "") {
  ShadeText t;
  t.shade = true;
  t.two_sided = two_sided;
  t.gradient_opacity = go;
  return MakeShadeSetup(ParseShadeRequest(t), Volume(1, 1, 1, 8), ViewChoice{}, true);
}

// The contract's gradient anchors: vol[x][y][z] = (7 x^2 + 13 y + 29 z) mod 60.
Volume AnchorVolume() {
  Volume v(4, 3, 2, 8);
  for (uint32_t z = 0; z < 2; ++z)
    for (uint32_t y = 0; y < 3; ++y)
      for (uint32_t x = 0; x < 4; ++x) v.at(x, y, z) = static_cast<uint16_t>((7 * x * x + 13 * y + 29 * z) % 60);
  return v;
}

TEST(SampleShading, AlongAnAxisEachSampleIsItsVoxel) {
  const Volume vol = AnchorVolume();
  MapTable map(8);
  for (uint32_t i = 0; i < 256; ++i) map.set_entry(i, PackEntry(200, 100, 50, 64));
  RenderParams p;
  p.dir = ParseDirection("+z", "--dir");
  p.shade = Shading(false);
  std::vector<SampleShade> s = RayShading(vol, map, p, 0, 0);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].value, 0);
  EXPECT_EQ(s[1].value, 29);
  EXPECT_EQ(s[0].gradient, (Gradient{7, 13, 29}));  // the anchor G(0,0,0)
  // L = 49: i = 56 * 64 div 49 = 73, j = 62 * 64 div 49 = 80.
  EXPECT_EQ(s[0].dir, 128u * 80 + 73);
  EXPECT_EQ(s[0].mag, 32u);  // isqrt(1059)
  EXPECT_EQ(s[0].fg, 128u);  // no gradient opacity
  s = RayShading(vol, map, p, 1, 1);
  EXPECT_EQ(s[0].gradient, (Gradient{28, 26, 29}));  // G(1,1,0)
  // -z: the ray runs from z = 1 down.
  p.dir = ParseDirection("-z", "--dir");
  s = RayShading(vol, map, p, 3, 2);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].gradient, (Gradient{35, 13, 29}));  // G(3,2,1)
  EXPECT_EQ(s[0].value, (63 + 26 + 29) % 60);
  EXPECT_THROW(RayShading(vol, map, p, 4, 0), Error);
}

TEST(SampleShading, ReflectanceAnchorsOfAHeadlight) {
  // vol = 5 z on 3 voxels: G = (0, 0, 5) at both ends, (0, 0, 10) inside;
  // 5 (2 - z): the opposite.
  Volume up(1, 1, 3, 8), down(1, 1, 3, 8);
  for (uint32_t z = 0; z < 3; ++z) {
    up.at(0, 0, z) = static_cast<uint16_t>(5 * z);
    down.at(0, 0, z) = static_cast<uint16_t>(5 * (2 - z));
  }
  MapTable map(8);
  for (uint32_t i = 0; i < 256; ++i) map.set_entry(i, PackEntry(100, 100, 100, 64));
  RenderParams p;
  p.dir = ParseDirection("+z", "--dir");
  p.shade = Shading(false);
  for (const SampleShade& s : RayShading(up, map, p, 0, 0)) {
    EXPECT_EQ(s.dir, 8256u);  // DATAPATH's anchor of (0, 0, 5)
    EXPECT_EQ(s.fd, 115u);
    EXPECT_EQ(s.fs, 38u);
  }
  EXPECT_EQ(RayShading(up, map, p, 0, 0)[1].mag, 10u);
  for (const SampleShade& s : RayShading(down, map, p, 0, 0)) {
    EXPECT_EQ(s.dir, 16383u);
    EXPECT_EQ(s.fd, 26u);  // facing away: ambient only
    EXPECT_EQ(s.fs, 0u);
    EXPECT_EQ(s.shaded, ShadeEntry(map.entry(s.value), 26, 0, 128, Rounding::kTrunc));
  }
  p.shade = Shading(true);
  for (const SampleShade& s : RayShading(down, map, p, 0, 0)) {
    EXPECT_EQ(s.fd, 115u);  // two-sided: lit from the side seen
    EXPECT_EQ(s.fs, 38u);
  }
  // Gradient opacity "edges": Fg = min(128, 4 M).
  p.shade = Shading(false, "edges");
  const std::vector<SampleShade> s = RayShading(up, map, p, 0, 0);
  EXPECT_EQ(s[0].fg, 20u);
  EXPECT_EQ(s[1].fg, 40u);
  EXPECT_EQ(s[1].shaded >> 24, (64u * 40) >> 7);
  // Unshaded: the identity factors, the entry itself.
  p.shade = nullptr;
  for (const SampleShade& x : RayShading(up, map, p, 0, 0)) {
    EXPECT_EQ(x.fd, 128u);
    EXPECT_EQ(x.fs, 0u);
    EXPECT_EQ(x.shaded, x.entry);
  }
}

// Composited sample by sample, the ray's shaded entries give the software
// engine's shaded accumulators: the samples are the render's, in its order.
TEST(SampleShading, CompositedTheyAreTheSoftwareEnginesPixels) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 14, 11, 9, 8);
  const MapTable map = test::RandomMap(rng, 8);
  auto engine = MakeSoftwareRenderer();
  int checked = 0;
  for (int view = 0; view < 2; ++view) {
    for (bool skip : {true, false}) {
      for (bool two : {false, true}) {
        RenderParams p;
        p.dir = ParseDirection(view ? "+z" : "-y", "--dir");
        if (view) p.view = ParseView("30,20", "--view");
        p.skip = skip;
        p.datapath.bits = 12;
        p.datapath.rounding = two ? Rounding::kNearest : Rounding::kTrunc;
        p.threads = 1;
        p.shade = Shading(two, two ? "soft" : "");
        const RenderResult r = engine->Render(vol, map, p);
        for (int k = 0; k < 40; ++k) {
          const uint32_t u = rng() % r.accum.width, v = rng() % r.accum.height;
          std::vector<SampleShade> s;
          try {
            s = RayShading(vol, map, p, u, v);
          } catch (const Error&) {
            continue;  // a pixel outside the box
          }
          Accum a;
          for (const SampleShade& x : s) p.datapath.Sample(a, x.shaded);
          EXPECT_EQ(a, r.accum.at(u, v)) << "view " << view << " skip " << skip << " pixel ("
                                         << u << ", " << v << ")";
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 200);
}

}  // namespace
}  // namespace vrc::host
