// SPDX-License-Identifier: MIT
// The software engine at any view direction in AVX-512: sixteen neighbouring
// rays along u of one image row in lanes, stepping k together as the AVX2
// path (software_view_avx2.cc) does, each lane masked to its own inside
// interval and to the samples skipping keeps. What AVX-512 changes:
//   - Every load is a hardware gather under a lane mask, so the lanes that
//     have no sample read nothing, and the neighbours at y0 + 1 or z0 + 1
//     are simply not read where y0 = N - 1 or z0 = N - 1 (the point is
//     inside, so the fraction there is 0 and the neighbour's weight is 0).
//   - The last stage of the trilinear value is two vpmaddwd instead of four
//     32-bit multiplies. With the x stage's voxels less 32768 (the AVX2
//     path's trick), the y stage's sums come out exactly as the signed
//     32-bit Y' = Y - 2^31. Split Y' = 2^16 hw + lw with lw the signed low
//     half and hw = (Y' + 2^15) >> 16 (both fit 16 bits, since Y' <= 2^31 -
//     2^16); with H and L the z weights' dot products of the hw and lw pairs,
//     the sum is 2^16 H + L + 2^39, and
//       s = (sum + 2^23) >> 24 = (H + 2^23 + ((L + 2^23) >> 16)) >> 8
//     (L + 2^23 lies in [0, 2^24), so the split floor is exact).
//   - Each step prefetches the rows its lanes will enter eight samples on
//     (software_view_band.h's PrefetchRows).
//   - The composite reads the volume's bricks (VolumeBricks) where the
//     caller keeps blocks (RenderView): a cell's voxels at four constant
//     offsets in one brick (Trilinear16Bricks); the shaded and MIP kinds,
//     whose gradients and cells read the volume, keep Trilinear16.
// Run where the CPU has AVX-512 F and BW (ChooseIsa). What each part costs
// on this machine: docs/NUMERICS.md, "Any view direction".
#include "host/engines/software/software_internal.h"
#include "host/engines/software/software_shade.h"
#include "host/engines/software/software_view_band.h"

#if VRC_HAVE_X86

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <vector>

namespace vrc::host::software {

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_epi32(), which
// its own -Wmaybe-uninitialized then reports at every use once inlined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#define VRC_VIEW512 __attribute__((target("avx2,bmi2,avx512f,avx512bw")))
#define VRC_VIEW512_INLINE \
  __attribute__((target("avx2,bmi2,avx512f,avx512bw"), always_inline)) inline

namespace {

constexpr uint32_t kLanes16 = 16;

struct Consts {
  __m512i one, max, h, stop, inc, m8, m16, hi16, c256, bias, half, r23;
  __m512i lut_lo, lut_hi;  // ViewJob's: the entries read (LutSpan)
  __m512i clear_lo, clear_hi;  // ViewJob's: the values of opacity 0
  __m512i cnx, cnxy;  // ClearCells' cells a row, a slice (0: none)
  __m512i nx1, ny1, nz1, sy, sz, nbx, nbxy;
  __m512i d[3];
  // Prefetching: kPrefetchAhead steps of D; 1 on the axes (y, z) where
  // the rays enter the row at y0 + 1 (the slice at z0 + 1), else 0; the
  // offset from the row entered to the other row of the cell.
  __m512i ahead[3], lead_y, lead_z;
  int32_t other_row = 0;
  // Leaping (GroupRun): LeapScale of D's components, 0 where one is 0.
  __m512 leap_scale[3];
  __m512i block_q16;  // 1 << kBlockQ16Shift
  // The bricks (VolumeBricks; 0 without): a brick's stride, a row's of
  // bricks, a slice's.
  __m512i bsx, bsy, bsz;
  bool leap_pos[3] = {false, false, false}, leap_axis[3] = {false, false, false};
};

// w0 | w1 << 16 for w1 = f, w0 = 256 - f.
VRC_VIEW512_INLINE __m512i PairWeights(__m512i f, const Consts& c) {
  return _mm512_sub_epi32(_mm512_add_epi32(_mm512_slli_epi32(f, 16), c.c256),
                          f);
}

// The contract's value from a cell's four x pairs of voxels (gij: the row
// at y0 + i, z0 + j) and the fractions (fx 256 for the pair (N - 2, N - 1)).
VRC_VIEW512_INLINE __m512i Blend16(__m512i g00, __m512i g10, __m512i g01,
                                   __m512i g11, __m512i fx, __m512i fy, __m512i fz,
                                   const Consts& c) {
  // x: each pair's w0 * v0 + w1 * v1 - 2^23 (the voxels less 32768).
  const __m512i wpx = PairWeights(fx, c);
  const __m512i x00 = _mm512_madd_epi16(_mm512_xor_si512(g00, c.bias), wpx);
  const __m512i x10 = _mm512_madd_epi16(_mm512_xor_si512(g10, c.bias), wpx);
  const __m512i x01 = _mm512_madd_epi16(_mm512_xor_si512(g01, c.bias), wpx);
  const __m512i x11 = _mm512_madd_epi16(_mm512_xor_si512(g11, c.bias), wpx);
  // y: Y' = Y - 2^31, exact as a signed 32-bit value (wy0 + fy = 256).
  const __m512i wy0 = _mm512_sub_epi32(c.c256, fy);
  const __m512i y0s = _mm512_add_epi32(_mm512_mullo_epi32(x00, wy0),
                                       _mm512_mullo_epi32(x10, fy));
  const __m512i y1s = _mm512_add_epi32(_mm512_mullo_epi32(x01, wy0),
                                       _mm512_mullo_epi32(x11, fy));
  // z: the (hw0, hw1) and (lw0, lw1) pairs against (wz0, fz).
  const __m512i hp = _mm512_ternarylogic_epi32(
      _mm512_srli_epi32(_mm512_add_epi32(y0s, c.half), 16),
      _mm512_add_epi32(y1s, c.half), c.hi16, 0xf8);  // A | (B & C)
  const __m512i lp = _mm512_ternarylogic_epi32(y0s, _mm512_slli_epi32(y1s, 16),
                                               c.m16, 0xec);  // (A & C) | B
  const __m512i wpz = PairWeights(fz, c);
  const __m512i hs = _mm512_madd_epi16(hp, wpz);
  const __m512i ls = _mm512_madd_epi16(lp, wpz);
  return _mm512_srli_epi32(
      _mm512_add_epi32(_mm512_add_epi32(hs, c.r23),
                       _mm512_srli_epi32(_mm512_add_epi32(ls, c.r23), 16)),
      8);
}

// The contract's value at the points p of the lanes in `todo` (anything in
// the others).
VRC_VIEW512_INLINE __m512i Trilinear16(const uint16_t* vox, const __m512i p[3],
                                       __mmask16 todo, const Consts& c) {
  __m512i x0 = _mm512_srai_epi32(p[0], 16);
  const __m512i y0 = _mm512_srai_epi32(p[1], 16);
  const __m512i z0 = _mm512_srai_epi32(p[2], 16);
  __m512i fx = _mm512_and_si512(_mm512_srli_epi32(p[0], 8), c.m8);
  const __m512i fy = _mm512_and_si512(_mm512_srli_epi32(p[1], 8), c.m8);
  const __m512i fz = _mm512_and_si512(_mm512_srli_epi32(p[2], 8), c.m8);
  // At x0 = N - 1 the pair (x0 - 1, x0) with weights (0, 256), so that no
  // read passes the row.
  const __mmask16 last_x = _mm512_cmpeq_epi32_mask(x0, c.nx1);
  x0 = _mm512_mask_sub_epi32(x0, last_x, x0, c.inc);
  fx = _mm512_mask_mov_epi32(fx, last_x, c.c256);
  const __mmask16 my = todo & _mm512_cmpgt_epi32_mask(c.ny1, y0);
  const __mmask16 mz = todo & _mm512_cmpgt_epi32_mask(c.nz1, z0);
  const __m512i idx =
      _mm512_add_epi32(x0, _mm512_add_epi32(_mm512_mullo_epi32(y0, c.sy),
                                            _mm512_mullo_epi32(z0, c.sz)));
  const __m512i i01 = _mm512_add_epi32(idx, c.sz);
  const __m512i zero = _mm512_setzero_si512();
  const __m512i g00 = _mm512_mask_i32gather_epi32(zero, todo, idx, vox, 2);
  const __m512i g10 = _mm512_mask_i32gather_epi32(
      zero, my, _mm512_add_epi32(idx, c.sy), vox, 2);
  const __m512i g01 = _mm512_mask_i32gather_epi32(zero, mz, i01, vox, 2);
  const __m512i g11 = _mm512_mask_i32gather_epi32(
      zero, my & mz, _mm512_add_epi32(i01, c.sy), vox, 2);
  return Blend16(g00, g10, g01, g11, fx, fy, fz, c);
}

// The lanes of `inside` whose sample the skipping keeps; *radius the
// gathered bytes (the low one a lane's block radii, ViewSkip::flags(); 0
// outside `inside`).
VRC_VIEW512_INLINE __mmask16 Kept(const uint8_t* flags, const __m512i p[3],
                                  __mmask16 inside, const Consts& c,
                                  __m512i* radius) {
  const __m512i bx = _mm512_srai_epi32(p[0], 16 + 3);
  const __m512i by = _mm512_srai_epi32(p[1], 16 + 3);
  const __m512i bz = _mm512_srai_epi32(p[2], 16 + 3);
  const __m512i b =
      _mm512_add_epi32(bx, _mm512_add_epi32(_mm512_mullo_epi32(by, c.nbx),
                                            _mm512_mullo_epi32(bz, c.nbxy)));
  // Four bytes from each block's flag (the flags end in four of padding).
  const __m512i f =
      _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), inside, b, flags, 1);
  *radius = f;
  return _mm512_mask_testn_epi32_mask(
      inside, f, _mm512_set1_epi32(ViewSkip::kSkipBits));
}

struct Lanes {
  __m512i a, r, g, b, n;
};

// min(acc + ((w * X + h) >> 7), max) for the channel X at bit `shift` of e.
VRC_VIEW512_INLINE __m512i Channel(__m512i acc, __m512i x, __m512i w,
                                   const Consts& c) {
  const __m512i d = _mm512_srli_epi32(
      _mm512_add_epi32(_mm512_mullo_epi32(w, _mm512_and_si512(x, c.m8)), c.h),
      7);
  return _mm512_min_epu32(_mm512_add_epi32(acc, d), c.max);
}

// One sample of the lanes in `todo` (its value v), per the contract, its
// entry through shade(e, active) first (ShadeAt, software_view_shade512.h).
struct Unshaded {
  VRC_VIEW512_INLINE __m512i operator()(__m512i e, __mmask16) const { return e; }
};
template <typename Shade = Unshaded>
VRC_VIEW512_INLINE void Composite16(Lanes& s, __m512i v, __mmask16 todo,
                                    const uint32_t* lut, const Consts& c,
                                    const Shade& shade = Shade()) {
  const __mmask16 active = todo & _mm512_cmpgt_epi32_mask(c.stop, s.a);
  const __m512i at = _mm512_min_epu32(_mm512_max_epu32(v, c.lut_lo), c.lut_hi);
  // A sample of opacity 0 changes no accumulator (w = 0, and h < 128): a
  // step whose every value lies in the table's clear ends only counts.
  const __mmask16 seen = _mm512_mask_cmplt_epi32_mask(
      _mm512_mask_cmpgt_epi32_mask(active, v, c.clear_lo), v, c.clear_hi);
  if (seen == 0) {
    s.n = _mm512_mask_add_epi32(s.n, active, s.n, c.inc);
    return;
  }
  const __m512i e = shade(
      _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), todo, at, lut, 4),
      active);
  const __m512i t = _mm512_sub_epi32(c.one, s.a);
  const __m512i w = _mm512_maskz_srli_epi32(
      active,
      _mm512_add_epi32(_mm512_mullo_epi32(t, _mm512_srli_epi32(e, 24)), c.h),
      7);
  s.n = _mm512_mask_add_epi32(s.n, active, s.n, c.inc);
  s.a = _mm512_add_epi32(s.a, w);
  s.r = Channel(s.r, _mm512_srli_epi32(e, 16), w, c);
  s.g = Channel(s.g, _mm512_srli_epi32(e, 8), w, c);
  s.b = Channel(s.b, e, w, c);
}

// The two rows of the cell each lane will enter kPrefetchAhead samples on,
// into the cache. Lanes past their last sample (any point, perhaps outside
// the volume) prefetch too: a prefetch never faults, so it is harmless.
VRC_VIEW512_INLINE void Prefetch(const uint16_t* vox, const __m512i p[3],
                                 const Consts& c) {
  const __m512i qx = _mm512_srai_epi32(_mm512_add_epi32(p[0], c.ahead[0]), 16);
  const __m512i qy = _mm512_add_epi32(
      _mm512_srai_epi32(_mm512_add_epi32(p[1], c.ahead[1]), 16), c.lead_y);
  const __m512i qz = _mm512_add_epi32(
      _mm512_srai_epi32(_mm512_add_epi32(p[2], c.ahead[2]), 16), c.lead_z);
  alignas(64) int32_t q[kLanes16];
  _mm512_store_si512(
      q, _mm512_add_epi32(qx, _mm512_add_epi32(_mm512_mullo_epi32(qy, c.sy),
                                               _mm512_mullo_epi32(qz, c.sz))));
  PrefetchRows<kLanes16, 1>(vox, q, c.other_row);
}

// Per lane, the samples from its point p on inside the cube of blocks
// within r - 1 of p's block (ViewSkip::CubeRun in lanes; r >= 1).
VRC_VIEW512_INLINE __m512i LaneRun(const __m512i p[3], __m512i r,
                                   const Consts& c) {
  const __m512i offm = _mm512_set1_epi32((1 << kBlockQ16Shift) - 1);
  const __m512i r19 = _mm512_slli_epi32(r, kBlockQ16Shift);
  __m512i t = _mm512_set1_epi32(INT32_MAX - 1);
  for (int a = 0; a < 3; ++a) {
    if (!c.leap_axis[a]) continue;
    // LeapRoom in lanes.
    const __m512i off = _mm512_and_si512(p[a], offm);
    const __m512i room =
        c.leap_pos[a]
            ? _mm512_sub_epi32(_mm512_sub_epi32(r19, c.inc), off)
            : _mm512_add_epi32(off, _mm512_sub_epi32(r19, c.block_q16));
    t = _mm512_min_epi32(
        t, _mm512_cvttps_epi32(
               _mm512_mul_ps(_mm512_cvtepi32_ps(room), c.leap_scale[a])));
  }
  return _mm512_add_epi32(t, c.inc);
}

// The composite stream prefetches (Prefetch, every lane) for a volume of
// more bytes than this, the L2 of a core here: on the walnut CT (2.8 MB,
// read through first, and pushed out of the L2 by whatever ran between
// renders) it saved 4 to 13 % in most runs since its rays are cut to their
// kept samples, though not beside another program's heavy memory traffic
// (docs/NUMERICS.md, "Prefetching again"; before the cut, it cost 5 %).
// The shaded and MIP / MinIP kinds keep the old threshold (not remeasured).
constexpr uint64_t kPrefetchAboveBytes = uint64_t{1} << 20;
constexpr uint64_t kPrefetchKindsAboveBytes = uint64_t{8} << 20;

// With the prefetch, the cells where the band's next kStartsAhead rays
// start (the rays the lanes will take next: a lane's Prefetch only looks
// ahead along its own ray).
constexpr uint32_t kStartsAhead = 64;

// The rays of a band in the order the lanes take them, each a pixel's
// inside samples (ViewGeometry::RowRanges): a structure of arrays.

struct RayList {
  std::vector<int32_t> count;  // its samples
  std::vector<int32_t> p[3];   // the point of its first sample
  std::vector<int32_t> pixel;  // u | v << 16
  std::vector<int32_t> trail;  // TrimRays: the samples cut off its end
  uint64_t inside = 0;         // the sum of count (before TrimRays)
  std::vector<int64_t> first, last;  // RowRanges' (scratch)
};

// The rays with samples of rows row .. row + rows - 1, sixteen columns at a
// time through the rows, so that the rays the lanes hold at once are
// neighbours on both image axes and read the same voxels.
// *out is emptied first; its vectors keep their memory, so that a thread
// reuses the pages it touched for the previous band (a fresh process's
// page faults cost a good part of a small render).
inline void ListRays(const ViewGeometry& geo, uint32_t row, uint32_t rows,
                     RayList* out) {
  const uint32_t w = geo.width();
  out->count.clear();
  out->pixel.clear();
  for (auto& v : out->p) v.clear();
  out->inside = 0;
  std::vector<int64_t>& first = out->first;
  std::vector<int64_t>& last = out->last;
  first.resize(uint64_t{rows} * w);
  last.resize(uint64_t{rows} * w);
  for (uint32_t r = 0; r < rows; ++r) {
    out->inside += geo.RowRanges(0, w, row + r, &first[uint64_t{r} * w],
                                 &last[uint64_t{r} * w]);
  }
  const size_t n = uint64_t{rows} * w;
  out->count.reserve(n);
  out->pixel.reserve(n);
  for (auto& v : out->p) v.reserve(n);
  for (uint32_t i0 = 0; i0 < w; i0 += kLanes16) {
    for (uint32_t r = 0; r < rows; ++r) {
      for (uint32_t i = i0; i < std::min(w, i0 + kLanes16); ++i) {
        const int64_t a = first[uint64_t{r} * w + i];
        const int64_t b = last[uint64_t{r} * w + i];
        if (a > b) continue;
        out->count.push_back(static_cast<int32_t>(b - a + 1));
        const Q16Point q = geo.Point(i, row + r, a);
        for (int x = 0; x < 3; ++x) {
          out->p[x].push_back(
              static_cast<int32_t>(static_cast<uint32_t>(q[x])));
        }
        out->pixel.push_back(static_cast<int32_t>(i | (row + r) << 16));
      }
    }
  }
}

// The rays cut to the samples the skipping keeps (TrimRays and its leaps).
#include "host/engines/software/software_view_trim512.h"

// The four rows of the cell at the first point of each ray from .. to - 1
// of `rays` (kept by TrimRays), into the cache.
inline void PrefetchStarts(const RayList& rays, const uint16_t* vox,
                           const std::array<uint32_t, 3>& dims, uint32_t from,
                           uint32_t to) {
  const int64_t nx = dims[0], nxy = int64_t{dims[0]} * dims[1];
  const uintptr_t base = reinterpret_cast<uintptr_t>(vox);
  const auto at = [base](int64_t i) {
    return reinterpret_cast<const char*>(base + static_cast<uintptr_t>(i * 2));
  };
  for (uint32_t r = from; r < to; ++r) {
    const int64_t i = (rays.p[0][r] >> 16) + (rays.p[1][r] >> 16) * nx +
                      (rays.p[2][r] >> 16) * nxy;
    _mm_prefetch(at(i), _MM_HINT_T0);
    _mm_prefetch(at(i + nx), _MM_HINT_T0);
    _mm_prefetch(at(i + nxy), _MM_HINT_T0);
    _mm_prefetch(at(i + nx + nxy), _MM_HINT_T0);
  }
}

// The composite's reads from the volume's bricks (Trilinear16Bricks and
// its prefetches).
#include "host/engines/software/software_view_bricks512.h"

// Sixteen rays in lanes, each at a sample of its own: a lane that finishes
// its ray (its last sample, or the stop) takes the band's next one.
struct Stream {
  __m512i p[3], left, pixel;  // the lane's point, samples left, pixel
  __m512i tail;               // the samples its ray's trim cut off its end
  Lanes s;
  __mmask16 live = 0;
};

// The finished lanes' accumulators into the image; the samples they
// composited.
// With `tails`, a ray that did not stop visited its trimmed end too (its
// samples are clear: each is visited while A < stop, and A stays).
VRC_VIEW512_INLINE uint64_t WriteLanes(const ViewJob& j, const Stream& st,
                                       __mmask16 done, bool tails,
                                       const Consts& c) {
  GroupEnd<kLanes16> e;
  alignas(64) int32_t pixel[kLanes16];
  __m512i n = st.s.n;
  if (tails) {
    n = _mm512_mask_add_epi32(n, _mm512_cmpgt_epu32_mask(c.stop, st.s.a), n,
                              st.tail);
  }
  _mm512_mask_compressstoreu_epi32(e.a, done, st.s.a);
  _mm512_mask_compressstoreu_epi32(e.r, done, st.s.r);
  _mm512_mask_compressstoreu_epi32(e.g, done, st.s.g);
  _mm512_mask_compressstoreu_epi32(e.b, done, st.s.b);
  _mm512_mask_compressstoreu_epi32(e.n, done, n);
  _mm512_mask_compressstoreu_epi32(pixel, done, st.pixel);
  uint64_t count = 0;
  for (int l = 0, n = __builtin_popcount(done); l < n; ++l) {
    const uint32_t q = static_cast<uint32_t>(pixel[l]);
    j.out->set(q & 0xffff, q >> 16, Accum{e.r[l], e.g[l], e.b[l], e.a[l]});
    count += e.n[l];
  }
  return count;
}

// The free lanes take the next rays of `rays`, from *next on.
VRC_VIEW512_INLINE void Refill(const RayList& rays, bool tails, uint32_t* next,
                               Stream* st) {
  const uint32_t left = static_cast<uint32_t>(rays.count.size()) - *next;
  uint32_t free = static_cast<uint16_t>(~st->live);
  if (static_cast<uint32_t>(__builtin_popcount(free)) > left) {
    free = _pdep_u32((1u << left) - 1, free);  // the first `left` of them
  }
  const __mmask16 m = static_cast<__mmask16>(free);
  const uint32_t at = *next;
  st->left = _mm512_mask_expandloadu_epi32(st->left, m, &rays.count[at]);
  st->pixel = _mm512_mask_expandloadu_epi32(st->pixel, m, &rays.pixel[at]);
  if (tails) {
    st->tail = _mm512_mask_expandloadu_epi32(st->tail, m, &rays.trail[at]);
  }
  for (int a = 0; a < 3; ++a) {
    st->p[a] = _mm512_mask_expandloadu_epi32(st->p[a], m, &rays.p[a][at]);
  }
  const __m512i zero = _mm512_setzero_si512();
  st->s.a = _mm512_mask_mov_epi32(st->s.a, m, zero);
  st->s.r = _mm512_mask_mov_epi32(st->s.r, m, zero);
  st->s.g = _mm512_mask_mov_epi32(st->s.g, m, zero);
  st->s.b = _mm512_mask_mov_epi32(st->s.b, m, zero);
  st->s.n = _mm512_mask_mov_epi32(st->s.n, m, zero);
  st->live |= m;
  *next += static_cast<uint32_t>(__builtin_popcount(free));
}

// One step of every live lane: its sample taken (kind(s, v, todo, p): the
// lanes in todo, their values v at points p), or with skipping (flags not
// null), where kind.Keep leaves the sample out, a leap over it and the next
// it shows skippable (the composite: the rest of the ray's inside the cube
// of blocks around it, ViewSkip::Leap). The composite's voxels are read for
// every live lane (a mask does not make a gather cheaper), so that the
// reads need not wait for the skipping's; Keep may narrow that (`read`).
// kBricks: vox is the bricks' (VolumeBricks), not the volume's.
template <typename Kind, bool kBricks>
VRC_VIEW512_INLINE void StepLanes(const uint16_t* vox, const uint8_t* flags,
                                  bool prefetch, const Consts& c, Stream* st,
                                  const Kind& kind) {
  __mmask16 todo = st->live, read = st->live;
  __m512i step = c.inc;
  if (flags != nullptr) todo = kind.Keep(flags, st, &step, &read);
  kind(st->s,
       kBricks ? Trilinear16Bricks(vox, st->p, read, c) : Trilinear16(vox, st->p, read, c),
       todo, st->p);
  if (prefetch) {
    if (kBricks) {
      PrefetchBricks(vox, st->p, c);
    } else {
      Prefetch(vox, st->p, c);
    }
  }
  if (flags != nullptr) {
    for (int a = 0; a < 3; ++a) {
      st->p[a] = _mm512_add_epi32(st->p[a], _mm512_mullo_epi32(step, c.d[a]));
    }
  } else {
    for (int a = 0; a < 3; ++a) st->p[a] = _mm512_add_epi32(st->p[a], c.d[a]);
  }
  st->left = _mm512_sub_epi32(st->left, step);
}

VRC_VIEW512_INLINE void MakeConsts(const ViewJob& j, Consts* cp) {
  Consts& c = *cp;
  const auto& n = j.rays->volume().dims();
  c.one = _mm512_set1_epi32(static_cast<int>(j.dp.One()));
  c.max = _mm512_set1_epi32(static_cast<int>(j.dp.Max()));
  c.h = _mm512_set1_epi32(static_cast<int>(j.dp.Half()));
  c.stop = _mm512_set1_epi32(static_cast<int>(j.stop));
  c.lut_lo = _mm512_set1_epi32(static_cast<int>(j.lut_lo));
  c.lut_hi = _mm512_set1_epi32(static_cast<int>(j.lut_hi));
  c.clear_lo = _mm512_set1_epi32(j.clear_lo);
  c.clear_hi = _mm512_set1_epi32(j.clear_hi);
  c.inc = _mm512_set1_epi32(1);
  c.m8 = _mm512_set1_epi32(0xff);
  c.m16 = _mm512_set1_epi32(0xffff);
  c.hi16 = _mm512_set1_epi32(static_cast<int>(0xffff0000u));
  c.c256 = _mm512_set1_epi32(256);
  c.bias = _mm512_set1_epi32(INT32_MIN | 0x8000);
  c.half = _mm512_set1_epi32(1 << 15);
  c.r23 = _mm512_set1_epi32(1 << 23);
  c.nx1 = _mm512_set1_epi32(static_cast<int>(n[0] - 1));
  c.ny1 = _mm512_set1_epi32(static_cast<int>(n[1] - 1));
  c.nz1 = _mm512_set1_epi32(static_cast<int>(n[2] - 1));
  c.sy = _mm512_set1_epi32(static_cast<int>(n[0]));
  c.sz = _mm512_set1_epi32(static_cast<int>(n[0] * n[1]));
  c.nbx = c.nbxy = _mm512_setzero_si512();
  // The blocks are looked up where that pays (j.skip) and to trim the rays
  // (TrimRays) wherever there are any.
  if (const ViewSkip* skip = j.skip ? j.skip : j.rays->skip()) {
    c.nbx = _mm512_set1_epi32(static_cast<int>(skip->blocks()[0]));
    c.nbxy = _mm512_set1_epi32(
        static_cast<int>(skip->blocks()[0] * skip->blocks()[1]));
  }
  const Q16Vec& d = j.rays->geometry().basis().d;
  for (int a = 0; a < 3; ++a) {
    c.d[a] = _mm512_set1_epi32(d[a]);
    c.ahead[a] = _mm512_set1_epi32(d[a] * kPrefetchAhead);  // |d| <= 2^16
  }
  c.lead_y = _mm512_set1_epi32(d[1] > 0 ? 1 : 0);
  c.lead_z = _mm512_set1_epi32(d[2] > 0 ? 1 : 0);
  c.other_row = (d[1] > 0 ? -1 : 1) * static_cast<int32_t>(n[0]);
  c.block_q16 = _mm512_set1_epi32(1 << kBlockQ16Shift);
  c.bsx = c.bsy = c.bsz = _mm512_setzero_si512();
  if (const VolumeBricks* b = j.bricks) {
    c.bsx = _mm512_set1_epi32(static_cast<int>(kBrickStride));
    c.bsy = _mm512_set1_epi32(static_cast<int>(b->n[0] * kBrickStride));
    c.bsz = _mm512_set1_epi32(static_cast<int>(b->n[0] * b->n[1] * kBrickStride));
  }
  c.cnx = _mm512_set1_epi32(j.cells ? static_cast<int>(j.cells->nx) : 0);
  c.cnxy = _mm512_set1_epi32(j.cells ? static_cast<int>(j.cells->nxy) : 0);
  for (int a = 0; a < 3; ++a) {
    c.leap_axis[a] = d[a] != 0;
    c.leap_pos[a] = d[a] > 0;
    c.leap_scale[a] = _mm512_set1_ps(d[a] != 0 ? LeapScale(d[a]) : 0.0f);
  }
}

// c with D reversed (TrimRays' leaps from the rays' ends).
VRC_VIEW512_INLINE Consts Reversed(const Consts& c) {
  Consts back = c;
  for (int a = 0; a < 3; ++a) {
    back.d[a] = _mm512_sub_epi32(_mm512_setzero_si512(), c.d[a]);
    back.leap_pos[a] = !c.leap_pos[a];
  }
  return back;
}

// The lanes of `st` that have finished: no sample left, or, checked every
// eighth step only (a stopped lane composites nothing more: only how soon
// it takes a new ray changes), stopped (never where stop > ONE).
VRC_VIEW512_INLINE __mmask16 Done(const Stream& st, bool check_stop,
                                  __m512i stop) {
  __mmask16 done = _mm512_cmple_epi32_mask(st.left, _mm512_setzero_si512());
  if (check_stop) done |= _mm512_cmpge_epu32_mask(st.s.a, stop);
  return st.live & done;
}

// This thread's ray list, its memory kept from band to band. Reached
// through a call of its own: in the Python module (a shared object) every
// use of a thread_local is a call of __tls_get_addr, and with StreamBand's
// registers all taken the compiler made one at each refill of its loop (2 %
// of the walnut's render at 35,25).
__attribute__((noinline)) RayList& BandRays() {
  static thread_local RayList rays;
  return rays;
}
// A composite stream's samples (StepLanes' kind) and finished lanes. Kinds
// also give the blocks StepLanes looks up (flags, or null), which live lanes
// keep their sample (Keep; *step the others' leaps, *read the lanes read)
// and the stop: stops, the s.a at which a lane is done.
struct CompositeLanes {
  static constexpr bool kComposite = true;  // the tails apply
  const uint32_t* lut;
  const Consts& c;
  const uint8_t* flags;
  bool stops;
  uint32_t stop;
  CompositeLanes(const ViewJob& j, const Consts& consts)
      : lut(j.lut), c(consts), flags(j.skip ? j.skip->flags() : nullptr),
        stops(j.stop <= j.dp.One()), stop(j.stop) {}
  VRC_VIEW512_INLINE __mmask16 Keep(const uint8_t* f, const Stream* st, __m512i* step,
                                    __mmask16*) const {
    __m512i radius;
    const __mmask16 todo = Kept(f, st->p, st->live, c, &radius);
    const __mmask16 leap = st->live & ~todo;
    const __m512i r = _mm512_and_si512(radius, _mm512_set1_epi32(ViewSkip::kSkipBits));
    if (leap != 0) *step = _mm512_mask_mov_epi32(*step, leap, LaneRun(st->p, r, c));
    return todo;
  }
  VRC_VIEW512_INLINE void operator()(Lanes& s, __m512i v, __mmask16 todo,
                                     const __m512i*) const {
    Composite16(s, v, todo, lut, c);
  }
  VRC_VIEW512_INLINE uint64_t Write(const ViewJob& j, const Stream& st,
                                    __mmask16 done, bool tails) const {
    return WriteLanes(j, st, done, tails, c);
  }
};

// The shaded and MIP / MinIP streams' kinds (ShadedLanes, ModeLanes).
#include "host/engines/software/software_view_shade512.h"

// Rows row .. row + kViewBandRows - 1 (those in the image): the rays in
// lanes as two streams (StepLanes) stepped in turn, so that the one's reads
// overlap the other's compositing, every lane busy until the band's rays
// run out; the rows' inside samples added to *j.inside. A volume whose
// points or indices do not fit 32-bit lanes goes one ray at a time. Kind
// takes the samples and writes the lanes: CompositeLanes, ShadedLanes or
// ModeLanes (software_view_shade512.h; Kind::kComposite: the tails apply).
// kBricks: the voxels read from j.bricks (the composite only).
template <typename Kind, bool kBricks = false>
VRC_VIEW512 uint64_t StreamBand(const ViewJob& j, uint32_t row) {
  const ViewGeometry& geo = j.rays->geometry();
  const uint32_t rows = std::min(kViewBandRows, geo.height() - row);
  if (!FitsLanes(j.rays->volume())) return ScalarBand(j, row, rows);
  RayList& rays = BandRays();
  ListRays(geo, row, rows, &rays);
  if (j.inside) *j.inside += rays.inside;
  Consts c;
  MakeConsts(j, &c);
  const uint16_t* vox = kBricks ? j.bricks->data() : j.rays->volume().data();
  const ViewSkip* skip = j.skip;
  const Kind kind(j, c);
  const uint8_t* flags = kind.flags;
  const bool stops = kind.stops;
  uint64_t count = 0;
  // Each ray from its first kept sample to its last. Where the blocks are
  // not looked up, the samples cut off count as visited, as the clear
  // samples composited are (a ray's start while A = 0 < stop; its end where
  // the ray did not stop: WriteLanes).
  bool tails = false;
  if (const ViewSkip* trim = j.rays->skip()) {
    const uint64_t cut = TrimRays(trim->flags(),
                                  j.cells ? j.cells->flag.data() : nullptr, c,
                                  Reversed(c), &rays);
    tails = Kind::kComposite && skip == nullptr && j.stop > 0;
    if (tails) count += cut;
  }
  const char* pf_env = std::getenv("VRC_VIEW_PREFETCH");  // never: none (A/B)
  const uint64_t bytes = j.rays->volume().size() * 2;
  const bool prefetch =
      bytes > (std::is_same<Kind, CompositeLanes>::value ? kPrefetchAboveBytes
                                                         : kPrefetchKindsAboveBytes) &&
      !(pf_env && std::strcmp(pf_env, "never") == 0);
  const __m512i stop = _mm512_set1_epi32(static_cast<int>(kind.stop));
  const uint32_t total = static_cast<uint32_t>(rays.count.size());
  Stream st[2];
  for (Stream& x : st) {
    for (int a = 0; a < 3; ++a) x.p[a] = _mm512_setzero_si512();
    x.left = x.pixel = x.tail = _mm512_setzero_si512();
    x.s.a = x.s.r = x.s.g = x.s.b = x.s.n = _mm512_setzero_si512();
  }
  uint32_t next = 0, started = 0;  // started: the rays PrefetchStarts did
  for (uint32_t n = 0;; ++n) {
    const bool check_stop = stops && (n & 7) == 7;
    for (Stream& x : st) {
      if (x.live != 0xffff && next < total) Refill(rays, tails, &next, &x);
    }
    if (prefetch) {
      const uint32_t end = std::min(total, next + kStartsAhead);
      if (started < end) {
        if (kBricks) {
          PrefetchStartsBricks(rays, *j.bricks, started, end);
        } else {
          PrefetchStarts(rays, vox, j.rays->volume().dims(), started, end);
        }
      }
      started = std::max(started, end);
    }
    if ((st[0].live | st[1].live) == 0) break;
    for (Stream& x : st) StepLanes<Kind, kBricks>(vox, flags, prefetch, c, &x, kind);
    for (Stream& x : st) {
      const __mmask16 done = Done(x, check_stop, stop);
      if (done != 0) {
        count += kind.Write(j, x, done, tails);
        x.live &= static_cast<__mmask16>(~done);
      }
    }
  }
  return count;
}

}  // namespace

uint64_t ViewBandAvx512(const ViewJob& j, uint32_t row) {
  if (j.bricks) return StreamBand<CompositeLanes, true>(j, row);
  return StreamBand<CompositeLanes>(j, row);
}

VRC_VIEW512 uint64_t TrimBandAvx512(const ViewJob& j, uint32_t row,
                                    std::vector<TrimmedRay>* out) {
  const ViewGeometry& geo = j.rays->geometry();
  const ViewSkip* trim = j.rays->skip();
  out->clear();
  if (trim == nullptr) return 0;
  const uint32_t rows = std::min(kViewBandRows, geo.height() - row);
  RayList rays;
  ListRays(geo, row, rows, &rays);
  Consts c;
  MakeConsts(j, &c);
  const uint64_t cut = TrimRays(trim->flags(), j.cells ? j.cells->flag.data() : nullptr, c,
                                Reversed(c), &rays);
  for (size_t r = 0; r < rays.count.size(); ++r) {
    const uint32_t px = static_cast<uint32_t>(rays.pixel[r]);
    int64_t a = 0, b = -1;
    geo.RayRange(px & 0xffff, px >> 16, &a, &b);
    TrimmedRay t;
    t.pixel = px;
    t.last = b - rays.trail[r];
    t.first = t.last - rays.count[r] + 1;
    for (int x = 0; x < 3; ++x) t.p[x] = rays.p[x][r];
    out->push_back(t);
  }
  return cut;
}

uint64_t ViewBandShadeAvx512(const ViewJob& j, uint32_t row) {
  if (j.shade->mode == RenderMode::kComposite) return StreamBand<ShadedLanes>(j, row);
  return j.shade->mode == RenderMode::kMip ? StreamBand<ModeLanes<true>>(j, row)
                                           : StreamBand<ModeLanes<false>>(j, row);
}

#pragma GCC diagnostic pop

}  // namespace vrc::host::software

#endif  // VRC_HAVE_X86
