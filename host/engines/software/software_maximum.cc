// SPDX-License-Identifier: MIT
// "maximum": the double-precision engine, the reference of every error figure.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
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

// "Maximum quality, shaded" (docs/DATAPATH.md): the factors of a sample in
// double, from its exact gradient, quantising nothing.
class RealShade {
 public:
  RealShade(const ShadeSetup& s, const std::array<double, 3>& viewer, int voxel_bits)
      : s_(s), v_(viewer), l_(s.light ? *s.light : viewer) {
    const std::array<double, 3> h = {l_[0] + v_[0], l_[1] + v_[1], l_[2] + v_[2]};
    const double n = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    has_h_ = n > 0;
    if (has_h_) h_ = {h[0] / n, h[1] / n, h[2] / n};
    unit_ = std::ldexp(1.0, voxel_bits - 8);
  }
  // The shaded entry e (r, g, b, a; 0..1) at gradient g.
  void Apply(const std::array<double, 3>& g, double e[4]) const {
    if (s_.shade) {
      double fd = s_.material.ka + s_.material.kd, fs = 0;
      if (g[0] != 0 || g[1] != 0 || g[2] != 0) {
        std::array<double, 3> n = {-g[0] / s_.spacing[0], -g[1] / s_.spacing[1],
                                   -g[2] / s_.spacing[2]};
        const double len = std::sqrt(Dot(n, n));
        for (double& c : n) c /= len;
        if (s_.two_sided && Dot(n, v_) < 0) n = {-n[0], -n[1], -n[2]};
        const double nl = Dot(n, l_);
        if (nl <= 0) {
          fd = s_.material.ka;
        } else {
          fd = s_.material.ka + s_.material.kd * nl;
          if (has_h_) fs = s_.material.ks * std::pow(std::max(0.0, Dot(n, h_)), s_.material.p);
        }
      }
      for (int c = 0; c < 3; ++c) e[c] = std::min(e[c] * fd + fs, 1.0);
    }
    if (!s_.gradient_opacity.empty()) {
      const double x = std::min(std::sqrt(Dot(g, g)) / unit_, 255.0);
      const double f = std::floor(x);
      const uint32_t i = static_cast<uint32_t>(f), k = std::min(i + 1, 255u);
      e[3] *= ((1 - (x - f)) * s_.gradient_opacity[i] + (x - f) * s_.gradient_opacity[k]) / 128.0;
    }
  }

 private:
  static double Dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  }
  const ShadeSetup& s_;
  std::array<double, 3> v_, l_, h_{};
  bool has_h_ = false;
  double unit_ = 1;
};

// What a shaded maximum render adds: the shader and the gradients (null
// when unshaded).
struct MaxShading {
  std::unique_ptr<RealShade> shade;
  std::shared_ptr<const GradientVolume> grad;
  MaxShading(const Volume& vol, const RenderParams& p) {
    if (!p.shaded()) return;
    shade = std::make_unique<RealShade>(*p.shade, ViewerDirection(p), vol.bits());
    grad = p.gradients && p.gradients->Fits(vol) ? p.gradients
                                                 : std::make_shared<GradientVolume>(vol, p.threads);
  }
};

// One composite sample of entry e (shaded first when sh is).
inline void Composite(double acc[4], double e[4]) {
  const double w = e[3] * (1.0 - acc[3]);
  for (int c = 0; c < 3; ++c) acc[c] += e[c] * w;
  acc[3] += w;
}

// A MIP (max) or MinIP ray's m_d so far, and its result: A = a_d, C = X_d a_d
// of m_d's entry read piecewise linearly.
struct RealMip {
  bool max = true, seen = false;
  double m = 0;
  void Take(double s) {
    if (!seen || (max ? s > m : s < m)) m = s;
    seen = true;
  }
  bool Done(double top) const { return seen && m == (max ? top : 0.0); }
  bool CannotChange(double lo, double hi) const { return seen && (max ? hi <= m : lo >= m); }
  void Result(const std::vector<double>& table, uint32_t size, double* o, uint16_t* value) const {
    for (int c = 0; c < 4; ++c) o[c] = 0;
    *value = 0;
    if (!seen) return;
    double e[4];
    EntryAt(table, size, m, e);
    for (int c = 0; c < 3; ++c) o[c] = e[c] * e[3];
    o[3] = e[3];
    *value = static_cast<uint16_t>(std::floor(m + 0.5));
  }
};

// Maximum quality at any view direction: the same rays and sample points
// as the fixed-point engines (ViewRays), each value trilinear in double
// precision (TrilinearExact), the table read at it unrounded (EntryAt).
// Skipping stays exact: the value lies in its eight voxels' range, and so
// do both entries it reads.
void RenderMaximumView(const Volume& vol, const MapTable& map, const RenderParams& p,
                       const std::vector<double>& table, RenderResult* res) {
  const bool mip = p.mode != RenderMode::kComposite;
  RenderParams q = p;
  if (mip) q.skip = false;  // MIP skips by value, not by opacity
  const ViewSetup view = MakeViewSetup(vol, map, q);
  const ViewGeometry& geo = *view.geo;
  res->real = FloatImage(geo.width(), geo.height());
  const EarlyStop rule = StopRule(p);
  res->stats.lossy = rule.lossy;
  const ViewSkip* skip = view.skip.get();
  const Q16Vec& d = geo.basis().d;
  std::atomic<uint64_t> visited{0};
  if (mip) {
    std::unique_ptr<MinMaxBlocks> blocks;
    std::unique_ptr<NeighbourBounds> bounds;
    if (p.skip) {
      if (!(p.blocks && p.blocks->Fits(vol))) blocks = std::make_unique<MinMaxBlocks>(vol, p.threads);
      bounds = std::make_unique<NeighbourBounds>(blocks ? *blocks : *p.blocks);
    }
    res->values.assign(uint64_t{geo.width()} * geo.height(), 0);
    const double top = vol.max_value();
    ParallelItems(geo.height(), p, [&](uint32_t row) {
      uint64_t count = 0;
      for (uint32_t i = 0; i < geo.width(); ++i) {
        RealMip ray;
        ray.max = p.mode == RenderMode::kMip;
        int64_t k0 = 0, k1 = -1;
        if (geo.RayRange(i, row, &k0, &k1)) {
          Q16Point pt = geo.Point(i, row, k0);
          for (int64_t k = k0; k <= k1; ++k, pt[0] += d[0], pt[1] += d[1], pt[2] += d[2]) {
            if (bounds) {
              const uint64_t b = bounds->Block(pt);
              if (ray.CannotChange(bounds->min(b), bounds->max(b))) continue;
            }
            ray.Take(TrilinearExact(vol, pt));
            ++count;
            if (p.skip && ray.Done(top)) break;
          }
        }
        const uint64_t at = uint64_t{row} * geo.width() + i;
        ray.Result(table, map.size(), &res->real.data[at * 4], &res->values[at]);
      }
      visited += count;
    });
    view.FillStats(&res->stats);
    res->stats.samples_visited = visited;
    return;
  }
  const MaxShading sh(vol, p);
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
            if (sh.shade && e[3] > 0) sh.shade->Apply(sh.grad->SampleExact(q), e);
            Composite(acc, e);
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

// Maximum quality MIP / MinIP along an axis: m_d is a voxel, the largest
// (smallest) of the ray's; the blocks that cannot beat it are left out.
void RenderMaximumMipAxis(const Volume& vol, const MapTable& map, const RenderParams& p,
                          const std::vector<double>& table, const RayGeometry& g,
                          RenderResult* res) {
  std::shared_ptr<const MinMaxBlocks> blocks;
  if (p.skip) {
    blocks = p.blocks && p.blocks->Fits(vol) ? p.blocks
                                             : std::make_shared<MinMaxBlocks>(vol, p.threads);
  }
  res->values.assign(uint64_t{g.width} * g.height, 0);
  const int ka = g.dir.axis, ua = g.dir.u_axis(), va = g.dir.v_axis();
  const uint32_t kb0 = g.k0 / kBlockEdge, kb1 = (g.k1 - 1) / kBlockEdge;
  const double top = vol.max_value();
  std::atomic<uint64_t> visited{0};
  ParallelItems(g.v1 - g.v0, p, [&](uint32_t row) {
    const uint32_t v = g.v0 + row;
    uint64_t count = 0;
    for (uint32_t u = g.u0; u < g.u1; ++u) {
      RealMip ray;
      ray.max = p.mode == RenderMode::kMip;
      std::array<uint32_t, 3> b{};
      b[ua] = u / kBlockEdge;
      b[va] = v / kBlockEdge;
      const int64_t base = int64_t{u} * g.su + int64_t{v} * g.sv;
      for (uint32_t n = 0; n <= kb1 - kb0 && !(p.skip && ray.Done(top)); ++n) {
        const uint32_t kb = g.dir.negative ? kb1 - n : kb0 + n;
        if (blocks) {
          b[ka] = kb;
          const uint64_t i = blocks->Index(b[0], b[1], b[2]);
          if (ray.CannotChange(blocks->min(i), blocks->max(i))) continue;
        }
        const int64_t lo = std::max(g.k0, kb * kBlockEdge);
        const int64_t hi = std::min(g.k1, (kb + 1) * kBlockEdge);
        const int64_t dk = g.dir.negative ? -1 : 1;
        for (int64_t k = g.dir.negative ? hi - 1 : lo; k >= lo && k < hi; k += dk) {
          ray.Take(vol.data()[base + k * g.sk]);
          ++count;
          if (p.skip && ray.Done(top)) break;
        }
      }
      const uint64_t at = uint64_t{v} * g.width + u;
      ray.Result(table, map.size(), &res->real.data[at * 4], &res->values[at]);
    }
    visited += count;
  });
  res->stats.samples_total = g.samples_total();
  res->stats.samples_visited = visited;
}

class MaximumRenderer : public Renderer {
 public:
  std::string name() const override { return "maximum"; }
  bool fixed_point() const override { return false; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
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
    if (p.mode != RenderMode::kComposite) {
      RenderMaximumMipAxis(vol, map, p, table, g, &res);
      res.stats.seconds = software::Seconds(start);
      return res;
    }
    const MaxShading sh(vol, p);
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
            double shaded[4];
            if (sh.shade && t[3] > 0) {
              const Gradient gi = sh.grad->At(static_cast<uint64_t>(s - vox));
              for (int c = 0; c < 4; ++c) shaded[c] = t[c];
              sh.shade->Apply({double(gi.x), double(gi.y), double(gi.z)}, shaded);
              t = shaded;
            }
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
