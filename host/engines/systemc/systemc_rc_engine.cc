// SPDX-License-Identifier: MIT
// The systemc engine's ray-casting board: one board a width in the process's
// SystemC hierarchy (systemc_engine.cc), its driver kept between renders so
// that a second frame of the same volume uploads nothing, and every render
// run on the host module's thread (RunInSystemc).
#include "host/engines/systemc/systemc_rc_engine.h"

#include <chrono>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "host/core/error.h"
#include "host/driver/bus_timing.h"
#include "host/driver/pci_driver.h"
#include "host/driver/rc_driver.h"
#include "host/engines/engine_options.h"
#include "host/engines/hardware/rc_render.h"
#include "host/engines/systemc/raycast_timing.h"
#include "host/engines/systemc/sc_session.h"
#include "host/engines/systemc/systemc_engine.h"
#include "host/engines/systemc/tlm_device.h"
#include "sim/systemc/sc_board_rc.h"

namespace vrc::host {

namespace {

double g_last_upload_seconds = 0;

// The improved board's bus and host at the ray-casting pipeline's clock.
const BusTiming& RcTiming() {
  static const BusTiming t = [] {
    BusTiming b = BusTiming::Improved1998();
    b.board_clock_hz = RaycastFpgaClock().hz;
    return b;
  }();
  return t;
}

// What the host keeps of one board: its device, drivers and what it holds.
struct RcHost {
  std::unique_ptr<TlmDevice> dev;
  std::unique_ptr<PciDriver> pci;
  std::unique_ptr<RcDriver> driver;
  uint64_t fingerprint = 0;
  bool dirty = false;  // a render failed half-way (or a reset asked): reset first
};

// One a width, kept between renders (under SystemcKernelMutex).
std::map<int, RcHost>& Hosts() {
  static std::map<int, RcHost> hosts;
  return hosts;
}

class ScRcRenderer final : public Renderer {
 public:
  std::string name() const override { return "systemc"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    CheckRcRender(vol, p);
    const int bits = p.datapath.bits;
    if (!Has(bits)) {
      throw Error("--engine systemc: no SystemC ray-casting board is built for --bits " +
                  std::to_string(bits) + " (built: " + WidthList(SystemcRaycastWidths()) + ")");
    }
    map.Check("map");
    const RcPlan plan = PlanRcFrame(vol, map, p);

    std::lock_guard<std::mutex> lock(SystemcKernelMutex());
    RenderResult res;
    res.engine = "systemc";
    RunInSystemc([&] { RenderOn(bits, vol, map, plan, &res); });
    FinishRcRender(plan, &res);
    return res;
  }

 private:
  static bool Has(int bits) {
    for (int w : SystemcRaycastWidths()) {
      if (w == bits) return true;
    }
    return false;
  }

  // On the host module's thread.
  static void RenderOn(int bits, const Volume& vol, const MapTable& map, const RcPlan& plan,
                       RenderResult* res) {
    const ScRcBoard slot = ScRaycastBoard(bits);
    if (!slot.board) throw Error("--engine systemc: no ray-casting board of width " +
                                 std::to_string(bits));
    RcHost& h = Hosts()[bits];
    if (h.dirty) {
      slot.board->Reset();
      if (h.dev) h.dev->Sync();
      if (h.driver) h.driver->Forget();
      h.fingerprint = 0;
    }
    h.dirty = true;  // until the render has finished
    slot.board->set_clock_hz(RcTiming().board_clock_hz);
    if (!h.dev) {
      h.dev = std::make_unique<TlmDevice>(*slot.socket, RcTiming(), *slot.board, true);
      h.pci = std::make_unique<PciDriver>(*h.dev);
      h.driver = std::make_unique<RcDriver>(*h.pci);
      h.driver->Probe(bits);
    }
    try {
      const sc_core::sc_time t_up = h.dev->Now();
      sc_core::sc_time t0;
      std::chrono::steady_clock::time_point wall;
      RenderRcOnBoard(*h.driver, vol, map, plan, bits, &h.fingerprint, res, [&] {
        t0 = h.dev->Now();
        wall = std::chrono::steady_clock::now();
      });
      res->stats.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
      res->stats.modeled_seconds = (h.dev->Now() - t0).to_seconds();
      g_last_upload_seconds = (t0 - t_up).to_seconds();
      res->stats.upload_modeled_seconds = g_last_upload_seconds;
      res->stats.clock_hz = RcTiming().board_clock_hz;
      // The next render starts where this one ended (systemc_engine.cc).
      h.dev->Sync();
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      throw Error(std::string("systemc: ") + e.what());
    }
    h.dirty = false;
  }
};

}  // namespace

std::unique_ptr<Renderer> MakeSystemcRaycastRenderer() {
  return std::make_unique<ScRcRenderer>();
}

std::vector<int> SystemcRaycastWidths() { return sim::ScBuiltRcWidths(); }

double LastRaycastUploadModeledSeconds() { return g_last_upload_seconds; }

double SystemcRaycastClockHz() { return RcTiming().board_clock_hz; }

void ResetSystemcRaycastBoards() {
  std::lock_guard<std::mutex> lock(SystemcKernelMutex());
  for (auto& [bits, h] : Hosts()) h.dirty = true;
}

}  // namespace vrc::host
