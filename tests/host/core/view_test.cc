// SPDX-License-Identifier: MIT
// Any view direction (host/core/view.h) against the literal numbers of
// docs/DATAPATH.md "Any view direction" and values worked out by
// hand here (each comment shows the arithmetic), not recomputed by the code
// under test.
#include "host/core/view.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/volume.h"

namespace vrc::host {
namespace {

uint32_t Seed() {
  const char* s = std::getenv("VRC_SEED");
  const uint32_t seed = s ? static_cast<uint32_t>(std::strtoul(s, nullptr, 10)) : std::random_device{}();
  std::printf("seed %u (VRC_SEED=%u to replay)\n", seed, seed);
  return seed;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ViewBasis, ContractsAxisViewAtZeroZero) {
  // docs/DATAPATH.md: az = el = 0 gives U = (65536,0,0), V = (0,65536,0), D = (0,0,65536).
  const ViewBasis b = BasisFromAngles(0, 0);
  EXPECT_EQ(b.u, (Q16Vec{65536, 0, 0}));
  EXPECT_EQ(b.v, (Q16Vec{0, 65536, 0}));
  EXPECT_EQ(b.d, (Q16Vec{0, 0, 65536}));
}

TEST(ViewBasis, AnglesRoundHalfAwayFromZero) {
  // cos 30 * 65536 = 32768 sqrt 3 = 56755.96 -> 56756; sin 30 * 65536 = 32768.
  ViewBasis b = BasisFromAngles(30, 0);
  EXPECT_EQ(b.u, (Q16Vec{56756, 0, -32768}));
  EXPECT_EQ(b.v, (Q16Vec{0, 65536, 0}));
  EXPECT_EQ(b.d, (Q16Vec{32768, 0, 56756}));
  // 45, 30: sin 45 = 0.7071068 -> 46341 (46340.95); sin 45 sin 30 -> 23170
  // (23170.48); sin 45 cos 30 = 0.6123724 -> 40132 (40132.43).
  b = BasisFromAngles(45, 30);
  EXPECT_EQ(b.u, (Q16Vec{46341, 0, -46341}));
  EXPECT_EQ(b.v, (Q16Vec{23170, 56756, 23170}));
  EXPECT_EQ(b.d, (Q16Vec{40132, -32768, 40132}));
  // Negative angles: -30, -45.
  b = BasisFromAngles(-30, -45);
  EXPECT_EQ(b.u, (Q16Vec{56756, 0, 32768}));
  EXPECT_EQ(b.v, (Q16Vec{23170, 46341, -40132}));
  EXPECT_EQ(b.d, (Q16Vec{-23170, 46341, 40132}));
  // A quarter turn: cos 90 is 6e-17 in double, 0 in Q16.
  b = BasisFromAngles(90, 0);
  EXPECT_EQ(b.u, (Q16Vec{0, 0, -65536}));
  EXPECT_EQ(b.d, (Q16Vec{65536, 0, 0}));
  EXPECT_EQ(ParseView("45,30"), BasisFromAngles(45, 30));
  EXPECT_EQ(BasisFromAngles(45, 30).ToString(), "46341,0,-46341,23170,56756,23170,40132,-32768,40132");
  EXPECT_EQ(ParseBasis("46341,0,-46341,23170,56756,23170,40132,-32768,40132"),
            BasisFromAngles(45, 30));
}

TEST(ViewBasis, BadViewsAndBasesAreNamed) {
  EXPECT_EQ(ErrorOf([] { ParseView("30"); }),
            "--view '30': expected AZ,EL in degrees (two finite numbers)");
  EXPECT_EQ(ErrorOf([] { ParseView("thirty,0"); }),
            "--view 'thirty,0': expected AZ,EL in degrees (two finite numbers)");
  EXPECT_EQ(ErrorOf([] { ParseView("nan,0"); }),
            "--view 'nan,0': expected AZ,EL in degrees (two finite numbers)");
  EXPECT_EQ(ErrorOf([] { ParseView("1e999,0"); }),
            "--view '1e999,0': expected AZ,EL in degrees (two finite numbers)");
  EXPECT_EQ(ErrorOf([] { ParseBasis("1,2,3"); }),
            "--basis '1,2,3': expected nine integers Ux,Uy,Uz,Vx,Vy,Vz,Dx,Dy,Dz");
  EXPECT_EQ(ErrorOf([] { ParseBasis("65536,0,0,0,65536,0,0,0,65537"); }),
            "--basis '65536,0,0,0,65536,0,0,0,65537': component 9 65537 is outside -65536..65536");
  EXPECT_EQ(ErrorOf([] { ParseBasis("65536,0,0,0,65536,0,0,0,1.5"); }),
            "--basis '65536,0,0,0,65536,0,0,0,1.5': component 9 '1.5' is not an integer");
  EXPECT_EQ(ErrorOf([] { ParseBasis("65536,0,0,0,0,0,0,0,65536"); }),
            "--basis V = (0,0,0): a zero-length vector");
  EXPECT_EQ(ErrorOf([] { ParseBasis("65536,0,0,0,65536,0,0,0,-65536"); }), "(no error)");
}

TEST(ViewGeometry, ExtentAndRayOfAThirtyDegreeView) {
  // 4^3 voxels, az 30: c.U = 56756 x - 32768 z over x, z in {0, 3}:
  // min -98304 -> u_lo = ceil(-1.5) = -1, max 170268 -> u_hi = floor(2.598) = 2,
  // W = 4; V gives rows 0..3; c.D = 32768 x + 56756 z, 0 .. 268572 -> k 0..4.
  Volume vol(4, 4, 4, 12);
  const ViewGeometry g(vol, BasisFromAngles(30, 0), BBox::Whole(vol));
  EXPECT_EQ(g.width(), 4u);
  EXPECT_EQ(g.height(), 4u);
  EXPECT_EQ(g.u_lo(), -1);
  EXPECT_EQ(g.v_lo(), 0);
  EXPECT_EQ(g.k_lo(), 0);
  EXPECT_EQ(g.k_hi(), 4);
  // Pixel (0, 0): P = -U + k D = (-56756 + 32768 k, 0, 32768 + 56756 k).
  // x in 0..196608 needs k >= 1.73, z in 0..196608 needs k <= 2.89: k = 2 only.
  int64_t a = 0, b = 0;
  ASSERT_TRUE(g.RayRange(0, 0, &a, &b));
  EXPECT_EQ(a, 2);
  EXPECT_EQ(b, 2);
  EXPECT_EQ(g.Point(0, 0, 2), (Q16Point{8780, 0, 146280}));
  EXPECT_TRUE(g.Inside(g.Point(0, 0, 2)));
  EXPECT_FALSE(g.Inside(g.Point(0, 0, 1)));
  EXPECT_FALSE(g.Inside(g.Point(0, 0, 3)));
  // The same inequalities for the columns u = -1, 0, 1, 2: k 2..2, 0..3,
  // 1..4, 2..2, so 1 + 4 + 4 + 1 samples a row, over 4 rows.
  EXPECT_EQ(g.SamplesInside(), 40u);
}

TEST(ViewGeometry, RayRangeIsExactlyTheInsideSamples) {
  std::mt19937 rng(Seed());
  for (int t = 0; t < 40; ++t) {
    Volume vol(1 + rng() % 9, 1 + rng() % 9, 1 + rng() % 9, 8);
    BBox box = BBox::Whole(vol);
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = rng() % vol.dim(a);
      box.hi[a] = box.lo[a] + 1 + rng() % (vol.dim(a) - box.lo[a]);
    }
    const ViewBasis basis = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                            static_cast<double>(rng() % 180) - 90);
    ViewGeometry* g = nullptr;
    try {
      g = new ViewGeometry(vol, basis, box);
    } catch (const Error&) {
      continue;  // a thin box may project to no pixel
    }
    for (uint32_t j = 0; j < g->height(); ++j) {
      for (uint32_t i = 0; i < g->width(); ++i) {
        int64_t first = 0, last = 0, a = 0, b = 0;
        bool seen = false;
        for (int64_t k = g->k_lo(); k <= g->k_hi(); ++k) {
          if (!g->Inside(g->Point(i, j, k))) continue;
          if (!seen) first = k;
          ASSERT_TRUE(!seen || last == k - 1) << "inside samples not one interval";
          seen = true;
          last = k;
        }
        const bool any = g->RayRange(i, j, &a, &b);
        ASSERT_EQ(any, seen) << basis.ToString() << " pixel " << i << "," << j;
        if (any) {
          ASSERT_EQ(a, first);
          ASSERT_EQ(b, last);
        }
      }
    }
    delete g;
  }
}

// RowRanges steps the divisions along a row: the same integers as
// RayRange at every pixel, for any part of a row, on random boxes and
// bases (any angle, and random integer bases with zero and negative
// components), and the count it returns is their samples.
TEST(ViewGeometry, RowRangesAreRayRangeAtEveryPixel) {
  std::mt19937 rng(Seed());
  int checked = 0;
  for (int t = 0; t < 400; ++t) {
    Volume vol(1 + rng() % 40, 1 + rng() % 40, 1 + rng() % 40, 8);
    BBox box = BBox::Whole(vol);
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = rng() % vol.dim(a);
      box.hi[a] = box.lo[a] + 1 + rng() % (vol.dim(a) - box.lo[a]);
    }
    ViewBasis basis = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                      static_cast<double>(rng() % 180) - 90);
    if (t % 3 == 0) {
      // Any nine components, a third of them 0.
      for (Q16Vec* v : {&basis.u, &basis.v, &basis.d}) {
        for (int a = 0; a < 3; ++a) {
          (*v)[a] = rng() % 3 == 0 ? 0 : static_cast<int32_t>(rng() % 131073) - 65536;
        }
        if (*v == Q16Vec{0, 0, 0}) (*v)[rng() % 3] = 65536;
      }
    }
    std::unique_ptr<ViewGeometry> g;
    try {
      g = std::make_unique<ViewGeometry>(vol, basis, box);
    } catch (const Error&) {
      continue;  // no pixel, or too large an image
    }
    const uint32_t w = g->width();
    const uint32_t i0 = static_cast<uint32_t>(rng() % w);
    const uint32_t n = 1 + static_cast<uint32_t>(rng() % (w - i0));
    std::vector<int64_t> first(n), last(n);
    for (uint32_t j = 0; j < g->height(); ++j) {
      const uint64_t count = g->RowRanges(i0, n, j, first.data(), last.data());
      uint64_t want = 0;
      for (uint32_t i = 0; i < n; ++i) {
        int64_t a = 0, b = 0;
        const bool any = g->RayRange(i0 + i, j, &a, &b);
        ASSERT_EQ(any, first[i] <= last[i])
            << basis.ToString() << " pixel " << i0 + i << "," << j;
        if (any) {
          ASSERT_EQ(first[i], a) << basis.ToString() << " pixel " << i0 + i << "," << j;
          ASSERT_EQ(last[i], b) << basis.ToString() << " pixel " << i0 + i << "," << j;
          want += static_cast<uint64_t>(b - a + 1);
          ++checked;
        }
      }
      ASSERT_EQ(count, want);
    }
  }
  EXPECT_GT(checked, 300);  // pixels with samples (seeds gave 700 to 5000)
}

TEST(ViewGeometry, ZeroZeroSamplesTheVoxelsOfPlusZ) {
  Volume vol(5, 3, 4, 16);
  for (uint32_t z = 0; z < 4; ++z)
    for (uint32_t y = 0; y < 3; ++y)
      for (uint32_t x = 0; x < 5; ++x) vol.at(x, y, z) = static_cast<uint16_t>(x * 7 + y * 1000 + z * 13001);
  BBox box;
  box.lo = {1, 0, 2};
  box.hi = {4, 2, 4};
  const ViewGeometry g(vol, BasisFromAngles(0, 0), box);
  ASSERT_EQ(g.width(), 3u);  // the box's own extent: x 1..3
  ASSERT_EQ(g.height(), 2u);
  for (uint32_t j = 0; j < 2; ++j) {
    for (uint32_t i = 0; i < 3; ++i) {
      int64_t a = 0, b = 0;
      ASSERT_TRUE(g.RayRange(i, j, &a, &b));
      EXPECT_EQ(a, 2);
      EXPECT_EQ(b, 3);
      for (int64_t k = a; k <= b; ++k) {
        EXPECT_EQ(TrilinearSample(vol, g.Point(i, j, k)),
                  vol.at(1 + i, j, static_cast<uint32_t>(k)));
      }
    }
  }
}

TEST(Trilinear, HandWorkedValues) {
  // vol = 10 x + 1000 z on 4^3 (linear, so the weighted sum is exact).
  Volume vol(4, 4, 4, 12);
  for (uint32_t z = 0; z < 4; ++z)
    for (uint32_t y = 0; y < 4; ++y)
      for (uint32_t x = 0; x < 4; ++x) vol.at(x, y, z) = static_cast<uint16_t>(10 * x + 1000 * z);
  // P = (8780, 0, 146280): x0 = 0, fx = 8780 >> 8 = 34; z0 = 2, fz = 571 & 255 = 59.
  // 10 * 34/256 + 1000 * (2 + 59/256) = 2231.797 -> (.. + 2^23) >> 24 = 2232.
  EXPECT_EQ(TrilinearSample(vol, {8780, 0, 146280}), 2232);
  // Rounding: a 0/1 step along z at fz = 64, 128, 192 -> 0.25, 0.5, 0.75 -> 0, 1, 1.
  Volume step(1, 1, 2, 8);
  step.at(0, 0, 0) = 0;
  step.at(0, 0, 1) = 1;
  EXPECT_EQ(TrilinearSample(step, {0, 0, 64 << 8}), 0);
  EXPECT_EQ(TrilinearSample(step, {0, 0, 128 << 8}), 1);
  EXPECT_EQ(TrilinearSample(step, {0, 0, 192 << 8}), 1);
  // The low 8 bits of the Q16 fraction do not count: 0x7fff is fz 127 -> 0.496 -> 0.
  EXPECT_EQ(TrilinearSample(step, {0, 0, 0x7fff}), 0);
  // All eight voxels: 0..7 at the cube's corners, the centre is their mean 3.5 -> 4.
  Volume cube(2, 2, 2, 8);
  for (uint32_t i = 0; i < 8; ++i) cube.at(i & 1, (i >> 1) & 1, i >> 2) = static_cast<uint16_t>(i);
  EXPECT_EQ(TrilinearSample(cube, {32768, 32768, 32768}), 4);
  // (0.25, 0.5, 0.75): value = x + 2 y + 4 z = 0.25 + 1 + 3 = 4.25 -> 4.
  EXPECT_EQ(TrilinearSample(cube, {16384, 32768, 49152}), 4);
}

TEST(Trilinear, ExactValueKeepsEveryFractionBit) {
  Volume step(1, 1, 2, 8);
  step.at(0, 0, 0) = 0;
  step.at(0, 0, 1) = 200;
  // 0x7fff / 65536 = 0.49998: 200 * that = 99.997, where the integer value,
  // which drops the low 8 bits (fz = 127), is (200 * 127 / 256 = 99.2) -> 99.
  EXPECT_DOUBLE_EQ(TrilinearExact(step, {0, 0, 0x7fff}), 200.0 * 0x7fff / 65536.0);
  EXPECT_EQ(TrilinearSample(step, {0, 0, 0x7fff}), 99);
  // At voxel centres both are the voxel.
  EXPECT_DOUBLE_EQ(TrilinearExact(step, {0, 0, 65536}), 200.0);
  Volume cube(2, 2, 2, 8);
  for (uint32_t i = 0; i < 8; ++i) cube.at(i & 1, (i >> 1) & 1, i >> 2) = static_cast<uint16_t>(i);
  // x + 2 y + 4 z at (0.25, 0.5, 0.75) = 4.25 exactly.
  EXPECT_DOUBLE_EQ(TrilinearExact(cube, {16384, 32768, 49152}), 4.25);
}

TEST(ViewGeometry, RefusesWhatCannotBeRendered) {
  Volume vol(8, 8, 8, 8);
  BBox thin = BBox::Whole(vol);
  thin.lo = {5, 0, 0};
  thin.hi = {6, 8, 1};
  // c.U = 5 * 56756 = 283780 at every corner: ceil 4.33 = 5 > floor 4.33 = 4.
  EXPECT_EQ(ErrorOf([&] { ViewGeometry(vol, BasisFromAngles(30, 0), thin); }),
            "view: the bounding box 5:6,0:8,0:1 projects to no pixel of the view "
            "56756,0,-32768,0,65536,0,32768,0,56756");
  Volume wide(20000, 1, 1, 8);
  EXPECT_EQ(ErrorOf([&] { ViewGeometry(wide, BasisFromAngles(0, 0), BBox::Whole(wide)); }),
            "view: the image would be 20000 x 1 pixels, above the limit of 16384 a side");
  ViewBasis zero;
  zero.d = {0, 0, 0};
  EXPECT_EQ(ErrorOf([&] { ViewGeometry(vol, zero, BBox::Whole(vol)); }),
            "--basis D = (0,0,0): a zero-length vector");
}

TEST(ViewGeometry, ANonUnitBasisIsTakenAsGiven) {
  // docs/DATAPATH.md "Any view direction", settled: the ranges divide by
  // 65536 whatever the vectors' lengths. 16^3 with D = (0, 0, 32768), half a
  // voxel a step: c.D / 65536 runs 0 .. 15 * 32768 / 65536 = 7.5, so k is
  // 0 .. 7 and the last sample sits at z = 7 * 32768 = 229376 (3.5 voxels):
  // the rays cover the front quarter of the volume only.
  Volume vol(16, 16, 16, 8);
  ViewBasis half;
  half.d = {0, 0, 32768};
  const ViewGeometry g(vol, half, BBox::Whole(vol));
  EXPECT_EQ(g.width(), 16u);
  EXPECT_EQ(g.height(), 16u);
  EXPECT_EQ(g.k_lo(), 0);
  EXPECT_EQ(g.k_hi(), 7);
  int64_t a = 0, b = 0;
  ASSERT_TRUE(g.RayRange(3, 4, &a, &b));
  EXPECT_EQ(a, 0);
  EXPECT_EQ(b, 7);
  EXPECT_EQ(g.Point(3, 4, 7), (Q16Point{3 * 65536, 4 * 65536, 229376}));
  EXPECT_EQ(g.SamplesInside(), 16u * 16u * 8u);
  // U = (32768, 0, 0): c.U / 65536 runs 0 .. 7.5, so 8 columns, half a voxel
  // apart: x = 0 .. 3.5, a quarter of the width.
  ViewBasis narrow;
  narrow.u = {32768, 0, 0};
  const ViewGeometry n(vol, narrow, BBox::Whole(vol));
  EXPECT_EQ(n.width(), 8u);
  EXPECT_EQ(n.u_lo(), 0);
  EXPECT_EQ(n.Point(7, 0, 0), (Q16Point{7 * 32768, 0, 0}));
  EXPECT_EQ(n.SamplesInside(), 8u * 16u * 16u);
  // Longer vectors (sqrt 2): U = (1, 0, -1), D = (1, 0, 1) and the box
  // 8:16,0:16,8:16. c.U / 65536 = x - z runs -7 .. 7: 15 columns; c.D / 65536
  // = x + z runs 16 .. 30 = k. But P = (u + k, y, k - u) needs
  // 8 <= k + u, k - u <= 15, so k <= 15: not one sample of the box.
  ViewBasis longer;
  longer.u = {65536, 0, -65536};
  longer.d = {65536, 0, 65536};
  BBox far = BBox::Whole(vol);
  far.lo = {8, 0, 8};
  const ViewGeometry l(vol, longer, far);
  EXPECT_EQ(l.width(), 15u);
  EXPECT_EQ(l.height(), 16u);
  EXPECT_EQ(l.k_lo(), 16);
  EXPECT_EQ(l.k_hi(), 30);
  EXPECT_EQ(l.SamplesInside(), 0u);
}

}  // namespace
}  // namespace vrc::host
