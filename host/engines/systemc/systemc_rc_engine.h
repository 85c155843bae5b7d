// SPDX-License-Identifier: MIT
// The systemc engine's ray-casting board (issue 29): --engine systemc --core
// raycast --view AZ,EL. The same Verilated vrc_rc_top the rtl engine runs
// (with the SDRAM chip model and its checker, and the SRAM chips) inside the
// SystemC/TLM board of sim/systemc/sc_board_rc.h, driven by the same driver
// (host/driver/rc_driver.h) through host/engines/hardware/rc_render.h, over a
// TLM-2.0 initiator (TlmDevice) that charges every transaction with the
// improved board's bus and host timing (DMA bursts of 64 words over 33 MHz
// PCI, BusTiming::Improved1998) and the board's clocks at the pipeline's
// Fmax on the iCE40 (RaycastFpgaClock). Its raw accumulators are the
// software engine's, bit for bit.
//
// RenderStats: as the rtl engine's (the frame's bus_writes, bus_reads,
// bus_bytes, the upload's upload_writes, upload_bytes, the frame's cycles,
// samples_visited), and modeled_seconds: the frame's time on the board, from
// its first register write to the last word of its image and SAMPLES read
// back. LastRaycastUploadModeledSeconds() gives the uploads' time before it.
#ifndef VRC_HOST_ENGINES_SYSTEMC_SYSTEMC_RC_ENGINE_H_
#define VRC_HOST_ENGINES_SYSTEMC_SYSTEMC_RC_ENGINE_H_

#include <memory>
#include <vector>

#include "host/engines/renderer.h"

namespace vrc::host {

// Render() throws UsageError for what the core cannot render, before the
// board is touched (as the rtl engine's raycast core), and Error when no
// board of params.datapath.bits is built. RenderResult.engine is "systemc".
std::unique_ptr<Renderer> MakeSystemcRaycastRenderer();

// The widths with a SystemC ray-casting board built.
std::vector<int> SystemcRaycastWidths();

// The modeled seconds of the last raycast render's uploads (volume, table,
// occupancy map; 0 when the board held them) and its board clock.
double LastRaycastUploadModeledSeconds();
double SystemcRaycastClockHz();

// The next render of each width starts afresh, as the process's first one:
// its board reset first (the memories keep their contents, the driver
// forgets them) and the volume, table and occupancy map uploaded again.
// SystemC elaborates one hierarchy a process, so tests that share it call
// this to be independent of the frames other tests rendered before them.
void ResetSystemcRaycastBoards();

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_SYSTEMC_SYSTEMC_RC_ENGINE_H_
