// SPDX-License-Identifier: MIT
// The software engines at any view direction (docs/DATAPATH.md "Any view
// direction"): a render worked out by hand, --view 0,0 against --dir +z,
// the engine against a plain walk of the contract's points through
// core's reference TrilinearSample, exact skipping on a scene where it
// removes most of the work, and "maximum" at the same points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "host/core/empty_space.h"
#include "host/core/error.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/view_world.h"
#include "host/engines/renderer.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

// The contract read literally: every k of k_lo .. k_hi, Inside() decides,
// TrilinearSample (not the engines' fast form) gives the value. Brute
// force: no skipping and no early stop.
AccumImage Reference(const Volume& vol, const MapTable& map, const ViewBasis& b,
                     const BBox& box, Datapath dp) {
  const ViewGeometry geo(vol, b, box);
  AccumImage out(geo.width(), geo.height(), dp.bits);
  for (uint32_t j = 0; j < geo.height(); ++j) {
    for (uint32_t i = 0; i < geo.width(); ++i) {
      Accum a;
      for (int64_t k = geo.k_lo(); k <= geo.k_hi(); ++k) {
        const Q16Point p = geo.Point(i, j, k);
        if (geo.Inside(p)) dp.Sample(a, map.entry(TrilinearSample(vol, p)));
      }
      out.set(i, j, a);
    }
  }
  return out;
}

RenderParams ViewParams(const ViewBasis& b, int bits, Rounding r, bool skip) {
  RenderParams p;
  p.view = b;
  p.datapath = {bits, r};
  p.skip = skip;
  return p;
}

TEST(ViewRender, HandWorkedTwoPixelImage) {
  // Volume 2 x 1 x 2, 8-bit: v(0,0,0) = 2, v(1,0,0) = 7, v(0,0,1) = 3,
  // v(1,0,1) = 6. Basis U = (1,0,0), V = (0,1,0), D = (1/2, 0, 1) in Q16.
  // u = c.U / 65536 over the corners: 0 .. 1 -> W = 2; v: 0 .. 0 -> H = 1;
  // k: c.D / 65536 in 0 .. 1.5 -> k = 0, 1.
  // Pixel 0: k = 0 at (0,0,0): voxel 2. k = 1 at (32768, 0, 65536):
  //   fx = 128, z0 = 1, fz = 0: s = (128 * 256 * 256 * (3 + 6) + 2^23) >> 24
  //   = (9 * 2^23 + 2^23) >> 24 = 5.
  // Pixel 1: k = 0 at (65536, 0, 0): voxel 7 (x0 = N - 1, fx = 0). k = 1 at
  //   (98304, 0, 65536): x above 65536, outside, no sample.
  // Map: 2 -> (200, 100, 0, a 64), 5 -> (0, 0, 255, a 128), 7 -> (255,
  // 255, 255, a 128), everything else transparent. 12 bits, trunc, ONE 2048:
  // pixel 0: w = 2048 * 64 >> 7 = 1024, R = 1024 * 200 >> 7 = 1600,
  //   G = 800; then w = 1024 * 128 >> 7 = 1024, A = 2048,
  //   B = 1024 * 255 >> 7 = 2040.
  // pixel 1: w = 2048, R = G = B = 2048 * 255 >> 7 = 4080, A = 2048.
  Volume vol(2, 1, 2, 8);
  vol.at(0, 0, 0) = 2;
  vol.at(1, 0, 0) = 7;
  vol.at(0, 0, 1) = 3;
  vol.at(1, 0, 1) = 6;
  MapTable map(8);
  map.set_entry(2, PackEntry(200, 100, 0, 64));
  map.set_entry(5, PackEntry(0, 0, 255, 128));
  map.set_entry(7, PackEntry(255, 255, 255, 128));
  ViewBasis b;
  b.d = {32768, 0, 65536};
  for (bool skip : {false, true}) {
    {
      const RenderResult r = MakeSoftwareRenderer()->Render(
          vol, map, ViewParams(b, 12, Rounding::kTrunc, skip));
      ASSERT_EQ(r.accum.width, 2u);
      ASSERT_EQ(r.accum.height, 1u);
      EXPECT_EQ(r.accum.at(0, 0), (Accum{1600, 800, 2040, 2048}))
          << "skip " << skip;
      EXPECT_EQ(r.accum.at(1, 0), (Accum{4080, 4080, 4080, 2048}))
          << "skip " << skip;
      EXPECT_EQ(r.stats.samples_total, 3u);
      EXPECT_TRUE(r.stats.view);
    }
  }
  // Maximum at the same points: pixel 0's second value is 4.5 exactly, the
  // table halfway between entries 4 (transparent) and 5: a = 0.5, B = 127.5
  // of 255. Opacity: 0.5 + 0.5 * 0.5 = 0.75; blue 0.5 * 0.5 * 0.5 = 0.125.
  const RenderResult m = MakeMaximumRenderer()->Render(
      vol, map, ViewParams(b, 12, Rounding::kTrunc, false));
  ASSERT_EQ(m.real.width, 2u);
  EXPECT_DOUBLE_EQ(m.real.data[3], 0.75);
  EXPECT_DOUBLE_EQ(m.real.data[2], 0.125);
  EXPECT_DOUBLE_EQ(m.real.data[0], 0.5 * 200 / 255.0);
}

TEST(ViewRender, ZeroZeroIsExactlyPlusZ) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 19, 13, 11, 12);
  const MapTable map = test::RandomMap(rng, 12);
  const ViewBasis zero = BasisFromAngles(0, 0);
  const BBox boxes[] = {BBox::Whole(vol), BBox{{3, 2, 1}, {17, 9, 10}}};
  for (const BBox& box : boxes) {
    for (int bits : {8, 12, 16}) {
      for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
        for (int mode = 0; mode < 4; ++mode) {
          // Skipping off and on, each by the general view path and by the
          // axis path (issue 30: 0,0 is rendered as --dir +z).
          const bool skip = mode % 2 != 0;
          RenderParams axis;
          axis.datapath = {bits, rd};
          axis.skip = skip;
          axis.bbox = box;
          RenderParams view = ViewParams(zero, bits, rd, skip);
          view.bbox = box;
          view.axis_views = mode >= 2;
          const RenderResult a = MakeSoftwareRenderer()->Render(vol, map, axis);
          const RenderResult v = MakeSoftwareRenderer()->Render(vol, map, view);
          // The view's image is the box's extent, placed at (u_lo, v_lo).
          ASSERT_EQ(v.accum.width, box.hi[0] - box.lo[0]);
          ASSERT_EQ(v.accum.height, box.hi[1] - box.lo[1]);
          ASSERT_EQ(v.stats.u_lo, box.lo[0]);
          ASSERT_EQ(v.stats.v_lo, box.lo[1]);
          for (uint32_t y = 0; y < v.accum.height; ++y) {
            for (uint32_t x = 0; x < v.accum.width; ++x) {
              ASSERT_EQ(v.accum.at(x, y),
                        a.accum.at(x + box.lo[0], y + box.lo[1]))
                  << "bits " << bits << " skip " << skip << " axis path "
                  << view.axis_views << " pixel " << x << "," << y;
            }
          }
          EXPECT_EQ(v.stats.samples_total, a.stats.samples_total);
        }
      }
    }
  }
}

// The engine at each of `angles`, every width of `widths`, both roundings,
// with and without skipping, against the contract read literally.
void ExpectViewsMatchTheContract(
    const Volume& vol, const MapTable& map,
    const std::vector<std::pair<double, double>>& angles,
    const std::vector<int>& widths) {
  for (const auto& [az, el] : angles) {
    const ViewBasis b = BasisFromAngles(az, el);
    for (int bits : widths) {
      for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
        const AccumImage want =
            Reference(vol, map, b, BBox::Whole(vol), {bits, rd});
        for (bool skip : {false, true}) {
          const RenderResult r = MakeSoftwareRenderer()->Render(
              vol, map, ViewParams(b, bits, rd, skip));
          ASSERT_EQ(r.accum.width, want.width);
          ASSERT_EQ(r.accum.height, want.height);
          EXPECT_EQ(r.accum.data, want.data)
              << SoftwareIsaName() << " view " << az << "," << el << " bits "
              << bits << " " << RoundingName(rd) << " skip " << skip;
        }
      }
    }
  }
}

// World views of a volume of spacing 1,1,2 (docs/DATAPATH.md "World-space views"): the
// engine's fast paths (every ISA) against the contract read literally, with
// the extent vectors' image and k range, with and without skipping.
TEST(ViewRender, WorldViewsAtSpacing112MatchTheContract) {
  std::mt19937 rng(vrc::test::Seed());
  Volume vol = vrc::test::RandomVolume(rng, 37, 29, 19, 12);
  vol.spacing = {1, 1, 2};
  const MapTable map = vrc::test::RandomMap(rng, 12);
  for (const auto& [az, el, up] :
       std::vector<std::tuple<double, double, Vec3>>{{30, 20, {0, -1, 0}},
                                                     {-60, 45, {0, 0, 1}},
                                                     {0, 90, {0, -1, 0}},
                                                     {123, -17, {0.3, 0.1, 1}}}) {
    const ViewBasis b = VoxelBasis(FrameFromAngles(az, el, up), vol.spacing, true);
    ASSERT_TRUE(b.world);
    for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
      const AccumImage want = Reference(vol, map, b, BBox::Whole(vol), {12, rd});
      for (bool skip : {false, true}) {
        const RenderResult r = MakeSoftwareRenderer()->Render(vol, map, ViewParams(b, 12, rd, skip));
        ASSERT_EQ(r.accum.width, want.width);
        ASSERT_EQ(r.accum.height, want.height);
        EXPECT_EQ(r.accum.data, want.data) << SoftwareIsaName() << " view " << az << "," << el
                                           << " " << RoundingName(rd) << " skip " << skip;
      }
    }
  }
}

TEST(ViewRender, AnglesMatchTheContractReadLiterally) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 21, 17, 14, 12);
  const MapTable map = test::RandomMap(rng, 12);
  ExpectViewsMatchTheContract(
      vol, map, {{30, 0}, {30, 20}, {45, 45}, {-60, 10}, {170, -35}, {90, 0}},
      {8, 12, 16});
}

TEST(ViewRender, BoxAndOddBasisMatchTheContract) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 16, 18, 20, 12);
  const MapTable map = test::RandomMap(rng, 12);
  const BBox box{{2, 3, 4}, {13, 15, 17}};
  ViewBasis b;  // neither unit nor orthogonal
  b.u = {50000, 10000, -20000};
  b.v = {-7000, 60000, 3000};
  b.d = {23456, -12345, 54321};
  for (bool skip : {false, true}) {
    RenderParams p = ViewParams(b, 12, Rounding::kNearest, skip);
    p.bbox = box;
    const RenderResult r = MakeSoftwareRenderer()->Render(vol, map, p);
    EXPECT_EQ(r.accum.data, Reference(vol, map, b, box, p.datapath).data)
        << "skip " << skip;
  }
}

// 16-bit voxels at the ends of their range (0, 1, 32767, 32768, 65534,
// 65535, ...), where the vector paths' tricks (voxels less 32768, the
// z stage split in signed 16-bit halves) meet their bounds: every engine
// path must still give the contract's integers.
TEST(ViewRender, ExtremeVoxelsMatchTheContract) {
  std::mt19937 rng(test::Seed());
  Volume vol(19, 13, 11, 16);
  const uint16_t ends[] = {0,     1,     255,   256,   32767,
                           32768, 32769, 65280, 65534, 65535};
  for (uint64_t i = 0; i < vol.size(); ++i) {
    vol.data()[i] = rng() % 10 < 7 ? ends[rng() % 10]
                                   : static_cast<uint16_t>(rng() & 0xffff);
  }
  const MapTable map = test::RandomMap(rng, 16);
  ExpectViewsMatchTheContract(
      vol, map, {{30, 20}, {45, 45}, {-17, 63}, {123, -8}}, {12, 16});
}

// A 96^3 volume, empty but for a ball of radius 10 off centre: skipping
// removes most of the samples, and must not change an integer.
TEST(ViewRender, SkippingIsExactAndSkipsMostOfTheWork) {
  Volume vol(96, 96, 96, 12);
  for (uint32_t z = 0; z < 96; ++z)
    for (uint32_t y = 0; y < 96; ++y)
      for (uint32_t x = 0; x < 96; ++x) {
        const double r = std::hypot(x - 40.0, y - 50.0, z - 45.0);
        if (r < 10)
          vol.at(x, y, z) = static_cast<uint16_t>(1000 + 300 * (10 - r));
      }
  MapTable map(12);
  for (uint32_t i = 1000; i < map.size(); ++i)
    map.set_entry(i, PackEntry(250, 120, 30, 40));
  for (const auto& an : {std::pair{30.0, 20.0}, std::pair{-45.0, 45.0},
                         std::pair{10.0, -70.0}}) {
    const ViewBasis b = BasisFromAngles(an.first, an.second);
    for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
      const RenderResult brute = MakeSoftwareRenderer()->Render(
          vol, map, ViewParams(b, 12, rd, false));
      const RenderResult fast =
          MakeSoftwareRenderer()->Render(vol, map, ViewParams(b, 12, rd, true));
      EXPECT_EQ(fast.accum.data, brute.accum.data)
          << an.first << "," << an.second;
      EXPECT_EQ(brute.stats.samples_visited, brute.stats.samples_total);
      EXPECT_LT(fast.stats.samples_visited * 10, fast.stats.samples_total)
          << "skipping should leave under a tenth of "
          << fast.stats.samples_total;
      EXPECT_GT(fast.stats.samples_visited, 0u);
      // The ball is seen: some pixel is not clear.
      EXPECT_NE(std::count(fast.accum.data.begin(), fast.accum.data.end(), 0),
                static_cast<long>(fast.accum.data.size()));
      const RenderResult mb =
          MakeMaximumRenderer()->Render(vol, map, ViewParams(b, 12, rd, false));
      const RenderResult mf =
          MakeMaximumRenderer()->Render(vol, map, ViewParams(b, 12, rd, true));
      EXPECT_EQ(mf.real.data, mb.real.data);
      EXPECT_LT(mf.stats.samples_visited * 10, mf.stats.samples_total);
    }
  }
}

// A sample whose floor corner lies in an empty block but whose + neighbour
// voxel (the next block) is visible must be composited: the border.
TEST(ViewRender, SkippingKeepsTheOneVoxelBorder) {
  Volume vol(32, 32, 32, 8);
  for (uint32_t z = 0; z < 32; ++z)
    for (uint32_t y = 0; y < 32; ++y)
      vol.at(16, y, z) = 200;  // plane x = 16: block 2's first
  // Every value but 0 visible: a sample between the empty block and the
  // plane is seen.
  MapTable map(8);
  for (uint32_t i = 1; i < map.size(); ++i)
    map.set_entry(i, PackEntry(255, 200, 100, 40));
  // Rays mostly along x, tilted, sample x = 15.x in block 1 (x 8 .. 15,
  // empty) with a weight on x = 16.
  ViewBasis b;
  b.u = {0, 65536, 0};
  b.v = {0, 0, 65536};
  b.d = {60000, 0, 26000};
  const RenderResult brute = MakeSoftwareRenderer()->Render(
      vol, map, ViewParams(b, 12, Rounding::kTrunc, false));
  const RenderResult fast = MakeSoftwareRenderer()->Render(
      vol, map, ViewParams(b, 12, Rounding::kTrunc, true));
  EXPECT_EQ(fast.accum.data, brute.accum.data);
}

TEST(ViewRender, EarlyStopIsExact) {
  std::mt19937 rng(test::Seed());
  const Volume vol = test::RandomVolume(rng, 24, 24, 24, 8);
  MapTable map(8);
  for (uint32_t i = 0; i < map.size(); ++i)
    map.set_entry(i, PackEntry(rng() % 256, 40, 7, 128));
  const ViewBasis b = BasisFromAngles(33, 21);
  const RenderResult brute = MakeSoftwareRenderer()->Render(
      vol, map, ViewParams(b, 12, Rounding::kTrunc, false));
  const RenderResult fast = MakeSoftwareRenderer()->Render(
      vol, map, ViewParams(b, 12, Rounding::kTrunc, true));
  EXPECT_EQ(fast.accum.data, brute.accum.data);
  // Every ray is opaque at its first sample.
  EXPECT_LT(fast.stats.samples_visited * 5, brute.stats.samples_visited);
}

// Random scenes of empty space in pieces of every size (a few balls of
// random values, a map transparent below a random cut), random views: the
// leaps and the stream (or the lockstep groups, under VRC_SOFTWARE_ISA)
// must give brute force's integers, and visit exactly the samples the
// per-sample rule keeps (ViewSkip::Skip, up to the stop at A = ONE), or,
// where the engine judged the lookups not worth it, every sample up to the
// stop. Some renders must take the lookups, some (vector paths) not.
TEST(ViewRender, LeapingIsExactOnRandomScenes) {
  std::mt19937 rng(test::Seed());
  int looked_up = 0, not_looked_up = 0;
  for (int t = 0; t < 24; ++t) {
    const uint32_t nx = 9 + rng() % 70, ny = 9 + rng() % 70, nz = 9 + rng() % 70;
    Volume vol(nx, ny, nz, t % 2 ? 8 : 12);
    const int balls = 1 + static_cast<int>(rng() % 4);
    for (int b = 0; b < balls; ++b) {
      const double cx = rng() % nx, cy = rng() % ny, cz = rng() % nz;
      const double r = 1 + rng() % (t % 3 == 0 ? 40 : 10);
      for (uint32_t z = 0; z < nz; ++z)
        for (uint32_t y = 0; y < ny; ++y)
          for (uint32_t x = 0; x < nx; ++x)
            if (std::hypot(x - cx, y - cy, z - cz) < r)
              vol.at(x, y, z) = static_cast<uint16_t>(1 + rng() % vol.max_value());
    }
    MapTable map(vol.bits());
    const uint32_t cut = rng() % (map.size() / 4);
    for (uint32_t v = cut; v < map.size(); ++v)
      map.set_entry(v, PackEntry(rng() % 256, rng() % 256, rng() % 256, rng() % 8));
    const ViewBasis b = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                        static_cast<double>(rng() % 180) - 90);
    const std::string what = std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                             std::to_string(nz) + " view " + b.ToString();
    const Datapath dp{12, Rounding::kTrunc};
    // The general view path, also where the angles happen to give an axis
    // view (seed 2647677579 draws 0,0): the --dir path it would take there
    // skips by its own rule, with counts of its own (axis_view_test.cc).
    RenderParams brute_p = ViewParams(b, 12, Rounding::kTrunc, false);
    RenderParams fast_p = ViewParams(b, 12, Rounding::kTrunc, true);
    brute_p.axis_views = fast_p.axis_views = false;
    const RenderResult brute = MakeSoftwareRenderer()->Render(vol, map, brute_p);
    // Every third scene with the lookups forced on (VRC_VIEW_LOOKUPS), so
    // that they are taken whatever the estimate says, and every sixth (on
    // the vector paths) forced off, so that the other count occurs whatever
    // the estimates of a seed's scenes say (seed 4116507516 on AVX2 drew 24
    // scenes whose estimates all took them); the rest as estimated.
    if (t % 3 == 1) setenv("VRC_VIEW_LOOKUPS", "always", 1);
    if (t % 6 == 2) setenv("VRC_VIEW_LOOKUPS", "never", 1);
    const RenderResult fast = MakeSoftwareRenderer()->Render(vol, map, fast_p);
    unsetenv("VRC_VIEW_LOOKUPS");
    ASSERT_EQ(fast.accum.data, brute.accum.data) << what;
    if (t % 6 == 0) {
      ASSERT_EQ(brute.accum.data, Reference(vol, map, b, BBox::Whole(vol), dp).data) << what;
    }
    // The two counts a render may give, the contract read literally.
    const MinMaxBlocks blocks(vol, 1);
    const EmptySpace empty(blocks, map);
    const ViewSkip skip(empty);
    const ViewGeometry geo(vol, b, BBox::Whole(vol));
    uint64_t kept = 0, all = 0;
    for (uint32_t j = 0; j < geo.height(); ++j) {
      for (uint32_t i = 0; i < geo.width(); ++i) {
        Accum a_kept, a_all;
        for (int64_t k = geo.k_lo(); k <= geo.k_hi(); ++k) {
          const Q16Point p = geo.Point(i, j, k);
          if (!geo.Inside(p)) continue;
          const uint32_t e = map.entry(TrilinearSample(vol, p));
          if (a_all.a < dp.One()) {
            dp.Sample(a_all, e);
            ++all;
          }
          if (a_kept.a < dp.One() && !skip.Skip(p)) {
            dp.Sample(a_kept, e);
            ++kept;
          }
        }
      }
    }
    if (kept != all && fast.stats.samples_visited == kept) ++looked_up;
    if (kept != all && fast.stats.samples_visited == all) ++not_looked_up;
    ASSERT_TRUE(fast.stats.samples_visited == kept || fast.stats.samples_visited == all)
        << what << ": visited " << fast.stats.samples_visited << ", kept " << kept
        << ", all " << all;
    EXPECT_EQ(fast.stats.samples_total, geo.SamplesInside()) << what;
  }
  EXPECT_GT(looked_up, 0);
  // (The scalar path always looks them up: it walks one ray at a time.)
  if (std::string(SoftwareIsaName()) != "scalar") {
    EXPECT_GT(not_looked_up, 0);
  }
}

// The volume read through before the bands (RenderView's warm items, ahead
// of the bands' on the same threads) changes nothing: every band is still
// rendered once, at every thread count, the same integers and counts as
// without it (VRC_VIEW_WARM=never) and as the contract read literally.
TEST(ViewRender, ReadingTheVolumeFirstKeepsEveryBand) {
  std::mt19937 rng(test::Seed());
  for (int t = 0; t < 6; ++t) {
    const uint32_t nx = 9 + rng() % 60, ny = 9 + rng() % 60, nz = 9 + rng() % 60;
    Volume vol(nx, ny, nz, 12);
    for (uint64_t i = 0; i < vol.size(); ++i) {
      vol.data()[i] = static_cast<uint16_t>(rng() % 4 ? 0 : rng() % vol.max_value());
    }
    MapTable map(vol.bits());
    for (uint32_t v = 1 + rng() % 100; v < map.size(); ++v)
      map.set_entry(v, PackEntry(rng() % 256, rng() % 256, rng() % 256, rng() % 4));
    const ViewBasis b = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                        static_cast<double>(rng() % 180) - 90);
    const std::string what = std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                             std::to_string(nz) + " view " + b.ToString();
    const AccumImage ref =
        Reference(vol, map, b, BBox::Whole(vol), Datapath{12, Rounding::kTrunc});
    for (const int threads : {1, 3}) {
      for (const bool skip : {false, true}) {
        RenderParams p = ViewParams(b, 12, Rounding::kTrunc, skip);
        p.axis_views = false;
        p.threads = threads;
        const RenderResult warm = MakeSoftwareRenderer()->Render(vol, map, p);
        setenv("VRC_VIEW_WARM", "never", 1);
        const RenderResult cold = MakeSoftwareRenderer()->Render(vol, map, p);
        unsetenv("VRC_VIEW_WARM");
        const std::string at = what + " threads " + std::to_string(threads) +
                               (skip ? " skip" : " no skip");
        ASSERT_EQ(warm.accum.data, ref.data) << at;
        ASSERT_EQ(cold.accum.data, ref.data) << at;
        EXPECT_EQ(warm.stats.samples_visited, cold.stats.samples_visited) << at;
        EXPECT_EQ(warm.stats.samples_total, cold.stats.samples_total) << at;
      }
    }
  }
}

// Above a megabyte of voxels (the L2 of a core here) the AVX-512 composite
// stream prefetches the cells its lanes will enter (every lane), and on one
// thread the bands go top to bottom instead of from the middle out: neither
// changes a result. The contract's integers at one thread and at two, with
// and without the prefetch (VRC_VIEW_PREFETCH=never), the same counts.
TEST(ViewRender, PrefetchingAndTheBandOrderKeepEveryInteger) {
  std::mt19937 rng(test::Seed());
  for (int t = 0; t < 3; ++t) {
    const uint32_t nx = 84 + rng() % 40, ny = 84 + rng() % 40, nz = 84 + rng() % 40;
    Volume vol(nx, ny, nz, 12);
    ASSERT_GT(vol.size() * 2, uint64_t{1} << 20);
    for (uint64_t i = 0; i < vol.size(); ++i) {
      vol.data()[i] = static_cast<uint16_t>(rng() % 3 ? 0 : rng() % vol.max_value());
    }
    MapTable map(vol.bits());
    for (uint32_t v = 1 + rng() % 400; v < map.size(); ++v)
      map.set_entry(v, PackEntry(rng() % 256, rng() % 256, rng() % 256, rng() % 3));
    const ViewBasis b = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                        static_cast<double>(rng() % 180) - 90);
    const std::string what = std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                             std::to_string(nz) + " view " + b.ToString();
    const AccumImage ref =
        Reference(vol, map, b, BBox::Whole(vol), Datapath{12, Rounding::kTrunc});
    for (const int threads : {1, 2}) {
      for (const bool skip : {false, true}) {
        RenderParams p = ViewParams(b, 12, Rounding::kTrunc, skip);
        p.axis_views = false;
        p.threads = threads;
        const RenderResult with = MakeSoftwareRenderer()->Render(vol, map, p);
        setenv("VRC_VIEW_PREFETCH", "never", 1);
        const RenderResult without = MakeSoftwareRenderer()->Render(vol, map, p);
        unsetenv("VRC_VIEW_PREFETCH");
        const std::string at = what + " threads " + std::to_string(threads) +
                               (skip ? " skip" : " no skip");
        ASSERT_EQ(with.accum.data, ref.data) << at;
        ASSERT_EQ(without.accum.data, ref.data) << at;
        EXPECT_EQ(with.stats.samples_visited, without.stats.samples_visited) << at;
        EXPECT_EQ(with.stats.samples_total, without.stats.samples_total) << at;
      }
    }
  }
}

// The AVX-512 composite stream reads a bricked copy of the volume where the
// caller keeps blocks (or under VRC_VIEW_BRICKS=always): the contract's
// integers and the same counts as reading the volume (VRC_VIEW_BRICKS=never),
// on odd sizes that leave every remainder of a brick (1 .. 40 a side, and
// one above the prefetch's megabyte), skipping on and off, one thread and
// two; then the same volume changed under new blocks (the bricks rebuilt,
// not the old ones read).
TEST(ViewRender, BricksKeepEveryInteger) {
  std::mt19937 rng(test::Seed());
  for (int t = 0; t < 9; ++t) {
    const bool big = t == 8;
    const uint32_t nx = big ? 91 + rng() % 20 : 1 + rng() % 40;
    const uint32_t ny = big ? 93 + rng() % 20 : 1 + rng() % 40;
    const uint32_t nz = big ? 77 + rng() % 20 : 1 + rng() % 40;
    Volume vol(nx, ny, nz, 12);
    if (big) {
      ASSERT_GT(vol.size() * 2, uint64_t{1} << 20);
    }
    MapTable map(vol.bits());
    for (uint32_t v = 1 + rng() % 100; v < map.size(); ++v)
      map.set_entry(v, PackEntry(rng() % 256, rng() % 256, rng() % 256, rng() % 4));
    const ViewBasis b = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                        static_cast<double>(rng() % 180) - 90);
    for (int change = 0; change < 2; ++change) {
      for (uint64_t i = 0; i < vol.size(); ++i) {
        vol.data()[i] = static_cast<uint16_t>(rng() % 3 ? 0 : rng() % vol.max_value());
      }
      const std::string what = std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                               std::to_string(nz) + " view " + b.ToString() +
                               (change ? " changed" : "");
      const AccumImage ref =
          Reference(vol, map, b, BBox::Whole(vol), Datapath{12, Rounding::kTrunc});
      const auto blocks = std::make_shared<const MinMaxBlocks>(vol, 1);
      for (const int threads : {1, 2}) {
        for (const bool skip : {false, true}) {
          RenderParams p = ViewParams(b, 12, Rounding::kTrunc, skip);
          p.axis_views = false;
          p.threads = threads;
          p.blocks = skip ? blocks : nullptr;
          const std::string at = what + " threads " + std::to_string(threads) +
                                 (skip ? " skip" : " no skip");
          setenv("VRC_VIEW_BRICKS", "never", 1);
          const RenderResult linear = MakeSoftwareRenderer()->Render(vol, map, p);
          setenv("VRC_VIEW_BRICKS", "always", 1);
          const RenderResult always = MakeSoftwareRenderer()->Render(vol, map, p);
          unsetenv("VRC_VIEW_BRICKS");
          const RenderResult kept = MakeSoftwareRenderer()->Render(vol, map, p);
          ASSERT_EQ(linear.accum.data, ref.data) << at;
          ASSERT_EQ(always.accum.data, ref.data) << at;
          ASSERT_EQ(kept.accum.data, ref.data) << at;
          for (const RenderResult* r : {&always, &kept}) {
            EXPECT_EQ(r->stats.samples_visited, linear.stats.samples_visited) << at;
            EXPECT_EQ(r->stats.samples_total, linear.stats.samples_total) << at;
          }
        }
      }
    }
  }
}

// The vector paths cut each ray's clear ends before compositing (by skip's
// blocks, and, where those are not looked up, by finer cells against the
// table's clear ends, both the low and the high one here); under a lossy
// stop the samples cut off a ray's end count as visited only where the ray
// did not stop. Brute force's integers, and one of the contract's two
// counts, each up to the stop.
TEST(ViewRender, CutRayEndsKeepIntegersAndCountsUnderALossyStop) {
  std::mt19937 rng(test::Seed());
  for (int t = 0; t < 12; ++t) {
    const uint32_t nx = 12 + rng() % 50, ny = 12 + rng() % 50, nz = 12 + rng() % 50;
    Volume vol(nx, ny, nz, 8);
    const double cx = rng() % nx, cy = rng() % ny, cz = rng() % nz;
    const double r = 3 + rng() % 12;
    for (uint32_t z = 0; z < nz; ++z)
      for (uint32_t y = 0; y < ny; ++y)
        for (uint32_t x = 0; x < nx; ++x)
          if (std::hypot(x - cx, y - cy, z - cz) < r)
            vol.at(x, y, z) = static_cast<uint16_t>(1 + rng() % 254);
    // Clear below `cut` and from `top` on; opaque enough between to stop.
    MapTable map(8);
    const uint32_t cut = 1 + rng() % 60, top = 150 + rng() % 100;
    for (uint32_t v = cut; v < top; ++v)
      map.set_entry(v, PackEntry(rng() % 256, rng() % 256, rng() % 256, 8 + rng() % 60));
    const ViewBasis b = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                        static_cast<double>(rng() % 180) - 90);
    const std::string what = std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                             std::to_string(nz) + " view " + b.ToString();
    RenderParams slow = ViewParams(b, 12, Rounding::kTrunc, false);
    RenderParams fast = ViewParams(b, 12, Rounding::kTrunc, true);
    slow.ert_threshold = fast.ert_threshold = 0.5;
    slow.axis_views = fast.axis_views = false;  // the view path, as above
    const RenderResult brute = MakeSoftwareRenderer()->Render(vol, map, slow);
    const RenderResult cut_ends = MakeSoftwareRenderer()->Render(vol, map, fast);
    ASSERT_EQ(cut_ends.accum.data, brute.accum.data) << what;
    const Datapath dp{12, Rounding::kTrunc};
    const uint32_t stop = StopRule(fast).at;
    const MinMaxBlocks blocks(vol, 1);
    const EmptySpace empty(blocks, map);
    const ViewSkip skip(empty);
    const ViewGeometry geo(vol, b, BBox::Whole(vol));
    uint64_t kept = 0, all = 0;
    for (uint32_t j = 0; j < geo.height(); ++j) {
      for (uint32_t i = 0; i < geo.width(); ++i) {
        Accum a_kept, a_all;
        for (int64_t k = geo.k_lo(); k <= geo.k_hi(); ++k) {
          const Q16Point p = geo.Point(i, j, k);
          if (!geo.Inside(p)) continue;
          const uint32_t e = map.entry(TrilinearSample(vol, p));
          if (a_all.a < stop) {
            dp.Sample(a_all, e);
            ++all;
          }
          if (a_kept.a < stop && !skip.Skip(p)) {
            dp.Sample(a_kept, e);
            ++kept;
          }
        }
      }
    }
    EXPECT_LT(brute.stats.samples_visited, geo.SamplesInside()) << what << ": no ray stopped";
    ASSERT_TRUE(cut_ends.stats.samples_visited == kept || cut_ends.stats.samples_visited == all)
        << what << ": visited " << cut_ends.stats.samples_visited << ", kept " << kept
        << ", all " << all;
  }
}

TEST(ViewRender, RefusesWhatTheViewCannotMake) {
  const Volume vol(9, 9, 9, 8);
  const MapTable map(8);
  RenderParams p =
      ViewParams(BasisFromAngles(30, 0), 12, Rounding::kTrunc, true);
  p.bbox = BBox{{5, 0, 0},
                {6, 9, 1}};  // one voxel thin on x and z: no pixel at 30,0
  EXPECT_THROW(MakeSoftwareRenderer()->Render(vol, map, p), Error);
  p.bbox = BBox{};
  p.view->d = {0, 0, 0};
  EXPECT_THROW(MakeSoftwareRenderer()->Render(vol, map, p), Error);
  EXPECT_THROW(MakeMaximumRenderer()->Render(vol, map, p), Error);
}

}  // namespace
}  // namespace vrc::host
