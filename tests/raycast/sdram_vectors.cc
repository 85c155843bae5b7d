// SPDX-License-Identifier: MIT
// Writes the vectors of the SDRAM controller's Icarus cross-simulation: the
// Verilated controller against the chip model (its checker on) through
// power-up and seeded random traffic, every clock's inputs and outputs.
// Usage: rc_sdram_vectors OUT_FILE [REQUESTS]   (VRC_SEED sets the seed)
#include <cstdio>
#include <cstdlib>
#include <random>

#include "Vvrc_rc_sdram.h"
#include "tests/raycast/sdram_ctrl_harness.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: rc_sdram_vectors OUT_FILE [REQUESTS]\n");
    return 2;
  }
  const int n = argc == 3 ? std::atoi(argv[2]) : 3000;
  if (n <= 0 || n > 1000000) {
    std::fprintf(stderr,
                 "rc_sdram_vectors: REQUESTS: %s is not in 1 .. 1000000\n",
                 argv[2]);
    return 2;
  }
  std::FILE* f = std::fopen(argv[1], "w");
  if (f == nullptr) {
    std::fprintf(stderr, "rc_sdram_vectors: %s: cannot open for writing\n",
                 argv[1]);
    return 1;
  }
  std::mt19937_64 rng(vrc::test::TestSeed());
  try {
    vrc::test::SdramCtrlHarness<Vvrc_rc_sdram> h;
    h.SetTrace(f);
    if (!h.WaitInit(20000)) throw std::runtime_error("no init_done_o");
    h.Run(vrc::test::RandomTraffic(rng, n, 3));
    vrc::test::SdramRequest bad;  // one protocol error too
    bad.addr = 0x1235;
    h.Submit(bad);
    h.Drain();
    if (h.mismatches() != 0) throw std::runtime_error("read data mismatches");
  } catch (const std::exception& e) {
    std::fclose(f);
    std::fprintf(stderr, "rc_sdram_vectors: %s\n", e.what());
    return 1;
  }
  return std::fclose(f) == 0 ? 0 : 1;
}
