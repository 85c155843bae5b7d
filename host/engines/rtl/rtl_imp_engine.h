// SPDX-License-Identifier: MIT
// The hardware engine on the improved core (rtl/improved/: the voxel FIFO,
// the shading stage, MIP / MinIP), Verilated (sim/board_imp.h): the same
// Renderer as MakeRtlRenderer, chosen by RtlOptions::core == "improved"
// (vrc render --engine rtl --core improved). The rays go as the improved
// board's driver sends them (host/engines/hardware/improved_sender.h, the
// systemc engine's improved board's too): passes of whole rays in FIFO
// bursts, the image read back from bank B. It shades (--shade,
// --gradient-opacity) and has the modes; its results are the software
// engine's, bit for bit. RtlOptions::inject strikes an accumulator (a, r,
// g, b), the shading stage's registers (fd, fs, ag, rs) or m (sim/board_imp.h);
// a trace is the whole render's (no trace window), no coverage model.
#ifndef VRC_HOST_ENGINES_RTL_RTL_IMP_ENGINE_H_
#define VRC_HOST_ENGINES_RTL_RTL_IMP_ENGINE_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"

namespace vrc::host {

// Render() throws Error when no improved model of params.datapath.bits is
// built (or VRC_RTL_WIDTHS leaves it out). RenderResult.engine is "rtl".
std::unique_ptr<Renderer> MakeRtlImprovedRenderer(const RtlOptions& options = {});

// The widths with an improved model built (and allowed by VRC_RTL_WIDTHS).
std::vector<int> RtlImprovedWidths();
bool RtlImprovedWidthAvailable(int bits);

// ProbeRay on the improved core: pixel (u, v)'s ray alone on a fresh
// board, one pass of one ray (RAY_LEN its samples), each sample sent alone
// and the accumulators read after it (ACC_RG, ACC_BA; the last from the
// image, the ray being captured then). Shaded when params shade, with the
// direction and magnitude indices the render sends; composite only.
// options.fault.sample counts along this ray.
std::vector<RaySample> ProbeImprovedRay(const Volume& vol, const MapTable& map,
                                        const RenderParams& params, uint32_t u, uint32_t v,
                                        const RtlOptions& options = {});

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_RTL_RTL_IMP_ENGINE_H_
