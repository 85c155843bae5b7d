// SPDX-License-Identifier: MIT
// The SDRAM checker's self-test (vrc_rc_sdram_check_tb of
// tests/raycast/vrc_rc_sdram_check_tb.sv, every rule broken alone) under
// Verilator --timing with coverage: make coverage's raycast_sdram harness
// (scripts/raycast_sdram_coverage.sh), so that the checker's error branches
// count. Runs the testbench to its $finish, then writes the counts.
// Usage: sdram_check_cov DAT [+verilator+... plusargs]
#include <cstdio>
#include <memory>

#include "Vsdram_check_tb.h"
#include "verilated.h"
#include "verilated_cov.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: sdram_check_cov DAT [plusargs]\n");
    return 2;
  }
  const auto ctx = std::make_unique<VerilatedContext>();
  ctx->commandArgs(argc - 1, argv + 1);
  const auto tb = std::make_unique<Vsdram_check_tb>(ctx.get(), "TOP");
  while (!ctx->gotFinish()) {
    tb->eval();
    if (!tb->eventsPending()) break;
    ctx->time(tb->nextTimeSlot());
  }
  tb->final();
  ctx->coveragep()->write(argv[1]);
  if (!ctx->gotFinish()) {
    std::fprintf(stderr, "sdram_check_cov: the testbench stopped before $finish\n");
    return 1;
  }
  return 0;
}
