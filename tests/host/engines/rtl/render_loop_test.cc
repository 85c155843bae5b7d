// SPDX-License-Identifier: MIT
// The one hardware render loop (host/engines/hardware/render_loop.h) under both cores:
// the same statistics from the same loop (samples, flavour, lossy, the
// modeled time of the same bus model), and the cores' own bus traffic.
#include "host/engines/hardware/render_loop.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "host/core/error.h"
#include "host/io/generate.h"
#include "host/core/geometry.h"
#include "host/core/map_table.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"

namespace vrc::host {
namespace {

RenderResult RenderCore(const std::string& core, const Volume& vol,
                        const MapTable& map, const RenderParams& p) {
  RtlOptions o;
  o.core = core;
  return MakeRtlRenderer(o)->Render(vol, map, p);
}

TEST(RtlRenderLoop, BothCoresReportModeledSecondsAndTheSameSamples) {
  ASSERT_TRUE(RtlInterleavedWidthAvailable(12))
      << "no 12-bit interleaved model built";
  SphereOptions so;
  so.dims = {20, 18, 16};
  const Volume vol = GenerateSphere(so);
  const MapTable map = PresetMap("gray", 16);
  for (const bool skip : {false, true}) {
    for (const char* dir : {"+z", "-x"}) {
      RenderParams p;
      p.dir = ParseDirection(dir, "dir");
      p.skip = skip;
      p.threads = 2;
      p.ert_threshold = skip ? 0.9 : 0;
      const RenderResult single = RenderCore("single", vol, map, p);
      const RenderResult il = RenderCore("interleaved", vol, map, p);
      const std::string what = std::string(dir) + (skip ? " skip" : " brute");
      EXPECT_EQ(single.accum.data, il.accum.data) << what;
      for (const RenderResult* r : {&single, &il}) {
        const RenderStats& s = r->stats;
        EXPECT_EQ(r->engine, "rtl");
        EXPECT_EQ(s.samples_total, 20u * 18 * 16) << what;
        EXPECT_EQ(s.model_flavour, "render");
        EXPECT_EQ(s.lossy, skip) << what;
        EXPECT_GT(s.modeled_seconds, 0) << what;
        EXPECT_DOUBLE_EQ(s.modeled_seconds,
                         ModeledSeconds(s.bus_writes, s.bus_reads, s.cycles,
                                        s.samples_visited, p.dir.axis))
            << what;
        // Two boards, each with the 16-bit table uploaded: 2 x 65536 writes.
        EXPECT_GT(s.bus_writes, 2u * 65536 + s.samples_visited) << what;
      }
      // The interleaved core reads A at the single core's points: the same
      // samples go over the bus.
      EXPECT_EQ(single.stats.samples_visited, il.stats.samples_visited) << what;
      if (!skip) {
        EXPECT_EQ(single.stats.samples_visited, single.stats.samples_total);
      }
      if (skip) {
        EXPECT_LT(single.stats.samples_visited, single.stats.samples_total);
      }
    }
  }
}

TEST(RtlRenderLoop, ChecksComeBeforeAnyBoard) {
  SphereOptions so;
  so.dims = {8, 8, 8};
  const Volume vol = GenerateSphere(so);
  const MapTable map = PresetMap("gray", 16);
  RtlOptions o;
  o.core = "interleaved";
  o.trace_path = "x.vcd";
  try {
    MakeRtlRenderer(o)->Render(vol, map, RenderParams{});
    ADD_FAILURE() << "a .vcd trace on the interleaved core was accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "--trace x.vcd: the interleaved core traces to .fst only");
  }
  o.core = "single";
  o.trace_path = "x.txt";
  try {
    MakeRtlRenderer(o)->Render(vol, map, RenderParams{});
    ADD_FAILURE() << "a .txt trace was accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--trace x.txt: expected a .fst or .vcd file");
  }
  o.trace_path.clear();
  o.inject = true;
  o.fault = ParseFaultSpec("flip:a:12@3", "--inject-fault");
  try {
    MakeRtlRenderer(o)->Render(vol, map, RenderParams{});
    ADD_FAILURE() << "bit 12 of a 12-bit register was accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "--inject-fault flip:a:12@3: bit 12 outside the 12-bit "
                 "register (0..11)");
  }
}

}  // namespace
}  // namespace vrc::host
