// SPDX-License-Identifier: MIT
// vrc_rc_interp (16-bit voxels) against host/core's TrilinearSample, the
// contract's trilinear value (docs/DATAPATH.md "The trilinear value"):
// exhaustively over all 2^24 weight triples (each with corners at the
// extremes 0 / 65535 in a pattern that changes with the triple, and with
// random corners), on random volumes at random points, and under random
// stalls on both sides (nothing lost, duplicated or reordered; the tag
// travels with its sample).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <deque>
#include <random>

#include "Vrc_interp16.h"
#include "host/core/view.h"
#include "host/core/volume.h"
#include "tests/raycast/rc_test_util.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

using Corners = std::array<uint16_t, 8>;

// The contract's value of eight corners (a + 2b + 4c) at fractions f:
// TrilinearSample of the 2 x 2 x 2 volume they make, at the point whose
// fractions are f.
class Reference {
 public:
  uint16_t Value(const Corners& c, uint32_t fx, uint32_t fy, uint32_t fz) {
    for (int k = 0; k < 8; ++k) vol_.at(k & 1, (k >> 1) & 1, (k >> 2) & 1) = c[k];
    return host::TrilinearSample(vol_, host::Q16Point{fx << 8, fy << 8, fz << 8});
  }

 private:
  host::Volume vol_{2, 2, 2, 16};
};

struct Expect {
  uint16_t value;
  uint8_t tag;
};

// Drives the interpolator: Push when it may take a sample, Step clocks it
// and checks what comes out against the queue.
class Driver {
 public:
  explicit Driver(uint64_t seed) : rng_(seed) {}
  test::Dut<Vrc_interp16>& dut() { return dut_; }
  // One clock: offers `in` (if any) and takes an output if ready_out.
  // Returns whether the input was taken.
  bool Step(const Corners* in, uint32_t fx, uint32_t fy, uint32_t fz, uint16_t expect,
            bool ready_out) {
    auto& m = *dut_.m;
    m.valid_i = in != nullptr;
    if (in) {
      for (int k = 0; k < 8; ++k) test::SetField(m.vox_i, 16 * k, 16, (*in)[k]);
      m.fx_i = fx;
      m.fy_i = fy;
      m.fz_i = fz;
      m.tag_i = tag_;
    }
    m.ready_i = ready_out;
    dut_.Settle();
    const bool taken = in && m.ready_o;
    EXPECT_EQ(m.ready_o, !m.valid_o || ready_out);
    if (m.valid_o && ready_out) {
      if (queue_.empty()) {
        ADD_FAILURE() << "an output without an input";
      } else {
        const Expect e = queue_.front();
        queue_.pop_front();
        if (m.value_o != e.value || m.tag_o != e.tag) {
          ++errors_;
          if (errors_ <= 5) {
            ADD_FAILURE() << "value " << m.value_o << " tag " << int{m.tag_o}
                          << ", expected " << e.value << " tag " << int{e.tag};
          }
        }
        ++outputs_;
      }
    }
    if (taken) queue_.push_back(Expect{expect, tag_++});
    dut_.Tick();
    return taken;
  }
  void Drain() {
    for (int i = 0; i < 8; ++i) Step(nullptr, 0, 0, 0, 0, true);
    EXPECT_TRUE(queue_.empty()) << queue_.size() << " samples never came out";
  }
  uint64_t outputs() const { return outputs_; }
  uint64_t errors() const { return errors_; }
  std::mt19937_64& rng() { return rng_; }

 private:
  test::Dut<Vrc_interp16> dut_;
  std::mt19937_64 rng_;
  std::deque<Expect> queue_;
  uint8_t tag_ = 0;
  uint64_t outputs_ = 0, errors_ = 0;
};

TEST(RcInterp, EveryWeightTripleWithExtremeAndRandomCorners) {
  Driver d(test::TestSeed());
  Reference ref;
  for (uint32_t t = 0; t < (1u << 24); ++t) {
    const uint32_t fx = t & 255, fy = (t >> 8) & 255, fz = t >> 16;
    // The extremes: each corner 0 or 65535, the pattern a hash of t, so
    // that every weight triple meets several patterns' worth of carries.
    const uint32_t h = (t * 2654435761u) >> 24;
    Corners ext, rnd;
    for (int k = 0; k < 8; ++k) ext[k] = ((h >> k) & 1) ? 65535 : 0;
    const uint64_t r = d.rng()(), r2 = d.rng()();
    for (int k = 0; k < 4; ++k) {
      rnd[k] = static_cast<uint16_t>(r >> (16 * k));
      rnd[k + 4] = static_cast<uint16_t>(r2 >> (16 * k));
    }
    ASSERT_TRUE(d.Step(&ext, fx, fy, fz, ref.Value(ext, fx, fy, fz), true));
    ASSERT_TRUE(d.Step(&rnd, fx, fy, fz, ref.Value(rnd, fx, fy, fz), true));
    if (d.errors() > 5) break;
  }
  d.Drain();
  EXPECT_EQ(d.errors(), 0u);
  EXPECT_EQ(d.outputs(), uint64_t{2} << 24);
}

TEST(RcInterp, AllCornersMaxAtEveryTripleIsMax) {
  // Weights add up to 2^24, so equal corners give that corner exactly:
  // a wrapped partial sum anywhere would not.
  Driver d(test::TestSeed());
  Corners c;
  c.fill(65535);
  for (uint32_t t = 0; t < (1u << 24); t += 4099) {
    d.Step(&c, t & 255, (t >> 8) & 255, t >> 16, 65535, true);
  }
  d.Drain();
  EXPECT_EQ(d.errors(), 0u);
}

TEST(RcInterp, RandomVolumesAtRandomPointsUnderStalls) {
  const uint64_t seed = test::TestSeed();
  Driver d(seed);
  std::mt19937_64 rng(seed ^ 0x5eed);
  for (int vol_i = 0; vol_i < 20; ++vol_i) {
    const uint32_t n[3] = {1 + static_cast<uint32_t>(rng() % 6),
                           1 + static_cast<uint32_t>(rng() % 6),
                           1 + static_cast<uint32_t>(rng() % 6)};
    const int bits = 8 + static_cast<int>(rng() % 9);
    host::Volume vol(n[0], n[1], n[2], bits);
    for (uint32_t z = 0; z < n[2]; ++z)
      for (uint32_t y = 0; y < n[1]; ++y)
        for (uint32_t x = 0; x < n[0]; ++x) vol.at(x, y, z) = rng() & vol.max_value();
    for (int s = 0; s < 2000; ++s) {
      host::Q16Point p;
      uint32_t c0[3], f[3];
      for (int a = 0; a < 3; ++a) {
        c0[a] = static_cast<uint32_t>(rng() % n[a]);
        // An inside point: at the last voxel of an axis only its corner.
        p[a] = c0[a] + 1 < n[a] ? (int64_t{c0[a]} << 16) + static_cast<int64_t>(rng() & 0xffff)
                                : int64_t{c0[a]} << 16;
        f[a] = static_cast<uint32_t>((p[a] >> 8) & 255);
      }
      Corners c;
      for (int k = 0; k < 8; ++k) {
        const uint32_t x = std::min(c0[0] + (k & 1), n[0] - 1);
        const uint32_t y = std::min(c0[1] + ((k >> 1) & 1), n[1] - 1);
        const uint32_t z = std::min(c0[2] + ((k >> 2) & 1), n[2] - 1);
        c[k] = vol.at(x, y, z);
      }
      const uint16_t expect = host::TrilinearSample(vol, p);
      // Offer until taken, the consumer ready two clocks in three.
      while (!d.Step(&c, f[0], f[1], f[2], expect, rng() % 3 != 0)) {
      }
      if (rng() % 5 == 0) d.Step(nullptr, 0, 0, 0, 0, rng() % 2 != 0);
    }
  }
  d.Drain();
  EXPECT_EQ(d.errors(), 0u);
  EXPECT_EQ(d.outputs(), 20u * 2000u);
}

TEST(RcInterp, AnchorsOfTheContract) {
  // On a voxel the value is that voxel; half way between 0 and 255 on x
  // is 127.5, rounded half up: 128; a quarter of 3 is 0.75: 1.
  Driver d(test::TestSeed());
  Reference ref;
  Corners c = {7, 99, 1000, 5, 65535, 0, 12, 13};
  d.Step(&c, 0, 0, 0, 7, true);
  Corners half = {0, 255, 0, 255, 0, 255, 0, 255};
  d.Step(&half, 128, 0, 0, 128, true);
  Corners q = {0, 3, 0, 3, 0, 3, 0, 3};
  d.Step(&q, 64, 0, 0, 1, true);
  EXPECT_EQ(ref.Value(half, 128, 0, 0), 128);
  EXPECT_EQ(ref.Value(q, 64, 0, 0), 1);
  d.Drain();
  EXPECT_EQ(d.errors(), 0u);
  EXPECT_EQ(d.outputs(), 3u);
}

}  // namespace
}  // namespace vrc
