#include "host/engines/renderer.h"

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
  if (p.ert_threshold < 0 || p.ert_threshold > 1) {
    throw Error("--ert-threshold " + std::to_string(p.ert_threshold) +
                ": must be in 0 .. 1");
  }
  return p;
}

}  // namespace vrc::host
