// SPDX-License-Identifier: MIT
// World-space views (docs/DATAPATH.md "World-space views"): a view given as angles, an up
// direction and a named anatomical view, turned into the nine Q16 integers
// of "Any view direction" (and the extent vectors a non-cubic volume needs)
// so that the picture has square pixels in world units at every angle.
#ifndef VRC_HOST_CORE_VIEW_WORLD_H_
#define VRC_HOST_CORE_VIEW_WORLD_H_

#include <array>
#include <optional>
#include <string>

#include "host/core/geometry.h"
#include "host/core/map_table.h"
#include "host/core/view.h"
#include "host/core/volume.h"

namespace vrc::host {

class Volume;

using Vec3 = std::array<double, 3>;

// An orthonormal, right-handed world basis: u image right, v image down,
// d the rays' direction.
struct WorldFrame {
  Vec3 u{}, v{}, d{};
};

// §1: the world basis of azimuth `az`, elevation `el` (degrees) about the up
// vector `up` (any non-zero length). Throws Error naming `option` when an
// angle is not finite or up has no length.
WorldFrame FrameFromAngles(double az, double el, const Vec3& up,
                           const std::string& option = "--view");

// §2, §3: the nine integers (and, when the spacings differ and `aspect`,
// or the step is not 1, the extent vectors) of a world basis on a volume of
// `spacing`, a sample every `step` voxels along the rays (§2, "A finer
// step"). Throws Error naming `option` when a spacing is not a finite
// positive number or the spacings' ratio is above 64, and naming --step
// when the step is out of range (CheckStep).
ViewBasis VoxelBasis(const WorldFrame& f, const std::array<float, 3>& spacing,
                     bool aspect, const std::string& option = "--view", double step = 1);

// The finest step --step takes: a sample every 1/16 voxel.
constexpr double kMinStep = 1.0 / 16;
// Throws UsageError naming `option` and the value unless kMinStep <= step
// <= 1.
void CheckStep(double step, const std::string& option = "--step");

// The map a composite render at `step` reads (docs/DATAPATH.md, "A finer
// step"): each entry's opacity a (0..128) made a' = floor(128 (1 - (1 -
// a/128)^step) + 1/2), in double precision, so that a slab lets as much
// through as at a step of one voxel; its colour as it was. `map` itself at
// step 1.
MapTable StepOpacityMap(const MapTable& map, double step);

// The up of a volume when none is given: superior for an oriented volume
// (in the frame of its voxel axes), else (0, -1, 0).
Vec3 DefaultUp(const Volume& v);

// "+x" .. "-z" or "X,Y,Z" (finite, not all zero). Throws Error naming
// `option` and the value.
Vec3 ParseUp(const std::string& s, const std::string& option = "--up");

// A world (RAS) frame in the frame of a volume's voxel axes: component a
// of each vector is its dot product with voxel axis a's unit direction
// (the identity for a volume turned to RAS by --anatomical).
WorldFrame InVoxelAxes(const WorldFrame& ras, const Orientation& o);

// A right-handed orthonormal frame `f` (the viewer's dragged view) as the
// angles that give it: az with el 0 about up = -f.v, so that
// FrameFromAngles(*az, 0, *up) is f to the rounding of double precision.
// The frame is first made orthonormal (d, then u, then v = d x u); false
// when a vector has no length, u is parallel to d, or f is left-handed.
bool AnglesOfFrame(const WorldFrame& f, double* az, Vec3* up);

// The angles of a named view (anterior, posterior, left, right, superior,
// inferior; up +z): false for any other name.
bool NamedViewAngles(const std::string& name, double* az, double* el);

// What --view, --basis and --up asked for, checked without the volume.
struct ViewChoice {
  enum class Kind { kNone, kAngles, kNamed, kBasis };
  Kind kind = Kind::kNone;
  double az = 0, el = 0;
  std::string text;       // --view's or --basis's value
  ViewBasis basis;        // kBasis
  std::optional<Vec3> up;  // --up
  std::string up_text;
  double step = 1;  // --step: a sample every `step` voxels (with --view only)
};

// Parses --view (AZ,EL or a name), --basis (empty where a command has none)
// and --up (empty: none); each of --view and --basis excludes the other and
// a --dir the user gave. A named view needs `anatomical`; --up goes with
// neither a named view nor --basis. Throws Error naming the option.
ViewChoice ParseViewRequest(const std::string& view, const std::string& basis,
                             const std::string& up, bool dir_given,
                             const std::string& dir, bool anatomical);

// Throws UsageError naming --step when r.step is out of range (CheckStep),
// or is not 1 without a view or with --basis (ResolveView checks it too).
void CheckStepRequest(const ViewChoice& r);

// The basis of a request on a volume (nullopt: no view, the --dir render).
// `aspect` false (--no-aspect): voxel space. Throws Error naming the option
// when a named view meets a volume with no orientation.
std::optional<ViewBasis> ResolveView(const ViewChoice& r, const Volume& vol,
                                     bool aspect);

// §6: how a --dir picture is turned for an up: transpose first (columns
// become rows), then mirror columns and/or rows.
struct PictureTurn {
  bool transpose = false, flip_x = false, flip_y = false;
  bool identity() const { return !transpose && !flip_x && !flip_y; }
};
// The turn of the --dir `dir` picture that shows `up` at the top and
// v x d to the right. Throws Error naming `option` when up is parallel to
// the direction.
PictureTurn TurnForUp(Direction dir, const Vec3& up,
                      const std::string& option = "--up");

// The turn of a --dir picture of `vol`: to `up` when given, else for an
// oriented volume superior at the top (anterior when the rays run nearest
// superior), else none. Throws UsageError naming `option` when up is
// parallel to the direction.
PictureTurn DirPictureTurn(const Volume& vol, Direction dir,
                           const std::optional<Vec3>& up,
                           const std::string& option = "--up");

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_VIEW_WORLD_H_
