// SPDX-License-Identifier: MIT
#include "host/engines/systemc/raycast_timing.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "host/core/datapath.h"
#include "host/core/error.h"
#include "host/core/shade.h"
#include "host/core/view_rays.h"
#include "host/core/volume_layout.h"
#include "host/core/voxel_cache.h"
#include "host/engines/systemc/systemc_engine.h"
#include "sim/sdram/sdram_ctrl_model.h"
#include "sim/systemc/sc_raycast.h"

namespace vrc::host {
namespace {

// The tiles of a view as the pipelines step them: host/core's rays, skipping
// and early termination, each pipeline's cell through its own cache.
class ViewTiles : public sim::RcTileSource {
 public:
  ViewTiles(const Volume& vol, const MapTable& map, const RenderParams& p,
            const ViewSetup& view, const BrickLayout& layout, const RaycastBoardOptions& o)
      : vol_(vol), lut_(map.entries().data()), dp_(p.datapath), stop_(StopRule(p).at),
        geo_(*view.geo), skip_(view.rays->skip()), t_(o.tile), loop_(o.loop_clocks),
        tiles_x_((geo_.width() + t_ - 1) / t_), tiles_y_((geo_.height() + t_ - 1) / t_),
        core_(!o.blocking_tiles), strip_(std::max(1u, o.strip)),
        mode_(p.mode), extreme_(p.mode == RenderMode::kMinip ? 0 : (1u << vol.bits()) - 1),
        shade_(p.mode == RenderMode::kComposite && p.shaded()),
        base_(layout.base), read_(layout.words() / kBurstWords, false) {
    for (int i = 0; i < std::max(1, o.pipelines); ++i) {
      caches_.emplace_back(layout, o.cache_log2, o.cache_log2, o.cache_log2);
    }
    if (o.per_pixel_samples) pixel_samples_.assign(uint64_t{geo_.width()} * geo_.height(), 0);
    if (shade_) tables_ = MakeShadeTables(*p.shade, ViewerDirection(p));
  }

  // The entry the datapath takes at p: the table's, shaded with the gradient on.
  uint32_t Entry(const Q16Point& p, uint16_t v) const {
    if (!shade_) return lut_[v];
    const Gradient g = SampleGradient(vol_, p[0], p[1], p[2]);
    const uint16_t r = tables_.reflect[DirectionIndex(g)];
    return ShadeEntry(lut_[v], r >> 8, r & 0xff, tables_.fg[MagnitudeIndex(g, vol_.bits())],
                      dp_.rounding);
  }

  uint32_t tiles() const override {
    return core_ ? (geo_.width() + strip_ - 1) / strip_ : tiles_x_ * tiles_y_;
  }

  // The wired core's order: strip `unit` of strip_ columns, top row to
  // bottom, each row's pixels left to right; each ray whole.
  sim::RcTileCounts Rays(uint32_t unit, int, std::vector<sim::RcBeat>* beats) override {
    beats->clear();
    sim::RcTileCounts k;
    const uint32_t i0 = unit * strip_, i1 = std::min(geo_.width(), i0 + strip_);
    for (uint32_t j = 0; j < geo_.height(); ++j) {
      for (uint32_t i = i0; i < i1; ++i) {
        ++k.pixels;
        Accum a;
        bool stopped = false;
        uint32_t composited = 0;
        k.leaps += WalkCoreRay(
            geo_, skip_, i, j,
            [&](uint32_t gap, const Q16Point& p) {
              sim::RcBeat b;
              b.gap = gap;
              b.after_stop = stopped;
              const CacheCell c = CellOf(p);
              b.x = c.x;
              b.y = c.y;
              b.z = c.z;
              if (!stopped) {
                ++composited;
                const uint16_t v = TrilinearFast(vol_.data(), vol_.dims(), p);
                if (mode_ != RenderMode::kComposite) {
                  if (v == extreme_) b.stops = 2;
                } else {
                  dp_.Sample(a, Entry(p, v));
                  if (a.a >= stop_) b.stops = 1;
                }
                stopped = b.stops != 0;
              }
              beats->push_back(b);
            },
            [&](uint32_t gap, bool joined) {
              sim::RcBeat b;
              b.kind = sim::RcBeat::kEnd;
              b.gap = gap;
              b.joined = joined;
              b.after_stop = stopped;
              beats->push_back(b);
            });
        k.samples += composited;
        if (!pixel_samples_.empty()) pixel_samples_[uint64_t{j} * geo_.width() + i] = composited;
      }
    }
    return k;
  }

  void Lookup(int pipe, const sim::RcBeat& b, sim::RcLookup* out) override {
    VoxelCacheModel::Lines lines;
    fetched_.clear();
    caches_[pipe].Access({b.x, b.y, b.z}, &fetched_, &lines);
    out->bursts = static_cast<uint8_t>(fetched_.size());
    std::copy(fetched_.begin(), fetched_.end(), out->addr);
    out->used = lines.used;
    out->missing = lines.missing;
    std::copy(lines.line, lines.line + 8, out->line);
    CountRead();
  }

  sim::RcTileCounts Walk(uint32_t tile, int pipe, std::vector<sim::RcOp>* ops) override {
    ops->clear();
    const uint32_t ti = (tile % tiles_x_) * t_, tj = (tile / tiles_x_) * t_;
    VoxelCacheModel& cache = caches_[pipe];
    sim::RcTileCounts k;
    for (uint32_t r = 0; r < t_ * t_; ++r) {
      if (ti + r % t_ < geo_.width() && tj + r / t_ < geo_.height()) ++k.pixels;
    }
    acc_.assign(size_t{t_} * t_, Accum());
    uint32_t run = 0;
    int64_t step = INT64_MIN;
    uint32_t step_events = 0;
    bool step_sampled = false;
    // A step of fewer samples than the compositing loop's depth waits.
    const auto end_step = [&] {
      if (step_sampled && step_events < loop_) {
        run += loop_ - step_events;
        k.loop_wait += loop_ - step_events;
      }
      step_events = 0;
      step_sampled = false;
    };
    const auto at_step = [&](int64_t s) {
      if (s != step) {
        end_step();
        step = s;
      }
      ++step_events;
    };
    WalkTile(
        geo_, skip_, t_, ti, tj,
        [&](uint32_t r, int64_t s, const Q16Point& p) {
          at_step(s);
          step_sampled = true;
          ++k.samples;
          fetched_.clear();
          if (cache.Access(CellOf(p), &fetched_)) {
            ++run;
          } else {
            sim::RcOp op;
            op.run = run;
            op.bursts = static_cast<uint8_t>(fetched_.size());
            std::copy(fetched_.begin(), fetched_.end(), op.addr);
            CountRead();
            ops->push_back(op);
            run = 0;
          }
          if (!pixel_samples_.empty()) {
            ++pixel_samples_[uint64_t{tj + r / t_} * geo_.width() + ti + r % t_];
          }
          Accum& a = acc_[r];
          dp_.Sample(a, lut_[TrilinearFast(vol_.data(), vol_.dims(), p)]);
          return a.a < stop_;
        },
        [&](uint32_t, int64_t s, uint32_t) {
          at_step(s);
          ++k.leaps;
          ++run;
        });
    end_step();
    if (run) {
      sim::RcOp op;
      op.run = run;
      ops->push_back(op);
    }
    return k;
  }

  std::vector<uint32_t>& pixel_samples() { return pixel_samples_; }
  // The bricks of fetched_ read at all.
  void CountRead() {
    for (uint32_t a : fetched_) {
      const uint64_t b = (a - base_) / kBurstWords;
      if (!read_[b]) {
        read_[b] = true;
        ++bricks_read_;
      }
    }
  }
  uint64_t bricks_read() const { return bricks_read_; }

 private:
  const Volume& vol_;
  const uint32_t* lut_;
  Datapath dp_;
  uint32_t stop_;
  const ViewGeometry& geo_;
  const ViewSkip* skip_;
  uint32_t t_, loop_, tiles_x_, tiles_y_;
  bool core_;
  uint32_t strip_;
  RenderMode mode_;
  uint32_t extreme_;  // MIP's m that stops a ray (MinIP: 0)
  bool shade_;        // the gradient on: the shaded entries (ShadeEntry)
  ShadeTables tables_;
  std::vector<VoxelCacheModel> caches_;
  std::vector<uint32_t> fetched_;
  std::vector<Accum> acc_;
  std::vector<uint32_t> pixel_samples_;
  uint32_t base_;
  std::vector<bool> read_;  // a brick a bit: read at all
  uint64_t bricks_read_ = 0;
};

// 32-bit words over PCI in DMA bursts, each after the host's setup.
double DmaSeconds(const BusTiming& bus, uint64_t words) {
  const uint64_t max = static_cast<uint64_t>(std::max(1, bus.pci.max_burst_words));
  const uint64_t full = words / max, rest = words % max;
  double s = static_cast<double>(full) * (bus.host.burst_overhead_s + bus.pci.BurstSeconds(max));
  if (rest) s += bus.host.burst_overhead_s + bus.pci.BurstSeconds(rest);
  return s;
}

}  // namespace

RaycastFrame ModelRaycastFrame(const Volume& vol, const MapTable& map,
                               const RenderParams& params, const RaycastBoardOptions& o) {
  if (!params.view) throw UsageError("raycast model: a view (--view AZ,EL) is required");
  RenderParams p = Validate(vol, map, params);
  const BrickLayout layout = MakeBrickLayout(vol.dims(), 0);
  // MIP and MinIP skip by the mode's map, as the core's frame does
  // (PlanRcFrame): none with the values.
  std::shared_ptr<const MapTable> skip_map;
  if (p.mode != RenderMode::kComposite) {
    if (p.skip && !p.want_values) skip_map = ModeSkipMap(map, p.mode);
    p.skip = skip_map != nullptr;
  }
  const ViewSetup view = MakeViewSetup(vol, skip_map ? *skip_map : map, p);
  ViewTiles tiles(vol, map, p, view, layout, o);

  sim::RcBoardConfig c;
  c.pipelines = std::max(1, o.pipelines);
  c.core = !o.blocking_tiles;
  c.clock_hz = o.clock_hz;
  c.cas_latency = o.cas_latency;
  c.refresh_ns = o.refresh_ns;
  c.first_refresh_due = o.first_refresh_due;
  // MIP's values: the writer's third word a pixel (vrc_rc_top WrValue).
  // and the host reads them after the image, two a word.
  if (p.mode != RenderMode::kComposite && p.want_values) {
    c.pixel_clocks = 3;
    c.tail_words = (view.geo->pixels() + 1) / 2;
  }
  // Shading: the gradient's 7 cells a sample and its 23 stages; the
  // reflectance map's second table read.
  if (p.mode == RenderMode::kComposite && p.shaded()) {
    c.cells_per_sample = 7;
    c.gradient_stages = 23;
    c.reflect = p.shade->shade;
  }
  for (int a = 0; a < 3; ++a) c.dim_last[a] = vol.dim(a) - 1;
  c.tile_setup_clocks = o.tile_setup_clocks;
  c.pci_hz = o.bus.pci.clock_hz;
  c.pci_burst_setup_cycles = o.bus.pci.burst_setup_cycles;
  c.pci_burst_words = o.bus.pci.max_burst_words;
  c.host_burst_overhead_s = o.bus.host.burst_overhead_s;
  c.words_per_pixel = o.words_per_pixel;
  c.sdram_log = o.sdram_log;
  sim::RcFrameTiming t;
  RunInSystemc([&] { t = sim::RunRaycastFrame(c, tiles); });

  RaycastFrame f;
  f.pipelines = t.pipelines;
  f.clock_hz = t.clock_hz;
  f.width = view.geo->width();
  f.height = view.geo->height();
  f.tiles = tiles.tiles();
  f.samples_inside = view.geo->SamplesInside();
  f.samples = t.samples;
  f.leaps = t.leaps;
  f.render_clocks = t.render_clocks;
  f.frame_clocks = t.frame_clocks;
  f.render_seconds = t.render_seconds;
  f.frame_seconds = t.frame_seconds;
  f.busy_samples = t.samples;
  // The wired core: the generator's other beats (leaps, outside the box,
  // skipped samples, a stopped ray's, bubbles).
  f.busy_leaps = c.core ? t.beats - t.samples : t.leaps;
  f.cells = t.cells;
  f.loop_wait = t.loop_wait;
  f.tile_setup = t.tile_setup;
  f.miss_stall = t.miss_stall;
  f.idle = t.idle;
  f.refresh_held = t.refresh_held;
  f.cells_missed = t.misses;
  f.bursts = t.bursts;
  f.bricks_read = tiles.bricks_read();
  f.reads_per_voxel =
      f.bricks_read ? static_cast<double>(f.bursts) / static_cast<double>(f.bricks_read) : 0;
  f.refreshes = t.sdram.refreshes;
  f.row_hits = t.sdram.row_hits;
  f.row_misses = t.sdram.idle_bank + t.sdram.row_conflicts;
  f.sdram_words_per_clock =
      t.render_clocks ? 8.0 * static_cast<double>(t.bursts) / static_cast<double>(t.render_clocks)
                      : 0;
  f.readback_seconds = t.readback_seconds;
  f.bus_words = t.bus_words;
  f.pixel_samples = std::move(tiles.pixel_samples());

  // The volume's upload, once: two voxels a 32-bit bus word in DMA bursts,
  // written into the SDRAM a burst of 8 words at a time through the
  // controller (a FIFO between: the slower of the two sets the time).
  const uint64_t words = layout.words();
  f.upload_bus_seconds = DmaSeconds(o.bus, (words + 1) / 2);
  sim::SdramCtrlConfig sc;
  sc.timing.tck_ns = 1e9 / o.clock_hz;
  sc.cas_latency = o.cas_latency;
  sc.refresh_ns = o.refresh_ns;
  sim::SdramCtrlModel ctrl(sc);
  int64_t arrive = 0, last = 0;
  for (uint64_t w = 0; w < words; w += kBurstWords) {
    arrive = ctrl.Request(arrive, true, static_cast<uint32_t>(layout.base + w), &last) + 1;
  }
  f.upload_sdram_seconds = static_cast<double>(last + 1) / o.clock_hz;
  f.upload_seconds = std::max(f.upload_bus_seconds, f.upload_sdram_seconds);
  if (const ViewSkip* skip = view.rays->skip()) {
    uint32_t most = std::max({skip->blocks()[0], skip->blocks()[1], skip->blocks()[2]});
    int ob = 4;
    while (ob < 6 && (1u << ob) < most) ++ob;
    f.map_upload_seconds = DmaSeconds(o.bus, (OccupancyWords(*skip, ob).size() + 1) / 2);
  }
  return f;
}

std::string RaycastFrameLine(const std::string& scene, const std::string& view,
                             const RaycastFrame& f) {
  const double all = static_cast<double>(f.render_clocks) * f.pipelines;
  const auto pc = [all](uint64_t v) { return all > 0 ? 100.0 * static_cast<double>(v) / all : 0; };
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%-12s %-6s %d pipe%s  %7.2f ms  %6.1f frames/s  stepping %4.1f %%  loop wait "
                "%4.1f %%  misses %4.1f %% (refresh %.2f %%)  idle %4.1f %%  SDRAM %.3f words/clock  "
                "reads/voxel %.2f  bus read %.2f ms",
                scene.c_str(), view.c_str(), f.pipelines, f.pipelines == 1 ? " " : "s",
                1e3 * f.frame_seconds, f.frame_seconds > 0 ? 1.0 / f.frame_seconds : 0,
                pc(f.busy_samples + f.busy_leaps + f.tile_setup), pc(f.loop_wait),
                pc(f.miss_stall), pc(f.refresh_held), pc(f.idle), f.sdram_words_per_clock,
                f.reads_per_voxel, 1e3 * f.readback_seconds);
  return buf;
}

RaycastClock RaycastClockFromReport(const std::string& text, const std::string& path) {
  RaycastClock c;
  c.source = path;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("builds") || !j["builds"].is_array()) {
    return c;
  }
  // Each design's best seed, on whichever part placed it.
  double best[3] = {0, 0, 0};  // whole, back, front
  std::string part[3];
  for (const nlohmann::json& b : j["builds"]) {
    if (!b.is_object() || !b.contains("design") || !b.contains("seeds") ||
        !b["design"].is_string() || !b["seeds"].is_array()) {
      continue;
    }
    const std::string d = b["design"];
    const int k = d == "whole" ? 0 : d == "back" ? 1 : d == "front" ? 2 : -1;
    if (k < 0) continue;
    for (const nlohmann::json& s : b["seeds"]) {
      if (!s.is_object() || !s.contains("fmax_mhz") || !s["fmax_mhz"].is_number()) continue;
      const double mhz = s["fmax_mhz"];
      if (mhz > best[k]) {
        best[k] = mhz;
        part[k] = b.value("device", b.value("part", std::string("?")));
      }
    }
  }
  char buf[256];
  if (best[0] > 0) {
    c.hz = best[0] * 1e6;
    std::snprintf(buf, sizeof buf, "%s: the whole pipeline on the %s", path.c_str(),
                  part[0].c_str());
  } else if (best[1] > 0 && best[2] > 0) {
    const int slow = best[1] < best[2] ? 1 : 2;
    c.hz = best[slow] * 1e6;
    std::snprintf(buf, sizeof buf,
                  "%s: the slower half, the %s end on the %s (back %.2f, front %.2f MHz)",
                  path.c_str(), slow == 1 ? "back" : "front", part[slow].c_str(), best[1],
                  best[2]);
  } else {
    return c;
  }
  c.source = buf;
  return c;
}

RaycastClock RaycastFpgaClock() {
  std::vector<std::string> paths;
  if (const char* r = std::getenv("VRC_FPGA_REPORT")) paths.push_back(r);
  if (const char* o = std::getenv("FPGA_OUT")) paths.push_back(std::string(o) + "/raycast/report.json");
  paths.push_back("build/fpga/raycast/report.json");
#ifdef VRC_SOURCE_DIR
  paths.push_back(std::string(VRC_SOURCE_DIR) + "/build/fpga/raycast/report.json");
#endif
  for (const std::string& p : paths) {
    std::ifstream in(p);
    if (!in) continue;
    std::ostringstream text;
    text << in.rdbuf();
    const RaycastClock c = RaycastClockFromReport(text.str(), p);
    if (c.hz > 0) return c;
  }
  RaycastClock c;
  c.hz = kRaycastFmaxDocumentedHz;
  c.source = "docs/FPGA.md, measured (no make fpga report with both halves found): the front "
             "end on the iCE40HX8K, the slower half";
  return c;
}

}  // namespace vrc::host
