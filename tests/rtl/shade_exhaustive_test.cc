// SPDX-License-Identifier: MIT
// The shading stage's arithmetic by exhaustion (every input, so a proof for
// these 8-bit operands): vrc_shade_color for every X, Fd, Fs and rounding
// (2^25 cases), vrc_shade_opacity for every a, every Fg the table can hold
// (0..128) and rounding, and vrc_imp_gtable's clamp for every byte written,
// each against the contract (docs/DATAPATH.md "The shaded sample") written
// here another way: integer division by 128 and std::min, where the RTL
// has bit slices, (Fs << 8) - Fs and a carry test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>

#include "Vshade_color.h"
#include "Vshade_gtable.h"
#include "Vshade_opacity.h"
#include "verilated.h"

namespace vrc::test {
namespace {

// A block without reset (Dut needs clk_i and rst_ni): its own context, the
// inputs set on m->..., Settle() evaluates, Tick() is one rising edge.
template <class M>
class Block {
 public:
  Block() : ctx_(std::make_unique<VerilatedContext>()), m(std::make_unique<M>(ctx_.get(), "b")) {
    m->eval();  // the model's initialisation: the first Tick is an edge
  }
  ~Block() { m->final(); }
  void Settle() { m->eval(); }
  void Tick() {
    if constexpr (kClocked) {
      m->clk_i = 1;
      m->eval();
      m->clk_i = 0;
    }
    m->eval();
  }

 private:
  template <class T, class = void>
  struct HasClk : std::false_type {};
  template <class T>
  struct HasClk<T, std::void_t<decltype(std::declval<T&>().clk_i)>> : std::true_type {};
  static constexpr bool kClocked = HasClk<M>::value;
  std::unique_ptr<VerilatedContext> ctx_;

 public:
  std::unique_ptr<M> m;
};

TEST(ShadeColor, EveryInputIsTheContract) {
  Block<Vshade_color> d;
  uint64_t bad = 0, clamped = 0;
  for (uint32_t rnd = 0; rnd < 2; ++rnd) {
    d.m->round_i = rnd;
    for (uint32_t x = 0; x < 256; ++x) {
      d.m->color_i = x;
      for (uint32_t fd = 0; fd < 256; ++fd) {
        d.m->fd_i = fd;
        for (uint32_t fs = 0; fs < 256; ++fs) {
          d.m->fs_i = fs;
          d.Settle();
          const uint32_t q = (x * fd + 255 * fs + 64 * rnd) / 128;
          const uint32_t want = std::min<uint32_t>(q, 255);
          clamped += q > 255;
          if (d.m->color_o != want && ++bad <= 5) {
            ADD_FAILURE() << "X " << x << " Fd " << fd << " Fs " << fs << " round " << rnd
                          << ": RTL " << static_cast<int>(d.m->color_o) << ", contract "
                          << want;
          }
        }
      }
    }
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(clamped, 0u);  // the clamp was exercised
}

TEST(ShadeOpacity, EveryInputIsTheContract) {
  Block<Vshade_opacity> d;
  uint64_t bad = 0;
  for (uint32_t rnd = 0; rnd < 2; ++rnd) {
    d.m->round_i = rnd;
    for (uint32_t a = 0; a < 256; ++a) {
      d.m->alpha_i = a;
      for (uint32_t fg = 0; fg <= 128; ++fg) {
        d.m->fg_i = fg;
        d.Settle();
        const uint32_t want = (a * fg + 64 * rnd) / 128;
        if (d.m->alpha_o != want && ++bad <= 5) {
          ADD_FAILURE() << "a " << a << " Fg " << fg << " round " << rnd << ": RTL "
                        << static_cast<int>(d.m->alpha_o) << ", contract " << want;
        }
        // a' <= a: opacity never needs a clamp.
        EXPECT_LE(d.m->alpha_o, a);
      }
    }
  }
  EXPECT_EQ(bad, 0u);
}

// Every byte written to entry v reads back as min(byte, 128), one clock
// after its address; the entries are independent.
TEST(ShadeGtable, StoresEveryByteClampedAndKeepsTheOthers) {
  Block<Vshade_gtable> d;
  for (uint32_t v = 0; v < 256; ++v) {
    d.m->we_i = 1;
    d.m->waddr_i = v;
    d.m->wdata_i = 255 - v;
    d.Tick();
  }
  d.m->we_i = 0;
  for (uint32_t v = 0; v < 256; ++v) {
    d.m->re_i = 1;
    d.m->raddr_i = v;
    d.Tick();
    EXPECT_EQ(d.m->rdata_o, std::min<uint32_t>(255 - v, 128)) << "entry " << v;
  }
  // The output holds while re_i is low.
  d.m->re_i = 0;
  d.m->raddr_i = 0;
  d.Tick();
  EXPECT_EQ(d.m->rdata_o, 0u) << "entry 255 = min(0, 128), held";
}

}  // namespace
}  // namespace vrc::test
