// SPDX-License-Identifier: MIT
// The SystemC engine: the host driver as a TLM-2.0 initiator talking to the
// SystemC/TLM model of the board (sim/systemc/), either the 1998 board or the
// improved one, and charging each transaction with the bus timing model
// (host/driver/bus_timing.h), so that RenderStats::modeled_seconds is the time the
// real board would take. Bit-exact with the other fixed-point engines. It
// renders through the one hardware render loop and the one PCI driver, as
// the rtl engine does (host/engines/hardware/render_loop.h, PciDriver over a
// TLM device: host/engines/systemc/tlm_device.h), on one board (one SystemC
// kernel a process), brute force: every sample of every ray goes over the
// modeled bus, whatever skipping or early stop the parameters ask for.
#ifndef VRC_HOST_ENGINES_SYSTEMC_SYSTEMC_ENGINE_H_
#define VRC_HOST_ENGINES_SYSTEMC_SYSTEMC_ENGINE_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "host/driver/bus_timing.h"
#include "host/engines/renderer.h"

namespace vrc::host {

enum class BoardKind { kPaper, kImproved };

// Parses "paper" or "improved"; throws Error naming `option` otherwise.
BoardKind ParseBoard(const std::string& s, const std::string& option);
const char* BoardName(BoardKind b);

struct SystemcOptions {
  BoardKind board = BoardKind::kPaper;
  // The timing of the host, bus and board clock; BusTiming::Paper1998() for
  // both boards unless changed.
  BusTiming timing = BusTiming::Paper1998();
};

// Widths B with a SystemC board built into this binary.
std::vector<int> SystemcWidths();
bool SystemcWidthAvailable(int bits);

// Render() throws Error when no board of params.datapath.bits is built. The
// table upload is simulated but not counted in modeled_seconds (the board
// keeps its table between renders of the same map, and so does the engine);
// LastUploadModeledSeconds() gives it.
std::unique_ptr<Renderer> MakeSystemcRenderer(const SystemcOptions& options = {});

// Modeled seconds of the most recent table upload in this process (0 when
// the table was already on the board).
double LastUploadModeledSeconds();

// Runs `job` inside the process's one SystemC simulation, on the host
// module's thread: a timing model may wait there and spawn threads
// (host/engines/systemc/raycast_timing.h). Rethrows what job throws.
void RunInSystemc(const std::function<void()>& job);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_SYSTEMC_SYSTEMC_ENGINE_H_
