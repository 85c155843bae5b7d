// SPDX-License-Identifier: MIT
// The software engine's shaded and MIP renders (docs/DATAPATH.md "Shading",
// "MIP and MinIP"), one ray at a time, along an axis and at any angle.
//
// Composite shaded: each sample's value looks up its entry as before; a
// visible entry goes through the shading stage (ShadeStage: the reflectance
// map at the gradient's direction index, the gradient-opacity table at its
// magnitude index) and then through the datapath unchanged. The gradient is
// the voxel's along an axis and the contract's trilinear of the corners'
// voxel gradients at an angle, both read from a GradientVolume. Skipping by
// the map's opacity and the stop at A = ONE stay exact.
//
// MIP / MinIP: each ray keeps the largest (smallest) sample value m and
// ends as one sample of m's entry on a cleared ray. Skipping is by value: a
// block (at an angle, with its + neighbours) whose values cannot beat m is
// left out, and a ray stops once m is 2^r - 1 (MinIP: 0). Of the picture
// alone along an axis, so is a block of ModeSkipMap's map (the map's
// transparent bottom, MinIP top), as in the vector rows.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <vector>

#include "host/engines/software/software_internal.h"

namespace vrc::host::software {

uint64_t ShadedAxisRow(const ShadedJob& j, const RayGeometry& g, uint32_t v,
                       std::vector<SampleRun>& runs) {
  const int64_t step = g.Step();
  const uint16_t* vox = j.vol->data();
  uint64_t count = 0;
  for (uint32_t ug = g.u0 / kLanes * kLanes; ug < g.u1; ug += kLanes) {
    if (j.empty) {
      j.empty->RayRuns(g, ug, v, &runs);
    } else {
      runs.assign(1, SampleRun{0, g.samples_per_ray()});
    }
    for (uint32_t u = std::max(ug, g.u0); u < std::min(ug + kLanes, g.u1); ++u) {
      const int64_t first = g.FirstSample(u, v);
      Accum a;
      for (const SampleRun& r : runs) {
        int64_t at = first + step * static_cast<int64_t>(r.begin);
        uint32_t i = r.begin;
        for (; i < r.end && a.a < j.stop; ++i, at += step) {
          ShadedSample(j, a, j.lut[vox[at]], [&] { return j.grad->At(static_cast<uint64_t>(at)); });
        }
        count += i - r.begin;
        if (a.a >= j.stop) break;
      }
      j.out->set(u, v, a);
    }
  }
  return count;
}

uint64_t MipAxisRow(const ShadedJob& j, const RayGeometry& g, uint32_t v) {
  const uint16_t* vox = j.vol->data();
  const int ka = g.dir.axis, ua = g.dir.u_axis(), va = g.dir.v_axis();
  // The ray's blocks along k, in visiting order.
  const uint32_t kb0 = g.k0 / kBlockEdge, kb1 = (g.k1 - 1) / kBlockEdge;
  const uint32_t nblocks = kb1 - kb0 + 1;
  uint64_t count = 0;
  for (uint32_t u = g.u0; u < g.u1; ++u) {
    MipRay ray;
    ray.max = j.mode == RenderMode::kMip;
    std::array<uint32_t, 3> b{};
    b[ua] = u / kBlockEdge;
    b[va] = v / kBlockEdge;
    const int64_t base = int64_t{u} * g.su + int64_t{v} * g.sv;
    for (uint32_t n = 0; n < nblocks && !(j.skip && ray.Done(j.top)); ++n) {
      const uint32_t kb = g.dir.negative ? kb1 - n : kb0 + n;
      if (j.blocks) {
        b[ka] = kb;
        const uint64_t i = j.blocks->Index(b[0], b[1], b[2]);
        // The picture alone: a block of the map's transparent bottom
        // (MinIP: top) cannot make the ray anything but cleared.
        if (j.empty && j.empty->Empty(i)) continue;
        if (ray.CannotChange(j.blocks->min(i), j.blocks->max(i))) continue;
      }
      const int64_t lo = std::max(g.k0, kb * kBlockEdge);
      const int64_t hi = std::min(g.k1, (kb + 1) * kBlockEdge);  // [lo, hi)
      const int64_t dk = g.dir.negative ? -1 : 1;
      for (int64_t k = g.dir.negative ? hi - 1 : lo; k >= lo && k < hi; k += dk) {
        ray.Take(vox[base + k * g.sk]);
        ++count;
        if (j.skip && ray.Done(j.top)) break;
      }
    }
    j.out->set(u, v, ray.Result(j.dp, j.lut));
    if (j.values) (*j.values)[uint64_t{v} * g.width + u] = static_cast<uint16_t>(ray.m);
  }
  return count;
}

uint64_t ShadedViewRow(const ShadedJob& j, const ViewRays& rays, uint32_t row) {
  const uint32_t width = rays.geometry().width();
  uint64_t count = 0;
  for (uint32_t i = 0; i < width; ++i) {
    Accum a;
    count += rays.WalkPoints(i, row, [&](uint16_t s, const Q16Point& p) {
      ShadedSample(j, a, j.lut[s], [&] { return j.grad->Sample(p); });
      return a.a < j.stop;
    });
    j.out->set(i, row, a);
  }
  return count;
}

uint64_t MipViewRow(const ShadedJob& j, const ViewGeometry& geo, uint32_t row) {
  const Volume& vol = *j.vol;
  const Q16Vec& d = geo.basis().d;
  uint64_t count = 0;
  for (uint32_t i = 0; i < geo.width(); ++i) {
    MipRay ray;
    ray.max = j.mode == RenderMode::kMip;
    int64_t k0 = 0, k1 = -1;
    if (geo.RayRange(i, row, &k0, &k1)) {
      Q16Point p = geo.Point(i, row, k0);
      for (int64_t k = k0; k <= k1; ++k, p[0] += d[0], p[1] += d[1], p[2] += d[2]) {
        if (j.bounds) {
          const uint64_t b = j.bounds->Block(p);
          if (ray.CannotChange(j.bounds->min(b), j.bounds->max(b))) continue;
        }
        ray.Take(TrilinearFast(vol.data(), vol.dims(), p));
        ++count;
        if (j.skip && ray.Done(j.top)) break;
      }
    }
    j.out->set(i, row, ray.Result(j.dp, j.lut));
    (*j.values)[uint64_t{row} * geo.width() + i] = static_cast<uint16_t>(ray.m);
  }
  return count;
}

namespace {

// The blocks MIP skips by: the caller's, or built for this render.
std::shared_ptr<const MinMaxBlocks> MipBlocks(const Volume& vol, const RenderParams& p) {
  if (!p.skip) return nullptr;
  if (p.blocks && p.blocks->Fits(vol)) return p.blocks;
  return std::make_shared<MinMaxBlocks>(vol, p.threads);
}

std::shared_ptr<const GradientVolume> Gradients(const Volume& vol, const RenderParams& p) {
  if (p.gradients && p.gradients->Fits(vol)) return p.gradients;
  return std::make_shared<GradientVolume>(vol, p.threads);
}

}  // namespace

RenderResult RenderShaded(const Volume& vol, const MapTable& map, const RenderParams& p) {
  const auto start = std::chrono::steady_clock::now();
  RenderResult res;
  res.engine = "software";
  ShadedJob j;
  j.vol = &vol;
  j.lut = map.entries().data();
  j.dp = p.datapath;
  j.mode = p.mode;
  j.skip = p.skip;
  j.top = vol.max_value();
  j.out = &res.accum;
  std::atomic<uint64_t> visited{0};
  if (p.mode != RenderMode::kComposite) {
    const std::shared_ptr<const MinMaxBlocks> blocks = MipBlocks(vol, p);
    if (p.view) {
      RenderParams q = p;
      q.skip = false;  // the opacity's skipping does not apply
      const ViewSetup view = MakeViewSetup(vol, map, q);
      const ViewGeometry& geo = *view.geo;
      std::unique_ptr<NeighbourBounds> bounds;
      if (blocks) bounds = std::make_unique<NeighbourBounds>(*blocks);
      j.bounds = bounds.get();
      res.accum = AccumImage(geo.width(), geo.height(), p.datapath.bits);
      res.values.assign(uint64_t{geo.width()} * geo.height(), 0);
      j.values = &res.values;
      ParallelItems(geo.height(), p, [&](uint32_t row) { visited += MipViewRow(j, geo, row); });
      view.FillStats(&res.stats);
    } else {
      const RayGeometry g(vol, p.dir, p.bbox);
      j.blocks = blocks.get();
      res.accum = AccumImage(g.width, g.height, p.datapath.bits);
      // The picture alone: the blocks of ModeSkipMap's map are left out too
      // (as the vector rows do), and m is not known, so no values.
      std::shared_ptr<const MapTable> mode_map;
      if (blocks && !p.want_values) mode_map = ModeSkipMap(map, p.mode);
      std::unique_ptr<EmptySpace> mode_empty;
      if (mode_map) {
        mode_empty = std::make_unique<EmptySpace>(*blocks, *mode_map);
        j.empty = mode_empty.get();
      } else {
        res.values.assign(uint64_t{g.width} * g.height, 0);
        j.values = &res.values;
      }
      ParallelItems(g.v1 - g.v0, p, [&](uint32_t i) { visited += MipAxisRow(j, g, g.v0 + i); });
      res.stats.samples_total = g.samples_total();
    }
  } else {
    const ShadeTables tables = MakeShadeTables(*p.shade, ViewerDirection(p));
    j.stage = ShadeStage::Of(tables, vol.bits(), p.datapath.rounding);
    const EarlyStop stop = StopRule(p);
    j.stop = stop.at;
    res.stats.lossy = stop.lossy;
    std::shared_ptr<const GradientVolume> grad;
    if (p.view) {
      const ViewSetup view = MakeViewSetup(vol, map, p);
      const ViewGeometry& geo = *view.geo;
      res.accum = AccumImage(geo.width(), geo.height(), p.datapath.bits);
      if (!view.AllEmpty()) {
        grad = Gradients(vol, p);
        j.grad = grad.get();
        ParallelItems(geo.height(), p,
                      [&](uint32_t row) { visited += ShadedViewRow(j, *view.rays, row); });
      }
      view.FillStats(&res.stats);
    } else {
      const RayGeometry g(vol, p.dir, p.bbox);
      res.accum = AccumImage(g.width, g.height, p.datapath.bits);
      const Skipping skipping = MakeSkipping(vol, map, p);
      j.empty = skipping.empty.get();
      if (!skipping.AllEmpty()) {
        grad = Gradients(vol, p);
        j.grad = grad.get();
        ParallelItems(g.v1 - g.v0, p, [&](uint32_t i) {
          thread_local std::vector<SampleRun> runs;
          visited += ShadedAxisRow(j, g, g.v0 + i, runs);
        });
      }
      res.stats.samples_total = g.samples_total();
    }
  }
  res.stats.samples_visited = visited;
  res.stats.seconds = Seconds(start);
  return res;
}

}  // namespace vrc::host::software
