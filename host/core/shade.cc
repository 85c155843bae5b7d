// SPDX-License-Identifier: MIT
// docs/DATAPATH.md "Shading", exactly: the grid's gradient, its trilinear
// value at a Q16 point, the direction and magnitude indices, the reflectance
// map, the gradient-opacity table and the shaded entry.
#include "host/core/shade.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "host/core/error.h"

namespace vrc::host {

const char* RenderModeName(RenderMode m) {
  switch (m) {
    case RenderMode::kComposite: return "composite";
    case RenderMode::kMip: return "mip";
    case RenderMode::kMinip: return "minip";
  }
  return "composite";
}

RenderMode ParseRenderMode(const std::string& s, const std::string& option) {
  if (s == "composite") return RenderMode::kComposite;
  if (s == "mip") return RenderMode::kMip;
  if (s == "minip") return RenderMode::kMinip;
  throw UsageError(option + " '" + s + "': expected composite, mip or minip");
}

Gradient VoxelGradient(const Volume& vol, uint32_t x, uint32_t y, uint32_t z) {
  auto diff = [&](int axis, uint32_t i) {
    const uint32_t n = vol.dim(axis);
    const uint32_t hi = std::min(i + 1, n - 1);
    const uint32_t lo = i > 0 ? i - 1 : 0;
    uint32_t a[3] = {x, y, z}, b[3] = {x, y, z};
    a[axis] = hi;
    b[axis] = lo;
    return static_cast<int32_t>(vol.at(a[0], a[1], a[2])) -
           static_cast<int32_t>(vol.at(b[0], b[1], b[2]));
  };
  return Gradient{diff(0, x), diff(1, y), diff(2, z)};
}

namespace {

// (sum + 2^23) >> 24 as a floor, whatever the sign of the sum.
int32_t RoundShift24(int64_t sum) {
  const int64_t v = sum + (int64_t{1} << 23);
  const int64_t d = int64_t{1} << 24;
  const int64_t q = v >= 0 ? v / d : -((-v + d - 1) / d);
  return static_cast<int32_t>(q);
}

double Dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

std::array<double, 3> Normalized(const std::array<double, 3>& v) {
  const double n = std::sqrt(Dot(v, v));
  return {v[0] / n, v[1] / n, v[2] / n};
}

// Q(x) = min(255, floor(128 x + 0.5)).
uint32_t Quantize(double x) {
  const double q = std::floor(128.0 * x + 0.5);
  if (q <= 0) return 0;
  return q >= 255 ? 255u : static_cast<uint32_t>(q);
}

}  // namespace

Gradient SampleGradient(const Volume& vol, int64_t px, int64_t py, int64_t pz) {
  const int64_t p[3] = {px, py, pz};
  uint32_t c[3][2];
  int64_t w[3][2];
  for (int a = 0; a < 3; ++a) {
    c[a][0] = static_cast<uint32_t>(p[a] >> 16);
    c[a][1] = std::min(c[a][0] + 1, vol.dim(a) - 1);
    const int64_t f = (p[a] >> 8) & 255;
    w[a][0] = 256 - f;
    w[a][1] = f;
  }
  int64_t sum[3] = {0, 0, 0};
  for (int zc = 0; zc < 2; ++zc) {
    for (int yc = 0; yc < 2; ++yc) {
      for (int xc = 0; xc < 2; ++xc) {
        const int64_t wt = w[0][xc] * w[1][yc] * w[2][zc];
        if (wt == 0) continue;
        const Gradient g = VoxelGradient(vol, c[0][xc], c[1][yc], c[2][zc]);
        sum[0] += wt * g.x;
        sum[1] += wt * g.y;
        sum[2] += wt * g.z;
      }
    }
  }
  return Gradient{RoundShift24(sum[0]), RoundShift24(sum[1]), RoundShift24(sum[2])};
}

std::array<double, 3> CellDirection(uint32_t index) {
  const double half = kDirCells / 2;
  double px = ((index % kDirCells) + 0.5) / half - 1;
  double py = ((index / kDirCells) + 0.5) / half - 1;
  const double pz = 1 - std::fabs(px) - std::fabs(py);
  if (pz < 0) {
    const double qx = (px < 0 ? -1 : 1) * (1 - std::fabs(py));
    const double qy = (py < 0 ? -1 : 1) * (1 - std::fabs(px));
    px = qx;
    py = qy;
  }
  return Normalized({px, py, pz});
}

uint16_t ReflectanceEntry(const ShadeSetup& s, const std::array<double, 3>& viewer,
                          uint32_t index) {
  if (!s.shade) return static_cast<uint16_t>(kFactorOne << 8);
  const Material& m = s.material;
  if (index >= kDirZero) {
    return static_cast<uint16_t>(Quantize(m.ka + m.kd) << 8);
  }
  const std::array<double, 3> light = s.light ? *s.light : viewer;
  const std::array<double, 3> g = CellDirection(index);
  std::array<double, 3> n = Normalized(
      {-g[0] / s.spacing[0], -g[1] / s.spacing[1], -g[2] / s.spacing[2]});
  if (s.two_sided && Dot(n, viewer) < 0) n = {-n[0], -n[1], -n[2]};
  const double nl = Dot(n, light);
  if (nl <= 0) return static_cast<uint16_t>(Quantize(m.ka) << 8);
  const std::array<double, 3> sum = {light[0] + viewer[0], light[1] + viewer[1],
                                     light[2] + viewer[2]};
  double spec = 0;
  if (sum[0] != 0 || sum[1] != 0 || sum[2] != 0) {
    spec = std::pow(std::max(0.0, Dot(n, Normalized(sum))), m.p);
  }
  return static_cast<uint16_t>(Quantize(m.ka + m.kd * nl) << 8 | Quantize(m.ks * spec));
}

ShadeTables MakeShadeTables(const ShadeSetup& s,
                            const std::array<double, 3>& viewer) {
  ShadeTables t;
  t.shade = s.shade;
  t.gradient_opacity = !s.gradient_opacity.empty();
  t.reflect.assign(kDirEntries, static_cast<uint16_t>(kFactorOne << 8));
  if (s.shade) {
    for (uint32_t e = 0; e < kDirEntries; ++e) t.reflect[e] = ReflectanceEntry(s, viewer, e);
  }
  t.fg.fill(static_cast<uint8_t>(kFactorOne));
  if (t.gradient_opacity) {
    if (s.gradient_opacity.size() != kMagEntries) {
      throw Error("gradient opacity: " + std::to_string(s.gradient_opacity.size()) +
                  " factors, expected 256");
    }
    for (uint32_t m = 0; m < kMagEntries; ++m) {
      if (s.gradient_opacity[m] > kFactorOne) {
        throw Error("gradient opacity: factor " + std::to_string(s.gradient_opacity[m]) +
                    " at M = " + std::to_string(m) + " is above 128");
      }
      t.fg[m] = s.gradient_opacity[m];
    }
  }
  return t;
}

}  // namespace vrc::host
