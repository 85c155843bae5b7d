// SPDX-License-Identifier: MIT
// The hardware engine on the improved core: the one hardware render loop
// (host/engines/hardware/render_loop.h) over Verilated improved boards, one
// a thread, the rays sent by the improved board's sender, which the systemc
// engine's improved board uses too (here without a host time: the board
// counts its clocks). Each board is made for its render, so it holds no
// table or stage registers from another (ImpHeld starts empty).
#include "host/engines/rtl/rtl_imp_engine.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/gradient_volume.h"
#include "host/core/shade.h"
#include "host/driver/bus_timing.h"
#include "host/driver/imp_driver.h"
#include "host/driver/pci_driver.h"
#include "host/engines/hardware/improved_sender.h"
#include "host/engines/hardware/render_loop.h"
#include "host/engines/rtl/board_device.h"
#include "sim/board_imp.h"

namespace vrc::host {

namespace {

// ID[15:8]: the improved board's version.
constexpr uint32_t IdVersion(uint32_t id) { return (id >> 8) & 0xff; }

void CheckWidth(int bits) {
  if (!RtlImprovedWidthAvailable(bits)) {
    throw Error("--bits " + std::to_string(bits) +
                ": no improved RTL model of that width in this build (available: " +
                WidthList(RtlImprovedWidths()) + ")");
  }
}

// Probes the board and checks that it is the improved core.
void ProbeImproved(PciDriver& drv, int bits) {
  drv.Probe(bits);
  const uint32_t id = drv.Read(regs::kId);
  if (IdVersion(id) != rtl::kImpIdVersion) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%08x", static_cast<unsigned>(id));
    throw Error(std::string("board: ID ") + hex + ": version is not the improved core's (" +
                std::to_string(rtl::kImpIdVersion) + ")");
  }
}

// The bridge's burst limit, as the systemc engine's improved board has it.
uint32_t BurstWords() {
  return static_cast<uint32_t>(BusTiming::Paper1998().pci.max_burst_words);
}

// A Verilated improved board of the render loop: the rtl board, and the
// stage registers and tables it has been given this render.
class ImpUnit final : public BoardUnit {
 public:
  explicit ImpUnit(std::unique_ptr<sim::Board> board) : board_(std::move(board)) {}
  PciDevice& device() override { return board_.device(); }
  BoardProbes* probes() override { return board_.probes(); }
  void LoadStage(PciDriver& drv, const RowJob& job) override { LoadImpStage(drv, job, &held_); }
  ImpHeld& held() { return held_; }

 private:
  RtlBoard board_;
  ImpHeld held_;
};

class ImprovedCore final : public BoardCore {
 public:
  void Check(const RtlOptions& options, int bits) const override {
    CheckWidth(bits);
    CheckTracePath(options.trace_path, true);
    if (!options.coverage_path.empty()) {
      throw Error("coverage: the improved core has no coverage model (the single core has)");
    }
    if (options.trace_window.on) {
      throw Error("--core improved: trace windows are for the single core only "
                  "(trace the whole render)");
    }
  }
  std::unique_ptr<BoardUnit> MakeUnit(int bits, const RtlOptions&) const override {
    std::unique_ptr<sim::Board> board = sim::MakeBoardImp(bits);
    if (!board) return nullptr;
    return std::make_unique<ImpUnit>(std::move(board));
  }
  // One flavour: the checked model (sim/board_imp.h).
  std::string Flavour(const RtlOptions&) const override {
    return sim::FlavourName(sim::ModelFlavour::kChecked);
  }
  void Probe(PciDriver& drv, int bits) const override { ProbeImproved(drv, bits); }
  std::unique_ptr<RowSender> MakeSender(const RowJob& job, PciDriver& drv,
                                        BoardUnit& unit) const override {
    // The loop's units are this core's own (MakeUnit).
    return std::make_unique<ImprovedSender>(job, drv, &static_cast<ImpUnit&>(unit).held(),
                                            BurstWords());
  }
  bool Shades() const override { return true; }
  bool Modes() const override { return true; }
  bool FaultsStage() const override { return true; }
  // The board streams whole rays (RAY_LEN a pass).
  bool Skips() const override { return false; }
  std::string CoreName(const RtlOptions&) const override { return "improved"; }
};

class RtlImpRenderer final : public Renderer {
 public:
  explicit RtlImpRenderer(const RtlOptions& o) : options_(o) {}
  std::string name() const override { return "rtl"; }
  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    return RenderOnBoards(ImprovedCore(), options_, vol, map, params);
  }

 private:
  RtlOptions options_;
};

// Polls STATUS until the board has taken everything it was sent.
void WaitIdle(PciDriver& drv) {
  constexpr uint64_t kMaxPolls = uint64_t{1} << 20;
  for (uint64_t n = 0; drv.ReadStatus() & imp::kStatusBusy; ++n) {
    if (n == kMaxPolls) throw Error("board: still busy after " + std::to_string(n) + " polls");
  }
}

}  // namespace

std::unique_ptr<Renderer> MakeRtlImprovedRenderer(const RtlOptions& options) {
  return std::make_unique<RtlImpRenderer>(options);
}

std::vector<int> RtlImprovedWidths() {
  std::vector<int> out;
  for (int b : sim::BuiltImpWidths()) {
    if (RtlWidthAvailable(b)) out.push_back(b);
  }
  return out;
}

bool RtlImprovedWidthAvailable(int bits) {
  const std::vector<int> w = RtlImprovedWidths();
  return std::find(w.begin(), w.end(), bits) != w.end();
}

std::vector<RaySample> ProbeImprovedRay(const Volume& vol, const MapTable& map,
                                        const RenderParams& params, uint32_t u, uint32_t v,
                                        const RtlOptions& options) {
  RenderParams p = Validate(vol, map, params);
  if (p.mode != RenderMode::kComposite) {
    throw UsageError(std::string("--mode ") + RenderModeName(p.mode) +
                     ": a probed ray is composite (a MIP ray's accumulators are one sample)");
  }
  p.skip = false;  // the improved board streams whole rays, as its render does
  p.ert_threshold = 0;
  const int bits = p.datapath.bits;
  CheckWidth(bits);
  map.Check("map");
  // The ray as the render's sender sees it.
  RowJob job;
  std::unique_ptr<RayGeometry> g;
  ViewSetup view;
  if (p.view) {
    view = MakeViewSetup(vol, map, p);
    if (u >= view.geo->width() || v >= view.geo->height()) {
      throw Error("pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                  "): outside the render");
    }
    job.view = view.rays.get();
  } else {
    g = std::make_unique<RayGeometry>(vol, p.dir, p.bbox);
    if (u < g->u0 || u >= g->u1 || v < g->v0 || v >= g->v1) {
      throw Error("pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                  "): outside the render");
    }
    job.g = g.get();
  }
  job.vox = vol.data();
  job.voxel_bits = vol.bits();
  ShadeTables tables;
  std::unique_ptr<GradientVolume> grad;
  std::vector<ShadedSample> shaded;
  std::vector<uint16_t> plain;
  if (p.shaded()) {
    tables = MakeShadeTables(*p.shade, ViewerDirection(p));
    grad = std::make_unique<GradientVolume>(vol, p.threads);
    job.shade = &tables;
    job.grad = grad.get();
    ImpShadedRay(job, u, v, &shaded);
  } else if (p.view) {
    view.rays->Samples(u, v, &plain);
  } else {
    const int64_t first = g->FirstSample(u, v), step = g->Step();
    for (uint32_t i = 0; i < g->samples_per_ray(); ++i) plain.push_back(vol.data()[first + step * i]);
  }
  const uint32_t n = static_cast<uint32_t>(p.shaded() ? shaded.size() : plain.size());
  if (options.inject) CheckFaultBit(options.fault, bits, true);
  const std::string& trace = options.trace_path;
  CheckTracePath(trace, true);
  std::vector<RaySample> out;
  if (n == 0) return out;
  try {
    RtlBoard board(sim::MakeBoardImp(bits));
    PciDriver drv(board.device());
    ProbeImproved(drv, bits);
    drv.UploadTable(map);
    ImpHeld held;
    LoadImpStage(drv, job, &held);
    drv.SetRounding(p.datapath.rounding);
    if (!trace.empty()) board.OpenTrace(FstPathFor(trace));
    drv.Write(imp::kRayLen, n);
    drv.Write(imp::kStart, 0);
    if (options.inject) board.InjectFault(options.fault);
    out.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      RaySample r;
      r.index = i;
      if (p.shaded()) {
        uint32_t words[2];
        PackImpShadedSample(shaded[i].value, shaded[i].dir, shaded[i].mag, words);
        drv.WriteBlock(imp::kFifoShaded, words, 2);
        r.voxel = shaded[i].value;
      } else {
        drv.Write(imp::kVoxel1, plain[i]);
        r.voxel = plain[i];
      }
      WaitIdle(drv);
      // Taken by now: the cycle it was composited is at most this one.
      r.cycle = drv.cycles();
      if (i + 1 < n) {
        r.accum = drv.ReadAccum();
      } else {
        // The ray's last sample: captured into the image, the datapath cleared.
        uint32_t image[2];
        drv.ReadBlock(imp::kWindowB, image, 2);
        r.accum = DecodeImpPixel(image, 0, RenderMode::kComposite).acc;
      }
      out.push_back(r);
    }
    board.CloseTrace();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string("rtl: ") + e.what());
  }
  if (!trace.empty()) FinishTrace(trace);
  return out;
}

}  // namespace vrc::host
