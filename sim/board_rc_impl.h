// SPDX-License-Identifier: MIT
// The board of the ray-casting core (sim/board_rc.h) on a Verilated
// vrc_rc_top of one width: its clock, the bus, the SRAM pins (sim/sram_pins.h)
// and the SDRAM pins (sim/sdram/sdram_pins.h), through Verilator's
// documented API only, with the core's test ports (fault block, probes) and
// FST tracing. Included only by the generated board_rc_bN.cc files.
#ifndef VRC_SIM_BOARD_RC_IMPL_H_
#define VRC_SIM_BOARD_RC_IMPL_H_

#include <climits>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "rtl/vrc_rc_pkg.h"
#include "sim/board.h"
#include "sim/board_impl.h"
#include "sim/board_rc.h"
#include "sim/sdram/sdram.h"
#include "sim/sdram/sdram_pins.h"
#include "sim/sram.h"
#include "sim/sram_pins.h"
#include "verilated.h"

namespace vrc::sim {

// kTick: a one-eval-a-clock top (sim/tick/vrc_rc_top_tick.sv, the render
// flavour, built without the RTL's assertions, its test ports tied off: no
// fault, probe or trace); otherwise vrc_rc_top itself, clocked low and high
// with an eval() each: the checked flavour, or with kCoverage the model
// Verilated with coverage (WriteCoverage writes it).
template <class Model, bool kTick, bool kCoverage = false>
class BoardRc final : public Board, public RcTestPorts {
 public:
  static constexpr bool kTrace = HasFstTrace<Model>::value;
  // The checked model is Verilated with VRC_FAULT (the datapath's masks).
  static constexpr bool kAccFaults = !kCoverage && !kTick;

  explicit BoardRc(int bits) : bits_(bits), ctx_(std::make_unique<VerilatedContext>()) {
    Attach();
    if constexpr (kTrace) ctx_->traceEverOn(true);
    top_ = std::make_unique<Model>(ctx_.get(), "vrc");
    if constexpr (!kTick) Port(false);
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
    CloseTrace();
    top_->final();
    top_.reset();
    Verilated::threadContextp(Verilated::defaultContextp());
  }

  int bits() const override { return bits_; }
  ModelFlavour flavour() const override {
    return kTick ? ModelFlavour::kRender
                 : kCoverage ? ModelFlavour::kCoverage : ModelFlavour::kChecked;
  }

  // Resets the core (the SDRAM chip keeps its contents but, as a real part,
  // must be powered up again: a new chip model) and waits for INIT_DONE.
  void Reset() override {
    Attach();
    sdram_ = std::make_unique<SdramChip>();
    sdram_ready_ = false;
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
    if (addr == rtl::kRcRegStartAddr) {
      new_frame_ = true;
      start_cycle_ = cycles_;
    }
    if (addr == rtl::kRcRegSizeAddr) size_ = data;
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
    const std::string ext = ".fst";
    if (path.size() < ext.size() || path.compare(path.size() - ext.size(), ext.size(), ext)) {
      throw std::invalid_argument("trace " + path + ": only FST tracing is compiled in (use .fst)");
    }
    if constexpr (kTrace) {
      CloseTrace();
      Attach();
      auto tfp = std::make_unique<VerilatedFstC>();
      top_->trace(tfp.get(), 99);
      tfp->open(path.c_str());
      if (!tfp->isOpen()) throw std::runtime_error("trace " + path + ": cannot open");
      tfp_ = std::move(tfp);
      tfp_->dump(ctx_->time());
    } else {
      throw std::invalid_argument("trace " + path + ": the " + FlavourName(flavour()) +
                                  " model has no tracing");
    }
  }
  void CloseTrace() override {
    if (tfp_) {
      tfp_->close();
      tfp_.reset();
    }
  }
  bool tracing() const override { return tfp_ != nullptr; }
  void SetTraceGate(bool on) override { gate_ = on; }
  uint64_t samples() const override { return taken_; }

  // f.sample counts the samples composited from now on.
  void InjectFault(const Fault& f) override {
    if constexpr (kTick) {
      (void)f;
      throw std::invalid_argument("fault: the render model has no fault ports (--checked)");
    } else {
      InjectFaultOnPorts(f);
    }
  }
  bool fault_fired() const override { return fired_; }
  uint64_t fault_cycle() const override { return fault_cycle_; }

  void LogSamples(std::vector<RcSample>* log) override { log_ = log; }
  uint32_t fault_pixel() const override { return fault_pixel_; }
  uint32_t fault_ray_sample() const override { return fault_ray_sample_; }
  uint64_t sdram_ready_cycle() const override { return sdram_ready_cycle_; }
  uint64_t start_cycle() const override { return start_cycle_; }

  void WriteCoverage(const std::string& path) override {
    if constexpr (kCoverage) {
      Attach();
      ctx_->coveragep()->write(path.c_str());
    } else {
      Board::WriteCoverage(path);
    }
  }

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

  // The fault on the core's test ports (the checked and coverage models).
  void InjectFaultOnPorts(const Fault& f) {
    const bool acc = f.reg <= Fault::kB;
    if (!acc && (f.reg < Fault::kStop || f.reg > Fault::kEntry)) {
      throw std::invalid_argument("fault: not a register of the ray-casting core");
    }
    if (acc && !kAccFaults) {
      throw std::invalid_argument("fault: the coverage model has no accumulator fault masks");
    }
    static constexpr int kWidth[6] = {17, 162, 80, 1, 128, 32};
    const int width = acc ? bits_ : kWidth[f.reg - Fault::kStop];
    if (f.bit < 0 || f.bit >= width) {
      throw std::invalid_argument("fault bit " + std::to_string(f.bit) + " outside 0.." +
                                  std::to_string(width - 1));
    }
    fault_ = f;
    target_ = taken_ + f.sample;
    armed_ = true;
    fired_ = false;
    fault_cycle_ = 0;
    Port(false);
    if (f.at_start) {
      // On now, before any sample (a flip of an accumulator: never).
      fired_ = true;
      fault_cycle_ = cycles_;
      if (!(f.reg <= Fault::kB && f.kind == Fault::kFlip)) Port(true);
      top_->eval();
    }
    // A fault may break the RTL's own assertions: report them and go on.
    ctx_->errorLimit(INT_MAX);
  }

  // One clock: low and eval, where the bus samples ready and read data;
  // then the SDRAM's data pins as the chip drives them, the rising edge,
  // and both memories answer the pins the edge left (the SDRAM with the
  // pins from before it, which the chip samples at that edge).
  //
  // The context's time advances by one a half clock (sim/board.h), so that
  // cycle n's rising edge is at 2n in a trace. The probes before the edge
  // say whether it composites a sample; an armed fault strikes there (an
  // accumulator's at that edge, any other register's from after it).
  bool Cycle(uint32_t* rdata = nullptr) {
    if constexpr (kTick) {
      return TickCycle(rdata);
    } else {
      return PortCycle(rdata);
    }
  }
  bool PortCycle(uint32_t* rdata) {
    top_->clk_i = 0;
    ctx_->timeInc(1);
    top_->eval();
    if (tfp_ && gate_) tfp_->dump(ctx_->time());
    const bool ready = top_->bus_ready_o;
    if (rdata) *rdata = top_->bus_rdata_o;
    const bool take = top_->rst_ni && top_->probe_take_o;
    RcSample s;
    if (take) {
      s.pixel = top_->probe_pix_o;  // the ray's number (the rays' order)
      s.entry = top_->probe_entry_o;
    }
    const bool strike = armed_ && !fired_ && take && taken_ == target_;
    const bool acc = fault_.reg <= Fault::kB;
    if (strike && acc) Port(true);
    const SdramPins pins = SdramPinsOf(*top_);
    top_->sdram_dq_i = sdram_->dq_oe() ? sdram_->dq() : kSdramFloatingDq;
    top_->clk_i = 1;
    ctx_->timeInc(1);
    top_->eval();
    sdram_->Clock(pins);
    ServiceSramPins(*top_, bank_a_, bank_b_);
    ++cycles_;
    SdramReady();
    if (take) {
      ray_index_ = !new_frame_ && s.pixel == last_pixel_ ? ray_index_ + 1 : 0;
      last_pixel_ = s.pixel;
      new_frame_ = false;
      if (log_) {
        s.cycle = cycles_;
        s.pixel = RcRayPixel(s.pixel, size_ & 0x7fff, (size_ >> 16) & 0x7fff);
        const uint64_t acc_word = AccWord();
        const uint32_t m = (uint32_t{1} << bits_) - 1;
        s.a = static_cast<uint32_t>(acc_word >> (3 * bits_)) & m;
        s.r = static_cast<uint32_t>(acc_word >> (2 * bits_)) & m;
        s.g = static_cast<uint32_t>(acc_word >> bits_) & m;
        s.b = static_cast<uint32_t>(acc_word) & m;
        log_->push_back(s);
      }
      ++taken_;
    }
    if (strike) {
      fired_ = true;
      fault_cycle_ = cycles_;
      fault_pixel_ = RcRayPixel(s.pixel, size_ & 0x7fff, (size_ >> 16) & 0x7fff);
      fault_ray_sample_ = ray_index_;
      if (acc && fault_.kind == Fault::kFlip) {
        Port(false);  // once: an accumulator is written every edge
      } else if (!acc) {
        Port(true);   // from now on
      }
      top_->eval();  // the ports are combinational: settle them (no edge)
    }
    if (tfp_ && gate_) tfp_->dump(ctx_->time());
    return ready;
  }

  // A tick top takes the clock in one eval(): its SDRAM pins are registers,
  // so before the edge they are what the last evaluation left, and it shows
  // ready and read data as they were just before the edge.
  bool TickCycle(uint32_t* rdata) {
    const SdramPins pins = pins_;
    top_->sdram_dq_i = sdram_->dq_oe() ? sdram_->dq() : kSdramFloatingDq;
    tick_ = !tick_;
    top_->tick_i = tick_;
    top_->eval();
    const bool ready = top_->bus_ready_o;
    if (rdata) *rdata = top_->bus_rdata_o;
    pins_ = SdramPinsOf(*top_);
    sdram_->Clock(pins);
    ServiceSramPins(*top_, bank_a_, bank_b_);
    ++cycles_;
    SdramReady();
    return ready;
  }

  void SdramReady() {
    if (!sdram_ready_ && sdram_->initialised()) {
      sdram_ready_ = true;
      sdram_ready_cycle_ = cycles_;
    }
  }

  // {A, Cr, Cg, Cb}, A on top, from the probe port.
  uint64_t AccWord() const {
    if constexpr (sizeof(top_->probe_acc_o) <= 8) {
      return static_cast<uint64_t>(top_->probe_acc_o);
    } else {
      // Verilator's wide signal: 32-bit words, the lowest first.
      return uint64_t{top_->probe_acc_o[0]} | uint64_t{top_->probe_acc_o[1]} << 32;
    }
  }

  void Port(bool on) {
    int code = 0;
    if (on) {
      code = fault_.reg <= Fault::kB ? 1 + static_cast<int>(fault_.reg)
                                     : kRcFaultRegCode[fault_.reg - Fault::kStop];
    }
    top_->fault_reg_i = static_cast<uint8_t>(code);
    top_->fault_kind_i = static_cast<uint8_t>(fault_.kind == Fault::kFlip     ? 0
                                              : fault_.kind == Fault::kStuck0 ? 1
                                                                              : 2);
    top_->fault_bit_i = static_cast<uint8_t>(fault_.bit);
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
  std::unique_ptr<VerilatedFstC> tfp_;
  bool gate_ = true;
  // The test ports: samples taken, the armed fault, the sample log.
  Fault fault_;
  uint64_t taken_ = 0, target_ = 0, fault_cycle_ = 0;
  bool armed_ = false, fired_ = false, new_frame_ = true;
  uint32_t last_pixel_ = 0, ray_index_ = 0, fault_pixel_ = 0, fault_ray_sample_ = 0;
  std::vector<RcSample>* log_ = nullptr;
  uint32_t size_ = 0;  // the SIZE register as last written: the rays' order
  bool sdram_ready_ = false;
  uint64_t sdram_ready_cycle_ = 0, start_cycle_ = 0;
  bool tick_ = false;
  SdramPins pins_;  // a tick top's SDRAM pins as its last evaluation left them
};

}  // namespace vrc::sim

#endif  // VRC_SIM_BOARD_RC_IMPL_H_
