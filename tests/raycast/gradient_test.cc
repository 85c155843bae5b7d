// SPDX-License-Identifier: MIT
// vrc_rc_cdiff and vrc_rc_gradient (16-bit voxels) against host/core's
// VoxelGradient, SampleGradient, DirectionIndex and MagnitudeIndex
// (docs/DATAPATH.md "Shading"): random small volumes (every border clamp
// met) at random inside points, the contract's anchor table, random
// gradients over the whole 17-bit range at every r, and stalls.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <random>

#include "Vrc_cdiff16.h"
#include "Vrc_gradient16.h"
#include "host/core/shade.h"
#include "host/core/view.h"
#include "host/core/volume.h"
#include "tests/contract_anchors.h"
#include "tests/raycast/rc_test_util.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

constexpr int kGW = 17;

struct Out {
  host::Gradient g;
  uint32_t dir, mag;
  uint8_t tag;
};

// The gradient block with a queue of what must come out, in order.
class GradientDriver {
 public:
  void SetBits(int r) { dut_.m->bits_i = r; }
  // Offers corner gradients (corner k component c at 3k + c) and weights
  // until taken, the consumer ready as `ready` says each clock.
  template <class Ready>
  void Offer(const std::array<host::Gradient, 8>& corners, const uint32_t f[3], const Out& expect,
             Ready&& ready) {
    auto& m = *dut_.m;
    for (int k = 0; k < 8; ++k) {
      test::SetField(m.grad_i, (3 * k + 0) * kGW, kGW, static_cast<uint64_t>(corners[k].x));
      test::SetField(m.grad_i, (3 * k + 1) * kGW, kGW, static_cast<uint64_t>(corners[k].y));
      test::SetField(m.grad_i, (3 * k + 2) * kGW, kGW, static_cast<uint64_t>(corners[k].z));
    }
    m.fx_i = f[0];
    m.fy_i = f[1];
    m.fz_i = f[2];
    Out e = expect;
    e.tag = tag_;
    m.tag_i = tag_;
    m.valid_i = 1;
    bool taken = false;
    while (!taken) taken = Clock(ready(), &e);
    m.valid_i = 0;
  }
  void Drain() {
    for (int i = 0; i < 40; ++i) Clock(true, nullptr);
    EXPECT_TRUE(queue_.empty()) << queue_.size() << " samples never came out";
  }
  uint64_t outputs() const { return outputs_; }

 private:
  bool Clock(bool ready, const Out* offered) {
    auto& m = *dut_.m;
    m.ready_i = ready;
    dut_.Settle();
    const bool taken = offered && m.valid_i && m.ready_o;
    if (m.valid_o && ready) {
      if (queue_.empty()) {
        ADD_FAILURE() << "an output without an input";
      } else {
        const Out e = queue_.front();
        queue_.pop_front();
        const host::Gradient g{static_cast<int32_t>(test::GetField(m.grad_o, 0, kGW, true)),
                               static_cast<int32_t>(test::GetField(m.grad_o, kGW, kGW, true)),
                               static_cast<int32_t>(test::GetField(m.grad_o, 2 * kGW, kGW, true))};
        EXPECT_EQ(g.x, e.g.x);
        EXPECT_EQ(g.y, e.g.y);
        EXPECT_EQ(g.z, e.g.z);
        EXPECT_EQ(m.dir_o, e.dir) << "G " << e.g.x << "," << e.g.y << "," << e.g.z;
        EXPECT_EQ(m.mag_o, e.mag) << "G " << e.g.x << "," << e.g.y << "," << e.g.z;
        EXPECT_EQ(m.tag_o, e.tag);
        ++outputs_;
      }
    }
    if (taken) {
      queue_.push_back(*offered);
      ++tag_;
    }
    dut_.Tick();
    return taken;
  }

  test::Dut<Vrc_gradient16> dut_;
  std::deque<Out> queue_;
  uint8_t tag_ = 0;
  uint64_t outputs_ = 0;
};

Out Expected(const host::Gradient& g, int bits) {
  return Out{g, host::DirectionIndex(g), host::MagnitudeIndex(g, bits), 0};
}

TEST(RcGradient, AnchorsOfTheContract) {
  // docs/DATAPATH.md "The direction index", its table (tests/
  // contract_anchors.h): G, index, magnitude index at r = 8, 12, 16.
  const uint32_t f[3] = {37, 200, 5};  // equal corners: any weights give G
  const int widths[3] = {8, 12, 16};
  for (int w = 0; w < 3; ++w) {
    GradientDriver d;
    d.SetBits(widths[w]);
    for (const test::DirectionAnchor& r : test::kDirectionAnchors) {
      const host::Gradient g{r.gx, r.gy, r.gz};
      std::array<host::Gradient, 8> c;
      c.fill(g);
      d.Offer(c, f, Out{g, r.index, r.magnitude[w], 0}, [] { return true; });
    }
    d.Drain();
    EXPECT_EQ(d.outputs(), std::size(test::kDirectionAnchors));
  }
}

TEST(RcGradient, WholeRangeGradientsAtEveryWidth) {
  const uint64_t seed = test::TestSeed();
  std::mt19937_64 rng(seed);
  for (int bits = 8; bits <= 16; ++bits) {
    GradientDriver d;
    d.SetBits(bits);
    const int32_t top = (1 << bits) - 1;
    for (int s = 0; s < 3000; ++s) {
      host::Gradient g;
      int32_t* comp[3] = {&g.x, &g.y, &g.z};
      for (int32_t* c : comp) {
        switch (rng() % 5) {
          case 0: *c = 0; break;
          case 1: *c = (rng() & 1) ? top : -top; break;
          case 2: *c = static_cast<int32_t>(rng() % 7) - 3; break;
          default: *c = static_cast<int32_t>(rng() % (2 * top + 1)) - top; break;
        }
      }
      std::array<host::Gradient, 8> c;
      c.fill(g);
      const uint32_t f[3] = {static_cast<uint32_t>(rng() & 255),
                             static_cast<uint32_t>(rng() & 255),
                             static_cast<uint32_t>(rng() & 255)};
      d.Offer(c, f, Expected(g, bits), [&rng] { return rng() % 4 != 0; });
    }
    d.Drain();
    EXPECT_EQ(d.outputs(), 3000u);
  }
}

// The 32 voxels vrc_rc_cdiff takes, read at clamped indices as the cache
// delivers them, for the cell at c0.
class Neighbourhood {
 public:
  Neighbourhood() : ctx_(std::make_unique<VerilatedContext>()) {
    m_ = std::make_unique<Vrc_cdiff16>(ctx_.get(), "cdiff");
  }
  ~Neighbourhood() { m_->final(); }
  std::array<host::Gradient, 8> Corners(const host::Volume& vol, const uint32_t c0[3]) {
    const auto& n = vol.dims();
    const auto lo = [](uint32_t v) { return v > 0 ? v - 1 : 0; };
    const auto up = [&n](int a, uint32_t v) { return std::min(v, n[a] - 1); };
    uint32_t x[2], y[2], z[2];
    for (int s = 0; s < 2; ++s) {
      x[s] = up(0, c0[0] + s);
      y[s] = up(1, c0[1] + s);
      z[s] = up(2, c0[2] + s);
    }
    for (int k = 0; k < 8; ++k) {
      test::SetField(m_->core_i, 16 * k, 16, vol.at(x[k & 1], y[(k >> 1) & 1], z[k >> 2]));
    }
    for (int k = 0; k < 4; ++k) {
      const int p = k & 1, q = k >> 1;
      m_->xm_i = test::Put64(m_->xm_i, 16 * k, 16, vol.at(lo(c0[0]), y[p], z[q]));
      m_->xp_i = test::Put64(m_->xp_i, 16 * k, 16, vol.at(up(0, c0[0] + 2), y[p], z[q]));
      m_->ym_i = test::Put64(m_->ym_i, 16 * k, 16, vol.at(x[p], lo(c0[1]), z[q]));
      m_->yp_i = test::Put64(m_->yp_i, 16 * k, 16, vol.at(x[p], up(1, c0[1] + 2), z[q]));
      m_->zm_i = test::Put64(m_->zm_i, 16 * k, 16, vol.at(x[p], y[q], lo(c0[2])));
      m_->zp_i = test::Put64(m_->zp_i, 16 * k, 16, vol.at(x[p], y[q], up(2, c0[2] + 2)));
    }
    m_->last_i = (c0[0] == n[0] - 1 ? 1 : 0) | (c0[1] == n[1] - 1 ? 2 : 0) |
                 (c0[2] == n[2] - 1 ? 4 : 0);
    m_->eval();
    std::array<host::Gradient, 8> g;
    for (int k = 0; k < 8; ++k) {
      g[k].x = static_cast<int32_t>(test::GetField(m_->grad_o, (3 * k + 0) * kGW, kGW, true));
      g[k].y = static_cast<int32_t>(test::GetField(m_->grad_o, (3 * k + 1) * kGW, kGW, true));
      g[k].z = static_cast<int32_t>(test::GetField(m_->grad_o, (3 * k + 2) * kGW, kGW, true));
    }
    return g;
  }

 private:
  std::unique_ptr<VerilatedContext> ctx_;
  std::unique_ptr<Vrc_cdiff16> m_;
};

TEST(RcGradient, RandomVolumesAtRandomInsidePoints) {
  const uint64_t seed = test::TestSeed();
  std::mt19937_64 rng(seed);
  Neighbourhood nb;
  for (int vol_i = 0; vol_i < 24; ++vol_i) {
    const uint32_t n[3] = {1 + static_cast<uint32_t>(rng() % 5),
                           1 + static_cast<uint32_t>(rng() % 5),
                           1 + static_cast<uint32_t>(rng() % 5)};
    const int bits = vol_i % 3 == 0 ? 8 : vol_i % 3 == 1 ? 12 : 16;
    host::Volume vol(n[0], n[1], n[2], bits);
    const bool extremes = vol_i % 4 == 0;
    for (uint32_t z = 0; z < n[2]; ++z)
      for (uint32_t y = 0; y < n[1]; ++y)
        for (uint32_t x = 0; x < n[0]; ++x)
          vol.at(x, y, z) = extremes ? ((rng() & 1) ? vol.max_value() : 0)
                                     : static_cast<uint16_t>(rng() & vol.max_value());
    GradientDriver d;
    d.SetBits(bits);
    for (int s = 0; s < 400; ++s) {
      uint32_t c0[3], f[3];
      int64_t p[3];
      for (int a = 0; a < 3; ++a) {
        c0[a] = static_cast<uint32_t>(rng() % n[a]);
        p[a] = c0[a] + 1 < n[a] ? (int64_t{c0[a]} << 16) + static_cast<int64_t>(rng() & 0xffff)
                                : int64_t{c0[a]} << 16;
        f[a] = static_cast<uint32_t>((p[a] >> 8) & 255);
      }
      const std::array<host::Gradient, 8> corners = nb.Corners(vol, c0);
      for (int k = 0; k < 8; ++k) {
        const uint32_t x = std::min(c0[0] + (k & 1), n[0] - 1);
        const uint32_t y = std::min(c0[1] + ((k >> 1) & 1), n[1] - 1);
        const uint32_t z = std::min(c0[2] + ((k >> 2) & 1), n[2] - 1);
        ASSERT_EQ(corners[k], host::VoxelGradient(vol, x, y, z))
            << "corner " << k << " of cell " << c0[0] << "," << c0[1] << "," << c0[2];
      }
      const host::Gradient g = host::SampleGradient(vol, p[0], p[1], p[2]);
      d.Offer(corners, f, Expected(g, bits), [&rng] { return rng() % 3 != 0; });
    }
    d.Drain();
    EXPECT_EQ(d.outputs(), 400u);
  }
}

TEST(RcGradient, GradientAnchorsOfTheContract) {
  // docs/DATAPATH.md "Gradient anchors": vol[x][y][z] = (7 x^2 + 13 y +
  // 29 z) mod 60 on 4 x 3 x 2; the sample gradients at two Q16 points,
  // through the 32-voxel neighbourhood and the hardware's interpolation.
  host::Volume vol(4, 3, 2, 8);
  for (uint32_t z = 0; z < 2; ++z)
    for (uint32_t y = 0; y < 3; ++y)
      for (uint32_t x = 0; x < 4; ++x) vol.at(x, y, z) = (7 * x * x + 13 * y + 29 * z) % 60;
  Neighbourhood nb;
  GradientDriver d;
  d.SetBits(8);
  for (const test::GradientAnchor& a : test::kSampleGradientAnchors) {
    const int64_t p[3] = {a.px, a.py, a.pz};
    uint32_t c0[3], f[3];
    for (int k = 0; k < 3; ++k) {
      c0[k] = static_cast<uint32_t>(p[k] >> 16);
      f[k] = static_cast<uint32_t>((p[k] >> 8) & 255);
    }
    const host::Gradient g{a.gx, a.gy, a.gz};
    d.Offer(nb.Corners(vol, c0), f, Expected(g, 8), [] { return true; });
  }
  d.Drain();
  EXPECT_EQ(d.outputs(), std::size(test::kSampleGradientAnchors));
}

}  // namespace
}  // namespace vrc
