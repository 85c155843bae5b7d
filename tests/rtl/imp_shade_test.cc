// SPDX-License-Identifier: MIT
// The improved core's shading stage and MIP modes (rtl/improved/), the
// Verilated board of sim/board_imp.h (assertions and fault port) at B = 8,
// 12, 16, driven through the improved board's driver (host/driver/imp_driver.h): the contract's
// shading and MIP anchors (docs/DATAPATH.md, copied here by hand), random
// shaded rays against the contract's formulas written out below, unshaded
// renders bit for bit and clock for clock as before, the throughput of
// shaded rays, and a fault in the stage's registers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "host/core/datapath.h"
#include "host/core/error.h"
#include "host/core/map_table.h"
#include "host/driver/imp_driver.h"
#include "host/engines/rtl/board_device.h"
#include "sim/board_imp.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc::test {
namespace {

using host::Accum;
using host::ImpDriver;
using host::ImpPixel;
using host::RenderMode;
using host::Rounding;
using host::ShadedSample;
using host::ShadeTables;

// The board of one width (sim/board_imp.h) behind the driver.
struct Rig {
  explicit Rig(int b) : dev(sim::MakeBoardImp(b)), drv_(dev), bits(b) {
    if (bits != dev.board().bits()) throw std::runtime_error("no improved model built");
  }
  ImpDriver& drv() { return drv_; }
  uint64_t cycles() const { return dev.cycles(); }
  // Flips `bit` of the stage's register `reg` (Fd, Fs, a', R') as the
  // `nth` sample from now enters the stage.
  void FlipShadeAt(int nth, sim::Fault::Reg reg, int bit) {
    sim::Fault f;
    f.reg = reg;
    f.bit = bit;
    f.sample = dev.board().samples() + static_cast<uint64_t>(nth);
    dev.board().InjectFault(f);
  }
  host::BoardDevice dev;
  ImpDriver drv_;
  int bits = 0;
};
std::unique_ptr<Rig> MakeRig(int bits) { return std::make_unique<Rig>(bits); }

uint32_t Entry(uint32_t a, uint32_t r, uint32_t g, uint32_t b) {
  return a << 24 | r << 16 | g << 8 | b;
}
uint16_t Refl(uint32_t fd, uint32_t fs) { return static_cast<uint16_t>(fd << 8 | fs); }

// Identity tables: no shading, every Fg 128.
ShadeTables IdentityTables() {
  ShadeTables t;
  t.reflect.assign(host::kDirEntries, Refl(128, 0));
  t.fg.fill(128);
  return t;
}

// The anchors' scene: values 10, 20, 30, 40 carry the four entries; the
// samples' directions 100, 101, 300 and 16384 and magnitudes 0, 5, 7, 9
// carry their factors (M = 9 is given 128 by the table).
struct AnchorScene {
  host::MapTable map{8};
  ShadeTables tables = IdentityTables();
  std::vector<ShadedSample> samples;
  AnchorScene() {
    map.set_entry(10, Entry(64, 255, 128, 0));
    map.set_entry(20, Entry(100, 200, 100, 50));
    map.set_entry(30, Entry(127, 255, 255, 255));
    map.set_entry(40, Entry(3, 10, 20, 30));
    tables.shade = tables.gradient_opacity = true;
    tables.reflect[100] = Refl(102, 0);
    tables.reflect[101] = Refl(141, 40);
    tables.reflect[300] = Refl(26, 0);
    tables.reflect[host::kDirZero] = Refl(128, 0);
    tables.fg[5] = 96;
    samples = {{10, 100, 0}, {20, 101, 5}, {30, 300, 7}, {40, 16384, 9}};
  }
};

// docs/DATAPATH.md "The shaded sample", A, Cr, Cg, Cb after 1..4 samples,
// [width 8, 12, 16][trunc, nearest][after].
const Accum kShadedAnchors[3][2][4] = {
    {{{101, 51, 0, 64}, {174, 105, 38, 101}, {184, 115, 48, 127}, {184, 115, 48, 127}},
     {{102, 51, 0, 64}, {178, 107, 40, 102}, {189, 118, 51, 128}, {189, 118, 51, 128}}},
    {{{1624, 816, 0, 1024}, {2819, 1701, 628, 1624}, {2986, 1868, 795, 2044},
      {2986, 1868, 795, 2044}},
     {{1624, 816, 0, 1024}, {2819, 1707, 633, 1624}, {2990, 1878, 804, 2045},
      {2990, 1878, 804, 2045}}},
    {{{25984, 13056, 0, 16384}, {45109, 27231, 10050, 25984}, {47790, 29912, 12731, 32715},
      {47790, 29912, 12731, 32716}},
     {{25984, 13056, 0, 16384}, {45109, 27306, 10125, 25984}, {47843, 30040, 12859, 32715},
      {47843, 30040, 12859, 32716}}}};
// "MIP and MinIP": [width][rounding][m -> (100, 200, 100, 50), m -> (3, 10, 20, 30)].
const Accum kMipAnchors[3][2][2] = {
    {{{156, 78, 39, 100}, {0, 0, 0, 3}}, {{156, 78, 39, 100}, {0, 0, 1, 3}}},
    {{{2500, 1250, 625, 1600}, {3, 7, 11, 48}}, {{2500, 1250, 625, 1600}, {4, 8, 11, 48}}},
    {{{40000, 20000, 10000, 25600}, {60, 120, 180, 768}},
     {{40000, 20000, 10000, 25600}, {60, 120, 180, 768}}}};

int W(int bits) { return bits == 8 ? 0 : bits == 12 ? 1 : 2; }

class ImpShade : public ::testing::TestWithParam<int> {};

TEST_P(ImpShade, ContractShadingAnchors) {
  auto rig = MakeRig(GetParam());
  const AnchorScene s;
  ImpDriver& d = rig->drv();
  d.UploadTable(s.map);
  d.UploadShading(s.tables);
  for (int rnd = 0; rnd < 2; ++rnd) {
    d.SetRounding(rnd ? Rounding::kNearest : Rounding::kTrunc);
    for (int k = 0; k < 4; ++k) {
      d.StartPass(k + 1, 0);
      d.SendShaded(s.samples.data(), k + 1);
      const ImpPixel p = d.ReadImage(1, RenderMode::kComposite)[0];
      EXPECT_EQ(p.acc, kShadedAnchors[W(GetParam())][rnd][k])
          << "B=" << GetParam() << " round " << rnd << " after " << k + 1 << ": A " << p.acc.a
          << " Cr " << p.acc.r << " Cg " << p.acc.g << " Cb " << p.acc.b;
    }
  }
}

TEST_P(ImpShade, ContractMipAnchorsAndTheirValues) {
  auto rig = MakeRig(GetParam());
  AnchorScene s;
  s.map.set_entry(5, Entry(128, 1, 2, 3));
  s.map.set_entry(45, Entry(50, 60, 70, 80));
  s.map.set_entry(50, Entry(90, 9, 8, 7));
  ImpDriver& d = rig->drv();
  d.UploadTable(s.map);
  d.UploadShading(s.tables);  // on: MIP must ignore it
  const std::vector<ShadedSample> rays = {{10, 100, 5}, {20, 101, 5}, {5, 300, 5},
                                          {50, 101, 5}, {40, 101, 5}, {45, 101, 5}};
  for (int rnd = 0; rnd < 2; ++rnd) {
    d.SetRounding(rnd ? Rounding::kNearest : Rounding::kTrunc);
    d.SetMode(RenderMode::kMip);
    d.StartPass(3, 0);
    d.SendShaded(rays.data(), rays.size());
    std::vector<ImpPixel> img = d.ReadImage(2, RenderMode::kMip);
    EXPECT_EQ(img[0].acc, kMipAnchors[W(GetParam())][rnd][0]);
    EXPECT_EQ(img[0].m, 20);
    EXPECT_EQ(img[1].m, 50);
    d.SetMode(RenderMode::kMinip);
    d.StartPass(3, 0);
    d.SendShaded(rays.data(), rays.size());
    img = d.ReadImage(2, RenderMode::kMinip);
    EXPECT_EQ(img[1].acc, kMipAnchors[W(GetParam())][rnd][1]);
    EXPECT_EQ(img[0].m, 5);
    EXPECT_EQ(img[1].m, 40);
    // m's word pair: m, then 0.
    EXPECT_EQ(d.pci().Read(host::imp::kWindowB + 4 * (4 * 1 + 2)), 40u << 16);
  }
  d.SetMode(RenderMode::kComposite);
}

// The contract's shaded entry and one sample, written out here.
uint32_t ShadeRef(uint32_t e, uint16_t refl, uint32_t fg, uint32_t h) {
  const uint32_t fd = refl >> 8, fs = refl & 0xff;
  auto x = [&](uint32_t c) { return std::min<uint32_t>((c * fd + 255 * fs + h) / 128, 255); };
  const uint32_t a = ((e >> 24) * fg + h) / 128;
  return a << 24 | x((e >> 16) & 0xff) << 16 | x((e >> 8) & 0xff) << 8 | x(e & 0xff);
}

TEST_P(ImpShade, RandomShadedRaysMatchTheContract) {
  const uint64_t seed = TestSeed();
  std::mt19937_64 rng(seed);
  auto rig = MakeRig(GetParam());
  ImpDriver& d = rig->drv();
  host::MapTable map(8);
  for (uint32_t v = 0; v < 256; ++v) {
    map.set_entry(v, Entry(rng() % 129, rng() % 256, rng() % 256, rng() % 256));
  }
  ShadeTables t = IdentityTables();
  for (auto& r : t.reflect) r = static_cast<uint16_t>(rng());
  for (auto& f : t.fg) f = static_cast<uint8_t>(rng() % 129);
  t.shade = t.gradient_opacity = true;
  d.UploadTable(map);
  d.UploadShading(t);
  for (int pass = 0; pass < 6; ++pass) {
    const Rounding rnd = pass % 2 ? Rounding::kNearest : Rounding::kTrunc;
    const uint32_t len = 1 + static_cast<uint32_t>(rng() % 9), rays = 5 + rng() % 20;
    d.SetRounding(rnd);
    d.StartPass(len, 0);
    std::vector<ShadedSample> s(len * rays);
    for (auto& x : s) {
      x.value = static_cast<uint16_t>(rng() % 256);
      x.dir = static_cast<uint16_t>(rng() % 8 == 0 ? host::kDirZero : rng() % host::kDirZero);
      x.mag = static_cast<uint8_t>(rng());
    }
    d.SendShaded(s.data(), s.size());
    const std::vector<ImpPixel> img = d.ReadImage(rays, RenderMode::kComposite);
    const host::Datapath dp{GetParam(), rnd};
    const uint32_t h = rnd == Rounding::kNearest ? 64 : 0;
    for (uint32_t r = 0; r < rays; ++r) {
      Accum want;
      for (uint32_t i = 0; i < len; ++i) {
        const ShadedSample& x = s[r * len + i];
        dp.Sample(want, ShadeRef(map.entry(x.value), t.reflect[x.dir], t.fg[x.mag], h));
      }
      ASSERT_EQ(img[r].acc, want) << "pass " << pass << " ray " << r << " of " << len;
    }
  }
}

// Plain voxels with the shading registers on: the same image and the same
// clocks as with them off, and the same image as identity-shaded samples.
TEST_P(ImpShade, UnshadedRendersAreBitIdenticalAndAsFast) {
  const uint64_t seed = TestSeed();
  std::mt19937_64 rng(seed);
  auto rig = MakeRig(GetParam());
  ImpDriver& d = rig->drv();
  host::MapTable map(8);
  for (uint32_t v = 0; v < 256; ++v) {
    map.set_entry(v, Entry(rng() % 129, rng() % 256, rng() % 256, rng() % 256));
  }
  d.UploadTable(map);
  const uint32_t len = 7, rays = 40;
  std::vector<uint16_t> vox(len * rays);
  for (auto& v : vox) v = static_cast<uint16_t>(rng() % 256);
  auto render = [&](uint64_t* clocks) {
    d.StartPass(len, 0);
    const uint64_t c0 = rig->cycles();
    d.SendVoxels(vox.data(), vox.size());
    d.WaitIdle();
    *clocks = rig->cycles() - c0;
    return d.ReadImage(rays, RenderMode::kComposite);
  };
  uint64_t off = 0, on = 0, ident = 0;
  const std::vector<ImpPixel> a = render(&off);
  ShadeTables t = IdentityTables();
  for (auto& r : t.reflect) r = static_cast<uint16_t>(rng());
  for (auto& f : t.fg) f = static_cast<uint8_t>(rng() % 129);
  t.shade = t.gradient_opacity = true;
  d.UploadShading(t);
  const std::vector<ImpPixel> b = render(&on);
  ShadeTables id = IdentityTables();
  id.shade = id.gradient_opacity = true;
  d.UploadShading(id);
  d.StartPass(len, 0);
  std::vector<ShadedSample> s(vox.size());
  for (size_t i = 0; i < s.size(); ++i) {
    s[i] = {vox[i], static_cast<uint16_t>(rng() % host::kDirEntries),
            static_cast<uint8_t>(rng())};
  }
  const uint64_t c0 = rig->cycles();
  d.SendShaded(s.data(), s.size());
  d.WaitIdle();
  ident = rig->cycles() - c0;
  const std::vector<ImpPixel> c = d.ReadImage(rays, RenderMode::kComposite);
  const host::Datapath dp{GetParam(), Rounding::kTrunc};
  for (uint32_t r = 0; r < rays; ++r) {
    Accum want;
    for (uint32_t i = 0; i < len; ++i) dp.Sample(want, map.entry(vox[r * len + i]));
    ASSERT_EQ(a[r].acc, want) << "ray " << r;
    ASSERT_EQ(b[r].acc, want) << "ray " << r << ", shading registers on";
    ASSERT_EQ(c[r].acc, want) << "ray " << r << ", identity-shaded samples";
  }
  EXPECT_EQ(on, off);
  // Two clocks a sample: a shaded sample's two bus words keep up with the
  // sequencer (one word a clock), the reflectance reads with the pixel writer.
  std::printf("%u samples: plain %llu clocks, shaded %llu clocks\n", len * rays,
              static_cast<unsigned long long>(off), static_cast<unsigned long long>(ident));
  EXPECT_LE(ident, uint64_t{2} * len * rays + 16);
  EXPECT_GE(ident, uint64_t{2} * len * rays);
}

// A flipped bit of a' in the stage's register: sample 1 composites with
// a' = 65 instead of 64 (B = 8, trunc: A = 65, Cr = (65 * 203) >> 7 = 103).
TEST_P(ImpShade, FaultInTheShadingRegisterShows) {
  auto rig = MakeRig(GetParam());
  const AnchorScene s;
  ImpDriver& d = rig->drv();
  d.UploadTable(s.map);
  d.UploadShading(s.tables);
  d.SetRounding(Rounding::kTrunc);
  d.StartPass(1, 0);
  rig->FlipShadeAt(0, sim::Fault::kAlphaShaded, 0);
  d.SendShaded(s.samples.data(), 1);
  const Accum got = d.ReadImage(1, RenderMode::kComposite)[0].acc;
  const uint32_t scale = 1u << (GetParam() - 8);
  EXPECT_EQ(got.a, 65 * scale);
  EXPECT_EQ(got.r, (65 * scale * 203) >> 7);
  // Fd's low bit (102 -> 103) in the LO half: G' = (128 * 103) >> 7 = 103.
  d.StartPass(1, 0);
  rig->FlipShadeAt(0, sim::Fault::kFd, 0);
  d.SendShaded(s.samples.data(), 1);
  const Accum g = d.ReadImage(1, RenderMode::kComposite)[0].acc;
  EXPECT_EQ(g.g, (64 * scale * 103) >> 7);
  EXPECT_EQ(g.r, kShadedAnchors[W(GetParam())][0][0].r);
}

INSTANTIATE_TEST_SUITE_P(Widths, ImpShade, ::testing::Values(8, 12, 16));

// A device that only counts the transfers.
class CountingDevice final : public host::PciDevice {
 public:
  void Write32(uint32_t, uint32_t) override { ++writes; }
  uint32_t Read32(uint32_t) override { return 0; }
  void WriteRepeated16(uint32_t, const uint16_t*, size_t n, ptrdiff_t) override { writes += n; }
  uint64_t cycles() const override { return 0; }
  uint64_t writes = 0;
};

TEST(ImpDriver, RefusesBadTablesBeforeWritingAnything) {
  CountingDevice dev;
  ImpDriver d(dev);
  ShadeTables t = IdentityTables();
  t.shade = t.gradient_opacity = true;
  t.reflect.pop_back();
  EXPECT_THROW(d.UploadShading(t), host::Error);
  t = IdentityTables();
  t.shade = t.gradient_opacity = true;
  t.fg[200] = 129;
  EXPECT_THROW(d.UploadShading(t), host::Error);
  EXPECT_EQ(dev.writes, 0u);
  t.fg[200] = 128;
  d.UploadShading(t);
  // 8192 map words, REFL_ZERO, 256 table entries, SHADE.
  EXPECT_EQ(dev.writes, 8192u + 1 + 256 + 1);
}

TEST(ImpDriver, PassSizesAndWordFormats) {
  EXPECT_EQ(host::ImpPixelsPerPass(RenderMode::kComposite, false), 32768u);
  EXPECT_EQ(host::ImpPixelsPerPass(RenderMode::kComposite, true), 28672u);
  EXPECT_EQ(host::ImpPixelsPerPass(RenderMode::kMip, false), 16384u);
  EXPECT_EQ(host::ImpPixelsPerPass(RenderMode::kMinip, true), 16384u);
  uint32_t w[2];
  host::PackImpShadedSample(0xbeef, 16384, 255, w);
  EXPECT_EQ(w[0], 0x4000beefu);
  EXPECT_EQ(w[1], 0xffu);
  std::vector<uint16_t> refl(host::kDirEntries);
  for (uint32_t e = 0; e < refl.size(); ++e) refl[e] = static_cast<uint16_t>(e * 3);
  const std::vector<uint32_t> words = host::ImpReflectanceWords(refl);
  ASSERT_EQ(words.size(), 8192u);
  EXPECT_EQ(words[5], uint32_t{30} << 16 | 33);
  const uint32_t image[8] = {0x00010002, 0x00030004, 0x00050006, 0x00070008,
                             0x11112222, 0x33334444, 0xabcd0000, 0xffffffff};
  const ImpPixel p = host::DecodeImpPixel(image, 1, RenderMode::kMip);
  EXPECT_EQ(p.acc, (Accum{0x1111, 0x2222, 0x3333, 0x4444}));
  EXPECT_EQ(p.m, 0xabcd);
  EXPECT_EQ(host::DecodeImpPixel(image, 1, RenderMode::kComposite).acc, (Accum{5, 6, 7, 8}));
}

}  // namespace
}  // namespace vrc::test
