// SPDX-License-Identifier: MIT
// Scenes of the ray-casting core's tests (the rtl engine's,
// tests/host/engines/rtl/rc_rtl_test.cc, and the systemc engine's,
// tests/systemc/raycast_board_test.cc): blobs in an empty field and a map
// transparent over the field, so that skipping and early termination both
// have work; and the --dir renders with a box that both engines' tests
// hold to the software engine's.
#ifndef VRC_TESTS_HOST_RC_UTIL_H_
#define VRC_TESTS_HOST_RC_UTIL_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "host/core/datapath.h"
#include "host/core/geometry.h"
#include "host/core/map_table.h"
#include "host/core/shade.h"
#include "host/core/volume.h"
#include "host/engines/renderer.h"
#include "tests/host/test_util.h"

namespace vrc::test {

// A few blobs in an empty field: whole blocks of zeros (skipped under a map
// transparent at the bottom), dense matter where rays stop.
inline host::Volume RcBlobs(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz,
                            int bits) {
  host::Volume v(nx, ny, nz, bits);
  const double top = v.max_value();
  struct Blob { double x, y, z, r; };
  std::vector<Blob> blobs;
  for (int i = 0; i < 3; ++i) {
    blobs.push_back({double(rng() % nx), double(rng() % ny), double(rng() % nz),
                     2.5 + rng() % 5});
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
        if (f > 0) f = std::min(1.0, f + 0.2 * (rng() % 100) / 100.0);
        v.at(x, y, z) = static_cast<uint16_t>(f * top);
      }
    }
  }
  return v;
}

// Transparent below a third of the range (the empty field), random above,
// with opacity 128 often (rays reach ONE).
inline host::MapTable RcBlobMap(std::mt19937& rng, int bits) {
  host::MapTable m = RandomMap(rng, bits);
  for (uint32_t i = 0; i < m.size() / 3; ++i) m.set_entry(i, host::PackEntry(rng() % 256, 9, 9, 0));
  return m;
}

// A uniform double in lo .. hi (100001 steps).
inline double Uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (rng() % 100001) / 100000.0;
}

// Each pixel's samples as host/core composites them, row by row:
// ViewRays::Walk (with skipping as `params` say), stopping where StopRule
// says.
inline std::vector<uint32_t> RcHostSamples(const host::Volume& vol, const host::MapTable& map,
                                           const host::RenderParams& params) {
  const host::RenderParams p = host::Validate(vol, map, params);
  const host::ViewSetup view = host::MakeViewSetup(vol, map, p);
  const uint32_t stop = host::StopRule(p).at;
  std::vector<uint32_t> out(uint64_t{view.geo->width()} * view.geo->height());
  for (uint32_t j = 0; j < view.geo->height(); ++j) {
    for (uint32_t i = 0; i < view.geo->width(); ++i) {
      host::Accum a;
      out[uint64_t{j} * view.geo->width() + i] = view.rays->Walk(i, j, [&](uint16_t v) {
        p.datapath.Sample(a, map.entry(v));
        return a.a < stop;
      });
    }
  }
  return out;
}


// Boxes to render a --dir through: the whole volume, one touching the low
// faces and one the high ones, one a voxel thick along the rays and one a
// voxel thick across them (a single column of rays) both through voxel
// `c`, one off-centre with a margin on every side, and voxel `c` alone.
inline std::vector<host::BBox> RcDirBoxes(std::mt19937& rng, const host::Volume& vol,
                                          const host::Direction& dir,
                                          const std::array<uint32_t, 3>& c) {
  std::vector<host::BBox> boxes(7);
  boxes[0] = host::BBox::Whole(vol);
  for (int a = 0; a < 3; ++a) {
    const uint32_t n = vol.dim(a);  // at least 4
    const auto span = [&](host::BBox* b, uint32_t lo, uint32_t hi) {
      b->lo[a] = lo;
      b->hi[a] = hi;
    };
    span(&boxes[1], 0, 1 + rng() % (n - 1));
    span(&boxes[2], 1 + rng() % (n - 1), n);
    span(&boxes[3], c[a] - rng() % (c[a] + 1), c[a] + 1 + rng() % (n - c[a]));
    span(&boxes[4], c[a] - rng() % (c[a] + 1), c[a] + 1 + rng() % (n - c[a]));
    const uint32_t m = 1 + rng() % (n / 2 - 1);
    span(&boxes[5], m, m + 1 + rng() % (n - 1 - m));
    span(&boxes[6], c[a], c[a] + 1);
  }
  boxes[3].lo[dir.axis] = c[dir.axis];
  boxes[3].hi[dir.axis] = c[dir.axis] + 1;
  boxes[4].lo[dir.u_axis()] = c[dir.u_axis()];
  boxes[4].hi[dir.u_axis()] = c[dir.u_axis()] + 1;
  return boxes;
}

// A --dir render with a box on the ray-casting core (`rc`, either engine)
// against the software engine's: every direction, every box of RcDirBoxes,
// skipping on and off, both roundings, composite (at B >= 12 shaded on the
// box a voxel thick along the rays and the off-centre one: the gradient at
// the box's faces), MIP and MinIP with their values. The image is the whole
// face, every accumulator and value the software's, pixels outside the box
// cleared; samples_total the box's voxels, samples_visited the software's
// without skipping; the statistics of a --dir render (no view). Adds the
// frames rendered to *frames.
inline void RcDirBoxesMatchSoftware(host::Renderer& rc, std::mt19937& rng, int bits,
                                    int* frames) {
  const host::Volume vol = RcBlobs(rng, 9 + rng() % 10, 8 + rng() % 10, 10 + rng() % 9, bits);
  const host::MapTable map = RcBlobMap(rng, bits);
  auto sw = host::MakeSoftwareRenderer();
  // A voxel whose entry has opacity: the boxes through it show something.
  std::vector<std::array<uint32_t, 3>> seen;
  for (uint32_t z = 0; z < vol.nz(); ++z)
    for (uint32_t y = 0; y < vol.ny(); ++y)
      for (uint32_t x = 0; x < vol.nx(); ++x)
        if (map.entry(vol.at(x, y, z)) >> 24) seen.push_back({x, y, z});
  ASSERT_FALSE(seen.empty()) << "nothing to see";
  for (const host::Direction& dir : host::AllDirections()) {
    const std::array<uint32_t, 3> c = seen[rng() % seen.size()];
    const std::vector<host::BBox> boxes = RcDirBoxes(rng, vol, dir, c);
    for (size_t b = 0; b < boxes.size(); ++b) {
      for (int kind = 0; kind < 4; ++kind) {
        host::RenderParams p;
        p.dir = dir;
        p.bbox = boxes[b];
        p.threads = 1;
        p.datapath = {bits, (b + kind) % 2 ? host::Rounding::kNearest : host::Rounding::kTrunc};
        p.skip = kind % 2 == 0;
        if (kind >= 2) {
          // MIP on one box, MinIP on the next; the values of both.
          p.mode = (b + kind) % 2 ? host::RenderMode::kMip : host::RenderMode::kMinip;
          p.want_values = kind == 3 || b % 2 == 0;
        } else if (kind == 0 && (b == 3 || b == 5) && bits >= 12) {
          auto shade = std::make_shared<host::ShadeSetup>();
          shade->shade = true;
          shade->light = std::array<double, 3>{0.6, -0.3, -0.7};
          shade->gradient_opacity.assign(host::kMagEntries, 100);
          p.shade = shade;
        }
        const host::RayGeometry g(vol, dir, p.bbox);
        SCOPED_TRACE("B " + std::to_string(bits) + " " + std::to_string(vol.nx()) + "x" +
                     std::to_string(vol.ny()) + "x" + std::to_string(vol.nz()) + " --dir " +
                     dir.Name() + " --bbox " + host::BBoxString(p.bbox) + " skip " +
                     std::to_string(p.skip) + " " + host::RoundingName(p.datapath.rounding) +
                     " mode " + host::RenderModeName(p.mode) + (p.shade ? " shaded" : "") +
                     (p.mode != host::RenderMode::kComposite && p.want_values ? " values" : ""));
        const host::RenderResult a = rc.Render(vol, map, p);
        const host::RenderResult s = sw->Render(vol, map, p);
        ++*frames;
        EXPECT_EQ(a.accum.width, g.width);
        EXPECT_EQ(a.accum.height, g.height);
        ASSERT_EQ(a.accum.width, s.accum.width);
        ASSERT_EQ(a.accum.height, s.accum.height);
        EXPECT_EQ(a.accum.data, s.accum.data);
        const bool mode = p.mode != host::RenderMode::kComposite;
        if (mode && p.want_values) {
          ASSERT_EQ(a.values.size(), uint64_t{g.width} * g.height);
          EXPECT_EQ(a.values, s.values);
        }
        EXPECT_FALSE(a.stats.view);
        EXPECT_EQ(a.stats.u_lo, 0);
        EXPECT_EQ(a.stats.v_lo, 0);
        EXPECT_EQ(a.stats.samples_total, g.samples_total());
        EXPECT_EQ(a.stats.samples_total, s.stats.samples_total);
        if (!p.skip && !mode) {
          EXPECT_EQ(a.stats.samples_visited, s.stats.samples_visited);
        }
        // Outside the box's footprint cleared; inside, something lit.
        uint64_t lit = 0, outside = 0;
        for (uint32_t v = 0; v < g.height; ++v) {
          for (uint32_t u = 0; u < g.width; ++u) {
            const host::Accum x = a.accum.at(u, v);
            const bool any = x.r || x.g || x.b || x.a;
            const bool in = u >= g.u0 && u < g.u1 && v >= g.v0 && v < g.v1;
            (in ? lit : outside) += any;
            if (!in && !a.values.empty()) outside += a.values[uint64_t{v} * g.width + u] != 0;
          }
        }
        EXPECT_EQ(outside, 0u);
        // (A box through the voxel that has opacity: its ray has A > 0.)
        if (!mode && (b == 0 || b == 3 || b == 4 || b == 6)) {
          EXPECT_GT(lit, 0u) << "an empty picture checks nothing";
        }
      }
    }
  }
}

}  // namespace vrc::test

#endif  // VRC_TESTS_HOST_RC_UTIL_H_
