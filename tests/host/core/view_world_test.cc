// SPDX-License-Identifier: MIT
// World-space views (host/core/view_world.h) against the literal anchors of
// docs/DATAPATH.md "World-space views" 4, the named views' table (§5), the old contract
// at equal spacings, and a world sphere stored at spacing 1,1,2 whose
// silhouette must be round at every view.
#include "host/core/view_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>

#include "host/core/error.h"
#include "host/core/map_table.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/volume.h"

namespace vrc::host {
namespace {

uint32_t Seed() {
  const char* s = std::getenv("VRC_SEED");
  const uint32_t seed =
      s ? static_cast<uint32_t>(std::strtoul(s, nullptr, 10)) : std::random_device{}();
  std::printf("seed %u (VRC_SEED=%u to replay)\n", seed, seed);
  return seed;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return std::string("usage: ") + e.what();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

const std::array<float, 3> kS112 = {1, 1, 2};

TEST(WorldView, AnchorAt30_20Spacing112) {
  const ViewBasis b = VoxelBasis(FrameFromAngles(30, 20, {0, -1, 0}), kS112, true);
  EXPECT_TRUE(b.world);
  EXPECT_EQ(b.u, (Q16Vec{56756, 0, -16384}));
  EXPECT_EQ(b.v, (Q16Vec{11207, 61584, 9706}));
  EXPECT_EQ(b.d, (Q16Vec{43403, -31595, 37588}));
  EXPECT_EQ(b.eu, (Q16Vec{56756, 0, -65536}));
  EXPECT_EQ(b.ev, (Q16Vec{11207, 61584, 38823}));
  EXPECT_EQ(b.ed, (Q16Vec{21845, -15902, 75673}));
  const ViewBasis z = VoxelBasis(FrameFromAngles(30, 20, {0, 0, 1}), kS112, true);
  EXPECT_EQ(z.u, (Q16Vec{-56756, 32768, 0}));
  EXPECT_EQ(z.v, (Q16Vec{-11207, -19412, -30792}));
  EXPECT_EQ(z.d, (Q16Vec{-32239, -55839, 11734}));
}

TEST(WorldView, EqualSpacingsAndNoAspectAreTheOldContract) {
  std::mt19937 rng(Seed());
  std::uniform_real_distribution<double> az(-360, 360), el(-90, 90);
  for (int i = 0; i < 200; ++i) {
    const double a = az(rng), e = el(rng);
    const ViewBasis old = BasisFromAngles(a, e);
    EXPECT_EQ(VoxelBasis(FrameFromAngles(a, e, {0, -1, 0}), {1, 1, 1}, true), old) << a << "," << e;
    EXPECT_EQ(VoxelBasis(FrameFromAngles(a, e, {0, -2, 0}), {2.5f, 2.5f, 2.5f}, true), old);
    EXPECT_EQ(VoxelBasis(FrameFromAngles(a, e, {0, -1, 0}), kS112, false), old);
  }
}

TEST(WorldView, ImageOfAnAnchorBox) {
  // 9 x 9 x 5 at 1,1,2, --view 0,90: rays along -y, rows along +z every half
  // voxel: 9 x (2 * 4 + 1).
  Volume v(9, 9, 5, 8);
  v.spacing = kS112;
  const ViewBasis w = VoxelBasis(FrameFromAngles(0, 90, {0, -1, 0}), v.spacing, true);
  EXPECT_EQ(w.v, (Q16Vec{0, 0, 32768}));
  const ViewGeometry g(v, w, BBox::Whole(v));
  EXPECT_EQ(g.width(), 9u);
  EXPECT_EQ(g.height(), 9u);
  const ViewGeometry old(v, VoxelBasis(FrameFromAngles(0, 90, {0, -1, 0}), v.spacing, false),
                         BBox::Whole(v));
  EXPECT_EQ(old.width(), 9u);
  EXPECT_EQ(old.height(), 5u);
  // --view 0,0 stays --dir +z: one voxel a pixel and a sample.
  EXPECT_EQ(VoxelBasis(FrameFromAngles(0, 0, {0, -1, 0}), v.spacing, true).d,
            (Q16Vec{0, 0, 65536}));
}

TEST(WorldView, PixelsAreSquareInWorldAndStepsAVoxel) {
  std::mt19937 rng(Seed());
  std::uniform_real_distribution<double> az(-180, 180), el(-90, 90), sp(0.3, 3);
  for (int i = 0; i < 100; ++i) {
    const std::array<float, 3> s = {static_cast<float>(sp(rng)), static_cast<float>(sp(rng)),
                                    static_cast<float>(sp(rng))};
    const double h = std::min({s[0], s[1], s[2]});
    const ViewBasis b = VoxelBasis(FrameFromAngles(az(rng), el(rng), {0, 0, 1}), s, true);
    // World steps: S U / 65536 etc.
    double wu[3], wv[3], wd[3], nd = 0;
    for (int a = 0; a < 3; ++a) {
      wu[a] = s[a] * b.u[a] / 65536.0;
      wv[a] = s[a] * b.v[a] / 65536.0;
      wd[a] = s[a] * b.d[a] / 65536.0;
      nd += (b.d[a] / 65536.0) * (b.d[a] / 65536.0);
    }
    const auto dot = [](const double* x, const double* y) {
      return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    };
    EXPECT_NEAR(std::sqrt(dot(wu, wu)), h, 1e-4 * 3);
    EXPECT_NEAR(std::sqrt(dot(wv, wv)), h, 1e-4 * 3);
    EXPECT_NEAR(dot(wu, wv), 0, 1e-4 * 9);
    EXPECT_NEAR(dot(wu, wd), 0, 1e-4 * 9);
    EXPECT_NEAR(dot(wv, wd), 0, 1e-4 * 9);
    EXPECT_NEAR(std::sqrt(nd), 1, 1e-4);  // one voxel-space unit a sample
    // EU . U = 65536^2 (the dual), EU . V = 0, to the rounding.
    const auto idot = [](const Q16Vec& x, const Q16Vec& y) {
      return (double(x[0]) * y[0] + double(x[1]) * y[1] + double(x[2]) * y[2]) / 65536.0 / 65536.0;
    };
    EXPECT_NEAR(idot(b.eu, b.u), 1, 1e-3);
    EXPECT_NEAR(idot(b.eu, b.v), 0, 1e-3);
    EXPECT_NEAR(idot(b.ev, b.v), 1, 1e-3);
    EXPECT_NEAR(idot(b.ed, b.d), 1, 1e-3);
    EXPECT_NEAR(idot(b.ed, b.u), 0, 1e-3);
  }
}

TEST(WorldView, EveryInsideSampleIsInTheImageAndItsKRange) {
  Volume v(14, 11, 7, 8);
  v.spacing = {0.8f, 1.3f, 2.1f};
  std::mt19937 rng(Seed());
  std::uniform_real_distribution<double> ang(-180, 180);
  for (int t = 0; t < 6; ++t) {
    const ViewBasis b = VoxelBasis(FrameFromAngles(ang(rng), ang(rng) / 2, {0, 0, 1}), v.spacing, true);
    const ViewGeometry g(v, b, BBox::Whole(v));
    // Brute force over a wider grid and k range: the inside points must all
    // be pixels and samples of the geometry (a corner sample may fall off
    // by the rounding of the extent vectors: at most a handful).
    uint64_t inside_wide = 0;
    for (int64_t j = g.v_lo() - 4; j < g.v_lo() + g.height() + 4; ++j) {
      for (int64_t i = g.u_lo() - 4; i < g.u_lo() + g.width() + 4; ++i) {
        for (int64_t k = g.k_lo() - 8; k <= g.k_hi() + 8; ++k) {
          Q16Point p;
          for (int a = 0; a < 3; ++a) p[a] = i * b.u[a] + j * b.v[a] + k * b.d[a];
          inside_wide += g.Inside(p) ? 1 : 0;
        }
      }
    }
    const uint64_t got = g.SamplesInside();
    EXPECT_LE(got, inside_wide);
    EXPECT_LE(inside_wide - got, 2u) << b.ToString();
    EXPECT_GT(got, 14u * 11 * 7 / 2);
  }
}

// A world sphere of radius 12 stored at spacing 1,1,2 (z every 2 units).
Volume Sphere112() {
  Volume v(33, 33, 17, 12);
  v.spacing = kS112;
  for (uint32_t z = 0; z < 17; ++z) {
    for (uint32_t y = 0; y < 33; ++y) {
      for (uint32_t x = 0; x < 33; ++x) {
        const double dx = x - 16.0, dy = y - 16.0, dz = 2.0 * z - 16.0;
        v.at(x, y, z) = dx * dx + dy * dy + dz * dz <= 144 ? 4000 : 0;
      }
    }
  }
  return v;
}

struct Silhouette {
  uint32_t width = 0, height = 0;
  uint64_t area = 0;
};

Silhouette SilhouetteOf(const Volume& v, const ViewBasis& b) {
  const ViewGeometry g(v, b, BBox::Whole(v));
  const ViewRays rays(v, g, nullptr);
  uint32_t x0 = UINT32_MAX, x1 = 0, y0 = UINT32_MAX, y1 = 0;
  Silhouette s;
  for (uint32_t j = 0; j < g.height(); ++j) {
    for (uint32_t i = 0; i < g.width(); ++i) {
      bool hit = false;
      rays.Walk(i, j, [&](uint16_t x) {
        hit = x >= 2000;
        return !hit;
      });
      if (!hit) continue;
      ++s.area;
      x0 = std::min(x0, i), x1 = std::max(x1, i);
      y0 = std::min(y0, j), y1 = std::max(y1, j);
    }
  }
  s.width = x1 - x0 + 1;
  s.height = y1 - y0 + 1;
  return s;
}

TEST(WorldView, SphereAtSpacing112IsRoundAtEveryView) {
  const Volume v = Sphere112();
  std::mt19937 rng(Seed());
  std::uniform_real_distribution<double> az(-180, 180), el(-90, 90);
  std::vector<std::pair<double, double>> views = {{0, 0}, {0, 90}, {90, 0}, {30, 20}, {45, 45}, {0, -60}};
  for (int i = 0; i < 6; ++i) views.emplace_back(az(rng), el(rng));
  for (const auto& [a, e] : views) {
    for (const Vec3& up : {Vec3{0, -1, 0}, Vec3{0, 0, 1}}) {
      const Silhouette s = SilhouetteOf(v, VoxelBasis(FrameFromAngles(a, e, up), v.spacing, true));
      // Diameter 24 world units = 24 pixels (+1 for the centres), each way;
      // the area that of a disc of radius 12 to 12.5 (441 lattice points
      // of radius 12 at the axes, a little more where samples interpolate).
      EXPECT_NEAR(s.width, 25.0, 2.0) << a << "," << e;
      EXPECT_NEAR(s.height, 25.0, 2.0) << a << "," << e;
      EXPECT_NEAR(static_cast<double>(s.area), 3.14159 * 12.25 * 12.25, 0.1 * 3.14159 * 12.25 * 12.25)
          << a << "," << e;
    }
  }
  // The same views in voxel space squash it along z: rows along z at 0,90.
  const Silhouette flat = SilhouetteOf(v, VoxelBasis(FrameFromAngles(0, 90, {0, -1, 0}), v.spacing, false));
  EXPECT_NEAR(flat.width, 25.0, 2.0);
  EXPECT_NEAR(flat.height, 13.0, 2.0);
}

TEST(WorldView, NamedViewsAreTheTable) {
  struct Row {
    const char* name;
    Vec3 d, top, right;
  };
  // docs/DATAPATH.md "World-space views" 5 in RAS: x R, y A, z S.
  const Row rows[] = {{"anterior", {0, -1, 0}, {0, 0, 1}, {-1, 0, 0}},
                      {"posterior", {0, 1, 0}, {0, 0, 1}, {1, 0, 0}},
                      {"right", {-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                      {"left", {1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
                      {"superior", {0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
                      {"inferior", {0, 0, 1}, {0, 1, 0}, {-1, 0, 0}}};
  Volume v(4, 4, 4, 8);
  v.orientation.known = true;
  for (const Row& r : rows) {
    const ViewChoice req = ParseViewRequest(r.name, "", "", false, "+z", true);
    const ViewBasis b = *ResolveView(req, v, true);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(b.d[a], static_cast<int32_t>(65536 * r.d[a])) << r.name;
      EXPECT_EQ(-b.v[a], static_cast<int32_t>(65536 * r.top[a])) << r.name;
      EXPECT_EQ(b.u[a], static_cast<int32_t>(65536 * r.right[a])) << r.name;
    }
  }
}

TEST(WorldView, DefaultUpIsSuperiorWhenOriented) {
  Volume v(4, 4, 4, 8);
  EXPECT_EQ(DefaultUp(v), (Vec3{0, -1, 0}));
  v.orientation.known = true;  // identity axes: RAS
  EXPECT_EQ(DefaultUp(v), (Vec3{0, 0, 1}));
  // LPI: the voxel z axis runs to inferior, so up is -z.
  v.orientation.axis = {{{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
  EXPECT_EQ(DefaultUp(v), (Vec3{0, 0, -1}));
  // --view 30,20 on an oriented volume: U horizontal (no S component).
  v.orientation.axis = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const ViewBasis b = *ResolveView(ParseViewRequest("30,20", "", "", false, "+z", false), v, true);
  EXPECT_EQ(b.u[2], 0);
  EXPECT_NE(b.u[1], 0);
}

TEST(WorldView, BadInputNamesTheOption) {
  EXPECT_EQ(ErrorOf([] { ParseUp("0,0,0"); }), "usage: --up '0,0,0': the up vector has no length");
  EXPECT_NE(ErrorOf([] { ParseUp("nan,0,1"); }).find("usage: --up 'nan,0,1'"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseUp("+w"); }).find("usage: --up '+w'"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseViewRequest("anterior", "", "", false, "+z", false); })
                .find("usage: --view 'anterior': a named view needs --anatomical"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseViewRequest("anterior", "", "+z", false, "+z", true); })
                .find("usage: --up '+z'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ParseViewRequest("", "65536,0,0,0,65536,0,0,0,65536", "+z", false, "+z", false);
            }).find("usage: --up '+z': --basis"),
            std::string::npos);
  Volume v(4, 4, 4, 8);
  EXPECT_NE(ErrorOf([&] { ResolveView(ParseViewRequest("left", "", "", false, "+z", true), v, true); })
                .find("usage: --view 'left': the volume gives no orientation"),
            std::string::npos);
  for (const std::array<float, 3>& s :
       {std::array<float, 3>{0, 1, 1}, std::array<float, 3>{1, -1, 1},
        std::array<float, 3>{1, 1, std::nanf("")}}) {
    EXPECT_NE(ErrorOf([&] { VoxelBasis(FrameFromAngles(0, 0, {0, -1, 0}), s, true); }).find("usage: --view: spacing"),
              std::string::npos);
  }
  EXPECT_NE(ErrorOf([] { VoxelBasis(FrameFromAngles(0, 0, {0, -1, 0}), {1, 1, 65}, true); })
                .find("above 64"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { TurnForUp(ParseDirection("-z", "--dir"), {0, 0, 1}); })
                .find("usage: --up (0,0,1): parallel to the view direction --dir -z"),
            std::string::npos);
}

// docs/DATAPATH.md "A finer step": the literal anchors, the image of step
// 1, about 1/s samples a ray over the box's whole depth, the opacity map.
TEST(WorldView, AFinerStepIsTheAnchors) {
  const WorldFrame f = FrameFromAngles(30, 20, {0, -1, 0});
  const ViewBasis one = VoxelBasis(f, {1, 1, 1}, true);
  const ViewBasis half = VoxelBasis(f, {1, 1, 1}, true, "--view", 0.5);
  EXPECT_FALSE(one.world);
  EXPECT_TRUE(half.world);
  EXPECT_EQ(half.u, (Q16Vec{56756, 0, -32768}));
  EXPECT_EQ(half.v, (Q16Vec{11207, 61584, 19412}));
  EXPECT_EQ(half.d, (Q16Vec{15396, -11207, 26667}));
  EXPECT_EQ(half.eu, half.u);
  EXPECT_EQ(half.ev, half.v);
  EXPECT_EQ(half.ed, (Q16Vec{61584, -44829, 106666}));
  const ViewBasis quarter = VoxelBasis(f, {1, 1, 1}, true, "--view", 0.25);
  EXPECT_EQ(quarter.d, (Q16Vec{7698, -5604, 13333}));
  EXPECT_EQ(quarter.ed, (Q16Vec{123167, -89659, 213332}));
  const ViewBasis aniso = VoxelBasis(f, kS112, true, "--view", 0.5);
  const ViewBasis aniso1 = VoxelBasis(f, kS112, true);
  EXPECT_EQ(aniso.d, (Q16Vec{21702, -15797, 18794}));
  EXPECT_EQ(aniso.ed, (Q16Vec{43690, -31804, 151346}));
  EXPECT_EQ(aniso.u, aniso1.u);
  EXPECT_EQ(aniso.v, aniso1.v);
  EXPECT_EQ(aniso.eu, aniso1.eu);
  EXPECT_EQ(aniso.ev, aniso1.ev);
  // Step 1 through the step's path is the contract's basis itself.
  EXPECT_EQ(VoxelBasis(f, {1, 1, 1}, true, "--view", 1.0), one);
  // The same image; the box's whole depth in about twice (four times) the
  // samples.
  Volume v(21, 17, 13, 8);
  const ViewGeometry g1(v, one, BBox::Whole(v)), g2(v, half, BBox::Whole(v)),
      g4(v, quarter, BBox::Whole(v));
  EXPECT_EQ(g2.width(), g1.width());
  EXPECT_EQ(g2.height(), g1.height());
  EXPECT_EQ(g4.width(), g1.width());
  const double n1 = static_cast<double>(g1.SamplesInside());
  EXPECT_NEAR(g2.SamplesInside() / n1, 2.0, 0.05);
  EXPECT_NEAR(g4.SamplesInside() / n1, 4.0, 0.1);
  // The opacity at a step.
  MapTable map(8);
  const uint32_t as[] = {0, 1, 2, 8, 64, 100, 127, 128};
  const uint32_t at_half[] = {0, 1, 1, 4, 37, 68, 117, 128};
  const uint32_t at_quarter[] = {0, 0, 1, 2, 20, 40, 90, 128};
  for (int i = 0; i < 8; ++i) map.set_entry(i, PackEntry(10 + i, 20 + i, 30 + i, as[i]));
  const MapTable m2 = StepOpacityMap(map, 0.5), m4 = StepOpacityMap(map, 0.25);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(m2.entry(i) >> 24, at_half[i]) << "a " << as[i];
    EXPECT_EQ(m4.entry(i) >> 24, at_quarter[i]) << "a " << as[i];
    EXPECT_EQ(m2.entry(i) & 0xffffffu, map.entry(i) & 0xffffffu);  // the colour kept
  }
  EXPECT_TRUE(StepOpacityMap(map, 1).entries() == map.entries());
}

TEST(WorldView, AStepOutOfRangeOrWithoutAViewIsRefused) {
  const WorldFrame f = FrameFromAngles(0, 0, {0, -1, 0});
  for (double s : {0.0, 0.06, 1.01, -0.5, std::nan(""), 1e300}) {
    EXPECT_NE(ErrorOf([&] { VoxelBasis(f, {1, 1, 1}, true, "--view", s); })
                  .find("usage: --step "),
              std::string::npos)
        << s;
  }
  EXPECT_NE(ErrorOf([] { CheckStep(0.03); }).find("usage: --step 0.03: must be a number from 0.0625 to 1"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([] { CheckStep(1.0 / 16); }), "(no error)");
  ViewChoice dir = ParseViewRequest("", "", "", false, "+z", false);
  dir.step = 0.5;
  EXPECT_NE(ErrorOf([&] { CheckStepRequest(dir); }).find("usage: --step 0.5: needs --view"),
            std::string::npos);
  ViewChoice basis = ParseViewRequest("", "65536,0,0,0,65536,0,0,0,65536", "", false, "+z", false);
  basis.step = 0.5;
  Volume v(4, 4, 4, 8);
  EXPECT_NE(ErrorOf([&] { ResolveView(basis, v, true); }).find("usage: --step 0.5: not with --basis"),
            std::string::npos);
  ViewChoice view = ParseViewRequest("30,20", "", "", false, "+z", false);
  view.step = 0.5;
  EXPECT_EQ(ResolveView(view, v, true)->d, (Q16Vec{15396, -11207, 26667}));
}

TEST(WorldView, DirPicturesTurnToTheirUp) {
  // --dir -y (columns x, rows z) with up +z: superior at the top, patient's
  // right (+x) on the left: both flipped, as the anterior view.
  PictureTurn t = TurnForUp(ParseDirection("-y", "--dir"), {0, 0, 1});
  EXPECT_FALSE(t.transpose);
  EXPECT_TRUE(t.flip_x);
  EXPECT_TRUE(t.flip_y);
  // --dir +y: the posterior view, right on the right: rows only.
  t = TurnForUp(ParseDirection("+y", "--dir"), {0, 0, 1});
  EXPECT_FALSE(t.transpose || t.flip_x);
  EXPECT_TRUE(t.flip_y);
  // --dir +z with the old up -y: unchanged.
  EXPECT_TRUE(TurnForUp(ParseDirection("+z", "--dir"), {0, -1, 0}).identity());
  // --dir +z with up -x: x runs up the picture: a transpose, rows flipped?
  // down = +x; right = down x d = x x z = -y: columns (after the transpose
  // along y) mirrored; rows (along x) run down with +x: kept.
  t = TurnForUp(ParseDirection("+z", "--dir"), {-1, 0, 0});
  EXPECT_TRUE(t.transpose);
  EXPECT_TRUE(t.flip_x);
  EXPECT_FALSE(t.flip_y);
}

}  // namespace
}  // namespace vrc::host
