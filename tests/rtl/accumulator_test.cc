// vrc_opacity_acc and vrc_color_acc alone, at B = 8 and 16, against the
// contract's formulas (host/datapath.h) with seeded random inputs.
#include <gtest/gtest.h>

#include <random>

#include "Vvrc_color_acc_b16.h"
#include "Vvrc_color_acc_b8.h"
#include "Vvrc_opacity_acc_b16.h"
#include "Vvrc_opacity_acc_b8.h"
#include "host/datapath.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

using host::Accum;
using host::Datapath;
using host::PackEntry;
using host::Rounding;

template <class M>
void OpacityAgainstModel(int bits) {
  test::Dut<M> dut;
  std::mt19937_64 rng(test::TestSeed());
  for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
    const Datapath dp{bits, r};
    dut.m->round_i = r == Rounding::kNearest;
    dut.m->clear_i = 1;
    dut.Tick();
    dut.m->clear_i = 0;
    Accum model;
    for (int i = 0; i < 20000; ++i) {
      const bool clear = rng() % 64 == 0;
      const bool en = rng() % 4 != 0;
      const uint32_t a = rng() % 3 == 0 ? rng() % 4 : rng() % 129;
      dut.m->clear_i = clear;
      dut.m->en_i = en;
      dut.m->alpha_i = a;
      dut.Settle();
      const uint32_t w = ((dp.One() - model.a) * a + dp.Half()) >> 7;
      ASSERT_EQ(dut.m->weight_o, w) << "sample " << i;
      dut.Tick();
      if (clear) {
        model = Accum{};
      } else if (en) {
        dp.Sample(model, PackEntry(0, 0, 0, a));
      }
      ASSERT_EQ(dut.m->acc_o, model.a) << "sample " << i;
    }
  }
}

template <class M>
void ColourAgainstModel(int bits) {
  test::Dut<M> dut;
  std::mt19937_64 rng(test::TestSeed());
  const uint32_t one = 1u << (bits - 1), max = (1u << bits) - 1;
  bool saw_sat = false;
  for (int round = 0; round < 2; ++round) {
    const uint32_t h = round ? 64 : 0;
    dut.m->round_i = round;
    dut.m->en_i = 0;
    dut.m->clear_i = 1;
    dut.Tick();
    uint32_t c = 0;
    for (int i = 0; i < 20000; ++i) {
      const bool clear = rng() % 256 == 0;
      const bool en = rng() % 4 != 0;
      const uint32_t w = rng() % 2 ? rng() % (one + 1) : rng() % 8;
      const uint32_t x = rng() % 256;
      dut.m->clear_i = clear;
      dut.m->en_i = en;
      dut.m->weight_i = w;
      dut.m->color_i = x;
      dut.Settle();
      const uint32_t sum = c + ((w * x + h) >> 7);
      ASSERT_EQ(dut.m->sat_o, en && sum > max) << "sample " << i;
      saw_sat |= en && !clear && sum > max;
      dut.Tick();
      if (clear) {
        c = 0;
      } else if (en) {
        c = sum > max ? max : sum;
      }
      ASSERT_EQ(dut.m->acc_o, c) << "sample " << i;
    }
  }
  // Random weights up to ONE fill the channel quickly: clamping was exercised.
  EXPECT_TRUE(saw_sat);
}

TEST(OpacityAcc, MatchesModelB8) { OpacityAgainstModel<Vvrc_opacity_acc_b8>(8); }
TEST(OpacityAcc, MatchesModelB16) { OpacityAgainstModel<Vvrc_opacity_acc_b16>(16); }
TEST(ColorAcc, MatchesModelAndClampsB8) { ColourAgainstModel<Vvrc_color_acc_b8>(8); }
TEST(ColorAcc, MatchesModelAndClampsB16) { ColourAgainstModel<Vvrc_color_acc_b16>(16); }

}  // namespace
}  // namespace vrc
