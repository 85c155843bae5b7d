// SPDX-License-Identifier: MIT
// The hardware engine (the paper's CHardRender): drives the Verilated
// coprocessor board through the emulated PCI bus. The only part of host/
// that knows the board is simulated.
#ifndef VRC_HOST_ENGINES_RTL_RTL_ENGINE_H_
#define VRC_HOST_ENGINES_RTL_RTL_ENGINE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "host/core/datapath.h"
#include "host/core/map_table.h"
#include "host/engines/engine_options.h"
#include "host/engines/renderer.h"
#include "host/core/volume.h"

namespace vrc::host {

// Widths with a coverage model of the single core (`vrc regress --coverage`).
std::vector<int> RtlCoverageWidths();

// Widths B for which a Verilated model is built into this binary.
std::vector<int> RtlWidths();
bool RtlWidthAvailable(int bits);
// Whether the ray-interleaved core is built at width bits (host/engines/rtl/rtl_il_engine.h).
bool RtlInterleavedWidthAvailable(int bits);

// A waveform's time (sim/board.h): the Verilated context's, 1 ns a half
// clock, so board cycle n's rising edge is at kTraceNsPerCycle * n ns.
inline constexpr uint64_t kTraceNsPerCycle = 2;

// One sample of a probed ray: its index along the ray, its voxel, the
// board's clock cycle whose rising edge composited it (the accumulator
// registers took its values there: in a waveform at kTraceNsPerCycle *
// cycle ns) and the four accumulators read back after it.
//
// The ray-casting core's samples (ProbeRaycastRay) also have their step k
// along the ray and the table entry the board's datapath took (has_entry);
// `voxel` is then the software's value at that step.
struct RaySample {
  uint32_t index = 0;
  uint16_t voxel = 0;
  uint64_t cycle = 0;
  Accum accum;
  int64_t k = 0;
  bool has_entry = false;
  uint32_t entry = 0;
  uint64_t trace_ns() const { return kTraceNsPerCycle * cycle; }
};

// Re-runs the ray of pixel (u, v) alone on a fresh single-core board, brute
// force, reading the accumulators after every sample. At any view direction
// (params.view) the samples are the resampled values the render sends, less
// those skipping leaves out when params.skip is on. options.fault.sample
// (when options.inject) counts along this ray; options.trace_path traces
// it, with the contract's accumulators (params.datapath, what the software
// engine computes) after each sample on the model's expect ports beside the
// registers (sim/board.h Board::ExpectNext). Throws Error when (u, v) is
// outside the render or no model is built. options.core "improved": the
// improved core's ray, shaded too (ProbeImprovedRay, rtl_imp_engine.h);
// "raycast": the ray-casting core's frame of that one pixel
// (ProbeRaycastRay, rtl_rc_engine.h).
std::vector<RaySample> ProbeRay(const Volume& vol, const MapTable& map,
                                const RenderParams& params, uint32_t u,
                                uint32_t v, const RtlOptions& options = {});

// Render() throws Error when no model of params.datapath.bits is built.
std::unique_ptr<Renderer> MakeRtlRenderer(const RtlOptions& options = {});

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_RTL_RTL_ENGINE_H_
