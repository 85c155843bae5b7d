// SPDX-License-Identifier: MIT
// MIP and MinIP on the 1998 cores (docs/DATAPATH.md "MIP and MinIP"): the
// host reduces each ray to its m, the board composites that one value on a
// cleared ray; both cores give the software engine's accumulators (itself
// checked against a brute-force contract in shade_render_test.cc) and its
// values. Shading is refused on these cores, naming --core improved.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "host/core/error.h"
#include "host/core/view.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

std::unique_ptr<Renderer> Core(const std::string& core) {
  RtlOptions o;
  o.core = core;
  return MakeRtlRenderer(o);
}

TEST(RtlMip, BothCoresGiveTheSoftwareEnginesMip) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  const Volume vol = test::RandomVolume(rng, 13, 11, 9, 8);
  MapTable map = test::RandomMap(rng, 8);
  map.set_entry(0, PackEntry(9, 9, 9, 100));  // MinIP's m is often 0: visible
  auto software = MakeSoftwareRenderer();
  int checked = 0;
  for (int bits : {8, 12, 16}) {
    if (!RtlWidthAvailable(bits)) continue;
    for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
      for (RenderMode mode : {RenderMode::kMip, RenderMode::kMinip}) {
        for (int view = 0; view < 3; ++view) {
          RenderParams p;
          p.mode = mode;
          p.datapath = {bits, r};
          p.skip = rng() % 2;
          p.threads = 2;
          if (view == 0) p.dir = Direction{0, true};
          if (view == 1) p.bbox = BBox{{1, 2, 1}, {12, 10, 8}};  // +z with a box
          if (view == 2) p.view = BasisFromAngles(30, 20);      // corners without samples
          const RenderResult want = software->Render(vol, map, p);
          for (const char* core : {"single", "interleaved"}) {
            if (std::string(core) == "interleaved" && !RtlInterleavedWidthAvailable(bits)) {
              continue;
            }
            const RenderResult got = Core(core)->Render(vol, map, p);
            const std::string what = "seed " + std::to_string(seed) + " " + core + " B=" +
                                     std::to_string(bits) + " " + RoundingName(r) + " " +
                                     RenderModeName(mode) + " view " + std::to_string(view);
            ASSERT_EQ(got.accum.width, want.accum.width) << what;
            ASSERT_EQ(got.accum.height, want.accum.height) << what;
            EXPECT_EQ(got.accum.data, want.accum.data) << what;
            EXPECT_EQ(got.values, want.values) << what;
            EXPECT_EQ(got.stats.samples_total, want.stats.samples_total) << what;
            EXPECT_EQ(got.stats.view, view == 2) << what;
            // One value a ray went over the bus.
            EXPECT_GT(got.stats.bus_writes, got.stats.samples_visited) << what;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_GT(checked, 0) << "no RTL model built";
}

TEST(RtlMip, ShadingIsRefusedNamingTheImprovedCore) {
  const Volume vol(4, 4, 4, 8);
  const MapTable map(8);
  for (const char* core : {"single", "interleaved"}) {
    for (bool shade : {true, false}) {
      RenderParams p;
      auto s = std::make_shared<ShadeSetup>();
      s->shade = shade;
      if (!shade) s->gradient_opacity.assign(kMagEntries, 64);
      p.shade = s;
      try {
        Core(core)->Render(vol, map, p);
        ADD_FAILURE() << core << " rendered a shaded image";
      } catch (const UsageError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(shade ? "--shade" : "--gradient-opacity"), std::string::npos) << m;
        EXPECT_NE(m.find("--core improved"), std::string::npos) << m;
      }
    }
  }
}

TEST(RtlMip, AProbedRayIsCompositeOnly) {
  const Volume vol(4, 4, 4, 8);
  const MapTable map(8);
  RenderParams p;
  p.mode = RenderMode::kMinip;
  EXPECT_THROW(ProbeRay(vol, map, p, 1, 1, RtlOptions{}), UsageError);
  p.mode = RenderMode::kComposite;
  auto s = std::make_shared<ShadeSetup>();
  s->shade = true;
  p.shade = s;
  EXPECT_THROW(ProbeRay(vol, map, p, 1, 1, RtlOptions{}), UsageError);
  p.shade = nullptr;
  EXPECT_EQ(ProbeRay(vol, map, p, 1, 1, RtlOptions{}).size(), 4u);
}

}  // namespace
}  // namespace vrc::host
