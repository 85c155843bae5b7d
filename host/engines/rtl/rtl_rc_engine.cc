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
#include "host/driver/pci_driver.h"
#include "host/driver/rc_driver.h"
#include "host/engines/hardware/rc_render.h"
#include "host/engines/rtl/board_device.h"
#include "host/engines/rtl/rtl_engine.h"
#include "sim/board_rc.h"

namespace vrc::host {

namespace {

class RtlRcRenderer final : public Renderer {
 public:
  explicit RtlRcRenderer(const RtlOptions& o) : options_(o) {}
  std::string name() const override { return "rtl"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    CheckRcRender(vol, p);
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
    const RcPlan plan = PlanRcFrame(vol, map, p);

    RenderResult res;
    res.engine = "rtl";
    try {
      Prepare(vol, bits);
      std::chrono::steady_clock::time_point t0;
      RenderRcOnBoard(*driver_, vol, map, plan, bits, &fingerprint_, &res,
                      [&] { t0 = std::chrono::steady_clock::now(); });
      res.stats.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } catch (const Error&) {
      Drop();
      throw;
    } catch (const std::exception& e) {
      Drop();
      throw Error(std::string("rtl: ") + e.what());
    }
    plan.view.FillStats(&res.stats);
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
