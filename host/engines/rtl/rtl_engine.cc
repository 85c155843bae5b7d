// SPDX-License-Identifier: MIT
// The hardware engine: every ray becomes bus transactions on the simulated
// board, exactly as the 1998 driver sent them: clear, one write a voxel in
// visiting order, two reads for the accumulators (SingleSender). With
// skipping on, the driver leaves out what docs/DATAPATH.md shows is exact to
// leave out: the samples of blocks the map makes empty
// (host/core/empty_space.h) and whatever follows A = ONE, which it learns by
// reading A every kStopCheck samples. The loop around it (threads,
// skipping, trace, fault, statistics) is host/engines/hardware/render_loop.h's,
// shared with the interleaved core and the systemc engine.
#include "host/engines/rtl/rtl_engine.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/driver/pci_driver.h"
#include "host/engines/hardware/render_loop.h"
#include "host/engines/hardware/single_sender.h"
#include "host/engines/rtl/board_device.h"
#include "host/engines/rtl/rtl_il_engine.h"
#include "host/engines/rtl/rtl_imp_engine.h"
#include "host/engines/rtl/rtl_rc_engine.h"
#include "sim/board.h"

static_assert(vrc::host::kTraceNsPerCycle == vrc::sim::kTraceTimePerCycle,
              "a waveform's time per cycle is the board's");

namespace vrc::host {

namespace {

class SingleCore final : public BoardCore {
 public:
  void Check(const RtlOptions& options, int bits) const override {
    if (!RtlWidthAvailable(bits)) {
      throw Error("--bits " + std::to_string(bits) +
                  ": no RTL model of that width in this build (available: " +
                  WidthList(RtlWidths()) + ")");
    }
    CheckTracePath(options.trace_path, true);
    if (!options.coverage_path.empty()) {
      const std::vector<int> cov = RtlCoverageWidths();
      if (std::find(cov.begin(), cov.end(), bits) == cov.end()) {
        throw Error("--bits " + std::to_string(bits) +
                    ": no coverage model of that width in this build (built: " +
                    (cov.empty() ? std::string("none: VRC_REGRESS_COVERAGE, VRC_COVERAGE_WIDTHS")
                                 : WidthList(cov)) +
                    ")");
      }
    }
  }
  std::unique_ptr<BoardUnit> MakeUnit(int bits, const RtlOptions& options) const override {
    return MakeRtlBoard(sim::MakeBoard(bits, FlavourFor(options)));
  }
  std::string Flavour(const RtlOptions& options) const override {
    return sim::FlavourName(FlavourFor(options));
  }
  std::unique_ptr<RowSender> MakeSender(const RowJob& job, PciDriver& drv,
                                        BoardUnit& unit) const override {
    return std::make_unique<SingleSender>(job, drv, unit.probes());
  }
};

class RtlRenderer final : public Renderer {
 public:
  explicit RtlRenderer(const RtlOptions& o) : options_(o) {}
  std::string name() const override { return "rtl"; }
  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    return RenderOnBoards(SingleCore(), options_, vol, map, params);
  }

 private:
  RtlOptions options_;
};

}  // namespace

std::vector<int> RtlWidths() {
  std::vector<int> built = sim::BuiltWidths();
  const char* env = std::getenv("VRC_RTL_WIDTHS");
  if (!env) return built;
  // A comma list restricting the widths reported available, so that the
  // fallback for a missing model can be tested without rebuilding.
  std::vector<int> allowed;
  std::stringstream ss(env);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    try {
      size_t end = 0;
      const int b = std::stoi(item, &end);
      if (item.find_first_not_of(" \t", end) != std::string::npos) {
        throw std::invalid_argument(item);
      }
      allowed.push_back(b);
    } catch (const std::logic_error&) {
      throw Error("VRC_RTL_WIDTHS " + std::string(env) + ": '" + item +
                  "' is not a width");
    }
  }
  std::vector<int> out;
  for (int b : built) {
    if (std::find(allowed.begin(), allowed.end(), b) != allowed.end()) {
      out.push_back(b);
    }
  }
  return out;
}

std::vector<int> RtlCoverageWidths() { return sim::CoverageWidths(); }

bool RtlWidthAvailable(int bits) {
  const std::vector<int> w = RtlWidths();
  return std::find(w.begin(), w.end(), bits) != w.end();
}

std::unique_ptr<Renderer> MakeRtlRenderer(const RtlOptions& options) {
  if (options.core == "interleaved") return MakeRtlInterleavedRenderer(options);
  if (options.core == "improved") return MakeRtlImprovedRenderer(options);
  if (options.core == "raycast") return MakeRtlRaycastRenderer(options);
  return std::make_unique<RtlRenderer>(options);
}

std::vector<RaySample> ProbeRay(const Volume& vol, const MapTable& map,
                                const RenderParams& params, uint32_t u,
                                uint32_t v, const RtlOptions& options) {
  if (options.core == "improved") return ProbeImprovedRay(vol, map, params, u, v, options);
  if (options.core == "raycast") return ProbeRaycastRay(vol, map, params, u, v, options);
  const RenderParams p = Validate(vol, map, params);
  if (p.shaded() || p.mode != RenderMode::kComposite) {
    throw UsageError(std::string(p.shaded() ? "--shade" : "--mode ") +
                     (p.shaded() ? "" : RenderModeName(p.mode)) +
                     ": a probed ray of the 1998 core is composite and unshaded "
                     "(--core improved probes shaded rays)");
  }
  const int bits = p.datapath.bits;
  if (!RtlWidthAvailable(bits)) {
    throw Error("--bits " + std::to_string(bits) +
                ": no RTL model of that width in this build (available: " +
                WidthList(RtlWidths()) + ")");
  }
  map.Check("map");
  // The ray's samples: the voxels along an axis, or at an angle the
  // resampled values the render sends (less those skipping leaves out).
  std::vector<uint16_t> view_samples;
  const uint16_t* ray = nullptr;
  int64_t step = 1;
  uint32_t n = 0;
  if (p.view) {
    const ViewSetup s = MakeViewSetup(vol, map, p);
    if (u >= s.geo->width() || v >= s.geo->height()) {
      throw Error("pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                  "): outside the render");
    }
    s.rays->Samples(u, v, &view_samples);
    ray = view_samples.data();
    n = static_cast<uint32_t>(view_samples.size());
  } else {
    const RayGeometry g(vol, p.dir, p.bbox);
    if (u < g.u0 || u >= g.u1 || v < g.v0 || v >= g.v1) {
      throw Error("pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                  "): outside the render");
    }
    ray = vol.data() + g.FirstSample(u, v);
    step = g.Step();
    n = g.samples_per_ray();
  }
  if (options.inject) CheckFaultBit(options.fault, bits);
  const std::string& trace = options.trace_path;
  CheckTracePath(trace, true);
  std::vector<RaySample> out;
  try {
    auto board = sim::MakeBoard(bits);
    if (!board) throw Error("rtl: no model of width " + std::to_string(bits));
    sim::Board* raw = board.get();
    BoardDevice dev(std::move(board));
    PciDriver drv(dev);
    drv.Probe(bits);
    drv.UploadTable(map);
    drv.SetRounding(p.datapath.rounding);
    if (!trace.empty()) raw->OpenTrace(FstPathFor(trace));
    drv.Clear();
    if (options.inject) {
      sim::Fault f = ToSimFault(options.fault);
      f.sample += raw->samples();
      raw->InjectFault(f);
    }
    out.reserve(n);
    // The contract's accumulators along the ray, shown in the waveform
    // from the edge that composites each sample.
    const bool expect = !trace.empty() && raw->has_expect_port();
    Accum sw;
    for (uint32_t i = 0; i < n; ++i) {
      RaySample r;
      r.index = i;
      r.voxel = ray[step * static_cast<int64_t>(i)];
      if (expect) {
        p.datapath.Sample(sw, map.entry(r.voxel));
        raw->ExpectNext(sim::Expected{sw.a, sw.r, sw.g, sw.b});
      }
      drv.WriteVoxel(r.voxel);
      // The cycle after the edge that accepted the voxel, then the edge
      // that composites it.
      r.cycle = raw->cycles() + sim::kCompositeCycles;
      r.accum = drv.ReadAccum();
      out.push_back(r);
    }
    raw->CloseTrace();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string("rtl: ") + e.what());
  }
  if (!trace.empty()) FinishTrace(trace);
  return out;
}

}  // namespace vrc::host
