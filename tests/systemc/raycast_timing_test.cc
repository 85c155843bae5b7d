// SPDX-License-Identifier: MIT
// The ray-casting board's timing model (sim/systemc/sc_raycast.h) and its
// host side (host/engines/systemc/raycast_timing.h): the samples it steps
// are host/core's, sample for sample; a hand-computed frame's clocks;
// more pipelines never slower; the breakdown adds up.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <vector>

#include "host/analysis/bench_raycast.h"
#include "host/core/datapath.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/engines/renderer.h"
#include "host/engines/systemc/raycast_timing.h"
#include "host/engines/systemc/systemc_engine.h"
#include "host/io/generate.h"
#include "sim/systemc/sc_raycast.h"
#include "tests/host/rc_util.h"
#include "tests/raycast/sdram_replay.h"
#include "tests/host/test_util.h"

namespace vrc::test {
namespace {

using host::RaycastBoardOptions;
using host::RaycastFrame;

// Blobs whose low values are transparent (so that skipping leaps) and whose
// high ones are often opaque (so that rays stop early).
struct Scene {
  host::Volume vol;
  host::MapTable map;
};

Scene MakeScene(std::mt19937& rng, uint32_t n) {
  host::BlobsOptions b;
  b.dims = {n, n + 3, n - 5};
  b.bits = 12;
  b.count = 6;
  b.seed = rng();
  Scene s{host::GenerateBlobs(b), RandomMap(rng, 12)};
  for (uint32_t v = 0; v < s.map.size() / 3; ++v) {
    s.map.set_entry(v, s.map.entry(v) & 0x00ffffffu);  // opacity 0
  }
  return s;
}

host::RenderParams ViewParams(double az, double el, bool skip, int bits) {
  host::RenderParams p;
  p.view = host::BasisFromAngles(az, el);
  p.skip = skip;
  p.datapath.bits = bits;
  p.threads = 1;
  return p;
}

// Each pixel's samples as host/core composites them (test::RcHostSamples).
std::vector<uint32_t> HostSamples(const Scene& s, const host::RenderParams& params) {
  return test::RcHostSamples(s.vol, s.map, params);
}

TEST(RaycastTiming, StepsExactlyHostCoresSamples) {
  const unsigned seed = Seed();
  std::mt19937 rng(seed);
  uint64_t stopped_views = 0, leapt_views = 0;
  for (int round = 0; round < 6; ++round) {
    const Scene s = MakeScene(rng, 24 + rng() % 12);
    const double az = static_cast<double>(rng() % 360), el = static_cast<double>(rng() % 170) - 85;
    for (const bool skip : {false, true}) {
      SCOPED_TRACE("view " + std::to_string(az) + "," + std::to_string(el) + " skip " +
                   std::to_string(skip));
      const host::RenderParams p = ViewParams(az, el, skip, 12);
      RaycastBoardOptions o;
      o.pipelines = 1 + round % 3;
      o.per_pixel_samples = true;
      const RaycastFrame f = host::ModelRaycastFrame(s.vol, s.map, p, o);
      const std::vector<uint32_t> want = HostSamples(s, p);
      ASSERT_EQ(f.pixel_samples.size(), want.size());
      uint64_t total = 0, differ = 0;
      for (size_t i = 0; i < want.size(); ++i) {
        total += want[i];
        if (f.pixel_samples[i] != want[i] && differ++ < 3) {
          ADD_FAILURE() << "pixel " << i << ": the model steps " << f.pixel_samples[i]
                        << " samples, host/core composites " << want[i];
        }
      }
      EXPECT_EQ(f.samples, total);
      // The software engine, looking every block up, visits the same.
      setenv("VRC_VIEW_LOOKUPS", "always", 1);
      const host::RenderResult sw = host::MakeSoftwareRenderer()->Render(s.vol, s.map, p);
      unsetenv("VRC_VIEW_LOOKUPS");
      EXPECT_EQ(f.samples, sw.stats.samples_visited);
      if (!skip) {
        EXPECT_EQ(f.leaps, 0u);
        EXPECT_EQ(f.samples_inside, sw.stats.samples_total);
      }
      if (f.samples < f.samples_inside && !skip) ++stopped_views;  // never: no ERT brute
      if (skip && f.leaps > 0) ++leapt_views;
      if (skip && f.samples + f.leaps < f.samples_inside) ++stopped_views;
    }
  }
  // The scenes exercise both: leaps, and rays that stop before their end.
  EXPECT_GT(leapt_views, 0u);
  EXPECT_GT(stopped_views, 0u);
}

// A source of hand-made tile work, to time against the arithmetic by hand.
class HandTiles : public sim::RcTileSource {
 public:
  explicit HandTiles(std::vector<std::vector<sim::RcOp>> t) : t_(std::move(t)) {}
  uint32_t tiles() const override { return static_cast<uint32_t>(t_.size()); }
  sim::RcTileCounts Walk(uint32_t tile, int, std::vector<sim::RcOp>* ops) override {
    *ops = t_[tile];
    sim::RcTileCounts k;
    k.pixels = 64;
    for (const sim::RcOp& op : *ops) k.samples += op.run + (op.bursts ? 1 : 0);
    return k;
  }

 private:
  std::vector<std::vector<sim::RcOp>> t_;
};

sim::RcOp Op(uint32_t run, std::vector<uint32_t> addrs = {}) {
  sim::RcOp op;
  op.run = run;
  op.bursts = static_cast<uint8_t>(addrs.size());
  for (size_t i = 0; i < addrs.size(); ++i) op.addr[i] = addrs[i];
  return op;
}

TEST(RaycastTiming, HandComputedTileAt100MHz) {
  // At 10 ns: tRCD 2, tRP 2, tRAS 4, tRC 6, CL 2; a read's data is back
  // CL + 8 edges after its READ. A cell that misses in slot t asks for its
  // first burst at t + 2; the next cell's slot is 3 after the last data
  // edge (as the cache's RTL, tests/raycast/cache_timing_test.cc).
  //  edges 0-3   tile setup; 4-13 ten samples that hit
  //  slot 14     a miss (bank 0, row 0, idle): asked and taken at 16,
  //              ACTIVE 17, READ 19 (tRCD), data back 29; next slot 32:
  //              stalled 29 + 2 - 14 = 17
  //  slot 32     a miss in the same row: taken 34, READ 35 (the data pins
  //              are free from 27), data 45, next slot 48: stalled 15
  //  48-52       five hits
  //  slot 53     a miss to row 1 of bank 0: taken 55, PRECHARGE 56 (tRAS
  //              from 17 and the burst from 35 are over), ACTIVE 58 (tRP),
  //              READ 60, data 70, next slot 73: stalled 19
  //  73-74       two hits: the tile ends at edge 75
  // The image: 64 pixels of 2 words, two DMA bursts of 64 words after the
  // tile, each 4 + 64 PCI clocks at 33.33 MHz (no host setup here): the
  // frame ends 0.75 us + 2 x 2.04 us = 4.83 us after it starts.
  HandTiles src({{Op(10), Op(0, {0}), Op(0, {8}), Op(5, {2048}), Op(2)}});
  sim::RcBoardConfig c;
  c.core = false;  // the earlier tile model, a miss stalling (ServeCacheMiss)
  c.clock_hz = 100e6;
  c.host_burst_overhead_s = 0;
  sim::RcFrameTiming t;
  host::RunInSystemc([&] { t = sim::RunRaycastFrame(c, src); });
  EXPECT_EQ(t.render_clocks, 75u);
  EXPECT_EQ(t.miss_stall, 17u + 15u + 19u);
  EXPECT_EQ(t.misses, 3u);
  EXPECT_EQ(t.bursts, 3u);
  EXPECT_EQ(t.sdram.row_hits, 1u);
  EXPECT_EQ(t.sdram.idle_bank, 1u);
  EXPECT_EQ(t.sdram.row_conflicts, 1u);
  EXPECT_EQ(t.bus_words, 128u);
  EXPECT_EQ(t.bus_bursts, 2u);
  EXPECT_NEAR(t.frame_seconds, 0.75e-6 + 2 * 68 / (100e6 / 3), 1e-12);
  // Busy, stalled and idle clocks add up to the pipeline's time.
  EXPECT_EQ(t.tile_setup + t.samples + t.miss_stall, t.render_clocks);
}

// MIP's values are read after the image, two a word: 32 words more for the
// 64 pixels, a third DMA burst of 4 + 32 PCI clocks after the two of the
// image (RcBoardConfig::tail_words).
TEST(RaycastTiming, TheValuesAreReadAfterTheImage) {
  HandTiles src({{Op(10), Op(0, {0}), Op(0, {8}), Op(5, {2048}), Op(2)}});
  sim::RcBoardConfig c;
  c.core = false;
  c.clock_hz = 100e6;
  c.host_burst_overhead_s = 0;
  c.tail_words = 32;
  sim::RcFrameTiming t;
  host::RunInSystemc([&] { t = sim::RunRaycastFrame(c, src); });
  EXPECT_EQ(t.render_clocks, 75u);
  EXPECT_EQ(t.bus_words, 160u);
  EXPECT_EQ(t.bus_bursts, 3u);
  EXPECT_NEAR(t.frame_seconds, 0.75e-6 + (2 * 68 + 36) / (100e6 / 3), 1e-12);
}

TEST(RaycastTiming, TwoPipelinesShareTheSdram) {
  // Two tiles, each a miss to its own bank: on one pipeline one after the
  // other; on two side by side, the second request queued behind the first
  // at the controller (taken when the first's READ goes) but overlapped.
  const std::vector<std::vector<sim::RcOp>> work = {{Op(3, {0}), Op(20)},
                                                    {Op(3, {512}), Op(20)}};
  sim::RcBoardConfig c;
  c.core = false;
  c.host_burst_overhead_s = 0;
  sim::RcFrameTiming one, two;
  HandTiles a(work), b(work);
  host::RunInSystemc([&] { one = sim::RunRaycastFrame(c, a); });
  c.pipelines = 2;
  host::RunInSystemc([&] { two = sim::RunRaycastFrame(c, b); });
  // One pipeline: setup 4, 3 hits, a miss in slot 7 (taken 9, ACTIVE 10,
  // READ 12, data 22, next slot 25), 20 hits: 45; the second tile the same
  // from 45 in another bank (taken 54, ACTIVE 55, READ 57, data 67, next
  // 70), 90 in all.
  EXPECT_EQ(one.render_clocks, 90u);
  // Two: both miss in slot 7; the first as above ends at 45; the second is
  // taken at 12 (the first's READ), ACTIVE 13 (tRRD from 10 is over), READ
  // 20 (the first's burst holds the data pins until then), data 30, next
  // slot 33, ends at 53: the ACTIVE hidden behind the other burst, the burst
  // itself not.
  EXPECT_EQ(two.render_clocks, 53u);
  EXPECT_EQ(two.idle, 8u);
  EXPECT_EQ(two.miss_stall, (22u + 2 - 7) + (30u + 2 - 7));
}

TEST(RaycastTiming, MorePipelinesAreNeverSlower) {
  const unsigned seed = Seed();
  std::mt19937 rng(seed);
  const Scene s = MakeScene(rng, 48);
  for (const auto& [az, el] : {std::pair<double, double>{35, 25}, {60, 40}}) {
    uint64_t last = 0;
    for (int n : {1, 2, 4}) {
      RaycastBoardOptions o;
      o.pipelines = n;
      const RaycastFrame f = host::ModelRaycastFrame(s.vol, s.map, ViewParams(az, el, true, 12), o);
      if (last) {
        EXPECT_LT(f.render_clocks, last) << n << " pipelines at " << az << "," << el;
      }
      last = f.render_clocks;
      // Every pipeline clock is accounted for.
      EXPECT_EQ(f.busy_samples + f.busy_leaps + f.loop_wait + f.tile_setup + f.miss_stall +
                    f.idle,
                f.render_clocks * static_cast<uint64_t>(n));
      EXPECT_GE(f.frame_clocks, f.render_clocks);
      EXPECT_GT(f.cells_missed, 0u);
      EXPECT_GE(f.reads_per_voxel, 1.0);
    }
  }
}

// A frame's SDRAM commands, four pipelines sharing the part, replayed into
// the chip model: its checker sees no violation of the datasheet.
TEST(RaycastTiming, AFramesSdramTrafficPassesTheChipsChecker) {
  const unsigned seed = Seed();
  std::mt19937 rng(seed);
  const Scene s = MakeScene(rng, 40);
  for (const double mhz : {100.0, 400.0 / 3}) {
    std::vector<sim::SdramCommand> log;
    RaycastBoardOptions o;
    o.pipelines = 4;
    o.clock_hz = mhz * 1e6;
    o.sdram_log = &log;
    const RaycastFrame f = host::ModelRaycastFrame(s.vol, s.map, ViewParams(35, 25, true, 12), o);
    uint64_t reads = 0;
    for (const sim::SdramCommand& c : log) reads += c.kind == sim::SdramCommand::kRead;
    EXPECT_EQ(reads, f.bursts);
    EXPECT_GT(f.refreshes, 0u);
    sim::SdramTiming t;
    t.tck_ns = 1e3 / mhz;
    EXPECT_EQ(Replay(t, 2, log, static_cast<int64_t>(f.frame_clocks)), "") << mhz << " MHz";
  }
}

// `vrc bench`'s rows, on a small phantom: every configuration, the
// what-if rows, and the comparison line.
TEST(RaycastTiming, BenchRowsOnASmallPhantom) {
  host::RaycastBenchOptions o;
  o.size = 40;
  const std::vector<host::BenchScene> scenes = host::RaycastScenes(o.size, "");
  ASSERT_EQ(scenes.size(), 2u);
  const std::vector<host::RaycastBenchRow> rows = host::RunRaycastBench(scenes, o);
  ASSERT_EQ(rows.size(), 2 * (2u * 3 + 3));
  for (const host::RaycastBenchRow& r : rows) {
    EXPECT_GT(r.frame.samples, 0u);
    EXPECT_LT(r.frame.samples, r.frame.samples_inside);  // the outer shell is skipped
    EXPECT_GT(r.frame.frame_seconds, 0);
  }
  // The board runs at the pipeline's Fmax on the iCE40, named in the text.
  EXPECT_EQ(rows[2].frame.clock_hz, host::RaycastFpgaClock().hz);
  // The 133 MHz row is faster than the same board at that clock.
  EXPECT_LT(rows[6].frame.render_seconds, rows[2].frame.render_seconds);
  EXPECT_EQ(rows[6].variant, "133 MHz");
  // The opaque inner shell stops rays early: fewer samples, a shorter frame.
  EXPECT_EQ(rows[9].scene, "shells40-opaque");
  EXPECT_LT(rows[9].frame.samples, rows[0].frame.samples);
  EXPECT_LT(rows[9].frame.render_clocks, rows[0].frame.render_clocks);
  const std::string text = host::RaycastBenchText(rows, o);
  EXPECT_NE(text.find("VolumePro 500, 30 frames/s"), std::string::npos);
  EXPECT_NE(text.find(o.clock_source), std::string::npos) << text;
  EXPECT_NE(text.find("x VolumePro 500's 33.3 ms"), std::string::npos) << text;
  EXPECT_NE(text.find("60,40  4 pipes"), std::string::npos) << text;
}

}  // namespace
}  // namespace vrc::test
