// SPDX-License-Identifier: MIT
// vrc_rc_raygen against host/core's ViewGeometry (docs/DATAPATH.md "Any
// view direction"): every beat's pixel, k, Q16 point, inside flag, cell,
// fractions and last flags as Point and Inside give them, each ray's
// samples k_lo .. k_hi in order with its start and end marked, the inside
// ones exactly RayRange, the image's inside count SamplesInside; on the
// contract's worked example, on random bases (angles and raw nine
// integers, any lengths) and boxes, under stalls and with skips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <random>

#include "Vrc_raygen.h"
#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/view.h"
#include "host/core/volume.h"
#include "tests/raycast/rc_test_util.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

constexpr int kPosW = 40, kCoordW = 20;

uint64_t Vec54(const host::Q16Vec& v) {
  uint64_t r = 0;
  for (int a = 0; a < 3; ++a) r = test::Put64(r, 18 * a, 18, static_cast<uint64_t>(v[a]));
  return r;
}
uint64_t Triple16(uint32_t x, uint32_t y, uint32_t z) {
  return uint64_t{x} | (uint64_t{y} << 16) | (uint64_t{z} << 32);
}
uint32_t Coord(int64_t v) { return static_cast<uint32_t>(v) & ((1u << kCoordW) - 1); }
int64_t SignedCoord(uint32_t v) {
  return (v >> (kCoordW - 1)) & 1 ? int64_t{v} - (int64_t{1} << kCoordW) : int64_t{v};
}

struct Stats {
  uint64_t beats = 0, inside = 0, skips = 0;
};

// Runs one frame. `skip_every`: 0 none, else a skip on about one accepted
// beat in that many, to k + 1 .. k + 6; `stall`: the consumer not ready
// about one clock in that many (0: always ready).
Stats RunFrame(const host::Volume& vol, const host::ViewGeometry& geo, std::mt19937_64& rng,
               int skip_every, int stall) {
  test::Dut<Vrc_raygen> dut;
  auto& m = *dut.m;
  const host::ViewBasis& b = geo.basis();
  const host::BBox& box = geo.box();
  m.u_i = Vec54(b.u);
  m.v_i = Vec54(b.v);
  m.d_i = Vec54(b.d);
  m.u_lo_i = Coord(geo.u_lo());
  m.v_lo_i = Coord(geo.v_lo());
  m.k_lo_i = Coord(geo.k_lo());
  m.k_hi_i = Coord(geo.k_hi());
  m.width_i = geo.width();
  m.height_i = geo.height();
  m.box_lo_i = Triple16(box.lo[0], box.lo[1], box.lo[2]);
  m.box_hi_i = Triple16(box.hi[0] - 1, box.hi[1] - 1, box.hi[2] - 1);
  m.dim_last_i = Triple16(vol.nx() - 1, vol.ny() - 1, vol.nz() - 1);
  m.start_i = 1;
  dut.Tick();
  m.start_i = 0;

  Stats st;
  uint32_t pi = 0, pj = 0;
  int64_t k = geo.k_lo();
  bool first = true, done = false;
  int64_t first_in = 0, last_in = -1;
  bool saw_in = false;
  const uint64_t limit = 64 + 4 * geo.pixels() * (geo.k_hi() - geo.k_lo() + 2);
  for (uint64_t clock = 0; clock < limit && !done; ++clock) {
    const bool ready = stall == 0 || rng() % stall != 0;
    bool skip = false;
    int64_t skip_k = 0;
    if (skip_every && rng() % skip_every == 0) {
      skip = true;
      skip_k = k + 1 + static_cast<int64_t>(rng() % 6);
    }
    m.ready_i = ready;
    m.skip_i = skip;
    m.skip_k_i = Coord(skip_k);
    dut.Settle();
    EXPECT_TRUE(m.busy_o);
    if (m.valid_o && ready) {
      ++st.beats;
      EXPECT_EQ(m.pix_i_o, pi);
      EXPECT_EQ(m.pix_j_o, pj);
      EXPECT_EQ(SignedCoord(m.k_o), k);
      const host::Q16Point p = geo.Point(pi, pj, k);
      bool mismatch = false;
      for (int a = 0; a < 3; ++a) {
        mismatch |= test::GetField(m.pos_o, kPosW * a, kPosW, true) != p[a];
      }
      const bool inside = k <= geo.k_hi() && geo.Inside(p);
      EXPECT_FALSE(mismatch) << "pixel " << pi << "," << pj << " k " << k;
      EXPECT_EQ(m.inside_o, inside) << "pixel " << pi << "," << pj << " k " << k;
      if (inside) {
        ++st.inside;
        uint32_t last = 0;
        for (int a = 0; a < 3; ++a) {
          const uint64_t cell = test::Field64(m.cell_o, 16 * a, 16);
          EXPECT_EQ(cell, static_cast<uint64_t>(p[a] >> 16));
          EXPECT_EQ(test::Field64(m.frac_o, 8 * a, 8), static_cast<uint64_t>((p[a] >> 8) & 255));
          if (cell == vol.dim(a) - 1) last |= 1u << a;
        }
        EXPECT_EQ(m.last_o, last);
        if (!saw_in) first_in = k;
        saw_in = true;
        last_in = k;
      }
      EXPECT_EQ(m.ray_start_o, first);
      const bool end = k >= geo.k_hi();
      EXPECT_EQ(m.ray_end_o, end);
      const bool frame_end = end && pi + 1 == geo.width() && pj + 1 == geo.height();
      EXPECT_EQ(m.frame_end_o, frame_end);
      if (end) {
        // Without skips the inside samples seen are exactly RayRange.
        int64_t k0 = 0, k1 = -1;
        const bool any = geo.RayRange(pi, pj, &k0, &k1);
        if (skip_every == 0) {
          EXPECT_EQ(saw_in, any) << "pixel " << pi << "," << pj;
          if (any && saw_in) {
            EXPECT_EQ(first_in, k0);
            EXPECT_EQ(last_in, k1);
          }
        }
        saw_in = false;
        first = true;
        k = geo.k_lo();
        if (++pi == geo.width()) {
          pi = 0;
          ++pj;
        }
        if (frame_end) done = true;
      } else {
        first = false;
        if (skip) {
          ++st.skips;
          k = skip_k;
        } else {
          ++k;
        }
      }
    }
    dut.Tick();
  }
  EXPECT_TRUE(done) << "the frame did not end";
  dut.Settle();
  EXPECT_TRUE(m.done_o);
  EXPECT_FALSE(m.busy_o);
  EXPECT_FALSE(m.valid_o);
  return st;
}

TEST(RcRaygen, TheContractsWorkedExample) {
  // docs/DATAPATH.md: a 4^3 volume at az = 30, el = 0: W = 4, k = 0 .. 4,
  // pixel (0, 0) has exactly one inside sample, k = 2 at (8780, 0, 146280);
  // 40 inside samples in all.
  std::mt19937_64 rng(1);
  host::Volume vol(4, 4, 4, 8);
  const host::ViewGeometry geo(vol, host::BasisFromAngles(30, 0), host::BBox::Whole(vol));
  ASSERT_EQ(geo.width(), 4u);
  ASSERT_EQ(geo.k_lo(), 0);
  ASSERT_EQ(geo.k_hi(), 4);
  EXPECT_EQ((geo.Point(0, 0, 2)), (host::Q16Point{8780, 0, 146280}));
  const Stats st = RunFrame(vol, geo, rng, 0, 0);
  EXPECT_EQ(st.inside, 40u);
  EXPECT_EQ(st.beats, uint64_t{4} * 4 * 5);
}

TEST(RcRaygen, RandomViewsAndBoxes) {
  const uint64_t seed = test::TestSeed();
  std::mt19937_64 rng(seed);
  int frames = 0;
  while (frames < 60) {
    const uint32_t n[3] = {1 + static_cast<uint32_t>(rng() % 12),
                           1 + static_cast<uint32_t>(rng() % 12),
                           1 + static_cast<uint32_t>(rng() % 12)};
    host::Volume vol(n[0], n[1], n[2], 8);
    host::BBox box = host::BBox::Whole(vol);
    if (rng() % 2) {
      for (int a = 0; a < 3; ++a) {
        box.lo[a] = static_cast<uint32_t>(rng() % n[a]);
        box.hi[a] = box.lo[a] + 1 + static_cast<uint32_t>(rng() % (n[a] - box.lo[a]));
      }
    }
    host::ViewBasis b;
    if (rng() % 2) {
      b = host::BasisFromAngles(static_cast<double>(rng() % 72000) / 100.0 - 360,
                                static_cast<double>(rng() % 36000) / 100.0 - 180);
    } else {
      // Raw nine integers, any lengths (not all zero).
      for (host::Q16Vec* v : {&b.u, &b.v, &b.d}) {
        do {
          for (int a = 0; a < 3; ++a) {
            (*v)[a] = rng() % 4 == 0 ? 0 : static_cast<int32_t>(rng() % 131073) - 65536;
          }
        } while ((*v)[0] == 0 && (*v)[1] == 0 && (*v)[2] == 0);
      }
    }
    std::optional<host::ViewGeometry> geo;
    try {
      geo.emplace(vol, b, box);
    } catch (const host::Error&) {
      continue;  // a box that projects to no pixel: refused, as the host does
    }
    if (geo->pixels() * static_cast<uint64_t>(geo->k_hi() - geo->k_lo() + 1) > 200000) continue;
    const bool stalls = frames % 2 == 1;
    const Stats st = RunFrame(vol, *geo, rng, 0, stalls ? 3 : 0);
    EXPECT_EQ(st.inside, geo->SamplesInside()) << "basis " << b.ToString();
    EXPECT_EQ(st.beats, geo->pixels() * static_cast<uint64_t>(geo->k_hi() - geo->k_lo() + 1));
    ++frames;
  }
}

TEST(RcRaygen, SkipsLandOnTheirSample) {
  const uint64_t seed = test::TestSeed();
  std::mt19937_64 rng(seed);
  host::Volume vol(9, 7, 11, 8);
  const host::ViewGeometry geo(vol, host::BasisFromAngles(35, -20), host::BBox::Whole(vol));
  const Stats st = RunFrame(vol, geo, rng, 3, 4);
  EXPECT_GT(st.skips, 100u);
  EXPECT_LT(st.beats, geo.pixels() * static_cast<uint64_t>(geo.k_hi() - geo.k_lo() + 1));
}

}  // namespace
}  // namespace vrc
