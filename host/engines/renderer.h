// SPDX-License-Identifier: MIT
// One interface for every engine (the paper's CRender with CSoftRender and
// CHardRender): the fixed-point software engine, the double-precision
// "maximum" one, the Verilated RTL board, and whatever comes after.
#ifndef VRC_HOST_ENGINES_RENDERER_H_
#define VRC_HOST_ENGINES_RENDERER_H_

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "host/core/accum_image.h"
#include "host/core/datapath.h"
#include "host/core/empty_space.h"
#include "host/core/geometry.h"
#include "host/core/gradient_volume.h"
#include "host/core/map_table.h"
#include "host/core/shade.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/volume.h"

namespace vrc::host {

struct RenderParams {
  Direction dir;             // one of the six, unless `view`
  // Any view direction (docs/DATAPATH.md): when set, the rays of this basis
  // instead of `dir`'s, the image the box's extent in the view.
  std::optional<ViewBasis> view;
  BBox bbox;                 // empty() means the whole volume
  Datapath datapath;         // bits and rounding (ignored by maximum)
  bool skip = true;          // exact skipping; false is brute force
  double ert_threshold = 0;  // lossy early termination at A >= x*ONE; 0 = off
  int threads = 0;           // 0: all cores
  // Called now and then with the fraction done (0..1); may be empty.
  std::function<void(double)> progress;
  // The volume's min-max blocks for empty-space skipping, built once by a
  // caller that renders one volume many times; null: built per render.
  std::shared_ptr<const MinMaxBlocks> blocks;
  // docs/DATAPATH.md "Shading": composite, or per-ray MIP / MinIP.
  RenderMode mode = RenderMode::kComposite;
  // MIP / MinIP: whether RenderResult::values is wanted (--values-out).
  // Without it the software engine may, skipping, leave out the blocks whose
  // values all lie in the map's transparent range at the bottom (MinIP: top)
  // of the table, which cannot change the picture (DATAPATH "MIP and
  // MinIP"); `values` is then empty.
  bool want_values = true;
  // Shading and gradient opacity; null (or !active()): off.
  std::shared_ptr<const ShadeSetup> shade;
  // The volume's voxel gradients for a shaded render, built once by a caller
  // that renders one volume many times (as `blocks`); null: built per render.
  std::shared_ptr<const GradientVolume> gradients;
  // Whether the render shades or weighs opacity by the gradient.
  bool shaded() const { return shade && shade->active(); }
  // A view along an axis (AsAxisView) is rendered by the --dir path of the
  // software and maximum engines (RenderAlongAxis); false: by the general
  // view path, as any other view (the tests and `vrc bench` compare them).
  bool axis_views = true;
};

// The unit world direction towards the viewer of params' rays (minus the
// axis for --dir; -normalize(spacing * D) for a view): the reflectance
// map's V (docs/DATAPATH.md "The reflectance map").
std::array<double, 3> ViewerDirection(const RenderParams& params);

class Renderer {
 public:
  virtual ~Renderer() = default;
  virtual std::string name() const = 0;
  // Whether this engine composites in fixed point (and so gives accum).
  virtual bool fixed_point() const { return true; }
  // Throws Error for what the engine cannot honour (bits it was not built for).
  virtual RenderResult Render(const Volume& vol, const MapTable& map,
                              const RenderParams& params) = 0;
};

// The software engines. "software": the bit-exact fixed-point one;
// "maximum": double precision, the reference of every error figure.
std::unique_ptr<Renderer> MakeSoftwareRenderer();
std::unique_ptr<Renderer> MakeMaximumRenderer();
// The instruction set the "software" engine runs in this process ("scalar",
// "avx2", "avx512"): the best the CPU has, or what VRC_SOFTWARE_ISA asks for
// when the CPU has it (VRC_SOFTWARE_SCALAR=1: scalar). Fixed at first use.
const char* SoftwareIsaName();
// Whether this CPU (and build) can run `isa` ("scalar", "avx2", "avx512").
bool CpuHasIsa(const std::string& isa);

// Checks params against the volume and map (bits range, bbox inside, map
// bits equal to the volume's) and fills an empty bbox with the whole volume.
// MIP and MinIP with shading, gradient opacity or an --ert-threshold are
// refused with a UsageError (docs/DATAPATH.md "MIP and MinIP").
RenderParams Validate(const Volume& vol, const MapTable& map,
                      const RenderParams& params);

// Where a ray stops early (docs/DATAPATH.md): exactly at A = ONE when skipping,
// at the lossy threshold when one is given (the lower of the two), never
// otherwise. The one rule of every engine.
struct EarlyStop {
  uint32_t at = 0;       // fixed point: A >= at stops (ONE + 1: never)
  double opacity = 2.0;  // maximum: A >= opacity stops (2: never)
  bool lossy = false;    // a threshold below 1
  // Whether a fixed-point ray can stop at all (A never exceeds ONE).
  bool checks() const { return opacity <= 1.0; }
};
EarlyStop StopRule(const RenderParams& params);

// The map a MIP / MinIP view skips by when its values are not wanted
// (p.want_values false; shared by the software and
// RTL engines; docs/DATAPATH.md "MIP and MinIP"): transparent for
// the values 0 .. T where `map` is transparent at each of 0 .. T (MinIP: S ..
// the top where it is at each of S .. the top), visible elsewhere. A sample
// there cannot change the picture: if the ray's extreme lies there, its
// entry is transparent and the ray ends cleared, whatever the value; else
// the extreme is a sample outside it. False (nothing to skip) when the
// map's first (MinIP: last) entry is visible. *clear (when given): the values
// from the bottom (MinIP: the top) whose entries are transparent. The map
// depends on those alone: the last one made is kept for the next render
// (building 65536 entries cost a MIP of the walnut some 4 %).
std::shared_ptr<const MapTable> ModeSkipMap(const MapTable& map, RenderMode mode,
                                            uint32_t* clear = nullptr);

// The blocks a render skips with: the caller's (params.blocks, when they fit
// the volume) or built for this render; both null when params.skip is off.
struct Skipping {
  std::shared_ptr<const MinMaxBlocks> blocks;
  std::unique_ptr<EmptySpace> empty;
  // True when skipping leaves nothing of the volume to render.
  bool AllEmpty() const { return empty && empty->AllEmpty(); }
};
Skipping MakeSkipping(const Volume& vol, const MapTable& map,
                      const RenderParams& params);

// What a render of params.view needs, built once: the image and sample
// points, the skipping (null parts when params.skip is off) and the rays'
// samples. Throws Error for a view the box cannot make (no pixel, an image
// side above kMaxViewExtent) before anything large is allocated.
struct ViewSetup {
  std::unique_ptr<ViewGeometry> geo;
  Skipping skipping;
  // Shared with the next render whose caller passes the same params.blocks
  // when the same blocks are empty (the map's visible entries are alike
  // there): a pure function of those flags, kept while the blocks live.
  std::shared_ptr<const ViewSkip> skip;
  std::unique_ptr<ViewRays> rays;
  // True when skipping leaves nothing of the volume to render.
  bool AllEmpty() const { return skipping.AllEmpty(); }
  // The statistics every view render reports: view, u_lo, v_lo and
  // samples_total (the samples inside: `*inside` when given, an engine
  // that counted them while rendering, else counted here).
  void FillStats(RenderStats* stats, const uint64_t* inside = nullptr) const;
};
ViewSetup MakeViewSetup(const Volume& vol, const MapTable& map,
                        const RenderParams& params);

// A view along an axis (AsAxisView(*params.view), params.axis_views on) by
// an engine's --dir path: `render_dir` renders the params it is given (the
// view's --dir direction, the same box, no view) and its image is turned
// into the view's (docs/DATAPATH.md: the samples are the voxels of the --dir
// rays, in the same order, so every accumulator is the general path's), with
// the statistics of a view render. None when the view is not along an axis
// (then the engine renders it as any view). Throws what ViewGeometry throws.
std::optional<RenderResult> RenderAlongAxis(
    const Volume& vol, const RenderParams& params,
    const std::function<RenderResult(const RenderParams&)>& render_dir);

// Where a --dir render writes the accumulators of its pixel (x, y) when it
// renders a view along an axis straight into the view's image (the turn
// applied as it writes, no pass over the image after): element 4 (base +
// x sx + y sy) of an image `width` x `height`. Given only where that is a
// one-to-one map of the --dir face onto the view's image.
struct AxisTurn {
  uint32_t width = 0, height = 0;
  int64_t base = 0, sx = 1, sy = 0;
};

// As above, for an engine that writes its fixed-point image turned: when
// `turn` is not null, render_dir must return the view's accumulator image
// as AxisTurn says (RenderResult::values, a MIP's, still the --dir face's:
// turned here); when null (a box the view's image does not cover one to
// one), its own --dir image.
std::optional<RenderResult> RenderAlongAxis(
    const Volume& vol, const RenderParams& params,
    const std::function<RenderResult(const RenderParams&, const AxisTurn* turn)>& render_dir);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_RENDERER_H_
