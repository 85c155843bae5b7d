// SPDX-License-Identifier: MIT
// A Verilated vrc_imp_top on its local bus and two SRAM banks, as a
// host::PciDevice, so that the RTL tests drive it through the improved
// board's driver (host/driver/imp_driver.h). Clocked as sim/board_impl.h
// clocks vrc_top: the falling edge samples ready and read data, then the
// rising edge, then the SRAM answers the pins it left (sim/sram_pins.h).
#ifndef VRC_TESTS_RTL_IMP_PIN_DEVICE_H_
#define VRC_TESTS_RTL_IMP_PIN_DEVICE_H_

#include <climits>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "host/driver/pci_driver.h"
#include "sim/sram.h"
#include "sim/sram_pins.h"
#include "verilated.h"

namespace vrc::test {

template <class Model>
class ImpPinDevice final : public host::PciDevice {
 public:
  static constexpr int kTimeoutCycles = 100000;

  ImpPinDevice() : ctx_(std::make_unique<VerilatedContext>()) {
    top_ = std::make_unique<Model>(ctx_.get(), "imp");
    top_->bus_we_i = 0;
    top_->bus_re_i = 0;
    top_->bus_addr_i = 0;
    top_->bus_wdata_i = 0;
    top_->fault_xor_i = 0;
    top_->fault_set_i = 0;
    top_->fault_clr_i = 0;
    top_->fault_shade_xor_i = 0;
    top_->clk_i = 0;
    top_->rst_ni = 0;
    top_->eval();
    Cycle();
    Cycle();
    top_->rst_ni = 1;
    Cycle();
  }
  ~ImpPinDevice() override { top_->final(); }

  void Write32(uint32_t offset, uint32_t data) override {
    top_->bus_addr_i = offset;
    top_->bus_wdata_i = data;
    top_->bus_we_i = 1;
    for (int n = 0; !Cycle(); ++n) {
      if (n > kTimeoutCycles) throw std::runtime_error("write never ready at " + Hex(offset));
    }
    top_->bus_we_i = 0;
  }
  uint32_t Read32(uint32_t offset) override {
    top_->bus_addr_i = offset;
    top_->bus_re_i = 1;
    uint32_t data = 0;
    for (int n = 0; !Cycle(&data); ++n) {
      if (n > kTimeoutCycles) throw std::runtime_error("read never ready at " + Hex(offset));
    }
    top_->bus_re_i = 0;
    return data;
  }
  void WriteRepeated16(uint32_t offset, const uint16_t* data, size_t n,
                       ptrdiff_t stride) override {
    for (size_t i = 0; i < n; ++i) Write32(offset, data[static_cast<ptrdiff_t>(i) * stride]);
  }
  uint64_t cycles() const override { return cycles_; }

  // Clocks with the bus idle.
  void Idle(int n) {
    for (int i = 0; i < n; ++i) Cycle();
  }
  // XORs `mask` ({a', R'} << 16 | {Fd, Fs}) into the shading stage's
  // registers at the `nth` HI clock from now (0: the next), once.
  void FlipShadeAt(int nth, uint32_t mask) {
    flip_countdown_ = nth;
    flip_mask_ = mask;
    ctx_->errorLimit(INT_MAX);
  }
  sim::SramBank& bank_a() { return bank_a_; }
  sim::SramBank& bank_b() { return bank_b_; }

 private:
  static std::string Hex(uint32_t v) { return std::to_string(v); }

  bool Cycle(uint32_t* rdata = nullptr) {
    top_->clk_i = 0;
    top_->eval();
    const bool ready = top_->bus_ready_o;
    if (rdata) *rdata = top_->bus_rdata_o;
    // The shading registers load at the end of a HI clock: the one whose
    // bank-A address is even with a lookup under way.
    const bool hi = !top_->sram_a_ce_no && (top_->sram_a_addr_o & 1) == 0 &&
                    top_->sram_a_we_no;
    if (flip_countdown_ >= 0 && hi) {
      top_->fault_shade_xor_i = flip_countdown_ == 0 ? flip_mask_ : 0;
      --flip_countdown_;
      top_->eval();
    }
    top_->clk_i = 1;
    top_->eval();
    top_->fault_shade_xor_i = 0;
    ++cycles_;
    sim::ServiceSramPins(*top_, bank_a_, bank_b_);
    return ready;
  }

  std::unique_ptr<VerilatedContext> ctx_;
  std::unique_ptr<Model> top_;
  sim::SramBank bank_a_, bank_b_;
  uint64_t cycles_ = 0;
  int flip_countdown_ = -1;
  uint32_t flip_mask_ = 0;
};

}  // namespace vrc::test

#endif  // VRC_TESTS_RTL_IMP_PIN_DEVICE_H_
