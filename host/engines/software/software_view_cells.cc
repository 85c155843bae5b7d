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

// The least and greatest voxel each cell of a kept block's row of cells
// (y, z) reads, x .. x + kPer - 1 of them (the row's voxels from x0 on, 32
// a vector, its rows over y and z: the cells and a voxel more on the + side).
VRC_CELLS512 static void ModeCellRow(const Volume& vol, uint32_t x0, uint32_t y,
                                     uint32_t z, uint32_t cells, uint16_t* lo,
                                     uint16_t* hi) {
  const auto& n = vol.dims();
  const uint64_t sy = n[0], sz = uint64_t{n[0]} * n[1];
  const uint32_t x1 = std::min(x0 + kCellEdge * cells, n[0] - 1);
  const __mmask32 m = (__mmask32{1} << (x1 - x0 + 1)) - 1;
  __m512i mn = _mm512_set1_epi16(-1), mx = _mm512_setzero_si512();
  const uint32_t y1 = std::min(kCellEdge * (y + 1), n[1] - 1);
  const uint32_t z1 = std::min(kCellEdge * (z + 1), n[2] - 1);
  for (uint32_t vz = kCellEdge * z; vz <= z1; ++vz) {
    for (uint32_t vy = kCellEdge * y; vy <= y1; ++vy) {
      const __m512i v = _mm512_maskz_loadu_epi16(m, vol.data() + x0 + vy * sy + vz * sz);
      mn = _mm512_mask_min_epu16(mn, m, mn, v);
      mx = _mm512_max_epu16(mx, v);
    }
  }
  alignas(64) uint16_t a[32], b[32];
  _mm512_store_si512(a, mn);
  _mm512_store_si512(b, mx);
  for (uint32_t c = 0; c < cells; ++c) {
    uint16_t l = 0xffff, h = 0;
    for (uint32_t x = kCellEdge * c; x <= kCellEdge * (c + 1) && x0 + x <= x1; ++x) {
      l = std::min(l, a[x]);
      h = std::max(h, b[x]);
    }
    lo[c] = l;
    hi[c] = h;
  }
}

void BuildModeCells(const Volume& vol, const ViewSkip& skip, const ViewJob& j,
                    bool max, int threads, std::vector<uint32_t>* out,
                    uint32_t* cnx, uint32_t* cnxy) {
  const auto& n = vol.dims();
  const uint32_t cx = (n[0] - 1) / kCellEdge + 1, cy = (n[1] - 1) / kCellEdge + 1;
  const uint32_t cz = (n[2] - 1) / kCellEdge + 1;
  const auto& nb = skip.blocks();
  const uint8_t* flags = skip.flags();
  constexpr uint32_t kPer = kBlockEdge / kCellEdge;  // cells a block's edge
  out->assign(uint64_t{cx} * cy * cz + 4, 0);
  *cnx = cx;
  *cnxy = cx * cy;
  // Slab by slab of blocks on the threads (each writes its own cells).
  ParallelFor(nb[2], threads, [&](uint32_t bz) {
    for (uint32_t by = 0; by < nb[1]; ++by) {
      for (uint32_t bx = 0; bx < nb[0]; ++bx) {
        const uint32_t radius =
            flags[bx + uint64_t{nb[0]} * (by + uint64_t{nb[1]} * bz)] & ViewSkip::kSkipBits;
        const uint32_t x0 = kPer * bx, cells = std::min(kPer, cx - x0);
        for (uint32_t z = kPer * bz; z < std::min(kPer * (bz + 1), cz); ++z) {
          for (uint32_t y = kPer * by; y < std::min(kPer * (by + 1), cy); ++y) {
            uint32_t* w = out->data() + x0 + uint64_t{cx} * (y + uint64_t{cy} * z);
            if (radius != 0) {  // no voxel read
              for (uint32_t c = 0; c < cells; ++c) w[c] = radius;
              continue;
            }
            uint16_t lo[kPer], hi[kPer];
            ModeCellRow(vol, kCellEdge * x0, y, z, cells, lo, hi);
            for (uint32_t c = 0; c < cells; ++c) {
              const bool clear = static_cast<int32_t>(hi[c]) <= j.clear_lo ||
                                 static_cast<int32_t>(lo[c]) >= j.clear_hi;
              w[c] = (clear ? 32u : 0u) | (max ? hi[c] : 0xffffu ^ lo[c]) << 16;
            }
          }
        }
      }
    }
  });
}

#pragma GCC diagnostic pop

}  // namespace vrc::host::software

#endif  // VRC_HAVE_X86
