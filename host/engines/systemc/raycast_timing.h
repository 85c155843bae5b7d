// SPDX-License-Identifier: MIT
// The ray-casting board's modelled frame time (issue 29, docs/RAYCAST.md
// "Modelled frame time"): a view of a volume rendered on the SystemC timing
// model of sim/systemc/sc_raycast.h, its work taken from host/core: the rays
// of ViewGeometry in the wired core's order and beats (WalkCoreRay: strips
// of two columns, the generator's skips and leaps over empty 8^3 blocks as
// ViewSkip::Skip marks them), early termination at the contract's A = ONE
// (StopRule) and MIP's stop, every looked-up cell through its pipeline's
// voxel cache (VoxelCacheModel) at the brick layout of volume_layout.h, the
// SDRAM, the image read over PCI with BusTiming's figures, and the volume's
// upload.
#ifndef VRC_HOST_ENGINES_SYSTEMC_RAYCAST_TIMING_H_
#define VRC_HOST_ENGINES_SYSTEMC_RAYCAST_TIMING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "host/core/map_table.h"
#include "host/core/volume.h"
#include "host/driver/bus_timing.h"
#include "host/engines/renderer.h"

namespace vrc::sim {
struct SdramCommand;
}

namespace vrc::host {

// The clock of the ray-casting pipeline that `make fpga` reaches
// (scripts/fpga_raycast.sh, docs/FPGA.md "The ray-casting pipeline"): the
// whole pipeline's best seed when it fits a part, else the slower of its two
// halves (each at its best seed), since they meet only at one register.
// Read from the report of the last `make fpga`: $VRC_FPGA_REPORT, else
// $FPGA_OUT/raycast/report.json, else build/fpga/raycast/report.json under
// the current folder and under the source tree. When none has both halves
// (or the whole), the figure measured and documented in docs/FPGA.md:
// kRaycastFmaxDocumentedHz. `source` says which, for the output.
struct RaycastClock {
  double hz = 0;
  std::string source;
};
// The front end (ray generator and occupancy map) on the HX8K at seed 1,
// the best of seeds 1, 2, 3 (36.81, 36.26, 36.66 MHz); the back end with
// 8-bit voxels places at 37.30 to 38.10 MHz.
inline constexpr double kRaycastFmaxDocumentedHz = 36.81e6;
RaycastClock RaycastFpgaClock();
// The same from a report's text (report.json); `path` names it in
// `source`. hz is 0 when the report lacks either half or does not parse.
RaycastClock RaycastClockFromReport(const std::string& json_text, const std::string& path);

struct RaycastBoardOptions {
  int pipelines = 1;
  // The wired core (default, vrc_rc_top.sv): each pipeline steps its rays
  // one after another in strips of `strip` columns (a strip to a free
  // pipeline), through the non-blocking cache (vrc_rc_cache_nb), leaping
  // over skippable 8^3 blocks (two beats a block) and stopping rays as the
  // RTL does. blocking_tiles: the earlier model, rays of a `tile` x `tile`
  // tile stepped together, a miss stalling the pipeline (vrc_rc_cache),
  // a leap of ViewSkip a clock, the compositing loop's wait.
  bool blocking_tiles = false;
  uint32_t strip = 2;
  // The core's clock, which is also the SDRAM's. 100 MHz by default (the
  // clock the ray-interleaved core meets on the HX8K); `vrc bench` and the
  // systemc engine's raycast board run at RaycastFpgaClock() instead.
  double clock_hz = 100e6;
  int cas_latency = 2;
  double refresh_ns = 7000;  // the controller's RefreshPs
  // The clock from the frame's start at which the controller's first
  // refresh falls due, 1 .. REFI (its counter runs from the SDRAM's
  // power-up, so a board's phase at START is its own); 0: REFI + 1, as if
  // the power-up had just ended.
  int64_t first_refresh_due = 0;
  uint32_t tile = 8;         // blocking_tiles: rays of t x t stepped together
  int cache_log2 = 3;        // 2^(3 L) lines: L = 3 is the 512-line cache
  // blocking_tiles: a ray's next sample enters the compositing loop no
  // sooner than this many clocks after its last (the interleaved core keeps 16 rays in flight at
  // 100 MHz): a step of the tile with fewer samples waits out the rest.
  uint32_t loop_clocks = 16;
  uint32_t tile_setup_clocks = 4;
  BusTiming bus = BusTiming::Improved1998();  // PCI and the host's burst setup
  int words_per_pixel = 2;   // 64 bits a pixel, as the improved board's image
  bool per_pixel_samples = false;  // fill RaycastFrame::pixel_samples
  // When set, every SDRAM command of the frame (sim/sdram/sdram_ctrl_model.h).
  std::vector<sim::SdramCommand>* sdram_log = nullptr;
};

struct RaycastFrame {
  int pipelines = 0;
  double clock_hz = 0;
  uint32_t width = 0, height = 0, tiles = 0;
  uint64_t samples_inside = 0;    // ViewGeometry::SamplesInside (brute force)
  uint64_t samples = 0, leaps = 0;  // composited samples, leaps of skipping
  uint64_t render_clocks = 0, frame_clocks = 0;
  double render_seconds = 0, frame_seconds = 0;
  // Clocks summed over the pipelines: stepping (samples, leaps), the
  // compositing loop's wait, tile setup, stalled on misses, idle at the end.
  uint64_t busy_samples = 0, busy_leaps = 0, loop_wait = 0, tile_setup = 0;
  uint64_t miss_stall = 0, idle = 0;
  uint64_t refresh_held = 0;  // of miss_stall: requests held off by a refresh
  uint64_t cells_missed = 0, bursts = 0, bricks_read = 0;
  uint64_t cells = 0;  // the wired core: cells looked up (a stopped ray's too, until seen)
  uint64_t refreshes = 0, row_hits = 0, row_misses = 0;
  double sdram_words_per_clock = 0;  // of the render's clocks
  double reads_per_voxel = 0;        // bursts / bricks read at all
  double readback_seconds = 0;       // the host's DMA reads of the image (overlapped)
  uint64_t bus_words = 0;
  double upload_seconds = 0;         // the volume, once (bus or SDRAM, the slower)
  double upload_bus_seconds = 0, upload_sdram_seconds = 0;
  double map_upload_seconds = 0;     // the occupancy map, per map table
  std::vector<uint32_t> pixel_samples;  // per pixel, when asked for
};

// Models one frame of params.view (required) of vol through map.
// params.skip and params.datapath as the software engine takes them; ERT
// as StopRule gives it. Throws UsageError for a volume the SDRAM cannot hold.
RaycastFrame ModelRaycastFrame(const Volume& vol, const MapTable& map,
                               const RenderParams& params, const RaycastBoardOptions& options);

// The table of `vrc bench`'s raycast rows: frames/s of 1, 2 and 4 pipelines
// for each scene and view, beside VolumePro 500 and the 1998 boards.
std::string RaycastFrameLine(const std::string& scene, const std::string& view,
                             const RaycastFrame& f);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_SYSTEMC_RAYCAST_TIMING_H_
