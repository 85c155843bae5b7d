// The board of the ray-interleaved core: BoardImpl (sim/board_impl.h) on a
// Verilated vrc_top_il, with Board::InjectFault modelled on the core's
// register file instead of vrc_top's four accumulator registers. Included
// only by the generated board_il_bN.cc files.
//
// A fault strikes the slot of voxel write number `sample`: right after the
// rising edge that writes that sample's accumulators back into the register
// file (nine clocks after it entered the datapath), the chosen bit of the
// slot's A, Cr, Cg or Cb is flipped once, or held from then on (after every
// rising edge, so each later write-back of the slot is stuck too; a clear
// marks the slot as reading zero until its next write-back, as the RAM's
// zero flags do, and does not repair it).
#ifndef VRC_SIM_BOARD_IL_IMPL_H_
#define VRC_SIM_BOARD_IL_IMPL_H_

#include <climits>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sim/board.h"
#include "sim/board_il.h"
#include "sim/board_impl.h"
#include "verilated.h"

namespace vrc::sim {

// The Verilated vrc_top_il with a hook after each rising edge: it counts the
// samples that enter the datapath (in the order their voxel writes were
// accepted: the bus interface, voxel register and SRAM keep it) and carries
// out an armed fault. BoardImpl calls eval() on its Model type, so this
// eval(), which hides the base's, runs on every evaluation.
template <class Base>
class IlFaultModel final : public Base {
 public:
  IlFaultModel(VerilatedContext* ctx, const char* name) : Base(ctx, name) {
    LastConstructed() = this;
  }

  // The model the calling thread constructed last: BoardImpl owns it and
  // does not hand it out, so the board takes it from here right after.
  static IlFaultModel*& LastConstructed() {
    thread_local IlFaultModel* last = nullptr;
    return last;
  }

  void eval() {
    auto* root = this->rootp;
    // Verilator 5 keeps the clock's value at the last evaluation here; the
    // board's rising edge alone clears it before raising the clock.
    const bool rising = this->clk_i && !root->__Vtrigrprev__TOP__clk_i;
    // The register values this edge acts on: a write-back of the struck slot.
    const bool write_back =
        rising && slot_ >= 0 && !fired_ &&
        root->vrc_top_il__DOT__u_datapath__DOT__s_valid_q &&
        root->vrc_top_il__DOT__u_datapath__DOT__s_slot_q == slot_;
    Base::eval();
    if (!rising) return;
    ++edges_;
    if (!this->rst_ni) {
      slot_ = -1;  // whatever was in flight is gone
      return;
    }
    if (root->vrc_top_il__DOT__u_datapath__DOT__e_valid_q) {
      if (armed_ && !fired_ && slot_ < 0 && entered_ == fault_.sample) {
        slot_ = root->vrc_top_il__DOT__u_datapath__DOT__e_slot_q;
      }
      ++entered_;
    }
    if (!armed_) return;
    if (write_back) {
      fired_ = true;
      fault_cycle_ = edges_;
      Apply();
      if (fault_.kind == Fault::kFlip) armed_ = false;
    } else if (fired_) {
      Apply();  // stuck
    }
  }

  void Arm(const Fault& f, int bits) {
    fault_ = f;
    bits_ = bits;
    armed_ = true;
    fired_ = false;
    slot_ = -1;
    fault_cycle_ = 0;
  }
  // After a reset, nothing accepted is still on its way to the datapath.
  void Resync(uint64_t accepted) {
    entered_ = accepted;
    slot_ = -1;
  }
  bool fired() const { return fired_; }
  uint64_t fault_cycle() const { return fault_cycle_; }

 private:
  // The register file holds {A, Cr, Cg, Cb} a slot, A in the top B bits.
  void Apply() {
    auto& word = this->rootp->vrc_top_il__DOT__u_datapath__DOT__rf_q[slot_];
    using T = std::remove_reference_t<decltype(word)>;
    const int shift = (3 - static_cast<int>(fault_.reg)) * bits_ + fault_.bit;
    const T mask = static_cast<T>(T{1} << shift);
    switch (fault_.kind) {
      case Fault::kFlip:
        word = static_cast<T>(word ^ mask);
        break;
      case Fault::kStuck0:
        word = static_cast<T>(word & ~mask);
        break;
      case Fault::kStuck1:
        word = static_cast<T>(word | mask);
        break;
    }
  }

  Fault fault_;
  int bits_ = 0;
  bool armed_ = false, fired_ = false;
  int slot_ = -1;  // the struck sample's slot once it has entered
  uint64_t entered_ = 0, edges_ = 0, fault_cycle_ = 0;
};

// BoardImpl's own fault path counts only page-0 VOXEL writes and strikes
// vrc_top's registers; on this board it is never armed.
template <class Model>
struct IlNoRegAccess {
  static uint32_t& Reg(Model& /*m*/, Fault::Reg /*r*/) {
    throw std::logic_error("board: the interleaved board's faults are its own");
  }
};

// The interleaved board: everything but the fault (and the count of voxel
// writes it goes by, which includes the per-slot VOXEL page) is BoardImpl's.
template <class Verilated>
class BoardIl final : public Board {
 public:
  using Model = IlFaultModel<Verilated>;

  explicit BoardIl(int bits)
      : inner_(std::make_unique<BoardImpl<Model, IlNoRegAccess<Model>>>(bits)),
        model_(Model::LastConstructed()) {
    if (!model_) throw std::logic_error("board: interleaved model not found");
  }

  int bits() const override { return inner_->bits(); }
  void Reset() override {
    inner_->Reset();
    model_->Resync(samples_);
  }
  void Write(uint32_t addr, uint32_t data) override {
    inner_->Write(addr, data);
    if (IsVoxel(addr)) ++samples_;
  }
  uint32_t Read(uint32_t addr) override { return inner_->Read(addr); }
  void WriteVoxels(uint32_t addr, const uint16_t* voxels, size_t n,
                   ptrdiff_t stride) override {
    inner_->WriteVoxels(addr, voxels, n, stride);
    if (IsVoxel(addr)) samples_ += n;
  }
  void SetOneEvalPerClock(bool on) override { inner_->SetOneEvalPerClock(on); }
  uint64_t cycles() const override { return inner_->cycles(); }
  void OpenTrace(const std::string& path) override { inner_->OpenTrace(path); }
  void CloseTrace() override { inner_->CloseTrace(); }
  bool tracing() const override { return inner_->tracing(); }
  void SetTraceGate(bool on) override { inner_->SetTraceGate(on); }

  uint64_t samples() const override { return samples_; }
  void InjectFault(const Fault& f) override {
    if (f.bit < 0 || f.bit >= bits()) {
      throw std::invalid_argument("fault bit " + std::to_string(f.bit) +
                                  " outside 0.." + std::to_string(bits() - 1));
    }
    model_->Arm(f, bits());
    // A fault may break the RTL's own assertions (A > ONE): report them
    // and go on, so that the checker outside sees the wrong values.
    model_->contextp()->errorLimit(INT_MAX);
  }
  bool fault_fired() const override { return model_->fired(); }
  uint64_t fault_cycle() const override { return model_->fault_cycle(); }

  SramChip& chip(Chip c) override { return inner_->chip(c); }

 private:
  // Page-0 VOXEL (the SLOT register's slot) and the per-slot VOXEL page.
  static bool IsVoxel(uint32_t addr) {
    return (addr & 0xffffcu) == 0x10u ||
           (addr >= il_regs::VoxelOf(0) && addr < il_regs::VoxelOf(kIlSlots));
  }

  std::unique_ptr<Board> inner_;
  Model* model_;
  uint64_t samples_ = 0;
};

}  // namespace vrc::sim

#endif  // VRC_SIM_BOARD_IL_IMPL_H_
