// SPDX-License-Identifier: MIT
// What `vrc render` and `vrc orbit` share: the engine request, the volume's
// map and box, skipping, threads and the picture's finish and scale, each
// registered as an option and turned into the layers' types in one place.
#ifndef VRC_HOST_CLI_RENDER_ARGS_H_
#define VRC_HOST_CLI_RENDER_ARGS_H_

#include <CLI/CLI.hpp>
#include <array>
#include <optional>
#include <string>

#include "host/core/shade_options.h"
#include "host/core/view_world.h"
#include "host/core/volume.h"

#include "host/engines/registry.h"
#include "host/io/image.h"

namespace vrc::cli {

struct RenderArgs {
  std::string volume, map, engine = "software", quality, rounding = "trunc";
  std::string dir = "+z", bbox, output, accum_out, trace, center, background;
  std::string finish = "over", filter = "nearest";
  std::string board;  // deprecated spelling of the systemc core
  std::string trace_window, fault;
  std::string view, basis;  // any view direction: AZ,EL or nine Q16 integers
  std::string up, spacing;  // --up, --spacing (docs/DATAPATH.md "World-space views")
  bool dir_given = false;
  bool inject = false;
  bool checked = false;
  long long seed = -1;
  std::string core;  // empty: the engine's first
  int bits = 0;
  int threads = 0;
  double scale = 1, ert_threshold = 0;
  bool scale_given = false;  // --scale on the command line
  int size = 0;              // --size: the picture's longer side
  bool size_given = false;
  long long max_pixels = 16LL << 20;  // the viewer's cap too
  bool no_skip = false, json = false, strict = false;
  bool anatomical = false, no_aspect = false;
  double step = 1;  // --step (with --view)
  // docs/DATAPATH.md "Shading": --shade, --light, --material, --two-sided,
  // --gradient-opacity, --mode (render: also --values-out).
  host::ShadeText shading;  // its ert_threshold: ShadeRequestOf's copy of the above
  std::string values_out;
};

// VOLUME, --map, --anatomical, --spacing.
void AddVolumeOptions(CLI::App* c, RenderArgs* a);
// --up (docs/DATAPATH.md "World-space views").
void AddUpOption(CLI::App* c, RenderArgs* a);
// --step (docs/DATAPATH.md "A finer step").
void AddStepOption(CLI::App* c, RenderArgs* a);

// --spacing X,Y,Z (nullopt when not given); throws UsageError naming it.
std::optional<std::array<float, 3>> ParseSpacing(const std::string& s);
// The volume of the options: read, checked to have an orientation when
// `req` is a named view (before --anatomical turns it), turned to RAS with
// --anatomical, its spacing replaced by --spacing.
host::Volume LoadRenderVolume(const RenderArgs& a, const host::ViewChoice& req);
// How a --dir picture is turned (DATAPATH.md "World-space views" §6): to --up's, or an
// oriented volume's superior, at the top; none otherwise.
host::PictureTurn DirTurn(const RenderArgs& a, const host::Volume& vol,
                          host::Direction dir);
// --engine, --core, --board, --quality, --bits, --rounding, --strict,
// --checked.
void AddEngineOptions(CLI::App* c, RenderArgs* a);
// --bbox, --no-skip, --ert-threshold, --threads.
void AddSamplingOptions(CLI::App* c, RenderArgs* a);
// --scale, --size, --max-pixels, --filter, --background, --finish.
void AddPictureOptions(CLI::App* c, RenderArgs* a);

// --shade, --light, --material, --two-sided, --gradient-opacity, --mode.
void AddShadeOptions(CLI::App* c, host::ShadeText* t);
// The shading options checked (host/core/shade_options.h), --ert-threshold
// with them; throws UsageError naming the option (Error for a bad CSV).
host::ShadeRequest ShadeRequestOf(const RenderArgs& a);
// Refuses (UsageError naming the option and --core improved) a shaded
// request on an engine whose core has no shading stage.
void CheckShadeEngine(const host::ShadeRequest& r, const host::EngineChoice& choice);

// The engine request of the options (checked by the registry).
host::EngineRequest Request(const RenderArgs& a);
// --ert-threshold's range; throws Error naming it.
void CheckErtThreshold(const RenderArgs& a);
// The picture's options, but for what needs the volume (--center, the
// aspect stretch, the scale without --scale: FitPicture); throws Error
// naming the option.
host::DisplayOptions ParseDisplay(const RenderArgs& a);

// The longer side a picture has at least without --scale or --size.
inline constexpr uint32_t kDefaultPictureSide = 512;
// The picture's scale d->scale for a render of width x height pixels, once
// d's aspect stretch is known: --scale as given; --size N, the longer side
// exactly N pixels; neither, the least whole factor that makes the longer
// side at least kDefaultPictureSide (1 for a render that big already), and
// no larger than --max-pixels lets the picture be. A whole factor, so that
// with the nearest filter every ray is a block of the same k x k pixels
// (a scale of 512 / 41 would make some rays 12 pixels wide, some 13).
// The accumulators (--accum-out) stay one pixel a ray whatever the scale.
void FitPicture(const RenderArgs& a, uint32_t width, uint32_t height,
                host::DisplayOptions* d);

}  // namespace vrc::cli

#endif  // VRC_HOST_CLI_RENDER_ARGS_H_
