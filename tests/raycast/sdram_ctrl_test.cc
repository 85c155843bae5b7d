// SPDX-License-Identifier: MIT
// The SDRAM controller at 133 MHz, CAS latency 2, against the chip model:
// every case runs the chip's checker, which throws on any violation.
#include <cstdio>
#include <random>
#include <vector>

#include "Vvrc_rc_sdram.h"
#include "tests/raycast/sdram_ctrl_harness.h"

namespace vrc::test {
namespace {

using Harness = SdramCtrlHarness<Vvrc_rc_sdram>;

TEST(RcSdram, InitialisesAfterThePowerUpWait) {
  Harness h;
  // Nothing is taken before the sequence is over: not before 100 us.
  EXPECT_FALSE(h.m().req_ready_o);
  ASSERT_TRUE(h.WaitInit(20000));
  EXPECT_GE(h.chip().cycle(), h.chip().cycles().power_up);
  EXPECT_TRUE(h.chip().initialised());
  EXPECT_EQ(h.chip().cas_latency(), 2);
  EXPECT_EQ(h.chip().burst_length(), 8);
  EXPECT_EQ(h.chip().stats().refreshes, 2u);
}

TEST(RcSdram, RandomTrafficMatchesShadowMemory) {
  const uint64_t seed = TestSeed();
  std::mt19937_64 rng(seed);
  Harness h;
  ASSERT_TRUE(h.WaitInit(20000));
  const SdramFigures f = h.Run(RandomTraffic(rng, 12000, 3));
  PrintFigures("random (3 rows/bank)", f);
  EXPECT_EQ(h.mismatches(), 0);
  h.CheckShadow();
  EXPECT_GT(f.hits, 0u);
  EXPECT_GT(f.misses, 0u);
  // Refresh kept pace: one per tREFI at least over the whole run (the
  // checker would have stopped the run otherwise; this shows it was needed).
  EXPECT_GE(h.chip().stats().refreshes,
            h.chip().cycle() / h.chip().cycles().trefi);
}

TEST(RcSdram, IdleControllerKeepsRefreshing) {
  Harness h;
  ASSERT_TRUE(h.WaitInit(20000));
  const uint64_t before = h.chip().stats().refreshes;
  const int64_t trefi = h.chip().cycles().trefi;
  for (int64_t i = 0; i < 5 * trefi; ++i) h.Tick();
  EXPECT_GE(h.chip().stats().refreshes - before, 5u);
  EXPECT_LE(h.chip().stats().refreshes - before, 6u);  // not needlessly often
}

TEST(RcSdram, SequentialAndRandomBandwidth) {
  const uint64_t seed = TestSeed();
  std::mt19937_64 rng(seed);
  Harness h;
  ASSERT_TRUE(h.WaitInit(20000));
  // 64K words (8 rows of each bank) written, then read back, in order.
  const SdramFigures w = h.Run(Sequential(rng, 0x123000, 8192, true));
  const SdramFigures r = h.Run(Sequential(rng, 0x123000, 8192, false));
  PrintFigures("sequential writes", w);
  PrintFigures("sequential reads", r);
  EXPECT_EQ(h.mismatches(), 0);
  // A row miss every 512 words, hidden behind the previous bank's burst,
  // and one after each refresh (it closes every row).
  for (const SdramFigures* f : {&w, &r}) {
    EXPECT_GE(f->misses, 8192u * 8 / 512);
    EXPECT_LE(f->misses, 8192u * 8 / 512 + f->refreshes);
    EXPECT_GE(f->refreshes, f->cycles / 1041);
  }
  EXPECT_GT(w.WordsPerClock(), 0.95);
  EXPECT_GT(r.WordsPerClock(), 0.95);
  // Random lines over the whole part: nearly every request misses.
  std::vector<SdramRequest> reqs(4000);
  for (SdramRequest& q : reqs) {
    q.write = false;
    q.addr = static_cast<uint32_t>(rng()) & 0xfffff8u;
  }
  const SdramFigures x = h.Run(reqs);
  PrintFigures("random reads", x);
  EXPECT_EQ(h.mismatches(), 0);
  EXPECT_GT(x.misses, x.requests * 9 / 10);
  EXPECT_GT(x.WordsPerClock(), 0.3);
  EXPECT_LT(x.WordsPerClock(), r.WordsPerClock());
}

TEST(RcSdram, UnalignedRequestIsAProtocolErrorAndTouchesNothing) {
  std::mt19937_64 rng(7);
  Harness h;
  ASSERT_TRUE(h.WaitInit(20000));
  std::vector<SdramRequest> line = Sequential(rng, 0x4000, 1, true);
  h.Run(line);
  EXPECT_FALSE(h.m().proto_err_o);
  const sim::SdramStats before = h.chip().stats();
  SdramRequest bad = line[0];
  bad.addr = 0x4007;  // every one of the three low bits set
  bad.data.fill(0xbeef);
  h.Submit(bad);
  h.Drain();
  EXPECT_TRUE(h.m().proto_err_o);
  EXPECT_EQ(h.chip().stats().writes, before.writes);
  EXPECT_EQ(h.chip().stats().activates, before.activates);
  h.CheckShadow();  // still the first line's data
  // Sticky until cleared; traffic goes on.
  for (int i = 0; i < 10; ++i) h.Tick();
  EXPECT_TRUE(h.m().proto_err_o);
  h.m().proto_err_clr_i = 1;
  h.Tick();
  h.m().proto_err_clr_i = 0;
  h.Tick();
  EXPECT_FALSE(h.m().proto_err_o);
  SdramRequest rd = line[0];
  rd.write = false;
  h.Run({rd});
  EXPECT_EQ(h.reads_returned(), 1u);
  EXPECT_EQ(h.mismatches(), 0);
}

TEST(RcSdram, ReadAfterWriteSameLineSeesNewData) {
  std::mt19937_64 rng(11);
  Harness h;
  ASSERT_TRUE(h.WaitInit(20000));
  std::vector<SdramRequest> reqs;
  // Alternate write and read of the same line, then a row miss in the same
  // bank between them: every read must see the write just before it.
  for (int i = 0; i < 50; ++i) {
    SdramRequest w = Sequential(rng, (i % 2 ? 0x2000u : 0x402000u), 1, true)[0];
    SdramRequest r = w;
    r.write = false;
    reqs.push_back(w);
    reqs.push_back(r);
  }
  h.Run(reqs);
  EXPECT_EQ(h.reads_returned(), 50u);
  EXPECT_EQ(h.mismatches(), 0);
}

// Clocks from a read being taken to its data: a row hit, an idle bank
// (+ tRCD) and another row open in the bank (+ tRP + tRCD), at CL 2.
TEST(RcSdram, ReadLatencyInClocks) {
  std::mt19937_64 rng(3);
  Harness h;
  ASSERT_TRUE(h.WaitInit(20000));
  auto latency = [&h](uint32_t addr) {
    SdramRequest r;
    r.addr = addr;
    const uint64_t before = h.reads_returned();
    h.Submit(r);
    const uint64_t taken = h.cycle();
    while (h.reads_returned() == before && h.cycle() < taken + 100) h.Tick();
    const uint64_t clocks = h.cycle() - taken;
    h.Drain();
    return clocks;
  };
  EXPECT_EQ(latency(0x000800), 13u);  // bank 0 idle: ACTIVE first
  EXPECT_EQ(latency(0x000808), 11u);  // the same row: a hit
  EXPECT_EQ(latency(0x001000), 15u);  // bank 0, row 2: PRECHARGE, ACTIVE
  EXPECT_EQ(h.mismatches(), 0);
}

}  // namespace
}  // namespace vrc::test
