// SPDX-License-Identifier: MIT
#include "host/engines/renderer.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "host/core/error.h"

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

ViewSetup MakeViewSetup(const Volume& vol, const MapTable& map, const RenderParams& p) {
  ViewSetup s;
  s.geo = std::make_unique<ViewGeometry>(vol, *p.view, p.bbox);
  s.skipping = MakeSkipping(vol, map, p);
  if (s.skipping.empty) s.skip = std::make_unique<ViewSkip>(*s.skipping.empty);
  s.rays = std::make_unique<ViewRays>(vol, *s.geo, s.skip.get());
  return s;
}

void ViewSetup::FillStats(RenderStats* stats) const {
  stats->view = true;
  stats->u_lo = geo->u_lo();
  stats->v_lo = geo->v_lo();
  stats->samples_total = geo->SamplesInside();
}

}  // namespace vrc::host
