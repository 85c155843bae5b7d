// SPDX-License-Identifier: MIT
#include "host/core/gradient_volume.h"

#include <algorithm>
#include <string>

#include "host/core/error.h"
#include "host/core/thread_pool.h"

namespace vrc::host {

namespace {

uint64_t CheckedSize(const Volume& vol) {
  if (vol.size() > GradientVolume::kMaxVoxels) {
    throw Error("--shade: the gradients of " + std::to_string(vol.size()) +
                " voxels would take " + std::to_string(vol.size() * 12 >> 20) +
                " MiB; at most " + std::to_string(GradientVolume::kMaxVoxels) +
                " voxels are shaded (resample or crop the volume)");
  }
  return 3 * vol.size();
}

}  // namespace

GradientVolume::GradientVolume(const Volume& vol, int threads)
    : dims_(vol.dims()), bits_(vol.bits()), g_(CheckedSize(vol)) {
  const uint32_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
  const uint16_t* v = vol.data();
  const int64_t sy = nx, sz = int64_t{nx} * ny;
  // One z slice a task: the central differences, the neighbours clamped.
  ParallelFor(nz, threads, [&](uint32_t z) {
    const int64_t zm = z > 0 ? -sz : 0, zp = z + 1 < nz ? sz : 0;
    for (uint32_t y = 0; y < ny; ++y) {
      const int64_t ym = y > 0 ? -sy : 0, yp = y + 1 < ny ? sy : 0;
      const uint64_t row = vol.Index(0, y, z);
      const uint16_t* r = v + row;
      int32_t* out = &g_[3 * row];
      for (uint32_t x = 0; x < nx; ++x, out += 3) {
        const int64_t xm = x > 0 ? -1 : 0, xp = x + 1 < nx ? 1 : 0;
        out[0] = int32_t{r[x + xp]} - int32_t{r[x + xm]};
        out[1] = int32_t{r[x + yp]} - int32_t{r[x + ym]};
        out[2] = int32_t{r[x + zp]} - int32_t{r[x + zm]};
      }
    }
  });
}

std::array<double, 3> GradientVolume::SampleExact(const Q16Point& p) const {
  uint32_t c0[3], c1[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    c0[a] = static_cast<uint32_t>(p[a] >> 16);
    c1[a] = std::min(c0[a] + 1, dims_[a] - 1);
    f[a] = static_cast<double>(p[a] & 0xffff) / 65536.0;
  }
  std::array<double, 3> sum = {0, 0, 0};
  for (int zc = 0; zc < 2; ++zc) {
    const uint32_t z = zc ? c1[2] : c0[2];
    const double wz = zc ? f[2] : 1 - f[2];
    for (int yc = 0; yc < 2; ++yc) {
      const uint32_t y = yc ? c1[1] : c0[1];
      const double wyz = (yc ? f[1] : 1 - f[1]) * wz;
      for (int xc = 0; xc < 2; ++xc) {
        const uint32_t x = xc ? c1[0] : c0[0];
        const double w = (xc ? f[0] : 1 - f[0]) * wyz;
        const int32_t* q = &g_[3 * (x + uint64_t{dims_[0]} * (y + uint64_t{dims_[1]} * z))];
        for (int c = 0; c < 3; ++c) sum[c] += w * q[c];
      }
    }
  }
  return sum;
}

NeighbourBounds::NeighbourBounds(const MinMaxBlocks& blocks) : nb_(blocks.blocks()) {
  mm_.assign(2 * blocks.count(), 0);
  for (uint32_t bz = 0; bz < nb_[2]; ++bz) {
    for (uint32_t by = 0; by < nb_[1]; ++by) {
      for (uint32_t bx = 0; bx < nb_[0]; ++bx) {
        uint16_t lo = 0xffff, hi = 0;
        for (uint32_t z = bz; z <= std::min(bz + 1, nb_[2] - 1); ++z) {
          for (uint32_t y = by; y <= std::min(by + 1, nb_[1] - 1); ++y) {
            for (uint32_t x = bx; x <= std::min(bx + 1, nb_[0] - 1); ++x) {
              const uint64_t i = blocks.Index(x, y, z);
              lo = std::min(lo, blocks.min(i));
              hi = std::max(hi, blocks.max(i));
            }
          }
        }
        const uint64_t b = blocks.Index(bx, by, bz);
        mm_[2 * b] = lo;
        mm_[2 * b + 1] = hi;
      }
    }
  }
}

}  // namespace vrc::host
