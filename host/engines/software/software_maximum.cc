// SPDX-License-Identifier: MIT
// "maximum": the double-precision engine, the reference of every error figure.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "host/engines/software/software_internal.h"

namespace vrc::host {

namespace {

using software::ParallelItems;

// The table's entry (r, g, b, a) at a real value x: linear between the
// entries of floor(x) and floor(x) + 1 (the value itself, not rounded; at an
// integer exactly that entry).
inline void EntryAt(const std::vector<double>& table, uint32_t size, double x, double e[4]) {
  const double f = std::floor(x);
  const uint32_t i0 = static_cast<uint32_t>(f);
  const uint32_t i1 = std::min(i0 + 1, size - 1);
  const double t = x - f;
  for (int c = 0; c < 4; ++c) {
    e[c] = table[4 * i0 + c] * (1 - t) + table[4 * i1 + c] * t;
  }
}

// Maximum quality at any view direction: the same rays and sample points
// as the fixed-point engines (ViewRays), each value trilinear in double
// precision (TrilinearExact), the table read at it unrounded (EntryAt).
// Skipping stays exact: the value lies in its eight voxels' range, and so
// do both entries it reads.
void RenderMaximumView(const Volume& vol, const MapTable& map, const RenderParams& p,
                       const std::vector<double>& table, RenderResult* res) {
  const ViewSetup view = MakeViewSetup(vol, map, p);
  const ViewGeometry& geo = *view.geo;
  res->real = FloatImage(geo.width(), geo.height());
  const EarlyStop rule = StopRule(p);
  res->stats.lossy = rule.lossy;
  const ViewSkip* skip = view.skip.get();
  const Q16Vec& d = geo.basis().d;
  std::atomic<uint64_t> visited{0};
  if (!view.AllEmpty()) {
    ParallelItems(geo.height(), p, [&](uint32_t row) {
      uint64_t count = 0;
      for (uint32_t i = 0; i < geo.width(); ++i) {
        int64_t k0 = 0, k1 = -1;
        if (!geo.RayRange(i, row, &k0, &k1)) continue;
        double acc[4] = {0, 0, 0, 0};
        Q16Point q = geo.Point(i, row, k0);
        for (int64_t k = k0; k <= k1 && acc[3] < rule.opacity; ++k) {
          if (!skip || !skip->Skip(q)) {
            double e[4];
            EntryAt(table, map.size(), TrilinearExact(vol, q), e);
            const double w = e[3] * (1.0 - acc[3]);
            for (int c = 0; c < 3; ++c) acc[c] += e[c] * w;
            acc[3] += w;
            ++count;
          }
          for (int a = 0; a < 3; ++a) q[a] += d[a];
        }
        double* o = &res->real.data[(uint64_t{row} * geo.width() + i) * 4];
        for (int c = 0; c < 4; ++c) o[c] = acc[c];
      }
      visited += count;
    });
  }
  view.FillStats(&res->stats);
  res->stats.samples_visited = visited;
}

class MaximumRenderer : public Renderer {
 public:
  std::string name() const override { return "maximum"; }
  bool fixed_point() const override { return false; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    if (p.view) {
      // Along an axis the samples are voxels: the --dir path, image turned.
      std::optional<RenderResult> axis = RenderAlongAxis(
          vol, p, [&](const RenderParams& dir) { return Render(vol, map, dir); });
      if (axis) return std::move(*axis);
    }
    const auto start = std::chrono::steady_clock::now();
    RenderResult res;
    res.engine = name();
    res.fixed_point = false;
    // The table in double, once.
    std::vector<double> table(uint64_t{map.size()} * 4);
    for (uint32_t i = 0; i < map.size(); ++i) {
      const uint32_t e = map.entry(i);
      table[4 * i + 0] = EntryR(e) / 255.0;
      table[4 * i + 1] = EntryG(e) / 255.0;
      table[4 * i + 2] = EntryB(e) / 255.0;
      table[4 * i + 3] = EntryA(e) / 128.0;
    }
    if (p.view) {
      RenderMaximumView(vol, map, p, table, &res);
      res.stats.seconds = software::Seconds(start);
      return res;
    }
    const RayGeometry g(vol, p.dir, p.bbox);
    res.real = FloatImage(g.width, g.height);
    const uint16_t* vox = vol.data();
    const int64_t step = g.Step();
    // Once A = 1 exactly, w = 0 and nothing changes: stopping there is exact.
    const EarlyStop rule = StopRule(p);
    const double stop = rule.opacity;
    res.stats.lossy = rule.lossy;
    const Skipping skipping = MakeSkipping(vol, map, p);
    const EmptySpace* empty = skipping.empty.get();
    const uint32_t n = g.samples_per_ray();
    std::atomic<uint64_t> visited{0};
    ParallelItems(g.v1 - g.v0, p, [&](uint32_t row) {
      const uint32_t v = g.v0 + row;
      thread_local std::vector<SampleRun> runs;
      uint64_t count = 0;
      for (uint32_t u = g.u0; u < g.u1; ++u) {
        if (empty) {
          if (u == g.u0 || u % kBlockEdge == 0) empty->RayRuns(g, u, v, &runs);
        } else {
          runs.assign(1, SampleRun{0, n});
        }
        double r = 0, gr = 0, b = 0, a = 0;
        for (const SampleRun& run : runs) {
          const uint16_t* s = vox + g.FirstSample(u, v) +
                              step * static_cast<int64_t>(run.begin);
          uint32_t i = run.begin;
          for (; i < run.end && a < stop; ++i, s += step) {
            const double* t = &table[4 * uint64_t{*s}];
            const double w = t[3] * (1.0 - a);
            r += t[0] * w;
            gr += t[1] * w;
            b += t[2] * w;
            a += w;
          }
          count += i - run.begin;
          if (a >= stop) break;
        }
        double* o = &res.real.data[(uint64_t{v} * g.width + u) * 4];
        o[0] = r;
        o[1] = gr;
        o[2] = b;
        o[3] = a;
      }
      visited += count;
    });
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = visited;
    res.stats.seconds = software::Seconds(start);
    return res;
  }
};

}  // namespace

std::unique_ptr<Renderer> MakeMaximumRenderer() {
  return std::make_unique<MaximumRenderer>();
}

}  // namespace vrc::host
