// SPDX-License-Identifier: MIT
// The ray-casting core shading and in MIP / MinIP (--engine rtl --core
// raycast --shade / --gradient-opacity / --mode): the gradient computed on
// the board from the voxels (seven cache cells a sample), the improved
// core's shading stage, the reflectance map in the board SRAM and the
// gradient-opacity table on chip, the per-ray extreme. Raw accumulators and
// values equal the software engine's at random oblique views (seed printed,
// VRC_SEED replays), B = 8, 12, 16, both roundings, skipping on and off,
// termination exact, lossy and off; the tables go only when they change; a
// table write while a frame runs is a protocol error that changes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/shade.h"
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

// Smooth blobs with noise on top (gradients of every direction and size),
// in an empty field (blocks the map skips).
Volume Blobs(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz, int bits) {
  Volume v(nx, ny, nz, bits);
  const double top = v.max_value();
  struct Blob { double x, y, z, r; };
  std::vector<Blob> blobs;
  for (int i = 0; i < 3; ++i) {
    blobs.push_back({double(rng() % nx), double(rng() % ny), double(rng() % nz),
                     3.0 + rng() % 5});
  }
  for (uint32_t z = 0; z < nz; ++z) {
    for (uint32_t y = 0; y < ny; ++y) {
      for (uint32_t x = 0; x < nx; ++x) {
        double f = 0;
        for (const Blob& b : blobs) {
          const double d = std::sqrt((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y) +
                                     (z - b.z) * (z - b.z));
          f = std::max(f, 1.0 - d / b.r);
        }
        if (f > 0) f = std::min(1.0, f + 0.15 * (rng() % 100) / 100.0);
        v.at(x, y, z) = static_cast<uint16_t>(f * top);
      }
    }
  }
  return v;
}

// Transparent below a quarter of the range, random above, opacity 128 often.
MapTable BlobMap(std::mt19937& rng, int bits) {
  MapTable m = test::RandomMap(rng, bits);
  for (uint32_t i = 0; i < m.size() / 4; ++i) m.set_entry(i, PackEntry(rng() % 256, 9, 9, 0));
  return m;
}

using test::Uniform;

// A random shading: the map on or off (never both off), a light or the
// headlight, a material, one or two sides, a gradient-opacity table or none.
std::shared_ptr<ShadeSetup> RandomShade(std::mt19937& rng, int i) {
  auto s = std::make_shared<ShadeSetup>();
  s->shade = i % 4 != 3;
  if (rng() % 2) {
    const double az = Uniform(rng, -3.1, 3.1), el = Uniform(rng, -1.5, 1.5);
    s->light = std::array<double, 3>{std::cos(el) * std::sin(az), std::sin(el),
                                     -std::cos(el) * std::cos(az)};
  }
  s->material = {Uniform(rng, 0, 0.5), Uniform(rng, 0.2, 1), Uniform(rng, 0, 1),
                 1.0 + rng() % 60};
  s->two_sided = rng() % 2;
  if (!s->shade || rng() % 2) {
    // A ramp up to a knee, or every entry drawn (a wrong magnitude index shows).
    s->gradient_opacity.resize(kMagEntries);
    const uint32_t knee = 1 + rng() % 40;
    const bool drawn = !s->shade || rng() % 2;
    for (uint32_t m = 0; m < kMagEntries; ++m) {
      s->gradient_opacity[m] = static_cast<uint8_t>(
          drawn ? rng() % 129 : std::min<uint32_t>(128, m * 128 / knee));
    }
  }
  return s;
}

bool Built(int bits) { return RtlRaycastWidthAvailable(bits); }

std::string Describe(const RenderParams& p, double az, double el) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "B %d view %.2f,%.2f skip %d ert %.2f %s mode %s",
                p.datapath.bits, az, el, p.skip, p.ert_threshold,
                p.datapath.rounding == Rounding::kNearest ? "nearest" : "trunc",
                RenderModeName(p.mode));
  std::string s = buf;
  if (p.shade) {
    std::snprintf(buf, sizeof buf, " shade %d light %s two-sided %d material %.2f,%.2f,%.2f,%.0f"
                  " gradient-opacity %d", p.shade->shade, p.shade->light ? "set" : "head",
                  p.shade->two_sided, p.shade->material.ka, p.shade->material.kd,
                  p.shade->material.ks, p.shade->material.p,
                  !p.shade->gradient_opacity.empty());
    s += buf;
  }
  return s;
}

TEST(RcRtlShade, RandomShadedObliqueViewsGiveTheSoftwareEnginesAccumulators) {
  std::mt19937 rng(test::Seed());
  int frames = 0;
  for (int bits : {8, 12, 16}) {
    if (!Built(bits)) continue;
    const Volume vol = Blobs(rng, 13 + rng() % 8, 12 + rng() % 8, 11 + rng() % 8, bits);
    const MapTable map = BlobMap(rng, bits);
    auto rc = MakeRtlRaycastRenderer();
    auto sw = MakeSoftwareRenderer();
    for (int i = 0; i < 8; ++i) {
      RenderParams p;
      p.datapath = {bits, i % 2 ? Rounding::kNearest : Rounding::kTrunc};
      p.threads = 1;
      p.skip = (i / 2) % 2 == 0;
      p.ert_threshold = i % 4 == 2 ? Uniform(rng, 0.3, 0.9) : 0.0;
      const double az = Uniform(rng, -180, 180), el = Uniform(rng, -89, 89);
      p.view = BasisFromAngles(az, el);
      if (i == 5) {
        p.bbox.lo = {1, 2, 1};
        p.bbox.hi = {vol.nx() - 2, vol.ny(), vol.nz() - 1};
      }
      p.shade = RandomShade(rng, i);
      SCOPED_TRACE(Describe(p, az, el));
      const RenderResult a = rc->Render(vol, map, p);
      const RenderResult b = sw->Render(vol, map, p);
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
      // The shading shows: the same view unshaded is another picture.
      RenderParams plain = p;
      plain.shade = nullptr;
      EXPECT_NE(rc->Render(vol, map, plain).accum.data, a.accum.data)
          << "the shading changed nothing";
      ++frames;
    }
  }
  if (frames == 0) GTEST_SKIP() << "no ray-casting model of 8, 12 or 16 bits built";
}

TEST(RcRtlShade, MipAndMinipGiveTheSoftwareEnginesAccumulatorsAndValues) {
  std::mt19937 rng(test::Seed());
  int frames = 0;
  for (int bits : {8, 12, 16}) {
    if (!Built(bits)) continue;
    const Volume blobs = Blobs(rng, 13 + rng() % 8, 12 + rng() % 8, 11 + rng() % 8, bits);
    // MinIP's volume the blobs inverted: dark matter in a bright field.
    Volume dark = blobs;
    for (uint32_t z = 0; z < dark.nz(); ++z) {
      for (uint32_t y = 0; y < dark.ny(); ++y) {
        for (uint32_t x = 0; x < dark.nx(); ++x) {
          dark.at(x, y, z) = static_cast<uint16_t>(dark.max_value() - blobs.at(x, y, z));
        }
      }
    }
    MapTable map = BlobMap(rng, bits);
    // MinIP's top of the table transparent too (its picture-alone skipping).
    for (uint32_t v = map.size() - map.size() / 8; v < map.size(); ++v) {
      map.set_entry(v, PackEntry(0, 1, 2, 0));
    }
    auto rc = MakeRtlRaycastRenderer();
    auto sw = MakeSoftwareRenderer();
    for (int i = 0; i < 8; ++i) {
      RenderParams p;
      p.datapath = {bits, i % 2 ? Rounding::kNearest : Rounding::kTrunc};
      p.threads = 1;
      p.mode = (i / 2) % 2 ? RenderMode::kMinip : RenderMode::kMip;
      const Volume& vol = p.mode == RenderMode::kMinip ? dark : blobs;
      p.skip = i < 4 || i == 7;
      p.want_values = i % 3 != 0;
      const double az = Uniform(rng, -180, 180), el = Uniform(rng, -89, 89);
      p.view = BasisFromAngles(az, el);
      if (i == 6) {
        p.bbox.lo = {2, 1, 1};
        p.bbox.hi = {vol.nx() - 1, vol.ny() - 1, vol.nz() - 2};
      }
      SCOPED_TRACE(Describe(p, az, el) + " values " + std::to_string(p.want_values));
      const RenderResult a = rc->Render(vol, map, p);
      const RenderResult b = sw->Render(vol, map, p);
      ASSERT_EQ(a.accum.width, b.accum.width);
      ASSERT_EQ(a.accum.height, b.accum.height);
      uint64_t lit = 0, diff = 0;
      for (size_t k = 0; k < a.accum.data.size(); ++k) {
        lit += a.accum.data[k] != 0;
        diff += a.accum.data[k] != b.accum.data[k];
      }
      EXPECT_EQ(diff, 0u);
      for (size_t k = 0, shown = 0; k < a.accum.data.size() && shown < 3; k += 4) {
        if (std::equal(a.accum.data.begin() + k, a.accum.data.begin() + k + 4,
                       b.accum.data.begin() + k)) {
          continue;
        }
        ++shown;
        const size_t px = k / 4;
        ADD_FAILURE() << "pixel " << px % a.accum.width << "," << px / a.accum.width << ": board "
                      << a.accum.data[k] << " " << a.accum.data[k + 1] << " "
                      << a.accum.data[k + 2] << " " << a.accum.data[k + 3] << " m "
                      << (a.values.empty() ? -1 : a.values[px]) << ", software "
                      << b.accum.data[k] << " " << b.accum.data[k + 1] << " "
                      << b.accum.data[k + 2] << " " << b.accum.data[k + 3] << " m "
                      << (b.values.empty() ? -1 : b.values[px]);
      }
      EXPECT_GT(lit, 0u) << "an empty picture checks nothing";
      if (p.want_values) {
        ASSERT_EQ(a.values.size(), uint64_t{a.accum.width} * a.accum.height);
        EXPECT_EQ(a.values, b.values);
        const auto [lo, hi] = std::minmax_element(a.values.begin(), a.values.end());
        EXPECT_LT(*lo, *hi) << "the values do not vary";
      } else {
        EXPECT_TRUE(a.values.empty());
      }
      ++frames;
    }
  }
  if (frames == 0) GTEST_SKIP() << "no ray-casting model of 8, 12 or 16 bits built";
}

TEST(RcRtlShade, TheTablesGoOnlyWhenTheyChange) {
  if (!Built(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  std::mt19937 rng(test::Seed());
  const Volume vol = Blobs(rng, 18, 16, 14, 12);
  const MapTable map = BlobMap(rng, 12);
  auto rc = MakeRtlRaycastRenderer();
  RenderParams p;
  p.datapath = {12, Rounding::kTrunc};
  p.view = BasisFromAngles(35, 25);
  auto shade = std::make_shared<ShadeSetup>();
  shade->shade = true;
  shade->light = std::array<double, 3>{0.6, 0.0, -0.8};
  shade->gradient_opacity.assign(kMagEntries, 100);
  p.shade = shade;
  const RenderResult first = rc->Render(vol, map, p);
  const uint64_t bricks = uint64_t{9} * 8 * 7;
  // UPLOAD, the bricks, the table, the map, the reflectance map (two entries
  // a word), the gradient-opacity table.
  EXPECT_EQ(first.stats.upload_writes,
            1 + 4 * bricks + map.size() + rc::kOccWords + kDirZero / 2 + kMagEntries);
  // The same shading and view again: nothing; another gradient-opacity
  // table: that table alone; another material: the reflectance map alone.
  const RenderResult again = rc->Render(vol, map, p);
  EXPECT_EQ(again.stats.upload_writes, 0u);
  EXPECT_EQ(again.accum.data, first.accum.data);
  auto other = std::make_shared<ShadeSetup>(*shade);
  other->gradient_opacity.assign(kMagEntries, 64);
  p.shade = other;
  const RenderResult fg = rc->Render(vol, map, p);
  EXPECT_EQ(fg.stats.upload_writes, uint64_t{kMagEntries});
  EXPECT_EQ(fg.accum.data, MakeSoftwareRenderer()->Render(vol, map, p).accum.data);
  other = std::make_shared<ShadeSetup>(*other);
  other->material.ks = 0.9;
  p.shade = other;
  const RenderResult refl = rc->Render(vol, map, p);
  EXPECT_EQ(refl.stats.upload_writes, uint64_t{kDirZero / 2});
  EXPECT_EQ(refl.accum.data, MakeSoftwareRenderer()->Render(vol, map, p).accum.data);
}

// Refused in one line (UsageError, exit 2) before anything reaches a board.
void ExpectRefused(const Volume& vol, const MapTable& map, const RenderParams& p,
                   const std::string& part) {
  try {
    MakeRtlRaycastRenderer()->Render(vol, map, p);
    ADD_FAILURE() << "not refused: " << part;
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(part), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(RcRtlShade, RefusesImagesThatMeetTheReflectanceMapOrTheValues) {
  std::mt19937 rng(3);
  MapTable map = BlobMap(rng, 8);
  RenderParams p;
  p.datapath = {8, Rounding::kTrunc};
  p.view = BasisFromAngles(0, 0);
  auto shade = std::make_shared<ShadeSetup>();
  shade->shade = true;
  p.shade = shade;
  const Volume wide(180, 170, 2, 8);  // 30600 pixels: unshaded they fit
  ExpectRefused(wide, map, p, "30600 pixels, the board's SRAM holds 28672 with shading");
  p.shade = nullptr;
  p.mode = RenderMode::kMip;
  p.want_values = true;
  const Volume mid(170, 160, 2, 8);   // 27200 pixels
  ExpectRefused(mid, map, p, "27200 pixels, the board's SRAM holds 26214 with the values");
}

// The board alone: a shaded frame, then table writes while it runs and a
// SHADE word it cannot run; each flagged, the frame again the same image.
TEST(RcBoard, ATableWriteDuringAFrameIsAProtocolError) {
  if (!Built(8)) GTEST_SKIP() << "no 8-bit ray-casting model";
  std::mt19937 rng(test::Seed());
  const Volume vol = Blobs(rng, 16, 15, 14, 8);
  const MapTable map = BlobMap(rng, 8);
  BoardDevice dev(sim::MakeBoardRc(8));
  PciDriver pci(dev);
  RcDriver drv(pci);
  drv.Probe(8);
  drv.UploadVolume(vol);
  drv.UploadTable(map);
  drv.UploadOccupancy(std::vector<uint16_t>(rc::kOccWords, 0));
  RenderParams p;
  p.datapath = {8, Rounding::kNearest};
  p.view = BasisFromAngles(-40, 30);
  p.skip = false;
  auto shade = std::make_shared<ShadeSetup>();
  shade->shade = true;
  shade->two_sided = true;
  shade->gradient_opacity.assign(kMagEntries, 0);
  for (uint32_t m = 0; m < kMagEntries; ++m) {
    shade->gradient_opacity[m] = static_cast<uint8_t>(std::min<uint32_t>(128, 8 * m));
  }
  p.shade = shade;
  const ShadeTables tables = MakeShadeTables(*shade, ViewerDirection(p));
  drv.UploadReflectance(tables.reflect);
  drv.UploadGradientOpacity(tables.fg);
  const ViewGeometry geo(vol, *p.view, BBox::Whole(vol));
  RcModes modes;
  modes.reflect = modes.gradient_opacity = true;
  modes.data_bits = 8;
  modes.refl_zero = tables.reflect[kDirZero];
  const RcFrame frame = MakeRcFrame(geo, vol.dims(), p.datapath, false, 129, "test", modes);
  drv.WriteFrame(frame);
  drv.Run();
  const AccumImage ref = drv.ReadImage(frame, 8);
  ASSERT_EQ(ref.data, MakeSoftwareRenderer()->Render(vol, map, p).accum.data);

  const auto status = [&] { return pci.Read(rc::kStatus); };
  pci.Write(rc::kStart, 0);
  EXPECT_TRUE(status() & rc::kStatusBusy);
  pci.Write(rc::kGopacWindow + 4 * 5, 0);                      // the gradient-opacity table
  pci.Write(rc::kSramWindow + 4 * (rc::kReflWord + 77), 0);    // the reflectance map
  pci.Write(rc::kShade, 0);                                    // shading off
  pci.Write(rc::kReflZero, 0);
  const uint32_t after = pci.Read(rc::kWait);
  EXPECT_TRUE(after & rc::kStatusDone);
  EXPECT_TRUE(after & rc::kStatusProtoErr);
  EXPECT_EQ(drv.ReadImage(frame, 8).data, ref.data) << "the frame saw a refused write";
  pci.Write(rc::kStatus, rc::kStatusProtoErr | rc::kStatusDone);
  // A mode of 3 and r of 7: refused, SHADE as it was.
  const uint32_t held = pci.Read(rc::kShade);
  pci.Write(rc::kShade, 3u << rtl::kRcShadeMode | 8u << rtl::kRcShadeBits);
  EXPECT_TRUE(status() & rc::kStatusProtoErr);
  pci.Write(rc::kStatus, rc::kStatusProtoErr);
  pci.Write(rc::kShade, 7u << rtl::kRcShadeBits);
  EXPECT_TRUE(status() & rc::kStatusProtoErr);
  pci.Write(rc::kStatus, rc::kStatusProtoErr);
  EXPECT_EQ(pci.Read(rc::kShade), held);
  // A START of 30000 pixels with the reflectance map: refused.
  pci.Write(rc::kSize, 200 | 150u << 16);
  pci.Write(rc::kStart, 0);
  EXPECT_TRUE(status() & rc::kStatusProtoErr);
  EXPECT_FALSE(status() & rc::kStatusBusy);
  pci.Write(rc::kStatus, rc::kStatusProtoErr);
  // The same frame again: the tables as they were.
  drv.Forget();
  drv.WriteFrame(frame);
  drv.Run();
  EXPECT_EQ(drv.ReadImage(frame, 8).data, ref.data);
  // Between frames the table takes writes: all of it 0, every sample
  // transparent, the picture cleared.
  const std::vector<uint32_t> zeros(kMagEntries, 0);
  pci.WriteBlock(rc::kGopacWindow, zeros.data(), 64);
  pci.WriteBlock(rc::kGopacWindow + 4 * 64, zeros.data(), 64);
  pci.WriteBlock(rc::kGopacWindow + 4 * 128, zeros.data(), 64);
  pci.WriteBlock(rc::kGopacWindow + 4 * 192, zeros.data(), 64);
  EXPECT_FALSE(status() & rc::kStatusProtoErr);
  drv.Run();
  const AccumImage cleared = drv.ReadImage(frame, 8);
  EXPECT_NE(ref.data, cleared.data);
  EXPECT_EQ(*std::max_element(cleared.data.begin(), cleared.data.end()), 0u);
}

// The core's clocks a sample shaded, with the gradient-opacity table alone,
// in MIP and unshaded: a 40^3 sphere of 12-bit data at 30,20 (VRC_RC_SIZE=64
// for docs/RAYCAST.md's figures), skipping on, printed; each image the software
// engine's. A sample with the gradient asks the cache for 7 cells, one a
// clock, so a shaded frame takes at least 7 clocks a composited sample.
TEST(RcRtlShade, ClocksASampleShaded) {
  if (!Built(12)) GTEST_SKIP() << "no 12-bit ray-casting model";
  const char* env = std::getenv("VRC_RC_SIZE");
  const uint32_t n = env ? static_cast<uint32_t>(std::atoi(env)) : 40;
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
  BoardDevice dev(sim::MakeBoardRc(12));
  PciDriver pci(dev);
  RcDriver drv(pci);
  drv.Probe(12);
  drv.UploadVolume(vol);
  drv.UploadTable(map);
  auto shade = std::make_shared<ShadeSetup>();
  shade->shade = true;
  auto gop = std::make_shared<ShadeSetup>();
  gop->gradient_opacity.assign(kMagEntries, 128);
  for (uint32_t m = 0; m < 16; ++m) gop->gradient_opacity[m] = static_cast<uint8_t>(8 * m);
  struct Run { const char* name; std::shared_ptr<ShadeSetup> shade; RenderMode mode; };
  const Run runs[] = {{"unshaded", nullptr, RenderMode::kComposite},
                      {"shaded", shade, RenderMode::kComposite},
                      {"gradient opacity", gop, RenderMode::kComposite},
                      {"mip", nullptr, RenderMode::kMip}};
  for (const Run& r : runs) {
    RenderParams p;
    p.datapath = {12, Rounding::kTrunc};
    p.view = BasisFromAngles(30, 20);
    p.shade = r.shade;
    p.mode = r.mode;
    p.want_values = false;
    p = Validate(vol, map, p);
    const ViewSetup view = MakeViewSetup(vol, map, p);
    RcModes modes;
    modes.mode = r.mode;
    modes.data_bits = 12;
    if (r.shade) {
      const ShadeTables t = MakeShadeTables(*r.shade, ViewerDirection(p));
      modes.reflect = t.shade;
      modes.gradient_opacity = t.gradient_opacity;
      modes.refl_zero = t.reflect[kDirZero];
      if (t.shade) drv.UploadReflectance(t.reflect);
      if (t.gradient_opacity) drv.UploadGradientOpacity(t.fg);
    }
    // MIP skips nothing here (its map's clear run is not this occupancy).
    const bool skip = r.mode == RenderMode::kComposite;
    drv.UploadOccupancy(skip ? OccupancyWords(*view.skip, rc::kOccBits)
                             : std::vector<uint16_t>(rc::kOccWords, 0));
    const RcFrame frame = MakeRcFrame(*view.geo, vol.dims(), p.datapath, skip, StopRule(p).at,
                                      "test", modes);
    drv.WriteFrame(frame);
    drv.Run();
    RenderParams q = p;
    q.skip = skip;
    EXPECT_EQ(drv.ReadImage(frame, 12).data,
              MakeSoftwareRenderer()->Render(vol, map, q).accum.data) << r.name;
    const uint32_t cycles = pci.Read(rc::kCycles), samples = pci.Read(rc::kSamples);
    const uint32_t misses = pci.Read(rc::kMisses), bursts = pci.Read(rc::kBursts);
    EXPECT_GT(samples, 0u) << r.name;
    if (r.shade) {
      EXPECT_GE(cycles, 7ull * samples) << r.name;
    }
    std::printf("%u^3 at 30,20, %s: %u samples, %u clocks (%.2f a sample), %u cells missed, "
                "%u bursts\n", n, r.name, samples, cycles, double(cycles) / samples, misses,
                bursts);
  }
}

}  // namespace
}  // namespace vrc::host
