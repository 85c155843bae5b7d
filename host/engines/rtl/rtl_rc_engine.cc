// SPDX-License-Identifier: MIT
// The hardware engine on the ray-casting core: one Verilated board, kept
// while the renderer lives and the volume stays the same, so that a second
// frame of the same volume uploads nothing but what changed. A render with
// a fault, a trace or coverage, and a probed ray, run on a fresh board.
#include "host/engines/rtl/rtl_rc_engine.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/driver/pci_driver.h"
#include "host/core/volume_layout.h"
#include "host/driver/rc_driver.h"
#include "host/engines/hardware/rc_render.h"
#include "host/engines/hardware/render_loop.h"
#include "host/engines/rtl/board_device.h"
#include "host/engines/rtl/rtl_engine.h"
#include "sim/board_rc.h"

namespace vrc::host {

namespace {

void CheckWidth(int bits) {
  if (!RtlRaycastWidthAvailable(bits)) {
    throw Error("--bits " + std::to_string(bits) +
                ": no ray-casting RTL model of that width in this build (available: " +
                WidthList(RtlRaycastWidths()) + ")");
  }
}

// A fault this core can take: an accumulator or one of its registers
// (FaultSpec), occ, line and entry stuck only; its bit inside the register.
void CheckRcFault(const FaultSpec& f, int bits) {
  const std::string spec = "--inject-fault " + FaultSpecString(f);
  if (FaultRegIsStage(f.reg)) {
    throw UsageError(spec + ": register " + FaultRegName(f.reg) +
                     " is the improved core's (--core improved)");
  }
  if ((f.reg == 'O' || f.reg == 'L' || f.reg == 'E') && f.kind == FaultSpec::Kind::kFlip) {
    throw UsageError(spec + ": register " + FaultRegName(f.reg) +
                     " changes every clock: stuck0 or stuck1 only");
  }
  const int width = FaultRegBits(f.reg, bits);
  if (f.bit < 0 || f.bit >= width) {
    throw Error(spec + ": bit " + std::to_string(f.bit) + " outside the " +
                std::to_string(width) + "-bit register (0.." + std::to_string(width - 1) + ")");
  }
}

// What the options ask of the core, checked before a board exists.
void CheckOptions(const RtlOptions& o, int bits) {
  CheckTracePath(o.trace_path, true);
  if (o.trace_window.on) {
    throw UsageError("--trace-window: the single core's only (--core raycast traces the frame)");
  }
  if (o.inject) CheckRcFault(o.fault, bits);
  if (!o.coverage_path.empty()) {
    const std::vector<int> cov = RtlRaycastCoverageWidths();
    if (std::find(cov.begin(), cov.end(), bits) == cov.end()) {
      throw Error("--bits " + std::to_string(bits) +
                  ": no ray-casting coverage model of that width in this build (built: " +
                  (cov.empty() ? std::string("none: VRC_REGRESS_COVERAGE, VRC_COVERAGE_WIDTHS")
                               : WidthList(cov)) +
                  ")");
    }
    if (o.inject || !o.trace_path.empty()) {
      throw UsageError("coverage: not with a fault or a trace (the coverage model has neither)");
    }
  }
}

// A board of the coverage model, or of `flavour`.
std::unique_ptr<BoardDevice> FreshBoard(int bits, bool coverage,
                                        sim::ModelFlavour flavour = sim::ModelFlavour::kChecked) {
  std::unique_ptr<sim::Board> board = coverage ? sim::MakeBoardRcCoverage(bits)
                                               : sim::MakeBoardRc(bits, flavour);
  if (!board) throw Error("rtl: no ray-casting model of width " + std::to_string(bits));
  return std::make_unique<BoardDevice>(std::move(board));
}

class RtlRcRenderer final : public Renderer {
 public:
  explicit RtlRcRenderer(const RtlOptions& o) : options_(o) {}
  std::string name() const override { return "rtl"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    CheckRcRender(vol, p);
    const int bits = p.datapath.bits;
    CheckWidth(bits);
    CheckOptions(options_, bits);
    map.Check("map");
    const RcPlan plan = PlanRcFrame(vol, map, p);
    // A fault, a trace or coverage: a board of its own.
    const std::string& trace = options_.trace_path;
    const bool coverage = !options_.coverage_path.empty();
    const bool fresh = options_.inject || !trace.empty() || coverage;

    RenderResult res;
    res.engine = "rtl";
    try {
      if (fresh) Drop();
      Prepare(bits, coverage);
      sim::Board& board = dev_->board();
      std::chrono::steady_clock::time_point t0;
      RenderRcOnBoard(*driver_, vol, map, plan, bits, &fingerprint_, &res, [&] {
        if (!trace.empty()) board.OpenTrace(FstPathFor(trace));
        if (options_.inject) board.InjectFault(ToSimFault(options_.fault));
        t0 = std::chrono::steady_clock::now();
      });
      res.stats.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      board.CloseTrace();
      if (options_.inject && options_.fault_report) {
        FaultReport& r = *options_.fault_report;
        const sim::RcTestPorts* ports = sim::RcPorts(board);
        r = FaultReport{};
        r.fired = board.fault_fired();
        if (r.fired && ports) {
          r.u = ports->fault_pixel() % plan.frame.width;
          r.v = ports->fault_pixel() / plan.frame.width;
          RcImagePixel(plan, &r.u, &r.v);
          r.ray_sample = ports->fault_ray_sample();
          r.cycle = board.fault_cycle();
        }
      }
      if (coverage) board.WriteCoverage(options_.coverage_path);
    } catch (const Error&) {
      Drop();
      throw;
    } catch (const std::exception& e) {
      Drop();
      throw Error(std::string("rtl: ") + e.what());
    }
    if (fresh) Drop();
    if (!trace.empty()) FinishTrace(trace);
    FinishRcRender(plan, &res);
    res.stats.model_flavour =
        sim::FlavourName(coverage ? sim::ModelFlavour::kCoverage : Flavour());
    return res;
  }

 private:
  // The checked model (its assertions, two evaluations a clock) with
  // --checked, else the render model (sim/board_rc.h).
  sim::ModelFlavour Flavour() const {
    return UsesCheckedModel(options_) ? sim::ModelFlavour::kChecked : sim::ModelFlavour::kRender;
  }

  // A board of `bits` that holds, as far as the driver knows, what it was
  // last given (a new one after a failed render).
  void Prepare(int bits, bool coverage) {
    if (dev_ && dev_->board().bits() == bits) return;
    Drop();
    dev_ = FreshBoard(bits, coverage, Flavour());
    pci_ = std::make_unique<PciDriver>(*dev_);
    driver_ = std::make_unique<RcDriver>(*pci_);
    driver_->Probe(bits);
  }
  void Drop() {
    driver_.reset();
    pci_.reset();
    dev_.reset();
    fingerprint_ = 0;
  }

  RtlOptions options_;
  std::unique_ptr<BoardDevice> dev_;
  std::unique_ptr<PciDriver> pci_;
  std::unique_ptr<RcDriver> driver_;
  uint64_t fingerprint_ = 0;
};

}  // namespace

std::unique_ptr<Renderer> MakeRtlRaycastRenderer(const RtlOptions& options) {
  return std::make_unique<RtlRcRenderer>(options);
}

std::vector<int> RtlRaycastWidths() {
  std::vector<int> out;
  for (int b : sim::BuiltRcWidths()) {
    if (RtlWidthAvailable(b)) out.push_back(b);
  }
  return out;
}

bool RtlRaycastWidthAvailable(int bits) {
  const std::vector<int> w = RtlRaycastWidths();
  return std::find(w.begin(), w.end(), bits) != w.end();
}

std::vector<int> RtlRaycastCoverageWidths() {
  std::vector<int> out;
  for (int b : sim::BuiltRcCoverageWidths()) {
    if (RtlWidthAvailable(b)) out.push_back(b);
  }
  return out;
}

size_t RaycastContractSamples(const Volume& vol, const MapTable& map,
                              const RenderParams& params, uint32_t u, uint32_t v) {
  const RenderParams asked = Validate(vol, map, params);
  // A --dir pixel outside the box: a ray without a sample.
  if (!RcViewPixel(vol, asked, &u, &v)) return 0;
  const RenderParams p = RcParams(asked);
  const ViewSetup view = MakeViewSetup(vol, map, p);
  std::vector<uint16_t> samples;
  view.rays->Samples(u, v, &samples);
  const uint32_t stop = StopRule(p).at;
  Accum a;
  size_t n = 0;
  for (const uint16_t s : samples) {
    if (a.a >= stop) break;
    p.datapath.Sample(a, map.entry(s));
    ++n;
  }
  return n;
}

std::vector<RaySample> ProbeRaycastRay(const Volume& vol, const MapTable& map,
                                       const RenderParams& params, uint32_t u, uint32_t v,
                                       const RtlOptions& options) {
  const RenderParams p = Validate(vol, map, params);
  CheckRcRender(vol, p);
  const int bits = p.datapath.bits;
  CheckWidth(bits);
  RtlOptions o = options;
  o.coverage_path.clear();
  CheckOptions(o, bits);
  map.Check("map");
  // The frame as a render plans it (shading, the modes, their tables and
  // skipping map), cut to the one pixel.
  const RcPlan plan = PlanRcFrame(vol, map, p);
  const ViewSetup& view = plan.view;
  // A --dir pixel outside the box has no ray on the board (the single core's
  // probe refuses it alike).
  const uint32_t u_asked = u, v_asked = v;
  if (!RcViewPixel(vol, p, &u, &v) || u >= view.geo->width() || v >= view.geo->height()) {
    throw Error("pixel (" + std::to_string(u_asked) + ", " + std::to_string(v_asked) +
                "): outside the render");
  }
  RcFrame frame = plan.frame;
  frame.u_lo += static_cast<int32_t>(u);
  frame.v_lo += static_cast<int32_t>(v);
  frame.width = frame.height = 1;
  // The contract's samples of the ray, each with its step k (every one:
  // the board stops the ray itself).
  std::vector<std::pair<int64_t, uint16_t>> sw;
  int64_t k0 = 0, k1 = -1;
  if (view.geo->RayRange(u, v, &k0, &k1)) {
    const Q16Point p0 = view.geo->Point(u, v, k0);
    const Q16Vec& d = view.geo->basis().d;
    int axis = 0;
    for (int a = 1; a < 3; ++a) {
      if (std::abs(d[a]) > std::abs(d[axis])) axis = a;
    }
    view.rays->WalkPoints(u, v, [&](uint16_t s, const Q16Point& q) {
      sw.emplace_back(k0 + (q[axis] - p0[axis]) / d[axis], s);
      return true;
    });
  }
  const std::string& trace = o.trace_path;
  std::vector<RaySample> out;
  try {
    std::unique_ptr<BoardDevice> dev = FreshBoard(bits, false);
    PciDriver pci(*dev);
    RcDriver drv(pci);
    drv.Probe(bits);
    drv.UploadVolume(vol);
    drv.UploadTable(map);
    drv.UploadOccupancy(plan.occ);
    if (plan.modes.reflect) drv.UploadReflectance(plan.tables.reflect);
    if (plan.modes.gradient_opacity) drv.UploadGradientOpacity(plan.tables.fg);
    sim::Board& board = dev->board();
    sim::RcTestPorts* ports = sim::RcPorts(board);
    if (!ports) throw Error("rtl: the ray-casting board has no test ports");
    std::vector<sim::RcSample> log;
    ports->LogSamples(&log);
    if (!trace.empty()) board.OpenTrace(FstPathFor(trace));
    if (o.inject) board.InjectFault(ToSimFault(o.fault));
    drv.WriteFrame(frame);
    drv.Run();
    drv.ReadImage(frame, bits);
    board.CloseTrace();
    ports->LogSamples(nullptr);
    for (size_t i = 0; i < log.size(); ++i) {
      RaySample r;
      r.index = static_cast<uint32_t>(i);
      r.cycle = log[i].cycle;
      r.accum.a = log[i].a;
      r.accum.r = log[i].r;
      r.accum.g = log[i].g;
      r.accum.b = log[i].b;
      r.has_entry = true;
      r.entry = log[i].entry;
      r.k = i < sw.size() ? sw[i].first : -1;
      r.voxel = i < sw.size() ? sw[i].second : 0;
      out.push_back(r);
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string("rtl: ") + e.what());
  }
  if (!trace.empty()) FinishTrace(trace);
  return out;
}

}  // namespace vrc::host
