// SPDX-License-Identifier: MIT
// The one hardware render loop, shared by every core of every hardware
// engine: the rtl engine's single core (rtl_engine.cc) and interleaved one
// (rtl_il_engine.cc), the systemc engine's 1998 board and improved one
// (systemc_engine.cc). The loop does what every core needs: validation, the
// trace and the fault, skipping and the early stop, one board a thread on
// the shared ParallelFor with the rows handed out between them, error
// propagation and the statistics. Every board is driven through the one PCI
// driver (host/driver/pci_driver.h). A core supplies its boards (BoardUnit:
// the PCI device, and what a simulated board offers beyond the bus) and how
// one row of rays goes over the bus (RowSender). Nothing here knows how a
// board is simulated: no header of sim/ is included.
#ifndef VRC_HOST_ENGINES_HARDWARE_RENDER_LOOP_H_
#define VRC_HOST_ENGINES_HARDWARE_RENDER_LOOP_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "host/core/empty_space.h"
#include "host/core/geometry.h"
#include "host/core/gradient_volume.h"
#include "host/core/shade.h"
#include "host/driver/pci_driver.h"
#include "host/engines/engine_options.h"
#include "host/engines/renderer.h"

namespace vrc::host {

// Samples sent between two reads of a ray's A when it may stop early.
constexpr uint32_t kStopCheck = 32;

// What every row of a hardware render shares.
struct RowJob {
  const RayGeometry* g = nullptr;  // the six directions
  // Any view direction instead (g null): each ray's samples, resampled by
  // the host and sent as voxels, step 1.
  const ViewRays* view = nullptr;
  // The rays: pixels u_begin .. u_end - 1 of rows v_begin .. v_end - 1.
  uint32_t u_begin = 0, u_end = 0, v_begin = 0, v_end = 0;
  const uint16_t* vox = nullptr;
  const EmptySpace* empty = nullptr;  // null: brute force
  EarlyStop stop;  // read A at the check points when stop.checks()
  AccumImage* out = nullptr;  // out->bits: the datapath's width B
  TraceWindow window;  // gate the trace to these rays
  // With a fault: its spec, and where its sample went (filled by the core).
  const FaultSpec* fault = nullptr;
  FaultReport* report = nullptr;
  // On a core with the modes (BoardCore::Modes()): what each ray composites,
  // and for MIP / MinIP each ray's m, out->width x out->height, x fastest
  // (0 where no ray went).
  RenderMode mode = RenderMode::kComposite;
  std::vector<uint16_t>* values = nullptr;
  // A shaded render on a core with a shading stage (BoardCore::Shades()):
  // the tables the board holds, the volume's voxel gradients (a sample's
  // direction and magnitude indices are the host's, docs/DATAPATH.md
  // "Shading") and the voxels' width r. Null: unshaded.
  const ShadeTables* shade = nullptr;
  const GradientVolume* grad = nullptr;
  int voxel_bits = 8;
};

// How one core's rays go over the bus: one object a board (a thread).
class RowSender {
 public:
  virtual ~RowSender() = default;
  // Sends the rays of row v and returns the samples sent. Their
  // accumulators go into job.out by the time Finish() has returned (a
  // sender may hold rays back, as the improved board's passes do).
  virtual uint64_t SendRow(uint32_t v) = 0;
  // Sends whatever the sender still holds, after the board's last row.
  virtual void Finish() {}
};

// What a Verilated board (sim/board.h) offers beyond the bus: a waveform,
// a fault in an accumulator register, coverage counts. A core whose boards
// have none refuses those options in BoardCore::Check.
class BoardProbes {
 public:
  virtual ~BoardProbes() = default;
  // An FST waveform from now on (`fst_path` ends in .fst).
  virtual void OpenTrace(const std::string& fst_path) = 0;
  // While off, the waveform records nothing.
  virtual void SetTraceGate(bool on) = 0;
  virtual void CloseTrace() = 0;
  // Arms `f`, its sample counted from the board's next voxel write.
  virtual void InjectFault(const FaultSpec& f) = 0;
  // Voxel writes the board has accepted so far.
  virtual uint64_t samples() const = 0;
  // Whether the armed fault has struck, and the board's cycle it did.
  virtual bool fault_fired() const = 0;
  virtual uint64_t fault_cycle() const = 0;
  // The model's coverage counts, for verilator_coverage.
  virtual void WriteCoverage(const std::string& path) = 0;
};

// One board of a render, driven from one thread.
class BoardUnit {
 public:
  virtual ~BoardUnit() = default;
  // The board as the PCI driver's target.
  virtual PciDevice& device() = 0;
  // Its waveform, fault and coverage; null: it has none.
  virtual BoardProbes* probes() { return nullptr; }
  // Puts the map's table on the board (default: PciDriver::UploadTable; a
  // board that keeps its table between renders may skip it).
  virtual void LoadTable(PciDriver& drv, const MapTable& map) { drv.UploadTable(map); }
  // Puts what the render's stage needs on the board (a core with a shading
  // stage or the modes: the shading tables and its registers for
  // job.shade and job.mode), after LoadTable; default: nothing.
  virtual void LoadStage(PciDriver& /*drv*/, const RowJob& /*job*/) {}
  // Called once the board is set up (ID probed, tables loaded), before the
  // render's first transaction.
  virtual void StartRender() {}
  // Called after the render's last transaction.
  virtual void EndRender() {}
  // Seconds the real board would take for the transactions since
  // StartRender(), when the board models time (the systemc engine's); 0
  // when it does not (the core computes them from the counts).
  virtual double ModeledSeconds() const { return 0; }
};

// What the boards of one render add up to.
struct BoardTotals {
  uint64_t sent = 0, writes = 0, reads = 0, cycles = 0;
  double timed_seconds = 0;  // the boards' own BoardUnit::ModeledSeconds()
};

// A core of a hardware engine: what the loop cannot know.
class BoardCore {
 public:
  virtual ~BoardCore() = default;
  // The engine's name (RenderResult::engine, error messages).
  virtual const char* engine() const { return "rtl"; }
  // Refuses what this core cannot do with `options` at width `bits` (no
  // model built, a trace file it cannot write, ...). Throws Error.
  virtual void Check(const RtlOptions& options, int bits) const = 0;
  // A fresh board for `options` (its model flavour); null when none of
  // that width is built.
  virtual std::unique_ptr<BoardUnit> MakeUnit(int bits,
                                              const RtlOptions& options) const = 0;
  // The model flavour `options` render on (RenderStats::model_flavour).
  virtual std::string Flavour(const RtlOptions& options) const = 0;
  // Checks the board's ID register; throws Error when it is not this core.
  virtual void Probe(PciDriver& drv, int bits) const { drv.Probe(bits); }
  // The sender of one board, driven through `drv`.
  virtual std::unique_ptr<RowSender> MakeSender(const RowJob& job, PciDriver& drv,
                                                BoardUnit& unit) const = 0;
  // Whether the boards shade (--shade, --gradient-opacity): a shading stage
  // (the improved board's). A core without refuses a shaded render, naming
  // the core that has one.
  virtual bool Shades() const { return false; }
  // The core's name in that refusal, and the core that shades.
  virtual std::string CoreName(const RtlOptions& options) const { return options.core; }
  virtual const char* ShadingCore() const { return "--core improved"; }
  // Whether the boards' shading stage registers and m take faults
  // (FaultSpec: fd, fs, ag, rs, m; the improved Verilated board's). A core
  // without refuses such a fault.
  virtual bool FaultsStage() const { return false; }
  // Whether the boards have MIP and MinIP (the improved board's MODE). A
  // core without renders them all the same: the host reduces each ray to
  // its m and the board composites that one sample on a cleared ray.
  virtual bool Modes() const { return false; }
  // Skipping and the early stop (false: every sample of every ray is sent,
  // whatever the parameters ask, as the 1998 driver did).
  virtual bool Skips() const { return true; }
  // At most one board a render (false: one a thread).
  virtual bool OneBoard() const { return false; }
  // Whether the bus statistics count each board's setup (its ID probe and
  // table upload): true for boards made for the render; false for boards
  // that keep their table between renders, whose statistics start at
  // StartRender().
  virtual bool CountsSetup() const { return true; }
  // The render's modeled seconds (RenderStats::modeled_seconds) from its
  // totals and the rays' axis (0: x; 2 for any view direction). Default:
  // the paper board on the paper host for these counts (ModeledSeconds).
  virtual double Modeled(const BoardTotals& t, int axis) const;
};

// Renders on one board a thread of `core` (one board when core.OneBoard()),
// on the calling thread when there is one board.
RenderResult RenderOnBoards(const BoardCore& core, const RtlOptions& options,
                            const Volume& vol, const MapTable& map,
                            const RenderParams& params);

// Throws Error when the fault's bit is outside its register (FaultRegBits)
// at width `bits`; UsageError for a stage register (FaultRegIsStage) unless
// `stage` (a core whose boards have them), or one that is not flipped.
void CheckFaultBit(const FaultSpec& f, int bits, bool stage = false);
// Throws Error unless `trace` is a .fst (or, when `vcd`, a .vcd) file.
void CheckTracePath(const std::string& trace, bool vcd);
// A .vcd trace is recorded as FST next to it and converted at the end.
std::string FstPathFor(const std::string& trace);
void FinishTrace(const std::string& trace);
// The modeled time of the paper board on the paper host (host/driver/bus_timing.h)
// for these transfers, cycles, and samples sent along `axis` (0: x).
double ModeledSeconds(uint64_t writes, uint64_t reads, uint64_t cycles,
                      uint64_t samples, int axis);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_HARDWARE_RENDER_LOOP_H_
