// SPDX-License-Identifier: MIT
// The board of the improved core: BoardImpl (sim/board_impl.h) on a
// Verilated vrc_imp_top, its clock, bus and SRAM pins the same as
// vrc_top's, with Board::samples and Board::InjectFault from the RTL's
// simulation-only ports (rtl/improved/vrc_imp_stream.sv under VRC_FAULT).
// Included only by the generated board_imp_bN.cc files.
#ifndef VRC_SIM_BOARD_IMP_IMPL_H_
#define VRC_SIM_BOARD_IMP_IMPL_H_

#include <climits>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sim/board.h"
#include "sim/board_imp.h"
#include "sim/board_impl.h"
#include "verilated.h"

namespace vrc::sim {

// The Verilated vrc_imp_top with a hook around each rising edge: it counts
// the sequencer's strobes as the edge comes (they show what the edge does:
// fault_hi_o, the stage's registers take a sample's HI; fault_take_o, a
// sample is taken) and drives the fault ports for an armed fault at the
// edge that strikes. BoardImpl calls eval() on its Model type, so this
// eval(), which hides the base's, runs on every evaluation.
template <class Base>
class ImpFaultModel final : public Base {
 public:
  ImpFaultModel(VerilatedContext* ctx, const char* name) : Base(ctx, name) {
    Port(false);
    this->fault_shade_xor_i = 0;
    this->fault_m_xor_i = 0;
  }

  void eval() {
    const bool rising = this->clk_i && !last_clk_;
    last_clk_ = this->clk_i;
    bool strike = false;
    const bool counting = rising && this->rst_ni;
    const bool hi = counting && this->fault_hi_o, take = counting && this->fault_take_o;
    if (armed_ && !fired_) {
      strike = Shade() ? hi && hi_ == target_ : take && taken_ == target_;
      if (strike) Port(true);
    }
    Base::eval();
    if (!rising) return;
    ++edges_;
    if (hi) ++hi_;
    if (take) ++taken_;
    if (strike) {
      fired_ = true;
      fault_cycle_ = edges_;
      if (fault_.kind == Fault::kFlip) {
        armed_ = false;
        Port(false);  // once; a stuck bit stays
        Base::eval();  // the port's XOR is combinational: settle it off
      }
    }
  }

  // `f` strikes sample f.sample of the taken count.
  void Arm(const Fault& f, int bits) {
    fault_ = f;
    // A sample's HI comes before it is taken: the same sample in the HI count.
    target_ = Shade() ? f.sample - taken_ + hi_ : f.sample;
    // fault_shade_xor_i is {a', R', Fd, Fs}, a byte each.
    const int shade_at = f.reg == Fault::kAlphaShaded ? 24
                         : f.reg == Fault::kRedShaded ? 16
                         : f.reg == Fault::kFd        ? 8
                                                      : 0;
    mask_ = f.reg <= Fault::kB   ? FaultMask(f, bits)
            : f.reg == Fault::kM ? uint64_t{1} << f.bit
                                 : uint64_t{1} << (f.bit + shade_at);
    armed_ = true;
    fired_ = false;
    fault_cycle_ = 0;
    Port(false);
  }
  uint64_t taken() const { return taken_; }
  bool fired() const { return fired_; }
  uint64_t fault_cycle() const { return fault_cycle_; }

 private:
  // Fd, Fs, a', R': the stage's registers, struck at a HI.
  bool Shade() const { return fault_.reg >= Fault::kFd && fault_.reg <= Fault::kRedShaded; }

  void Port(bool on) {
    using T = std::remove_reference_t<decltype(this->fault_xor_i)>;
    const bool acc = on && fault_.reg <= Fault::kB;
    const T m = static_cast<T>(mask_);
    this->fault_xor_i = acc && fault_.kind == Fault::kFlip ? m : T{0};
    this->fault_set_i = acc && fault_.kind == Fault::kStuck1 ? m : T{0};
    this->fault_clr_i = acc && fault_.kind == Fault::kStuck0 ? m : T{0};
    this->fault_shade_xor_i = on && Shade() ? static_cast<uint32_t>(mask_) : 0u;
    this->fault_m_xor_i = on && fault_.reg == Fault::kM ? static_cast<uint16_t>(mask_) : 0;
  }

  Fault fault_;
  uint64_t mask_ = 0, target_ = 0;
  bool last_clk_ = false;
  bool armed_ = false, fired_ = false;
  uint64_t hi_ = 0, taken_ = 0, edges_ = 0, fault_cycle_ = 0;
};

// The improved board: everything but the samples and the fault is
// BoardImpl's.
template <class Verilated>
class BoardImp final : public Board {
 public:
  using Model = ImpFaultModel<Verilated>;
  using Inner = BoardImpl<Model, false>;

  explicit BoardImp(int bits) : inner_(std::make_unique<Inner>(bits, ModelFlavour::kChecked)) {}

  int bits() const override { return inner_->bits(); }
  ModelFlavour flavour() const override { return inner_->flavour(); }
  void Reset() override { inner_->Reset(); }
  void Write(uint32_t addr, uint32_t data) override { inner_->Write(addr, data); }
  uint32_t Read(uint32_t addr) override { return inner_->Read(addr); }
  void WriteVoxels(uint32_t addr, const uint16_t* voxels, size_t n,
                   ptrdiff_t stride) override {
    inner_->WriteVoxels(addr, voxels, n, stride);
  }
  void WriteBlock(uint32_t addr, const uint32_t* words, size_t n) override {
    inner_->WriteBlock(addr, words, n);
  }
  uint64_t cycles() const override { return inner_->cycles(); }
  void OpenTrace(const std::string& path) override { inner_->OpenTrace(path); }
  void CloseTrace() override { inner_->CloseTrace(); }
  bool tracing() const override { return inner_->tracing(); }
  void SetTraceGate(bool on) override { inner_->SetTraceGate(on); }

  uint64_t samples() const override { return inner_->model().taken(); }
  void InjectFault(const Fault& f) override {
    const int width = ImpFaultRegBits(f.reg, bits());
    if (f.bit < 0 || f.bit >= width) {
      throw std::invalid_argument("fault bit " + std::to_string(f.bit) + " outside 0.." +
                                  std::to_string(width - 1));
    }
    if (f.reg > Fault::kB && f.kind != Fault::kFlip) {
      throw std::invalid_argument(
          "fault: the shading stage's registers and m take flips only (the RTL's port is an XOR)");
    }
    inner_->model().Arm(f, bits());
    // A fault may break the RTL's own assertions: report them and go on,
    // so that the checker outside sees the wrong values.
    inner_->context().errorLimit(INT_MAX);
  }
  bool fault_fired() const override { return inner_->model().fired(); }
  uint64_t fault_cycle() const override { return inner_->model().fault_cycle(); }

  SramChip& chip(Chip c) override { return inner_->chip(c); }

 private:
  std::unique_ptr<Inner> inner_;
};

}  // namespace vrc::sim

#endif  // VRC_SIM_BOARD_IMP_IMPL_H_
