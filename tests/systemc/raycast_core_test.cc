// SPDX-License-Identifier: MIT
// The board's timing model of the wired ray-casting core
// (host/engines/systemc/raycast_timing.h, sim/systemc/sc_raycast.h) against
// the Verilated core itself (--engine rtl --core raycast, CYCLES) on the
// same frames: small volumes at oblique views, skipping on and off, MIP and
// MinIP, shaded, the model's bursts equal to the core's (BURSTS) and its
// clocks within kAgree (1 %) of the core's (seen: equal unshaded, up to
// 0.2 % more shaded; the model told the board's refresh phase at START).
// The earlier model (8 x 8 tiles stepped together, a cache that stalls on
// every miss) fails it by 20 to 30 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/core/view.h"
#include "host/core/volume_layout.h"
#include "host/driver/pci_driver.h"
#include "host/driver/rc_driver.h"
#include "host/engines/hardware/rc_render.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/board_device.h"
#include "host/engines/rtl/rtl_rc_engine.h"
#include "host/engines/systemc/raycast_timing.h"
#include "host/io/generate.h"
#include "sim/board_rc.h"
#include "sim/sdram/sdram_ctrl_model.h"
#include "tests/host/test_util.h"

namespace vrc::test {
namespace {

constexpr double kAgree = 0.01;
// The Verilated core's clock: vrc_rc_top's ClkPeriodPs, 7.5 ns, which sets
// its SDRAM controller's counts.
constexpr double kCoreHz = 1e12 / 7500;

struct Case {
  std::string name;
  host::Volume vol;
  host::MapTable map;
  double az = 0, el = 0;
  std::shared_ptr<const host::ShadeSetup> shade;  // null: unshaded
};

// RcSpeed's sphere (tests/host/engines/rtl/rc_rtl_test.cc): 12-bit, its map
// transparent below 1500, so rays leap to the ball and through it.
Case Sphere(uint32_t n, double az, double el) {
  Case c{"sphere" + std::to_string(n), host::Volume(n, n, n, 12), host::MapTable(12), az, el,
         nullptr};
  const double m = (n - 1) / 2.0;
  for (uint32_t z = 0; z < n; ++z) {
    for (uint32_t y = 0; y < n; ++y) {
      for (uint32_t x = 0; x < n; ++x) {
        const double r = std::sqrt((x - m) * (x - m) + (y - m) * (y - m) + (z - m) * (z - m));
        c.vol.at(x, y, z) = static_cast<uint16_t>(r < 0.45 * n ? 4095 * (1 - r / n) : 0);
      }
    }
  }
  for (uint32_t v = 0; v < c.map.size(); ++v) {
    c.map.set_entry(v, host::PackEntry(v >> 4, 255 - (v >> 4), 128, v < 1500 ? 0 : 2));
  }
  return c;
}

// Blobs, a third of the values transparent, the rest a random map (often
// opaque: rays stop early when skipping).
Case Blobs(std::mt19937& rng, uint32_t n, double az, double el) {
  host::BlobsOptions b;
  b.dims = {n, n + 3, n - 5};
  b.bits = 12;
  b.count = 6;
  b.seed = rng();
  Case c{"blobs" + std::to_string(n), host::GenerateBlobs(b), RandomMap(rng, 12), az, el,
         nullptr};
  for (uint32_t v = 0; v < c.map.size() / 3; ++v) {
    c.map.set_entry(v, c.map.entry(v) & 0x00ffffffu);
  }
  return c;
}

host::RenderParams Params(const Case& c, bool skip) {
  host::RenderParams p;
  p.datapath = {12, host::Rounding::kTrunc};
  p.view = host::BasisFromAngles(c.az, c.el);
  p.skip = skip;
  p.threads = 1;
  p.shade = c.shade;
  return p;
}

struct Measured {
  uint64_t rtl = 0, model = 0, blocking = 0, samples_rtl = 0, samples_model = 0;
  uint64_t bursts_rtl = 0, bursts_model = 0;
  uint64_t cells_model = 0;  // the cells it looks up (a stopped ray's until seen)
  // The words the model's host reads over the bus, and those the driver
  // reads of the frame (RcFrame::ImageWords: with MIP's values half a word a
  // pixel more).
  uint64_t bus_words_model = 0, image_words = 0;
};

// The edge of the frame at which the core's SDRAM controller can next issue
// a refresh's PRECHARGE ALL (SdramCtrlConfig::first_refresh_due: the edge of
// the first one when the controller is idle, and from which it takes no
// request): its counter runs every REFI clocks from the power-up's LOAD MODE
// REGISTER, so the board's phase at START is the model's to be told
// (RaycastBoardOptions::first_refresh_due). The frame's edge 0 (CYCLES'
// first count) is 3 board clocks after the write of START begins; the
// PRECHARGE ALL comes 2 edges after a multiple of REFI from the power-up
// counted so, seen in an FST trace of the checked model (a PRECHARGE ALL
// waiting for nothing but the counter, and the last request taken before
// it). Two edges early, the model refreshed before requests the core took
// first, its cells and stops came late: on some seeds a MIP frame read a
// few cells more or fewer than the core.
int64_t FirstRefreshDue(sim::Board& board, double refresh_ns) {
  const sim::RcTestPorts* ports = sim::RcPorts(board);
  sim::SdramCtrlConfig sc;
  sc.timing.tck_ns = 1e9 / kCoreHz;
  sc.refresh_ns = refresh_ns;
  const int64_t refi = sim::SdramCtrlModel(sc).refresh_interval();
  const int64_t since =
      static_cast<int64_t>(ports->start_cycle() - ports->sdram_ready_cycle()) + 3;
  const int64_t due = refi + 2 - since % refi;
  return due > refi ? due - refi : due;
}

const char* ModeTag(host::RenderMode mode) {
  return mode == host::RenderMode::kMip     ? " MIP"
         : mode == host::RenderMode::kMinip ? " MinIP"
                                            : "";
}

// values: with MIP / MinIP, the image's values as well (the writer's third
// word a pixel; no skipping then, DATAPATH "MIP and MinIP").
Measured Measure(const Case& c, bool skip, host::RenderMode mode = host::RenderMode::kComposite,
                 bool values = true) {
  host::RenderParams q = Params(c, skip);
  q.mode = mode;
  q.want_values = values;
  const host::RenderParams p = host::Validate(c.vol, c.map, q);
  // The core's own count of the frame's clocks (CYCLES: START to the last
  // pixel written), without the host's register writes and image read; the
  // frame as `--engine rtl --core raycast` plans it.
  const host::RcPlan plan = host::PlanRcFrame(c.vol, c.map, p);
  host::BoardDevice dev(sim::MakeBoardRc(12, sim::ModelFlavour::kRender));
  host::PciDriver pci(dev);
  host::RcDriver drv(pci);
  drv.Probe(12);
  drv.UploadVolume(c.vol);
  drv.UploadTable(c.map);
  drv.UploadOccupancy(plan.occ);
  if (plan.modes.reflect) drv.UploadReflectance(plan.tables.reflect);
  if (plan.modes.gradient_opacity) drv.UploadGradientOpacity(plan.tables.fg);
  drv.WriteFrame(plan.frame);
  drv.Run();
  host::RaycastBoardOptions o;
  o.clock_hz = kCoreHz;
  o.first_refresh_due = FirstRefreshDue(dev.board(), o.refresh_ns);
  const host::RaycastFrame f = host::ModelRaycastFrame(c.vol, c.map, p, o);
  o.blocking_tiles = true;
  const host::RaycastFrame old = host::ModelRaycastFrame(c.vol, c.map, p, o);
  Measured m;
  m.rtl = pci.Read(host::rc::kCycles);
  m.model = f.render_clocks;
  m.blocking = old.render_clocks;
  m.samples_rtl = pci.Read(host::rc::kSamples);
  m.bursts_rtl = pci.Read(host::rc::kBursts);
  m.samples_model = f.samples;
  m.bursts_model = f.bursts;
  m.cells_model = f.cells;
  m.bus_words_model = f.bus_words;
  m.image_words = plan.frame.ImageWords();
  std::printf("%s%s at %g,%g skip %d%s: the core %llu clocks, the model %llu (%+.2f %%), the "
              "blocking tile model %llu (%+.2f %%); samples %llu, %llu; bursts %llu, %llu; "
              "model cells %llu\n",
              c.name.c_str(), ModeTag(mode),
              c.az, c.el, skip,
              mode != host::RenderMode::kComposite && !values ? " no values" : "",
              static_cast<unsigned long long>(m.rtl),
              static_cast<unsigned long long>(m.model), 100.0 * (double(m.model) / m.rtl - 1),
              static_cast<unsigned long long>(m.blocking),
              100.0 * (double(m.blocking) / m.rtl - 1),
              static_cast<unsigned long long>(m.samples_rtl),
              static_cast<unsigned long long>(m.samples_model),
              static_cast<unsigned long long>(m.bursts_rtl),
              static_cast<unsigned long long>(f.bursts),
              static_cast<unsigned long long>(f.cells));
  return m;
}

std::vector<Case> Cases() {
  const unsigned seed = Seed();
  std::mt19937 rng(seed);
  std::vector<Case> cases;
  cases.push_back(Sphere(48, 30, 20));
  cases.push_back(Blobs(rng, 40, 35, 25));
  return cases;
}

TEST(RaycastCoreModel, ClocksWithinOnePercentOfTheVerilatedCore) {
  if (!host::RtlRaycastWidthAvailable(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  for (const Case& c : Cases()) {
    for (const bool skip : {false, true}) {
      SCOPED_TRACE(c.name + " skip " + std::to_string(skip));
      const Measured m = Measure(c, skip);
      EXPECT_EQ(m.samples_model, m.samples_rtl);
      // With early termination (skipping on) too: a stopped ray's cells
      // depend on time, and the model's are the core's.
      EXPECT_EQ(m.bursts_model, m.bursts_rtl);
      EXPECT_GT(m.rtl, m.samples_rtl);
      EXPECT_NEAR(double(m.model), double(m.rtl), kAgree * double(m.rtl));
      // The earlier model (tiles, a stalling cache) fails the same test:
      // on these frames it is 20 to 30 % off the core. (On the random
      // blobs with skipping its errors of both signs can cancel; there it
      // is printed, not held.)
      if (c.name.rfind("sphere", 0) == 0 || !skip) {
        EXPECT_GT(std::fabs(double(m.blocking) - double(m.rtl)), kAgree * double(m.rtl));
      }
    }
  }
}

// MIP stops a ray once m = 2^r - 1 (the core seeing it the clock after the
// sample's table clock): a sphere whose core reaches the top value.
TEST(RaycastCoreModel, MipStopsAsTheCoreDoes) {
  if (!host::RtlRaycastWidthAvailable(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  Case c = Sphere(40, 35, 25);
  for (uint32_t z = 14; z < 26; ++z) {
    for (uint32_t y = 14; y < 26; ++y) {
      for (uint32_t x = 14; x < 26; ++x) c.vol.at(x, y, z) = 4095;
    }
  }
  for (const bool skip : {false, true}) {
    SCOPED_TRACE("skip " + std::to_string(skip));
    const Measured m = Measure(c, skip, host::RenderMode::kMip, !skip);
    // SAMPLES on MIP: the samples the core read, a stopped ray's in flight too.
    EXPECT_EQ(m.cells_model, m.samples_rtl);
    EXPECT_LT(m.samples_model, m.samples_rtl);  // rays did stop
    EXPECT_EQ(m.bursts_model, m.bursts_rtl);
    EXPECT_NEAR(double(m.model), double(m.rtl), kAgree * double(m.rtl));
  }
}

// A ball as Sphere's with a few cubes at the mode's extreme inside it (MIP
// 2^r - 1; MinIP 0, the ball and its map turned upside down: its outside
// at the top, which MinIP's map skips), at random places, seen from a
// random view: many rays stop, at random depths.
Case StopCubes(std::mt19937& rng, host::RenderMode mode) {
  constexpr uint32_t kN = 36;
  std::uniform_real_distribution<double> az(0, 360), el(-70, 70);
  Case c = Sphere(kN, az(rng), el(rng));
  std::uniform_int_distribution<uint32_t> count(1, 3), size(2, 6), at(9, 22);
  for (uint32_t k = count(rng); k > 0; --k) {
    const uint32_t s = size(rng), x0 = at(rng), y0 = at(rng), z0 = at(rng);
    for (uint32_t z = z0; z < z0 + s; ++z) {
      for (uint32_t y = y0; y < y0 + s; ++y) {
        for (uint32_t x = x0; x < x0 + s; ++x) c.vol.at(x, y, z) = 4095;
      }
    }
  }
  if (mode == host::RenderMode::kMinip) {
    c.name = "inverted " + c.name;
    uint16_t* v = c.vol.data();
    for (uint64_t i = 0; i < c.vol.size(); ++i) v[i] = static_cast<uint16_t>(4095 - v[i]);
    const host::MapTable up = c.map;
    for (uint32_t v = 0; v < c.map.size(); ++v) c.map.set_entry(v, up.entry(4095 - v));
  }
  c.name += " with cubes";
  return c;
}

// The model's stopped rays look up the cells the core's do: on MIP and
// MinIP frames whose rays stop at random depths, its bursts equal the
// core's (BURSTS), skipping off and on, at random views.
TEST(RaycastCoreModel, MipAndMinipReadTheCoresBursts) {
  if (!host::RtlRaycastWidthAvailable(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  const unsigned seed = Seed();
  std::mt19937 rng(seed);
  int stopped = 0;  // frames with a stopped ray (the core read past a stop)
  for (int i = 0; i < 3; ++i) {
    for (const host::RenderMode mode : {host::RenderMode::kMip, host::RenderMode::kMinip}) {
      const Case c = StopCubes(rng, mode);
      // Skipping (by the mode's map) only without the values.
      for (const bool skip : {false, true}) {
        SCOPED_TRACE("seed " + std::to_string(seed) + " frame " + std::to_string(i) + " " +
                     c.name + " skip " + std::to_string(skip));
        const Measured m = Measure(c, skip, mode, !skip);
        EXPECT_EQ(m.cells_model, m.samples_rtl);
        stopped += m.samples_model < m.samples_rtl;
        EXPECT_EQ(m.bursts_model, m.bursts_rtl);
        EXPECT_NEAR(double(m.model), double(m.rtl), kAgree * double(m.rtl));
        // The image's read, and with the values (no skipping) theirs too.
        EXPECT_EQ(m.bus_words_model, m.image_words);
        EXPECT_GT(m.image_words, 0u);
      }
    }
  }
  EXPECT_GT(stopped, 0) << "seed " << seed;
}

// Shading: the gradient's 7 cells a sample through the one cache port, the
// value's and the gradient's pipelines, the reflectance map's second table
// read; early termination on the shaded entries. The sphere with the
// reflectance map, random blobs with it and gradient opacity as well.
TEST(RaycastCoreModel, ShadedFramesReadTheCoresBursts) {
  if (!host::RtlRaycastWidthAvailable(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  const unsigned seed = Seed();
  std::mt19937 rng(seed);
  auto lit = std::make_shared<host::ShadeSetup>();
  lit->shade = true;
  auto opaque_edges = std::make_shared<host::ShadeSetup>(*lit);
  for (uint32_t g = 0; g < 256; ++g) opaque_edges->gradient_opacity.push_back(g < 8 ? 0 : 128);
  Case sphere = Sphere(32, 30, 20);
  sphere.shade = lit;
  Case blobs = Blobs(rng, 32, 35, 25);
  blobs.shade = opaque_edges;
  for (const Case* c : {&sphere, &blobs}) {
    for (const bool skip : {false, true}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " shaded " + c->name + " skip " +
                   std::to_string(skip));
      const Measured m = Measure(*c, skip);
      EXPECT_EQ(m.samples_model, m.samples_rtl);
      if (!skip) {
        EXPECT_EQ(m.cells_model, 7 * m.samples_model);  // no early termination
      }
      EXPECT_EQ(m.bursts_model, m.bursts_rtl);
      EXPECT_NEAR(double(m.model), double(m.rtl), kAgree * double(m.rtl));
      EXPECT_GT(m.rtl, 7 * m.samples_rtl);  // at least 7 clocks a sample
    }
  }
}

}  // namespace
}  // namespace vrc::test
