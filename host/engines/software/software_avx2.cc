// SPDX-License-Identifier: MIT
// The software engine's AVX2 path: eight rays at a time (software_renderer.cc
// says how). Compiled for AVX2 by function attributes; run only where the CPU
// has it (ChooseIsa).
#include "host/engines/software/software_internal.h"
#include "host/engines/software/software_shade.h"

#if VRC_HAVE_X86

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

namespace vrc::host::software {

struct Consts {
  __m256i one, max, h, stop, m8;
};

struct Lanes {
  __m256i a, r, g, b, n;  // the four accumulators and samples composited
};

// One sample of eight rays, per the contract, lane by lane. With kStop a ray
// at or past `stop` is left alone (its weight masked to 0, which changes no
// accumulator in either rounding) and not counted.
template <bool kStop>
VRC_AVX2_INLINE void SampleEntry8(Lanes& s, __m256i e, const Consts& c) {
  const __m256i t = _mm256_sub_epi32(c.one, s.a);
  __m256i w = _mm256_srli_epi32(
      _mm256_add_epi32(_mm256_mullo_epi32(t, _mm256_srli_epi32(e, 24)), c.h),
      7);
  if (kStop) {
    const __m256i active = _mm256_cmpgt_epi32(c.stop, s.a);
    w = _mm256_and_si256(w, active);
    s.n = _mm256_sub_epi32(s.n, active);
  }
  s.a = _mm256_add_epi32(s.a, w);
  const __m256i cr = _mm256_and_si256(_mm256_srli_epi32(e, 16), c.m8);
  const __m256i cg = _mm256_and_si256(_mm256_srli_epi32(e, 8), c.m8);
  const __m256i cb = _mm256_and_si256(e, c.m8);
  s.r = _mm256_min_epu32(
      _mm256_add_epi32(
          s.r, _mm256_srli_epi32(
                   _mm256_add_epi32(_mm256_mullo_epi32(w, cr), c.h), 7)),
      c.max);
  s.g = _mm256_min_epu32(
      _mm256_add_epi32(
          s.g, _mm256_srli_epi32(
                   _mm256_add_epi32(_mm256_mullo_epi32(w, cg), c.h), 7)),
      c.max);
  s.b = _mm256_min_epu32(
      _mm256_add_epi32(
          s.b, _mm256_srli_epi32(
                   _mm256_add_epi32(_mm256_mullo_epi32(w, cb), c.h), 7)),
      c.max);
}

template <bool kStop>
VRC_AVX2_INLINE void Sample8(Lanes& s, __m128i vox, const uint32_t* lut,
                             const Consts& c) {
  SampleEntry8<kStop>(s,
                      _mm256_i32gather_epi32(reinterpret_cast<const int*>(lut),
                                             _mm256_cvtepu16_epi32(vox), 4),
                      c);
}

// Whether any ray of `valid` has yet to reach `stop`.
VRC_AVX2_INLINE bool AnyActive(const Lanes& s, const Consts& c,
                               uint32_t valid) {
  const __m256i active = _mm256_cmpgt_epi32(c.stop, s.a);
  return (static_cast<uint32_t>(
              _mm256_movemask_ps(_mm256_castsi256_ps(active))) &
          valid) != 0;
}

// Rays along y or z: u runs along x, so lane l's sample i is at
// base + l + i * step. `lanes` < 8 when the group hangs over the volume's
// edge (those voxels are copied, the rest read as value 0).
template <bool kStop>
VRC_AVX2 void GroupAlongRows(const Job& j, const Consts& c,
                             const std::vector<SampleRun>& runs,
                             const uint16_t* base, int64_t step, uint32_t lanes,
                             uint32_t valid, Lanes& s) {
  for (const SampleRun& r : runs) {
    const uint16_t* p = base + step * static_cast<int64_t>(r.begin);
    uint32_t i = r.begin;
    if (lanes == kLanes) {
      while (i < r.end) {
        const uint32_t e = std::min(r.end, i + 8);
        for (; i < e; ++i, p += step) {
          Sample8<kStop>(s,
                         _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
                         j.lut, c);
        }
        if (kStop && !AnyActive(s, c, valid)) return;
      }
    } else {
      alignas(16) uint16_t tmp[kLanes] = {};
      for (; i < r.end; ++i, p += step) {
        std::memcpy(tmp, p, lanes * sizeof(uint16_t));
        Sample8<kStop>(s, _mm_load_si128(reinterpret_cast<const __m128i*>(tmp)),
                       j.lut, c);
        if (kStop && (i & 7) == 7 && !AnyActive(s, c, valid)) return;
      }
    }
  }
}

// Rays along x: each ray is contiguous (step +-1), lane l starts at ray[l].
// Eight samples of the eight rays are loaded and transposed at a time.
template <bool kStop>
VRC_AVX2 void GroupAlongX(const Job& j, const Consts& c,
                          const std::vector<SampleRun>& runs,
                          const uint16_t* const ray[kLanes], bool negative,
                          uint32_t valid, Lanes& s) {
  for (const SampleRun& r : runs) {
    uint32_t i = r.begin;
    for (; i + 8 <= r.end; i += 8) {
      __m128i in[kLanes], out[kLanes];
      for (uint32_t l = 0; l < kLanes; ++l) {
        const uint16_t* p = negative ? ray[l] - i - 7 : ray[l] + i;
        in[l] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      }
      Transpose8(in, out);
      if (negative) {
        for (int m = 7; m >= 0; --m) Sample8<kStop>(s, out[m], j.lut, c);
      } else {
        for (int m = 0; m < 8; ++m) Sample8<kStop>(s, out[m], j.lut, c);
      }
      if (kStop && !AnyActive(s, c, valid)) return;
    }
    for (; i < r.end; ++i) {
      alignas(16) uint16_t tmp[kLanes];
      for (uint32_t l = 0; l < kLanes; ++l)
        tmp[l] = negative ? *(ray[l] - i) : ray[l][i];
      Sample8<kStop>(s, _mm_load_si128(reinterpret_cast<const __m128i*>(tmp)),
                     j.lut, c);
    }
    if (kStop && !AnyActive(s, c, valid)) return;
  }
}

template <bool kStop>
VRC_AVX2 uint64_t VectorRow(const Job& j, uint32_t v,
                            std::vector<SampleRun>& runs) {
  const RayGeometry& g = *j.g;
  Consts c;
  c.one = _mm256_set1_epi32(static_cast<int>(j.dp.One()));
  c.max = _mm256_set1_epi32(static_cast<int>(j.dp.Max()));
  c.h = _mm256_set1_epi32(static_cast<int>(j.dp.Half()));
  c.stop = _mm256_set1_epi32(static_cast<int>(j.stop));
  c.m8 = _mm256_set1_epi32(0xff);
  const bool along_x = g.dir.axis == 0;
  uint64_t count = 0;
  for (uint32_t ug = g.u0 / kLanes * kLanes; ug < g.u1; ug += kLanes) {
    GroupRuns(j, ug, v, &runs);
    const uint32_t valid = ValidLanes(g, ug);
    Lanes s;
    s.a = s.r = s.g = s.b = s.n = _mm256_setzero_si256();
    if (along_x) {
      const uint16_t* ray[kLanes];
      for (uint32_t l = 0; l < kLanes; ++l) {
        // Lanes outside the box read the box's first ray and are dropped.
        const uint32_t u = (valid >> l & 1) ? ug + l : g.u0;
        ray[l] = j.vox + g.FirstSample(u, v);
      }
      GroupAlongX<kStop>(j, c, runs, ray, g.dir.negative, valid, s);
    } else {
      const uint32_t lanes = std::min(kLanes, g.width - ug);
      GroupAlongRows<kStop>(j, c, runs, j.vox + g.FirstSample(ug, v), g.Step(),
                            lanes, valid, s);
    }
    alignas(32) uint32_t a[kLanes], r[kLanes], gr[kLanes], b[kLanes], n[kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(a), s.a);
    _mm256_store_si256(reinterpret_cast<__m256i*>(r), s.r);
    _mm256_store_si256(reinterpret_cast<__m256i*>(gr), s.g);
    _mm256_store_si256(reinterpret_cast<__m256i*>(b), s.b);
    _mm256_store_si256(reinterpret_cast<__m256i*>(n), s.n);
    const uint64_t run_samples = kStop ? 0 : EmptySpace::RunSamples(runs);
    for (uint32_t l = 0; l < kLanes; ++l) {
      if (!(valid >> l & 1)) continue;
      j.out->set(ug + l, v, Accum{r[l], gr[l], b[l], a[l]});
      count += kStop ? n[l] : run_samples;
    }
  }
  return count;
}

uint64_t Avx2Row(const Job& j, uint32_t v, std::vector<SampleRun>& runs) {
  return j.stop <= j.dp.One() ? VectorRow<true>(j, v, runs)
                              : VectorRow<false>(j, v, runs);
}

// ---- Shading and MIP / MinIP along an axis (DATAPATH "Shading") ----
//
// Eight neighbours along u as above, but each lane's voxels addressed by a
// 32-bit index (the volume below 2^31 voxels, at least two), so that a
// sample's six neighbours are the same loads at offsets: along u per lane
// (su, or 0 at the volume's faces), along v per row and along k per sample.
// Where u runs along x and the group lies inside the row, every load is
// contiguous (the lanes at the row's ends fixed up); elsewhere they are
// gathers. A sample is
// shaded only when some lane's entry has an opacity (a = 0 stays 0 in
// either rounding, and adds nothing), so a transparent sample costs what it
// costs unshaded.

// Voxels at indices idx (each below the volume's size `last` + 1): a 32-bit
// gather of the pair from idx, or at the last voxel the pair before it, so
// that no read passes the volume.
VRC_AVX2_INLINE __m256i Voxels8(const uint16_t* vox, __m256i idx,
                                __m256i last) {
  const __m256i at_end = _mm256_cmpeq_epi32(idx, last);
  const __m256i g = _mm256_i32gather_epi32(
      reinterpret_cast<const int*>(vox), _mm256_add_epi32(idx, at_end), 2);
  return _mm256_blendv_epi8(_mm256_and_si256(g, _mm256_set1_epi32(0xffff)),
                            _mm256_srli_epi32(g, 16), at_end);
}

// A group's lanes along an axis: where they are and their neighbours.
struct AxisGroup {
  __m256i base, up, um;  // first sample's index; + and - neighbour along u
  int64_t base0 = 0;     // lane 0's first sample (contiguous groups)
  int64_t vp = 0, vm = 0;
  int64_t size = 0;  // the volume's voxels
  bool contig = false;
  uint32_t valid = 0;
  // Contiguous groups: the lanes at the volume's - and + face along u (x),
  // whose neighbour there is the voxel itself (all ones there).
  __m256i face_m, face_p;
};

VRC_AVX2_INLINE AxisGroup MakeAxisGroup(const RayGeometry& g,
                                        const std::array<uint32_t, 3>& n,
                                        uint32_t ug, uint32_t v) {
  AxisGroup a;
  a.valid = ValidLanes(g, ug);
  const uint32_t nu = n[g.dir.u_axis()], nv = n[g.dir.v_axis()];
  alignas(32) int32_t base[kLanes], up[kLanes], um[kLanes];
  for (uint32_t l = 0; l < kLanes; ++l) {
    const uint32_t u = (a.valid >> l & 1) ? ug + l : g.u0;
    base[l] = static_cast<int32_t>(g.FirstSample(u, v));
    up[l] = u + 1 < nu ? static_cast<int32_t>(g.su) : 0;
    um[l] = u > 0 ? static_cast<int32_t>(g.su) : 0;
  }
  a.base = _mm256_load_si256(reinterpret_cast<const __m256i*>(base));
  a.up = _mm256_load_si256(reinterpret_cast<const __m256i*>(up));
  a.um = _mm256_load_si256(reinterpret_cast<const __m256i*>(um));
  a.base0 = g.FirstSample(ug, v);
  a.vp = v + 1 < nv ? g.sv : 0;
  a.vm = v > 0 ? g.sv : 0;
  a.size = static_cast<int64_t>(uint64_t{n[0]} * n[1] * n[2]);
  // Every lane in the row: the eight are one run of a row along x, the
  // faces' lanes fixed up (AxisVoxels).
  a.contig = g.su == 1 && a.valid == 0xff;
  a.face_m = _mm256_cmpeq_epi32(a.um, _mm256_setzero_si256());
  a.face_p = _mm256_cmpeq_epi32(a.up, _mm256_setzero_si256());
  return a;
}

// The voxels at element offset `off` from the group's first samples, each
// lane's moved by `delta` (a contiguous group's lanes all by `d`).
VRC_AVX2_INLINE __m256i AxisVoxels(const uint16_t* vox, const AxisGroup& a,
                                   int64_t off, __m256i delta, int64_t d,
                                   __m256i last) {
  const int64_t at = a.base0 + off + d;
  if (a.contig && at >= 0 && at + kLanes <= a.size) {
    const __m256i x = _mm256_cvtepu16_epi32(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(vox + at)));
    if (d == 0) return x;
    // A lane at the face reads its own voxel (the gradient's clamp).
    const __m256i face = d > 0 ? a.face_p : a.face_m;
    if (_mm256_testz_si256(face, face)) return x;
    const __m256i self = _mm256_cvtepu16_epi32(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(vox + at - d)));
    return _mm256_blendv_epi8(x, self, face);
  }
  return Voxels8(vox,
                 _mm256_add_epi32(_mm256_add_epi32(a.base, delta),
                                  _mm256_set1_epi32(static_cast<int32_t>(off))),
                 last);
}

// The table entries of the group's voxels at element offset `off`.
VRC_AVX2_INLINE __m256i AxisEntries(const Job& j, const AxisGroup& ag,
                                    int64_t off, __m256i last) {
  const __m256i val = AxisVoxels(j.vox, ag, off, _mm256_setzero_si256(), 0, last);
  return _mm256_i32gather_epi32(reinterpret_cast<const int*>(j.lut), val, 4);
}

template <bool kStop>
VRC_AVX2 uint64_t ShadeRowT(const Job& j, uint32_t v,
                            std::vector<SampleRun>& runs) {
  const ShadeJob& sj = *j.shade;
  const RayGeometry& g = *j.g;
  const auto& n = sj.vol->dims();
  Consts c;
  c.one = _mm256_set1_epi32(static_cast<int>(j.dp.One()));
  c.max = _mm256_set1_epi32(static_cast<int>(j.dp.Max()));
  c.h = _mm256_set1_epi32(static_cast<int>(j.dp.Half()));
  c.stop = _mm256_set1_epi32(static_cast<int>(j.stop));
  c.m8 = _mm256_set1_epi32(0xff);
  const __m256i last = _mm256_set1_epi32(
      static_cast<int32_t>(uint64_t{n[0]} * n[1] * n[2] - 1));
  const __m256i zero = _mm256_setzero_si256();
  const int ua = g.dir.u_axis(), va = g.dir.v_axis(), ka = g.dir.axis;
  const uint32_t nk = n[ka];
  const int64_t step = g.Step();
  uint64_t count = 0;
  for (uint32_t ug = g.u0 / kLanes * kLanes; ug < g.u1; ug += kLanes) {
    GroupRuns(j, ug, v, &runs);
    const AxisGroup ag = MakeAxisGroup(g, n, ug, v);
    const __m256i um = _mm256_sub_epi32(zero, ag.um);
    Lanes s;
    s.a = s.r = s.g = s.b = s.n = zero;
    for (const SampleRun& r : runs) {
      uint32_t i = r.begin;
      // One sample ahead: sample i + 1's entries are gathered before sample
      // i is shaded (as the AVX-512 rows do).
      __m256i e_next = zero;
      if (i < r.end) e_next = AxisEntries(j, ag, step * static_cast<int64_t>(i), last);
      for (; i < r.end; ++i) {
        const int64_t off = step * static_cast<int64_t>(i);
        __m256i e = e_next;
        if (i + 1 < r.end) e_next = AxisEntries(j, ag, off + step, last);
        __m256i need = _mm256_cmpgt_epi32(_mm256_srli_epi32(e, 24), zero);
        if (kStop) need = _mm256_and_si256(need, _mm256_cmpgt_epi32(c.stop, s.a));
        if ((static_cast<uint32_t>(_mm256_movemask_ps(_mm256_castsi256_ps(need))) &
             ag.valid) != 0) {
          const uint32_t kc = g.dir.negative ? g.k1 - 1 - i : g.k0 + i;
          const int64_t kp = kc + 1 < nk ? g.sk : 0, km = kc > 0 ? g.sk : 0;
          __m256i gr[3];
          gr[ua] = _mm256_sub_epi32(AxisVoxels(j.vox, ag, off, ag.up, 1, last),
                                    AxisVoxels(j.vox, ag, off, um, -1, last));
          gr[va] = _mm256_sub_epi32(AxisVoxels(j.vox, ag, off + ag.vp, zero, 0, last),
                                    AxisVoxels(j.vox, ag, off - ag.vm, zero, 0, last));
          gr[ka] = _mm256_sub_epi32(AxisVoxels(j.vox, ag, off + kp, zero, 0, last),
                                    AxisVoxels(j.vox, ag, off - km, zero, 0, last));
          e = ShadeEntries8(e, gr[0], gr[1], gr[2], sj, c.h);
        }
        SampleEntry8<kStop>(s, e, c);
        if (kStop && (i & 7) == 7 && !AnyActive(s, c, ag.valid)) break;
      }
      if (kStop && !AnyActive(s, c, ag.valid)) break;
    }
    alignas(32) uint32_t a[kLanes], rr[kLanes], gg[kLanes], b[kLanes], cnt[kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(a), s.a);
    _mm256_store_si256(reinterpret_cast<__m256i*>(rr), s.r);
    _mm256_store_si256(reinterpret_cast<__m256i*>(gg), s.g);
    _mm256_store_si256(reinterpret_cast<__m256i*>(b), s.b);
    _mm256_store_si256(reinterpret_cast<__m256i*>(cnt), s.n);
    const uint64_t run_samples = kStop ? 0 : EmptySpace::RunSamples(runs);
    for (uint32_t l = 0; l < kLanes; ++l) {
      if (!(ag.valid >> l & 1)) continue;
      j.out->set(ug + l, v, Accum{rr[l], gg[l], b[l], a[l]});
      count += kStop ? cnt[l] : run_samples;
    }
  }
  return count;
}

// MIP / MinIP along an axis: each ray's extreme value over all its samples
// (transparency does not skip, opacity does not stop), then its entry once.
// The order of a ray's samples does not matter to a maximum, so the row is
// streamed: along y or z (u along x) every sample plane's row of the box
// into a row of maxima, 16 at a time; along x each ray's contiguous run.
// MinIP takes the largest of 65535 less each value. Every sample is read, as
// fast as memory streams (no skipping by value here: it would cost more
// than it saves on a stream), except where j.empty is given (ModeRowSkip).
VRC_AVX2_INLINE uint32_t RunMax(const uint16_t* p, uint32_t len, uint16_t f) {
  const __m256i flip = _mm256_set1_epi16(static_cast<int16_t>(f));
  __m256i m = _mm256_setzero_si256();
  uint32_t i = 0;
  for (; i + 16 <= len; i += 16) {
    m = _mm256_max_epu16(
        m, _mm256_xor_si256(
               _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + i)), flip));
  }
  alignas(32) uint16_t w[16];
  _mm256_store_si256(reinterpret_cast<__m256i*>(w), m);
  uint32_t r = 0;
  for (uint16_t x : w) r = std::max<uint32_t>(r, x);
  for (; i < len; ++i) r = std::max<uint32_t>(r, p[i] ^ f);
  return r;
}

// q[u] = max(q[u], p[u] ^ f) for u < len: one sample plane's row (or part)
// into a row of maxima, 16 lanes at a time, then 8 (a block's row: the
// runs ModeRowSkip takes are mostly multiples of 8).
VRC_AVX2_INLINE void RowMax(const uint16_t* p, uint16_t* q, uint32_t len, uint16_t f) {
  const __m256i flip = _mm256_set1_epi16(static_cast<int16_t>(f));
  uint32_t u = 0;
  for (; u + 16 <= len; u += 16) {
    __m256i* d = reinterpret_cast<__m256i*>(q + u);
    const __m256i x = _mm256_xor_si256(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + u)), flip);
    _mm256_storeu_si256(d, _mm256_max_epu16(_mm256_loadu_si256(d), x));
  }
  if (u + 8 <= len) {
    __m128i* d = reinterpret_cast<__m128i*>(q + u);
    const __m128i x = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + u)),
                                    _mm256_castsi256_si128(flip));
    _mm_storeu_si128(d, _mm_max_epu16(_mm_loadu_si128(d), x));
    u += 8;
  }
  for (; u < len; ++u) q[u] = std::max<uint16_t>(q[u], p[u] ^ f);
}

// Row v of a MIP / MinIP of the picture (no values wanted) along an axis,
// leaving out the samples of the blocks j.empty shows empty: those of
// ModeSkipMap's map, as the AVX-512 rows (ModeRowSkip16) and the scalar
// rays (MipAxisRow) do, so that a ray ends cleared where it read no sample
// and otherwise with the entry of the largest it read (docs/DATAPATH.md,
// "MIP and MinIP", the picture alone). Along y or z (u along x) each block
// layer of k takes its runs of kept blocks along u, plane by plane; along x
// each ray its runs of kept blocks along k. The samples read.
template <bool kMax>
VRC_AVX2 uint64_t ModeRowSkip(const Job& j, uint32_t v) {
  const RayGeometry& g = *j.g;
  const uint32_t width = g.u1 - g.u0;
  const uint16_t f = kMax ? 0 : 0xffff;
  thread_local std::vector<uint16_t> row;
  thread_local std::vector<uint8_t> took;
  row.assign(width, 0);
  took.assign(width, 0);
  const int ka = g.dir.axis, ua = g.dir.u_axis(), va = g.dir.v_axis();
  const uint64_t bv = v / kBlockEdge;  // the row's blocks on the v axis
  const uint32_t kb0 = g.k0 / kBlockEdge, kb1 = (g.k1 - 1) / kBlockEdge;
  const uint32_t ub0 = g.u0 / kBlockEdge, ub1 = (g.u1 - 1) / kBlockEdge;
  // The blocks' flags (Index order) and each axis's stride among them.
  const uint8_t* empty = j.empty->flags().data();
  const std::array<uint32_t, 3>& nb = j.empty->blocks().blocks();
  const std::array<uint64_t, 3> bs = {1, nb[0], uint64_t{nb[0]} * nb[1]};
  uint64_t count = 0;
  // The order of a ray's samples does not matter to its extreme: k upwards.
  const uint16_t* base = j.vox + int64_t{v} * g.sv;
  if (g.su == 1) {
    thread_local std::vector<std::array<uint32_t, 2>> runs;  // [u, u end)
    for (uint32_t kb = kb0; kb <= kb1; ++kb) {
      // u along x: the row of blocks is contiguous in the flags.
      const uint8_t* e = empty + bv * bs[va] + uint64_t{kb} * bs[ka];
      runs.clear();
      for (uint32_t ub = ub0; ub <= ub1; ++ub) {
        if (e[ub]) continue;
        const uint32_t first = ub;
        while (ub < ub1 && !e[ub + 1]) ++ub;
        const uint32_t a = std::max(g.u0, first * kBlockEdge);
        const uint32_t b = std::min(g.u1, (ub + 1) * kBlockEdge);
        runs.push_back({a - g.u0, b - g.u0});
        std::fill(took.begin() + (a - g.u0), took.begin() + (b - g.u0), 1);
      }
      if (runs.empty()) continue;
      const uint32_t lo = std::max(g.k0, kb * kBlockEdge);
      const uint32_t hi = std::min(g.k1, (kb + 1) * kBlockEdge);
      for (uint32_t k = lo; k < hi; ++k) {
        const uint16_t* p = base + int64_t{k} * g.sk + g.u0;
        for (const auto& r : runs) RowMax(p + r[0], row.data() + r[0], r[1] - r[0], f);
      }
      for (const auto& r : runs) count += uint64_t{r[1] - r[0]} * (hi - lo);
    }
  } else {
    // Along x: each ray's kept runs of k, contiguous.
    for (uint32_t u = g.u0; u < g.u1; ++u) {
      const uint8_t* e = empty + bv * bs[va] + uint64_t{u / kBlockEdge} * bs[ua];
      const uint16_t* ray = base + int64_t{u} * g.su;
      uint32_t r = 0;
      for (uint32_t kb = kb0; kb <= kb1; ++kb) {
        if (e[kb * bs[ka]]) continue;
        const uint32_t lo = std::max(g.k0, kb * kBlockEdge);
        while (kb < kb1 && !e[(kb + 1) * bs[ka]]) ++kb;  // the next kept blocks too
        const uint32_t hi = std::min(g.k1, (kb + 1) * kBlockEdge);
        r = std::max(r, RunMax(ray + int64_t{lo} * g.sk, hi - lo, f));
        count += hi - lo;
        took[u - g.u0] = 1;
      }
      row[u - g.u0] = static_cast<uint16_t>(r);
    }
  }
  WriteModeRowTook(j, v, g.u0, row, took, f);
  return count;
}

template <bool kMax>
VRC_AVX2 uint64_t ModeRowT(const Job& j, uint32_t v) {
  if (j.empty) return ModeRowSkip<kMax>(j, v);
  const RayGeometry& g = *j.g;
  const int64_t step = g.Step();
  const uint32_t len = g.samples_per_ray(), width = g.u1 - g.u0;
  const uint16_t f = kMax ? 0 : 0xffff;
  thread_local std::vector<uint16_t> row;
  row.assign(width, 0);
  if (g.su == 1) {
    const uint16_t* p = j.vox + g.FirstSample(g.u0, v);
    for (uint32_t i = 0; i < len; ++i, p += step) RowMax(p, row.data(), width, f);
  } else {
    for (uint32_t u = 0; u < width; ++u) {
      const uint16_t* ray = j.vox + g.FirstSample(g.u0 + u, v);
      // Backwards, the ray's samples end at its first.
      row[u] = static_cast<uint16_t>(
          RunMax(g.dir.negative ? ray - (len - 1) : ray, len, f));
    }
  }
  return WriteModeRow(j, v, g.u0, row, f, len);
}

uint64_t Avx2ShadeRow(const Job& j, uint32_t v, std::vector<SampleRun>& runs) {
  switch (j.shade->mode) {
    case RenderMode::kMip: return ModeRowT<true>(j, v);
    case RenderMode::kMinip: return ModeRowT<false>(j, v);
    case RenderMode::kComposite: break;
  }
  return j.stop <= j.dp.One() ? ShadeRowT<true>(j, v, runs)
                              : ShadeRowT<false>(j, v, runs);
}

}  // namespace vrc::host::software

#endif  // VRC_HAVE_X86
