// SPDX-License-Identifier: MIT
// The hardware engine on the ray-casting core: one Verilated board, kept
// while the renderer lives and the volume stays the same, so that a second
// frame of the same volume uploads nothing but what changed.
#include "host/engines/rtl/rtl_rc_engine.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/core/volume_layout.h"
#include "host/driver/pci_driver.h"
#include "host/driver/rc_driver.h"
#include "host/engines/rtl/board_device.h"
#include "host/engines/rtl/rtl_engine.h"
#include "sim/board_rc.h"

namespace vrc::host {

namespace {

// A fingerprint of the volume's voxels (FNV-1a over 64-bit words), so that
// a kept board's SDRAM is known to hold this volume.
uint64_t Fingerprint(const Volume& vol) {
  uint64_t h = 1469598103934665603ull;
  const uint16_t* v = vol.data();
  const uint64_t n = vol.size();
  for (uint64_t i = 0; i < n; ++i) {
    h = (h ^ v[i]) * 1099511628211ull;
  }
  return h ^ (uint64_t{vol.nx()} << 40 | uint64_t{vol.ny()} << 20 | vol.nz());
}

// What the core refuses, before a board exists: in one line, exit 2. (A
// basis whose U, V, D are linearly dependent Validate has refused: the
// contract's CheckBasis.)
void CheckParams(const Volume& vol, const RenderParams& p) {
  if (!p.view) {
    throw UsageError("--core raycast: renders a view (--view AZ,EL or --basis), not --dir " +
                     p.dir.Name());
  }
  if (p.shaded()) {
    throw UsageError("--shade: the ray-casting core composites unshaded (--core improved shades)");
  }
  if (p.mode != RenderMode::kComposite) {
    throw UsageError(std::string("--mode ") + RenderModeName(p.mode) +
                     ": the ray-casting core composites only (--core improved has MIP)");
  }
  CheckRcVolume(vol.dims(), "--core raycast");
}

class RtlRcRenderer final : public Renderer {
 public:
  explicit RtlRcRenderer(const RtlOptions& o) : options_(o) {}
  std::string name() const override { return "rtl"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    CheckParams(vol, p);
    if (!options_.trace_path.empty() || options_.inject || !options_.coverage_path.empty()) {
      throw UsageError("--core raycast: no waveform, fault or coverage (the single core has them)");
    }
    const int bits = p.datapath.bits;
    if (!RtlRaycastWidthAvailable(bits)) {
      throw Error("--bits " + std::to_string(bits) +
                  ": no ray-casting RTL model of that width in this build (available: " +
                  WidthList(RtlRaycastWidths()) + ")");
    }
    map.Check("map");
    const ViewSetup view = MakeViewSetup(vol, map, p);
    const RcFrame frame = MakeRcFrame(*view.geo, vol.dims(), p.datapath, p.skip,
                                      StopRule(p).at);
    std::vector<uint16_t> occ(rc::kOccWords, 0);
    if (view.skip) occ = OccupancyWords(*view.skip, rc::kOccBits);

    RenderResult res;
    res.engine = "rtl";
    try {
      Prepare(vol, bits);
      PciDriver& pci = driver_->pci();
      const uint64_t w0 = pci.bus_writes(), r0 = pci.bus_reads();
      uint64_t uploads = 0;
      if (fingerprint_ != Fingerprint(vol)) {
        uploads += driver_->UploadVolume(vol);
        fingerprint_ = Fingerprint(vol);
      }
      uploads += driver_->UploadTable(map);
      uploads += driver_->UploadOccupancy(occ);
      const uint64_t w1 = pci.bus_writes(), r1 = pci.bus_reads();
      const uint64_t c1 = pci.cycles();
      // The frame alone: its registers, the board's work, the image.
      const auto t0 = std::chrono::steady_clock::now();
      driver_->WriteFrame(frame);
      driver_->Run();
      res.accum = driver_->ReadImage(frame, bits);
      res.stats.samples_visited = pci.Read(rc::kSamples);
      res.stats.cycles = pci.cycles() - c1;
      res.stats.bus_writes = pci.bus_writes() - w1;
      res.stats.bus_reads = pci.bus_reads() - r1;
      res.stats.bus_bytes = 4 * (res.stats.bus_writes + res.stats.bus_reads);
      res.stats.upload_writes = w1 - w0;
      res.stats.upload_bytes = 4 * (w1 - w0 + (r1 - r0));
      (void)uploads;
      res.stats.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } catch (const Error&) {
      Drop();
      throw;
    } catch (const std::exception& e) {
      Drop();
      throw Error(std::string("rtl: ") + e.what());
    }
    view.FillStats(&res.stats);
    res.stats.lossy = StopRule(p).lossy;
    res.stats.model_flavour = sim::FlavourName(Flavour());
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
  void Prepare(const Volume& vol, int bits) {
    (void)vol;
    if (dev_ && dev_->board().bits() == bits) return;
    Drop();
    std::unique_ptr<sim::Board> board = sim::MakeBoardRc(bits, Flavour());
    if (!board) throw Error("rtl: no ray-casting model of width " + std::to_string(bits));
    dev_ = std::make_unique<BoardDevice>(std::move(board));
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

}  // namespace vrc::host
