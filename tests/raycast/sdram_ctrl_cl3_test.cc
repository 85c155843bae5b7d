// SPDX-License-Identifier: MIT
// The SDRAM controller at 143 MHz (tCK = 7 ns), CAS latency 3: the timings
// in cycles come from the clock parameter, the chip checks them at 7 ns.
#include <random>

#include "Vvrc_rc_sdram_cl3.h"
#include "tests/raycast/sdram_ctrl_harness.h"

namespace vrc::test {
namespace {

sim::SdramTiming At143MHz() {
  sim::SdramTiming t;
  t.tck_ns = 7.0;
  return t;
}

TEST(RcSdramCl3, RandomTrafficMatchesShadowMemory) {
  const uint64_t seed = TestSeed();
  std::mt19937_64 rng(seed);
  SdramCtrlHarness<Vvrc_rc_sdram_cl3> h(At143MHz());
  ASSERT_TRUE(h.WaitInit(20000));
  EXPECT_EQ(h.chip().cas_latency(), 3);
  const SdramFigures f = h.Run(RandomTraffic(rng, 6000, 3));
  PrintFigures("CL 3 random (3 rows)", f);
  EXPECT_EQ(h.mismatches(), 0);
  h.CheckShadow();
  EXPECT_GT(f.hits, 0u);
  EXPECT_GT(f.misses, 0u);
  const SdramFigures s = h.Run(Sequential(rng, 0x10000, 4096, false));
  PrintFigures("CL 3 sequential reads", s);
  EXPECT_EQ(h.mismatches(), 0);
  EXPECT_GT(s.WordsPerClock(), 0.95);
}

}  // namespace
}  // namespace vrc::test
