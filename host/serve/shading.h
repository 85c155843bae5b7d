// SPDX-License-Identifier: MIT
// The viewer's shading fields (docs/SERVE.md, docs/DATAPATH.md "Shading"):
// mode, shade, light, material, two_sided and gradient_opacity of a view
// request, read as JSON, spelled as `vrc render`'s options and checked by
// the command line's own parser (host/core/shade_options.h), so that the
// page is refused what the command refuses and its `cli` line renders the
// same picture.
#ifndef VRC_HOST_SERVE_SHADING_H_
#define VRC_HOST_SERVE_SHADING_H_

#include <filesystem>
#include <memory>
#include <string>

#include "host/core/shade_options.h"
#include "host/core/volume.h"
#include "host/engines/registry.h"
#include "host/serve/request.h"

namespace vrc::host::serve {

struct ShadeFields {
  // As `vrc render` spells them (in the root; a CSV relative to it).
  ShadeText text;
  // Checked by ParseShadeRequest, a CSV read from under the root.
  ShadeRequest request;
  // Whether any field was given (an unshaded composite request has none).
  bool given = false;
};

// Reads the shading fields of `f` (and no others); throws HttpError naming
// the field and its value.
ShadeFields ParseShadeFields(const std::filesystem::path& root, Fields& f);

// Refuses (400 naming shade or gradient_opacity) a request that shades on
// an engine whose core has no shading stage.
void CheckShadingEngine(const ShadeFields& s, const EngineChoice& choice);

// What /api/info says of shading: "modes", "gradient_opacity_presets",
// "material" (the default ka, kd, ks, p).
json ShadingInfo();

// The `vrc render` options of the fields: --mode (not composite), --shade,
// --light, --material, --two-sided, --gradient-opacity.
json ShadeCliArgs(const ShadeFields& s);

}  // namespace vrc::host::serve

#endif  // VRC_HOST_SERVE_SHADING_H_
