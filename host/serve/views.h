// SPDX-License-Identifier: MIT
// The viewer's views: a render request parsed and checked (through the
// engine registry), its volume and map loaded, and the jobs that render it:
// the picture, the RTL-against-software badge and the render analysis.
#ifndef VRC_HOST_SERVE_VIEWS_H_
#define VRC_HOST_SERVE_VIEWS_H_

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/engines/registry.h"
#include "host/io/image.h"
#include "host/core/map_table.h"
#include "host/core/view.h"
#include "host/core/view_world.h"
#include "host/engines/renderer.h"
#include "host/serve/cache.h"
#include "host/serve/jobs.h"
#include "host/serve/request.h"
#include "host/serve/shading.h"
#include "host/core/volume.h"

namespace vrc::host::serve {

namespace fs = std::filesystem;

// Everything a render request says, checked.
struct ViewRequest {
  std::string volume_rel, volume_path;
  json map_spec;        // checked by BuildMap
  EngineChoice choice;  // engine, quality, bits and rounding
  RenderParams params;  // params.view: the basis of `view` (az, el) if given
  // A view at any angle (docs/DATAPATH.md "Any view direction") instead of `dir`.
  bool has_angles = false;
  double az = 0, el = 0;  // degrees
  // docs/DATAPATH.md "World-space views": "up" (else the volume's default), a named view
  // ("name"), or the page's dragged world frame ("frame", turned into
  // angles az, el 0 and up as the CLI would take them). params.view is set
  // once the volume is there (Prepare), in world space unless !aspect.
  std::optional<Vec3> up;
  std::string name;
  bool has_frame = false;
  // A shaded named view, rendered as the world view of its frame (az, el 0
  // and up, as "frame") with the light's angles about that up: `vrc render
  // --anatomical` turns the voxels to RAS order first, and shading is not
  // symmetric under the turn to the integer (the direction index and the
  // gradient's floor at a flipped axis), so the cli names that world view.
  // name_az, name_el: the named view's own (anatomical) angles.
  bool named_as_world = false;
  double name_az = 0, name_el = 0;
  // What the picture shows, for the page's drag: the world frame (image
  // right, image down, the rays), and a dir picture's turn to its up (the
  // top-level "up", else the volume's default: DATAPATH.md "World-space views" §6).
  WorldFrame frame;
  PictureTurn turn;
  std::optional<Vec3> dir_up;
  std::string bbox_text;
  DisplayOptions display;
  bool aspect = true;
  // docs/DATAPATH.md "A finer step": a sample every `step` voxels (a view
  // only), the map's opacity corrected for it in a composite.
  double step = 1;
  std::string filter = "nearest";
  std::vector<double> background255;
  // docs/DATAPATH.md "Shading": the mode, shading and gradient opacity;
  // params.mode and params.shade are set from it (params.shade once the
  // volume and the view are there).
  ShadeFields shading;
};

// What the views need of the server.
struct ViewContext {
  fs::path root;
  VolumeCache* cache = nullptr;
  std::string temp_dir;  // for the PNG encoder's files
  std::atomic<int64_t>* temp_seq = nullptr;
  int render_threads = 1;
  uint64_t max_gradient_bytes = 0;  // ServerOptions's
};

// A view request parsed and loaded, so that a bad one fails before any job.
struct PreparedView {
  ViewRequest view;
  std::shared_ptr<const Volume> volume;
  std::shared_ptr<const MapTable> map;
};

// Reads the fields of a view from `f` (and no others); throws HttpError.
PreparedView Prepare(const ViewContext& ctx, Fields& f);

// The basis of an axis direction, as docs/DATAPATH.md's view integers: U and V
// along the axes of the image's columns and rows, D along the rays. A render
// of it through params.view equals the render of `dir`, integer for integer.
ViewBasis AxisBasis(Direction dir);
json BasisJson(const ViewBasis& b);

// The view as `vrc render`'s --view, --up and --anatomical options give it
// (the frame the light's angles are in).
ViewChoice CommandView(const ViewRequest& v);

// The `vrc render` options that give the same image (after VOL --map MAP).
json CliArgs(const ViewRequest& v, const std::string& engine);

// The map half of that command, from the request's (checked) map spec for a
// volume of `bits`: "args" (["--map", FILE]); "prepare", the `vrc map preset`
// command that writes FILE when the map is a preset (with --from VOL --window
// LO:HI when windowed); "window" ("LO:HI") when it has one; and when curves
// were edited in the page, "edited" (the components, e.g. "ra") and FILE
// "MAP.vmt": no file on disk holds such a map until the page saves it.
json MapCli(const ViewRequest& v, int bits);

// The jobs: a render (result and PNG), the badge, the analysis of bits
// bits_lo .. bits_hi (result and plot).
void RenderJob(const ViewContext& ctx, Job& job, const PreparedView& pv);
void CompareJob(Job& job, const PreparedView& pv);
void AnalysisJob(const ViewContext& ctx, Job& job, const PreparedView& pv,
                 int bits_lo, int bits_hi);

}  // namespace vrc::host::serve

#endif  // VRC_HOST_SERVE_VIEWS_H_
