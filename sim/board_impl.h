// The per-width implementation of Board: the Verilated model type is a
// template parameter, so the clock loop is inlined against its pins.
// Included only by the generated board_bN.cc files.
#ifndef VRC_SIM_BOARD_IMPL_H_
#define VRC_SIM_BOARD_IMPL_H_

#include <climits>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sim/board.h"
#include "verilated.h"
#include "verilated_fst_c.h"

namespace vrc::sim {

// Whether a Verilated root keeps the clock's previous value where its edge
// detection looks (Verilator 5: __Vtrigrprev__TOP__clk_i). With it a clock
// can be a rising edge alone: one eval instead of two. Without it (another
// Verilator), the board falls back to two evals a clock.
template <class Root, class = void>
struct HasClockPrev : std::false_type {};
template <class Root>
struct HasClockPrev<Root, std::void_t<decltype(std::declval<Root&>().__Vtrigrprev__TOP__clk_i)>>
    : std::true_type {};

// Whether Access has Eval(model) (the model's root evaluation, called
// directly) and Settle(model) (recompute its combinational logic).
template <class Access, class Model, class = void>
struct HasEval : std::false_type {};
template <class Access, class Model>
struct HasEval<Access, Model, std::void_t<decltype(Access::Eval(std::declval<Model&>()))>>
    : std::true_type {};
template <class Access, class Model, class = void>
struct HasSettle : std::false_type {};
template <class Access, class Model>
struct HasSettle<Access, Model,
                 std::void_t<decltype(Access::Settle(std::declval<Model&>()))>>
    : std::true_type {};

template <class Access, class Model, class = void>
struct HasRisingEdge : std::false_type {};
template <class Access, class Model>
struct HasRisingEdge<Access, Model,
                     std::void_t<decltype(Access::RisingEdge(std::declval<Model&>()))>>
    : std::true_type {};

// Access::Reg(model, reg) is the accumulator register `reg` of the model.
// Access::Eval(model), if there is one, evaluates it without eval_step()'s
// bookkeeping; Access::Settle(model), if there is one, recomputes its
// combinational logic after a fault wrote a register; Access::RisingEdge
// (model), if there is one, raises the clock and carries out the edge
// without eval()'s scheduling loops.
template <class Model, class Access>
class BoardImpl final : public Board {
 public:
  // A bus access that is not ready after this many clocks hangs the board.
  static constexpr int kTimeoutCycles = 1000;

  explicit BoardImpl(int bits)
      : bits_(bits), ctx_(std::make_unique<VerilatedContext>()) {
    // Before the model exists, so that a trace can be opened at any time.
    ctx_->traceEverOn(true);
    top_ = std::make_unique<Model>(ctx_.get(), "vrc");
    top_->bus_we_i = 0;
    top_->bus_re_i = 0;
    top_->bus_addr_i = 0;
    top_->bus_wdata_i = 0;
    top_->sram_a_dq_i = 0;
    top_->sram_b_dq_i = 0;
    top_->clk_i = 0;
    top_->rst_ni = 1;
    top_->eval();  // the model's initialisation: always through eval()
    Reset();
  }

  ~BoardImpl() override {
    CloseTrace();
    top_->final();
    // Verilator unregisters the model's scopes from the calling thread's
    // context, which is whichever context was made or attached last: with
    // several boards alive that may be one already gone. Attach ours for
    // the teardown, then leave the thread on the default context rather
    // than on one about to be freed.
    Verilated::threadContextp(ctx_.get());
    top_.reset();
    Verilated::threadContextp(Verilated::defaultContextp());
  }

  int bits() const override { return bits_; }

  void Reset() override {
    Attach();
    top_->rst_ni = 0;
    Tick();
    Tick();
    top_->rst_ni = 1;
    Tick();
  }

  void Write(uint32_t addr, uint32_t data) override {
    Attach();
    top_->bus_addr_i = addr;
    top_->bus_wdata_i = data;
    top_->bus_we_i = 1;
    for (int n = 0;; ++n) {
      const bool ready = BusClock(n == 0);
      if (ready) break;
      if (n > kTimeoutCycles) Hang("write", addr);
    }
    top_->bus_we_i = 0;
    if ((addr & 0xffffcu) == kVoxelAddr) Accepted();
  }

  uint32_t Read(uint32_t addr) override {
    Attach();
    top_->bus_addr_i = addr;
    top_->bus_re_i = 1;
    uint32_t data = 0;
    for (int n = 0;; ++n) {
      const bool ready = BusClock(n == 0, &data);
      if (ready) break;
      if (n > kTimeoutCycles) Hang("read", addr);
    }
    top_->bus_re_i = 0;
    return data;
  }

  void WriteVoxels(uint32_t addr, const uint16_t* voxels, size_t n,
                   ptrdiff_t stride) override {
    Attach();
    if (tfp_) {
      WriteVoxelsLoop<true>(addr, voxels, n, stride);
    } else {
      WriteVoxelsLoop<false>(addr, voxels, n, stride);
    }
  }

  // Inside the SRAM window the bus interface's combinational logic, ready
  // among it, depends on the address only through its window bit (the rest
  // goes into the window's address register: docs/REGISTERS.md), so after
  // the first clock each clock of a burst is a rising edge alone, ready as
  // the last edge left it, as in the voxel loop.
  void WriteBlock(uint32_t addr, const uint32_t* words, size_t n) override {
    const uint64_t end = uint64_t{addr} + 4 * uint64_t{n};
    const bool window = (addr & kWindowBit) != 0 && end <= kWindowEnd;
    if (!HasRisingEdge<Access, Model>::value || !window || tfp_ || !one_eval_) {
      Board::WriteBlock(addr, words, n);
      return;
    }
    Attach();
    top_->bus_we_i = 1;
    for (size_t i = 0; i < n; ++i) {
      top_->bus_addr_i = addr + 4 * static_cast<uint32_t>(i);
      top_->bus_wdata_i = words[i];
      for (int c = 0;; ++c) {
        bool ready;
        if (i == 0 && c == 0) {
          ready = Cycle();
        } else {
          ready = top_->bus_ready_o;
          RisingEdgeAlone();
        }
        if (ready) break;
        if (c > kTimeoutCycles) Hang("window write", top_->bus_addr_i);
      }
    }
    top_->bus_we_i = 0;
  }

  void SetOneEvalPerClock(bool on) override { one_eval_ = on; }

  uint64_t cycles() const override { return cycles_; }

  void OpenTrace(const std::string& path) override {
    const std::string ext = ".fst";
    if (path.size() < ext.size() ||
        path.compare(path.size() - ext.size(), ext.size(), ext) != 0) {
      throw std::invalid_argument(
          "trace " + path + ": only FST tracing is compiled in (use .fst)");
    }
    CloseTrace();
    auto tfp = std::make_unique<VerilatedFstC>();
    top_->trace(tfp.get(), 99);
    tfp->open(path.c_str());
    if (!tfp->isOpen()) {
      throw std::runtime_error("trace " + path + ": cannot open");
    }
    tfp_ = std::move(tfp);
    tfp_->dump(Time(0));
  }

  void CloseTrace() override {
    if (tfp_) {
      tfp_->close();
      tfp_.reset();
    }
  }

  bool tracing() const override { return tfp_ != nullptr; }

  void SetTraceGate(bool on) override { gate_ = on; }

  uint64_t samples() const override { return samples_; }

  void InjectFault(const Fault& f) override {
    if (f.bit < 0 || f.bit >= bits_) {
      throw std::invalid_argument("fault bit " + std::to_string(f.bit) +
                                  " outside 0.." + std::to_string(bits_ - 1));
    }
    fault_ = f;
    armed_ = true;
    fired_ = false;
    countdown_ = 0;
    fault_cycle_ = 0;
    // A fault may break the RTL's own assertions (A > ONE): report them
    // and go on, so that the checker outside sees the wrong values.
    ctx_->errorLimit(INT_MAX);
  }
  bool fault_fired() const override { return fired_; }
  uint64_t fault_cycle() const override { return fault_cycle_; }

  SramChip& chip(Chip c) override {
    switch (c) {
      case kChipA: return bank_a_.high;
      case kChipR: return bank_a_.low;
      case kChipG: return bank_b_.high;
      default: return bank_b_.low;
    }
  }

 private:
  static constexpr uint32_t kVoxelAddr = 0x10;  // docs/REGISTERS.md VOXEL
  static constexpr uint32_t kWindowBit = 0x80000;  // the SRAM window's half
  static constexpr uint64_t kWindowEnd = 0x100000;
  // A voxel write is composited at the second rising edge after the one
  // that accepted it.
  static constexpr int kCompositeDelay = 2;

  // Verilator's $stop (a failed assertion) counts against, and its scopes
  // live in, the calling thread's context, not the model's own: make ours
  // the thread's before stepping the model, so that a fault's error limit
  // and the scopes are this board's whatever other boards the thread holds.
  void Attach() { Verilated::threadContextp(ctx_.get()); }

  // A voxel write was accepted at the rising edge just done.
  void Accepted() {
    if (armed_ && !fired_ && countdown_ == 0 && samples_ == fault_.sample) {
      countdown_ = kCompositeDelay;
    }
    ++samples_;
  }

  // After each rising edge while a fault is armed.
  void FaultTick() {
    if (!fired_) {
      if (countdown_ == 0 || --countdown_ != 0) return;
      fired_ = true;
      fault_cycle_ = cycles_;
    }
    Strike();
    // The register was written behind the model's back: what reads it
    // combinationally must see the new value before the next edge.
    if constexpr (HasSettle<Access, Model>::value) Access::Settle(*top_);
  }

  void Strike() {
    auto& reg = Access::Reg(*top_, fault_.reg);
    using T = std::remove_reference_t<decltype(reg)>;
    const T mask = static_cast<T>(T{1} << fault_.bit);
    switch (fault_.kind) {
      case Fault::kFlip:
        reg = static_cast<T>(reg ^ mask);
        armed_ = false;  // once
        break;
      case Fault::kStuck0:
        reg = static_cast<T>(reg & ~mask);
        break;
      case Fault::kStuck1:
        reg = static_cast<T>(reg | mask);
        break;
    }
  }

  // One evaluation of the model. Without a trace it skips eval_step()'s
  // bookkeeping (trace activity, the multithreaded message queue) when the
  // width's Access gives the root evaluation.
  template <bool kTrace>
  void Eval() {
    if constexpr (!kTrace && HasEval<Access, Model>::value) {
      Access::Eval(*top_);
    } else {
      top_->eval();
    }
  }

  // Cycle c: its falling edge at 2c + 1, its rising edge at 2c + 2.
  uint64_t Time(int phase) const { return 2 * cycles_ + phase; }

  // The SRAM answers the pins the last rising edge left: a write when CE_n
  // and WE_n are low, else the addressed word on the data-in pins when OE_n
  // is low. The pins come from registers only, so this stands for the whole
  // clock.
  void ServiceSram() {
    if (!top_->sram_a_ce_no) {
      const uint32_t addr = top_->sram_a_addr_o;
      if (!top_->sram_a_we_no) {
        if (top_->sram_a_dq_oe_o) bank_a_.Write(addr, top_->sram_a_dq_o);
      } else if (!top_->sram_a_oe_no) {
        top_->sram_a_dq_i = bank_a_.Read(addr);
      }
    }
    if (!top_->sram_b_ce_no) {
      const uint32_t addr = top_->sram_b_addr_o;
      if (!top_->sram_b_we_no) {
        if (top_->sram_b_dq_oe_o) bank_b_.Write(addr, top_->sram_b_dq_o);
      } else if (!top_->sram_b_oe_no) {
        top_->sram_b_dq_i = bank_b_.Read(addr);
      }
    }
  }

  // One clock: falling edge (the bus inputs settle, ready and read data are
  // sampled), rising edge, SRAM. Returns ready as seen before the edge.
  template <bool kTrace = false>
  bool CycleT(uint32_t* rdata) {
    if constexpr (!kTrace && HasRisingEdge<Access, Model>::value) {
      if (one_eval_) {
        Access::FallingEdge(*top_);
        const bool ready = top_->bus_ready_o;
        if (rdata) *rdata = top_->bus_rdata_o;
        Access::RisingEdge(*top_);
        ServiceSram();
        ++cycles_;
        if (armed_) FaultTick();
        return ready;
      }
    }
    top_->clk_i = 0;
    Eval<kTrace>();
    if (kTrace && gate_) tfp_->dump(Time(1));
    const bool ready = top_->bus_ready_o;
    if (rdata) *rdata = top_->bus_rdata_o;
    top_->clk_i = 1;
    Eval<kTrace>();
    ServiceSram();
    ++cycles_;
    if (armed_) FaultTick();
    if (kTrace && gate_) tfp_->dump(Time(0));
    return ready;
  }

  // A clock of a bus access: its first clock whole; a further clock of the
  // same access (inputs unchanged since the last edge but for the SRAM's
  // data pins, which only registers read) a rising edge alone, ready and
  // read data as the last edge left them.
  bool BusClock(bool first, uint32_t* rdata = nullptr) {
    if constexpr (HasRisingEdge<Access, Model>::value) {
      if (!first && !tfp_ && one_eval_) {
        const bool ready = top_->bus_ready_o;
        if (rdata) *rdata = top_->bus_rdata_o;
        RisingEdgeAlone();
        return ready;
      }
    }
    return Cycle(rdata);
  }

  bool Cycle(uint32_t* rdata = nullptr) {
    return tfp_ ? CycleT<true>(rdata) : CycleT<false>(rdata);
  }

  void Tick() { Cycle(); }

  // A rising edge alone, for the voxel loop without a trace, where only the
  // write data changed since the last edge. With the width's Access, the
  // edge without eval()'s loops and without the input-combinational region
  // (nothing combinational reads the write data). Otherwise the model's
  // clock, high, is taken as low since the last eval, so one eval sees
  // 0 -> 1 and first settles the logic on the new inputs, so that the
  // flip-flops take what they would after a falling-edge eval.
  void RisingEdgeAlone() {
    if constexpr (HasRisingEdge<Access, Model>::value) {
      Access::RisingEdgeDataOnly(*top_);
      ServiceSram();
      ++cycles_;
      if (armed_) FaultTick();
    } else if constexpr (HasClockPrev<std::remove_reference_t<decltype(*top_->rootp)>>::value) {
      top_->rootp->__Vtrigrprev__TOP__clk_i = 0;
      top_->clk_i = 1;
      Eval<false>();
      ServiceSram();
      ++cycles_;
      if (armed_) FaultTick();
    } else {
      CycleT<false>(nullptr);
    }
  }

  // The voxels of a ray, one write a clock while ready. The first write
  // takes a whole clock (ready seen before the edge). After an edge the
  // model's ready is settled for the same address and strobes, and the bus
  // interface's ready does not depend on the write data (docs/REGISTERS.md),
  // so while it reads 1 the next write is a rising edge alone; when it reads
  // 0 the write waits out whole clocks as any other.
  template <bool kTrace>
  void WriteVoxelsLoop(uint32_t addr, const uint16_t* voxels, size_t n,
                       ptrdiff_t stride) {
    top_->bus_addr_i = addr;
    top_->bus_we_i = 1;
    bool ready_next = false;
    for (size_t i = 0; i < n; ++i, voxels += stride) {
      top_->bus_wdata_i = *voxels;
      if (!kTrace && one_eval_ && ready_next) {
        RisingEdgeAlone();
      } else {
        int waited = 0;
        while (!CycleT<kTrace>(nullptr)) {
          if (++waited > kTimeoutCycles) Hang("voxel write", addr);
        }
      }
      Accepted();
      ready_next = top_->bus_ready_o;
    }
    top_->bus_we_i = 0;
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
  std::unique_ptr<VerilatedFstC> tfp_;
  SramBank bank_a_, bank_b_;
  uint64_t cycles_ = 0;
  uint64_t samples_ = 0;
  bool gate_ = true;
  bool one_eval_ = true;
  Fault fault_;
  bool armed_ = false, fired_ = false;
  int countdown_ = 0;
  uint64_t fault_cycle_ = 0;
};

}  // namespace vrc::sim

#endif  // VRC_SIM_BOARD_IMPL_H_
