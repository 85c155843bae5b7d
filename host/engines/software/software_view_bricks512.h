// SPDX-License-Identifier: MIT
// The AVX-512 composite stream's reads from the volume's bricks
// (VolumeBricks, software_internal.h): Trilinear16 and the prefetches with
// the bricked addresses. Included by software_view_avx512.cc inside its
// namespace, after Consts, Blend16, RayList and PrefetchStarts, as
// software_view_shade512.h is: not a header of its own.
#ifndef VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_BRICKS512_H_
#define VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_BRICKS512_H_

// The bricked index (VolumeBricks::Index) of the voxels x, y, z.
VRC_VIEW512_INLINE __m512i BrickIndex(__m512i x, __m512i y, __m512i z,
                                      const Consts& c) {
  constexpr int kShift = __builtin_ctz(kBrickEdge);
  const __m512i m = _mm512_set1_epi32(kBrickEdge - 1);
  const __m512i brick = _mm512_add_epi32(
      _mm512_mullo_epi32(_mm512_srai_epi32(x, kShift), c.bsx),
      _mm512_add_epi32(_mm512_mullo_epi32(_mm512_srai_epi32(y, kShift), c.bsy),
                       _mm512_mullo_epi32(_mm512_srai_epi32(z, kShift), c.bsz)));
  const __m512i ly = _mm512_and_si512(y, m);
  const __m512i local = _mm512_add_epi32(
      _mm512_add_epi32(_mm512_and_si512(x, m),
                       _mm512_add_epi32(_mm512_slli_epi32(ly, kShift), ly)),
      _mm512_mullo_epi32(_mm512_and_si512(z, m),
                         _mm512_set1_epi32(kBrickSide * kBrickSide)));
  return _mm512_add_epi32(brick, local);
}

// Trilinear16 from the bricks: the same value. No clamp at x0 = N - 1 and
// no masks at y0 = N - 1 or z0 = N - 1: the neighbour there is the apron's
// 0 (in the brick: a cell's voxels never leave it), and its weight is 0
// (the point is inside, so that fraction is 0), as Trilinear16's masked 0.
VRC_VIEW512_INLINE __m512i Trilinear16Bricks(const uint16_t* bricks, const __m512i p[3],
                                             __mmask16 todo, const Consts& c) {
  const __m512i fx = _mm512_and_si512(_mm512_srli_epi32(p[0], 8), c.m8);
  const __m512i fy = _mm512_and_si512(_mm512_srli_epi32(p[1], 8), c.m8);
  const __m512i fz = _mm512_and_si512(_mm512_srli_epi32(p[2], 8), c.m8);
  const __m512i idx = BrickIndex(_mm512_srai_epi32(p[0], 16), _mm512_srai_epi32(p[1], 16),
                                 _mm512_srai_epi32(p[2], 16), c);
  const __m512i i01 = _mm512_add_epi32(idx, _mm512_set1_epi32(kBrickSide * kBrickSide));
  const __m512i sy = _mm512_set1_epi32(kBrickSide);
  const __m512i zero = _mm512_setzero_si512();
  const __m512i g00 = _mm512_mask_i32gather_epi32(zero, todo, idx, bricks, 2);
  const __m512i g10 = _mm512_mask_i32gather_epi32(
      zero, todo, _mm512_add_epi32(idx, sy), bricks, 2);
  const __m512i g01 = _mm512_mask_i32gather_epi32(zero, todo, i01, bricks, 2);
  const __m512i g11 = _mm512_mask_i32gather_epi32(
      zero, todo, _mm512_add_epi32(i01, sy), bricks, 2);
  return Blend16(g00, g10, g01, g11, fx, fy, fz, c);
}

// Prefetch in the bricks: the cell each lane will be in kPrefetchAhead
// samples on, its first row and its last (kBrickSide^2 + kBrickSide voxels
// on: the other two rows lie in the same lines as one or the other, mostly).
VRC_VIEW512_INLINE void PrefetchBricks(const uint16_t* bricks, const __m512i p[3],
                                       const Consts& c) {
  alignas(64) int32_t q[kLanes16];
  _mm512_store_si512(
      q, BrickIndex(_mm512_srai_epi32(_mm512_add_epi32(p[0], c.ahead[0]), 16),
                    _mm512_srai_epi32(_mm512_add_epi32(p[1], c.ahead[1]), 16),
                    _mm512_srai_epi32(_mm512_add_epi32(p[2], c.ahead[2]), 16), c));
  PrefetchRows<kLanes16, 1>(bricks, q, kBrickSide * kBrickSide + kBrickSide);
}

// PrefetchStarts in the bricks (the cell's four rows).
inline void PrefetchStartsBricks(const RayList& rays, const VolumeBricks& b,
                                 uint32_t from, uint32_t to) {
  const uintptr_t base = reinterpret_cast<uintptr_t>(b.data());
  const auto at = [base](uint64_t i) {
    return reinterpret_cast<const char*>(base + static_cast<uintptr_t>(i * 2));
  };
  for (uint32_t r = from; r < to; ++r) {
    const uint64_t i =
        b.Index(static_cast<uint32_t>(rays.p[0][r] >> 16),
                static_cast<uint32_t>(rays.p[1][r] >> 16),
                static_cast<uint32_t>(rays.p[2][r] >> 16));
    _mm_prefetch(at(i), _MM_HINT_T0);
    _mm_prefetch(at(i + kBrickSide), _MM_HINT_T0);
    _mm_prefetch(at(i + kBrickSide * kBrickSide), _MM_HINT_T0);
    _mm_prefetch(at(i + kBrickSide * kBrickSide + kBrickSide), _MM_HINT_T0);
  }
}

#endif  // VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_BRICKS512_H_
