// SPDX-License-Identifier: MIT
// What the software engine's vector paths need to shade and to take a ray's
// maximum or minimum (docs/DATAPATH.md "Shading"), in lanes: the tables of
// a render widened to 32-bit words (so that every gather reads whole words
// inside them), and the direction index, magnitude index and shaded entry
// of eight (AVX2) or sixteen (AVX-512) gradients, integer for integer those
// of host/core/shade.h:
//   - the direction index's two floor divisions ((X + L) * 64) div L are
//     one float division each, truncated: both operands are exact floats
//     (below 2^25, multiples of 64 of integers below 2^19), the quotient is
//     correctly rounded, an integer quotient is exact, and any other is
//     at least 1/L > 2^-18 below the next integer (L <= 3 (2^16 - 1)),
//     more than half a float's unit at quotients below 128 (2^-18), so it
//     never rounds up to it;
//   - the magnitude index min(isqrt(S) >> k, 255), S = |G|^2 (35 bits for
//     16-bit data), is min(isqrt(S >> 2k), 255) (floor(floor(sqrt(S)) / 2^k)
//     = floor(sqrt(floor(S / 4^k)))): S >> 2k is the sum of each square's
//     high part and the low parts' sum shifted, all in 32 bits (a square of
//     a 17-bit gradient is below 2^32); clamped to 65535, its float square
//     root is exact to the floor (an integer below 2^16 is at least 2^-9
//     from the next square root's integer, far above float's 2^-16 there).
#ifndef VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_SHADE_H_
#define VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_SHADE_H_

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "host/core/shade.h"
#include "host/engines/software/software_internal.h"
#include "host/engines/software/software_view_band.h"

namespace vrc::host::software {

// A render's shading and mode, as the vector paths read them.
struct ShadeJob {
  RenderMode mode = RenderMode::kComposite;
  bool dir = false;  // the reflectance map varies (--shade)
  bool mag = false;  // the gradient-opacity table varies
  int mag_shift = 0;  // 2 (r - 8)
  // kDirEntries words Fd << 8 | Fs, and kMagEntries words Fg, each padded
  // by one word.
  std::vector<uint32_t> reflect, fg;
  const Volume* vol = nullptr;
  // MIP / MinIP: the ray's extreme value per pixel (x fastest), written
  // when not null; a ray without an inside sample gets 0.
  uint16_t* values = nullptr;
  uint32_t values_width = 0;
  // MIP / MinIP of the picture at a view with skipping, in the AVX-512
  // stream (BuildModeCells; empty: none): a word a cell of ClearCells' 4^3
  // voxels, x fastest, mode_cnx a row, mode_cnxy a slice, four of padding.
  std::vector<uint32_t> mode_cells;
  uint32_t mode_cnx = 0, mode_cnxy = 0;
  bool mode_stop = false;  // a ray stops once m = 2^r - 1 (MinIP: 0)
};

// The job of a render (p.mode, p.shade): its tables, built from
// MakeShadeTables, or the last render's when its setup and viewer were the
// same (a viewer or a benchmark renders one setup many times; building
// 16385 reflectance entries costs about 2 ms).
ShadeJob MakeShadeJob(const Volume& vol, const RenderParams& p);

// ModeSkipMap (the map a MIP / MinIP view skips by) is in host/engines/renderer.h.

// Whether the vector paths of shading and the MIP modes can take `vol`:
// every voxel index and Q16 point in 32-bit lanes, at least two voxels
// along x (the view paths' pairs). Else software_shaded.cc's rays.
inline bool VectorShadeFits(const Volume& vol) {
  const auto& n = vol.dims();
  return n[0] >= 2 && n[0] <= 32768 && n[1] <= 32768 && n[2] <= 32768 &&
         uint64_t{n[0]} * n[1] * n[2] < (uint64_t{1} << 31);
}

// The accumulators of a MIP / MinIP ray whose extreme value has entry `e`:
// one sample of it on a cleared ray.
inline Accum ModeAccum(const Datapath& dp, uint32_t e) {
  Accum a;
  dp.Sample(a, e);
  return a;
}

// Writes a MIP / MinIP group of a view: pixels i0 .. of `row` (those below
// the width), lane l's largest value m[l] (MinIP: 65535 less the smallest),
// had[l] nonzero where it had an inside sample; the samples it took.
template <uint32_t kN>
inline uint64_t WriteModeGroup(const ViewJob& j, uint32_t i0, uint32_t row,
                               const GroupEnd<kN>& e) {
  const ShadeJob& s = *j.shade;
  uint64_t count = 0;
  for (uint32_t l = 0; l < kN && i0 + l < j.out->width; ++l) {
    const uint32_t m = s.mode == RenderMode::kMinip ? e.a[l] ^ 0xffff : e.a[l];
    const bool had = e.r[l] != 0;
    j.out->set(i0 + l, row, had ? ModeAccum(j.dp, j.lut[m]) : Accum{});
    if (s.values) {
      s.values[uint64_t{row} * s.values_width + i0 + l] =
          static_cast<uint16_t>(had ? m : 0);
    }
    count += e.n[l];
  }
  return count;
}

// Writes row v of a MIP / MinIP along an axis: pixels u0 .. u0 + width - 1,
// each ray's largest value row[u] (MinIP: of 65535 less each, flip =
// 0xffff), len samples a ray (none: cleared); the samples read.
inline uint64_t WriteModeRow(const Job& j, uint32_t v, uint32_t u0,
                             const std::vector<uint16_t>& row, uint16_t flip,
                             uint32_t len) {
  const ShadeJob& s = *j.shade;
  for (uint32_t u = 0; u < row.size(); ++u) {
    const uint32_t value = len > 0 ? row[u] ^ flip : 0u;
    j.out->set(u0 + u, v, len > 0 ? ModeAccum(j.dp, j.lut[value]) : Accum{});
    if (s.values) {
      s.values[uint64_t{v} * s.values_width + u0 + u] = static_cast<uint16_t>(value);
    }
  }
  return uint64_t{len} * row.size();
}

// Writes row v of a MIP / MinIP of the picture along an axis that left out
// the blocks of ModeSkipMap's map: pixels u0 .. u0 + width - 1, each ray's
// largest value row[u] read (MinIP: of 65535 less each, flip = 0xffff)
// where took[u] is set, else cleared (it read no sample); no values.
inline void WriteModeRowTook(const Job& j, uint32_t v, uint32_t u0,
                             const std::vector<uint16_t>& row,
                             const std::vector<uint8_t>& took, uint16_t flip) {
  for (uint32_t u = 0; u < row.size(); ++u) {
    j.out->set(u0 + u, v, took[u] ? ModeAccum(j.dp, j.lut[row[u] ^ flip]) : Accum{});
  }
}

#if VRC_HAVE_X86

// The vector paths of a shaded or MIP / MinIP render (j.shade set): row v
// along an axis in AVX2 (software_avx2.cc), every band of the render in
// AVX-512 (software_avx512.cc), and the band of image rows from `row` of a
// view in AVX2 on either instruction set (software_view_avx2.cc).
uint64_t Avx2ShadeRow(const Job& j, uint32_t v, std::vector<SampleRun>& runs);
uint64_t Avx512ShadeRows(const Job& j, const RenderParams& p);
uint64_t ViewBandShadeAvx2(const ViewJob& j, uint32_t row);
// The same band in the AVX-512 stream of rays (software_view_avx512.cc,
// software_view_shade512.h): cut to each ray's first and last kept sample.
uint64_t ViewBandShadeAvx512(const ViewJob& j, uint32_t row);

// ---- AVX2: eight lanes ----

// min(((v + L) * 64) div L, 127), lane by lane (lf: L as a float; above).
VRC_AVX2_INLINE __m256i DirCell8(__m256i v, __m256i l, __m256 lf) {
  const __m256i num = _mm256_slli_epi32(_mm256_add_epi32(v, l), 6);
  const __m256i q =
      _mm256_cvttps_epi32(_mm256_div_ps(_mm256_cvtepi32_ps(num), lf));
  return _mm256_min_epi32(q, _mm256_set1_epi32(kDirCells - 1));
}

// The direction index of (gx, gy, gz), lane by lane.
VRC_AVX2_INLINE __m256i DirIndex8(__m256i gx, __m256i gy, __m256i gz) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i ax = _mm256_abs_epi32(gx), ay = _mm256_abs_epi32(gy);
  const __m256i l =
      _mm256_add_epi32(_mm256_add_epi32(ax, ay), _mm256_abs_epi32(gz));
  const __m256i zneg = _mm256_cmpgt_epi32(zero, gz);
  const __m256i nx = _mm256_cmpgt_epi32(zero, gx);
  const __m256i ny = _mm256_cmpgt_epi32(zero, gy);
  // sgn(g) (L - |other|), sgn(0) = +1: (v ^ m) - m negates where m = -1.
  const __m256i fx = _mm256_sub_epi32(
      _mm256_xor_si256(_mm256_sub_epi32(l, ay), nx), nx);
  const __m256i fy = _mm256_sub_epi32(
      _mm256_xor_si256(_mm256_sub_epi32(l, ax), ny), ny);
  const __m256i x = _mm256_blendv_epi8(gx, fx, zneg);
  const __m256i y = _mm256_blendv_epi8(gy, fy, zneg);
  const __m256 lf = _mm256_cvtepi32_ps(l);
  const __m256i idx = _mm256_add_epi32(_mm256_slli_epi32(DirCell8(y, l, lf), 7),
                                       DirCell8(x, l, lf));
  return _mm256_blendv_epi8(idx, _mm256_set1_epi32(kDirZero),
                            _mm256_cmpeq_epi32(l, zero));
}

// The magnitude index of (gx, gy, gz), lane by lane; shift = 2 (r - 8).
VRC_AVX2_INLINE __m256i MagIndex8(__m256i gx, __m256i gy, __m256i gz,
                                  int shift) {
  const __m128i sh = _mm_cvtsi32_si128(shift);
  const __m256i low = _mm256_set1_epi32(static_cast<int>((1u << shift) - 1));
  const __m256i sx = _mm256_mullo_epi32(gx, gx);
  const __m256i sy = _mm256_mullo_epi32(gy, gy);
  const __m256i sz = _mm256_mullo_epi32(gz, gz);
  const __m256i hi = _mm256_add_epi32(
      _mm256_add_epi32(_mm256_srl_epi32(sx, sh), _mm256_srl_epi32(sy, sh)),
      _mm256_srl_epi32(sz, sh));
  const __m256i lo = _mm256_add_epi32(
      _mm256_add_epi32(_mm256_and_si256(sx, low), _mm256_and_si256(sy, low)),
      _mm256_and_si256(sz, low));
  const __m256i t = _mm256_min_epu32(
      _mm256_add_epi32(hi, _mm256_srl_epi32(lo, sh)), _mm256_set1_epi32(65535));
  return _mm256_cvttps_epi32(_mm256_sqrt_ps(_mm256_cvtepi32_ps(t)));
}

// min((x Fd + spec) >> 7, 255), spec = 255 Fs + h.
VRC_AVX2_INLINE __m256i Colour8(__m256i x, __m256i fd, __m256i spec) {
  return _mm256_min_epi32(
      _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(x, fd), spec), 7),
      _mm256_set1_epi32(0xff));
}

// The shaded entries of entries e at gradients (gx, gy, gz); h the
// rounding's half.
VRC_AVX2_INLINE __m256i ShadeEntries8(__m256i e, __m256i gx, __m256i gy,
                                      __m256i gz, const ShadeJob& s,
                                      __m256i h) {
  const __m256i m8 = _mm256_set1_epi32(0xff);
  __m256i fd = _mm256_set1_epi32(kFactorOne), fs = _mm256_setzero_si256();
  __m256i fg = fd;
  if (s.dir) {
    const __m256i rf = _mm256_i32gather_epi32(
        reinterpret_cast<const int*>(s.reflect.data()), DirIndex8(gx, gy, gz), 4);
    fd = _mm256_srli_epi32(rf, 8);
    fs = _mm256_and_si256(rf, m8);
  }
  if (s.mag) {
    fg = _mm256_i32gather_epi32(reinterpret_cast<const int*>(s.fg.data()),
                                MagIndex8(gx, gy, gz, s.mag_shift), 4);
  }
  // 255 Fs + h, then min((X Fd + that) >> 7, 255) a colour.
  const __m256i spec = _mm256_add_epi32(
      _mm256_sub_epi32(_mm256_slli_epi32(fs, 8), fs), h);
  const __m256i a = _mm256_slli_epi32(
      _mm256_srli_epi32(
          _mm256_add_epi32(_mm256_mullo_epi32(_mm256_srli_epi32(e, 24), fg), h),
          7),
      24);
  const __m256i r = _mm256_slli_epi32(
      Colour8(_mm256_and_si256(_mm256_srli_epi32(e, 16), m8), fd, spec), 16);
  const __m256i g = _mm256_slli_epi32(
      Colour8(_mm256_and_si256(_mm256_srli_epi32(e, 8), m8), fd, spec), 8);
  const __m256i b = Colour8(_mm256_and_si256(e, m8), fd, spec);
  return _mm256_or_si256(_mm256_or_si256(a, r), _mm256_or_si256(g, b));
}

// ---- AVX-512: sixteen lanes ----

#define VRC_SHADE512_INLINE \
  __attribute__((target("avx2,avx512f,avx512bw"), always_inline)) inline

VRC_SHADE512_INLINE __m512i DirCell16(__m512i v, __m512i l, __m512 lf) {
  const __m512i num = _mm512_slli_epi32(_mm512_add_epi32(v, l), 6);
  const __m512i q =
      _mm512_cvttps_epi32(_mm512_div_ps(_mm512_cvtepi32_ps(num), lf));
  return _mm512_min_epi32(q, _mm512_set1_epi32(kDirCells - 1));
}

VRC_SHADE512_INLINE __m512i Colour16(__m512i x, __m512i fd, __m512i spec) {
  return _mm512_min_epi32(
      _mm512_srli_epi32(_mm512_add_epi32(_mm512_mullo_epi32(x, fd), spec), 7),
      _mm512_set1_epi32(0xff));
}

VRC_SHADE512_INLINE __m512i DirIndex16(__m512i gx, __m512i gy, __m512i gz) {
  const __m512i zero = _mm512_setzero_si512();
  const __m512i ax = _mm512_abs_epi32(gx), ay = _mm512_abs_epi32(gy);
  const __m512i l =
      _mm512_add_epi32(_mm512_add_epi32(ax, ay), _mm512_abs_epi32(gz));
  const __mmask16 zneg = _mm512_cmpgt_epi32_mask(zero, gz);
  const __mmask16 nx = _mm512_cmpgt_epi32_mask(zero, gx);
  const __mmask16 ny = _mm512_cmpgt_epi32_mask(zero, gy);
  const __m512i ox = _mm512_sub_epi32(l, ay), oy = _mm512_sub_epi32(l, ax);
  const __m512i fx = _mm512_mask_sub_epi32(ox, nx, zero, ox);
  const __m512i fy = _mm512_mask_sub_epi32(oy, ny, zero, oy);
  const __m512i x = _mm512_mask_mov_epi32(gx, zneg, fx);
  const __m512i y = _mm512_mask_mov_epi32(gy, zneg, fy);
  const __m512 lf = _mm512_cvtepi32_ps(l);
  const __m512i idx = _mm512_add_epi32(
      _mm512_slli_epi32(DirCell16(y, l, lf), 7), DirCell16(x, l, lf));
  return _mm512_mask_mov_epi32(idx, _mm512_cmpeq_epi32_mask(l, zero),
                               _mm512_set1_epi32(kDirZero));
}

VRC_SHADE512_INLINE __m512i MagIndex16(__m512i gx, __m512i gy, __m512i gz,
                                       int shift) {
  const __m128i sh = _mm_cvtsi32_si128(shift);
  const __m512i low = _mm512_set1_epi32(static_cast<int>((1u << shift) - 1));
  const __m512i sx = _mm512_mullo_epi32(gx, gx);
  const __m512i sy = _mm512_mullo_epi32(gy, gy);
  const __m512i sz = _mm512_mullo_epi32(gz, gz);
  const __m512i hi = _mm512_add_epi32(
      _mm512_add_epi32(_mm512_srl_epi32(sx, sh), _mm512_srl_epi32(sy, sh)),
      _mm512_srl_epi32(sz, sh));
  const __m512i lo = _mm512_add_epi32(
      _mm512_add_epi32(_mm512_and_si512(sx, low), _mm512_and_si512(sy, low)),
      _mm512_and_si512(sz, low));
  const __m512i t = _mm512_min_epu32(
      _mm512_add_epi32(hi, _mm512_srl_epi32(lo, sh)), _mm512_set1_epi32(65535));
  return _mm512_cvttps_epi32(_mm512_sqrt_ps(_mm512_cvtepi32_ps(t)));
}

// The shaded entries of entries e (lanes in `todo`; the others keep e).
VRC_SHADE512_INLINE __m512i ShadeEntries16(__m512i e, __m512i gx, __m512i gy,
                                           __m512i gz, __mmask16 todo,
                                           const ShadeJob& s, __m512i h) {
  const __m512i m8 = _mm512_set1_epi32(0xff);
  const __m512i zero = _mm512_setzero_si512();
  __m512i fd = _mm512_set1_epi32(kFactorOne), fs = zero, fg = fd;
  if (s.dir) {
    const __m512i rf = _mm512_mask_i32gather_epi32(
        zero, todo, DirIndex16(gx, gy, gz), s.reflect.data(), 4);
    fd = _mm512_srli_epi32(rf, 8);
    fs = _mm512_and_si512(rf, m8);
  }
  if (s.mag) {
    fg = _mm512_mask_i32gather_epi32(
        zero, todo, MagIndex16(gx, gy, gz, s.mag_shift), s.fg.data(), 4);
  }
  const __m512i spec =
      _mm512_add_epi32(_mm512_sub_epi32(_mm512_slli_epi32(fs, 8), fs), h);
  const __m512i a = _mm512_slli_epi32(
      _mm512_srli_epi32(
          _mm512_add_epi32(_mm512_mullo_epi32(_mm512_srli_epi32(e, 24), fg), h),
          7),
      24);
  const __m512i r = _mm512_slli_epi32(
      Colour16(_mm512_and_si512(_mm512_srli_epi32(e, 16), m8), fd, spec), 16);
  const __m512i g = _mm512_slli_epi32(
      Colour16(_mm512_and_si512(_mm512_srli_epi32(e, 8), m8), fd, spec), 8);
  const __m512i b = Colour16(_mm512_and_si512(e, m8), fd, spec);
  const __m512i out =
      _mm512_or_si512(_mm512_or_si512(a, r), _mm512_or_si512(g, b));
  return _mm512_mask_mov_epi32(e, todo, out);
}

#endif  // VRC_HAVE_X86

}  // namespace vrc::host::software

#endif  // VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_SHADE_H_
