// SPDX-License-Identifier: MIT
// One frame of the ray-casting core (rtl/raycast/vrc_rc_top.sv, issue 29,
// docs/RAYCAST.md "The core wired") through its driver (host/driver/rc_driver.h),
// on whatever board the driver's device reaches: the Verilated board of the
// rtl engine (host/engines/rtl/rtl_rc_engine.h) or the SystemC/TLM board of
// the systemc engine (host/engines/systemc/systemc_rc_engine.h). What the
// core refuses is refused here before any word reaches a board; the frame's
// uploads (the volume when the board does not hold it, the table and the
// occupancy map when they changed), then the frame itself: its registers,
// START, WAIT, the image, SAMPLES.
#ifndef VRC_HOST_ENGINES_HARDWARE_RC_RENDER_H_
#define VRC_HOST_ENGINES_HARDWARE_RC_RENDER_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "host/core/geometry.h"
#include "host/core/map_table.h"
#include "host/core/shade.h"
#include "host/core/volume.h"
#include "host/driver/rc_driver.h"
#include "host/engines/renderer.h"

namespace vrc::host {

// The core renders views only: a --dir render becomes the view of its axis
// basis (DirBasis) over the same box. Its samples are the --dir render's, in
// the same order, integer for integer (docs/DATAPATH.md "Views along an
// axis": every sample point of such a view is a voxel, and the box's inside
// test keeps exactly the box's voxels); its image is the box's extent, which
// FinishRcRender places in the --dir image's whole face. `params` validated.
RenderParams RcParams(const RenderParams& params);

// Throws UsageError, naming the option, for what the core cannot render: a
// volume the SDRAM or the occupancy map cannot hold. `params` validated
// (Validate: the contract's own checks), a --dir or a view.
void CheckRcRender(const Volume& vol, const RenderParams& params);

// A fingerprint of the volume's voxels and dims (FNV-1a), so that a kept
// board's SDRAM is known to hold this volume.
uint64_t VolumeFingerprint(const Volume& vol);

// Everything a frame needs, computed before any board is touched (an image
// larger than the SRAM is refused here, UsageError).
struct RcPlan {
  ViewSetup view;             // the view the core renders (RcParams)
  RcFrame frame;
  std::vector<uint16_t> occ;  // the occupancy map's words (all 0: --no-skip)
  ShadeTables tables;         // the reflectance map and the gradient-opacity table
  RcModes modes;              // shading, MIP / MinIP, the values
  bool lossy = false;         // the stop is below A = ONE (--ert-threshold)
  // A --dir render: its whole face and the box's place in it, where the
  // view's image goes (view pixel (i, j) is --dir pixel (u0 + i, v0 + j):
  // DirBasis's U and V are +65536 on the face's own column and row axes).
  std::optional<RayGeometry> face;
};
// `params` validated (a --dir or a view) and checked (CheckRcRender); `map` checked.
RcPlan PlanRcFrame(const Volume& vol, const MapTable& map, const RenderParams& params);

// The pixel (*u, *v) of the view the core rendered as the render's own: for
// a --dir, its place in the whole face.
void RcImagePixel(const RcPlan& plan, uint32_t* u, uint32_t* v);
// The render's pixel (*u, *v) as the pixel of the view the core renders;
// false (nothing changed) when a --dir pixel lies outside the box's
// footprint, its ray without a sample. `params` validated.
bool RcViewPixel(const Volume& vol, const RenderParams& params, uint32_t* u, uint32_t* v);

// The uploads the frame needs, then `frame_start()` (when given), then the
// frame. *fingerprint is the volume the board holds (0: none), updated.
// Fills res->accum (and res->values with --values-out), samples_visited (SAMPLES), cycles (the board's clocks
// from the frame's first register to its last read), bus_writes, bus_reads,
// bus_bytes (the frame's), upload_writes and upload_bytes (the uploads').
void RenderRcOnBoard(RcDriver& drv, const Volume& vol, const MapTable& map, const RcPlan& plan,
                     int bits, uint64_t* fingerprint, RenderResult* res,
                     const std::function<void()>& frame_start = {});

// The render's result from the frame's (RenderRcOnBoard): the statistics
// of a view (ViewSetup::FillStats) and lossy; for a --dir, the view's image
// (accum, and the values of MIP / MinIP) placed in the whole face with every
// pixel outside the box cleared (accumulators and values 0, as the software
// --dir render leaves them), and a --dir render's statistics (no view, u_lo
// and v_lo 0; samples_total the box's voxels either way).
void FinishRcRender(const RcPlan& plan, RenderResult* res);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_HARDWARE_RC_RENDER_H_
