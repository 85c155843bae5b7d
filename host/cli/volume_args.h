// SPDX-License-Identifier: MIT
// What the commands that render (render, sheet, analyze, compare) share about
// the volume they open: the map (a --map file, or one fitted to the data when
// it is left out) and spacing-true picture proportions.
#ifndef VRC_HOST_CLI_VOLUME_ARGS_H_
#define VRC_HOST_CLI_VOLUME_ARGS_H_

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "host/core/auto_map.h"
#include "host/core/geometry.h"
#include "host/core/map_table.h"
#include "host/core/shade.h"
#include "host/core/value_mapping.h"
#include "host/core/view.h"
#include "host/core/volume.h"

namespace vrc::cli {

struct ChosenMap {
  host::MapTable map;
  bool automatic = false;  // no --map: gray over host::AutoWindow
  host::Window window;     // automatic only
  host::ValueMapping values;  // the volume's file values of the stored
  std::string path;        // --map's file, if any
};

// The --map file (checked against the volume's bits), or, when `map_path` is
// empty, host::AutoMap of the volume with one line on stderr saying which
// window was chosen.
// With `mode` mip or minip the automatic map is host::MakeOpaqueForMip's.
ChosenMap LoadMapOrAuto(const std::string& map_path, const host::Volume& vol,
                        const std::string& volume_name,
                        host::RenderMode mode = host::RenderMode::kComposite);
// {"map": PATH or "auto", "window": [LO, HI] (stored) or null,
// "window_values": [LO, HI] (the file's values), "window_method": ...}
// merged into `j`.
void AddMapJson(const ChosenMap& m, nlohmann::json& j);

// The stretch of the picture's two axes that makes it spacing-true for view
// `dir`: the finer of the u and v spacings keeps one pixel a voxel and the
// other grows by the ratio (41 x 41 with spacings 1 and 4: x1 and x4).
// Throws Error when the ratio is beyond 64 (suggesting --no-aspect).
void AspectStretch(const host::Volume& v, host::Direction dir, double* sx,
                   double* sy);

// --view / --basis: host/core/view.h.
using host::ParseViewOptions;

}  // namespace vrc::cli

#endif  // VRC_HOST_CLI_VOLUME_ARGS_H_
