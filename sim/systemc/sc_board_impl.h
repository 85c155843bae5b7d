// The per-model implementation of ScBoard: the Verilated SystemC model is a
// child module whose ports are bound to DirectSignal channels; `Eval` is the
// model's generated evaluation function, called after each clock edge the
// board drives. Included only by the generated sc_board_*.cc files.
#ifndef VRC_SIM_SYSTEMC_SC_BOARD_IMPL_H_
#define VRC_SIM_SYSTEMC_SC_BOARD_IMPL_H_

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "sim/systemc/direct_signal.h"
#include "sim/systemc/sc_board.h"

namespace vrc::sim {

template <class Model, class Root, void (*Eval)(Root*)>
class ScBoardImpl final : public ScBoard {
 public:
  // A local-bus word not ready after this many clocks hangs the board.
  static constexpr uint64_t kTimeoutCycles = 1u << 20;

  // `idle_slack`: clocks the RTL may show idle SRAM pins while it still has
  // work (the improved board's FIFO-to-sequencer hand-over takes two).
  ScBoardImpl(const sc_core::sc_module_name& name, BoardOrg org, int bits,
              double clock_hz, int idle_slack)
      : ScBoard(name, clock_hz),
        org_(org),
        bits_(bits),
        idle_slack_(idle_slack),
        top_("rtl") {
    top_.clk_i(clk_);
    top_.rst_ni(rst_n_);
    top_.bus_addr_i(bus_addr_);
    top_.bus_wdata_i(bus_wdata_);
    top_.bus_we_i(bus_we_);
    top_.bus_re_i(bus_re_);
    top_.bus_rdata_o(bus_rdata_);
    top_.bus_ready_o(bus_ready_);
    top_.sram_a_addr_o(a_.addr);
    top_.sram_a_ce_no(a_.ce_n);
    top_.sram_a_oe_no(a_.oe_n);
    top_.sram_a_we_no(a_.we_n);
    top_.sram_a_dq_o(a_.dq_o);
    top_.sram_a_dq_oe_o(a_.dq_oe);
    top_.sram_a_dq_i(a_.dq_i);
    top_.sram_b_addr_o(b_.addr);
    top_.sram_b_ce_no(b_.ce_n);
    top_.sram_b_oe_no(b_.oe_n);
    top_.sram_b_we_no(b_.we_n);
    top_.sram_b_dq_o(b_.dq_o);
    top_.sram_b_dq_oe_o(b_.dq_oe);
    top_.sram_b_dq_i(b_.dq_i);
  }

  BoardOrg org() const override { return org_; }
  int bits() const override { return bits_; }
  uint64_t cycles() const override { return cycles_; }
  SramBank& bank_a() override { return a_.bank; }
  SramBank& bank_b() override { return b_.bank; }

  void Reset() override {
    rst_n_.set(false);
    Cycle();
    Cycle();
    rst_n_.set(true);
    Cycle();
    reset_done_ = true;
  }

 protected:
  void Transport(tlm::tlm_generic_payload& t, sc_core::sc_time& delay) override {
    const uint64_t period_ticks = period().value();
    const unsigned len = t.get_data_length();
    if (t.get_byte_enable_ptr() != nullptr ||
        t.get_streaming_width() < len) {
      t.set_response_status(tlm::TLM_BYTE_ENABLE_ERROR_RESPONSE);
      return;
    }
    if (len == 0 || len % 4 != 0 || t.get_address() % 4 != 0 ||
        t.get_address() + len > (uint64_t{1} << 20)) {
      t.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
      return;
    }
    if (!reset_done_) Reset();
    const uint64_t start = (sc_core::sc_time_stamp() + delay).value();
    CatchUp(start, period_ticks);
    if (board_ticks_ < start) board_ticks_ = start;
    const uint64_t begin_cycles = cycles_;
    const uint32_t addr = static_cast<uint32_t>(t.get_address());
    unsigned char* data = t.get_data_ptr();
    const unsigned words = len / 4;
    if (t.is_write()) {
      for (unsigned i = 0; i < words; ++i) {
        uint32_t w;
        std::memcpy(&w, data + 4 * i, 4);
        WriteWord(addr + 4 * i, w);
      }
    } else if (t.is_read()) {
      for (unsigned i = 0; i < words; ++i) {
        const uint32_t w = ReadWord(addr + 4 * i);
        std::memcpy(data + 4 * i, &w, 4);
      }
    } else {
      t.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
      return;
    }
    board_ticks_ += (cycles_ - begin_cycles) * period_ticks;
    delay += sc_core::sc_time::from_value(board_ticks_ - start);
    t.set_response_status(tlm::TLM_OK_RESPONSE);
  }

 private:
  struct BankPins {
    DirectSignal<uint32_t> addr, dq_o, dq_i;
    DirectSignal<bool> ce_n, oe_n, we_n, dq_oe;
    SramBank bank;
    // The SRAM answers the pins the last rising edge left: a write when CE_n
    // and WE_n are low, else the addressed word on the data pins when OE_n
    // is low. The pins come from registers only, so this holds for the
    // whole clock.
    void Service() {
      if (ce_n.value()) return;
      if (!we_n.value()) {
        if (dq_oe.value()) {
          bank.Write(addr.value(), static_cast<uint16_t>(dq_o.value()));
        }
      } else if (!oe_n.value()) {
        dq_i.set(bank.Read(addr.value()));
      }
    }
  };

  bool Idle() const { return a_.ce_n.value() && b_.ce_n.value(); }

  // One clock: falling edge (inputs settle; ready and read data sampled),
  // rising edge, SRAM. Returns ready as it was before the edge.
  bool Cycle(uint32_t* rdata = nullptr) {
    clk_.set(false);
    Eval(top_.rootp);
    const bool ready = bus_ready_.value();
    if (rdata) *rdata = bus_rdata_.value();
    clk_.set(true);
    Eval(top_.rootp);
    ++cycles_;
    a_.Service();
    b_.Service();
    return ready;
  }

  // Clocks the RTL forward to board time `until` while it has work.
  void CatchUp(uint64_t until, uint64_t period_ticks) {
    int quiet = 0;
    while (board_ticks_ + period_ticks <= until) {
      if (Idle()) {
        if (++quiet > idle_slack_) break;
      } else {
        quiet = 0;
      }
      Cycle();
      board_ticks_ += period_ticks;
    }
  }

  void WriteWord(uint32_t addr, uint32_t data) {
    bus_addr_.set(addr);
    bus_wdata_.set(data);
    bus_we_.set(true);
    for (uint64_t n = 0; !Cycle(); ++n) {
      if (n > kTimeoutCycles) Hang("write", addr);
    }
    bus_we_.set(false);
  }

  uint32_t ReadWord(uint32_t addr) {
    bus_addr_.set(addr);
    bus_re_.set(true);
    uint32_t data = 0;
    for (uint64_t n = 0; !Cycle(&data); ++n) {
      if (n > kTimeoutCycles) Hang("read", addr);
    }
    bus_re_.set(false);
    return data;
  }

  [[noreturn]] void Hang(const char* what, uint32_t addr) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%05x", static_cast<unsigned>(addr));
    throw std::runtime_error(std::string(name()) + ": " + what + " at " + hex +
                             " never became ready");
  }

  const BoardOrg org_;
  const int bits_;
  const int idle_slack_;
  DirectSignal<bool> clk_, rst_n_, bus_we_, bus_re_, bus_ready_;
  DirectSignal<uint32_t> bus_addr_, bus_wdata_, bus_rdata_;
  BankPins a_, b_;
  Model top_;
  uint64_t cycles_ = 0;
  uint64_t board_ticks_ = 0;  // board time, in SystemC resolution ticks
  bool reset_done_ = false;
};

}  // namespace vrc::sim

#endif  // VRC_SIM_SYSTEMC_SC_BOARD_IMPL_H_
