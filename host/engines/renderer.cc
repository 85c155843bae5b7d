// SPDX-License-Identifier: MIT
#include "host/engines/renderer.h"

#include <algorithm>
#include <memory>

#include "host/core/error.h"

namespace vrc::host {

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

void ViewSetup::FillStats(RenderStats* stats, const uint64_t* inside) const {
  stats->view = true;
  stats->u_lo = geo->u_lo();
  stats->v_lo = geo->v_lo();
  stats->samples_total = inside ? *inside : geo->SamplesInside();
}

}  // namespace vrc::host
