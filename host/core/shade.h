// SPDX-License-Identifier: MIT
// Shading by lookup tables and the MIP modes (docs/DATAPATH.md "Shading"):
// the gradient on the grid and at a Q16 point, its direction index (the
// 128 x 128 octahedral map and the zero entry) and magnitude index, the
// reflectance map and gradient-opacity table the host fills once a render,
// and the shaded entry. Every engine shades through these functions' rules.
#ifndef VRC_HOST_CORE_SHADE_H_
#define VRC_HOST_CORE_SHADE_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "host/core/datapath.h"
#include "host/core/volume.h"

namespace vrc::host {

inline constexpr uint32_t kDirCells = 128;              // octahedral map side
inline constexpr uint32_t kDirZero = 128 * 128;         // a zero gradient: 16384
inline constexpr uint32_t kDirEntries = kDirZero + 1;   // 16385
inline constexpr uint32_t kMagEntries = 256;
inline constexpr uint32_t kFactorOne = 128;             // Fd, Fs, Fg: 128 = 1.0

// What a render composites: front to back (the 1998 datapath), or per ray
// the maximum / minimum sample value, looked up once (DATAPATH "MIP and MinIP").
enum class RenderMode { kComposite, kMip, kMinip };
const char* RenderModeName(RenderMode m);
// "composite", "mip", "minip"; throws UsageError naming `option` otherwise.
RenderMode ParseRenderMode(const std::string& s, const std::string& option);

struct Gradient {
  int32_t x = 0, y = 0, z = 0;
  bool operator==(const Gradient& o) const {
    return x == o.x && y == o.y && z == o.z;
  }
};

// The central difference at voxel (x, y, z), the neighbour clamped.
Gradient VoxelGradient(const Volume& vol, uint32_t x, uint32_t y, uint32_t z);
// The gradient at an inside Q16 point: the eight corners' voxel gradients
// with the trilinear value's 8-bit weights, (sum + 2^23) >> 24 (a floor).
Gradient SampleGradient(const Volume& vol, int64_t px, int64_t py, int64_t pz);
// The direction index 0 .. 16384 (16384: zero gradient). (Inline, as the
// other per-sample functions: every shaded sample of every engine calls it.)
inline uint32_t DirectionIndex(const Gradient& g) {
  const int64_t ax = g.x < 0 ? -int64_t{g.x} : g.x, ay = g.y < 0 ? -int64_t{g.y} : g.y;
  const int64_t l = ax + ay + (g.z < 0 ? -int64_t{g.z} : g.z);
  if (l == 0) return kDirZero;
  int64_t x = g.x, y = g.y;
  if (g.z < 0) {  // the lower half folded over the diagonals, sgn(0) = +1
    x = g.x < 0 ? ay - l : l - ay;
    y = g.y < 0 ? ax - l : l - ax;
  }
  // 0 <= X + L <= 2L < 2^19, so the numerators fit 32 bits (faster divisions).
  const uint32_t lu = static_cast<uint32_t>(l), top = kDirCells - 1;
  const uint32_t i = static_cast<uint32_t>(x + l) * (kDirCells / 2) / lu;
  const uint32_t j = static_cast<uint32_t>(y + l) * (kDirCells / 2) / lu;
  return (j < top ? j : top) * kDirCells + (i < top ? i : top);
}
// The unit direction of cell `index` (< kDirZero): its centre.
std::array<double, 3> CellDirection(uint32_t index);
// min(isqrt(|G|^2) >> (voxel_bits - 8), 255).
inline uint32_t MagnitudeIndex(const Gradient& g, int voxel_bits) {
  const uint64_t sq = static_cast<uint64_t>(int64_t{g.x} * g.x + int64_t{g.y} * g.y +
                                            int64_t{g.z} * g.z);
  // The floor of the square root: the double's estimate, corrected.
  uint64_t r = static_cast<uint64_t>(std::sqrt(static_cast<double>(sq)));
  while (r * r > sq) --r;
  while ((r + 1) * (r + 1) <= sq) ++r;
  const uint64_t m = r >> (voxel_bits - 8);
  return m > kMagEntries - 1 ? kMagEntries - 1 : static_cast<uint32_t>(m);
}

struct Material {
  double ka = 0.2, kd = 0.7, ks = 0.3, p = 20;  // ka, kd, ks 0..1; p 1..128
};

// What a render's shading is, as the user asked for it, in world terms.
// The viewer's direction comes from the render's view (ViewerDirection).
struct ShadeSetup {
  bool shade = false;  // the reflectance map (else Fd = 128, Fs = 0)
  // Unit world direction towards the light; empty: a headlight (= viewer).
  std::optional<std::array<double, 3>> light;
  Material material;
  bool two_sided = false;
  // The spacing the picture uses (1, 1, 1 for --basis or --no-aspect).
  std::array<double, 3> spacing = {1, 1, 1};
  // Gradient opacity: 256 factors 0..128; empty: off (every Fg = 128).
  std::vector<uint8_t> gradient_opacity;
  bool active() const { return shade || !gradient_opacity.empty(); }
};

// The integer tables a fixed-point engine (and the board) uses.
struct ShadeTables {
  std::vector<uint16_t> reflect;         // kDirEntries words Fd << 8 | Fs
  std::array<uint8_t, kMagEntries> fg;   // Fg per magnitude index
  bool shade = false, gradient_opacity = false;
};

// Builds the tables for a viewer direction (unit, world, towards the viewer).
ShadeTables MakeShadeTables(const ShadeSetup& s,
                            const std::array<double, 3>& viewer);
// (Fd, Fs) of one entry, as MakeShadeTables computes it.
uint16_t ReflectanceEntry(const ShadeSetup& s, const std::array<double, 3>& viewer,
                          uint32_t index);

// The shaded entry (a', R', G', B') of a packed table entry.
inline uint32_t ShadeEntry(uint32_t entry, uint32_t fd, uint32_t fs, uint32_t fg,
                           Rounding rounding) {
  const uint32_t h = rounding == Rounding::kNearest ? 64u : 0u;
  const uint32_t spec = 255 * fs + h;
  const auto colour = [fd, spec](uint32_t x) {
    const uint32_t c = (x * fd + spec) >> 7;
    return c < 255u ? c : 255u;
  };
  return PackEntry(colour(EntryR(entry)), colour(EntryG(entry)), colour(EntryB(entry)),
                   (EntryA(entry) * fg + h) >> 7);
}

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_SHADE_H_
