#include "host/bench.h"

#include <algorithm>
#include <chrono>

#include "host/datapath.h"
#include "host/geometry.h"

namespace vrc::host {

namespace {

class BaselineRenderer : public Renderer {
 public:
  std::string name() const override { return "scalar"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    const auto start = std::chrono::steady_clock::now();
    const RayGeometry g(vol, p.dir, p.bbox);
    RenderResult res;
    res.engine = name();
    res.accum = AccumImage(g.width, g.height, p.datapath.bits);
    const Datapath dp = p.datapath;
    const uint32_t* lut = map.entries().data();
    const uint32_t n = g.samples_per_ray();
    const int64_t step = g.Step();
    for (uint32_t v = g.v0; v < g.v1; ++v) {
      for (uint32_t u = g.u0; u < g.u1; ++u) {
        const uint16_t* s = vol.data() + g.FirstSample(u, v);
        Accum a;
        for (uint32_t i = 0; i < n; ++i, s += step) dp.Sample(a, lut[*s]);
        res.accum.set(u, v, a);
      }
    }
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = g.samples_total();
    res.stats.seconds = std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - start)
                            .count();
    return res;
  }
};

}  // namespace

MapTable CutoffMap(int bits, uint32_t transparent_below) {
  MapTable m(bits);
  const uint32_t max = m.size() - 1;
  for (uint32_t v = 0; v <= max; ++v) {
    const uint32_t grey = (v * 255 + max / 2) / max;
    uint32_t a = 0;
    if (v >= transparent_below) {
      const uint32_t span = std::max<uint32_t>(1, max - transparent_below);
      a = 1 + (v - transparent_below) * 63 / span;
    }
    m.set_entry(v, PackEntry(grey, grey, grey, a));
  }
  return m;
}

std::unique_ptr<Renderer> MakeBaselineRenderer() {
  return std::make_unique<BaselineRenderer>();
}

}  // namespace vrc::host
