// SPDX-License-Identifier: MIT
// The software engine at any view direction in AVX2: eight neighbouring rays
// along u of one image row in lanes, stepping k together from the least
// first sample of the eight to the largest last one, each lane masked to its
// own inside interval (ViewGeometry::RayRange) and to the samples skipping
// keeps. A lane's point advances by D in 32-bit lanes (exact for every
// inside point of a volume below 32768 voxels a side; outside points may
// wrap but are never read). The trilinear value is the contract's integer,
// evaluated as TrilinearFast does with the top stage split in 16-bit halves
// so that every lane stays 32 bits:
//   c = 2^16 hi + lo  =>  (c + 2^23) >> 24 = (hi + ((lo + 2^23) >> 16)) >> 8.
// Each pair (x0, x0 + 1) is one 32-bit gather; at x0 = N - 1 the fraction is
// 0 (the point is inside), so the pair (x0 - 1, x0) with weights (0, 256)
// gives the same integer without reading past the row.
#include "host/engines/software/software_internal.h"
#include "host/engines/software/software_shade.h"
#include "host/engines/software/software_view_band.h"

#if VRC_HAVE_X86

#include <immintrin.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstring>

namespace vrc::host::software {

namespace {

// Eight 32-bit loads at base + kScale * idx (every lane's address must be
// valid). On this machine's CPU (AMD EPYC, Zen 4) vpgatherdd costs more than
// the eight scalar loads it stands for (a loop of independent gathers: 1.27
// ns an element against 0.8 emulated, on a loaded machine); with this, the
// two groups stepped together and the vpmaddwd pairs the any-view render
// went from 0.08-0.12 to 0.09-0.15 of +z's samples/s (vrc bench
// --views-only, three rounds each, on a loaded machine). Build with
// -DVRC_VIEW_HW_GATHER=1 for the hardware gathers.
template <int kScale>
VRC_AVX2_INLINE __m256i Gather8(const void* base, __m256i idx) {
#if VRC_VIEW_HW_GATHER
  return _mm256_i32gather_epi32(static_cast<const int*>(base), idx, kScale);
#else
  alignas(32) int32_t ix[kLanes];
  _mm256_store_si256(reinterpret_cast<__m256i*>(ix), idx);
  const char* b = static_cast<const char*>(base);
  const auto ld = [&](int l) {
    int32_t v;
    std::memcpy(&v, b + ptrdiff_t{ix[l]} * kScale, sizeof v);
    return v;
  };
  const __m128i lo = _mm_setr_epi32(ld(0), ld(1), ld(2), ld(3));
  const __m128i hi = _mm_setr_epi32(ld(4), ld(5), ld(6), ld(7));
  return _mm256_inserti128_si256(_mm256_castsi128_si256(lo), hi, 1);
#endif
}

// w0 * (g & 0xffff) + w1 * (g >> 16) - 2^23 for the pair of one 32-bit
// gather and wp = w0 | w1 << 16 (w0 + w1 = 256): one signed vpmaddwd of the
// voxels less 32768 (the sign bit of each half flipped).
VRC_AVX2_INLINE __m256i Pair(__m256i g, __m256i wp) {
  return _mm256_madd_epi16(
      _mm256_xor_si256(g, _mm256_set1_epi32(INT32_MIN | 0x8000)), wp);
}

// min(acc + ((w * X + h) >> 7), max) for the channel X at bit `shift` of e.
VRC_AVX2_INLINE __m256i Channel(__m256i acc, __m256i e, int shift, __m256i w,
                                __m256i m8, __m256i h, __m256i max) {
  const __m256i x = _mm256_and_si256(_mm256_srli_epi32(e, shift), m8);
  const __m256i d =
      _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(w, x), h), 7);
  return _mm256_min_epu32(_mm256_add_epi32(acc, d), max);
}

struct ViewConsts {
  __m256i one, max, h, stop, m8, m16, c256;
  __m256i nx1, ny1, nz1, sy, sz, nbx, nbxy;
  __m256i d[3];
  // Prefetching, as the AVX-512 path's (software_view_avx512.cc).
  __m256i ahead[3], lead_y, lead_z;
  int32_t other_row = 0;
  // Leaping (GroupRun), as the AVX-512 path's.
  __m256 leap_scale[3];
  __m256i block_q16;  // 1 << kBlockQ16Shift
  bool leap_pos[3] = {false, false, false}, leap_axis[3] = {false, false, false};
};


// The two rows of the cell each lane will enter kPrefetchAhead samples on,
// into the cache. Lanes past their last sample (any point, perhaps outside
// the volume) prefetch too: a prefetch never faults, so it is harmless.
VRC_AVX2_INLINE void Prefetch(const uint16_t* vox, const __m256i p[3],
                              const ViewConsts& c) {
  const __m256i qx = _mm256_srai_epi32(_mm256_add_epi32(p[0], c.ahead[0]), 16);
  const __m256i qy = _mm256_add_epi32(
      _mm256_srai_epi32(_mm256_add_epi32(p[1], c.ahead[1]), 16), c.lead_y);
  const __m256i qz = _mm256_add_epi32(
      _mm256_srai_epi32(_mm256_add_epi32(p[2], c.ahead[2]), 16), c.lead_z);
  alignas(32) int32_t q[kLanes];
  _mm256_store_si256(
      reinterpret_cast<__m256i*>(q),
      _mm256_add_epi32(qx, _mm256_add_epi32(_mm256_mullo_epi32(qy, c.sy),
                                            _mm256_mullo_epi32(qz, c.sz))));
  PrefetchRows(vox, q, c.other_row);
}

// The contract's value at the points p of the lanes in `todo` (0 in the
// others).
VRC_AVX2_INLINE __m256i Trilinear8(const uint16_t* vox, const __m256i p[3],
                                   __m256i todo, const ViewConsts& c) {
  __m256i x0 = _mm256_srai_epi32(p[0], 16);
  const __m256i y0 = _mm256_srai_epi32(p[1], 16);
  const __m256i z0 = _mm256_srai_epi32(p[2], 16);
  const __m256i m255 = c.m8;
  __m256i fx = _mm256_and_si256(_mm256_srai_epi32(p[0], 8), m255);
  const __m256i fy = _mm256_and_si256(_mm256_srai_epi32(p[1], 8), m255);
  const __m256i fz = _mm256_and_si256(_mm256_srai_epi32(p[2], 8), m255);
  const __m256i last_x = _mm256_cmpeq_epi32(x0, c.nx1);
  x0 = _mm256_add_epi32(x0, last_x);  // -1 where x0 = N - 1
  fx = _mm256_blendv_epi8(fx, c.c256, last_x);
  // The lanes not in `todo` read voxel 0 (their points may lie anywhere).
  const __m256i dy = _mm256_and_si256(
      _mm256_and_si256(_mm256_cmpgt_epi32(c.ny1, y0), c.sy), todo);
  const __m256i dz = _mm256_and_si256(
      _mm256_and_si256(_mm256_cmpgt_epi32(c.nz1, z0), c.sz), todo);
  const __m256i idx = _mm256_and_si256(
      _mm256_add_epi32(x0, _mm256_add_epi32(_mm256_mullo_epi32(y0, c.sy),
                                            _mm256_mullo_epi32(z0, c.sz))),
      todo);
  const __m256i g00 = Gather8<2>(vox, idx);
  const __m256i g10 = Gather8<2>(vox, _mm256_add_epi32(idx, dy));
  const __m256i g01 = Gather8<2>(vox, _mm256_add_epi32(idx, dz));
  const __m256i g11 =
      Gather8<2>(vox, _mm256_add_epi32(idx, _mm256_add_epi32(dy, dz)));
  const __m256i wp = _mm256_or_si256(_mm256_sub_epi32(c.c256, fx),
                                     _mm256_slli_epi32(fx, 16));
  const __m256i wy0 = _mm256_sub_epi32(c.c256, fy);
  // Each pair is 2^23 short and wy0 + fy = 256: c0 and c1 are 2^31 short,
  // exact mod 2^32 (their values are below 2^32), so flipping bit 31 adds it.
  const __m256i b31 = _mm256_set1_epi32(INT32_MIN);
  const __m256i c0 = _mm256_xor_si256(
      _mm256_add_epi32(_mm256_mullo_epi32(Pair(g00, wp), wy0),
                       _mm256_mullo_epi32(Pair(g10, wp), fy)),
      b31);
  const __m256i c1 = _mm256_xor_si256(
      _mm256_add_epi32(_mm256_mullo_epi32(Pair(g01, wp), wy0),
                       _mm256_mullo_epi32(Pair(g11, wp), fy)),
      b31);
  const __m256i wz0 = _mm256_sub_epi32(c.c256, fz);
  const __m256i hi =
      _mm256_add_epi32(_mm256_mullo_epi32(_mm256_srli_epi32(c0, 16), wz0),
                       _mm256_mullo_epi32(_mm256_srli_epi32(c1, 16), fz));
  const __m256i lo =
      _mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(c0, c.m16), wz0),
                       _mm256_mullo_epi32(_mm256_and_si256(c1, c.m16), fz));
  const __m256i s = _mm256_srli_epi32(
      _mm256_add_epi32(
          hi, _mm256_srli_epi32(
                  _mm256_add_epi32(lo, _mm256_set1_epi32(1 << 23)), 16)),
      8);
  return _mm256_and_si256(s, todo);
}

// The lanes whose sample the skipping keeps; *radius each inside lane's
// block radii (ViewSkip::flags(); 0 in the others).
VRC_AVX2_INLINE __m256i Kept(const uint8_t* flags, const __m256i p[3],
                             __m256i inside, const ViewConsts& c,
                             __m256i* radius) {
  const __m256i bx = _mm256_srai_epi32(p[0], 16 + 3);
  const __m256i by = _mm256_srai_epi32(p[1], 16 + 3);
  const __m256i bz = _mm256_srai_epi32(p[2], 16 + 3);
  const __m256i b =
      _mm256_add_epi32(bx, _mm256_add_epi32(_mm256_mullo_epi32(by, c.nbx),
                                            _mm256_mullo_epi32(bz, c.nbxy)));
  const __m256i f = Gather8<1>(flags, _mm256_and_si256(b, inside));
  *radius = _mm256_and_si256(_mm256_and_si256(f, _mm256_set1_epi32(0xff)), inside);
  const __m256i skip = _mm256_and_si256(
      _mm256_and_si256(f, _mm256_set1_epi32(ViewSkip::kSkipBits)), inside);
  return _mm256_andnot_si256(_mm256_cmpgt_epi32(skip, _mm256_setzero_si256()),
                             inside);
}

struct ViewLanes {
  __m256i a, r, g, b, n;
};

// One sample of the lanes in `todo` (its entry e), per the contract.
VRC_AVX2_INLINE void CompositeEntry8(ViewLanes& s, __m256i e, __m256i todo,
                                     const ViewConsts& c) {
  const __m256i active =
      _mm256_and_si256(todo, _mm256_cmpgt_epi32(c.stop, s.a));
  const __m256i t = _mm256_sub_epi32(c.one, s.a);
  const __m256i w = _mm256_and_si256(
      _mm256_srli_epi32(
          _mm256_add_epi32(_mm256_mullo_epi32(t, _mm256_srli_epi32(e, 24)),
                           c.h),
          7),
      active);
  s.n = _mm256_sub_epi32(s.n, active);
  s.a = _mm256_add_epi32(s.a, w);
  s.r = Channel(s.r, e, 16, w, c.m8, c.h, c.max);
  s.g = Channel(s.g, e, 8, w, c.m8, c.h, c.max);
  s.b = Channel(s.b, e, 0, w, c.m8, c.h, c.max);
}

// One sample of the lanes in `todo` (its value v), per the contract.
VRC_AVX2_INLINE void Composite8(ViewLanes& s, __m256i v, __m256i todo,
                                const uint32_t* lut, const ViewConsts& c) {
  CompositeEntry8(s, Gather8<4>(lut, v), todo, c);
}

// Eight neighbouring rays along u of one image row, in lanes: where they
// are and what they have composited.
struct Group {
  __m256i kf, kl, p[3];
  ViewLanes s;
  int64_t k = 0, kmax = -1;  // the next sample, the last of any lane
  // Skipping: up to here every inside lane's sample is one to composite.
  int64_t keep_until = INT64_MIN;
  uint32_t i0 = 0, row = 0;
  bool live = false;
};

// The group's start (software_view_band.h) in its registers.
VRC_AVX2_INLINE void InitGroup(const ViewGeometry& geo, const RowRange& rr,
                               uint32_t i0, uint32_t row, Group* g) {
  GroupStart<kLanes> st;
  g->i0 = i0;
  g->row = row;
  g->s.a = g->s.r = g->s.g = g->s.b = g->s.n = _mm256_setzero_si256();
  g->live = StartGroup(geo, rr, i0, row, &st);
  if (!g->live) return;
  g->kf = _mm256_load_si256(reinterpret_cast<const __m256i*>(st.kf));
  g->kl = _mm256_load_si256(reinterpret_cast<const __m256i*>(st.kl));
  for (int a = 0; a < 3; ++a) {
    g->p[a] = _mm256_load_si256(reinterpret_cast<const __m256i*>(st.p[a]));
  }
  g->k = st.kmin;
  g->kmax = st.kmax;
  g->keep_until = INT64_MIN;
}

// The samples from k on over which every lane of the group stays as it is,
// as the AVX-512 path's GroupRun.
VRC_AVX2_INLINE int64_t GroupRun(const Group& g, __m256i vk, __m256i inside,
                                 __m256i r, const ViewConsts& c) {
  // (A lane without samples has kf = INT32_MAX, kl = INT32_MIN: never.)
  const __m256i before = _mm256_andnot_si256(_mm256_cmpgt_epi32(vk, g.kl),
                                             _mm256_cmpgt_epi32(g.kf, vk));
  __m256i run = _mm256_blendv_epi8(_mm256_set1_epi32(INT32_MAX),
                                   _mm256_sub_epi32(g.kf, vk), before);
  if (!_mm256_testz_si256(inside, inside)) {
    const __m256i offm = _mm256_set1_epi32((1 << kBlockQ16Shift) - 1);
    const __m256i r19 = _mm256_slli_epi32(r, kBlockQ16Shift);
    const __m256i one = _mm256_set1_epi32(1);
    __m256i t = _mm256_set1_epi32(INT32_MAX);
    for (int a = 0; a < 3; ++a) {
      if (!c.leap_axis[a]) continue;
      // LeapRoom in lanes.
      const __m256i off = _mm256_and_si256(g.p[a], offm);
      const __m256i room =
          c.leap_pos[a]
              ? _mm256_sub_epi32(_mm256_sub_epi32(r19, one), off)
              : _mm256_add_epi32(off, _mm256_sub_epi32(r19, c.block_q16));
      t = _mm256_min_epi32(
          t, _mm256_cvttps_epi32(_mm256_mul_ps(_mm256_cvtepi32_ps(room),
                                               c.leap_scale[a])));
    }
    run = _mm256_blendv_epi8(run, _mm256_add_epi32(t, one), inside);
  }
  __m128i m = _mm_min_epi32(_mm256_castsi256_si128(run),
                            _mm256_extracti128_si256(run, 1));
  m = _mm_min_epi32(m, _mm_shuffle_epi32(m, _MM_SHUFFLE(1, 0, 3, 2)));
  m = _mm_min_epi32(m, _mm_shuffle_epi32(m, _MM_SHUFFLE(2, 3, 0, 1)));
  return std::min<int64_t>(_mm_cvtsi128_si32(m), g.kmax - g.k + 1);
}

// Moves the group on by `n` samples (none of them composited); true.
VRC_AVX2_INLINE bool Leap(Group* g, int64_t n, const ViewConsts& c) {
  const __m256i vn = _mm256_set1_epi32(static_cast<int32_t>(n));
  for (int a = 0; a < 3; ++a) {
    g->p[a] = _mm256_add_epi32(g->p[a], _mm256_mullo_epi32(vn, c.d[a]));
  }
  g->k += n;
  return true;
}

// The group's sample k, then k + 1; false (live false) once every lane is
// past its last sample or has stopped. Where no lane has a sample at k,
// the group leaps (GroupRun) instead.
VRC_AVX2_INLINE bool StepGroup(const uint16_t* vox, const ViewSkip* skip,
                               bool stops, const uint32_t* lut,
                               const ViewConsts& c, Group* g) {
  const __m256i vk = _mm256_set1_epi32(static_cast<int32_t>(g->k));
  const __m256i inside =
      _mm256_andnot_si256(_mm256_or_si256(_mm256_cmpgt_epi32(g->kf, vk),
                                          _mm256_cmpgt_epi32(vk, g->kl)),
                          _mm256_set1_epi32(-1));
  __m256i todo = inside;
  const bool none_inside = _mm256_testz_si256(inside, inside);
  if (skip && g->k > g->keep_until) {
    __m256i radius;
    todo = Kept(skip->flags(), g->p, inside, c, &radius);
    const bool none = _mm256_testz_si256(todo, todo);
    if (!none && _mm256_movemask_epi8(_mm256_cmpeq_epi32(todo, inside)) == -1) {
      // Every inside lane in visible matter: for how long.
      const __m256i keep = _mm256_and_si256(
          _mm256_srli_epi32(radius, ViewSkip::kKeepShift), _mm256_set1_epi32(7));
      g->keep_until = g->k + GroupRun(*g, vk, inside, keep, c) - 1;
    } else if (none) {
      const __m256i r = _mm256_and_si256(radius, _mm256_set1_epi32(ViewSkip::kSkipBits));
      return Leap(g, GroupRun(*g, vk, inside, r, c), c);
    }
  } else if (none_inside) {
    return Leap(g, GroupRun(*g, vk, inside, _mm256_setzero_si256(), c), c);
  }
  Composite8(g->s, Trilinear8(vox, g->p, todo, c), todo, lut, c);
  Prefetch(vox, g->p, c);
  for (int a = 0; a < 3; ++a) g->p[a] = _mm256_add_epi32(g->p[a], c.d[a]);
  if (stops && (g->k & 7) == 7) {
    const __m256i live = _mm256_andnot_si256(
        _mm256_cmpgt_epi32(vk, g->kl), _mm256_cmpgt_epi32(c.stop, g->s.a));
    if (_mm256_testz_si256(live, live)) {
      g->live = false;
      return false;
    }
  }
  ++g->k;
  return true;
}

#define VRC_VIEW_GROUPS_INLINE VRC_AVX2_INLINE
#include "host/engines/software/software_view_groups.h"  // RunGroups
#undef VRC_VIEW_GROUPS_INLINE

// Writes the group's accumulators; the samples it composited.
VRC_AVX2_INLINE uint64_t FinishGroup(const ViewJob& j, const Group& g) {
  GroupEnd<kLanes> e;
  _mm256_store_si256(reinterpret_cast<__m256i*>(e.a), g.s.a);
  _mm256_store_si256(reinterpret_cast<__m256i*>(e.r), g.s.r);
  _mm256_store_si256(reinterpret_cast<__m256i*>(e.g), g.s.g);
  _mm256_store_si256(reinterpret_cast<__m256i*>(e.b), g.s.b);
  _mm256_store_si256(reinterpret_cast<__m256i*>(e.n), g.s.n);
  return WriteGroup(j, g.i0, g.row, e);
}

VRC_AVX2_INLINE void MakeConsts(const ViewJob& j, ViewConsts* cp) {
  ViewConsts& c = *cp;
  const auto& n = j.rays->volume().dims();
  c.one = _mm256_set1_epi32(static_cast<int>(j.dp.One()));
  c.max = _mm256_set1_epi32(static_cast<int>(j.dp.Max()));
  c.h = _mm256_set1_epi32(static_cast<int>(j.dp.Half()));
  c.stop = _mm256_set1_epi32(static_cast<int>(j.stop));
  c.m8 = _mm256_set1_epi32(0xff);
  c.m16 = _mm256_set1_epi32(0xffff);
  c.c256 = _mm256_set1_epi32(256);
  c.nx1 = _mm256_set1_epi32(static_cast<int>(n[0] - 1));
  c.ny1 = _mm256_set1_epi32(static_cast<int>(n[1] - 1));
  c.nz1 = _mm256_set1_epi32(static_cast<int>(n[2] - 1));
  c.sy = _mm256_set1_epi32(static_cast<int>(n[0]));
  c.sz = _mm256_set1_epi32(static_cast<int>(n[0] * n[1]));
  c.nbx = c.nbxy = _mm256_setzero_si256();
  if (const ViewSkip* skip = j.skip) {
    c.nbx = _mm256_set1_epi32(static_cast<int>(skip->blocks()[0]));
    c.nbxy = _mm256_set1_epi32(
        static_cast<int>(skip->blocks()[0] * skip->blocks()[1]));
  }
  const Q16Vec& d = j.rays->geometry().basis().d;
  for (int a = 0; a < 3; ++a) {
    c.d[a] = _mm256_set1_epi32(d[a]);
    c.ahead[a] = _mm256_set1_epi32(d[a] * kPrefetchAhead);  // |d| <= 2^16
  }
  c.lead_y = _mm256_set1_epi32(d[1] > 0 ? 1 : 0);
  c.lead_z = _mm256_set1_epi32(d[2] > 0 ? 1 : 0);
  c.other_row = (d[1] > 0 ? -1 : 1) * static_cast<int32_t>(n[0]);
  c.block_q16 = _mm256_set1_epi32(1 << kBlockQ16Shift);
  for (int a = 0; a < 3; ++a) {
    c.leap_axis[a] = d[a] != 0;
    c.leap_pos[a] = d[a] > 0;
    c.leap_scale[a] = _mm256_set1_ps(d[a] != 0 ? LeapScale(d[a]) : 0.0f);
  }
}

// The lane work of RunViewBand, compiled for AVX2.
struct PathAvx2 {
  static constexpr uint32_t kLanes = software::kLanes;
  using Consts = ViewConsts;
  using Group = software::Group;
  VRC_AVX2 static void MakeConsts(const ViewJob& j, Consts* c) {
    software::MakeConsts(j, c);
  }
  VRC_AVX2 static void Init(const ViewGeometry& geo, const RowRange& rr,
                            uint32_t i0, uint32_t row, Group* g) {
    InitGroup(geo, rr, i0, row, g);
  }
  VRC_AVX2 static void Run(const ViewJob& j, const Consts& c, int64_t k_end,
                           Group* a, Group* b) {
    const Consts local = c;  // known not to alias the groups' registers
    RunGroups(j, local, k_end, a, b);
  }
  VRC_AVX2 static uint64_t Finish(const ViewJob& j, const Group& g) {
    return FinishGroup(j, g);
  }
};

// ---- Shading and MIP / MinIP at any view (DATAPATH "Shading") ----

// The gradient at a point, as the AVX-512 path's Gradients16
// (software_view_avx512.cc says how): each component the difference of the
// trilinear sums of the voxels one step up and one step down from the
// corners, here split as Trilinear8 splits the value's (sum = 2^16 hi +
// lo, each below 2^24), so
//   G = (dhi + ((dlo + 2^23) >> 16)) >> 8   (arithmetic shifts).
// A pair (xa, xb), xb = xa or xa + 1: one 32-bit load at min(xa, N - 2),
// the halves chosen. Lanes outside `m` read voxel 0.
VRC_AVX2_INLINE __m256i PairAt(const uint16_t* vox, __m256i row, __m256i xa,
                               __m256i xb, __m256i m, const ViewConsts& c) {
  const __m256i s = _mm256_min_epi32(xa, _mm256_sub_epi32(c.nx1, _mm256_set1_epi32(1)));
  const __m256i g = Gather8<2>(vox, _mm256_and_si256(_mm256_add_epi32(row, s), m));
  const __m256i lo = _mm256_and_si256(g, c.m16), hi = _mm256_srli_epi32(g, 16);
  const __m256i a = _mm256_blendv_epi8(lo, hi, _mm256_cmpgt_epi32(xa, s));
  const __m256i b = _mm256_blendv_epi8(lo, hi, _mm256_cmpgt_epi32(xb, s));
  return _mm256_or_si256(a, _mm256_slli_epi32(b, 16));
}

struct TriWeights8 {
  __m256i wp, wy0, fy, wz0, fz;
};

// Trilinear8's sum of four pairs (rows y_b at z_c: 00, 10, 01, 11) as hi
// and lo: sum = 2^16 hi + lo.
VRC_AVX2_INLINE void TriSum8(const __m256i (&g)[4], const TriWeights8& w,
                             const ViewConsts& c, __m256i* hi, __m256i* lo) {
  const __m256i b31 = _mm256_set1_epi32(INT32_MIN);
  const __m256i c0 = _mm256_xor_si256(
      _mm256_add_epi32(_mm256_mullo_epi32(Pair(g[0], w.wp), w.wy0),
                       _mm256_mullo_epi32(Pair(g[1], w.wp), w.fy)),
      b31);
  const __m256i c1 = _mm256_xor_si256(
      _mm256_add_epi32(_mm256_mullo_epi32(Pair(g[2], w.wp), w.wy0),
                       _mm256_mullo_epi32(Pair(g[3], w.wp), w.fy)),
      b31);
  *hi = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_srli_epi32(c0, 16), w.wz0),
                         _mm256_mullo_epi32(_mm256_srli_epi32(c1, 16), w.fz));
  *lo = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(c0, c.m16), w.wz0),
                         _mm256_mullo_epi32(_mm256_and_si256(c1, c.m16), w.fz));
}

VRC_AVX2_INLINE __m256i GradientOf8(const __m256i (&up)[4], const __m256i (&down)[4],
                                    const TriWeights8& w, const ViewConsts& c) {
  __m256i hu, lu, hd, ld;
  TriSum8(up, w, c, &hu, &lu);
  TriSum8(down, w, c, &hd, &ld);
  const __m256i dl =
      _mm256_add_epi32(_mm256_sub_epi32(lu, ld), _mm256_set1_epi32(1 << 23));
  return _mm256_srai_epi32(
      _mm256_add_epi32(_mm256_sub_epi32(hu, hd), _mm256_srai_epi32(dl, 16)), 8);
}

// v + 1 and v - 1, clamped to 0 .. n1; a row's first voxel.
VRC_AVX2_INLINE __m256i Up8(__m256i v, __m256i n1) {
  return _mm256_min_epi32(_mm256_add_epi32(v, _mm256_set1_epi32(1)), n1);
}
VRC_AVX2_INLINE __m256i Down8(__m256i v) {
  return _mm256_max_epi32(_mm256_sub_epi32(v, _mm256_set1_epi32(1)),
                          _mm256_setzero_si256());
}
VRC_AVX2_INLINE __m256i Row8(__m256i y, __m256i z, const ViewConsts& c) {
  return _mm256_add_epi32(_mm256_mullo_epi32(y, c.sy), _mm256_mullo_epi32(z, c.sz));
}

// The gradients at the points p of the lanes in `m` (anything in the
// others).
VRC_AVX2_INLINE void Gradients8(const uint16_t* vox, const __m256i p[3],
                                __m256i m, const ViewConsts& c, __m256i g[3]) {
  const __m256i x0 = _mm256_srai_epi32(p[0], 16);
  const __m256i y0 = _mm256_srai_epi32(p[1], 16);
  const __m256i z0 = _mm256_srai_epi32(p[2], 16);
  const __m256i fx = _mm256_and_si256(_mm256_srai_epi32(p[0], 8), c.m8);
  TriWeights8 w;
  w.fy = _mm256_and_si256(_mm256_srai_epi32(p[1], 8), c.m8);
  w.fz = _mm256_and_si256(_mm256_srai_epi32(p[2], 8), c.m8);
  w.wp = _mm256_or_si256(_mm256_sub_epi32(c.c256, fx), _mm256_slli_epi32(fx, 16));
  w.wy0 = _mm256_sub_epi32(c.c256, w.fy);
  w.wz0 = _mm256_sub_epi32(c.c256, w.fz);
  const __m256i x1 = Up8(x0, c.nx1), y1 = Up8(y0, c.ny1), z1 = Up8(z0, c.nz1);
  const __m256i y[2] = {y0, y1}, z[2] = {z0, z1};
  const __m256i yu[2] = {Up8(y0, c.ny1), Up8(y1, c.ny1)}, yd[2] = {Down8(y0), Down8(y1)};
  const __m256i zu[2] = {Up8(z0, c.nz1), Up8(z1, c.nz1)}, zd[2] = {Down8(z0), Down8(z1)};
  __m256i a[4], b[4];
  const __m256i xua = Up8(x0, c.nx1), xub = Up8(x1, c.nx1);
  const __m256i xda = Down8(x0), xdb = Down8(x1);
  for (int q = 0; q < 4; ++q) {
    const __m256i r = Row8(y[q & 1], z[q >> 1], c);
    a[q] = PairAt(vox, r, xua, xub, m, c);
    b[q] = PairAt(vox, r, xda, xdb, m, c);
  }
  g[0] = GradientOf8(a, b, w, c);
  for (int q = 0; q < 4; ++q) {
    a[q] = PairAt(vox, Row8(yu[q & 1], z[q >> 1], c), x0, x1, m, c);
    b[q] = PairAt(vox, Row8(yd[q & 1], z[q >> 1], c), x0, x1, m, c);
  }
  g[1] = GradientOf8(a, b, w, c);
  for (int q = 0; q < 4; ++q) {
    a[q] = PairAt(vox, Row8(y[q & 1], zu[q >> 1], c), x0, x1, m, c);
    b[q] = PairAt(vox, Row8(y[q & 1], zd[q >> 1], c), x0, x1, m, c);
  }
  g[2] = GradientOf8(a, b, w, c);
}

// StepGroup, shaded: a sample whose entry has an opacity in some lane gets
// its gradient, its direction and magnitude indices and the shaded entry.
// It skips and leaps as StepGroup does (a = 0 stays 0 shaded: the
// opacity's skipping is exact for a shaded render too).
VRC_AVX2_INLINE bool StepShaded(const ViewJob& j, const ShadeJob& sj,
                                bool stops, const ViewConsts& c, Group* g) {
  const uint16_t* vox = j.rays->volume().data();
  const ViewSkip* skip = j.skip;  // set (with ViewConsts nbx, nbxy) only where looking up pays
  const __m256i vk = _mm256_set1_epi32(static_cast<int32_t>(g->k));
  const __m256i inside =
      _mm256_andnot_si256(_mm256_or_si256(_mm256_cmpgt_epi32(g->kf, vk),
                                          _mm256_cmpgt_epi32(vk, g->kl)),
                          _mm256_set1_epi32(-1));
  // The composite step's skipping (StepGroup): where no lane keeps a sample
  // the group leaps, and a run every inside lane keeps is looked up once.
  __m256i todo = inside;
  if (skip && g->k > g->keep_until) {
    __m256i radius;
    todo = Kept(skip->flags(), g->p, inside, c, &radius);
    const bool none = _mm256_testz_si256(todo, todo);
    if (!none && _mm256_movemask_epi8(_mm256_cmpeq_epi32(todo, inside)) == -1) {
      const __m256i keep = _mm256_and_si256(
          _mm256_srli_epi32(radius, ViewSkip::kKeepShift), _mm256_set1_epi32(7));
      g->keep_until = g->k + GroupRun(*g, vk, inside, keep, c) - 1;
    } else if (none) {
      const __m256i r = _mm256_and_si256(radius, _mm256_set1_epi32(ViewSkip::kSkipBits));
      return Leap(g, GroupRun(*g, vk, inside, r, c), c);
    }
  } else if (_mm256_testz_si256(inside, inside)) {
    return Leap(g, GroupRun(*g, vk, inside, _mm256_setzero_si256(), c), c);
  }
  if (!_mm256_testz_si256(todo, todo)) {
    __m256i e = Gather8<4>(j.lut, Trilinear8(vox, g->p, todo, c));
    const __m256i need = _mm256_and_si256(
        _mm256_and_si256(todo, _mm256_cmpgt_epi32(c.stop, g->s.a)),
        _mm256_cmpgt_epi32(_mm256_srli_epi32(e, 24), _mm256_setzero_si256()));
    if (!_mm256_testz_si256(need, need)) {
      __m256i gr[3];
      Gradients8(vox, g->p, need, c, gr);
      e = ShadeEntries8(e, gr[0], gr[1], gr[2], sj, c.h);
    }
    CompositeEntry8(g->s, e, todo, c);
  }
  Prefetch(vox, g->p, c);
  for (int a = 0; a < 3; ++a) g->p[a] = _mm256_add_epi32(g->p[a], c.d[a]);
  if (stops && (g->k & 7) == 7) {
    const __m256i live = _mm256_andnot_si256(
        _mm256_cmpgt_epi32(vk, g->kl), _mm256_cmpgt_epi32(c.stop, g->s.a));
    if (_mm256_testz_si256(live, live)) {
      g->live = false;
      return false;
    }
  }
  ++g->k;
  return true;
}

// StepGroup of a MIP (kMax) or MinIP: every inside sample the skipping
// keeps (opacity does not stop); a group's s.a holds the lanes' largest
// value (MinIP: of 65535 less the value), s.r which lanes took a sample, s.n
// the samples taken. j.skip is set only where the values are not wanted,
// its map ModeSkipMap's: a lane whose every sample was left out ends
// cleared, as a ray whose extreme is transparent does.
template <bool kMax>
VRC_AVX2_INLINE bool StepMode(const ViewJob& j, const ViewConsts& c,
                              Group* g) {
  const uint16_t* vox = j.rays->volume().data();
  const ViewSkip* skip = j.skip;
  const __m256i vk = _mm256_set1_epi32(static_cast<int32_t>(g->k));
  const __m256i inside =
      _mm256_andnot_si256(_mm256_or_si256(_mm256_cmpgt_epi32(g->kf, vk),
                                          _mm256_cmpgt_epi32(vk, g->kl)),
                          _mm256_set1_epi32(-1));
  __m256i todo = inside;
  // The composite step's skipping and leaps (StepGroup).
  if (skip && g->k > g->keep_until) {
    __m256i radius;
    todo = Kept(skip->flags(), g->p, inside, c, &radius);
    const bool none = _mm256_testz_si256(todo, todo);
    if (!none && _mm256_movemask_epi8(_mm256_cmpeq_epi32(todo, inside)) == -1) {
      const __m256i keep = _mm256_and_si256(
          _mm256_srli_epi32(radius, ViewSkip::kKeepShift), _mm256_set1_epi32(7));
      g->keep_until = g->k + GroupRun(*g, vk, inside, keep, c) - 1;
    } else if (none) {
      const __m256i r = _mm256_and_si256(radius, _mm256_set1_epi32(ViewSkip::kSkipBits));
      return Leap(g, GroupRun(*g, vk, inside, r, c), c);
    }
  } else if (_mm256_testz_si256(inside, inside)) {
    return Leap(g, GroupRun(*g, vk, inside, _mm256_setzero_si256(), c), c);
  }
  if (!_mm256_testz_si256(todo, todo)) {
    g->s.r = _mm256_or_si256(g->s.r, todo);
    __m256i v = Trilinear8(vox, g->p, todo, c);
    if (!kMax) v = _mm256_xor_si256(v, _mm256_set1_epi32(0xffff));
    g->s.a = _mm256_blendv_epi8(g->s.a, _mm256_max_epu32(g->s.a, v), todo);
    g->s.n = _mm256_sub_epi32(g->s.n, todo);
  }
  Prefetch(vox, g->p, c);
  for (int a = 0; a < 3; ++a) g->p[a] = _mm256_add_epi32(g->p[a], c.d[a]);
  ++g->k;
  return true;
}

struct ShadedStep {
  const ViewJob& j;
  const ViewConsts& c;
  bool stops;
  VRC_AVX2_INLINE bool operator()(Group* g) const {
    return StepShaded(j, *j.shade, stops, c, g);
  }
};

template <bool kMax>
struct ModeStep {
  const ViewJob& j;
  const ViewConsts& c;
  VRC_AVX2_INLINE bool operator()(Group* g) const { return StepMode<kMax>(j, c, g); }
};

// The lane work of RunViewBand for a shaded or MIP / MinIP view.
struct PathShadeAvx2 : PathAvx2 {
  VRC_AVX2 static void Run(const ViewJob& j, const Consts& c, int64_t k_end,
                           Group* a, Group* b) {
    const Consts local = c;
    switch (j.shade->mode) {
      case RenderMode::kMip:
        RunGroupsWith(k_end, a, b, ModeStep<true>{j, local});
        return;
      case RenderMode::kMinip:
        RunGroupsWith(k_end, a, b, ModeStep<false>{j, local});
        return;
      case RenderMode::kComposite: break;
    }
    RunGroupsWith(k_end, a, b, ShadedStep{j, local, j.stop <= j.dp.One()});
  }
  VRC_AVX2 static uint64_t Finish(const ViewJob& j, const Group& g) {
    if (j.shade->mode == RenderMode::kComposite) return FinishGroup(j, g);
    GroupEnd<kLanes> e;
    _mm256_store_si256(reinterpret_cast<__m256i*>(e.a), g.s.a);
    _mm256_store_si256(reinterpret_cast<__m256i*>(e.r), g.s.r);
    _mm256_store_si256(reinterpret_cast<__m256i*>(e.n), g.s.n);
    return WriteModeGroup(j, g.i0, g.row, e);
  }
};

}  // namespace

uint64_t ViewBandAvx2(const ViewJob& j, uint32_t row) {
  return RunViewBand<PathAvx2>(j, row);
}

uint64_t ViewBandShadeAvx2(const ViewJob& j, uint32_t row) {
  return RunViewBand<PathShadeAvx2>(j, row);
}

}  // namespace vrc::host::software

#endif  // VRC_HAVE_X86
