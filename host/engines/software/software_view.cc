// SPDX-License-Identifier: MIT
// The software engine at any view direction: the rays of a ViewRays
// (host/core/view_rays.h), composited in fixed point one row a task. The
// scalar path walks one ray at a time; the AVX2 one (software_view_avx2.cc)
// eight neighbours along u in lanes, the AVX-512 one
// (software_view_avx512.cc) sixteen.
#include <algorithm>
#include <atomic>
#include <climits>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include "host/engines/software/software_internal.h"
#include "host/engines/software/software_shade.h"

namespace vrc::host::software {

namespace {

// The skipping's estimate (ViewRays::EstimateSkip) takes every 16th ray on
// both image axes (a probed ray costs about as much as rendering one: the
// estimate costs under 1 %), and the vector paths look blocks up when its
// steps are at most this fraction of the samples (docs/NUMERICS.md, "At an
// angle").
constexpr uint32_t kSkipProbeStride = 16;
constexpr double kSkipPaysBelow = 0.7;
// A render of fewer samples to composite than this (some 0.2 ms on one
// thread) stays on one: handing half of it to another thread costs more
// than it saves (waking it, its caches cold).
constexpr uint64_t kOneThreadBelow = 50000;

// The voxels read through once, line by line, before the bands, for a
// volume of at most this many bytes whose render steps at least
// kWarmSamplesALine samples a cache line of it (docs/NUMERICS.md, "The
// volume read through first"): the bands' gathers, which start no hardware
// prefetch, then find in the caches what a render in between (another
// volume's, another program's) pushed out; a sequential read does. In
// kWarmParts items ahead of the bands' on the same threads.
constexpr uint64_t kWarmBelowBytes = uint64_t{16} << 20;
constexpr uint64_t kWarmSamplesALine = 8;
constexpr uint32_t kWarmParts = 4;

// Part `part` of kWarmParts of the voxels' bytes (the volume's or its
// bricks'), one load a cache line.
void WarmPart(const uint16_t* vox, uint64_t bytes, uint32_t part) {
  const uint64_t lines = (bytes + 63) / 64;
  const uint64_t a = lines * part / kWarmParts, b = lines * (part + 1) / kWarmParts;
  const unsigned char* base = reinterpret_cast<const unsigned char*>(vox);
  uint32_t sum = 0;
  for (uint64_t i = a; i < b; ++i) sum += base[std::min(i * 64, bytes - 1)];
  asm volatile("" : : "r"(sum));  // the loads are the point: keep them
}

}  // namespace

uint64_t ViewRowScalar(const ViewJob& j, uint32_t row) {
  const ViewGeometry& geo = j.rays->geometry();
  uint64_t count = 0;
  for (uint32_t i = 0; i < geo.width(); ++i) {
    Accum a;
    count += j.rays->Walk(i, row, [&](uint16_t s) {
      j.dp.Sample(a, j.lut[s]);
      return a.a < j.stop;
    });
    j.out->set(i, row, a);
  }
  return count;
}

#if VRC_HAVE_X86
// The volume's cell ranges: those of the last render whose caller passed
// the same params.blocks (which stand for the volume's data, as the blocks
// themselves do: the Python module and `vrc orbit` pass one for many
// renders), while those blocks live; else built for this render alone.
std::shared_ptr<const CellRanges> CellRangesFor(const Volume& vol,
                                                const RenderParams& p) {
  if (!p.blocks || !p.blocks->Fits(vol)) {
    return std::make_shared<const CellRanges>(vol, p.threads);
  }
  static std::mutex mu;
  static std::weak_ptr<const MinMaxBlocks> key;
  static std::shared_ptr<const CellRanges> kept;
  {
    std::lock_guard<std::mutex> lock(mu);
    if (kept && key.lock() == p.blocks && kept->dims == vol.dims()) return kept;
  }
  auto made = std::make_shared<const CellRanges>(vol, p.threads);
  std::lock_guard<std::mutex> lock(mu);
  key = p.blocks;
  kept = made;
  return made;
}

// j's ClearCells from `ranges`: those of the last render of the same
// ranges (kept, above) with the same clear ends of its table, else built.
std::shared_ptr<const ClearCells> ClearCellsFor(
    const std::shared_ptr<const CellRanges>& ranges, const ViewJob& j) {
  static std::mutex mu;
  static std::weak_ptr<const CellRanges> key;
  static int32_t key_lo = 0, key_hi = 0;
  static std::shared_ptr<const ClearCells> kept;
  {
    std::lock_guard<std::mutex> lock(mu);
    if (kept && key.lock() == ranges && key_lo == j.clear_lo && key_hi == j.clear_hi) {
      return kept;
    }
  }
  auto made = std::make_shared<ClearCells>();
  BuildClearCells(*ranges, j, made.get());
  CellRadii(ranges->cx, ranges->cy, ranges->cz, made.get());
  std::lock_guard<std::mutex> lock(mu);
  key = ranges;
  key_lo = j.clear_lo;
  key_hi = j.clear_hi;
  kept = made;
  return made;
}
#endif


RenderResult RenderView(const Volume& vol, const MapTable& map,
                        const RenderParams& p, ViewPath path) {
  const auto start = std::chrono::steady_clock::now();
  const bool mode = p.mode != RenderMode::kComposite;
  // A MIP reads every inside sample: the map's skipping does not apply, and
  // one by value (a block that cannot raise m) cost more than it saved here
  // (the walnut at 30,20: 10.7 ms skipping by the cells' extremes against
  // 8.6 reading all, AVX-512; by 16-voxel blocks, 16.5 against 10.0).
  // Unless its values are wanted: then it skips the blocks that lie in the
  // map's transparent range at the bottom (MinIP: top) of the table
  // (ModeSkipMap), with the composite's leaps, and they are most of a CT's
  // empty space.
  RenderParams q = p;
  std::shared_ptr<const MapTable> skip_map;
  uint32_t clear = 0;  // the values at the bottom (MinIP: top) it skips
  if (mode && p.skip && !p.want_values) skip_map = ModeSkipMap(map, p.mode, &clear);
  if (mode) q.skip = skip_map != nullptr;
  // The table's span and clear ends (LutSpan: a scan of up to the whole
  // table, 256 KB for 16 bits), once.
  ViewJob span;
  LutSpan(map.entries(), &span);
#if VRC_HAVE_X86
  // A composite render that may cut its rays by the cells below (whether it
  // does, the skipping's estimate tells only once the blocks are built) and
  // whose caller keeps no blocks builds both in one pass over the volume
  // and hands the blocks on as if kept (they are this render's alone).
  // The table's clear ends (LutSpan's) are known already: the same pass
  // flags the clear cells (no serial loop over them later).
  std::shared_ptr<const CellRanges> fresh_ranges;
  std::shared_ptr<ClearCells> fresh_clear;
  if (path == ViewPath::kAvx512 && !mode && !p.shaded() && q.skip &&
      !(p.blocks && p.blocks->Fits(vol))) {
    BlocksAndCells both = BuildBlocksAndCells(vol, p.threads, &span);
    q.blocks = std::move(both.blocks);
    fresh_ranges = std::move(both.cells);
    fresh_clear = std::move(both.clear);
  }
#endif
  const ViewSetup view = MakeViewSetup(vol, q.skip && mode ? *skip_map : map, q);
  const ViewGeometry& geo = *view.geo;
  RenderResult res;
  res.engine = "software";
  res.accum = AccumImage(geo.width(), geo.height(), p.datapath.bits);
  ViewJob j;
  j.rays = view.rays.get();
  j.lut = map.entries().data();
  j.lut_lo = span.lut_lo;
  j.lut_hi = span.lut_hi;
  j.clear_lo = span.clear_lo;
  j.clear_hi = span.clear_hi;
  j.dp = p.datapath;
  j.out = &res.accum;
  const EarlyStop stop = StopRule(p);
  j.stop = stop.at;
  res.stats.lossy = stop.lossy;
  ShadeJob shade;
  if (mode || p.shaded()) {
    shade = MakeShadeJob(vol, p);
    j.shade = &shade;
    if (mode && p.want_values) {
      res.values.assign(uint64_t{geo.width()} * geo.height(), 0);
      shade.values = res.values.data();
      shade.values_width = geo.width();
    }
  }
  // Looking a sample's block up costs a vector path about a third of a
  // sample (docs/NUMERICS.md, "Speed"): it looks them up only where the
  // leaps save more, as estimated on a 256th of the rays. Where it does
  // not, it composites the skippable samples too (their opacity is 0: no
  // accumulator changes; they count as visited), and still stops early.
  // The AVX-512 composite stream also cuts every ray to its first and last
  // sample the skipping keeps (TrimRays: a few leaps a ray, sixteen rays at
  // a time) whether or not it looks blocks up. The lookups are judged on the
  // whole rays, so that a render that takes them visits exactly the samples
  // the per-sample rule keeps and one that does not visits all (the two
  // counts the contract allows; the cut ends of the latter count as
  // visited, as if composited clear).
  ViewRays::SkipEstimate estimate;
  bool trimmed = false;  // StreamBand's TrimRays cuts the rays' ends
  if (const ViewSkip* skip = view.rays->skip()) {
    estimate = view.rays->EstimateSkip(kSkipProbeStride);
    trimmed = path == ViewPath::kAvx512;
    // VRC_VIEW_LOOKUPS=always or never overrides the estimate (to
    // cross-check the paths; the images are the same).
    const char* force = std::getenv("VRC_VIEW_LOOKUPS");
    const bool always = force && std::strcmp(force, "always") == 0;
    const bool never = force && std::strcmp(force, "never") == 0;
    if (always || (!never && static_cast<double>(estimate.steps) <=
                                 kSkipPaysBelow * static_cast<double>(estimate.samples))) {
      j.skip = skip;
    }
  }
#if VRC_HAVE_X86
  // Where the blocks are not looked up, the AVX-512 stream cuts each ray's
  // clear ends by these finer cells too (they cost some 3 % of the walnut's
  // render and save a third of what is left after the blocks' cut); shaded
  // too, by the map's clear ends as unshaded (a transparent entry stays so).
  std::shared_ptr<const ClearCells> cells;
  if (path == ViewPath::kAvx512 && !mode && j.skip == nullptr &&
      view.rays->skip() != nullptr && !view.AllEmpty()) {
    // (This render's own cells take their radii here, only where they are
    // used: a render that looks blocks up needs none.)
    if (fresh_clear) {
      CellRadii(fresh_ranges->cx, fresh_ranges->cy, fresh_ranges->cz, fresh_clear.get());
    }
    cells = fresh_clear ? fresh_clear
                        : ClearCellsFor(fresh_ranges ? fresh_ranges : CellRangesFor(vol, p), j);
    j.cells = cells.get();
  }
  // The composite stream reads the volume's bricks where they are kept
  // with the caller's blocks (BricksFor).
  std::shared_ptr<const VolumeBricks> bricks;
  if (path == ViewPath::kAvx512 && !mode && !p.shaded() && !view.AllEmpty()) {
    bricks = BricksFor(vol, p);
    j.bricks = bricks.get();
  }
#endif
#if VRC_HAVE_X86
  // A MIP / MinIP of the picture in the AVX-512 stream looks its cells up on
  // every step (BuildModeCells: only the kept blocks' cells read voxels):
  // the clear blocks and cells, and, once a ray has a sample, the cells that
  // cannot beat its m so far (skipping by value), leaping over each; and it
  // stops at m = 2^r - 1 (MinIP: 0).
  if (mode && path == ViewPath::kAvx512 && view.rays->skip() != nullptr) {
    ViewJob ends = j;  // the skip map's clear ends (LutSpan's, known)
    const bool max = p.mode == RenderMode::kMip;
    ends.clear_lo = max ? static_cast<int32_t>(clear) - 1 : -1;
    ends.clear_hi = max ? INT32_MAX : static_cast<int32_t>(map.size() - clear);
    // On the threads only where many blocks are kept: the walnut keeps 5 %,
    // some 40 us of work, less than handing half of it to another thread.
    const int threads = view.rays->skip()->skipped_fraction() < 0.5 ? p.threads : 1;
    BuildModeCells(vol, *view.rays->skip(), ends, max, threads, &shade.mode_cells,
                   &shade.mode_cnx, &shade.mode_cnxy);
    shade.mode_stop = true;
  }
#endif
  // The samples the bands will step, from the estimate (or, without
  // skipping, every ray at its longest): a small render stays on one thread.
  const uint64_t probed = uint64_t{kSkipProbeStride} * kSkipProbeStride;
  uint64_t work = geo.pixels() * static_cast<uint64_t>(geo.k_hi() - geo.k_lo() + 1);
  if (estimate.rays > 0) {
    work = probed * (j.skip ? (trimmed ? estimate.clipped_steps : estimate.steps)
                            : (trimmed ? estimate.clipped : estimate.samples));
  }
  RenderParams run = p;
  if (work < kOneThreadBelow) run.threads = 1;
  std::atomic<uint64_t> visited{0}, inside{0};
  bool counted = false;  // whether the bands counted the inside samples
  if (!mode && view.AllEmpty()) {
    // Nothing visible: every pixel stays clear.
#if VRC_HAVE_X86
  } else if (path != ViewPath::kScalar) {
    const uint32_t bands = (geo.height() + kViewBandRows - 1) / kViewBandRows;
    // Shading and the modes at an angle: the AVX-512 stream with their
    // kinds (software_view_shade512.h), or the AVX2 lanes.
    const bool wide = path == ViewPath::kAvx512;
    const auto band = j.shade ? (wide ? ViewBandShadeAvx512 : ViewBandShadeAvx2)
                              : (wide ? ViewBandAvx512 : ViewBandAvx2);
    if (!j.shade || wide) {  // these bands count the inside samples as they go
      j.inside = &inside;
      counted = true;
    }
    // The bands from the image's middle out, a run a side (BandSides): the
    // heaviest first, so that the threads end on the light ones at the top
    // and bottom edges and finish together.
    BandSides sides(bands);
    // The volume read through first (WarmPart) where it fits the caches
    // (also where this render has just read it for its blocks: leaving the
    // read out there cost the walnut's fresh render 3 %);
    // VRC_VIEW_WARM=never leaves that out.
    const char* warm_env = std::getenv("VRC_VIEW_WARM");
    const uint16_t* vox = j.bricks ? j.bricks->data() : vol.data();
    const uint64_t bytes =
        j.bricks ? j.bricks->size * sizeof(uint16_t) : vol.size() * sizeof(uint16_t);
    const uint32_t warm = bytes <= kWarmBelowBytes && work >= kWarmSamplesALine * (bytes / 64) &&
                                  !(warm_env && std::strcmp(warm_env, "never") == 0)
                              ? kWarmParts
                              : 0;
    // On one thread, the bands top to bottom instead: each reads much of
    // what the one before it read (at an angle a cache line of voxels spans
    // some 8 to 17 image rows), which is then still in the core's L2.
    const bool one = run.threads == 1;
    ParallelItems(warm + bands, run, [&](uint32_t b) {
      if (b < warm) {
        WarmPart(vox, bytes, b);
      } else {
        visited += band(j, (one ? b - warm : sides.Next()) * kViewBandRows);
      }
    });
#endif
  } else {
    ParallelItems(geo.height(), run,
                  [&](uint32_t row) { visited += ViewRowScalar(j, row); });
  }
  (void)path;
  const uint64_t inside_total = inside;
  view.FillStats(&res.stats, counted ? &inside_total : nullptr);
  res.stats.samples_visited = visited;
  res.stats.seconds = Seconds(start);
  return res;
}

}  // namespace vrc::host::software
