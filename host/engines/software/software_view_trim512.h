// SPDX-License-Identifier: MIT
// The AVX-512 stream's cut of its rays (TrimRays): the leaps over the
// clear cells (ClearCells, software_internal.h) and the blocks, sixteen
// rays a vector, four vectors at once, from both ends of each ray.
// Included by software_view_avx512.cc inside its namespace, after Consts,
// Kept, LaneRun and RayList, as software_view_bricks512.h is: not a header
// of its own.
#ifndef VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_TRIM512_H_
#define VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_TRIM512_H_

// TrimRays' leaps over ClearCells: from where the blocks stop, each lane
// leaps while its sample's cell is clear, over the cube of cells its
// radius gives (as LaneRun over blocks, with cells of 4 voxels).
constexpr int kCellQ16Shift = 16 + __builtin_ctz(kCellEdge);
// The samples from p on inside the cube of cells within r - 1 of p's cell
// (r >= 1; LeapRoom's rooms with cells for blocks, below 2^24 for r <=
// kMaxCellRadius).
VRC_VIEW512_INLINE __m512i CellCubeRun(const __m512i p[3], __m512i r,
                                       const Consts& c) {
  const __m512i offm = _mm512_set1_epi32((1 << kCellQ16Shift) - 1);
  const __m512i r18 = _mm512_slli_epi32(r, kCellQ16Shift);
  __m512i t = _mm512_set1_epi32(INT32_MAX - 1);
  for (int a = 0; a < 3; ++a) {
    if (!c.leap_axis[a]) continue;
    const __m512i off = _mm512_and_si512(p[a], offm);
    // (r << 18) - 1 - off that way; off + ((r - 1) << 18) the other.
    const __m512i room =
        c.leap_pos[a]
            ? _mm512_sub_epi32(_mm512_sub_epi32(r18, c.inc), off)
            : _mm512_add_epi32(off, _mm512_sub_epi32(r18, _mm512_add_epi32(offm, c.inc)));
    t = _mm512_min_epi32(
        t, _mm512_cvttps_epi32(
               _mm512_mul_ps(_mm512_cvtepi32_ps(room), c.leap_scale[a])));
  }
  return _mm512_add_epi32(t, c.inc);
}
// The samples from p on inside p's cell.
VRC_VIEW512_INLINE __m512i CellLeap(const __m512i p[3], const Consts& c) {
  return CellCubeRun(p, c.inc, c);
}

// One leap over skippable blocks of the lanes of *act (never past a sample
// the blocks keep, ViewSkip::Skip; LaneRun), at most to `limit`: the
// lanes at a kept sample leave *act, the others leap; *act keeps those
// still short of the limit. Every point visited must be inside (the
// caller's limit sees to it).
VRC_VIEW512_INLINE void SkipLeap(const uint8_t* flags, __m512i p[3],
                                 __m512i limit, __m512i* run, __mmask16* act,
                                 const Consts& c) {
  __m512i radius;
  *act &= static_cast<__mmask16>(~Kept(flags, p, *act, c, &radius));
  const __m512i step = _mm512_min_epi32(
      LaneRun(p, _mm512_and_si512(radius, _mm512_set1_epi32(ViewSkip::kSkipBits)), c),
      _mm512_sub_epi32(limit, *run));
  *run = _mm512_mask_add_epi32(*run, *act, *run, step);
  for (int a = 0; a < 3; ++a) {
    p[a] = _mm512_mask_add_epi32(p[a], *act, p[a], _mm512_mullo_epi32(step, c.d[a]));
  }
  *act &= _mm512_cmpgt_epi32_mask(limit, *run);
}

// One leap over clear cells (CellCubeRun, the cell's radius), as SkipLeap.
VRC_VIEW512_INLINE void CellStep(const uint8_t* cells, __m512i p[3],
                                 __m512i limit, __m512i* run, __mmask16* act,
                                 const Consts& c) {
  const __m512i cell = _mm512_add_epi32(
      _mm512_srai_epi32(p[0], kCellQ16Shift),
      _mm512_add_epi32(
          _mm512_mullo_epi32(_mm512_srai_epi32(p[1], kCellQ16Shift), c.cnx),
          _mm512_mullo_epi32(_mm512_srai_epi32(p[2], kCellQ16Shift), c.cnxy)));
  const __m512i f =
      _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), *act, cell, cells, 1);
  *act = _mm512_mask_test_epi32_mask(*act, f, c.m8);
  // A clear cell's byte is its radius (ClearCells).
  const __m512i step = _mm512_min_epi32(CellCubeRun(p, _mm512_and_si512(f, c.m8), c),
                                        _mm512_sub_epi32(limit, *run));
  *run = _mm512_mask_add_epi32(*run, *act, *run, step);
  for (int a = 0; a < 3; ++a) {
    p[a] = _mm512_mask_add_epi32(p[a], *act, p[a], _mm512_mullo_epi32(step, c.d[a]));
  }
  *act &= _mm512_cmpgt_epi32_mask(limit, *run);
}

// Sixteen rays of TrimRays: their counts, pixels, first and last points,
// the samples cut off each end so far (lead, tail), the lanes that hold a
// ray (m) and those whose two cuts met (met: nothing left).
struct TrimLanes {
  __m512i cnt, pix, p[3], e[3], lead, tail;
  __mmask16 m, met;
};

// Cuts from every ray of *rays its samples before the first and after the
// last one skipping keeps (issue 30's entry and exit per ray: on the walnut
// at 35,25 a quarter of the samples, nearly all its skippable ones), with
// leaps from either end (`back`: c with D reversed). The rays left with no
// sample leave the list (their pixels stay clear); each kept ray's trail
// holds the samples cut off its end. Returns the samples cut off the rays'
// starts and the rays that left (all clear: the visited count of a render
// that does not look blocks up takes them while A = 0 < stop). `cells`
// (ClearCells, or null) cut further where skip's blocks end: the start is
// cut to the first sample, from the first the blocks keep on, whose cell
// is not clear; the end likewise backwards.
//
// Each leap waits on its gather, so that kTrimGroups groups of sixteen rays
// leap at both ends at once, each chain's gathers waiting beside the
// others'. The end's leaps are limited by the ray's count rather than by
// what the start's cut left: that gives the same cut (a run limited to L is
// the run limited to the count clamped to L, the leaps being the same until
// one reaches L, and where it reaches L nothing is left either way). A lane
// whose two cuts meet (lead + tail >= count) has nothing left whatever
// either does next (the start's only grows), and stops both.
constexpr int kTrimGroups = 4;
VRC_VIEW512 uint64_t TrimRays(const uint8_t* flags, const uint8_t* cells,
                              const Consts& c, const Consts& back,
                              RayList* rays) {
  const uint32_t total = static_cast<uint32_t>(rays->count.size());
  rays->trail.resize(total);
  int32_t* count = rays->count.data();
  int32_t* pixel = rays->pixel.data();
  int32_t* trail = rays->trail.data();
  int32_t* q[3] = {rays->p[0].data(), rays->p[1].data(), rays->p[2].data()};
  const __m512i zero = _mm512_setzero_si512();
  uint64_t cut = 0;
  uint32_t out = 0;
  constexpr uint32_t kStride = kTrimGroups * kLanes16;
  for (uint32_t i0 = 0; i0 < total; i0 += kStride) {
    TrimLanes t[kTrimGroups];
    for (int g = 0; g < kTrimGroups; ++g) {
      const uint32_t i = i0 + g * kLanes16;
      const uint32_t n = i < total ? std::min(kLanes16, total - i) : 0;
      TrimLanes& x = t[g];
      x.m = static_cast<__mmask16>((1u << n) - 1);
      x.met = 0;
      x.cnt = _mm512_maskz_loadu_epi32(x.m, count + i);
      x.pix = _mm512_maskz_loadu_epi32(x.m, pixel + i);
      // The last sample's point, p + (count - 1) D.
      const __m512i last = _mm512_sub_epi32(x.cnt, c.inc);
      for (int a = 0; a < 3; ++a) {
        x.p[a] = _mm512_maskz_loadu_epi32(x.m, q[a] + i);
        x.e[a] = _mm512_add_epi32(x.p[a], _mm512_mullo_epi32(last, c.d[a]));
      }
      x.lead = x.tail = zero;
    }
    // The blocks' leaps from both ends, then the cells' (each end's from
    // where its blocks stopped).
    for (int pass = 0; pass < (cells ? 2 : 1); ++pass) {
      // (A lane not met has lead + tail < count: both short of it.)
      __mmask16 af[kTrimGroups], ab[kTrimGroups];
      bool any = false;
      for (int g = 0; g < kTrimGroups; ++g) {
        af[g] = ab[g] = t[g].m & static_cast<__mmask16>(~t[g].met);
        any = any || af[g] != 0;
      }
      while (any) {
        any = false;
        for (int g = 0; g < kTrimGroups; ++g) {
          TrimLanes& x = t[g];
          if ((af[g] | ab[g]) == 0) continue;
          if (pass == 0) {
            if (af[g] != 0) SkipLeap(flags, x.p, x.cnt, &x.lead, &af[g], c);
            if (ab[g] != 0) SkipLeap(flags, x.e, x.cnt, &x.tail, &ab[g], back);
          } else {
            if (af[g] != 0) CellStep(cells, x.p, x.cnt, &x.lead, &af[g], c);
            if (ab[g] != 0) CellStep(cells, x.e, x.cnt, &x.tail, &ab[g], back);
          }
          x.met |= x.m & _mm512_cmpge_epi32_mask(_mm512_add_epi32(x.lead, x.tail), x.cnt);
          af[g] &= static_cast<__mmask16>(~x.met);
          ab[g] &= static_cast<__mmask16>(~x.met);
          any = any || (af[g] | ab[g]) != 0;
        }
      }
    }
    // Stored at `out` <= i0 + 16 g: the loads of lanes i0 .. are done.
    for (int g = 0; g < kTrimGroups; ++g) {
      const TrimLanes& x = t[g];
      const __m512i left = _mm512_sub_epi32(x.cnt, x.lead);
      const __mmask16 keep = x.m & static_cast<__mmask16>(~x.met) &
                             _mm512_cmpgt_epi32_mask(left, x.tail);
      // The cut: a kept ray's start, a whole ray that left.
      cut += static_cast<uint32_t>(
          _mm512_reduce_add_epi32(_mm512_mask_mov_epi32(x.cnt, keep, x.lead)));
      _mm512_mask_compressstoreu_epi32(count + out, keep, _mm512_sub_epi32(left, x.tail));
      _mm512_mask_compressstoreu_epi32(pixel + out, keep, x.pix);
      _mm512_mask_compressstoreu_epi32(trail + out, keep, x.tail);
      for (int a = 0; a < 3; ++a) {
        _mm512_mask_compressstoreu_epi32(q[a] + out, keep, x.p[a]);
      }
      out += static_cast<uint32_t>(__builtin_popcount(keep));
    }
  }
  rays->count.resize(out);
  rays->pixel.resize(out);
  rays->trail.resize(out);
  for (auto& v : rays->p) v.resize(out);
  return cut;
}

#endif  // VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_TRIM512_H_
