// SPDX-License-Identifier: MIT
// ClearCells (software_internal.h): the 4^3 cells by which the AVX-512 any-
// view stream cuts its rays' clear ends (software_view_avx512.cc,
// TrimRays), built in AVX-512 BW, 32 voxels a vector.
#include "host/engines/software/software_internal.h"

#if VRC_HAVE_X86

#include <immintrin.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <memory>
#include <utility>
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

// The block row (by, bz) and its up to four cell rows (cells 2 bz + iz, 2 by
// + iy), at every x: 32 voxels a vector. Each voxel row is read once, into
// the extrema of its group of rows on y and z (0 .. 3, 4, 5 .. 7 and 8 from
// the block's first: the block is groups 0 .. 2, its first cells 0 .. 1 and
// its second 1 .. 3, the cells' voxel more on the + side being group 3),
// clipped to the volume. `row` holds ten values an x: the block's least and
// greatest, then each cell's (1 + 2 iz + iy).
VRC_CELLS512 static void BlockCellRow(const Volume& vol, uint32_t by, uint32_t bz,
                                      uint16_t* row) {
  static_assert(kBlockEdge == 2 * kCellEdge, "two cells a block's edge");
  const auto& n = vol.dims();
  const uint32_t nx = n[0], ny = n[1], nz = n[2];
  const uint16_t* vox = vol.data();
  const uint64_t sy = nx, sz = uint64_t{nx} * ny;
  constexpr uint32_t kFrom[5] = {0, 4, 5, 8, 9};  // each group's first row
  const uint32_t y0 = kBlockEdge * by, z0 = kBlockEdge * bz;
  for (uint32_t x = 0; x < nx; x += 32) {
    const __mmask32 m = nx - x >= 32 ? ~__mmask32{0}
                                     : (__mmask32{1} << (nx - x)) - 1;
    const __m512i none_lo = _mm512_set1_epi16(-1), none_hi = _mm512_setzero_si512();
    __m512i lo[5], hi[5];
    for (int k = 0; k < 5; ++k) {
      lo[k] = none_lo;
      hi[k] = none_hi;
    }
    for (int gz = 0; gz < 4; ++gz) {
      const uint32_t za = z0 + kFrom[gz], zb = std::min(z0 + kFrom[gz + 1], nz);
      if (za >= zb) break;
      __m512i rlo[4], rhi[4];
      for (int gy = 0; gy < 4; ++gy) {
        rlo[gy] = none_lo;
        rhi[gy] = none_hi;
        const uint32_t ya = y0 + kFrom[gy], yb = std::min(y0 + kFrom[gy + 1], ny);
        for (uint32_t z = za; z < zb; ++z) {
          for (uint32_t y = ya; y < yb; ++y) {
            const __m512i v = _mm512_maskz_loadu_epi16(m, vox + x + y * sy + z * sz);
            rlo[gy] = _mm512_min_epu16(rlo[gy], v);
            rhi[gy] = _mm512_max_epu16(rhi[gy], v);
          }
        }
      }
      // Over y: the block's rows, its first cells' and its second's.
      const __m512i mid_lo = _mm512_min_epu16(rlo[1], rlo[2]);
      const __m512i mid_hi = _mm512_max_epu16(rhi[1], rhi[2]);
      const __m512i ylo[3] = {_mm512_min_epu16(rlo[0], mid_lo),
                              _mm512_min_epu16(rlo[0], rlo[1]),
                              _mm512_min_epu16(mid_lo, rlo[3])};
      const __m512i yhi[3] = {_mm512_max_epu16(rhi[0], mid_hi),
                              _mm512_max_epu16(rhi[0], rhi[1]),
                              _mm512_max_epu16(mid_hi, rhi[3])};
      if (gz <= 2) {
        lo[0] = _mm512_min_epu16(lo[0], ylo[0]);
        hi[0] = _mm512_max_epu16(hi[0], yhi[0]);
      }
      for (int iz = 0; iz < 2; ++iz) {
        if (iz == 0 ? gz > 1 : gz < 1) continue;
        for (int iy = 0; iy < 2; ++iy) {
          const int k = 1 + 2 * iz + iy;
          lo[k] = _mm512_min_epu16(lo[k], ylo[1 + iy]);
          hi[k] = _mm512_max_epu16(hi[k], yhi[1 + iy]);
        }
      }
    }
    for (int k = 0; k < 5; ++k) {
      _mm512_mask_storeu_epi16(row + (2 * k) * uint64_t{nx} + x, m, lo[k]);
      _mm512_mask_storeu_epi16(row + (2 * k + 1) * uint64_t{nx} + x, m, hi[k]);
    }
  }
}

BlocksAndCells BuildBlocksAndCells(const Volume& vol, int threads, const ViewJob* ends) {
  const auto& n = vol.dims();
  const uint32_t nx = n[0], ny = n[1], nz = n[2];
  auto cells = std::make_shared<CellRanges>();
  cells->cx = (nx - 1) / kCellEdge + 1;
  cells->cy = (ny - 1) / kCellEdge + 1;
  cells->cz = (nz - 1) / kCellEdge + 1;
  cells->dims = n;
  cells->lo.resize(uint64_t{cells->cx} * cells->cy * cells->cz);
  cells->hi.resize(cells->lo.size());
  std::array<uint32_t, 3> nb{};
  for (int a = 0; a < 3; ++a) nb[a] = (n[a] + kBlockEdge - 1) / kBlockEdge;
  std::vector<uint16_t> minmax(uint64_t{nb[0]} * nb[1] * nb[2] * 2);
  // As MinMaxBlocks shares its pass out: one thread below a megavoxel.
  int t = std::clamp<int>(ResolveThreads(threads), 1, static_cast<int>(nb[2]));
  if (uint64_t{nx} * ny * nz < (uint64_t{1} << 20)) t = 1;
  CellRanges& c = *cells;
  std::shared_ptr<ClearCells> clear;
  uint8_t* flag = nullptr;
  const int32_t clear_lo = ends ? ends->clear_lo : -1;
  const int32_t clear_hi = ends ? ends->clear_hi : INT32_MAX;
  if (ends) {
    clear = std::make_shared<ClearCells>();
    clear->nx = c.cx;
    clear->nxy = c.cx * c.cy;
    clear->flag.assign(c.lo.size() + 4, 0);
    flag = clear->flag.data();
  }
  ParallelFor(nb[2], t, [&](uint32_t bz) {
    std::vector<uint16_t> row(10 * uint64_t{nx});
    for (uint32_t by = 0; by < nb[1]; ++by) {
      BlockCellRow(vol, by, bz, row.data());
      // Over x: the block's eight voxels, each cell's four and one more.
      for (uint32_t bx = 0; bx < nb[0]; ++bx) {
        const uint32_t x0 = kBlockEdge * bx, x1 = std::min(x0 + kBlockEdge, nx);
        uint16_t a = row[x0], b = row[nx + x0];
        for (uint32_t x = x0 + 1; x < x1; ++x) {
          a = std::min(a, row[x]);
          b = std::max(b, row[nx + x]);
        }
        const uint64_t i = bx + uint64_t{nb[0]} * (by + uint64_t{nb[1]} * bz);
        minmax[2 * i] = a;
        minmax[2 * i + 1] = b;
      }
      for (uint32_t iz = 0; iz < 2; ++iz) {
        const uint32_t cz = 2 * bz + iz;
        if (cz >= c.cz) continue;
        for (uint32_t iy = 0; iy < 2; ++iy) {
          const uint32_t cy = 2 * by + iy;
          if (cy >= c.cy) continue;
          const uint16_t* rlo = row.data() + 2 * (1 + 2 * iz + iy) * uint64_t{nx};
          const uint16_t* rhi = rlo + nx;
          const uint64_t r = uint64_t{cz} * c.cy + cy;
          for (uint32_t cx = 0; cx < c.cx; ++cx) {
            const uint32_t x0 = kCellEdge * cx, x1 = std::min(x0 + kCellEdge, nx - 1);
            uint16_t a = rlo[x0], b = rhi[x0];
            for (uint32_t x = x0 + 1; x <= x1; ++x) {
              a = std::min(a, rlo[x]);
              b = std::max(b, rhi[x]);
            }
            c.lo[r * c.cx + cx] = a;
            c.hi[r * c.cx + cx] = b;
            // As BuildClearCells.
            if (flag) flag[r * c.cx + cx] = b <= clear_lo || a >= clear_hi ? 1 : 0;
          }
        }
      }
    }
  });
  return {std::make_shared<const MinMaxBlocks>(n, std::move(minmax)), cells, clear};
}

// The Chebyshev distance is separable: the distance over the axes a, b, c
// is min over c' of max(|c - c'|, the distance over a and b in the plane
// c'), so each pass takes, along its axis, the least of max(|o|, the
// previous pass's value o cells away) over |o| < kMaxCellRadius (a cell
// outside counts as kMaxCellRadius: clear), 64 cells of a row a vector.
VRC_CELLS512 void CellRadii(uint32_t cx, uint32_t cy, uint32_t cz, ClearCells* cells) {
  const int64_t n = int64_t{cx} * cy * cz;
  const __m512i cap = _mm512_set1_epi8(static_cast<char>(kMaxCellRadius));
  std::vector<uint8_t> tmp(static_cast<size_t>(n));
  uint8_t* f = cells->flag.data();
  for (int64_t i = 0; i < n; ++i) f[i] = f[i] != 0 ? kMaxCellRadius : 0;
  const uint32_t dims[3] = {cx, cy, cz};
  const int64_t stride[3] = {1, cx, int64_t{cx} * cy};
  uint8_t* from = f;
  uint8_t* to = tmp.data();
  for (int axis = 0; axis < 3; ++axis) {
    for (uint32_t z = 0; z < cz; ++z) {
      for (uint32_t y = 0; y < cy; ++y) {
        const int64_t row = y * stride[1] + z * stride[2];
        const int64_t at = axis == 1 ? y : axis == 2 ? z : 0;
        for (uint32_t x = 0; x < cx; x += 64) {
          const uint32_t w = std::min<uint32_t>(64, cx - x);
          const __mmask64 m = w == 64 ? ~__mmask64{0} : (__mmask64{1} << w) - 1;
          const uintptr_t base = reinterpret_cast<uintptr_t>(from + row + x);
          const auto at_offset = [base](int64_t o) {
            return reinterpret_cast<const void*>(base + static_cast<uintptr_t>(o));
          };
          __m512i acc = _mm512_maskz_loadu_epi8(m, at_offset(0));
          for (int32_t o = 1; o < kMaxCellRadius; ++o) {
            const __m512i d = _mm512_set1_epi8(static_cast<char>(o));
            for (int32_t s = -1; s <= 1; s += 2) {
              __mmask64 in = m;
              if (axis == 0) {
                // The lanes l whose cell x + l + s o lies in the row.
                const int64_t lo = std::max<int64_t>(0, -(int64_t{x} + s * o));
                const int64_t hi = std::min<int64_t>(w, int64_t{cx} - x - s * o);
                if (lo >= hi) continue;
                const __mmask64 below_hi = hi >= 64 ? ~__mmask64{0} : (__mmask64{1} << hi) - 1;
                in = m & below_hi & ~((__mmask64{1} << lo) - 1);
              } else if (at + s * o < 0 || at + s * o >= dims[axis]) {
                continue;
              }
              const __m512i v =
                  _mm512_mask_loadu_epi8(cap, in, at_offset(s * o * stride[axis]));
              acc = _mm512_min_epu8(acc, _mm512_max_epu8(v, d));
            }
          }
          _mm512_mask_storeu_epi8(to + row + x, m, acc);
        }
      }
    }
    std::swap(from, to);
  }
  // Three passes: the last one's values are in `tmp` (from).
  std::copy(from, from + n, f);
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
