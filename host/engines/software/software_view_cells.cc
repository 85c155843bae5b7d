// SPDX-License-Identifier: MIT
// ClearCells (software_internal.h): the 4^3 cells by which the AVX-512 any-
// view stream cuts its rays' clear ends (software_view_avx512.cc,
// TrimRays), built in AVX-512 BW, 32 voxels a vector.
#include "host/engines/software/software_internal.h"

#if VRC_HAVE_X86

#include <immintrin.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace vrc::host::software {

#define VRC_CELLS512 __attribute__((target("avx2,avx512f,avx512bw")))

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_epi32(), which
// its own -Wmaybe-uninitialized then reports at every use once inlined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// The least and greatest voxel over z and y of the cells of slab bz, at
// every x: 32 voxels a vector.
// The least and greatest voxel over z and y of the cells of row (by, bz),
// at every x: 32 voxels a vector.
VRC_CELLS512 static void CellRow(const Volume& vol, uint32_t by, uint32_t bz,
                                 uint16_t* lo, uint16_t* hi) {
  const auto& n = vol.dims();
  const uint32_t nx = n[0], ny = n[1], nz = n[2];
  const uint16_t* vox = vol.data();
  const uint64_t sy = nx, sz = uint64_t{nx} * ny;
  const uint32_t z0 = kCellEdge * bz, z1 = std::min(z0 + kCellEdge, nz - 1);
  const uint32_t y0 = kCellEdge * by, y1 = std::min(y0 + kCellEdge, ny - 1);
  for (uint32_t x = 0; x < nx; x += 32) {
    const __mmask32 m = nx - x >= 32 ? ~__mmask32{0}
                                     : (__mmask32{1} << (nx - x)) - 1;
    __m512i mn = _mm512_set1_epi16(-1), mx = _mm512_setzero_si512();
    for (uint32_t z = z0; z <= z1; ++z) {
      for (uint32_t y = y0; y <= y1; ++y) {
        const __m512i v =
            _mm512_maskz_loadu_epi16(m, vox + x + y * sy + z * sz);
        mn = _mm512_min_epu16(mn, v);
        mx = _mm512_max_epu16(mx, v);
      }
    }
    _mm512_mask_storeu_epi16(lo + x, m, mn);
    _mm512_mask_storeu_epi16(hi + x, m, mx);
  }
}

VRC_CELLS512 CellRanges::CellRanges(const Volume& vol, int threads) {
  const auto& n = vol.dims();
  const uint32_t nx = n[0], ny = n[1], nz = n[2];
  cx = (nx - 1) / kCellEdge + 1;
  cy = (ny - 1) / kCellEdge + 1;
  cz = (nz - 1) / kCellEdge + 1;
  dims = n;
  lo.resize(uint64_t{cx} * cy * cz);
  hi.resize(lo.size());
  // Slab by slab on the threads: each row of cells over z and y, then over
  // x (a voxel more on the + side, as over y and z).
  ParallelFor(cz, threads, [&](uint32_t bz) {
    std::vector<uint16_t> rlo(nx), rhi(nx);
    for (uint32_t by = 0; by < cy; ++by) {
      CellRow(vol, by, bz, rlo.data(), rhi.data());
      const uint64_t r = uint64_t{bz} * cy + by;
      for (uint32_t bx = 0; bx < cx; ++bx) {
        const uint32_t x0 = kCellEdge * bx, x1 = std::min(x0 + kCellEdge, nx - 1);
        uint16_t a = rlo[x0], b = rhi[x0];
        for (uint32_t x = x0 + 1; x <= x1; ++x) {
          a = std::min(a, rlo[x]);
          b = std::max(b, rhi[x]);
        }
        lo[r * cx + bx] = a;
        hi[r * cx + bx] = b;
      }
    }
  });
}

void BuildClearCells(const CellRanges& r, const ViewJob& j, ClearCells* out) {
  // Whether each cell's range lies in a clear end of the table.
  const int32_t clear_lo = j.clear_lo, clear_hi = j.clear_hi;
  out->nx = r.cx;
  out->nxy = r.cx * r.cy;
  const uint64_t n = r.lo.size();
  out->flag.assign(n + 4, 0);
  for (uint64_t i = 0; i < n; ++i) {
    out->flag[i] = r.hi[i] <= clear_lo || r.lo[i] >= clear_hi ? 1 : 0;
  }
}

#pragma GCC diagnostic pop

}  // namespace vrc::host::software

#endif  // VRC_HAVE_X86
