// SPDX-License-Identifier: MIT
// What a user asks of shading and of the render's mode (docs/DATAPATH.md
// "Shading"), as the command line, the Python module and the viewer spell
// it: --shade, --light AZ,EL, --material ka,kd,ks,p, --two-sided,
// --gradient-opacity PRESET|FILE.csv, --mode; checked without the volume,
// then made the ShadeSetup a render takes once the volume and its view are
// known. One place, so that every front end refuses the same values with
// the same message.
#ifndef VRC_HOST_CORE_SHADE_OPTIONS_H_
#define VRC_HOST_CORE_SHADE_OPTIONS_H_

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/core/shade.h"
#include "host/core/view_world.h"
#include "host/core/volume.h"

namespace vrc::host {

// The options as given (text, as the command line has them; empty: not
// given).
struct ShadeText {
  bool shade = false;            // --shade
  std::string light;             // --light AZ,EL
  std::string material;          // --material ka,kd,ks,p
  bool two_sided = false;        // --two-sided
  std::string gradient_opacity;  // --gradient-opacity PRESET or FILE.csv
  std::string mode;              // --mode composite|mip|minip (empty: composite)
  double ert_threshold = 0;      // --ert-threshold (refused with mip/minip)
};

// The options checked: what they ask for, before the volume is read.
struct ShadeRequest {
  bool shade = false;
  std::optional<std::array<double, 2>> light;  // AZ, EL; empty: a headlight
  Material material;
  bool two_sided = false;
  std::string gradient_opacity = "none";  // the preset's name or the file
  std::vector<uint8_t> fg;                // 256 entries; empty: off
  RenderMode mode = RenderMode::kComposite;
  // Whether a render of this request shades (a ShadeSetup is needed).
  bool active() const { return shade || !fg.empty(); }
};

// Checks the options. Throws UsageError naming the option and the value
// (--light not two finite numbers; --material not four finite numbers or
// out of range; --light, --material or --two-sided without --shade; an
// unknown --gradient-opacity preset; --mode other than composite, mip,
// minip; --shade, --gradient-opacity or --ert-threshold with mip/minip) and
// Error naming the file, line and value for a bad gradient-opacity CSV.
ShadeRequest ParseShadeRequest(const ShadeText& t);

// --light AZ,EL: two finite numbers (degrees). Throws UsageError naming `option`.
std::array<double, 2> ParseLight(const std::string& s, const std::string& option = "--light");
// --material ka,kd,ks,p: ka, kd, ks in 0 .. 1, p in 1 .. 128.
Material ParseMaterial(const std::string& s, const std::string& option = "--material");
std::string MaterialText(const Material& m);  // "0.2,0.7,0.3,20"

// The gradient-opacity presets (docs/CLI.md "Shading"), each 256 factors
// Fg (0 .. 128) indexed by the magnitude index M:
//   none    off: every Fg 128 (GradientOpacityTable gives an empty table)
//   edges   Fg = min(128, 4 M): transparent where flat, opaque from M = 32
//   strong  Fg = 0 below M = 16, then min(128, 2 (M - 16)): only strong
//           edges, opaque from M = 80
//   soft    Fg = min(128, 64 + 2 M): flat regions at half opacity, opaque
//           from M = 32
const std::vector<std::string>& GradientOpacityPresets();
// The table of a preset (empty for "none"); throws UsageError naming
// `option` for an unknown name.
std::vector<uint8_t> GradientOpacityPreset(const std::string& name,
                                           const std::string& option = "--gradient-opacity");
// A CSV of `M,factor` rows, every M 0 .. 255 once, each factor 0 .. 1
// (Fg = floor(128 factor + 0.5)); blank lines, lines starting with '#' and
// a first line "M,factor" are skipped. Throws Error "FILE:LINE: FIELD
// VALUE: WHY" (a missing or repeated M, a factor outside 0 .. 1 or not a
// number, a row of another shape, a file that cannot be read).
std::vector<uint8_t> LoadGradientOpacityCsv(const std::string& path);
// A value of --gradient-opacity: a file when it ends in .csv (any case),
// else a preset. Empty for "none". Throws UsageError for an unknown preset
// and for a CSV LoadGradientOpacityCsv refuses or cannot read: "OPTION:
// FILE:LINE: FIELD VALUE: WHY" (docs/DATAPATH.md "Bad input": exit 2).
std::vector<uint8_t> GradientOpacityTable(const std::string& value,
                                          const std::string& option = "--gradient-opacity");

// The unit world direction towards a light at AZ, EL about `up`: minus the
// rays' direction d of FrameFromAngles(az, el, up) ("The reflectance map").
std::array<double, 3> LightFromAngles(double az, double el, const Vec3& up,
                                      const std::string& option = "--light");

// The ShadeSetup of a request for a render of `vol` at the view `req` asked
// for (ResolveView's; kNone: a --dir render) with the up `up` (--up; empty:
// the view's own: DefaultUp for angles and --dir, superior for a named
// view, -V for --basis). `aspect` false is --no-aspect. Null when the
// request does not shade. The light of --light is in the frame the view's
// angles are in: a named view's (RAS) turned into the voxel axes, else the
// voxel axes; the spacing is the picture's (the volume's; 1, 1, 1 for
// --basis and --no-aspect).
std::shared_ptr<const ShadeSetup> MakeShadeSetup(const ShadeRequest& r, const Volume& vol,
                                                 const ViewChoice& req, bool aspect);

// Whether an engine's core has a shading stage (docs/DATAPATH.md "Shading",
// "Bad input"): the software engine (and maximum), the improved core of
// the rtl and SystemC engines and the rtl engine's ray-casting core (the
// engine registry's CoreInfo::shades); not
// the rtl engine's 1998 single core nor its interleaved one, nor the
// SystemC 1998 board. (The engines refuse it themselves; this is for a sweep, which
// leaves such cases out before any runs.)
bool EngineShades(const std::string& engine, const std::string& core);
// Whether an engine renders `mode`: every engine renders every mode (the
// SystemC improved board has MIP and MinIP itself; on the 1998 cores the
// host reduces each ray to its m and the board composites it).
bool EngineHasMode(const std::string& engine, RenderMode mode);

// Refuses (UsageError naming the option and, for shading, --core
// improved) a request that `engine`'s `core` cannot render.
void CheckEngineFits(const ShadeRequest& r, const std::string& engine, const std::string& core);

// The shading fields of a render's JSON (`vrc render --json`, the Python
// module's stats): "mode"; "shade" (bool); "light" (null unshaded, else
// {"headlight", "az", "el" (null for a headlight), "direction": the unit
// world vector towards the light, `viewer` for a headlight}); "material"
// (null unshaded, else {"ka", "kd", "ks", "p"}); "two_sided";
// "gradient_opacity" (the preset's name or the file; "none": off).
void AddShadeJson(const ShadeRequest& r, const ShadeSetup* setup,
                  const std::array<double, 3>& viewer, nlohmann::json& j);

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_SHADE_OPTIONS_H_
