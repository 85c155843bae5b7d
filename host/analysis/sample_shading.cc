// SPDX-License-Identifier: MIT
#include "host/analysis/sample_shading.h"

#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/strings.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"

namespace vrc::host {

std::vector<SampleShade> RayShading(const Volume& vol, const MapTable& map,
                                    const RenderParams& params, uint32_t u, uint32_t v) {
  const RenderParams p = Validate(vol, map, params);
  const ShadeSetup off;
  const ShadeTables t = MakeShadeTables(p.shade ? *p.shade : off, ViewerDirection(p));
  std::vector<SampleShade> out;
  const auto add = [&](uint16_t value, const Gradient& g) {
    SampleShade s;
    s.index = static_cast<uint32_t>(out.size());
    s.value = value;
    s.gradient = g;
    s.dir = DirectionIndex(g);
    s.mag = MagnitudeIndex(g, vol.bits());
    s.fd = t.reflect[s.dir] >> 8;
    s.fs = t.reflect[s.dir] & 0xff;
    s.fg = t.fg[s.mag];
    s.entry = map.entry(value);
    s.shaded = ShadeEntry(s.entry, s.fd, s.fs, s.fg, p.datapath.rounding);
    out.push_back(s);
  };
  const auto outside = [&] {
    return Error("pixel (" + std::to_string(u) + ", " + std::to_string(v) + "): outside the render");
  };
  if (p.view) {
    const ViewSetup s = MakeViewSetup(vol, map, p);
    if (u >= s.geo->width() || v >= s.geo->height()) throw outside();
    int64_t k0 = 0, k1 = -1;
    if (!s.geo->RayRange(u, v, &k0, &k1)) return out;
    const Q16Vec& d = s.geo->basis().d;
    Q16Point q = s.geo->Point(u, v, k0);
    for (int64_t k = k0; k <= k1; ++k, q[0] += d[0], q[1] += d[1], q[2] += d[2]) {
      if (s.skip && s.skip->Skip(q)) continue;
      add(TrilinearFast(vol.data(), vol.dims(), q), SampleGradient(vol, q[0], q[1], q[2]));
    }
    return out;
  }
  const RayGeometry g(vol, p.dir, p.bbox);
  if (u < g.u0 || u >= g.u1 || v < g.v0 || v >= g.v1) throw outside();
  const uint64_t nx = vol.dim(0), nxy = nx * vol.dim(1);
  int64_t at = g.FirstSample(u, v);
  for (uint32_t i = 0; i < g.samples_per_ray(); ++i, at += g.Step()) {
    const uint64_t o = static_cast<uint64_t>(at);
    const uint32_t x = static_cast<uint32_t>(o % nx), y = static_cast<uint32_t>((o / nx) % vol.dim(1)),
                   z = static_cast<uint32_t>(o / nxy);
    add(vol.data()[o], VoxelGradient(vol, x, y, z));
  }
  return out;
}

std::string SampleShadeText(const SampleShade& s) {
  return Printf(
      "gradient (%d, %d, %d): direction index %u, magnitude index %u, reflectance (Fd, Fs) = "
      "(%u, %u), Fg %u, shaded entry 0x%08x",
      s.gradient.x, s.gradient.y, s.gradient.z, s.dir, s.mag, s.fd, s.fs, s.fg, s.shaded);
}

}  // namespace vrc::host
