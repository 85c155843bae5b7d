// SPDX-License-Identifier: MIT
#include "host/engines/hardware/render_loop.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "host/core/error.h"
#include "host/core/subprocess.h"
#include "host/core/thread_pool.h"
#include "host/driver/bus_timing.h"
#include "host/engines/renderer.h"

namespace vrc::host {

namespace {

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() &&
         s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// Everything one render's boards share.
struct Shared {
  const BoardCore* core = nullptr;
  const RtlOptions* options = nullptr;
  const MapTable* map = nullptr;
  const RenderParams* p = nullptr;
  RowJob job;
  std::atomic<uint32_t> next{0};  // the next row to take
  std::atomic<uint32_t> done{0};  // rows finished
  std::thread::id caller;         // reports progress
  std::mutex mu;                  // guards totals
  BoardTotals totals;
};

// The board's probes, which `what` needs; throws Error when it has none.
BoardProbes& ProbesFor(BoardUnit& unit, const BoardCore& core, const char* what) {
  BoardProbes* probes = unit.probes();
  if (!probes) throw Error(std::string(core.engine()) + ": this board has no " + what);
  return *probes;
}

// One board on this thread: set up, then rows until none is left.
void RunBoard(Shared& s) {
  const int bits = s.p->datapath.bits;
  const std::string& trace = s.options->trace_path;
  const std::string& coverage = s.options->coverage_path;
  const std::unique_ptr<BoardUnit> unit = s.core->MakeUnit(bits, *s.options);
  if (!unit) {
    throw Error(std::string(s.core->engine()) + ": no model of width " + std::to_string(bits));
  }
  if (!trace.empty()) {
    BoardProbes& probes = ProbesFor(*unit, *s.core, "waveform");
    probes.OpenTrace(FstPathFor(trace));
    if (s.job.window.on) probes.SetTraceGate(false);
  }
  PciDevice& dev = unit->device();
  const uint64_t cycles0 = dev.cycles();  // the reset's
  PciDriver drv(dev);
  s.core->Probe(drv, bits);
  unit->LoadTable(drv, *s.map);
  unit->LoadStage(drv, s.job);
  unit->StartRender();
  const bool setup = s.core->CountsSetup();
  const uint64_t writes0 = setup ? 0 : drv.bus_writes();
  const uint64_t reads0 = setup ? 0 : drv.bus_reads();
  drv.SetRounding(s.p->datapath.rounding);
  // Counted from the first voxel of the first ray (the fault's sample).
  if (s.options->inject) ProbesFor(*unit, *s.core, "fault port").InjectFault(s.options->fault);
  const std::unique_ptr<RowSender> sender = s.core->MakeSender(s.job, drv, *unit);
  const bool report = std::this_thread::get_id() == s.caller && s.p->progress;
  const uint32_t rows = s.job.v_end - s.job.v_begin;
  uint64_t sent = 0;
  for (;;) {
    const uint32_t v = s.next.fetch_add(1);
    if (v >= s.job.v_end) break;
    sent += sender->SendRow(v);
    const uint32_t d = s.done.fetch_add(1) + 1;
    if (report && (d % 16 == 0 || d == rows))
      s.p->progress(static_cast<double>(d) / rows);
  }
  sender->Finish();
  unit->EndRender();
  if (BoardProbes* probes = unit->probes()) {
    if (s.job.report && probes->fault_fired()) s.job.report->cycle = probes->fault_cycle();
    probes->CloseTrace();
    if (!coverage.empty()) probes->WriteCoverage(coverage);
  }
  std::lock_guard<std::mutex> lock(s.mu);
  s.totals.sent += sent;
  s.totals.writes += drv.bus_writes() - writes0;
  s.totals.reads += drv.bus_reads() - reads0;
  s.totals.cycles += dev.cycles() - cycles0;
  s.totals.timed_seconds += unit->ModeledSeconds();
}

// The rows on `threads` boards; the first failure stops every board and is
// rethrown as an Error.
void RunBoards(Shared& s, int threads) {
  const uint32_t end = s.job.v_end;
  s.caller = std::this_thread::get_id();
  try {
    // Every board is set up (its table uploaded, counted in the bus
    // statistics) even when the others have taken every row by then.
    ParallelFor(static_cast<uint32_t>(threads), threads, [&s, end](uint32_t) {
      try {
        RunBoard(s);
      } catch (...) {
        s.next = end;  // the others stop too
        throw;
      }
    });
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string(s.core->engine()) + ": " + e.what());
  }
}

// The rays of a render: the six directions' (RayGeometry and its skipping)
// or any view's (ViewSetup, its own skipping).
struct Rays {
  std::unique_ptr<RayGeometry> g;
  Skipping skipping;
  ViewSetup view;
  bool AllEmpty() const { return skipping.AllEmpty() || view.AllEmpty(); }
};

// Sets up `rays` for params and points the row job and the image at them.
void SetUpRays(const Volume& vol, const MapTable& map, const RenderParams& p, Rays* rays,
               RowJob* job, AccumImage* accum) {
  const int bits = p.datapath.bits;
  if (p.view) {
    rays->view = MakeViewSetup(vol, map, p);
    job->view = rays->view.rays.get();
    job->u_end = rays->view.geo->width();
    job->v_end = rays->view.geo->height();
    *accum = AccumImage(rays->view.geo->width(), rays->view.geo->height(), bits);
    return;
  }
  rays->g = std::make_unique<RayGeometry>(vol, p.dir, p.bbox);
  rays->skipping = MakeSkipping(vol, map, p);
  const RayGeometry& g = *rays->g;
  job->g = &g;
  job->empty = rays->skipping.empty.get();
  job->u_begin = g.u0;
  job->u_end = g.u1;
  job->v_begin = g.v0;
  job->v_end = g.v1;
  *accum = AccumImage(g.width, g.height, bits);
}

// MIP / MinIP on a core without the mode (docs/DATAPATH.md "MIP and MinIP"):
// the host reduces each ray to its m (the software engine's reduction), and
// the board composites that one value on a cleared ray, the one sample the
// contract's accumulators are. The values go as a W x H x 1 volume along +z,
// pixel (u, v) its voxel (u, v, 0); an axis render sends only the box's
// footprint. A view's ray with no inside sample keeps cleared accumulators
// (the host clears it; its value 0 was sent all the same).
RenderResult RenderMipOnBoards(const BoardCore& core, const RtlOptions& options,
                               const Volume& vol, const MapTable& map,
                               const RenderParams& p) {
  RenderParams sp = p;
  sp.progress = nullptr;
  const RenderResult m = MakeSoftwareRenderer()->Render(vol, map, sp);
  const uint32_t w = m.accum.width, h = m.accum.height;
  Volume values(w, h, 1, vol.bits(), "mip values");
  std::copy(m.values.begin(), m.values.end(), values.data());
  RenderParams q = p;
  q.mode = RenderMode::kComposite;
  q.view.reset();
  q.dir = Direction{2, false};
  q.blocks = nullptr;
  q.bbox = BBox::Whole(values);
  if (!p.view) {
    const RayGeometry g(vol, p.dir, p.bbox);
    q.bbox = BBox{{g.u0, g.v0, 0}, {g.u1, g.v1, 1}};
  }
  RenderResult r = RenderOnBoards(core, options, values, map, q);
  if (p.view) {
    const ViewGeometry geo(vol, *p.view, p.bbox);
    int64_t k0 = 0, k1 = 0;
    for (uint32_t j = 0; j < h; ++j) {
      for (uint32_t i = 0; i < w; ++i) {
        if (!geo.RayRange(i, j, &k0, &k1)) r.accum.set(i, j, Accum{});
      }
    }
  }
  const RenderStats board = r.stats;
  r.stats = m.stats;  // the rays' geometry and samples (view, u_lo, samples_total)
  r.stats.samples_visited = board.samples_visited;  // the values sent
  r.stats.bus_writes = board.bus_writes;
  r.stats.bus_reads = board.bus_reads;
  r.stats.cycles = board.cycles;
  r.stats.modeled_seconds = board.modeled_seconds;
  r.stats.model_flavour = board.model_flavour;
  r.stats.seconds = board.seconds + m.stats.seconds;
  r.values = m.values;
  return r;
}

}  // namespace

double BoardCore::Modeled(const BoardTotals& t, int axis) const {
  return ModeledSeconds(t.writes, t.reads, t.cycles, t.sent, axis);
}

RenderResult RenderOnBoards(const BoardCore& core, const RtlOptions& options,
                            const Volume& vol, const MapTable& map,
                            const RenderParams& params) {
  RenderParams p = Validate(vol, map, params);
  if (p.shaded() && !core.Shades()) {
    throw UsageError(std::string(p.shade->shade ? "--shade" : "--gradient-opacity") + ": the " +
                     core.engine() + " core '" + core.CoreName(options) +
                     "' has no shading stage (" + core.ShadingCore() + " has)");
  }
  if (p.mode != RenderMode::kComposite && !core.Modes()) {
    return RenderMipOnBoards(core, options, vol, map, p);
  }
  if (!core.Skips()) {
    // Every sample of every ray goes over the bus.
    p.skip = false;
    p.ert_threshold = 0;
  }
  const int bits = p.datapath.bits;
  core.Check(options, bits);
  if (options.inject) CheckFaultBit(options.fault, bits, core.FaultsStage());
  const bool coverage = !options.coverage_path.empty();
  if (coverage && UsesCheckedModel(options)) {
    throw Error("coverage " + options.coverage_path +
                ": not with a trace or a fault (the checked model has them, the coverage "
                "model neither)");
  }
  map.Check("map");

  const auto start = std::chrono::steady_clock::now();
  RenderResult res;
  res.engine = core.engine();
  Shared s;
  Rays rays;
  SetUpRays(vol, map, p, &rays, &s.job, &res.accum);
  s.core = &core;
  s.options = &options;
  s.map = &map;
  s.p = &p;
  s.job.vox = vol.data();
  s.job.out = &res.accum;
  s.job.window = options.trace_window;
  if (options.trace_path.empty()) s.job.window.on = false;
  FaultReport report_local;
  if (options.inject) {
    s.job.fault = &options.fault;
    s.job.report = options.fault_report ? options.fault_report : &report_local;
    *s.job.report = FaultReport{};
  }
  s.job.stop = StopRule(p);
  res.stats.lossy = s.job.stop.lossy;
  s.job.mode = p.mode;
  if (p.mode != RenderMode::kComposite) {
    res.values.assign(uint64_t{res.accum.width} * res.accum.height, 0);
    s.job.values = &res.values;
  }
  ShadeTables tables;
  std::shared_ptr<const GradientVolume> grad;
  if (p.shaded()) {
    tables = MakeShadeTables(*p.shade, ViewerDirection(p));
    grad = p.gradients && p.gradients->Fits(vol) ? p.gradients
                                                 : std::make_shared<GradientVolume>(vol, p.threads);
    s.job.shade = &tables;
    s.job.grad = grad.get();
  }
  s.job.voxel_bits = vol.bits();
  s.next = s.job.v_begin;

  const uint32_t rows = s.job.v_end - s.job.v_begin;
  int threads = std::max(
      1, std::min<int>(ResolveThreads(p.threads), static_cast<int>(rows)));
  // One waveform; a reproducible fault counter; one coverage file.
  if (!options.trace_path.empty() || options.inject || coverage || core.OneBoard()) {
    threads = 1;
  }
  if (!rays.AllEmpty()) {
    RunBoards(s, threads);
  } else if (coverage) {
    // Nothing to send; a board set up all the same, for its counts.
    s.next = s.job.v_end;
    RunBoards(s, 1);
  }
  if (!options.trace_path.empty()) FinishTrace(options.trace_path);
  if (p.progress) p.progress(1.0);

  res.stats.model_flavour = core.Flavour(options);
  if (p.view) {
    rays.view.FillStats(&res.stats);
  } else {
    res.stats.samples_total = rays.g->samples_total();
  }
  res.stats.samples_visited = s.totals.sent;
  res.stats.bus_writes = s.totals.writes;
  res.stats.bus_reads = s.totals.reads;
  res.stats.cycles = s.totals.cycles;
  res.stats.modeled_seconds = core.Modeled(s.totals, rays.g ? rays.g->dir.axis : 2);
  res.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return res;
}

void CheckFaultBit(const FaultSpec& f, int bits, bool stage) {
  if (FaultRegIsRaycast(f.reg)) {
    throw UsageError("--inject-fault " + FaultSpecString(f) + ": register " +
                     FaultRegName(f.reg) +
                     " is the ray-casting core's (--engine rtl --core raycast)");
  }
  if (FaultRegIsStage(f.reg)) {
    if (!stage) {
      throw UsageError("--inject-fault " + FaultSpecString(f) + ": register " +
                       FaultRegName(f.reg) +
                       " is the improved core's (--engine rtl --core improved)");
    }
    if (f.kind != FaultSpec::Kind::kFlip) {
      throw UsageError("--inject-fault " + FaultSpecString(f) + ": register " +
                       FaultRegName(f.reg) + " takes flips only (its fault port is an XOR)");
    }
  }
  const int width = FaultRegBits(f.reg, bits);
  if (f.bit < 0 || f.bit >= width) {
    throw Error("--inject-fault " + FaultSpecString(f) + ": bit " +
                std::to_string(f.bit) + " outside the " + std::to_string(width) +
                "-bit register (0.." + std::to_string(width - 1) + ")");
  }
}

void CheckTracePath(const std::string& trace, bool vcd) {
  if (trace.empty() || EndsWith(trace, ".fst") ||
      (vcd && EndsWith(trace, ".vcd")))
    return;
  throw Error("--trace " + trace +
              (vcd ? ": expected a .fst or .vcd file"
                   : ": the interleaved core traces to .fst only"));
}

std::string FstPathFor(const std::string& trace) {
  return EndsWith(trace, ".vcd") ? trace + ".tmp.fst" : trace;
}

void FinishTrace(const std::string& trace) {
  if (!EndsWith(trace, ".vcd")) return;
  const std::string fst = FstPathFor(trace), tmp = trace + ".tmp";
  const int rc = RunQuietly({"fst2vcd", "-f", fst, "-o", tmp});
  std::error_code ec;
  std::filesystem::remove(fst, ec);
  if (rc != 0) {
    std::filesystem::remove(tmp, ec);
    throw Error(
        "--trace " + trace +
        ": fst2vcd (GTKWave) failed or is not installed; use a .fst file");
  }
  std::filesystem::rename(tmp, trace, ec);
  if (ec) throw Error("--trace " + trace + ": cannot write: " + ec.message());
}

double ModeledSeconds(uint64_t writes, uint64_t reads, uint64_t cycles,
                      uint64_t samples, int axis) {
  // Each single write and read with its PCI phases and host overhead, each
  // strided voxel with its cache misses, and the board's own wait states
  // (the clocks beyond one a transaction) at the board clock.
  const BusTiming t = BusTiming::Paper1998();
  const uint64_t transfers = writes + reads;
  const uint64_t waits = cycles > transfers ? cycles - transfers : 0;
  return writes * (t.pci.SingleWriteSeconds() + t.host.write_overhead_s) +
         reads * (t.pci.SingleReadSeconds() + t.host.read_overhead_s) +
         (axis != 0 ? samples * t.host.strided_voxel_s : 0.0) +
         waits / t.board_clock_hz;
}

}  // namespace vrc::host
