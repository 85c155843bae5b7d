// SPDX-License-Identifier: MIT
// Helpers of the RTL block tests: a Verilated block with its own context,
// clocked by hand, and the seed every random test prints and replays.
#ifndef VRC_TESTS_RTL_RTL_TEST_UTIL_H_
#define VRC_TESTS_RTL_RTL_TEST_UTIL_H_

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include "verilated.h"

namespace vrc::test {

// The seed of a random test: $VRC_SEED when set, else fresh; printed so that
// a failure can be replayed.
inline uint64_t TestSeed() {
  uint64_t seed;
  if (const char* s = std::getenv("VRC_SEED")) {
    seed = std::strtoull(s, nullptr, 0);
  } else {
    seed = std::random_device{}();
  }
  std::printf("seed %llu (replay with VRC_SEED=%llu)\n",
              static_cast<unsigned long long>(seed),
              static_cast<unsigned long long>(seed));
  return seed;
}

// A model built with coverage (make coverage's raycast_cache and
// raycast_sdram harnesses, scripts/raycast_cache_check.sh and
// raycast_sdram_coverage.sh): its context's counts, one file a model, into
// $VRC_COVERAGE_DIR, for verilator_coverage to merge. Nothing otherwise.
inline void WriteCoverage([[maybe_unused]] VerilatedContext& ctx) {
#if VM_COVERAGE
  static int files = 0;  // one counter for every model type of the process
  if (const char* dir = std::getenv("VRC_COVERAGE_DIR")) {
    ctx.coveragep()->write(
        (std::string(dir) + "/dut_" + std::to_string(files++) + ".dat").c_str());
  }
#endif
}

// A block with clk_i and rst_ni, reset on construction. Inputs are set on
// m->..., Settle() evaluates the combinational outputs, Tick() is one rising
// edge (the inputs as set are what the edge samples).
template <class M>
class Dut {
 public:
  Dut() : ctx_(std::make_unique<VerilatedContext>()) {
    m = std::make_unique<M>(ctx_.get(), "dut");
    m->clk_i = 0;
    m->rst_ni = 1;
    m->eval();
    m->rst_ni = 0;
    m->eval();
    m->rst_ni = 1;
    m->eval();
  }
  ~Dut() {
    m->final();
    WriteCoverage(*ctx_);
  }
  void Settle() { m->eval(); }
  void Tick() {
    m->clk_i = 1;
    m->eval();
    m->clk_i = 0;
    m->eval();
  }

 private:
  // Declared before the model, so that it outlives it.
  std::unique_ptr<VerilatedContext> ctx_;

 public:
  std::unique_ptr<M> m;
};

}  // namespace vrc::test

#endif  // VRC_TESTS_RTL_RTL_TEST_UTIL_H_
