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
//
// RtlOptions::inject (a fault: the accumulators or the core's registers,
// FaultSpec), trace_path (an FST of the frame) and coverage_path (the
// coverage model) each render on a fresh board, dropped after it; the
// fault's sample counts the frame's composited samples.
#ifndef VRC_HOST_ENGINES_RTL_RTL_RC_ENGINE_H_
#define VRC_HOST_ENGINES_RTL_RTL_RC_ENGINE_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "host/engines/engine_options.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"

namespace vrc::host {

// Render() throws UsageError for what the core cannot render (no view, a
// basis that is not invertible, a volume or image larger than the board's
// memories) before anything reaches the board, and Error when no
// model of params.datapath.bits is built. RenderResult.engine is "rtl".
std::unique_ptr<Renderer> MakeRtlRaycastRenderer(const RtlOptions& options = {});

// The widths with a ray-casting model built (and allowed by VRC_RTL_WIDTHS).
std::vector<int> RtlRaycastWidths();
bool RtlRaycastWidthAvailable(int bits);
// The widths with a ray-casting coverage model (vrc regress --coverage).
std::vector<int> RtlRaycastCoverageWidths();

// ProbeRay on the ray-casting core: the frame of pixel (u, v) alone (its
// U_LO, V_LO moved to the pixel, 1 x 1) on a fresh board, every sample the
// datapath composites read off the core's probe ports (sim/board_rc.h
// RcTestPorts): index its ordinal among the ray's composited samples, k
// its step, cycle the edge that took it, entry the table entry it took,
// accum the accumulators after it; voxel the software's value at k (the
// contract's trilinear sample). Skipping and early termination as the
// render's. options.fault.sample counts along this ray; options.trace_path
// traces the frame (the volume's upload before it is not in the trace).
// (u, v) is the render's pixel: of a --dir render's whole face, one outside
// the box refused as outside the render.
std::vector<RaySample> ProbeRaycastRay(const Volume& vol, const MapTable& map,
                                       const RenderParams& params, uint32_t u, uint32_t v,
                                       const RtlOptions& options = {});

// How many samples of ray (u, v) the contract composites: its samples
// (skipping as params') up to where StopRule stops it (what the board's
// probe should count); 0 for a --dir pixel outside the box.
size_t RaycastContractSamples(const Volume& vol, const MapTable& map,
                              const RenderParams& params, uint32_t u, uint32_t v);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_RTL_RTL_RC_ENGINE_H_
