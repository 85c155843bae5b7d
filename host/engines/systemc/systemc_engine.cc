// SPDX-License-Identifier: MIT
// The SystemC engine. One process-wide SystemC hierarchy (a kernel
// elaborates once per process): a host module with one TLM initiator socket
// per board, a board of each organisation and built width behind them. A
// render runs as a job on the host module's thread: Render() hands it over,
// sc_start() runs the kernel, the thread calls sc_pause() when done.
//
// The render itself is the one hardware render loop's
// (host/engines/hardware/render_loop.h), as the rtl engine's: one board
// (the kernel is one a process), driven through the one PCI driver over a
// TLM device (tlm_device.h), which charges every transaction with the bus
// timing model; the 1998 board's rays go as the rtl engine's single core
// sends them (SingleSender), the improved board's in passes of DMA bursts
// (ImprovedSender). modeled_seconds is the span of the render's
// transactions, after the table upload. The improved board shades
// (--shade, --gradient-opacity: its shading stage, the tables it keeps
// between renders like the colour table) and has MIP / MinIP (its MODE);
// the 1998 board refuses to shade and composites each ray's m the host
// found (the render loop's MIP).
#include "host/engines/systemc/systemc_engine.h"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "host/core/error.h"
#include "host/driver/pci_driver.h"
#include "host/engines/hardware/improved_sender.h"
#include "host/engines/hardware/render_loop.h"
#include "host/engines/hardware/single_sender.h"
#include "host/engines/systemc/raycast_timing.h"
#include "host/engines/systemc/sc_session.h"
#include "host/engines/systemc/tlm_device.h"
#include "sim/systemc/sc_board.h"
#include "sim/systemc/sc_board_rc.h"

namespace vrc::host {

namespace {

using sc_core::sc_time;
using sc_core::SC_SEC;

double g_last_upload_seconds = 0;

class Session : public sc_core::sc_module {
 public:
  using Socket = tlm_utils::simple_initiator_socket<Session>;
  struct Slot {
    BoardKind kind = BoardKind::kPaper;  // (the ray-casting slots: unused)
    int bits;
    std::unique_ptr<sim::ScBoard> board;
    std::unique_ptr<Socket> socket;
    std::vector<uint32_t> table;  // what the board's SRAM holds
    ImpHeld held;                 // the improved board's shading tables, SHADE, MODE
    bool dirty = false;           // a render failed half-way: reset first
  };

  SC_HAS_PROCESS(Session);
  explicit Session(const sc_core::sc_module_name& name) : sc_module(name) {
    for (int w : sim::ScBuiltWidths()) {
      for (BoardKind k : {BoardKind::kPaper, BoardKind::kImproved}) {
        Slot s;
        s.kind = k;
        s.bits = w;
        const std::string tag = std::string(BoardName(k)) + "_b" + std::to_string(w);
        s.board = sim::MakeScBoard(k == BoardKind::kPaper ? sim::BoardOrg::kPaper
                                                          : sim::BoardOrg::kImproved,
                                   w, "board_" + tag, 100e6 / 3);
        s.socket = std::make_unique<Socket>(("pci_" + tag).c_str());
        s.socket->bind(s.board->pci);
        slots_.push_back(std::move(s));
      }
    }
    // The ray-casting boards (issue 29), at the clock of ScRaycastClock.
    for (int w : sim::ScBuiltRcWidths()) {
      Slot s;
      s.bits = w;
      const std::string tag = "raycast_b" + std::to_string(w);
      s.board = sim::MakeScBoardRc(w, "board_" + tag, RaycastFpgaClock().hz);
      s.socket = std::make_unique<Socket>(("pci_" + tag).c_str());
      s.socket->bind(s.board->pci);
      rc_slots_.push_back(std::move(s));
    }
    SC_THREAD(Run);
  }

  static Session& Get() {
    static Session* session = [] {
      // SystemC prints a banner on stdout unless told not to; --json owns it.
      setenv("SC_COPYRIGHT_MESSAGE", "DISABLE", 1);
      tlm_utils::tlm_quantumkeeper::set_global_quantum(sc_time(1, sc_core::SC_MS));
      return new Session("vrc_host");
    }();
    return *session;
  }

  Slot* Find(BoardKind k, int bits) {
    for (Slot& s : slots_) {
      if (s.kind == k && s.bits == bits) return &s;
    }
    return nullptr;
  }
  Slot* FindRaycast(int bits) {
    for (Slot& s : rc_slots_) {
      if (s.bits == bits) return &s;
    }
    return nullptr;
  }

  // Runs `job` on the host thread, inside the simulation.
  void Execute(std::function<void()> job) {
    if (!started_) {
      // Initialisation: the host thread reaches its wait, the models settle.
      sc_core::sc_start(sc_core::SC_ZERO_TIME);
      started_ = true;
    }
    job_ = std::move(job);
    error_ = nullptr;
    ran_ = false;
    go_.notify(sc_core::SC_ZERO_TIME);
    sc_core::sc_start();
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
    if (!ran_) throw std::runtime_error("systemc engine: the kernel did not run the render");
  }

 private:
  void Run() {
    for (;;) {
      wait(go_);
      ran_ = true;
      try {
        job_();
      } catch (...) {
        error_ = std::current_exception();
      }
      sc_core::sc_pause();
    }
  }

  std::vector<Slot> slots_, rc_slots_;
  std::function<void()> job_;
  std::exception_ptr error_;
  sc_core::sc_event go_;
  bool started_ = false, ran_ = false;
};

// A board of the session as a board of the render loop: its TLM device,
// the table it keeps between renders, the span of the render's
// transactions.
class ScBoardUnit final : public BoardUnit {
 public:
  ScBoardUnit(Session::Slot& slot, const BusTiming& timing)
      : slot_(slot), dev_(*slot.socket, timing, *slot.board, slot.kind == BoardKind::kImproved) {}

  PciDevice& device() override { return dev_; }
  TlmDevice& tlm() { return dev_; }
  ImpHeld& held() { return slot_.held; }

  void LoadTable(PciDriver& drv, const MapTable& map) override {
    g_last_upload_seconds = 0;
    if (slot_.table == map.entries()) return;
    slot_.table.clear();
    const sc_time t0 = dev_.Now();
    // The 1998 board: one programmed write an entry, across both banks; the
    // improved one: DMA bursts into bank A (TlmDevice).
    drv.UploadTable(map);
    slot_.table = map.entries();
    g_last_upload_seconds = (dev_.Now() - t0).to_seconds();
  }
  // The improved board's shading tables and registers, each when it
  // differs from what the board holds: set up as the colour table is,
  // before the render's span (LastUploadModeledSeconds has their time).
  void LoadStage(PciDriver& drv, const RowJob& job) override {
    if (slot_.kind != BoardKind::kImproved) return;
    const sc_time t0 = dev_.Now();
    LoadImpStage(drv, job, &slot_.held);
    g_last_upload_seconds += (dev_.Now() - t0).to_seconds();
  }
  void StartRender() override { t0_ = dev_.Now(); }
  // The next render starts where this one ended: without it, the kernel's
  // time would lag the board's by the unsynced part of a quantum, and the
  // next render's first transaction would wait that long for the board.
  void EndRender() override { dev_.Sync(); }
  double ModeledSeconds() const override { return (dev_.Now() - t0_).to_seconds(); }

 private:
  Session::Slot& slot_;
  TlmDevice dev_;
  sc_time t0_;
};

// The improved board's host beside the DMA (host/driver/bus_timing.h),
// on the TLM device's time: before each burst the host gathers the samples
// it carries (strided_voxel_s each for rays along y or z and for resampled
// view rays, nothing along x, where the DMA reads them in place: a shaded
// sample's indices, like the voxel, are taken to lie in memory, computed
// once a volume as GradientVolume does) and sets the burst up
// (burst_overhead_s); a burst starts when its data is ready and the bus is
// free. Along an axis the host fills the next buffer while the DMA sends
// the last, and gathers an odd last sample with the last burst; a view's
// host waits for each burst to end before it fills the next.
class ImpTlmTime final : public ImpHostTime {
 public:
  ImpTlmTime(TlmDevice& dev, const RowJob& job)
      : dev_(dev),
        axis_(job.view == nullptr),
        gather_(axis_ && job.g->dir.axis == 0 ? 0.0 : dev.timing().host.strided_voxel_s, SC_SEC),
        burst_host_(dev.timing().host.burst_overhead_s, SC_SEC),
        write_host_(dev.timing().host.write_overhead_s, SC_SEC) {}
  void PassStarted() override {
    host_ = dev_.Now();
    last_burst_ = host_;
  }
  void BeforeBurst(uint32_t gathered) override {
    const sc_time free = axis_ ? last_burst_ : dev_.Now();
    host_ = std::max(host_, free) + gather_ * static_cast<double>(gathered) + burst_host_;
    last_burst_ = std::max(dev_.Now(), host_);
    dev_.StartNextAt(host_);
  }
  void BeforeTail() override { dev_.StartNextAt(std::max(dev_.Now(), host_) + write_host_); }

 private:
  TlmDevice& dev_;
  const bool axis_;
  const sc_time gather_, burst_host_, write_host_;
  // The host's time: its data ready for the last burst, that burst's start.
  sc_time host_, last_burst_;
};

// The improved board's sender with its host's time.
class TimedImprovedSender final : public RowSender {
 public:
  TimedImprovedSender(const RowJob& job, PciDriver& drv, TlmDevice& dev, ImpHeld* held)
      : time_(dev, job),
        sender_(job, drv, held, static_cast<uint32_t>(dev.timing().pci.max_burst_words), &time_) {}
  uint64_t SendRow(uint32_t v) override { return sender_.SendRow(v); }
  void Finish() override { sender_.Finish(); }

 private:
  ImpTlmTime time_;
  ImprovedSender sender_;
};

// The two boards of the systemc engine as cores of the render loop.
class ScCore final : public BoardCore {
 public:
  ScCore(Session& session, const SystemcOptions& o) : session_(session), o_(o) {}

  const char* engine() const override { return "systemc"; }
  void Check(const RtlOptions& options, int bits) const override {
    if (!session_.Find(o_.board, bits)) {
      std::string built;
      for (int w : SystemcWidths()) built += (built.empty() ? "" : ", ") + std::to_string(w);
      throw Error("--engine systemc: no SystemC board is built for --bits " +
                  std::to_string(bits) + " (built: " + built + ")");
    }
    if (!options.trace_path.empty() || options.inject || !options.coverage_path.empty()) {
      throw Error("--engine systemc: its boards have no waveform, fault port or coverage "
                  "(the rtl engine's have)");
    }
  }
  std::unique_ptr<BoardUnit> MakeUnit(int bits, const RtlOptions&) const override {
    Session::Slot* slot = session_.Find(o_.board, bits);
    if (!slot) return nullptr;
    if (slot->dirty) {
      slot->board->Reset();
      slot->held = ImpHeld{};  // the registers reset (REFL_ZERO with them)
    }
    slot->dirty = true;  // until the render has finished
    slot->board->set_clock_hz(o_.timing.board_clock_hz);
    return std::make_unique<ScBoardUnit>(*slot, o_.timing);
  }
  std::string Flavour(const RtlOptions&) const override { return ""; }
  // The session built its boards itself (tests/systemc/board_tlm_test.cc
  // reads their ID registers); no ID read is charged to a render.
  void Probe(PciDriver&, int) const override {}
  std::unique_ptr<RowSender> MakeSender(const RowJob& job, PciDriver& drv,
                                        BoardUnit& unit) const override {
    // The loop's units are this core's own (MakeUnit).
    ScBoardUnit& sc = static_cast<ScBoardUnit&>(unit);
    TlmDevice& dev = sc.tlm();
    if (o_.board == BoardKind::kImproved) {
      return std::make_unique<TimedImprovedSender>(job, drv, dev, &sc.held());
    }
    // The host gathers a ray along y or z, or resamples one at an angle,
    // voxel by voxel before it writes each.
    const bool strided = job.view || job.g->dir.axis != 0;
    dev.set_voxel_host(sc_time(strided ? o_.timing.host.strided_voxel_s : 0.0, SC_SEC));
    return std::make_unique<SingleSender>(job, drv, nullptr,
                                          SingleSender::Readback::kPackedAt8Bits);
  }
  // The 1998 driver sent every voxel of every ray (Table 1 is brute force),
  // and the improved board streams whole rays.
  bool Skips() const override { return false; }
  // The improved board's shading stage and MODE (docs/REGISTERS.md
  // "Shading"); the 1998 board composites each ray's m the host found.
  bool Shades() const override { return o_.board == BoardKind::kImproved; }
  bool Modes() const override { return o_.board == BoardKind::kImproved; }
  std::string CoreName(const RtlOptions&) const override {
    return o_.board == BoardKind::kImproved ? "improved" : "single";
  }
  const char* ShadingCore() const override { return "--core improved"; }
  bool OneBoard() const override { return true; }
  bool CountsSetup() const override { return false; }
  double Modeled(const BoardTotals& t, int) const override { return t.timed_seconds; }

 private:
  Session& session_;
  const SystemcOptions& o_;
};

class SystemcRenderer : public Renderer {
 public:
  explicit SystemcRenderer(const SystemcOptions& o) : o_(o) {}
  std::string name() const override { return "systemc"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    // One SystemC kernel a process: its renders take turns (the viewer's
    // jobs, vrc regress's threads).
    std::lock_guard<std::mutex> lock(SystemcKernelMutex());
    Session& session = Session::Get();
    const ScCore core(session, o_);
    RenderResult res;
    session.Execute([&] {
      res = RenderOnBoards(core, RtlOptions{}, vol, map, params);
      // The board finished what it was given: no reset before the next.
      if (Session::Slot* slot = session.Find(o_.board, params.datapath.bits)) slot->dirty = false;
    });
    return res;
  }

 private:
  SystemcOptions o_;
};

}  // namespace

BoardKind ParseBoard(const std::string& s, const std::string& option) {
  if (s == "paper") return BoardKind::kPaper;
  if (s == "improved") return BoardKind::kImproved;
  throw Error(option + " '" + s + "': expected paper or improved");
}

const char* BoardName(BoardKind b) {
  return b == BoardKind::kPaper ? "paper" : "improved";
}

std::vector<int> SystemcWidths() { return sim::ScBuiltWidths(); }

bool SystemcWidthAvailable(int bits) {
  const std::vector<int> w = SystemcWidths();
  return std::find(w.begin(), w.end(), bits) != w.end();
}

std::unique_ptr<Renderer> MakeSystemcRenderer(const SystemcOptions& options) {
  return std::make_unique<SystemcRenderer>(options);
}

double LastUploadModeledSeconds() { return g_last_upload_seconds; }

void RunInSystemc(const std::function<void()>& job) { Session::Get().Execute(job); }

std::mutex& SystemcKernelMutex() {
  static std::mutex kernel;
  return kernel;
}

ScRcBoard ScRaycastBoard(int bits) {
  Session::Slot* s = Session::Get().FindRaycast(bits);
  if (!s) return {};
  return {s->board.get(), s->socket.get()};
}

}  // namespace vrc::host
