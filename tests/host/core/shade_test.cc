// SPDX-License-Identifier: MIT
// docs/DATAPATH.md "Shading": host/core/shade.h against the page's literal
// anchors (tests/contract_anchors.h) and, on random inputs, against a
// reference written differently here.
#include "host/core/shade.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "host/core/error.h"
#include "host/core/gradient_volume.h"
#include "host/core/view.h"
#include "tests/contract_anchors.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

constexpr int kBitsOfIndex[3] = {8, 12, 16};

Gradient G(int32_t x, int32_t y, int32_t z) { return Gradient{x, y, z}; }

TEST(Shade, DirectionAndMagnitudeAnchors) {
  for (const test::DirectionAnchor& a : test::kDirectionAnchors) {
    const Gradient g = G(a.gx, a.gy, a.gz);
    EXPECT_EQ(DirectionIndex(g), a.index) << a.gx << "," << a.gy << "," << a.gz;
    for (int r = 0; r < 3; ++r) {
      EXPECT_EQ(MagnitudeIndex(g, kBitsOfIndex[r]), a.magnitude[r])
          << a.gx << "," << a.gy << "," << a.gz << " r = " << kBitsOfIndex[r];
    }
  }
}

TEST(Shade, ReflectanceAnchors) {
  const std::array<double, 3> viewer = {0, 0, -1};  // --dir +z
  const double r2 = std::sqrt(0.5);
  for (int two = 0; two < 2; ++two) {
    for (const test::ReflectAnchor& a : test::kReflectAnchors) {
      ShadeSetup s;
      s.shade = true;
      s.two_sided = two == 1;
      if (!a.headlight) s.light = std::array<double, 3>{r2, 0, -r2};
      const uint32_t index = DirectionIndex(G(a.gx, a.gy, a.gz));
      ASSERT_EQ(index, a.index);
      const uint16_t e = ReflectanceEntry(s, viewer, index);
      const uint32_t fd = two ? a.fd2 : a.fd1, fs = two ? a.fs2 : a.fs1;
      EXPECT_EQ(e >> 8, fd) << "G " << a.gx << "," << a.gy << "," << a.gz
                            << (two ? " two-sided" : " one-sided");
      EXPECT_EQ(e & 0xff, fs) << "G " << a.gx << "," << a.gy << "," << a.gz
                              << (two ? " two-sided" : " one-sided");
      // The tables hold the same words.
      const ShadeTables t = MakeShadeTables(s, viewer);
      EXPECT_EQ(t.reflect[index], e);
    }
  }
}

TEST(Shade, TablesOffAreIdentities) {
  ShadeSetup s;  // nothing asked for
  EXPECT_FALSE(s.active());
  const ShadeTables t = MakeShadeTables(s, {0, 0, -1});
  ASSERT_EQ(t.reflect.size(), kDirEntries);
  for (uint16_t w : t.reflect) ASSERT_EQ(w, 128u << 8);
  for (uint8_t f : t.fg) ASSERT_EQ(f, 128u);
  s.gradient_opacity.assign(kMagEntries, 0);
  s.gradient_opacity[7] = 99;
  EXPECT_TRUE(s.active());
  const ShadeTables u = MakeShadeTables(s, {0, 0, -1});
  EXPECT_TRUE(u.gradient_opacity);
  EXPECT_FALSE(u.shade);
  EXPECT_EQ(u.fg[7], 99u);
  EXPECT_EQ(u.fg[8], 0u);
  s.gradient_opacity[3] = 129;
  EXPECT_THROW(MakeShadeTables(s, {0, 0, -1}), Error);
}

Volume AnchorVolume() {
  Volume v(4, 3, 2, 8);
  for (uint32_t z = 0; z < 2; ++z) {
    for (uint32_t y = 0; y < 3; ++y) {
      for (uint32_t x = 0; x < 4; ++x) v.at(x, y, z) = (7 * x * x + 13 * y + 29 * z) % 60;
    }
  }
  return v;
}

TEST(Shade, GradientAnchors) {
  const Volume v = AnchorVolume();
  EXPECT_EQ(v.data()[1], 7);  // x fastest: 0, 7, 28, 3, 13, 20, ...
  EXPECT_EQ(v.data()[4], 13);
  for (const test::GradientAnchor& a : test::kVoxelGradientAnchors) {
    const auto x = static_cast<uint32_t>(a.px), y = static_cast<uint32_t>(a.py),
               z = static_cast<uint32_t>(a.pz);
    EXPECT_EQ(VoxelGradient(v, x, y, z), G(a.gx, a.gy, a.gz)) << x << "," << y << "," << z;
    // On a voxel, the interpolated gradient is the voxel's.
    EXPECT_EQ(SampleGradient(v, a.px << 16, a.py << 16, a.pz << 16), G(a.gx, a.gy, a.gz));
  }
  for (const test::GradientAnchor& a : test::kSampleGradientAnchors) {
    const Gradient g = SampleGradient(v, a.px, a.py, a.pz);
    EXPECT_EQ(g, G(a.gx, a.gy, a.gz))
        << std::hex << a.px << "," << a.py << "," << a.pz << std::dec << ": got " << g.x
        << "," << g.y << "," << g.z;
  }
}

TEST(Shade, ShadedEntryAnchors) {
  for (const test::ShadeAnchorSample& s : test::kShadeSamples) {
    const uint32_t e = test::AnchorWord(s.entry);
    EXPECT_EQ(ShadeEntry(e, s.fd, s.fs, s.fg, Rounding::kTrunc), test::AnchorWord(s.trunc))
        << "entry " << s.entry.a << "," << s.entry.r << " trunc";
    EXPECT_EQ(ShadeEntry(e, s.fd, s.fs, s.fg, Rounding::kNearest),
              test::AnchorWord(s.nearest))
        << "entry " << s.entry.a << "," << s.entry.r << " nearest";
  }
}

TEST(Shade, ShadedAccumulatorAnchors) {
  for (const test::AnchorRow& row : test::kShadeRows) {
    const Datapath dp{row.bits, row.nearest ? Rounding::kNearest : Rounding::kTrunc};
    Accum acc;
    for (int i = 0; i < 4; ++i) {
      const test::ShadeAnchorSample& s = test::kShadeSamples[i];
      dp.Sample(acc, ShadeEntry(test::AnchorWord(s.entry), s.fd, s.fs, s.fg, dp.rounding));
      const test::AnchorState& want = row.after[i];
      EXPECT_EQ(acc, (Accum{want.r, want.g, want.b, want.a}))
          << "shaded " << test::AnchorName(row, i) << ": got A " << acc.a << " Cr " << acc.r
          << " Cg " << acc.g << " Cb " << acc.b;
    }
  }
}

TEST(Shade, MipAnchors) {
  for (const test::MipAnchorRow& row : test::kMipRows) {
    const Datapath dp{row.bits, row.nearest ? Rounding::kNearest : Rounding::kTrunc};
    for (int i = 0; i < 2; ++i) {
      Accum acc;
      dp.Sample(acc, test::AnchorWord(test::kMipEntries[i]));
      const test::AnchorState& want = row.acc[i];
      EXPECT_EQ(acc, (Accum{want.r, want.g, want.b, want.a}))
          << "MIP B=" << row.bits << (row.nearest ? " nearest" : " trunc") << " entry " << i;
      // w = a * 2^(B - 8), exact in both roundings.
      EXPECT_EQ(acc.a, test::kMipEntries[i].a << (row.bits - 8));
    }
  }
}

TEST(Shade, ModeNames) {
  for (RenderMode m : {RenderMode::kComposite, RenderMode::kMip, RenderMode::kMinip}) {
    EXPECT_EQ(ParseRenderMode(RenderModeName(m), "--mode"), m);
  }
  try {
    ParseRenderMode("max", "--mode");
    ADD_FAILURE() << "accepted --mode max";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--mode 'max'"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- references

// The direction index written another way: the fold spelt out per quadrant,
// and each cell found as the largest c with c * L <= 64 (X + L) (a search,
// not a division).
uint32_t RefDirection(int64_t gx, int64_t gy, int64_t gz) {
  const int64_t l = std::llabs(gx) + std::llabs(gy) + std::llabs(gz);
  if (l == 0) return 16384;
  int64_t x = gx, y = gy;
  if (gz < 0) {
    x = gx >= 0 ? l - std::llabs(gy) : std::llabs(gy) - l;
    y = gy >= 0 ? l - std::llabs(gx) : std::llabs(gx) - l;
  }
  auto cell = [l](int64_t c) {
    int64_t lo = 0, hi = 127;
    while (lo < hi) {  // the largest k in 0..127 with k * l <= 64 (c + l)
      const int64_t mid = (lo + hi + 1) / 2;
      if (mid * l <= 64 * (c + l)) lo = mid; else hi = mid - 1;
    }
    return lo;
  };
  return static_cast<uint32_t>(cell(y) * 128 + cell(x));
}

uint32_t RefMagnitude(int64_t gx, int64_t gy, int64_t gz, int r) {
  const uint64_t sq = gx * gx + gy * gy + gz * gz;
  uint64_t lo = 0, hi = 1u << 18;  // isqrt by bisection: 3 * 65535^2 < 2^36
  while (lo < hi) {
    const uint64_t mid = (lo + hi + 1) / 2;
    if (mid * mid <= sq) lo = mid; else hi = mid - 1;
  }
  return static_cast<uint32_t>(std::min<uint64_t>(lo / (uint64_t{1} << (r - 8)), 255));
}

// The shaded entry component by component, with 255 Fs as (Fs << 8) - Fs,
// as the datapath stage builds it, and division for the shift.
uint32_t RefShade(uint32_t a, uint32_t r, uint32_t g, uint32_t b, uint32_t fd, uint32_t fs,
                  uint32_t fg, bool nearest) {
  const uint32_t h = nearest ? 64 : 0;
  uint32_t out[3];
  const uint32_t in[3] = {r, g, b};
  for (int c = 0; c < 3; ++c) {
    const uint32_t v = (in[c] * fd + ((fs << 8) - fs) + h) / 128;
    out[c] = v > 255 ? 255 : v;
  }
  return (a * fg + h) / 128 << 24 | out[0] << 16 | out[1] << 8 | out[2];
}

TEST(Shade, RandomDirectionsAndMagnitudesMatchAReference) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> bits_d(8, 16);
  // The page measured 1.88 degrees over random directions; the true worst
  // of a cell is a little more (1.90 seen at G = -23, -21, 20): 2 is the bound.
  const double cos_worst = std::cos(2.0 * M_PI / 180);
  for (int n = 0; n < 200000; ++n) {
    const int r = bits_d(rng);
    const int32_t top = (1 << r) - 1;
    // Mostly small components (the map's edges and corners), some full range.
    const int32_t span = n % 3 == 0 ? top : n % 3 == 1 ? 3 : 40;
    std::uniform_int_distribution<int32_t> c(-std::min(span, top), std::min(span, top));
    const Gradient g = G(c(rng), c(rng), c(rng));
    const uint32_t idx = DirectionIndex(g);
    ASSERT_EQ(idx, RefDirection(g.x, g.y, g.z))
        << "seed " << seed << " G " << g.x << "," << g.y << "," << g.z;
    ASSERT_EQ(MagnitudeIndex(g, r), RefMagnitude(g.x, g.y, g.z, r))
        << "seed " << seed << " G " << g.x << "," << g.y << "," << g.z << " r " << r;
    if (idx == kDirZero) continue;
    // The cell's centre is within the map's worst angle of the gradient.
    const std::array<double, 3> d = CellDirection(idx);
    const double x = g.x, y = g.y, z = g.z;
    const double cosang = (d[0] * x + d[1] * y + d[2] * z) / std::sqrt(x * x + y * y + z * z);
    ASSERT_GE(cosang, cos_worst) << "seed " << seed << " G " << g.x << "," << g.y << ","
                                 << g.z << " index " << idx;
  }
}

TEST(Shade, RandomShadedEntriesMatchAReference) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> byte(0, 255), op(0, 128);
  for (int n = 0; n < 300000; ++n) {
    const uint32_t a = op(rng), r = byte(rng), g = byte(rng), b = byte(rng);
    const uint32_t fd = byte(rng), fs = n % 4 ? byte(rng) : 0, fg = op(rng);
    const bool nearest = n % 2;
    const uint32_t got = ShadeEntry(PackEntry(r, g, b, a), fd, fs, fg,
                                    nearest ? Rounding::kNearest : Rounding::kTrunc);
    ASSERT_EQ(got, RefShade(a, r, g, b, fd, fs, fg, nearest))
        << "seed " << seed << " entry " << a << "," << r << "," << g << "," << b << " Fd "
        << fd << " Fs " << fs << " Fg " << fg << (nearest ? " nearest" : " trunc");
    ASSERT_LE(EntryA(got), a);
    // Without shading or gradient opacity the stage is the identity.
    const uint32_t e = PackEntry(r, g, b, a);
    ASSERT_EQ(ShadeEntry(e, 128, 0, 128, nearest ? Rounding::kNearest : Rounding::kTrunc), e);
  }
}

TEST(Shade, RandomSampleGradientsMatchTheirCorners) {
  // At a Q16 point the gradient is the trilinear of its corners' voxel
  // gradients: rebuilt here from VoxelGradient alone, in doubles of the
  // exact integer sums, floored.
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  Volume v(5, 4, 3, 12);
  std::uniform_int_distribution<uint32_t> val(0, 4095);
  for (uint64_t i = 0; i < v.size(); ++i) v.data()[i] = static_cast<uint16_t>(val(rng));
  for (int n = 0; n < 20000; ++n) {
    int64_t p[3];
    for (int a = 0; a < 3; ++a) {
      std::uniform_int_distribution<int64_t> q(0, int64_t{v.dim(a) - 1} << 16);
      p[a] = q(rng);
    }
    long double s[3] = {0, 0, 0};
    for (int c = 0; c < 8; ++c) {
      uint32_t idx[3];
      long double w = 1;
      for (int a = 0; a < 3; ++a) {
        const uint32_t i0 = static_cast<uint32_t>(p[a] / 65536);
        const int f = static_cast<int>((p[a] % 65536) / 256);
        const bool up = (c >> a) & 1;
        idx[a] = up ? std::min(i0 + 1, v.dim(a) - 1) : i0;
        w *= up ? f : 256 - f;
      }
      const Gradient g = VoxelGradient(v, idx[0], idx[1], idx[2]);
      s[0] += w * g.x;
      s[1] += w * g.y;
      s[2] += w * g.z;
    }
    const Gradient want{static_cast<int32_t>(std::floor(s[0] / 16777216.0L + 0.5L)),
                        static_cast<int32_t>(std::floor(s[1] / 16777216.0L + 0.5L)),
                        static_cast<int32_t>(std::floor(s[2] / 16777216.0L + 0.5L))};
    const Gradient got = SampleGradient(v, p[0], p[1], p[2]);
    ASSERT_EQ(got, want) << "seed " << seed << " point " << p[0] << "," << p[1] << ","
                         << p[2];
  }
}

// host/core/gradient_volume.h: the engines' precomputed gradients give the
// contract's (VoxelGradient, SampleGradient) exactly, at every width and on
// volumes one voxel thin; NeighbourBounds bounds every sample's value.
TEST(Shade, GradientVolumeIsTheContractsGradient) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  for (int n = 0; n < 12; ++n) {
    const int bits = n % 3 == 0 ? 16 : 8 + static_cast<int>(rng() % 9);
    const uint32_t nx = 1 + rng() % 19, ny = 1 + rng() % 11, nz = 1 + rng() % 13;
    Volume v(nx, ny, nz, bits);
    for (uint64_t i = 0; i < v.size(); ++i) {
      // Extremes often: 0 and 2^r - 1 side by side give the largest |G|.
      const uint32_t r = rng() % 4;
      v.data()[i] = static_cast<uint16_t>(r == 0 ? 0 : r == 1 ? v.max_value()
                                                              : rng() % (v.max_value() + 1));
    }
    const GradientVolume gv(v, 2);
    ASSERT_TRUE(gv.Fits(v));
    for (uint32_t z = 0; z < nz; ++z) {
      for (uint32_t y = 0; y < ny; ++y) {
        for (uint32_t x = 0; x < nx; ++x) {
          ASSERT_EQ(gv.At(v.Index(x, y, z)), VoxelGradient(v, x, y, z))
              << "seed " << seed << " voxel " << x << "," << y << "," << z;
        }
      }
    }
    const MinMaxBlocks blocks(v, 2);
    const NeighbourBounds nb(blocks);
    for (int k = 0; k < 3000; ++k) {
      Q16Point p;
      for (int a = 0; a < 3; ++a) p[a] = static_cast<int64_t>(rng() % (uint64_t{v.dim(a) - 1} * 65536 + 1));
      const Gradient want = SampleGradient(v, p[0], p[1], p[2]);
      ASSERT_EQ(gv.Sample(p), want) << "seed " << seed << " bits " << bits << " point " << p[0]
                                    << "," << p[1] << "," << p[2];
      const std::array<double, 3> e = gv.SampleExact(p);
      // The exact trilinear is within the 8-bit weights' reach of the integer one.
      const double spread = 3.0 * 2 * v.max_value() / 256 + 1;
      EXPECT_NEAR(e[0], want.x, spread);
      const uint16_t s = TrilinearSample(v, p);
      const uint64_t b = nb.Block(p);
      ASSERT_LE(nb.min(b), s) << "seed " << seed;
      ASSERT_GE(nb.max(b), s) << "seed " << seed;
    }
    // On a voxel the exact gradient is the voxel's.
    const uint32_t x = rng() % nx, y = rng() % ny, z = rng() % nz;
    const std::array<double, 3> e = gv.SampleExact({int64_t{x} << 16, int64_t{y} << 16, int64_t{z} << 16});
    const Gradient g = VoxelGradient(v, x, y, z);
    EXPECT_EQ(e[0], g.x);
    EXPECT_EQ(e[1], g.y);
    EXPECT_EQ(e[2], g.z);
  }
}

TEST(Shade, ShadeStageIsTheTablesAndTheEntry) {
  ShadeSetup s;
  s.shade = true;
  s.gradient_opacity.assign(kMagEntries, 0);
  for (uint32_t m = 0; m < kMagEntries; ++m) s.gradient_opacity[m] = static_cast<uint8_t>(m / 2);
  const ShadeTables t = MakeShadeTables(s, {0, 0, -1});
  const ShadeStage st = ShadeStage::Of(t, 8, Rounding::kNearest);
  // Anchor row 1 of the reflectance map: G = (0, 0, 5), index 8256, (115, 38);
  // magnitude 5, Fg = 2.
  const uint32_t e = PackEntry(200, 100, 50, 128);
  EXPECT_EQ(st.Entry(e, G(0, 0, 5)), ShadeEntry(e, 115, 38, 2, Rounding::kNearest));
  const ShadeStage none = ShadeStage::Of(MakeShadeTables(ShadeSetup{}, {0, 0, -1}), 8,
                                         Rounding::kTrunc);
  EXPECT_EQ(none.reflect, nullptr);
  EXPECT_EQ(none.fg, nullptr);
  EXPECT_EQ(none.Entry(e, G(3, -4, 1)), e);
}

}  // namespace
}  // namespace vrc::host
