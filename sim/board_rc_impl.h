// SPDX-License-Identifier: MIT
// The board of the ray-casting core (sim/board_rc.h) on a Verilated
// vrc_rc_top of one width: its clock, the bus, the SRAM pins (sim/sram_pins.h)
// and the SDRAM pins (sim/sdram/sdram_pins.h), through Verilator's
// documented API only. Included only by the generated board_rc_bN.cc files.
#ifndef VRC_SIM_BOARD_RC_IMPL_H_
#define VRC_SIM_BOARD_RC_IMPL_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "rtl/vrc_rc_pkg.h"
#include "sim/board.h"
#include "sim/board_rc.h"
#include "sim/sdram/sdram.h"
#include "sim/sdram/sdram_pins.h"
#include "sim/sram.h"
#include "sim/sram_pins.h"
#include "verilated.h"

namespace vrc::sim {

// kTick: a one-eval-a-clock top (sim/tick/vrc_rc_top_tick.sv, the render
// flavour, built without the RTL's assertions); otherwise vrc_rc_top itself
// (the checked flavour), clocked low and high with an eval() each.
template <class Model, bool kTick>
class BoardRc final : public Board {
 public:
  explicit BoardRc(int bits) : bits_(bits), ctx_(std::make_unique<VerilatedContext>()) {
    Attach();
    top_ = std::make_unique<Model>(ctx_.get(), "vrc");
    top_->bus_we_i = 0;
    top_->bus_re_i = 0;
    top_->bus_addr_i = 0;
    top_->bus_wdata_i = 0;
    top_->sram_a_dq_i = 0;
    top_->sram_b_dq_i = 0;
    top_->sdram_dq_i = kSdramFloatingDq;
    if constexpr (kTick) {
      top_->tick_i = 0;
    } else {
      top_->clk_i = 0;
    }
    top_->rst_ni = 1;
    top_->eval();
    Reset();
  }
  ~BoardRc() override {
    Attach();
    top_->final();
    top_.reset();
    Verilated::threadContextp(Verilated::defaultContextp());
  }

  int bits() const override { return bits_; }
  ModelFlavour flavour() const override {
    return kTick ? ModelFlavour::kRender : ModelFlavour::kChecked;
  }

  // Resets the core (the SDRAM chip keeps its contents but, as a real part,
  // must be powered up again: a new chip model) and waits for INIT_DONE.
  void Reset() override {
    Attach();
    sdram_ = std::make_unique<SdramChip>();
    top_->rst_ni = 0;
    if constexpr (kTick) {
      // The reset acts at once (it is asynchronous): the SDRAM's pins the
      // first clock's edge finds are the reset's, as in the checked
      // flavour's low-clock evaluation.
      top_->eval();
      pins_ = SdramPinsOf(*top_);
    }
    Cycle();
    Cycle();
    top_->rst_ni = 1;
    Cycle();
    constexpr uint32_t kInit = 1u << rtl::kRcStatusInitDone;
    for (int n = 0; !(Read(rtl::kRcRegStatusAddr) & kInit); ++n) {
      if (n > 100000) throw std::runtime_error("board: the SDRAM never came up");
    }
  }

  void Write(uint32_t addr, uint32_t data) override {
    Attach();
    top_->bus_addr_i = addr;
    top_->bus_wdata_i = data;
    top_->bus_we_i = 1;
    for (uint64_t n = 0; !Cycle(); ++n) {
      if (n > kRcTimeoutCycles) Hang("write", addr);
    }
    top_->bus_we_i = 0;
  }

  uint32_t Read(uint32_t addr) override {
    Attach();
    top_->bus_addr_i = addr;
    top_->bus_re_i = 1;
    uint32_t data = 0;
    for (uint64_t n = 0; !Cycle(&data); ++n) {
      if (n > kRcTimeoutCycles) Hang("read", addr);
    }
    top_->bus_re_i = 0;
    return data;
  }

  void WriteVoxels(uint32_t addr, const uint16_t* voxels, size_t n,
                   ptrdiff_t stride) override {
    for (size_t i = 0; i < n; ++i, voxels += stride) Write(addr, *voxels);
  }

  void WriteBlock(uint32_t addr, const uint32_t* words, size_t n) override {
    for (size_t i = 0; i < n; ++i) Write(addr + 4 * static_cast<uint32_t>(i), words[i]);
  }

  uint64_t cycles() const override { return cycles_; }

  void OpenTrace(const std::string& path) override {
    throw std::invalid_argument("trace " + path + ": the ray-casting board has no tracing");
  }
  void CloseTrace() override {}
  bool tracing() const override { return false; }
  void SetTraceGate(bool) override {}
  uint64_t samples() const override { return 0; }
  void InjectFault(const Fault&) override {
    throw std::invalid_argument("fault: the ray-casting board has no fault port");
  }
  bool fault_fired() const override { return false; }
  uint64_t fault_cycle() const override { return 0; }

  SramChip& chip(Chip c) override {
    switch (c) {
      case kChipA: return bank_a_.high;
      case kChipR: return bank_a_.low;
      case kChipG: return bank_b_.high;
      default: return bank_b_.low;
    }
  }

 private:
  void Attach() { Verilated::threadContextp(ctx_.get()); }

  // One clock: low and eval, where the bus samples ready and read data;
  // then the SDRAM's data pins as the chip drives them, the rising edge,
  // and both memories answer the pins the edge left (the SDRAM with the
  // pins from before it, which the chip samples at that edge). A tick top
  // takes the clock in one eval(): its SDRAM pins are registers, so before
  // the edge they are what the last evaluation left, and it shows ready and read
  // data as they were just before the edge.
  bool Cycle(uint32_t* rdata = nullptr) {
    bool ready;
    SdramPins pins;
    if constexpr (kTick) {
      pins = pins_;
      top_->sdram_dq_i = sdram_->dq_oe() ? sdram_->dq() : kSdramFloatingDq;
      tick_ = !tick_;
      top_->tick_i = tick_;
      top_->eval();
      ready = top_->bus_ready_o;
      if (rdata) *rdata = top_->bus_rdata_o;
      pins_ = SdramPinsOf(*top_);
    } else {
      top_->clk_i = 0;
      top_->eval();
      ready = top_->bus_ready_o;
      if (rdata) *rdata = top_->bus_rdata_o;
      pins = SdramPinsOf(*top_);
      top_->sdram_dq_i = sdram_->dq_oe() ? sdram_->dq() : kSdramFloatingDq;
      top_->clk_i = 1;
      top_->eval();
    }
    sdram_->Clock(pins);
    ServiceSramPins(*top_, bank_a_, bank_b_);
    ++cycles_;
    return ready;
  }

  [[noreturn]] void Hang(const char* what, uint32_t addr) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%05x", static_cast<unsigned>(addr));
    throw std::runtime_error(std::string("board: ") + what + " at " + hex +
                             " never became ready");
  }

  const int bits_;
  std::unique_ptr<VerilatedContext> ctx_;
  std::unique_ptr<Model> top_;
  std::unique_ptr<SdramChip> sdram_;
  SramBank bank_a_, bank_b_;
  uint64_t cycles_ = 0;
  bool tick_ = false;
  SdramPins pins_;  // a tick top's SDRAM pins as its last evaluation left them
};

}  // namespace vrc::sim

#endif  // VRC_SIM_BOARD_RC_IMPL_H_
