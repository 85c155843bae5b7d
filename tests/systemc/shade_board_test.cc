// SPDX-License-Identifier: MIT
// Shading, gradient opacity and MIP / MinIP on the SystemC boards (issue 28,
// docs/DATAPATH.md "Shading"): the improved board's shading stage and MODE
// against the software engine, integer for integer, at every built width,
// both roundings, along an axis and at an oblique view; the shading tables
// uploaded again when they change or a pass overwrote them; the MIP anchors
// through the engine; MIP on the 1998 board (the host's m a ray) and its
// refusal to shade; the paper's sphere shaded, timed beside unshaded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/shade.h"
#include "host/core/view.h"
#include "host/engines/renderer.h"
#include "host/engines/systemc/systemc_engine.h"
#include "host/io/generate.h"
#include "tests/systemc/sc_test_util.h"

namespace vrc::host {
namespace {

// What a scenario renders.
enum class Kind { kOneSided, kTwoSided, kGradientOpacity, kBoth, kMip, kMinip };
const char* KindName(Kind k) {
  switch (k) {
    case Kind::kOneSided: return "shade one-sided";
    case Kind::kTwoSided: return "shade two-sided, light";
    case Kind::kGradientOpacity: return "gradient opacity";
    case Kind::kBoth: return "shade and gradient opacity";
    case Kind::kMip: return "mip";
    default: return "minip";
  }
}

// A smooth field plus noise, so that gradients point every way and their
// magnitudes spread over the gradient-opacity table.
Volume SmoothVolume(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz, int bits) {
  Volume v(nx, ny, nz, bits);
  const double top = v.max_value();
  const double cx = nx / 2.0, cy = ny / 2.0, cz = nz / 2.0;
  for (uint32_t z = 0; z < nz; ++z) {
    for (uint32_t y = 0; y < ny; ++y) {
      for (uint32_t x = 0; x < nx; ++x) {
        const double r = std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) +
                                   (z - cz) * (z - cz));
        const double f = 0.5 + 0.5 * std::cos(r * 0.9) + 0.15 * (rng() % 100) / 100.0;
        v.at(x, y, z) = static_cast<uint16_t>(std::min(top, std::max(0.0, f * top * 0.85)));
      }
    }
  }
  return v;
}

std::vector<uint8_t> RandomGradientOpacity(std::mt19937& rng) {
  std::vector<uint8_t> fg(kMagEntries);
  for (auto& f : fg) f = static_cast<uint8_t>(rng() % 129);
  return fg;
}

RenderParams Params(Kind k, int bits, Rounding r, bool oblique, std::mt19937& rng) {
  RenderParams p;
  p.datapath.bits = bits;
  p.datapath.rounding = r;
  if (oblique) {
    p.view = BasisFromAngles(30, 20);
  } else {
    p.dir = ParseDirection("-y", "dir");
  }
  if (k == Kind::kMip) p.mode = RenderMode::kMip;
  if (k == Kind::kMinip) p.mode = RenderMode::kMinip;
  if (p.mode != RenderMode::kComposite) return p;
  auto s = std::make_shared<ShadeSetup>();
  s->shade = k != Kind::kGradientOpacity;
  s->two_sided = k == Kind::kTwoSided;
  if (k == Kind::kTwoSided) s->light = std::array<double, 3>{0.6, -0.48, 0.64};
  if (k == Kind::kGradientOpacity || k == Kind::kBoth) s->gradient_opacity = RandomGradientOpacity(rng);
  p.shade = s;
  return p;
}

// Every kind at every built width, both roundings, along -y and at an
// angle: the improved board equals the software engine (accumulators, and
// each ray's m in MIP / MinIP), and the stage did something (a shaded image
// differs from the unshaded one).
void CheckAgainstSoftware(const std::vector<Kind>& kinds) {
  const unsigned seed = test::Seed();
  std::mt19937 rng(seed);
  SystemcOptions o;
  o.board = BoardKind::kImproved;
  auto sc = MakeSystemcRenderer(o);
  auto sw = MakeSoftwareRenderer();
  for (int bits : SystemcWidths()) {
    const Volume vol = SmoothVolume(rng, 13, 11, 9, bits);
    MapTable map = test::RandomMap(rng, bits);
    for (uint32_t i = 0; i < map.size() / 8; ++i) map.set_entry(i, map.entry(i) & 0x00ffffffu);
    for (Kind k : kinds) {
      for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
        for (bool oblique : {false, true}) {
          const RenderParams p = Params(k, bits, r, oblique, rng);
          const std::string what = std::string(KindName(k)) + " B=" + std::to_string(bits) +
                                   " " + RoundingName(r) + (oblique ? " view 30,20" : " -y") +
                                   " seed " + std::to_string(seed);
          const RenderResult a = sc->Render(vol, map, p);
          const RenderResult b = sw->Render(vol, map, p);
          ASSERT_EQ(test::FirstDifference(a.accum, b.accum), "") << what;
          EXPECT_EQ(a.engine, "systemc");
          EXPECT_GT(a.stats.modeled_seconds, 0) << what;
          if (p.mode != RenderMode::kComposite) {
            ASSERT_EQ(a.values.size(), uint64_t{a.accum.width} * a.accum.height) << what;
            EXPECT_EQ(a.values, b.values) << what;
            uint64_t nonzero = 0;
            for (uint16_t m : a.values) nonzero += m != 0;
            EXPECT_GT(nonzero, a.values.size() / 2) << what;
          } else {
            EXPECT_TRUE(a.values.empty()) << what;
            RenderParams plain = p;
            plain.shade.reset();
            const RenderResult u = sw->Render(vol, map, plain);
            EXPECT_NE(test::FirstDifference(a.accum, u.accum), "") << what << ": as unshaded";
          }
        }
      }
    }
  }
}

TEST(SystemcShade, ShadedOneAndTwoSidedMatchSoftware) {
  CheckAgainstSoftware({Kind::kOneSided, Kind::kTwoSided});
}

TEST(SystemcShade, GradientOpacityAloneAndWithShadingMatchSoftware) {
  CheckAgainstSoftware({Kind::kGradientOpacity, Kind::kBoth});
}

TEST(SystemcShade, MipAndMinipMatchSoftware) { CheckAgainstSoftware({Kind::kMip, Kind::kMinip}); }

// The board keeps its shading tables between renders: a new light is a new
// reflectance map, a new gradient-opacity table is loaded, an unshaded
// render of more than 28K pixels and a MIP render of more than 14K both
// write their image over the map's words in bank B, so the next shaded
// render uploads it again. Each render equals the software engine's.
TEST(SystemcShade, TablesUploadedAgainWhenChangedOrOverwritten) {
  std::mt19937 rng(test::Seed());
  SystemcOptions o;
  o.board = BoardKind::kImproved;
  auto sc = MakeSystemcRenderer(o);
  auto sw = MakeSoftwareRenderer();
  const Volume small = SmoothVolume(rng, 10, 9, 8, 12);
  const Volume wide = SmoothVolume(rng, 256, 128, 2, 12);  // 32768 rays along z
  const MapTable map = test::RandomMap(rng, 12);
  auto lit = [&](std::array<double, 3> light, bool gopac) {
    RenderParams p;
    p.view = BasisFromAngles(-40, 25);
    auto s = std::make_shared<ShadeSetup>();
    s->shade = true;
    s->light = light;
    if (gopac) s->gradient_opacity = RandomGradientOpacity(rng);
    p.shade = s;
    return p;
  };
  auto same = [&](const Volume& vol, const RenderParams& p, const char* what) {
    const RenderResult a = sc->Render(vol, map, p);
    const RenderResult b = sw->Render(vol, map, p);
    EXPECT_EQ(test::FirstDifference(a.accum, b.accum), "") << what;
    return LastUploadModeledSeconds();
  };
  const RenderParams a = lit({1, 0, 0}, true), b = lit({0, 0.6, -0.8}, true);
  same(small, a, "light +x");
  EXPECT_EQ(same(small, a, "light +x again"), 0) << "nothing changed: nothing uploaded";
  EXPECT_GT(same(small, b, "light (0, 0.6, -0.8), another gradient opacity"), 0);
  EXPECT_GT(same(small, a, "light +x once more"), 0);
  RenderParams flat;
  flat.dir = ParseDirection("+z", "dir");
  same(wide, flat, "unshaded, 32768 pixels a pass");
  EXPECT_GT(same(small, a, "light +x after the unshaded pass"), 0);
  EXPECT_EQ(same(small, a, "and again"), 0);
  RenderParams mip = flat;
  mip.mode = RenderMode::kMip;
  mip.bbox.lo = {0, 0, 0};
  mip.bbox.hi = {120, 128, 2};  // 15360 rays in the image: more than 14K
  same(wide, mip, "mip, 15360 pixels");
  EXPECT_GT(same(small, a, "light +x after the MIP pass"), 0);
  // The wide volume shaded: 32768 rays, two passes of at most 28K.
  RenderParams wide_lit = lit({1, 0, 0}, false);
  wide_lit.view.reset();
  wide_lit.dir = ParseDirection("-z", "dir");
  same(wide, wide_lit, "wide, shaded, two passes");
}

// docs/DATAPATH.md "MIP and MinIP", literal numbers: a ray whose largest
// (smallest) value has entry (100, 200, 100, 50) ((3, 10, 20, 30)) ends as
// that one sample on cleared accumulators; on both boards (the 1998 one
// composites the host's m).
TEST(SystemcShade, MipAnchorsOnBothBoards) {
  Volume vol(2, 1, 5, 8);
  const uint16_t mip_ray[5] = {1, 7, 9, 4, 2}, minip_ray[5] = {8, 5, 3, 6, 9};
  for (uint32_t z = 0; z < 5; ++z) {
    vol.at(0, 0, z) = mip_ray[z];
    vol.at(1, 0, z) = minip_ray[z];
  }
  MapTable map(8);
  for (uint32_t i = 0; i < map.size(); ++i) map.set_entry(i, PackEntry(11, 22, 33, 44));
  const test::AnchorEntry hi = test::kMipEntries[0], lo = test::kMipEntries[1];
  map.set_entry(9, test::AnchorWord(hi));
  map.set_entry(3, test::AnchorWord(lo));
  for (BoardKind board : {BoardKind::kImproved, BoardKind::kPaper}) {
    SystemcOptions o;
    o.board = board;
    auto sc = MakeSystemcRenderer(o);
    for (const test::MipAnchorRow& row : test::kMipRows) {
      ASSERT_TRUE(SystemcWidthAvailable(row.bits)) << "no SystemC board of B = " << row.bits;
      for (RenderMode mode : {RenderMode::kMip, RenderMode::kMinip}) {
        RenderParams p;
        p.dir = ParseDirection("+z", "dir");
        p.mode = mode;
        p.datapath.bits = row.bits;
        p.datapath.rounding = row.nearest ? Rounding::kNearest : Rounding::kTrunc;
        const RenderResult r = sc->Render(vol, map, p);
        const uint32_t u = mode == RenderMode::kMip ? 0 : 1;
        const test::AnchorState& w = row.acc[u];
        EXPECT_EQ(r.accum.at(u, 0), (Accum{w.r, w.g, w.b, w.a}))
            << BoardName(board) << " " << RenderModeName(mode) << " B=" << row.bits
            << (row.nearest ? " nearest" : " trunc");
        ASSERT_EQ(r.values.size(), 2u);
        EXPECT_EQ(r.values[u], mode == RenderMode::kMip ? 9 : 3) << BoardName(board);
      }
    }
  }
}

// The 1998 board has no shading stage: one line naming the core that has.
// Its MIP and MinIP (the host's m a ray, composited on the board) equal the
// software engine's, along an axis and at an angle.
TEST(SystemcShade, PaperBoardRefusesShadingAndDoesMip) {
  std::mt19937 rng(test::Seed());
  SystemcOptions o;
  o.board = BoardKind::kPaper;
  auto sc = MakeSystemcRenderer(o);
  auto sw = MakeSoftwareRenderer();
  const Volume vol = SmoothVolume(rng, 9, 8, 7, 12);
  const MapTable map = test::RandomMap(rng, 12);
  for (Kind k : {Kind::kOneSided, Kind::kGradientOpacity}) {
    const RenderParams p = Params(k, 12, Rounding::kTrunc, false, rng);
    try {
      sc->Render(vol, map, p);
      ADD_FAILURE() << KindName(k) << " rendered on the 1998 board";
    } catch (const UsageError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_EQ(m.rfind(k == Kind::kOneSided ? "--shade: " : "--gradient-opacity: ", 0), 0u) << m;
      EXPECT_NE(m.find("--core improved"), std::string::npos) << m;
      EXPECT_NE(m.find("'single'"), std::string::npos) << m;
    }
  }
  for (Kind k : {Kind::kMip, Kind::kMinip}) {
    for (bool oblique : {false, true}) {
      const RenderParams p = Params(k, 12, Rounding::kNearest, oblique, rng);
      const RenderResult a = sc->Render(vol, map, p);
      const RenderResult b = sw->Render(vol, map, p);
      EXPECT_EQ(test::FirstDifference(a.accum, b.accum), "") << KindName(k) << oblique;
      EXPECT_EQ(a.values, b.values) << KindName(k) << oblique;
      EXPECT_GT(a.stats.modeled_seconds, 0);
    }
  }
}

// The paper's sphere (vrc generate sphere) with the gray map, as in
// docs/BOARD.md's table: shaded (the headlight) on the improved board,
// bit-exact with the software engine, and its modeled time beside the
// unshaded render's. A shaded sample is two bus words against a plain one's
// half, so the FIFO takes four times the words; the board keeps its two
// clocks a sample.
TEST(SystemcShade, PaperSphereShadedAndTimed) {
  const Volume vol = GenerateSphere(SphereOptions{});
  const MapTable map = PresetMap("gray", 16);
  SystemcOptions o;
  o.board = BoardKind::kImproved;
  auto sc = MakeSystemcRenderer(o);
  auto sw = MakeSoftwareRenderer();
  for (const char* dir : {"+x", "-z"}) {
    RenderParams plain;
    plain.dir = ParseDirection(dir, "dir");
    RenderParams lit = plain;
    auto s = std::make_shared<ShadeSetup>();
    s->shade = true;
    lit.shade = s;
    const RenderResult u = sc->Render(vol, map, plain);
    const RenderResult r = sc->Render(vol, map, lit);
    const double upload = LastUploadModeledSeconds();
    const RenderResult w = sw->Render(vol, map, lit);
    ASSERT_EQ(test::FirstDifference(r.accum, w.accum), "") << dir;
    EXPECT_NE(test::FirstDifference(r.accum, u.accum), "") << dir;
    std::printf("improved board, 128^3 sphere %s: unshaded modeled %.4f s (%llu writes, %llu "
                "reads); shaded %.4f s (%llu writes, %llu reads; tables uploaded before in "
                "%.4f s)\n",
                dir, u.stats.modeled_seconds,
                static_cast<unsigned long long>(u.stats.bus_writes),
                static_cast<unsigned long long>(u.stats.bus_reads), r.stats.modeled_seconds,
                static_cast<unsigned long long>(r.stats.bus_writes),
                static_cast<unsigned long long>(r.stats.bus_reads), upload);
    RenderParams mip = plain;
    mip.mode = RenderMode::kMip;
    const RenderResult m = sc->Render(vol, map, mip);
    const RenderResult mw = sw->Render(vol, map, mip);
    EXPECT_EQ(test::FirstDifference(m.accum, mw.accum), "") << dir;
    EXPECT_EQ(m.values, mw.values) << dir;
    std::printf("improved board, 128^3 sphere %s: MIP modeled %.4f s (%llu writes, %llu reads)\n",
                dir, m.stats.modeled_seconds,
                static_cast<unsigned long long>(m.stats.bus_writes),
                static_cast<unsigned long long>(m.stats.bus_reads));
    // One pass of 16K pixels, four words each read back.
    EXPECT_EQ(m.stats.bus_reads, 4u * 128 * 128) << dir;
    // Four times the FIFO words (a shaded sample two, a plain one half).
    EXPECT_GT(r.stats.bus_writes, 3 * u.stats.bus_writes) << dir;
    EXPECT_EQ(r.stats.bus_reads, u.stats.bus_reads) << dir;  // one pass, 2 words a pixel
    // Not faster than the board's two clocks a sample, nor than unshaded.
    EXPECT_GT(r.stats.modeled_seconds, 2.0 * 128 * 128 * 128 / (100e6 / 3));
    EXPECT_GE(r.stats.modeled_seconds, u.stats.modeled_seconds) << dir;
  }
}

// The same sphere opaque white inside, lit from +x and seen along +z: bright
// on its +x side (ka + kd cos, about 0.64 of white forty voxels out), dark
// on its -x side (the ambient 0.2), on the board as in software.
TEST(SystemcShade, PaperSphereLitFromPlusXIsBrightOnItsPlusXSide) {
  const Volume vol = GenerateSphere(SphereOptions{});
  MapTable map(16);
  const uint32_t inside = vol.at(64, 64, 64), outside = vol.at(0, 0, 0);
  ASSERT_GT(inside, outside);
  for (uint32_t i = 0; i < map.size(); ++i) {
    map.set_entry(i, i >= (inside + outside) / 2 ? PackEntry(255, 255, 255, 128) : 0);
  }
  RenderParams p;
  p.dir = ParseDirection("+z", "dir");
  auto s = std::make_shared<ShadeSetup>();
  s->shade = true;
  s->light = std::array<double, 3>{1, 0, 0};
  p.shade = s;
  SystemcOptions o;
  o.board = BoardKind::kImproved;
  const RenderResult r = MakeSystemcRenderer(o)->Render(vol, map, p);
  const RenderResult w = MakeSoftwareRenderer()->Render(vol, map, p);
  ASSERT_EQ(test::FirstDifference(r.accum, w.accum), "");
  const double white = 255.0 * p.datapath.One() / 128;
  const double plus = r.accum.at(64 + 40, 64).r / white, minus = r.accum.at(64 - 40, 64).r / white;
  std::printf("sphere lit from +x: red %.3f of white at x = 104, %.3f at x = 24\n", plus, minus);
  EXPECT_GT(plus, 0.5);
  EXPECT_LT(minus, 0.25);
  EXPECT_GT(minus, 0.15);
}

}  // namespace
}  // namespace vrc::host
