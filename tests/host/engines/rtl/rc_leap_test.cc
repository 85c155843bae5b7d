// SPDX-License-Identifier: MIT
// The ray-casting core's leaps over empty blocks and MIP's early stop
// (docs/RAYCAST.md "Leaping over empty blocks", rtl/raycast/vrc_rc_raygen.sv
// leap_i): volumes whose 8^3 blocks are filled at random, seen along the
// axes (rays on the blocks' faces), the cube's diagonals (rays through
// their edges and corners), at random angles and through raw bases whose D
// is short (more than 16 samples a block: leaps of the most, again and
// again) or long; each frame's raw accumulators are the software engine's
// and its SAMPLES host/core's count, and the generator's beats and the
// frame's clocks are fewer than the samples the map skips. MIP and MinIP
// stop a ray at m = 2^r - 1 (0), with the software engine's accumulators
// and values. Seeds printed; VRC_SEED replays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/core/view.h"
#include "host/driver/pci_driver.h"
#include "host/driver/rc_driver.h"
#include "host/engines/hardware/rc_render.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/board_device.h"
#include "host/engines/rtl/rtl_rc_engine.h"
#include "sim/board_rc.h"
#include "tests/host/rc_util.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

// Each 8^3 block filled (values in the visible two thirds) with probability
// `fill`, else zeros; dims that are no multiple of 8.
Volume BlockVolume(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz, int bits,
                   double fill) {
  Volume v(nx, ny, nz, bits);
  const uint32_t bx = (nx + 7) / 8, by = (ny + 7) / 8, bz = (nz + 7) / 8;
  std::vector<bool> full(bx * by * bz);
  for (size_t b = 0; b < full.size(); ++b) full[b] = (rng() % 1000) < fill * 1000;
  const uint32_t top = v.max_value();
  for (uint32_t z = 0; z < nz; ++z) {
    for (uint32_t y = 0; y < ny; ++y) {
      for (uint32_t x = 0; x < nx; ++x) {
        if (full[x / 8 + bx * (y / 8 + by * (z / 8))]) {
          v.at(x, y, z) = static_cast<uint16_t>(top / 3 + 1 + rng() % (top - top / 3));
        }
      }
    }
  }
  return v;
}

// Transparent below a third of the range, faint above: rays seldom reach
// ONE, so nearly every kept sample is composited.
MapTable FaintMap(std::mt19937& rng, int bits) {
  MapTable m(bits);
  for (uint32_t v = 0; v < m.size(); ++v) {
    m.set_entry(v, PackEntry(rng() % 256, rng() % 256, rng() % 256,
                             v < m.size() / 3 ? 0 : 1 + rng() % 3));
  }
  return m;
}

// The frame's samples as host/core composites them (test::RcHostSamples).
uint64_t HostSamples(const Volume& vol, const MapTable& map, const RenderParams& p) {
  uint64_t n = 0;
  for (uint32_t s : test::RcHostSamples(vol, map, p)) n += s;
  return n;
}
using test::Uniform;

// One frame on a board: its result and the board's counters.
struct Frame {
  RenderResult res;
  uint32_t cycles = 0, samples = 0, beats = 0;
  uint64_t inside = 0;
};
class Board {
 public:
  explicit Board(int bits)
      : bits_(bits), dev_(sim::MakeBoardRc(bits, sim::ModelFlavour::kChecked)), pci_(dev_),
        drv_(pci_) {
    drv_.Probe(bits);
  }
  Frame Render(const Volume& vol, const MapTable& map, const RenderParams& params) {
    const RenderParams p = Validate(vol, map, params);
    CheckRcRender(vol, p);
    const RcPlan plan = PlanRcFrame(vol, map, p);
    Frame f;
    RenderRcOnBoard(drv_, vol, map, plan, bits_, &fingerprint_, &f.res);
    f.cycles = pci_.Read(rc::kCycles);
    f.samples = pci_.Read(rc::kSamples);
    f.beats = pci_.Read(rc::kBeats);
    f.inside = plan.view.geo->SamplesInside();
    return f;
  }

 private:
  int bits_;
  BoardDevice dev_;
  PciDriver pci_;
  RcDriver drv_;
  uint64_t fingerprint_ = 0;
};

uint64_t Differ(const AccumImage& a, const AccumImage& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  if (a.data.size() != b.data.size()) return ~uint64_t{0};
  uint64_t diff = 0;
  for (size_t k = 0; k < a.data.size(); ++k) diff += a.data[k] != b.data[k];
  return diff;
}

// A unit basis from angles with D scaled by `scale` (raw Q16 integers);
// 0: as long as the contract lets it be (its largest component 65536).
ViewBasis Scaled(double az, double el, double scale) {
  ViewBasis b = BasisFromAngles(az, el);
  if (scale == 0) {
    const int32_t m = std::max({std::abs(b.d[0]), std::abs(b.d[1]), std::abs(b.d[2])});
    scale = 65536.0 / m;
  }
  for (int a = 0; a < 3; ++a) {
    b.d[a] = std::clamp(static_cast<int32_t>(std::lround(b.d[a] * scale)), -65536, 65536);
  }
  return b;
}

TEST(RcLeap, EmptyBlocksAtManyPositionsGiveTheSoftwareEnginesAccumulators) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  int frames = 0;
  for (int bits : {12, 8, 16}) {
    if (!RtlRaycastWidthAvailable(bits)) continue;
    Board board(bits);
    auto sw = MakeSoftwareRenderer();
    const Volume vol = BlockVolume(rng, 29 + rng() % 12, 27 + rng() % 12, 25 + rng() % 12,
                                   bits, 0.3);
    const MapTable map = FaintMap(rng, bits);
    const double diag = std::atan(1 / std::sqrt(2.0)) * 180 / M_PI;  // 35.26...
    struct View { double az, el, scale; };
    std::vector<View> views = {{0, 0, 1},     {90, 0, 1},     {0, 89.999, 1}, {45, 0, 1},
                               {45, diag, 1}, {-135, -diag, 1}, {30, 20, 1},
                               {30, 20, 0.17}, {-60, 40, 0.3}, {70, -10, 0},
                               {45, diag, 0}};
    for (int r = 0; r < 4; ++r) {
      views.push_back({Uniform(rng, -180, 180), Uniform(rng, -89, 89), 1});
    }
    uint64_t skipped = 0;
    for (const View& w : views) {
      RenderParams p;
      p.datapath = {bits, frames % 2 ? Rounding::kNearest : Rounding::kTrunc};
      p.threads = 1;
      p.skip = true;
      p.view = Scaled(w.az, w.el, w.scale);
      SCOPED_TRACE("seed " + std::to_string(seed) + " B " + std::to_string(bits) + " view " +
                   std::to_string(w.az) + "," + std::to_string(w.el) + " D x" +
                   std::to_string(w.scale));
      const Frame f = board.Render(vol, map, p);
      const RenderResult s = sw->Render(vol, map, p);
      EXPECT_EQ(Differ(f.res.accum, s.accum), 0u);
      const uint64_t host = HostSamples(vol, map, p);
      EXPECT_EQ(f.samples, host);
      EXPECT_LE(host, f.inside);
      skipped += f.inside - host;
      ++frames;
    }
    EXPECT_GT(skipped, 1000u) << "the views skip too little to show the leaps";
  }
  if (frames == 0) GTEST_SKIP() << "no ray-casting model of 8, 12 or 16 bits built";
}

// What the leaps save: in a volume of few filled blocks, each view brute
// force and skipping. Stepped one by one (before the leaps), every sample
// the map skips was a beat and a clock of the generator; now the beats
// fall by more than half the samples skipped, and the frame takes fewer
// clocks than the samples it skips.
TEST(RcLeap, SkippedSamplesCostAlmostNoClocks) {
  if (!RtlRaycastWidthAvailable(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  Board board(12);
  const Volume vol = BlockVolume(rng, 92 + rng() % 5, 90 + rng() % 5, 89 + rng() % 5, 12, 0.006);
  const MapTable map = FaintMap(rng, 12);
  for (int t = 0; t < 2; ++t) {
    const double az = Uniform(rng, -180, 180), el = Uniform(rng, -80, 80);
    RenderParams p;
    p.datapath = {12, Rounding::kTrunc};
    p.threads = 1;
    p.view = BasisFromAngles(az, el);
    SCOPED_TRACE("seed " + std::to_string(seed) + " view " + std::to_string(az) + "," +
                 std::to_string(el));
    p.skip = false;
    const Frame brute = board.Render(vol, map, p);
    p.skip = true;
    const Frame f = board.Render(vol, map, p);
    EXPECT_EQ(f.res.accum.data, brute.res.accum.data);
    const uint64_t host = HostSamples(vol, map, p);
    EXPECT_EQ(f.samples, host);
    const uint64_t skipped = f.inside - host;
    std::printf("view %.2f,%.2f: %llu inside, %llu composited, %llu skipped; beats %u brute "
                "force, %u skipping; clocks %u, %u\n",
                az, el, static_cast<unsigned long long>(f.inside),
                static_cast<unsigned long long>(host), static_cast<unsigned long long>(skipped),
                brute.beats, f.beats, brute.cycles, f.cycles);
    EXPECT_GT(host, 1000u) << "too little matter";
    EXPECT_GT(skipped, 4 * host) << "the volume skips too little to show the leaps";
    EXPECT_LT(f.beats + skipped / 2, brute.beats);
    EXPECT_LT(f.cycles, skipped);
  }
}

// A leap never passes a sample the map keeps: one visible voxel in an
// empty volume, at every position of a block's 8 x 8 x 8 (and its border
// with the next), seen at a random angle; the image shows it exactly as the
// software engine does.
TEST(RcLeap, OneVisibleVoxelAnywhereInItsBlockIsSeen) {
  if (!RtlRaycastWidthAvailable(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  Board board(12);
  auto sw = MakeSoftwareRenderer();
  MapTable map(12);
  for (uint32_t v = 0; v < map.size(); ++v) {
    map.set_entry(v, PackEntry(200, 100, 50, v < 64 ? 0 : 128));
  }
  int lit_frames = 0;
  for (int t = 0; t < 12; ++t) {
    Volume vol(24, 24, 24, 12);
    const uint32_t x = 4 + rng() % 16, y = 4 + rng() % 16, z = 4 + rng() % 16;
    vol.at(x, y, z) = 4095;
    RenderParams p;
    p.datapath = {12, Rounding::kTrunc};
    p.threads = 1;
    p.skip = true;
    const double az = Uniform(rng, -180, 180), el = Uniform(rng, -89, 89);
    p.view = Scaled(az, el, t % 3 == 2 ? 0.25 : 1);
    SCOPED_TRACE("seed " + std::to_string(seed) + " voxel " + std::to_string(x) + "," +
                 std::to_string(y) + "," + std::to_string(z) + " view " + std::to_string(az) +
                 "," + std::to_string(el));
    const Frame f = board.Render(vol, map, p);
    const RenderResult s = sw->Render(vol, map, p);
    EXPECT_EQ(Differ(f.res.accum, s.accum), 0u);
    EXPECT_EQ(f.samples, HostSamples(vol, map, p));
    lit_frames += std::any_of(s.accum.data.begin(), s.accum.data.end(),
                              [](uint16_t a) { return a != 0; });
  }
  EXPECT_GT(lit_frames, 6) << "too few frames show their voxel";
}

// MIP at 2^r - 1 and MinIP at 0: a cube at the extreme in blobs; the
// accumulators and values the software engine's, and fewer samples read
// than are inside over the frames (without the stop, with the values and no
// skipping, every inside sample is read), though at least those up to each
// ray's stop. Not each frame: when every ray that stops is within the
// pipeline's depth of its end, what is in flight is every sample left
// (seed 1151610416, B = 16: 11973 inside, 11973 read, 54 rays stopping
// 739 samples before their ends).
TEST(RcLeap, MipStopsAtTheTopAndMinipAtZero) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  int frames = 0;
  uint64_t read = 0, inside = 0;
  for (int bits : {12, 8, 16}) {
    if (!RtlRaycastWidthAvailable(bits)) continue;
    Board board(bits);
    auto sw = MakeSoftwareRenderer();
    Volume blobs = test::RcBlobs(rng, 22 + rng() % 6, 20 + rng() % 6, 21 + rng() % 6, bits);
    const uint32_t top = blobs.max_value();
    for (uint32_t z = 7; z < 15; ++z) {
      for (uint32_t y = 6; y < 13; ++y) {
        for (uint32_t x = 8; x < 16; ++x) blobs.at(x, y, z) = static_cast<uint16_t>(top);
      }
    }
    Volume dark = blobs;
    for (uint32_t z = 0; z < dark.nz(); ++z) {
      for (uint32_t y = 0; y < dark.ny(); ++y) {
        for (uint32_t x = 0; x < dark.nx(); ++x) dark.at(x, y, z) = static_cast<uint16_t>(top - blobs.at(x, y, z));
      }
    }
    const MapTable map = test::RcBlobMap(rng, bits);
    for (int i = 0; i < 4; ++i) {
      RenderParams p;
      p.datapath = {bits, i % 2 ? Rounding::kNearest : Rounding::kTrunc};
      p.threads = 1;
      p.mode = i < 2 ? RenderMode::kMip : RenderMode::kMinip;
      p.want_values = true;
      p.skip = false;
      const Volume& vol = p.mode == RenderMode::kMinip ? dark : blobs;
      const uint16_t extreme = p.mode == RenderMode::kMinip ? 0 : top;
      const double az = Uniform(rng, -180, 180), el = Uniform(rng, -60, 60);
      p.view = BasisFromAngles(az, el);
      SCOPED_TRACE("seed " + std::to_string(seed) + " B " + std::to_string(bits) + " " +
                   (i < 2 ? "mip" : "minip") + " view " + std::to_string(az) + "," +
                   std::to_string(el));
      const Frame f = board.Render(vol, map, p);
      const RenderResult s = sw->Render(vol, map, p);
      EXPECT_EQ(Differ(f.res.accum, s.accum), 0u);
      EXPECT_EQ(f.res.values, s.values);
      // Each ray's samples up to its first at the extreme; the rays that stop.
      const RenderParams q = Validate(vol, map, p);
      const ViewSetup view = MakeViewSetup(vol, map, q);
      uint64_t least = 0, stopped = 0;
      for (uint32_t j = 0; j < view.geo->height(); ++j) {
        for (uint32_t ii = 0; ii < view.geo->width(); ++ii) {
          bool hit = false;
          least += view.rays->Walk(ii, j, [&](uint16_t v) { return !(hit = v == extreme); });
          stopped += hit;
        }
      }
      std::printf("B %d %s: %llu inside, %u read, %llu up to the stops, %llu rays stop\n", bits,
                  i < 2 ? "mip" : "minip", static_cast<unsigned long long>(f.inside), f.samples,
                  static_cast<unsigned long long>(least), static_cast<unsigned long long>(stopped));
      EXPECT_GT(stopped, 20u) << "too few rays reach the extreme";
      EXPECT_GE(f.samples, least);
      EXPECT_LE(f.samples, f.inside);
      // What was in flight when a ray stopped, at most the pipeline's depth.
      EXPECT_LE(f.samples, least + 64 * stopped);
      read += f.samples;
      inside += f.inside;
      ++frames;
    }
  }
  if (frames == 0) GTEST_SKIP() << "no ray-casting model of 8, 12 or 16 bits built";
  std::printf("%d frames: %llu inside, %llu read\n", frames,
              static_cast<unsigned long long>(inside), static_cast<unsigned long long>(read));
  EXPECT_LT(read, inside) << "no frame's stop saved a read (seed " << seed << ")";
}

}  // namespace
}  // namespace vrc::host
