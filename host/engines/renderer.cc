// SPDX-License-Identifier: MIT
#include "host/engines/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include "host/core/error.h"
#include "host/core/thread_pool.h"

namespace vrc::host {

std::array<double, 3> ViewerDirection(const RenderParams& params) {
  std::array<double, 3> v = {0, 0, 0};
  if (!params.view) {
    v[params.dir.axis] = params.dir.negative ? 1.0 : -1.0;
    return v;
  }
  const std::array<double, 3> s =
      params.shade ? params.shade->spacing : std::array<double, 3>{1, 1, 1};
  double n = 0;
  for (int a = 0; a < 3; ++a) {
    v[a] = s[a] * static_cast<double>(params.view->d[a]);
    n += v[a] * v[a];
  }
  n = std::sqrt(n);
  for (double& c : v) c = -c / n;
  return v;
}

RenderParams Validate(const Volume& vol, const MapTable& map,
                      const RenderParams& params) {
  RenderParams p = params;
  if (p.datapath.bits < kMinBits || p.datapath.bits > kMaxBits) {
    throw Error("--bits " + std::to_string(p.datapath.bits) +
                ": must be 8 .. 16");
  }
  if (map.bits() != vol.bits()) {
    throw Error("map: bits " + std::to_string(map.bits()) +
                " differ from the volume's " + std::to_string(vol.bits()));
  }
  if (p.bbox.empty() && p.bbox == BBox{}) p.bbox = BBox::Whole(vol);
  for (int a = 0; a < 3; ++a) {
    if (p.bbox.lo[a] >= p.bbox.hi[a] || p.bbox.hi[a] > vol.dim(a)) {
      throw Error("--bbox " + BBoxString(p.bbox) + ": outside the volume or empty");
    }
  }
  if (p.view) CheckBasis(*p.view);
  if (p.ert_threshold < 0 || p.ert_threshold > 1) {
    throw Error("--ert-threshold " + std::to_string(p.ert_threshold) +
                ": must be in 0 .. 1");
  }
  if (p.mode != RenderMode::kComposite) {
    const std::string mode = std::string("--mode ") + RenderModeName(p.mode);
    if (p.shade && p.shade->shade) throw UsageError("--shade: not with " + mode);
    if (p.shade && !p.shade->gradient_opacity.empty()) {
      throw UsageError("--gradient-opacity: not with " + mode);
    }
    if (p.ert_threshold > 0) throw UsageError("--ert-threshold: not with " + mode);
  }
  return p;
}

EarlyStop StopRule(const RenderParams& p) {
  EarlyStop s;
  const uint32_t one = p.datapath.One();
  s.at = p.skip ? one : one + 1;
  s.opacity = p.skip ? 1.0 : 2.0;
  if (p.ert_threshold > 0) {
    // The least A the threshold allows, rounded up (ert 1: ONE exactly).
    s.at = std::min<uint32_t>(s.at, static_cast<uint32_t>(p.ert_threshold * one + 0.999999));
    s.opacity = std::min(s.opacity, p.ert_threshold);
    s.lossy = p.ert_threshold < 1;
  }
  return s;
}

Skipping MakeSkipping(const Volume& vol, const MapTable& map, const RenderParams& p) {
  Skipping s;
  if (!p.skip) return s;
  if (p.blocks && p.blocks->Fits(vol)) {
    s.blocks = p.blocks;
  } else {
    s.blocks = std::make_shared<MinMaxBlocks>(vol, p.threads);
  }
  s.empty = std::make_unique<EmptySpace>(*s.blocks, map);
  return s;
}

namespace {

// The view skipping of `s`: that of the last render whose caller passed the
// same params.blocks (the Python module's volume and `vrc orbit` pass one
// for many renders) while those live, when the same blocks are empty (its
// distance transform is a pure function of those flags: some 1.5 % of the
// walnut's render at 35,25, on one thread whatever the render's); else
// built here.
std::shared_ptr<const ViewSkip> ViewSkipFor(const Skipping& s, const RenderParams& p) {
  if (!p.blocks || s.blocks != p.blocks) return std::make_shared<const ViewSkip>(*s.empty);
  static std::mutex mu;
  static std::weak_ptr<const MinMaxBlocks> key;
  static std::vector<uint8_t> key_flags;
  static std::shared_ptr<const ViewSkip> kept;
  {
    std::lock_guard<std::mutex> lock(mu);
    if (kept && key.lock() == p.blocks && key_flags == s.empty->flags()) return kept;
  }
  auto made = std::make_shared<const ViewSkip>(*s.empty);
  std::lock_guard<std::mutex> lock(mu);
  key = p.blocks;
  key_flags = s.empty->flags();
  kept = made;
  return made;
}

}  // namespace

ViewSetup MakeViewSetup(const Volume& vol, const MapTable& map, const RenderParams& p) {
  ViewSetup s;
  s.geo = std::make_unique<ViewGeometry>(vol, *p.view, p.bbox);
  s.skipping = MakeSkipping(vol, map, p);
  if (s.skipping.empty) s.skip = ViewSkipFor(s.skipping, p);
  s.rays = std::make_unique<ViewRays>(vol, *s.geo, s.skip.get());
  return s;
}

namespace {

// The largest buffer TurnPixels keeps for the next render.
constexpr uint64_t kKeptBytes = uint64_t{8} << 20;

// Turns `data`, the --dir image (`from_width` pixels wide, C values a
// pixel), into the view's: pixel (i, j) is the ray through coordinate
// u_sign (u_lo + i) on u_axis and v_sign (v_lo + j) on v_axis, which is
// --dir pixel (x[u], x[v]) of the direction's own u and v axes. The view's
// pixels go into a buffer this thread kept from its last call (the --dir
// image that call replaced), so that when the size repeats, as it does
// render after render, nothing is allocated, faulted in or cleared. A
// row is a copy where the turn keeps its pixels in order, else pixel by
// pixel (whole pixels, not values); on `threads` threads where the image
// is large enough to pay for the hand-out (a walnut view with skipping
// renders in some 60 us on two threads, and its turn, some 13 us on one,
// was a fifth of that: bench's axis rows).
template <int C = 4, typename T>
void TurnPixels(std::vector<T>* data, uint32_t from_width, const ViewGeometry& geo,
                const AxisView& ax, int threads) {
  thread_local std::vector<T> spare;
  const bool transposed = ax.u_axis != ax.dir.u_axis();
  // Offsets in pixels of the --dir image: one step of i, one of j.
  const int64_t di = ax.u_sign * (transposed ? int64_t{from_width} : 1);
  const int64_t dj = ax.v_sign * (transposed ? 1 : int64_t{from_width});
  spare.resize(geo.pixels() * C);
  const int64_t first = geo.u_lo() * di + geo.v_lo() * dj;
  const uint32_t w = geo.width();
  const T* from = data->data();
  T* to = spare.data();
  const auto rows = [&](uint32_t j0, uint32_t j1) {
    for (uint32_t j = j0; j < j1; ++j) {
      const T* src = from + C * (first + int64_t{j} * dj);
      T* dst = to + uint64_t{j} * w * C;
      if (di == 1) {
        std::memcpy(dst, src, sizeof(T) * C * w);
        continue;
      }
      // One move a pixel (a fixed-size copy).
      for (uint32_t i = 0; i < w; ++i) {
        std::memcpy(dst + C * uint64_t{i}, src + C * (int64_t{i} * di), sizeof(T) * C);
      }
    }
  };
  constexpr uint32_t kRowsAJob = 16;
  constexpr uint64_t kThreadsAbove = 4096;  // pixels
  const uint32_t h = geo.height();
  threads = ResolveThreads(threads);
  if (threads > 1 && geo.pixels() > kThreadsAbove && h > kRowsAJob) {
    ParallelFor((h + kRowsAJob - 1) / kRowsAJob, threads, [&](uint32_t k) {
      rows(k * kRowsAJob, std::min(h, (k + 1) * kRowsAJob));
    });
  } else {
    rows(0, h);
  }
  data->swap(spare);
  if (spare.capacity() * sizeof(T) > kKeptBytes) std::vector<T>().swap(spare);
}

}  // namespace

namespace {

std::optional<RenderResult> AlongAxis(
    const Volume& vol, const RenderParams& p,
    const std::function<RenderResult(const RenderParams&, const AxisTurn*)>& render_dir,
    bool turns) {
  if (!p.view || !p.axis_views) return std::nullopt;
  const std::optional<AxisView> ax = AsAxisView(*p.view);
  if (!ax) return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  const ViewGeometry geo(vol, *p.view, p.bbox);
  RenderParams dir = p;
  dir.view.reset();
  dir.dir = ax->dir;
  const bool transposed = ax->u_axis != ax->dir.u_axis();
  // The engine writes the view's image itself where the --dir face maps
  // onto it one to one: view pixel (i, j) is face pixel x = u_sign (u_lo +
  // i), y = v_sign (v_lo + j) (transposed: x and y swapped), so face (x, y)
  // is view index (u_sign x - u_lo) + W (v_sign y - v_lo) (transposed:
  // (u_sign y - u_lo) + W (v_sign x - v_lo)).
  AxisTurn turn;
  bool direct = false;
  if (turns) {
    const RayGeometry face(vol, ax->dir, p.bbox);
    const uint32_t w = geo.width(), h = geo.height();
    direct = transposed ? face.width == h && face.height == w
                        : face.width == w && face.height == h;
    turn.width = w;
    turn.height = h;
    turn.base = -int64_t{geo.u_lo()} - int64_t{geo.v_lo()} * w;
    turn.sx = transposed ? ax->v_sign * int64_t{w} : ax->u_sign;
    turn.sy = transposed ? ax->u_sign : ax->v_sign * int64_t{w};
  }
  RenderResult res = render_dir(dir, direct ? &turn : nullptr);
  // The --dir image is the whole face; the view's the box's extent.
  const uint32_t face_w = direct ? (transposed ? geo.height() : geo.width())
                         : res.fixed_point ? res.accum.width : res.real.width;
  const uint32_t face_h = res.fixed_point ? res.accum.height : res.real.height;
  const bool same = ax->u_axis == ax->dir.u_axis() && ax->u_sign > 0 && ax->v_sign > 0 &&
                    geo.width() == face_w && (direct || geo.height() == face_h);
  if (!same && res.fixed_point && !direct) {
    TurnPixels(&res.accum.data, face_w, geo, *ax, p.threads);
    res.accum.width = geo.width();
    res.accum.height = geo.height();
  } else if (!same && !res.fixed_point) {
    TurnPixels(&res.real.data, face_w, geo, *ax, p.threads);
    res.real.width = geo.width();
    res.real.height = geo.height();
  }
  // MIP / MinIP: each ray's m, one value a pixel, turned the same way.
  if (!same && !res.values.empty()) TurnPixels<1>(&res.values, face_w, geo, *ax, p.threads);
  // samples_total: the box's voxels, the samples inside the view.
  res.stats.view = true;
  res.stats.u_lo = geo.u_lo();
  res.stats.v_lo = geo.v_lo();
  res.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                          .count();
  return res;
}

}  // namespace

std::optional<RenderResult> RenderAlongAxis(
    const Volume& vol, const RenderParams& p,
    const std::function<RenderResult(const RenderParams&)>& render_dir) {
  return AlongAxis(
      vol, p, [&](const RenderParams& d, const AxisTurn*) { return render_dir(d); }, false);
}

std::optional<RenderResult> RenderAlongAxis(
    const Volume& vol, const RenderParams& p,
    const std::function<RenderResult(const RenderParams&, const AxisTurn*)>& render_dir) {
  return AlongAxis(vol, p, render_dir, true);
}

void ViewSetup::FillStats(RenderStats* stats, const uint64_t* inside) const {
  stats->view = true;
  stats->u_lo = geo->u_lo();
  stats->v_lo = geo->v_lo();
  stats->samples_total = inside ? *inside : geo->SamplesInside();
}

std::shared_ptr<const MapTable> ModeSkipMap(const MapTable& map, RenderMode mode,
                                            uint32_t* clear_out) {
  const std::vector<uint32_t>& e = map.entries();
  const size_t n = e.size();
  const bool minip = mode == RenderMode::kMinip;
  // The values from the bottom (MinIP: top) of the table on whose entries
  // the opacity is 0.
  size_t clear = 0;
  while (clear < n && (e[minip ? n - 1 - clear : clear] >> 24) == 0) ++clear;
  if (clear_out) *clear_out = static_cast<uint32_t>(clear);
  if (clear == 0) return nullptr;
  static std::mutex mu;
  static std::shared_ptr<const MapTable> kept;
  static bool kept_minip = false;
  static size_t kept_clear = 0;
  std::lock_guard<std::mutex> lock(mu);
  if (kept && kept->bits() == map.bits() && kept_minip == minip && kept_clear == clear) {
    return kept;
  }
  auto out = std::make_shared<MapTable>(map.bits());
  for (size_t v = 0; v < n; ++v) {
    const bool skipped = minip ? v >= n - clear : v < clear;
    out->set_entry(static_cast<uint32_t>(v), skipped ? 0u : PackEntry(0, 0, 0, 1));
  }
  kept = out;
  kept_minip = minip;
  kept_clear = clear;
  return kept;
}

}  // namespace vrc::host
