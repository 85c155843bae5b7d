// SPDX-License-Identifier: MIT
// The systemc engine's ray-casting board (--engine systemc --core raycast,
// host/engines/systemc/systemc_rc_engine.h on sim/systemc/sc_board_rc.h):
// raw accumulators equal the software engine's at random oblique views
// (seed printed, VRC_SEED replays), every built width of 8, 12, 16, both
// roundings, skipping on and off, early termination exact, lossy and off;
// the frame's modelled time holds its clocks and its image's bus time; a
// frame's clocks are board time whatever the host does meanwhile; a second
// frame sends only the frame; what the core cannot render is refused before
// the board is touched; --dir renders with a box as the software engine's.
// The process has one SystemC hierarchy, so one board
// a width for all the tests: each starts with ResetSystemcRaycastBoards()
// (its first frame uploads everything), so that they pass in any order in
// one process (--gtest_shuffle), as each alone.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <array>
#include <fstream>
#include <memory>
#include <mutex>
#include <random>
#include <vector>
#include <string>

#include "host/core/error.h"
#include "host/core/shade.h"
#include "host/core/view.h"
#include "host/driver/pci_driver.h"
#include "host/driver/rc_driver.h"
#include "host/engines/renderer.h"
#include "host/engines/systemc/raycast_timing.h"
#include "host/engines/systemc/sc_session.h"
#include "host/engines/systemc/systemc_engine.h"
#include "host/engines/systemc/systemc_rc_engine.h"
#include "host/engines/systemc/tlm_device.h"
#include "tests/host/rc_util.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

bool Built(int bits) {
  for (int w : SystemcRaycastWidths()) {
    if (w == bits) return true;
  }
  return false;
}

// The PCI time of the image read back: bursts of 64 words, two a pixel.
double ImageBusSeconds(const RenderResult& r) {
  const BusTiming t = BusTiming::Improved1998();
  const uint64_t words = 2 * uint64_t{r.accum.width} * r.accum.height;
  const uint64_t full = words / 64, rest = words % 64;
  return full * t.pci.BurstSeconds(64) + (rest ? t.pci.BurstSeconds(rest) : 0.0);
}

// Every test starts as the process's first render would: the boards reset
// before their next frame, the driver knowing nothing of what they hold.
class ScRaycast : public ::testing::Test {
 protected:
  void SetUp() override { ResetSystemcRaycastBoards(); }
};

TEST_F(ScRaycast, RandomObliqueViewsGiveTheSoftwareEnginesAccumulators) {
  std::mt19937 rng(test::Seed());
  int frames = 0;
  auto sc = MakeSystemcRaycastRenderer();
  auto sw = MakeSoftwareRenderer();
  for (int bits : {8, 12, 16}) {
    if (!Built(bits)) continue;
    const Volume vol = test::RcBlobs(rng, 17 + rng() % 9, 14 + rng() % 9, 15 + rng() % 9, bits);
    const MapTable map = test::RcBlobMap(rng, bits);
    uint64_t visited_skip = 0, visited_brute = 0;
    for (int i = 0; i < 8; ++i) {
      RenderParams p;
      p.datapath = {bits, i % 2 ? Rounding::kNearest : Rounding::kTrunc};
      p.threads = 1;
      p.skip = (i / 2) % 2 == 0;
      // Termination: exact (skipping's A = ONE), lossy at a threshold, or off.
      p.ert_threshold = i % 4 == 3 ? 0.3 + 0.6 * (rng() % 100) / 100.0 : 0.0;
      const double az = -180.0 + (rng() % 36000) / 100.0, el = -89.0 + (rng() % 17800) / 100.0;
      p.view = BasisFromAngles(az, el);
      if (i == 5) {
        p.bbox.lo = {2, 1, 3};
        p.bbox.hi = {vol.nx() - 1, vol.ny() - 2, vol.nz()};
      }
      SCOPED_TRACE("B " + std::to_string(bits) + " view " + std::to_string(az) + "," +
                   std::to_string(el) + " skip " + std::to_string(p.skip) + " ert " +
                   std::to_string(p.ert_threshold) + " " + (i % 2 ? "nearest" : "trunc"));
      const RenderResult a = sc->Render(vol, map, p);
      const RenderResult b = sw->Render(vol, map, p);
      EXPECT_EQ(a.engine, "systemc");
      ASSERT_EQ(a.accum.width, b.accum.width);
      ASSERT_EQ(a.accum.height, b.accum.height);
      uint64_t lit = 0, diff = 0;
      for (size_t k = 0; k < a.accum.data.size(); ++k) {
        lit += a.accum.data[k] != 0;
        diff += a.accum.data[k] != b.accum.data[k];
      }
      EXPECT_EQ(diff, 0u);
      EXPECT_GT(lit, 0u) << "an empty picture checks nothing";
      EXPECT_EQ(a.stats.samples_total, b.stats.samples_total);
      EXPECT_LE(a.stats.samples_visited, a.stats.samples_total);
      // The frame's time: its clocks one after the other on the board, and
      // at least the image's bursts on the bus.
      EXPECT_EQ(a.stats.clock_hz, RaycastFpgaClock().hz);
      EXPECT_GE(a.stats.modeled_seconds, a.stats.cycles / a.stats.clock_hz);
      EXPECT_GT(a.stats.modeled_seconds, ImageBusSeconds(a));
      EXPECT_LT(a.stats.modeled_seconds, 1.0);
      ++frames;
      if (i == 2) {
        RenderParams q = p;
        q.skip = false;
        const RenderResult c = sc->Render(vol, map, q);
        q.skip = true;
        const RenderResult d = sc->Render(vol, map, q);
        EXPECT_EQ(c.accum.data, d.accum.data);
        visited_brute += c.stats.samples_visited;
        visited_skip += d.stats.samples_visited;
        EXPECT_EQ(c.stats.samples_visited, c.stats.samples_total);
        // Fewer samples composited; the model's time follows the RTL's clocks
        // (a skipped sample still takes its beat, and the non-blocking
        // cache's misses fall otherwise, so the clocks may go either way by
        // a few: not asserted).
        EXPECT_LT(d.stats.samples_visited, c.stats.samples_visited);
        EXPECT_GE(d.stats.modeled_seconds, d.stats.cycles / d.stats.clock_hz);
        EXPECT_GE(c.stats.modeled_seconds, c.stats.cycles / c.stats.clock_hz);
      }
    }
    EXPECT_LT(visited_skip, visited_brute) << "skipping and termination left nothing out";
  }
  if (frames == 0) GTEST_SKIP() << "no SystemC ray-casting board of 8, 12 or 16 bits built";
}

TEST_F(ScRaycast, TheSecondFrameSendsOnlyTheFrame) {
  if (!Built(12)) GTEST_SKIP() << "no 12-bit ray-casting board";
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RcBlobs(rng, 20, 18, 16, 12);
  const MapTable map = test::RcBlobMap(rng, 12);
  auto sc = MakeSystemcRaycastRenderer();
  RenderParams p;
  p.datapath = {12, Rounding::kTrunc};
  p.view = BasisFromAngles(35, 25);
  const RenderResult first = sc->Render(vol, map, p);
  const uint64_t bricks = uint64_t{10} * 9 * 8;
  EXPECT_EQ(first.stats.upload_writes, 1 + bricks * 4 + map.size() + rc::kOccWords);
  // The volume's bursts: 64 words each over PCI, at the least.
  const BusTiming t = BusTiming::Improved1998();
  EXPECT_GT(first.stats.upload_modeled_seconds,
            (bricks * 4 / 64) * t.pci.BurstSeconds(64));
  p.view = BasisFromAngles(-50, 10);
  const RenderResult second = sc->Render(vol, map, p);
  EXPECT_EQ(second.stats.upload_writes, 0u);
  EXPECT_EQ(second.stats.upload_modeled_seconds, 0.0);
  EXPECT_LE(second.stats.bus_writes, 9u + 4 + 1 + 3 + 1);
  EXPECT_GE(second.stats.bus_writes, 2u);
  const uint64_t pixels = uint64_t{second.accum.width} * second.accum.height;
  EXPECT_EQ(second.stats.bus_reads, 2 * pixels + 2);
  EXPECT_EQ(second.stats.bus_bytes, 4 * (second.stats.bus_writes + second.stats.bus_reads));
  const RenderResult sw = MakeSoftwareRenderer()->Render(vol, map, p);
  EXPECT_EQ(second.accum.data, sw.accum.data);
  std::printf("frame: %llu writes, %llu reads, %llu bytes, %llu clocks, %.3f ms at %.2f MHz; "
              "upload of the first %llu writes, %.3f ms\n",
              static_cast<unsigned long long>(second.stats.bus_writes),
              static_cast<unsigned long long>(second.stats.bus_reads),
              static_cast<unsigned long long>(second.stats.bus_bytes),
              static_cast<unsigned long long>(second.stats.cycles),
              1e3 * second.stats.modeled_seconds, second.stats.clock_hz / 1e6,
              static_cast<unsigned long long>(first.stats.upload_writes),
              1e3 * first.stats.upload_modeled_seconds);
}

// START, then the host away for `gap` before it reads WAIT: the frame's
// CYCLES clocks run meanwhile, so WAIT ends CYCLES periods after START when
// the gap is shorter than the frame, and a read's bus time after the gap
// when it is longer.
TEST_F(ScRaycast, AFramesClocksAreBoardTimeWhateverTheHostDoes) {
  if (!Built(8)) GTEST_SKIP() << "no 8-bit ray-casting board";
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RcBlobs(rng, 16, 16, 16, 8);
  const MapTable map = test::RcBlobMap(rng, 8);
  std::lock_guard<std::mutex> lock(SystemcKernelMutex());
  RunInSystemc([&] {
    const ScRcBoard slot = ScRaycastBoard(8);
    ASSERT_NE(slot.board, nullptr);
    BusTiming timing = BusTiming::Improved1998();
    timing.board_clock_hz = slot.board->clock_hz();
    TlmDevice dev(*slot.socket, timing, *slot.board, true);
    PciDriver pci(dev);
    RcDriver drv(pci);
    drv.Probe(8);
    drv.UploadVolume(vol);
    drv.UploadTable(map);
    drv.UploadOccupancy(std::vector<uint16_t>(rc::kOccWords, 0));
    const ViewGeometry geo(vol, BasisFromAngles(40, 30), BBox::Whole(vol));
    const RcFrame frame = MakeRcFrame(geo, vol.dims(), {8, Rounding::kTrunc}, false, 129);
    drv.WriteFrame(frame);
    const double period = 1.0 / slot.board->clock_hz();
    double frame_s = 0;
    for (double part : {0.0, 0.5, 3.0}) {
      pci.Write(rc::kStart, 0);
      const sc_core::sc_time started = dev.Now();
      const double gap = part * frame_s;
      dev.StartNextAt(started + sc_core::sc_time(gap, sc_core::SC_SEC));
      const uint32_t status = pci.Read(rc::kWait);
      const double took = (dev.Now() - started).to_seconds();
      ASSERT_TRUE(status & rc::kStatusDone);
      const double clocks = pci.Read(rc::kCycles);
      if (part == 0) {
        frame_s = clocks * period;
        ASSERT_GT(clocks, 1000);
      }
      // The same frame (its refreshes may fall elsewhere).
      EXPECT_NEAR(clocks * period, frame_s, 0.01 * frame_s);
      if (part < 1) {
        // START's clocks begin within its write, before its bus time ends.
        EXPECT_NEAR(took, clocks * period, 6 * period) << "gap " << gap;
      } else {
        EXPECT_NEAR(took, gap + timing.pci.SingleReadSeconds(), 2e-12) << "gap " << gap;
      }
      std::printf("gap %.1f us: WAIT after %.1f us, the frame %.0f clocks (%.1f us)\n", 1e6 * gap,
                  1e6 * took, clocks, 1e6 * frame_s);
    }
    dev.Sync();
  });
}

// A --dir render with a box: the view of its axis basis over the box placed
// in the whole face, the software engine's --dir accumulators and values
// (test::RcDirBoxesMatchSoftware: all six directions, boxes touching the
// faces, a voxel thick, off-centre; skipping on and off, MIP and MinIP,
// shaded at B 12), B 8 and 12.
TEST_F(ScRaycast, DirRendersWithABoxGiveTheSoftwareEnginesDirAccumulators) {
  std::mt19937 rng(test::Seed());
  int frames = 0;
  for (int bits : {8, 12}) {
    if (!Built(bits)) continue;
    auto sc = MakeSystemcRaycastRenderer();
    test::RcDirBoxesMatchSoftware(*sc, rng, bits, &frames);
  }
  if (frames == 0) GTEST_SKIP() << "no SystemC ray-casting board of 8 or 12 bits built";
}

// Refused in one line (UsageError: exit 2) before the board is touched: its
// clocks stay where they were (0: the board is not even made).
void ExpectRefused(const Volume& vol, const MapTable& map, const RenderParams& p,
                   const std::string& part, bool usage = true) {
  const ScRcBoard slot = ScRaycastBoard(8);
  const uint64_t before = slot.board ? slot.board->cycles() : 0;
  try {
    MakeSystemcRaycastRenderer()->Render(vol, map, p);
    ADD_FAILURE() << "not refused: " << part;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(dynamic_cast<const UsageError*>(&e) != nullptr, usage) << m;
    EXPECT_NE(m.find(part), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  if (slot.board) {
    EXPECT_EQ(slot.board->cycles(), before) << part;
  }
}

TEST_F(ScRaycast, RefusesWhatTheBoardCannotRender) {
  std::mt19937 rng(7);
  const Volume vol = test::RcBlobs(rng, 12, 12, 12, 8);
  const MapTable map = test::RcBlobMap(rng, 8);
  // The board's clocks so far (other tests in this process may have used it).
  const ScRcBoard first = ScRaycastBoard(8);
  const uint64_t clocks0 = first.board ? first.board->cycles() : 0;
  RenderParams p;
  p.datapath = {8, Rounding::kTrunc};
  // A --dir with a box outside the volume: the contract's own check.
  p.bbox.lo = {1, 1, 1};
  p.bbox.hi = {11, 13, 12};
  ExpectRefused(vol, map, p, "--bbox 1:11,1:13,1:12: outside the volume or empty", false);
  p.bbox = BBox{};
  ViewBasis flat_basis;
  flat_basis.d = {65536, 65536, 0};
  p.view = flat_basis;
  ExpectRefused(vol, map, p, "lies in the plane of U and V", false);
  p.view = BasisFromAngles(10, 10);
  const Volume wide(257, 4, 4, 8);
  ExpectRefused(wide, map, p, "axis x is 257");
  const Volume deep(256, 256, 257, 8);
  ExpectRefused(deep, map, p, "the SDRAM has");
  const Volume flat(200, 200, 2, 8);
  p.view = BasisFromAngles(0, 0);
  ExpectRefused(flat, map, p, "40000 pixels");
  // MIP's values after the image: 170 x 170 fits the image but not both.
  const Volume mid(170, 170, 2, 8);
  p.mode = RenderMode::kMip;
  p.want_values = true;
  ExpectRefused(mid, map, p, "28900 pixels, the board's SRAM holds 26214 with the values");
  p.mode = RenderMode::kComposite;
  p.want_values = false;
  const ScRcBoard slot = ScRaycastBoard(8);
  ASSERT_NE(slot.board, nullptr);
  EXPECT_EQ(slot.board->cycles(), clocks0) << "the board was touched";
}

// Shading (the gradient computed on the board), gradient opacity, MIP and
// MinIP with their values: the same render flow as the rtl engine's, on the
// SystemC board, equal to the software engine's accumulators and values.
TEST_F(ScRaycast, ShadedAndMipFramesGiveTheSoftwareEnginesAccumulators) {
  std::mt19937 rng(test::Seed());
  int bits = 0;
  for (int b : {12, 8, 16}) {
    if (Built(b)) {
      bits = b;
      break;
    }
  }
  if (bits == 0) GTEST_SKIP() << "no SystemC ray-casting board of 8, 12 or 16 bits built";
  const Volume vol = test::RcBlobs(rng, 16, 14, 15, bits);
  const MapTable map = test::RcBlobMap(rng, bits);
  auto sc = MakeSystemcRaycastRenderer();
  auto sw = MakeSoftwareRenderer();
  for (int i = 0; i < 4; ++i) {
    RenderParams p;
    p.datapath = {bits, i % 2 ? Rounding::kNearest : Rounding::kTrunc};
    p.threads = 1;
    p.skip = i != 1;
    const double az = -180.0 + (rng() % 36000) / 100.0, el = -80.0 + (rng() % 16000) / 100.0;
    p.view = BasisFromAngles(az, el);
    if (i < 2) {
      auto shade = std::make_shared<ShadeSetup>();
      shade->shade = true;
      shade->two_sided = i == 1;
      shade->light = std::array<double, 3>{0.6, 0.0, -0.8};
      if (i == 0) shade->gradient_opacity.assign(kMagEntries, 90);
      p.shade = shade;
    } else {
      p.mode = i == 2 ? RenderMode::kMip : RenderMode::kMinip;
      p.want_values = true;
    }
    SCOPED_TRACE("frame " + std::to_string(i) + " B " + std::to_string(bits) + " view " +
                 std::to_string(az) + "," + std::to_string(el));
    const RenderResult a = sc->Render(vol, map, p);
    const RenderResult b = sw->Render(vol, map, p);
    ASSERT_EQ(a.accum.width, b.accum.width);
    ASSERT_EQ(a.accum.height, b.accum.height);
    uint64_t lit = 0;
    for (uint32_t v : a.accum.data) lit += v != 0;
    // (A MinIP of blobs on an empty background may well be empty: its
    // values are compared below.)
    if (p.mode != RenderMode::kMinip) {
      EXPECT_GT(lit, 0u) << "an empty picture checks nothing";
    }
    EXPECT_EQ(a.accum.data, b.accum.data);
    if (p.mode != RenderMode::kComposite) {
      ASSERT_FALSE(a.values.empty());
      EXPECT_EQ(a.values, b.values);
    }
    if (p.shade) {
      RenderParams plain = p;
      plain.shade = nullptr;
      EXPECT_NE(sw->Render(vol, map, plain).accum.data, a.accum.data) << "shading changed nothing";
    }
  }
}

// The Fmax the modelled frames run at: from a report of make fpga, the
// slower half at its best seed, or the whole; else none (the documented one).
TEST_F(ScRaycast, TheClockComesFromTheFpgaReport) {
  const std::string halves = R"({"builds": [
    {"design": "back", "part": "hx8k", "device": "iCE40HX8K-CT256",
     "seeds": [{"seed": 1, "fmax_mhz": 37.3}, {"seed": 2, "fmax_mhz": 38.06}]},
    {"design": "front", "part": "hx8k", "device": "iCE40HX8K-CT256",
     "seeds": [{"seed": 1, "fmax_mhz": 36.81}, {"seed": 2, "fmax_mhz": 36.26}]}]})";
  RaycastClock c = RaycastClockFromReport(halves, "r.json");
  EXPECT_DOUBLE_EQ(c.hz, 36.81e6);
  EXPECT_NE(c.source.find("front"), std::string::npos) << c.source;
  const std::string back_only = R"({"builds": [{"design": "back", "seeds": [{"fmax_mhz": 38}]}]})";
  EXPECT_EQ(RaycastClockFromReport(back_only, "r.json").hz, 0.0);
  EXPECT_EQ(RaycastClockFromReport("{not json", "r.json").hz, 0.0);
  const std::string whole = R"({"builds": [{"design": "whole", "device": "LFE5U-45F",
     "seeds": [{"fmax_mhz": 61.5}]}, {"design": "front", "seeds": [{"fmax_mhz": 36}]}]})";
  EXPECT_DOUBLE_EQ(RaycastClockFromReport(whole, "r.json").hz, 61.5e6);
  // A report named by VRC_FPGA_REPORT is the first place looked at.
  const std::string path = ::testing::TempDir() + "/vrc_fpga_report_" +
                           std::to_string(::getpid()) + ".json";
  {
    std::ofstream out(path);
    out << halves;
  }
  ::setenv("VRC_FPGA_REPORT", path.c_str(), 1);
  const RaycastClock read = RaycastFpgaClock();
  EXPECT_DOUBLE_EQ(read.hz, 36.81e6);
  EXPECT_EQ(read.source.rfind(path, 0), 0u) << read.source;
  ::unsetenv("VRC_FPGA_REPORT");
  std::remove(path.c_str());
  const RaycastClock now = RaycastFpgaClock();
  EXPECT_GT(now.hz, 1e6);
  EXPECT_FALSE(now.source.empty());
  std::printf("the pipeline's clock: %.2f MHz (%s)\n", now.hz / 1e6, now.source.c_str());
}

}  // namespace
}  // namespace vrc::host
