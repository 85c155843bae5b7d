// SPDX-License-Identifier: MIT
// Each ray's entry and exit (issue 30): the skippable samples at the front
// and at the back of a ray, leapt over sixteen rays at a time in AVX-512
// lanes before the stream (software_view_avx512.cc) takes them, so that the
// stream composites from the first sample the skipping keeps to the last
// one without looking a block up at every step. On the walnut through its
// automatic map 92 % of the samples skipping may leave out lie there (27 %
// of all), and a fifth of the rays have no other.
#include "host/engines/software/software_internal.h"

#if VRC_HAVE_X86

#include <immintrin.h>

#include <cstdint>

namespace vrc::host::software {

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#define VRC_CLIP512 __attribute__((target("avx2,avx512f,avx512bw")))
#define VRC_CLIP512_INLINE \
  __attribute__((target("avx2,avx512f,avx512bw"), always_inline)) inline

namespace {

struct ClipConsts {
  __m512i nbx, nbxy, d[3], one, offm, block_q16, skip_bits;
  __m512 scale[3];
  bool axis[3] = {false, false, false}, positive[3] = {false, false, false};
};

// The flag bytes of the blocks of the lanes' points p (m: the lanes asked).
VRC_CLIP512_INLINE __m512i Flags(const uint8_t* flags, const __m512i p[3],
                                 __mmask16 m, const ClipConsts& c) {
  const __m512i bx = _mm512_srai_epi32(p[0], kBlockQ16Shift);
  const __m512i by = _mm512_srai_epi32(p[1], kBlockQ16Shift);
  const __m512i bz = _mm512_srai_epi32(p[2], kBlockQ16Shift);
  const __m512i b = _mm512_add_epi32(
      bx, _mm512_add_epi32(_mm512_mullo_epi32(by, c.nbx), _mm512_mullo_epi32(bz, c.nbxy)));
  return _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), m, b, flags, 1);
}

// ViewSkip::Leap in lanes: the samples from p on, stepping D (forward) or
// -D, inside the cube of blocks within r - 1 of p's block (r >= 1), with
// LeapRoom and LeapScale's arithmetic.
VRC_CLIP512_INLINE __m512i LeapLanes(const __m512i p[3], __m512i r, bool forward,
                                     const ClipConsts& c) {
  const __m512i r19 = _mm512_slli_epi32(r, kBlockQ16Shift);
  __m512i t = _mm512_set1_epi32(INT32_MAX - 1);
  for (int a = 0; a < 3; ++a) {
    if (!c.axis[a]) continue;
    const __m512i off = _mm512_and_si512(p[a], c.offm);
    const __m512i room = c.positive[a] == forward
                             ? _mm512_sub_epi32(_mm512_sub_epi32(r19, c.one), off)
                             : _mm512_add_epi32(off, _mm512_sub_epi32(r19, c.block_q16));
    t = _mm512_min_epi32(
        t, _mm512_cvttps_epi32(_mm512_mul_ps(_mm512_cvtepi32_ps(room), c.scale[a])));
  }
  return _mm512_add_epi32(t, c.one);
}

// Leaps the lanes `m` of p forward (or back) while their sample is
// skippable, taking what they leap from *count (never below 0).
VRC_CLIP512_INLINE void LeapWhileSkippable(const uint8_t* flags, __mmask16 m,
                                           bool forward, const ClipConsts& c,
                                           __m512i p[3], __m512i* count) {
  for (;;) {
    m &= _mm512_cmpgt_epi32_mask(*count, _mm512_setzero_si512());
    if (m == 0) return;
    const __m512i r = _mm512_and_si512(Flags(flags, p, m, c), c.skip_bits);
    m &= _mm512_test_epi32_mask(r, r);
    if (m == 0) return;
    const __m512i t = _mm512_min_epi32(LeapLanes(p, r, forward, c), *count);
    *count = _mm512_mask_sub_epi32(*count, m, *count, t);
    for (int a = 0; a < 3; ++a) {
      const __m512i s = _mm512_mullo_epi32(t, c.d[a]);
      p[a] = forward ? _mm512_mask_add_epi32(p[a], m, p[a], s)
                     : _mm512_mask_sub_epi32(p[a], m, p[a], s);
    }
  }
}

}  // namespace

VRC_CLIP512 uint32_t ClipRaysAvx512(const ViewSkip& skip, const Q16Vec& d, uint32_t n,
                                    int32_t* count, int32_t* const p[3],
                                    int32_t* pixel) {
  ClipConsts c;
  c.nbx = _mm512_set1_epi32(static_cast<int>(skip.blocks()[0]));
  c.nbxy = _mm512_set1_epi32(static_cast<int>(skip.blocks()[0] * skip.blocks()[1]));
  c.one = _mm512_set1_epi32(1);
  c.offm = _mm512_set1_epi32((1 << kBlockQ16Shift) - 1);
  c.block_q16 = _mm512_set1_epi32(1 << kBlockQ16Shift);
  c.skip_bits = _mm512_set1_epi32(ViewSkip::kSkipBits);
  for (int a = 0; a < 3; ++a) {
    c.d[a] = _mm512_set1_epi32(d[a]);
    c.axis[a] = d[a] != 0;
    c.positive[a] = d[a] > 0;
    c.scale[a] = _mm512_set1_ps(d[a] != 0 ? LeapScale(d[a]) : 0.0f);
  }
  const uint8_t* flags = skip.flags();
  uint32_t out = 0;
  for (uint32_t i = 0; i < n; i += 16) {
    const __mmask16 m =
        n - i >= 16 ? __mmask16{0xffff} : static_cast<__mmask16>((1u << (n - i)) - 1);
    __m512i cnt = _mm512_maskz_loadu_epi32(m, count + i);
    __m512i q[3];
    for (int a = 0; a < 3; ++a) q[a] = _mm512_maskz_loadu_epi32(m, p[a] + i);
    LeapWhileSkippable(flags, m, true, c, q, &cnt);
    // The front as it is now; the back from the last sample left.
    __m512i e[3];
    const __m512i back = _mm512_sub_epi32(cnt, c.one);
    for (int a = 0; a < 3; ++a) {
      e[a] = _mm512_add_epi32(q[a], _mm512_mullo_epi32(back, c.d[a]));
    }
    LeapWhileSkippable(flags, m, false, c, e, &cnt);
    // The rays left with samples, moved down over those without.
    const __mmask16 keep = m & _mm512_cmpgt_epi32_mask(cnt, _mm512_setzero_si512());
    _mm512_mask_compressstoreu_epi32(count + out, keep, cnt);
    for (int a = 0; a < 3; ++a) _mm512_mask_compressstoreu_epi32(p[a] + out, keep, q[a]);
    _mm512_mask_compressstoreu_epi32(
        pixel + out, keep, _mm512_maskz_loadu_epi32(m, pixel + i));
    out += static_cast<uint32_t>(__builtin_popcount(keep));
  }
  return out;
}

#pragma GCC diagnostic pop

}  // namespace vrc::host::software

#endif  // VRC_HAVE_X86
