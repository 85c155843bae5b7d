// SPDX-License-Identifier: MIT
// The samples of one ray with what shading does to each (docs/DATAPATH.md
// "Shading"): its value and map entry, its gradient, direction index,
// magnitude index, reflectance entry (Fd, Fs), gradient-opacity factor Fg
// and the shaded entry, in the order a render composites them. What `vrc
// compare` reports of the first sample where a board and the contract part.
#ifndef VRC_HOST_ANALYSIS_SAMPLE_SHADING_H_
#define VRC_HOST_ANALYSIS_SAMPLE_SHADING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "host/core/map_table.h"
#include "host/core/shade.h"
#include "host/core/volume.h"
#include "host/engines/renderer.h"

namespace vrc::host {

struct SampleShade {
  uint32_t index = 0;  // along the ray, as ProbeRay counts (the samples sent)
  uint16_t value = 0;  // the voxel, or at an angle the trilinear value
  Gradient gradient;
  uint32_t dir = 0, mag = 0;            // direction index, magnitude index
  uint32_t fd = 128, fs = 0, fg = 128;  // the tables' entries of those
  uint32_t entry = 0, shaded = 0;       // the map's entry and the shaded one
};

// Every sample of pixel (u, v) that a render of `params` composites, in
// order: along an axis every voxel of the ray in the box; at a view the
// inside samples less those skipping leaves out (params.skip), as the
// render sends them. Throws Error for a pixel outside the render.
std::vector<SampleShade> RayShading(const Volume& vol, const MapTable& map,
                                    const RenderParams& params, uint32_t u, uint32_t v);

// "gradient (7, 13, 29): direction index 9536, magnitude index 32,
// reflectance (Fd, Fs) = (115, 38), Fg 128, shaded entry 0x40cb6600".
std::string SampleShadeText(const SampleShade& s);

}  // namespace vrc::host

#endif  // VRC_HOST_ANALYSIS_SAMPLE_SHADING_H_
