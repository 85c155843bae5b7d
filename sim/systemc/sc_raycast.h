// SPDX-License-Identifier: MIT
// An architectural timing model of the ray-casting board (issue 29,
// docs/RAYCAST.md "Modelled frame time"): N pipelines, each the wired core
// (rtl/raycast/vrc_rc_top.sv) in clocks: its rays' beats, one a clock, from
// the generator to F and P, the non-blocking voxel cache (a hit a clock, a
// miss's bursts requested at once, up to 16 cells waiting for their data;
// with shading a sample's 7 cells), the sample stage (and the gradient's),
// the table and the pixel writer; every pipeline's bursts
// go to the one SDRAM through the controller's timing model
// (sim/sdram/sdram_ctrl_model.h: bank and row state, tRCD, tRP, CAS
// latency, bursts of 8, refresh); the pixels go to an output buffer the host
// reads over PCI in DMA bursts while the frame renders. One pipeline reads
// the Verilated core's bursts exactly and takes its clocks (exactly
// unshaded, within 0.2 % shaded), told the controller's refresh phase at
// START (first_refresh_due; tests/systemc/raycast_core_test.cc). The
// earlier model (RcBoardConfig::core false: 8 x 8 tiles of rays stepped
// together, a miss stalling the pipeline as the blocking vrc_rc_cache does)
// stays for comparison.
//
// The model is SystemC: each pipeline and the bus are threads (sc_spawn),
// the shared controller is served in the order of simulated time. What a
// pipeline does (its rays' beats, which cells miss, which bursts a miss
// reads) comes from an RcTileSource, which the host side implements with
// host/core's ray geometry and cache model
// (host/engines/systemc/raycast_timing.h); the model only times it. Run()
// must be called from inside a SystemC thread.
#ifndef VRC_SIM_SYSTEMC_SC_RAYCAST_H_
#define VRC_SIM_SYSTEMC_SC_RAYCAST_H_

#include <cstdint>
#include <vector>

#include "sim/sdram/sdram_ctrl_model.h"

namespace vrc::sim {

// A pipeline's work on a tile, step after step: `run` clocks without a miss
// (samples that hit, leaps, the compositing loop's wait), then, when
// bursts > 0, one sample whose cell misses and reads those bursts.
struct RcOp {
  uint32_t run = 0;
  uint8_t bursts = 0;
  uint32_t addr[8] = {};
};

// What the clocks of a tile's `run`s are made of (for the breakdown).
struct RcTileCounts {
  uint64_t samples = 0, leaps = 0, loop_wait = 0;
  uint32_t pixels = 0;  // the tile's pixels inside the image
};

// The wired core's work (RcBoardConfig::core, rtl/raycast/vrc_rc_top.sv):
// a unit's rays in the generator's order, each as the beats that reach F
// carrying a sample or the ray's end. `gap` is the generator's clocks just
// before the beat whose beats are no sample (outside the box, samples the
// map skips, leaps, the bubble after a skip). A ray that stops (early
// termination, MIP's m at its extreme) goes on past its stopping sample as
// if it had not, its beats marked after_stop, up to its end: the model
// drops them from the clock the stop is seen at F.
struct RcBeat {
  enum Kind : uint8_t { kSample, kEnd };
  Kind kind = kSample;
  bool after_stop = false;
  bool joined = false;   // kEnd on its ray's last sample's own beat: no clock of its own
  uint8_t stops = 0;     // a kSample that stops its ray: 1 at A >= STOP_AT, 2 MIP's m
  uint32_t gap = 0;
  uint32_t x = 0, y = 0, z = 0;  // a sample's cell
};

// What one look-up of a cell gives (the cache's model): the bursts a miss
// reads, in request order, and the lines (0 .. 511: a line of each tag
// part) the cell uses and those its missing bricks refill.
struct RcLookup {
  uint8_t bursts = 0, used = 0;
  uint32_t addr[8] = {};
  uint16_t line[8] = {};      // the used lines
  uint8_t missing = 0;        // bit u: line[u] is refilled
};

class RcTileSource {
 public:
  virtual ~RcTileSource() = default;
  virtual uint32_t tiles() const = 0;
  // Tile t as pipeline `pipe` (whose cache it runs) steps it: replaces *ops.
  virtual RcTileCounts Walk(uint32_t tile, int pipe, std::vector<RcOp>* ops) = 0;
  // The wired core's order (RcBoardConfig::core): unit `unit`'s rays as
  // pipeline `pipe` steps them, replacing *beats.
  virtual RcTileCounts Rays(uint32_t unit, int pipe, std::vector<RcBeat>* beats) {
    (void)unit, (void)pipe, beats->clear();
    return {};
  }
  // The cell of sample beat b through pipeline pipe's cache, when the core
  // looks it up (a stopped ray's samples may never be).
  virtual void Lookup(int pipe, const RcBeat& b, RcLookup* out) {
    (void)pipe, (void)b;
    *out = RcLookup();
  }
};

// What the voxel cache (rtl/raycast/vrc_rc_cache.sv) does over a miss, as
// the board's pipelines are charged for it: the cell of slot `slot` misses;
// its first burst is asked for two clocks on, each next one the clock after
// the last was taken, each written as it returns (rd_valid the clock after
// the controller's data edge); the next cell's slot is returned, three
// clocks after the last data edge. tests/raycast/cache_timing_test.cc holds
// the RTL to it clock for clock.
inline int64_t ServeCacheMiss(SdramCtrlModel& ctrl, int64_t slot, const uint32_t* addr,
                              int bursts) {
  int64_t arrive = slot + 2, data = slot;
  for (int b = 0; b < bursts; ++b) arrive = ctrl.Request(arrive, false, addr[b], &data) + 1;
  return data + 3;
}

struct RcBoardConfig {
  int pipelines = 1;
  // The wired core (default): the source's Rays, one unit after another on
  // each pipeline, through the non-blocking cache (vrc_rc_cache_nb: a hit a
  // clock, a miss of m bricks m + 1 clocks of look-up, its bursts requested
  // at once, up to queue_cells cells waiting for their data and
  // max_in_flight bursts, a cell never refilling a line a waiting one
  // uses), the sample stage, the table and the pixel writer (two clocks a
  // pixel, a pixel with no sample written as zeros). Else the earlier
  // architectural model: the source's Walk tiles, a miss stalling the
  // pipeline as vrc_rc_cache does (ServeCacheMiss).
  bool core = true;
  uint32_t queue_cells = 16, max_in_flight = 15;
  uint32_t flush_clocks = 64;       // the cache's flush at START (2^(3 L - 3) lines)
  // The pixel writer's clocks a pixel: its two words, and with MIP's
  // values (VALUES) the value's third write.
  uint32_t pixel_clocks = 2;
  // The gradient on (shading, SHADE): 7 cells a sample (vrc_rc_cells, each
  // clamped into the volume of dim_last + 1 voxels an axis) and the
  // gradient's pipeline after the value's (23 stages; 0: none); reflect:
  // the reflectance map on, a second SRAM read a sample.
  uint32_t cells_per_sample = 1, gradient_stages = 0;
  uint32_t dim_last[3] = {0, 0, 0};
  bool reflect = false;
  double clock_hz = 100e6;          // the core and the SDRAM (one clock domain)
  int cas_latency = 2;
  double refresh_ns = 7000;
  int64_t first_refresh_due = 0;    // SdramCtrlConfig's (0: as after the power-up)
  uint32_t tile_setup_clocks = 4;   // the ray generator's first beat after start
  // The host reading the image over PCI: DMA bursts of up to burst_words
  // 32-bit words, each setup + words clocks at pci_hz after the host's
  // burst_overhead_s; words_per_pixel 32-bit words a pixel.
  double pci_hz = 100e6 / 3;
  int pci_burst_setup_cycles = 4;
  int pci_burst_words = 64;
  double host_burst_overhead_s = 0;
  int words_per_pixel = 2;
  // Words the host reads after the image's last pixel: MIP's values, two
  // 16-bit values a word (RcDriver::ReadValues: (pixels + 1) / 2).
  uint64_t tail_words = 0;
  std::vector<SdramCommand>* sdram_log = nullptr;  // when set, every SDRAM command
};

struct RcFrameTiming {
  int pipelines = 0;
  double clock_hz = 0;
  uint64_t frame_clocks = 0;     // start to the last pixel read by the host
  uint64_t render_clocks = 0;    // start to the last pipeline done
  double frame_seconds = 0, render_seconds = 0, readback_seconds = 0;
  // Summed over the pipelines, in clocks.
  uint64_t samples = 0, leaps = 0, loop_wait = 0, tile_setup = 0;
  uint64_t miss_stall = 0;       // stalled on the SDRAM (latency, queue, refresh)
  // The wired core: the generator's clocks of beats (samples, the rest),
  // stalled is miss_stall (waiting for the cache), and the cells looked up
  // (with a stopped ray's samples before its stop is seen).
  uint64_t beats = 0, cells = 0, dropped_after_stop = 0;
  uint64_t idle = 0;             // done, waiting for the others
  uint64_t misses = 0, bursts = 0, tiles = 0, pixels = 0;
  uint64_t refresh_held = 0;     // clocks requests were held off by a refresh
  SdramCtrlStats sdram;
  uint64_t bus_words = 0, bus_bursts = 0;
};

// Runs one frame: the tiles of `source`, handed to whichever pipeline is
// free next, then the host's last read. Call from inside a SystemC thread.
RcFrameTiming RunRaycastFrame(const RcBoardConfig& config, RcTileSource& source);

}  // namespace vrc::sim

#endif  // VRC_SIM_SYSTEMC_SC_RAYCAST_H_
