// SPDX-License-Identifier: MIT
// The hardware engine on the ray-casting core (rtl/raycast/vrc_rc_top.sv,
// issue 29), Verilated with the board SDRAM's chip model (sim/board_rc.h):
// RtlOptions::core == "raycast" (vrc render --engine rtl --core raycast
// --view AZ,EL). The board renders the view by itself: the host uploads the
// volume once (the board is kept between renders of the same volume), the
// table and the occupancy map when they change, and per frame the frame's
// registers that changed, START, and reads the image. Composite (shaded or
// not: the reflectance map and gradient-opacity table uploaded when they
// change) and MIP / MinIP (with the values when wanted); its raw
// accumulators and values are the software engine's, bit for bit.
// The board is the render model flavour (one evaluation a clock, no
// assertions), or the checked one (the RTL's assertions and SDRAM checker)
// with RtlOptions::checked; the two take the same clocks (sim/board_rc.h).
//
// RenderStats: bus_writes, bus_reads and bus_bytes are the frame's (the
// upload apart: upload_writes, upload_bytes), cycles the frame's clocks,
// samples_visited the samples the board composited.
#ifndef VRC_HOST_ENGINES_RTL_RTL_RC_ENGINE_H_
#define VRC_HOST_ENGINES_RTL_RTL_RC_ENGINE_H_

#include <memory>
#include <vector>

#include "host/engines/engine_options.h"
#include "host/engines/renderer.h"

namespace vrc::host {

// Render() throws UsageError for what the core cannot render (no view, a
// basis that is not invertible, a volume or image larger than the board's
// memories) before anything reaches the board, and Error when no
// model of params.datapath.bits is built. RenderResult.engine is "rtl".
std::unique_ptr<Renderer> MakeRtlRaycastRenderer(const RtlOptions& options = {});

// The widths with a ray-casting model built (and allowed by VRC_RTL_WIDTHS).
std::vector<int> RtlRaycastWidths();
bool RtlRaycastWidthAvailable(int bits);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_RTL_RTL_RC_ENGINE_H_
