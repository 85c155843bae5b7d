// SPDX-License-Identifier: MIT
// Views along an axis (issue 30): a basis that is a signed permutation of
// 65536s takes the --dir path of the software and maximum engines
// (RenderAlongAxis), and gives, pixel for pixel, the general view path's
// accumulators and image (forced with RenderParams::axis_views = false), on
// random volumes, boxes and maps; the direction it renders is the one
// docs/DATAPATH.md implies; anything else keeps the general path.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "host/core/view.h"
#include "host/core/view_world.h"
#include "host/engines/renderer.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

// A random volume with empty stretches (value 0, transparent in the map of
// EmptyZeroMap) so that skipping has blocks to skip, and a random box.
Volume HollowVolume(std::mt19937& rng, int bits) {
  Volume vol = test::RandomVolume(rng, 9 + rng() % 28, 9 + rng() % 28, 9 + rng() % 28, bits);
  const auto& n = vol.dims();
  for (int slab = 0; slab < 3; ++slab) {
    const int a = static_cast<int>(rng() % 3);
    const uint32_t lo = rng() % n[a], hi = std::min<uint32_t>(n[a], lo + 4 + rng() % 12);
    for (uint32_t z = 0; z < n[2]; ++z)
      for (uint32_t y = 0; y < n[1]; ++y)
        for (uint32_t x = 0; x < n[0]; ++x) {
          const uint32_t c[3] = {x, y, z};
          if (c[a] >= lo && c[a] < hi) vol.at(x, y, z) = 0;
        }
  }
  return vol;
}

MapTable EmptyZeroMap(std::mt19937& rng, int bits) {
  MapTable map = test::RandomMap(rng, bits);
  map.set_entry(0, PackEntry(10, 20, 30, 0));
  return map;
}

BBox RandomBox(std::mt19937& rng, const Volume& vol) {
  if (rng() % 3 == 0) return BBox::Whole(vol);
  BBox b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = rng() % vol.dim(a);
    b.hi[a] = b.lo[a] + 1 + rng() % (vol.dim(a) - b.lo[a]);
  }
  return b;
}

// A random signed permutation of 65536s: U, V, D on three different axes,
// each sign random (left- and right-handed alike).
ViewBasis RandomPermutation(std::mt19937& rng) {
  std::array<int, 3> axes = {0, 1, 2};
  std::shuffle(axes.begin(), axes.end(), rng);
  ViewBasis b;
  Q16Vec* vecs[3] = {&b.u, &b.v, &b.d};
  for (int i = 0; i < 3; ++i) {
    *vecs[i] = {0, 0, 0};
    (*vecs[i])[axes[i]] = rng() % 2 ? 65536 : -65536;
  }
  return b;
}

// The named axis views and two random permutations, with a label each.
std::vector<std::pair<std::string, ViewBasis>> AxisViews(std::mt19937& rng) {
  std::vector<std::pair<std::string, ViewBasis>> v;
  for (const auto& [az, el] : std::vector<std::pair<double, double>>{
           {0, 0}, {90, 0}, {180, 0}, {-90, 0}, {270, 0}, {0, 90}, {0, -90}, {90, 90}}) {
    v.emplace_back("--view " + std::to_string(az) + "," + std::to_string(el),
                   BasisFromAngles(az, el));
  }
  for (int i = 0; i < 2; ++i) {
    const ViewBasis b = RandomPermutation(rng);
    v.emplace_back("--basis " + b.ToString(), b);
  }
  return v;
}

RenderParams Params(const ViewBasis& b, const BBox& box, int bits, Rounding rd, bool skip,
                    bool axis_views) {
  RenderParams p;
  p.view = b;
  p.bbox = box;
  p.datapath = {bits, rd};
  p.skip = skip;
  p.axis_views = axis_views;
  return p;
}

TEST(ViewRender, AxisViewsEqualTheGeneralPath) {
  std::mt19937 rng(test::Seed());
  for (int round = 0; round < 6; ++round) {
    const int bits = round % 2 ? 8 : 12;
    const Volume vol = HollowVolume(rng, bits);
    const MapTable map = EmptyZeroMap(rng, bits);
    // The whole volume in the first two rounds: its --dir face maps onto the
    // view's image one to one, so the --dir path writes the view's image
    // itself (AxisTurn); a box in the others, turned after; in the third,
    // the box cuts one axis only (the face's width or height is the view's).
    BBox box = round < 2 ? BBox::Whole(vol) : RandomBox(rng, vol);
    if (round == 2) {
      box = BBox::Whole(vol);
      const int a = static_cast<int>(rng() % 3);
      box.lo[a] = 1;
      box.hi[a] = vol.dim(a) - 2;
    }
    for (const auto& [name, b] : AxisViews(rng)) {
      ASSERT_TRUE(AsAxisView(b).has_value()) << name;
      const std::string where = name + " box " + BBoxString(box) + " " +
                                std::to_string(vol.dim(0)) + "x" + std::to_string(vol.dim(1)) +
                                "x" + std::to_string(vol.dim(2)) + " " + SoftwareIsaName();
      for (const int width : {8, 12, 16}) {
        for (Rounding rd : {Rounding::kTrunc, Rounding::kNearest}) {
          for (bool skip : {false, true}) {
            const RenderResult axis =
                MakeSoftwareRenderer()->Render(vol, map, Params(b, box, width, rd, skip, true));
            const RenderResult general =
                MakeSoftwareRenderer()->Render(vol, map, Params(b, box, width, rd, skip, false));
            ASSERT_EQ(axis.accum.width, general.accum.width) << where;
            ASSERT_EQ(axis.accum.height, general.accum.height) << where;
            ASSERT_EQ(axis.accum.data, general.accum.data)
                << where << " bits " << width << " " << RoundingName(rd) << " skip " << skip;
            EXPECT_TRUE(axis.stats.view);
            EXPECT_EQ(axis.stats.u_lo, general.stats.u_lo) << where;
            EXPECT_EQ(axis.stats.v_lo, general.stats.v_lo) << where;
            EXPECT_EQ(axis.stats.samples_total, general.stats.samples_total) << where;
            if (!skip) {
              EXPECT_EQ(axis.stats.samples_visited, general.stats.samples_visited) << where;
            }
          }
        }
      }
      // MIP and MinIP (each ray's value turned too, and the picture alone)
      // and a shaded composite with gradient opacity, one and two threads.
      for (const RenderMode mode : {RenderMode::kMip, RenderMode::kMinip, RenderMode::kComposite}) {
        for (const bool values : {true, false}) {
          if (mode == RenderMode::kComposite && !values) continue;
          for (const int threads : {1, 2}) {
            RenderParams p = Params(b, box, 12, Rounding::kNearest, true, true);
            p.mode = mode;
            p.want_values = values;
            p.threads = threads;
            if (mode == RenderMode::kComposite) {
              auto setup = std::make_shared<ShadeSetup>();
              setup->shade = true;
              setup->light = std::array<double, 3>{0.6, -0.48, 0.64};
              setup->gradient_opacity.assign(256, 96);
              for (int i = 0; i < 64; ++i) setup->gradient_opacity[i] = static_cast<uint8_t>(2 * i);
              p.shade = setup;
            }
            const RenderResult axis = MakeSoftwareRenderer()->Render(vol, map, p);
            p.axis_views = false;
            const RenderResult general = MakeSoftwareRenderer()->Render(vol, map, p);
            const std::string what = where + " mode " + std::to_string(static_cast<int>(mode)) +
                                     (values ? " values" : "") + " threads " +
                                     std::to_string(threads);
            ASSERT_EQ(axis.accum.width, general.accum.width) << what;
            ASSERT_EQ(axis.accum.height, general.accum.height) << what;
            ASSERT_EQ(axis.accum.data, general.accum.data) << what;
            // (Without values wanted a path may still give them.)
            if (mode != RenderMode::kComposite && values) {
              ASSERT_EQ(axis.values, general.values) << what;
              ASSERT_EQ(axis.values.size(), uint64_t{axis.accum.width} * axis.accum.height) << what;
            }
          }
        }
      }
      // Maximum quality: the same doubles (a voxel's own entry, composited
      // in the same order).
      for (bool skip : {false, true}) {
        const RenderResult axis = MakeMaximumRenderer()->Render(
            vol, map, Params(b, box, 12, Rounding::kTrunc, skip, true));
        const RenderResult general = MakeMaximumRenderer()->Render(
            vol, map, Params(b, box, 12, Rounding::kTrunc, skip, false));
        ASSERT_EQ(axis.real.width, general.real.width) << where;
        ASSERT_EQ(axis.real.height, general.real.height) << where;
        ASSERT_EQ(axis.real.data, general.real.data) << where << " maximum skip " << skip;
        EXPECT_EQ(axis.stats.u_lo, general.stats.u_lo) << where;
        EXPECT_EQ(axis.stats.v_lo, general.stats.v_lo) << where;
        EXPECT_EQ(axis.stats.samples_total, general.stats.samples_total) << where;
      }
    }
  }
}

// The direction RenderAlongAxis hands the --dir path: D's axis and sign
// (docs/DATAPATH.md "Rays along an axis"), the box unchanged; and the view's
// image from the --dir image: pixel (i, j) is the ray through u_sign (u_lo + i)
// on U's axis and v_sign (v_lo + j) on V's, a --dir pixel labelled here by
// its own coordinates.
TEST(ViewRender, AxisViewsRenderTheirDirection) {
  const Volume vol(5, 6, 7, 8);
  const BBox box{{1, 2, 3}, {4, 6, 5}};
  // docs/DATAPATH.md's table: the --dir, and the voxel coordinate of view
  // column i (on axis col, lo + i or, reversed, hi - 1 - i) and of row j.
  struct Case {
    double az, el;
    Direction dir;
    int col;
    bool col_reversed;
    int row;
    bool row_reversed;
  };
  for (const Case& c : {Case{0, 0, {2, false}, 0, false, 1, false},
                        Case{180, 0, {2, true}, 0, true, 1, false},
                        Case{90, 0, {0, false}, 2, true, 1, false},
                        Case{-90, 0, {0, true}, 2, false, 1, false},
                        Case{0, 90, {1, true}, 0, false, 2, false},
                        Case{0, -90, {1, false}, 0, false, 2, true}}) {
    const ViewBasis b = BasisFromAngles(c.az, c.el);
    const ViewGeometry geo(vol, b, box);
    std::optional<Direction> asked;
    RenderParams p;
    p.view = b;
    p.bbox = box;
    const std::optional<RenderResult> r =
        RenderAlongAxis(vol, p, [&](const RenderParams& d) {
          EXPECT_FALSE(d.view.has_value());
          EXPECT_EQ(d.bbox, box);
          asked = d.dir;
          // Each --dir pixel holds its own (u, v) and the direction's axes.
          const RayGeometry g(vol, d.dir, d.bbox);
          RenderResult res;
          res.accum = AccumImage(g.width, g.height, 12);
          for (uint32_t v = 0; v < g.height; ++v)
            for (uint32_t u = 0; u < g.width; ++u) res.accum.set(u, v, Accum{u, v, 0, 0});
          return res;
        });
    ASSERT_TRUE(r.has_value()) << c.az << "," << c.el;
    ASSERT_TRUE(asked.has_value());
    EXPECT_EQ(*asked, c.dir) << c.az << "," << c.el << ": asked " << asked->Name();
    ASSERT_EQ(r->accum.width, geo.width());
    ASSERT_EQ(r->accum.height, geo.height());
    EXPECT_TRUE(r->stats.view);
    EXPECT_EQ(r->stats.u_lo, geo.u_lo());
    EXPECT_EQ(r->stats.v_lo, geo.v_lo());
    for (uint32_t j = 0; j < geo.height(); ++j) {
      for (uint32_t i = 0; i < geo.width(); ++i) {
        // The voxel of the ray at its first inside sample (any k: the ray
        // runs along D, and the other two coordinates are the pixel's).
        int64_t k0 = 0, k1 = 0;
        ASSERT_TRUE(geo.RayRange(i, j, &k0, &k1));
        const Q16Point q = geo.Point(i, j, k0);
        const uint32_t want_u = static_cast<uint32_t>(q[c.dir.u_axis()] / kQ16);
        const uint32_t want_v = static_cast<uint32_t>(q[c.dir.v_axis()] / kQ16);
        EXPECT_EQ(r->accum.at(i, j), (Accum{want_u, want_v, 0, 0}))
            << c.az << "," << c.el << " pixel " << i << "," << j;
        // The same voxel as the table names it.
        std::array<uint32_t, 3> x{};
        x[c.col] = c.col_reversed ? box.hi[c.col] - 1 - i : box.lo[c.col] + i;
        x[c.row] = c.row_reversed ? box.hi[c.row] - 1 - j : box.lo[c.row] + j;
        EXPECT_EQ(x[c.dir.u_axis()], want_u) << c.az << "," << c.el << " column " << i;
        EXPECT_EQ(x[c.dir.v_axis()], want_v) << c.az << "," << c.el << " row " << j;
      }
    }
  }
}

// Only an exact signed permutation, with its own extents, is an axis view.
TEST(ViewRender, OnlySignedPermutationsAreAxisViews) {
  EXPECT_TRUE(AsAxisView(BasisFromAngles(0, 0)).has_value());
  EXPECT_FALSE(AsAxisView(BasisFromAngles(30, 0)).has_value());
  EXPECT_FALSE(AsAxisView(BasisFromAngles(0.001, 0)).has_value());
  ViewBasis b;
  b.u = {65535, 0, 0};  // one short of 1.0
  EXPECT_FALSE(AsAxisView(b).has_value());
  b.u = {65536, 0, 0};
  b.v = {0, 0, 65536};
  b.d = {0, 0, 65536};  // two on one axis (CheckBasis refuses it too)
  EXPECT_FALSE(AsAxisView(b).has_value());
  b.d = {0, 32768, 0};  // half a voxel a step
  EXPECT_FALSE(AsAxisView(b).has_value());
  b.d = {0, -65536, 0};
  const std::optional<AxisView> ax = AsAxisView(b);
  ASSERT_TRUE(ax.has_value());
  EXPECT_EQ(ax->dir, (Direction{1, true}));
  EXPECT_EQ(ax->u_axis, 0);
  EXPECT_EQ(ax->v_axis, 2);
  // A world view of a non-cubic volume along an axis: at 0,90 of spacing
  // 1,1,2 its V is half a voxel (not a permutation); at 0,0 it is the
  // identity with extents equal to it, and so an axis view.
  const ViewBasis w90 = VoxelBasis(FrameFromAngles(0, 90, {0, -1, 0}), {1, 1, 2}, true);
  EXPECT_FALSE(AsAxisView(w90).has_value()) << w90.ToString();
  const ViewBasis w0 = VoxelBasis(FrameFromAngles(0, 0, {0, -1, 0}), {1, 1, 2}, true);
  EXPECT_TRUE(AsAxisView(w0).has_value()) << w0.ToString();
  // Extent vectors of their own: not an axis view, whatever U, V, D are.
  ViewBasis e = BasisFromAngles(0, 0);
  e.world = true;
  e.eu = e.u;
  e.ev = {0, 131072 / 2, 0};
  e.ed = {0, 0, 131072};
  EXPECT_FALSE(AsAxisView(e).has_value());
}

}  // namespace
}  // namespace vrc::host
