// SPDX-License-Identifier: MIT
// The ray-casting core (--engine rtl --core raycast, rtl/raycast/vrc_rc_top.sv
// on sim/board_rc.h with the SDRAM chip model and its checker): raw
// accumulators equal the software engine's at random oblique views (seed
// printed, VRC_SEED replays), every built width of 8, 12, 16, both
// roundings, skipping on and off, early termination exact and lossy, with
// and without a box; a second frame sends only the frame; what the core
// cannot render is refused before a board exists; the board's protocol
// errors are flagged and change nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/view.h"
#include "host/core/volume_layout.h"
#include "host/driver/pci_driver.h"
#include "host/driver/rc_driver.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/board_device.h"
#include "host/engines/rtl/rtl_rc_engine.h"
#include "sim/board_rc.h"
#include "tests/host/rc_util.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

Volume Blobs(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz, int bits) {
  return test::RcBlobs(rng, nx, ny, nz, bits);
}
MapTable BlobMap(std::mt19937& rng, int bits) { return test::RcBlobMap(rng, bits); }

bool Built(int bits) { return RtlRaycastWidthAvailable(bits); }

TEST(RcRtl, RandomObliqueViewsGiveTheSoftwareEnginesAccumulators) {
  std::mt19937 rng(test::Seed());
  int frames = 0;
  for (int bits : {8, 12, 16}) {
    if (!Built(bits)) continue;
    const int vbits = bits;  // the data of 8, 12 and 16 bits (tables of 256 .. 65536)
    const Volume vol = Blobs(rng, 17 + rng() % 9, 14 + rng() % 9, 15 + rng() % 9, vbits);
    const MapTable map = BlobMap(rng, vbits);
    // The render model flavour (one evaluation a clock, no assertions) and
    // the checked one (the RTL's assertions and SDRAM checker): the same
    // images in the same clocks (each board given the same frames).
    auto rc = MakeRtlRaycastRenderer();
    RtlOptions checked_options;
    checked_options.checked = true;
    auto rc_checked = MakeRtlRaycastRenderer(checked_options);
    auto sw = MakeSoftwareRenderer();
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
      const RenderResult a = rc->Render(vol, map, p);
      const RenderResult b = sw->Render(vol, map, p);
      const RenderResult chk = rc_checked->Render(vol, map, p);
      EXPECT_EQ(a.stats.model_flavour, "render");
      EXPECT_EQ(chk.stats.model_flavour, "checked");
      EXPECT_EQ(a.accum.data, chk.accum.data);
      EXPECT_EQ(a.stats.cycles, chk.stats.cycles);
      EXPECT_EQ(a.stats.samples_visited, chk.stats.samples_visited);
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
      ++frames;
      // The same view brute force and skipping: the same integers, fewer samples.
      if (i == 2) {
        RenderParams q = p;
        q.skip = false;
        const RenderResult c = rc->Render(vol, map, q);
        q.skip = true;
        const RenderResult d = rc->Render(vol, map, q);
        EXPECT_EQ(c.accum.data, d.accum.data);
        // The checked board the same frames, so that both boards' histories
        // (the SDRAM's refresh phase) stay the same.
        q.skip = false;
        EXPECT_EQ(rc_checked->Render(vol, map, q).stats.cycles, c.stats.cycles);
        q.skip = true;
        EXPECT_EQ(rc_checked->Render(vol, map, q).stats.cycles, d.stats.cycles);
        visited_brute += c.stats.samples_visited;
        visited_skip += d.stats.samples_visited;
        EXPECT_EQ(c.stats.samples_visited, c.stats.samples_total);
      }
    }
    EXPECT_LT(visited_skip, visited_brute) << "skipping and termination left nothing out";
  }
  if (frames == 0) GTEST_SKIP() << "no ray-casting model of 8, 12 or 16 bits built";
}

TEST(RcRtl, TheSecondFrameSendsOnlyTheFrame) {
  if (!Built(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  std::mt19937 rng(test::Seed());
  const Volume vol = Blobs(rng, 20, 18, 16, 12);
  const MapTable map = BlobMap(rng, 12);
  auto rc = MakeRtlRaycastRenderer();
  RenderParams p;
  p.datapath = {12, Rounding::kTrunc};
  p.view = BasisFromAngles(35, 25);
  const RenderResult first = rc->Render(vol, map, p);
  // Bricks of 8 words, two a bus word, the UPLOAD register; the table; the map.
  const uint64_t bricks = uint64_t{10} * 9 * 8;
  EXPECT_EQ(first.stats.upload_writes, 1 + bricks * 4 + map.size() + rc::kOccWords);
  p.view = BasisFromAngles(-50, 10);
  const RenderResult second = rc->Render(vol, map, p);
  EXPECT_EQ(second.stats.upload_writes, 0u);
  // The basis, the ranges, the size (the box and dims held), START.
  EXPECT_LE(second.stats.bus_writes, 9u + 4 + 1 + 3 + 1);
  EXPECT_GE(second.stats.bus_writes, 2u);
  const uint64_t pixels = uint64_t{second.accum.width} * second.accum.height;
  // WAIT, SAMPLES and the image, two words a pixel.
  EXPECT_EQ(second.stats.bus_reads, 2 * pixels + 2);
  EXPECT_EQ(second.stats.bus_bytes, 4 * (second.stats.bus_writes + second.stats.bus_reads));
  const RenderResult sw = MakeSoftwareRenderer()->Render(vol, map, p);
  EXPECT_EQ(second.accum.data, sw.accum.data);
  std::printf("frame: %llu writes, %llu reads, %llu bytes; upload of the first %llu writes\n",
              static_cast<unsigned long long>(second.stats.bus_writes),
              static_cast<unsigned long long>(second.stats.bus_reads),
              static_cast<unsigned long long>(second.stats.bus_bytes),
              static_cast<unsigned long long>(first.stats.upload_writes));
}

// A --dir render on the core: the view of its axis basis (RcParams) placed
// in the whole face; the software engine's --dir accumulators for all six
// directions with and without a box (test::RcDirBoxesMatchSoftware: boxes
// touching the faces, a voxel thick, off-centre), skipping on and off, MIP
// and MinIP with their values, shaded at B 12.
TEST(RcRtl, DirRendersGiveTheSoftwareEnginesDirAccumulators) {
  std::mt19937 rng(test::Seed());
  int frames = 0;
  for (int bits : {8, 12}) {
    if (!Built(bits)) continue;
    auto rc = MakeRtlRaycastRenderer();
    test::RcDirBoxesMatchSoftware(*rc, rng, bits, &frames);
  }
  if (frames == 0) GTEST_SKIP() << "no ray-casting model of 8 or 12 bits built";
}

// Refused in one line (a UsageError: exit 2), before anything reaches a
// board; `usage` false: the contract's own check of the basis, an Error.
void ExpectRefused(const Volume& vol, const MapTable& map, const RenderParams& p,
                   const std::string& part, bool usage = true) {
  try {
    MakeRtlRaycastRenderer()->Render(vol, map, p);
    ADD_FAILURE() << "not refused: " << part;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(dynamic_cast<const UsageError*>(&e) != nullptr, usage) << m;
    EXPECT_NE(m.find(part), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(RcRtl, RefusesWhatTheBoardCannotRender) {
  std::mt19937 rng(7);
  const Volume vol = Blobs(rng, 12, 12, 12, 8);
  const MapTable map = BlobMap(rng, 8);
  RenderParams p;
  p.datapath = {8, Rounding::kTrunc};
  // A --dir with a box that is empty or leaves the volume: the contract's
  // own check (Validate), as on every engine.
  p.bbox.lo = {1, 1, 1};
  p.bbox.hi = {11, 13, 12};
  ExpectRefused(vol, map, p, "--bbox 1:11,1:13,1:12: outside the volume or empty", false);
  p.bbox.hi = {11, 1, 12};
  ExpectRefused(vol, map, p, "outside the volume or empty", false);
  p.bbox = BBox{};
  // D in the plane of U and V (ParseBasis refuses it too; the API takes it).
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
}

// The board alone: a frame's image, then every refused access, then the
// same frame again: the same image, so nothing the refusals touched changed.
// Both model flavours: the render one's bus (its ready and read data
// registered before the edge, sim/tick/vrc_rc_top_tick.sv) as the checked one's.
class RcBoardFlavour : public ::testing::TestWithParam<sim::ModelFlavour> {};

TEST_P(RcBoardFlavour, ProtocolErrorsAreFlaggedAndChangeNothing) {
  if (!Built(8)) GTEST_SKIP() << "no 8-bit ray-casting model";
  std::mt19937 rng(test::Seed());
  const Volume vol = Blobs(rng, 16, 16, 16, 8);
  const MapTable map = BlobMap(rng, 8);
  BoardDevice dev(sim::MakeBoardRc(8, GetParam()));
  EXPECT_EQ(dev.board().flavour(), GetParam());
  PciDriver pci(dev);
  RcDriver drv(pci);
  drv.Probe(8);
  drv.UploadVolume(vol);
  drv.UploadTable(map);
  drv.UploadOccupancy(std::vector<uint16_t>(rc::kOccWords, 0));
  RenderParams p;
  p.datapath = {8, Rounding::kTrunc};
  p.view = BasisFromAngles(40, 30);
  p.skip = false;
  const ViewGeometry geo(vol, *p.view, BBox::Whole(vol));
  const RcFrame frame = MakeRcFrame(geo, vol.dims(), p.datapath, false, 129);
  drv.WriteFrame(frame);
  drv.Run();
  const AccumImage ref = drv.ReadImage(frame, 8);
  const RenderResult sw = MakeSoftwareRenderer()->Render(vol, map, p);
  ASSERT_EQ(ref.data, sw.accum.data);

  const auto status = [&] { return pci.Read(rc::kStatus); };
  const auto expect_err = [&](const char* what) {
    EXPECT_TRUE(status() & rc::kStatusProtoErr) << what;
    pci.Write(rc::kStatus, rc::kStatusProtoErr);
    EXPECT_FALSE(status() & rc::kStatusProtoErr) << what;
  };
  EXPECT_FALSE(status() & rc::kStatusProtoErr);
  // An unaligned upload address, then data: dropped, not written anywhere.
  pci.Write(rc::kUpload, 4);
  expect_err("unaligned UPLOAD");
  const uint32_t junk[8] = {0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff,
                            0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff};
  pci.WriteBlock(rc::kUploadWindow, junk, 8);
  expect_err("upload data without an address");
  // Past the SDRAM: the last burst is taken, the next wraps and is refused.
  pci.Write(rc::kUpload, (1u << 24) - 8);
  pci.WriteBlock(rc::kUploadWindow, junk, 4);
  EXPECT_FALSE(status() & rc::kStatusProtoErr);
  pci.WriteBlock(rc::kUploadWindow, junk, 4);
  expect_err("upload past the SDRAM");
  // A read-only register, an unknown one.
  pci.Write(rc::kCycles, 5);
  expect_err("write to CYCLES");
  pci.Write(0x1000, 5);
  expect_err("write to an unknown register");
  // While a frame runs: the table, the basis, the map, START, a window read.
  pci.Write(rc::kStart, 0);
  EXPECT_TRUE(status() & rc::kStatusBusy);
  pci.Write(rc::kSramWindow + 4 * 3, 0x7fffffff);
  pci.Write(rc::kUx, 1234);
  pci.Write(rc::kOccWindow, 0xffff);
  pci.Write(rc::kStart, 0);
  EXPECT_EQ(pci.Read(rc::kImageWindow), 0u);
  const uint32_t after = pci.Read(rc::kWait);
  EXPECT_TRUE(after & rc::kStatusDone);
  EXPECT_TRUE(after & rc::kStatusProtoErr);
  EXPECT_FALSE(after & rc::kStatusBusy);
  EXPECT_EQ(drv.ReadImage(frame, 8).data, ref.data) << "the frame saw a refused write";
  pci.Write(rc::kStatus, rc::kStatusProtoErr | rc::kStatusDone);
  EXPECT_EQ(pci.Read(rc::kUx), static_cast<uint32_t>(frame.basis[0]));
  EXPECT_EQ(pci.ReadSram(3, 1)[0], map.entry(3));
  // A START of an image larger than the SRAM: refused, no frame.
  pci.Write(rc::kSize, 200 | 200u << 16);
  pci.Write(rc::kStart, 0);
  expect_err("START of 40000 pixels");
  EXPECT_FALSE(status() & rc::kStatusBusy);
  // The same frame again: the volume, table and map as they were.
  drv.Forget();
  drv.WriteFrame(frame);
  drv.Run();
  EXPECT_EQ(drv.ReadImage(frame, 8).data, ref.data);
  EXPECT_FALSE(status() & (rc::kStatusCacheErr | rc::kStatusSdramErr));
}

INSTANTIATE_TEST_SUITE_P(RcBoard, RcBoardFlavour,
                         ::testing::Values(sim::ModelFlavour::kChecked,
                                           sim::ModelFlavour::kRender),
                         [](const auto& info) {
                           return std::string(sim::FlavourName(info.param));
                         });

}  // namespace
}  // namespace vrc::host

namespace vrc::host {
namespace {

// The core's own figures on a sphere (64^3 by default; VRC_RC_SIZE=128 for
// the 128^3 of docs/RAYCAST.md "Measured"), the view 30,20: clocks a
// sample, the cache's misses and bursts, and the Verilated model's samples
// a second of CPU time (std::clock, the machine being shared), printed; the
// image the software engine's.
TEST(RcSpeed, ASphereAtAnAngle) {
  if (!Built(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  const char* env = std::getenv("VRC_RC_SIZE");
  const uint32_t n = env ? static_cast<uint32_t>(std::atoi(env)) : 64;
  Volume vol(n, n, n, 12);
  const double c = (n - 1) / 2.0;
  for (uint32_t z = 0; z < n; ++z) {
    for (uint32_t y = 0; y < n; ++y) {
      for (uint32_t x = 0; x < n; ++x) {
        const double r = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
        vol.at(x, y, z) = static_cast<uint16_t>(r < 0.45 * n ? 4095 * (1 - r / n) : 0);
      }
    }
  }
  MapTable map(12);
  for (uint32_t v = 0; v < map.size(); ++v) {
    map.set_entry(v, PackEntry(v >> 4, 255 - (v >> 4), 128, v < 1500 ? 0 : 2));
  }
  // Both flavours: the same clocks and images; the render one faster.
  uint32_t clocks[2][2] = {};
  for (const sim::ModelFlavour flavour : {sim::ModelFlavour::kChecked, sim::ModelFlavour::kRender}) {
    const int f = flavour == sim::ModelFlavour::kRender;
    BoardDevice dev(sim::MakeBoardRc(12, flavour));
    PciDriver pci(dev);
    RcDriver drv(pci);
    drv.Probe(12);
    drv.UploadVolume(vol);
    drv.UploadTable(map);
    for (bool skip : {false, true}) {
      RenderParams p;
      p.datapath = {12, Rounding::kTrunc};
      p.view = BasisFromAngles(30, 20);
      p.skip = skip;
      p = Validate(vol, map, p);
      const ViewSetup view = MakeViewSetup(vol, map, p);
      drv.UploadOccupancy(skip ? OccupancyWords(*view.skip, rc::kOccBits)
                               : std::vector<uint16_t>(rc::kOccWords, 0));
      const RcFrame frame =
          MakeRcFrame(*view.geo, vol.dims(), p.datapath, skip, StopRule(p).at);
      drv.WriteFrame(frame);
      const std::clock_t t0 = std::clock();
      drv.Run();
      const double cpu = double(std::clock() - t0) / CLOCKS_PER_SEC;
      const AccumImage img = drv.ReadImage(frame, 12);
      EXPECT_EQ(img.data, MakeSoftwareRenderer()->Render(vol, map, p).accum.data);
      const uint32_t cycles = pci.Read(rc::kCycles), samples = pci.Read(rc::kSamples);
      const uint32_t misses = pci.Read(rc::kMisses), bursts = pci.Read(rc::kBursts);
      const uint32_t beats = pci.Read(rc::kBeats);
      clocks[f][skip] = cycles;
      EXPECT_GT(samples, 0u);
      EXPECT_GE(cycles, samples);
      std::printf("%s model, %u^3 at 30,20, skip %d: %u samples, %u beats, %u clocks (%.2f a "
                  "sample), %u cache misses, %u bursts; %.2f s CPU: %.0f samples/s, %.2f M "
                  "clocks/s\n",
                  sim::FlavourName(flavour), n, skip, samples, beats, cycles,
                  double(cycles) / samples, misses, bursts, cpu, samples / cpu,
                  cycles / cpu / 1e6);
    }
  }
  EXPECT_EQ(clocks[0][0], clocks[1][0]);
  EXPECT_EQ(clocks[0][1], clocks[1][1]);
}

}  // namespace
}  // namespace vrc::host
