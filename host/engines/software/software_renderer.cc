// The software engines: the bit-exact fixed-point one and "maximum".
//
// The fixed-point engine has three paths, the best the machine has (or the
// one VRC_SOFTWARE_ISA names): AVX-512, AVX2 and a scalar loop. All share
// out their work on the process's thread pool (host/core/thread_pool.h).
//
// AVX-512 (below, "the band engine") walks 32 rays at once: 8 neighbours
// along u in each of 4 image rows, two 16-lane registers, and orders its
// reads so that every direction costs the same (the paper's x direction was
// slowest because of the cache): along y and z a band of rows takes every
// tile's next block layer before the next layer, so neighbouring tiles use a
// cache line while it is in L1; along x, where rays are contiguous, each
// tile goes through, its rays' samples transposed in registers. It asks for
// the cache lines it needs next itself.
//
// AVX2 walks rays eight at a time: eight neighbours along u, aligned to 8,
// advance one sample together, one 32-bit lane a ray. Along y and z the
// eight voxels of a step are neighbours in memory (u runs along x); along x
// each ray is contiguous, so eight rays' next eight samples are loaded and
// transposed in registers.
//
// An aligned group of eight along u (an AVX2 group, a row of a band tile)
// lies in one block of host/core/empty_space.h, so empty-space skipping is
// decided once a group and block, and the early stop at A = ONE once every
// eight samples.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define VRC_HAVE_X86 1
#else
#define VRC_HAVE_X86 0
#endif

#include "host/core/empty_space.h"
#include "host/engines/renderer.h"
#include "host/core/thread_pool.h"

namespace vrc::host {

namespace {

constexpr uint32_t kLanes = 8;  // rays a group; divides kBlockEdge
static_assert(kBlockEdge % kLanes == 0, "a group must lie in one block");

// Runs body(i) for i in [0, count) on the shared pool, reporting progress
// (the fraction of indices done) from the calling thread.
template <typename Body>
void ParallelItems(uint32_t count, const RenderParams& p, Body body) {
  const std::function<void(uint32_t)> run = body;
  std::function<void(uint32_t)> done;
  if (p.progress) {
    done = [&](uint32_t d) {
      if (d % 16 == 0 || d == count) p.progress(static_cast<double>(d) / count);
    };
  }
  ParallelFor(count, p.threads, run, done);
  if (p.progress) p.progress(1.0);
}

// The blocks a render skips with: the caller's, or built for this render.
struct Skipping {
  std::shared_ptr<const MinMaxBlocks> blocks;
  std::unique_ptr<EmptySpace> empty;
};

Skipping MakeSkipping(const Volume& vol, const MapTable& map,
                      const RenderParams& p) {
  Skipping s;
  if (!p.skip) return s;
  if (p.blocks && p.blocks->Fits(vol)) {
    s.blocks = p.blocks;
  } else {
    s.blocks = std::make_shared<MinMaxBlocks>(vol, p.threads);
  }
  s.empty = std::make_unique<EmptySpace>(*s.blocks, map);
  return s;
}

// What every group of a fixed-point render shares.
struct Job {
  const RayGeometry* g = nullptr;
  const uint32_t* lut = nullptr;
  const uint16_t* vox = nullptr;
  Datapath dp;
  uint32_t stop = 0;  // a ray stops once A >= stop (ONE + 1: never)
  const EmptySpace* empty = nullptr;
  AccumImage* out = nullptr;
};

// The lanes of group `ug` (its first u, a multiple of kLanes) inside the
// box, as a bit mask.
uint32_t ValidLanes(const RayGeometry& g, uint32_t ug) {
  uint32_t m = 0;
  for (uint32_t l = 0; l < kLanes; ++l) {
    if (ug + l >= g.u0 && ug + l < g.u1) m |= 1u << l;
  }
  return m;
}

// The runs of a group: those of the empty-space structure, or the whole ray.
void GroupRuns(const Job& j, uint32_t ug, uint32_t v,
               std::vector<SampleRun>* runs) {
  if (j.empty) {
    j.empty->RayRuns(*j.g, ug, v, runs);
  } else {
    runs->assign(1, SampleRun{0, j.g->samples_per_ray()});
  }
}

// The plain engine: one ray at a time, for machines without AVX2 (and the
// cross-check of the vector one, VRC_SOFTWARE_SCALAR=1).
uint64_t ScalarRow(const Job& j, uint32_t v, std::vector<SampleRun>& runs) {
  const RayGeometry& g = *j.g;
  const int64_t step = g.Step();
  uint64_t count = 0;
  for (uint32_t ug = g.u0 / kLanes * kLanes; ug < g.u1; ug += kLanes) {
    GroupRuns(j, ug, v, &runs);
    for (uint32_t u = std::max(ug, g.u0); u < std::min(ug + kLanes, g.u1); ++u) {
      const uint16_t* ray = j.vox + g.FirstSample(u, v);
      Accum a;
      for (const SampleRun& r : runs) {
        const uint16_t* s = ray + step * static_cast<int64_t>(r.begin);
        uint32_t i = r.begin;
        for (; i < r.end && a.a < j.stop; ++i, s += step) {
          j.dp.Sample(a, j.lut[*s]);
        }
        count += i - r.begin;
        if (a.a >= j.stop) break;
      }
      j.out->set(u, v, a);
    }
  }
  return count;
}

#if VRC_HAVE_X86

#define VRC_AVX2 __attribute__((target("avx2")))
#define VRC_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline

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
VRC_AVX2_INLINE void Sample8(Lanes& s, __m128i vox, const uint32_t* lut,
                             const Consts& c) {
  const __m256i e = _mm256_i32gather_epi32(reinterpret_cast<const int*>(lut),
                                           _mm256_cvtepu16_epi32(vox), 4);
  const __m256i t = _mm256_sub_epi32(c.one, s.a);
  __m256i w = _mm256_srli_epi32(
      _mm256_add_epi32(_mm256_mullo_epi32(t, _mm256_srli_epi32(e, 24)), c.h), 7);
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
      _mm256_add_epi32(s.r, _mm256_srli_epi32(
                                _mm256_add_epi32(_mm256_mullo_epi32(w, cr), c.h), 7)),
      c.max);
  s.g = _mm256_min_epu32(
      _mm256_add_epi32(s.g, _mm256_srli_epi32(
                                _mm256_add_epi32(_mm256_mullo_epi32(w, cg), c.h), 7)),
      c.max);
  s.b = _mm256_min_epu32(
      _mm256_add_epi32(s.b, _mm256_srli_epi32(
                                _mm256_add_epi32(_mm256_mullo_epi32(w, cb), c.h), 7)),
      c.max);
}

// Whether any ray of `valid` has yet to reach `stop`.
VRC_AVX2_INLINE bool AnyActive(const Lanes& s, const Consts& c, uint32_t valid) {
  const __m256i active = _mm256_cmpgt_epi32(c.stop, s.a);
  return (static_cast<uint32_t>(_mm256_movemask_ps(_mm256_castsi256_ps(active))) &
          valid) != 0;
}

// 8 x 8 16-bit transpose: in[l] holds eight samples of ray l; out[m] holds
// sample m of the eight rays.
VRC_AVX2_INLINE void Transpose8(const __m128i in[8], __m128i out[8]) {
  const __m128i t0 = _mm_unpacklo_epi16(in[0], in[1]);
  const __m128i t1 = _mm_unpackhi_epi16(in[0], in[1]);
  const __m128i t2 = _mm_unpacklo_epi16(in[2], in[3]);
  const __m128i t3 = _mm_unpackhi_epi16(in[2], in[3]);
  const __m128i t4 = _mm_unpacklo_epi16(in[4], in[5]);
  const __m128i t5 = _mm_unpackhi_epi16(in[4], in[5]);
  const __m128i t6 = _mm_unpacklo_epi16(in[6], in[7]);
  const __m128i t7 = _mm_unpackhi_epi16(in[6], in[7]);
  const __m128i s0 = _mm_unpacklo_epi32(t0, t2);
  const __m128i s1 = _mm_unpackhi_epi32(t0, t2);
  const __m128i s2 = _mm_unpacklo_epi32(t1, t3);
  const __m128i s3 = _mm_unpackhi_epi32(t1, t3);
  const __m128i s4 = _mm_unpacklo_epi32(t4, t6);
  const __m128i s5 = _mm_unpackhi_epi32(t4, t6);
  const __m128i s6 = _mm_unpacklo_epi32(t5, t7);
  const __m128i s7 = _mm_unpackhi_epi32(t5, t7);
  out[0] = _mm_unpacklo_epi64(s0, s4);
  out[1] = _mm_unpackhi_epi64(s0, s4);
  out[2] = _mm_unpacklo_epi64(s1, s5);
  out[3] = _mm_unpackhi_epi64(s1, s5);
  out[4] = _mm_unpacklo_epi64(s2, s6);
  out[5] = _mm_unpackhi_epi64(s2, s6);
  out[6] = _mm_unpacklo_epi64(s3, s7);
  out[7] = _mm_unpackhi_epi64(s3, s7);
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
          Sample8<kStop>(s, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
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
      for (uint32_t l = 0; l < kLanes; ++l) tmp[l] = negative ? *(ray[l] - i) : ray[l][i];
      Sample8<kStop>(s, _mm_load_si128(reinterpret_cast<const __m128i*>(tmp)), j.lut,
                     c);
    }
    if (kStop && !AnyActive(s, c, valid)) return;
  }
}

template <bool kStop>
VRC_AVX2 uint64_t VectorRow(const Job& j, uint32_t v, std::vector<SampleRun>& runs) {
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

// The AVX-512 engine works a band of kBandRows image rows at a time, in
// tiles of the 8 x kBandRows rays of one aligned group of u (kRegs 16-lane
// registers of two rows each), and in chunks along k of one block layer (up
// to kBlockEdge samples). A tile's accumulators wait in memory between its
// chunks. Along y and z the band takes chunk after chunk, every tile in
// each, so that a chunk reads a few rows of its k planes across the whole
// width and neighbouring tiles share each cache line while it is in L1.
// Along x a ray is contiguous: the band takes tile after tile, each through
// all its chunks, transposing its rays' eight samples in registers. The
// independent registers of a step keep several table gathers in flight (on
// this machine the gather, not the arithmetic, bounds the rate; eight rows,
// four registers, measured no faster than four rows and slower along x). A
// tile lies in one block, so empty-space skipping is one flag a tile and
// chunk, and the stop at A = ONE is checked once a tile and chunk.
// GCC 12's AVX-512 intrinsics start from _mm512_undefined_epi32(), which
// its own -Wmaybe-uninitialized then reports at every use once inlined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

constexpr uint32_t kBandRows = 4;          // divides kBlockEdge
constexpr uint32_t kRegs = kBandRows / 2;  // 16-lane registers a tile
static_assert(kBlockEdge % kBandRows == 0, "a band must lie in one block row");

#define VRC_AVX512 __attribute__((target("avx2,avx512f,avx512bw")))
#define VRC_AVX512_INLINE \
  __attribute__((target("avx2,avx512f,avx512bw"), always_inline)) inline
#define VRC_AVX512_INLINE_LAMBDA \
  __attribute__((target("avx2,avx512f,avx512bw"), always_inline))

struct Consts16 {
  __m512i one, max, h, stop, m8, inc;
};

struct Lanes16 {
  __m512i a, r, g, b, n;
};

// One tile's accumulators between chunks, two registers of a, r, g, b, n
// (kept as plain words: a vector does not align its elements to 64 bytes).
struct TileState {
  uint32_t acc[kRegs][5][16];
  uint32_t valid[kRegs];  // lanes inside the box (bit 8 * row + l)
  bool active;            // some valid lane has yet to reach the stop
};

VRC_AVX512_INLINE Lanes16 LoadLanes(const uint32_t (&w)[5][16]) {
  Lanes16 s;
  s.a = _mm512_loadu_si512(w[0]);
  s.r = _mm512_loadu_si512(w[1]);
  s.g = _mm512_loadu_si512(w[2]);
  s.b = _mm512_loadu_si512(w[3]);
  s.n = _mm512_loadu_si512(w[4]);
  return s;
}

VRC_AVX512_INLINE void StoreLanes(const Lanes16& s, uint32_t (&w)[5][16]) {
  _mm512_storeu_si512(w[0], s.a);
  _mm512_storeu_si512(w[1], s.r);
  _mm512_storeu_si512(w[2], s.g);
  _mm512_storeu_si512(w[3], s.b);
  _mm512_storeu_si512(w[4], s.n);
}

template <bool kStop>
VRC_AVX512_INLINE void Sample16(Lanes16& s, __m512i idx, const uint32_t* lut,
                                const Consts16& c) {
  const __m512i e = _mm512_i32gather_epi32(idx, lut, 4);
  const __m512i t = _mm512_sub_epi32(c.one, s.a);
  __m512i w = _mm512_srli_epi32(
      _mm512_add_epi32(_mm512_mullo_epi32(t, _mm512_srli_epi32(e, 24)), c.h),
      7);
  if (kStop) {
    const __mmask16 active = _mm512_cmpgt_epi32_mask(c.stop, s.a);
    w = _mm512_maskz_mov_epi32(active, w);
    s.n = _mm512_mask_add_epi32(s.n, active, s.n, c.inc);
  }
  s.a = _mm512_add_epi32(s.a, w);
  const __m512i cr = _mm512_and_si512(_mm512_srli_epi32(e, 16), c.m8);
  const __m512i cg = _mm512_and_si512(_mm512_srli_epi32(e, 8), c.m8);
  const __m512i cb = _mm512_and_si512(e, c.m8);
  s.r = _mm512_min_epu32(
      _mm512_add_epi32(
          s.r, _mm512_srli_epi32(
                   _mm512_add_epi32(_mm512_mullo_epi32(w, cr), c.h), 7)),
      c.max);
  s.g = _mm512_min_epu32(
      _mm512_add_epi32(
          s.g, _mm512_srli_epi32(
                   _mm512_add_epi32(_mm512_mullo_epi32(w, cg), c.h), 7)),
      c.max);
  s.b = _mm512_min_epu32(
      _mm512_add_epi32(
          s.b, _mm512_srli_epi32(
                   _mm512_add_epi32(_mm512_mullo_epi32(w, cb), c.h), 7)),
      c.max);
}

// The eight voxels of rows `lo` and `hi` as one register's 16 indices.
VRC_AVX512_INLINE __m512i Indices16(const uint16_t* lo, const uint16_t* hi) {
  return _mm512_cvtepu16_epi32(
      _mm256_loadu2_m128i(reinterpret_cast<const __m128i*>(hi),
                          reinterpret_cast<const __m128i*>(lo)));
}

// Whether any valid lane of `s` (register q of ts) has yet to stop.
VRC_AVX512_INLINE bool Live(const Lanes16 (&s)[kRegs], const TileState& ts,
                            const Consts16& c) {
  uint32_t live = 0;
  for (uint32_t q = 0; q < kRegs; ++q) {
    live |= _mm512_cmpgt_epi32_mask(c.stop, s[q].a) & ts.valid[q];
  }
  return live != 0;
}

// `len` samples of one tile: row r's eight voxels of sample i at
// row[r] + i * step.
template <bool kStop>
VRC_AVX512_INLINE void TileChunk(TileState& ts,
                                 const uint16_t* const row[kBandRows],
                                 int64_t step, uint32_t len,
                                 const uint32_t* lut, const Consts16& c) {
  Lanes16 s[kRegs];
  for (uint32_t q = 0; q < kRegs; ++q) s[q] = LoadLanes(ts.acc[q]);
  for (uint32_t i = 0; i < len; ++i) {
    const int64_t off = step * static_cast<int64_t>(i);
    for (uint32_t q = 0; q < kRegs; ++q) {
      Sample16<kStop>(s[q], Indices16(row[2 * q] + off, row[2 * q + 1] + off),
                      lut, c);
    }
  }
  for (uint32_t q = 0; q < kRegs; ++q) StoreLanes(s[q], ts.acc[q]);
  if (kStop) ts.active = Live(s, ts, c);
}

// Rows r0 .. r0 + 3 of a tile along x, eight samples: their 32 rays are
// contiguous, so each ray's eight samples are one load; four rows' loads
// share a register and the 8 x 8 transpose (whose unpacks work within
// 128-bit lanes) turns all four at once. y[m]: sample m in memory order,
// a row a 128-bit lane.
VRC_AVX512_INLINE void TransposeX(const uint16_t* ray, int64_t su, int64_t sv,
                                  __m512i y[kLanes]) {
  __m512i x[kLanes];
  for (uint32_t l = 0; l < kLanes; ++l) {
    const uint16_t* p = ray + su * l;
    const __m256i lo =
        _mm256_loadu2_m128i(reinterpret_cast<const __m128i*>(p + sv),
                            reinterpret_cast<const __m128i*>(p));
    const __m256i hi =
        _mm256_loadu2_m128i(reinterpret_cast<const __m128i*>(p + 3 * sv),
                            reinterpret_cast<const __m128i*>(p + 2 * sv));
    x[l] = _mm512_inserti64x4(_mm512_castsi256_si512(lo), hi, 1);
  }
  const __m512i t0 = _mm512_unpacklo_epi16(x[0], x[1]);
  const __m512i t1 = _mm512_unpackhi_epi16(x[0], x[1]);
  const __m512i t2 = _mm512_unpacklo_epi16(x[2], x[3]);
  const __m512i t3 = _mm512_unpackhi_epi16(x[2], x[3]);
  const __m512i t4 = _mm512_unpacklo_epi16(x[4], x[5]);
  const __m512i t5 = _mm512_unpackhi_epi16(x[4], x[5]);
  const __m512i t6 = _mm512_unpacklo_epi16(x[6], x[7]);
  const __m512i t7 = _mm512_unpackhi_epi16(x[6], x[7]);
  const __m512i s0 = _mm512_unpacklo_epi32(t0, t2);
  const __m512i s1 = _mm512_unpackhi_epi32(t0, t2);
  const __m512i s2 = _mm512_unpacklo_epi32(t1, t3);
  const __m512i s3 = _mm512_unpackhi_epi32(t1, t3);
  const __m512i s4 = _mm512_unpacklo_epi32(t4, t6);
  const __m512i s5 = _mm512_unpackhi_epi32(t4, t6);
  const __m512i s6 = _mm512_unpacklo_epi32(t5, t7);
  const __m512i s7 = _mm512_unpackhi_epi32(t5, t7);
  y[0] = _mm512_unpacklo_epi64(s0, s4);
  y[1] = _mm512_unpackhi_epi64(s0, s4);
  y[2] = _mm512_unpacklo_epi64(s1, s5);
  y[3] = _mm512_unpackhi_epi64(s1, s5);
  y[4] = _mm512_unpacklo_epi64(s2, s6);
  y[5] = _mm512_unpackhi_epi64(s2, s6);
  y[6] = _mm512_unpacklo_epi64(s3, s7);
  y[7] = _mm512_unpackhi_epi64(s3, s7);
}

// A whole chunk of eight samples of a tile along x; `ray` is its first
// row's first ray at the chunk's first sample.
template <bool kStop>
VRC_AVX512_INLINE void TileChunkX(TileState& ts, const uint16_t* ray,
                                  int64_t su, int64_t sv, bool negative,
                                  const uint32_t* lut, const Consts16& c) {
  // Backwards, the chunk's eight samples end at the ray pointer.
  const uint16_t* p = ray - (negative ? 7 : 0);
  __m512i y[kRegs / 2][kLanes];
  for (uint32_t h = 0; h < kRegs / 2; ++h)
    TransposeX(p + 4 * h * sv, su, sv, y[h]);
  Lanes16 s[kRegs];
  for (uint32_t q = 0; q < kRegs; ++q) s[q] = LoadLanes(ts.acc[q]);
  for (uint32_t i = 0; i < kLanes; ++i) {
    for (uint32_t h = 0; h < kRegs / 2; ++h) {
      const __m512i v = y[h][negative ? 7 - i : i];
      Sample16<kStop>(s[2 * h],
                      _mm512_cvtepu16_epi32(_mm512_castsi512_si256(v)), lut, c);
      Sample16<kStop>(s[2 * h + 1],
                      _mm512_cvtepu16_epi32(_mm512_extracti64x4_epi64(v, 1)),
                      lut, c);
    }
  }
  for (uint32_t q = 0; q < kRegs; ++q) StoreLanes(s[q], ts.acc[q]);
  if (kStop) ts.active = Live(s, ts, c);
}

// Whether any of tiles [t, t + n) has yet to stop.
inline bool AnyLive(const std::vector<TileState>& tiles, size_t t, size_t n) {
  for (size_t i = t; i < t + n && i < tiles.size(); ++i) {
    if (tiles[i].active) return true;
  }
  return false;
}

// Samples [i0, i0 + len) of a ray, all in block layer `block` along k.
struct Chunk {
  uint32_t i0, len, block;
};

// Per-thread scratch of the band engine.
struct BandScratch {
  std::vector<TileState> tiles;
  std::vector<Chunk> chunks;
  // One tile's chunk gathered into [row][sample][lane] when it cannot be read
  // in place (along x, at the volume's edge, rows outside the box).
  alignas(64) uint16_t local[kBandRows][kBlockEdge][kLanes];
};

// Fills s.local for the tile at `ug` and samples [i0, i0 + len): rows whose
// bit in `rows` is clear, and lanes at or past the image width, read 0.
VRC_AVX512 void GatherTile(const Job& j, uint32_t ug, uint32_t vb,
                           uint32_t rows, uint32_t i0, uint32_t len,
                           BandScratch& s) {
  const RayGeometry& g = *j.g;
  const int64_t step = g.Step();
  const uint32_t lanes = std::min(kLanes, g.width - ug);
  std::memset(s.local, 0, sizeof s.local);
  for (uint32_t r = 0; r < kBandRows; ++r) {
    if (!(rows >> r & 1)) continue;
    if (g.dir.axis == 0 && lanes == kLanes && len == kBlockEdge) {
      // Eight rays of eight contiguous samples: load and transpose.
      __m128i in[kLanes], out[kLanes];
      for (uint32_t l = 0; l < kLanes; ++l) {
        const uint16_t* ray = j.vox + g.FirstSample(ug + l, vb + r);
        const uint16_t* p = g.dir.negative ? ray - i0 - 7 : ray + i0;
        in[l] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
      }
      Transpose8(in, out);
      for (uint32_t m = 0; m < kLanes; ++m) {
        const uint32_t i = g.dir.negative ? 7 - m : m;
        _mm_store_si128(reinterpret_cast<__m128i*>(s.local[r][i]), out[m]);
      }
      continue;
    }
    for (uint32_t l = 0; l < lanes; ++l) {
      const uint16_t* p = j.vox + g.FirstSample(ug + l, vb + r) +
                          step * static_cast<int64_t>(i0);
      for (uint32_t i = 0; i < len; ++i, p += step) s.local[r][i][l] = *p;
    }
  }
}

template <bool kStop>
VRC_AVX512 uint64_t Band16(const Job& j, uint32_t vb, BandScratch& s) {
  const RayGeometry& g = *j.g;
  Consts16 c;
  c.one = _mm512_set1_epi32(static_cast<int>(j.dp.One()));
  c.max = _mm512_set1_epi32(static_cast<int>(j.dp.Max()));
  c.h = _mm512_set1_epi32(static_cast<int>(j.dp.Half()));
  c.stop = _mm512_set1_epi32(static_cast<int>(j.stop));
  c.m8 = _mm512_set1_epi32(0xff);
  c.inc = _mm512_set1_epi32(1);
  const int k_axis = g.dir.axis, u_axis = g.dir.u_axis(),
            v_axis = g.dir.v_axis();
  // Rows of the band inside the box and the image.
  uint32_t rows = 0;
  for (uint32_t r = 0; r < kBandRows; ++r) {
    if (vb + r >= g.v0 && vb + r < g.v1) rows |= 1u << r;
  }
  const bool all_rows = rows == (1u << kBandRows) - 1;
  const uint32_t t0 = g.u0 / kLanes, t1 = (g.u1 + kLanes - 1) / kLanes;
  s.tiles.resize(t1 - t0);
  for (uint32_t t = t0; t < t1; ++t) {
    TileState& ts = s.tiles[t - t0];
    std::memset(ts.acc, 0, sizeof ts.acc);
    const uint32_t lanes = ValidLanes(g, t * kLanes);
    for (uint32_t q = 0; q < kRegs; ++q) ts.valid[q] = 0;
    for (uint32_t r = 0; r < kBandRows; ++r) {
      if (rows >> r & 1) ts.valid[r / 2] |= lanes << (kLanes * (r % 2));
    }
    ts.active = true;
  }
  // In place (u along x), row r's voxels of the tile at u, sample i0, are at
  // first[r] + i0 * step + u; otherwise they are gathered into s.local.
  const bool along_x = k_axis == 0;
  const bool in_place = !along_x && all_rows;
  const uint32_t n = g.samples_per_ray();
  const int64_t step = g.Step();
  // The chunks: the samples of one block layer along k each, in visiting order.
  s.chunks.clear();
  for (uint32_t i0 = 0; i0 < n;) {
    const uint32_t k = g.dir.negative ? g.k1 - 1 - i0 : g.k0 + i0;
    const uint32_t len =
        std::min(n - i0, g.dir.negative ? k % kBlockEdge + 1
                                        : kBlockEdge - k % kBlockEdge);
    s.chunks.push_back(Chunk{i0, len, k / kBlockEdge});
    i0 += len;
  }
  const uint16_t* first[kBandRows] = {};
  if (all_rows) {
    for (uint32_t r = 0; r < kBandRows; ++r)
      first[r] = j.vox + g.FirstSample(0, vb + r);
  }
  std::array<uint32_t, 3> block;
  block[v_axis] = vb / kBlockEdge;
  // One chunk of one tile; false once the tile has stopped.
  auto run = [&](uint32_t t, const Chunk& ch) VRC_AVX512_INLINE_LAMBDA {
    TileState& ts = s.tiles[t - t0];
    if (j.empty) {
      block[u_axis] = t * kLanes / kBlockEdge;
      block[k_axis] = ch.block;
      if (j.empty->Empty(block[0], block[1], block[2])) return true;
    }
    const uint32_t ug = t * kLanes;
    const int64_t off = step * static_cast<int64_t>(ch.i0);
    if (along_x && all_rows && ch.len == kBlockEdge && ug + kLanes <= g.width) {
      TileChunkX<kStop>(ts, first[0] + off + g.su * ug, g.su, g.sv,
                        g.dir.negative, j.lut, c);
    } else if (in_place && ug + kLanes <= g.width) {
      const uint16_t* row[kBandRows];
      for (uint32_t r = 0; r < kBandRows; ++r) row[r] = first[r] + off + ug;
      TileChunk<kStop>(ts, row, step, ch.len, j.lut, c);
    } else {
      GatherTile(j, ug, vb, rows, ch.i0, ch.len, s);
      const uint16_t* row[kBandRows];
      for (uint32_t r = 0; r < kBandRows; ++r) row[r] = s.local[r][0];
      TileChunk<kStop>(ts, row, kLanes, ch.len, j.lut, c);
    }
    return !kStop || ts.active;
  };
  // The hardware prefetchers lose track of the many short streams a band
  // reads (32 rays of a few cache lines each), so the loop asks for the
  // lines it needs next itself, one chunk ahead (its neighbours' along x).
  constexpr int64_t kLine = 64 / sizeof(uint16_t);
  if (along_x) {
    // Each ray is contiguous: a tile's rays all the way through, chunk after
    // chunk, so that each cache line is used up by one tile.
    for (uint32_t t = t0; t < t1; ++t) {
      for (const Chunk& ch : s.chunks) {
        if (all_rows && ch.i0 % kLine == 0) {
          // The rays' next cache line, or at their end the next tile's first.
          const bool next_tile = ch.i0 + kLine >= n;
          const uint32_t ug = (next_tile ? t + 1 : t) * kLanes;
          const uint32_t lanes =
              ug < g.width ? std::min(kLanes, g.width - ug) : 0;
          const int64_t ahead =
              next_tile ? 0 : step * (static_cast<int64_t>(ch.i0) + kLine);
          for (uint32_t r = 0; r < kBandRows && (!next_tile || t + 1 < t1);
               ++r) {
            for (uint32_t l = 0; l < lanes; ++l) {
              _mm_prefetch(reinterpret_cast<const char*>(first[r] + ahead +
                                                         g.su * (ug + l)),
                           _MM_HINT_T0);
            }
          }
        }
        if (!run(t, ch)) break;
      }
    }
  } else {
    // Neighbouring tiles share cache lines: all tiles a chunk.
    uint32_t live = t1 - t0;
    for (size_t ci = 0; ci < s.chunks.size(); ++ci) {
      const Chunk& ch = s.chunks[ci];
      const Chunk* next =
          ci + 1 < s.chunks.size() ? &s.chunks[ci + 1] : nullptr;
      for (uint32_t t = t0; t < t1; ++t) {
        if (in_place && next && t % (kLine / kLanes) == 0 &&
            (!kStop || AnyLive(s.tiles, t - t0, kLine / kLanes))) {
          for (uint32_t r = 0; r < kBandRows; ++r) {
            const uint16_t* p =
                first[r] + step * static_cast<int64_t>(next->i0) + t * kLanes;
            for (uint32_t i = 0; i < next->len; ++i, p += step) {
              _mm_prefetch(reinterpret_cast<const char*>(p), _MM_HINT_T0);
            }
          }
        }
        if (kStop && !s.tiles[t - t0].active) continue;
        if (!run(t, ch)) --live;
      }
      if (live == 0) break;
    }
  }
  uint64_t count = 0;
  for (uint32_t t = t0; t < t1; ++t) {
    const TileState& ts = s.tiles[t - t0];
    for (uint32_t q = 0; q < kRegs; ++q) {
      const uint32_t* a = ts.acc[q][0];
      const uint32_t* r = ts.acc[q][1];
      const uint32_t* gr = ts.acc[q][2];
      const uint32_t* b = ts.acc[q][3];
      const uint32_t* cnt = ts.acc[q][4];
      for (uint32_t L = 0; L < 16; ++L) {
        if (!(ts.valid[q] >> L & 1)) continue;
        j.out->set(t * kLanes + L % kLanes, vb + 2 * q + L / kLanes,
                   Accum{r[L], gr[L], b[L], a[L]});
        count += kStop ? cnt[L] : n;
      }
    }
  }
  return count;
}

#pragma GCC diagnostic pop

enum class Isa { kScalar, kAvx2, kAvx512 };

// The best the machine has, or what VRC_SOFTWARE_ISA (scalar, avx2, avx512)
// or VRC_SOFTWARE_SCALAR=1 ask for, to cross-check the engines.
Isa ChooseIsa() {
  static const Isa isa = [] {
    __builtin_cpu_init();
    const bool avx2 = __builtin_cpu_supports("avx2") != 0;
    const bool avx512 = avx2 && __builtin_cpu_supports("avx512f") &&
                        __builtin_cpu_supports("avx512bw");
    Isa best = avx512 ? Isa::kAvx512 : avx2 ? Isa::kAvx2 : Isa::kScalar;
    const char* force = std::getenv("VRC_SOFTWARE_SCALAR");
    if (force && *force && std::strcmp(force, "0") != 0) return Isa::kScalar;
    const char* want = std::getenv("VRC_SOFTWARE_ISA");
    if (want && std::strcmp(want, "scalar") == 0) return Isa::kScalar;
    if (want && std::strcmp(want, "avx2") == 0 && avx2) return Isa::kAvx2;
    if (want && std::strcmp(want, "avx512") == 0 && avx512) return Isa::kAvx512;
    return best;
  }();
  return isa;
}

#else

enum class Isa { kScalar };
Isa ChooseIsa() { return Isa::kScalar; }

#endif  // VRC_HAVE_X86

uint64_t Row(const Job& j, uint32_t v, std::vector<SampleRun>& runs) {
#if VRC_HAVE_X86
  if (ChooseIsa() == Isa::kAvx2) {
    return j.stop <= j.dp.One() ? VectorRow<true>(j, v, runs)
                                : VectorRow<false>(j, v, runs);
  }
#endif
  return ScalarRow(j, v, runs);
}

// Renders the rows of `j` on the pool; the number of samples composited.
uint64_t RenderRows(const Job& j, const RenderParams& p) {
  const RayGeometry& g = *j.g;
  std::atomic<uint64_t> visited{0};
#if VRC_HAVE_X86
  if (ChooseIsa() == Isa::kAvx512) {
    const uint32_t b0 = g.v0 / kBandRows,
                   b1 = (g.v1 + kBandRows - 1) / kBandRows;
    ParallelItems(b1 - b0, p, [&](uint32_t i) {
      thread_local BandScratch scratch;
      const uint32_t vb = (b0 + i) * kBandRows;
      visited += j.stop <= j.dp.One() ? Band16<true>(j, vb, scratch)
                                      : Band16<false>(j, vb, scratch);
    });
    return visited;
  }
#endif
  ParallelItems(g.v1 - g.v0, p, [&](uint32_t i) {
    thread_local std::vector<SampleRun> runs;
    visited += Row(j, g.v0 + i, runs);
  });
  return visited;
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

class SoftwareRenderer : public Renderer {
 public:
  std::string name() const override { return "software"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    const auto start = std::chrono::steady_clock::now();
    const RayGeometry g(vol, p.dir, p.bbox);
    RenderResult res;
    res.engine = name();
    res.accum = AccumImage(g.width, g.height, p.datapath.bits);
    Job j;
    j.g = &g;
    j.lut = map.entries().data();
    j.vox = vol.data();
    j.dp = p.datapath;
    j.out = &res.accum;
    const uint32_t one = j.dp.One();
    // The exact stop (A = ONE) is skipping; a lossy threshold lowers it.
    j.stop = p.skip ? one : one + 1;
    if (p.ert_threshold > 0) {
      j.stop = std::min<uint32_t>(
          j.stop, static_cast<uint32_t>(p.ert_threshold * one + 0.999999));
      res.stats.lossy = p.ert_threshold < 1;
    }
    const Skipping skipping = MakeSkipping(vol, map, p);
    j.empty = skipping.empty.get();
    uint64_t visited = 0;
    if (!(j.empty && j.empty->AllEmpty())) visited = RenderRows(j, p);
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = visited;
    res.stats.seconds = Seconds(start);
    return res;
  }
};

class MaximumRenderer : public Renderer {
 public:
  std::string name() const override { return "maximum"; }
  bool fixed_point() const override { return false; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    const auto start = std::chrono::steady_clock::now();
    const RayGeometry g(vol, p.dir, p.bbox);
    RenderResult res;
    res.engine = name();
    res.fixed_point = false;
    res.real = FloatImage(g.width, g.height);
    // The table in double, once.
    std::vector<double> table(uint64_t{map.size()} * 4);
    for (uint32_t i = 0; i < map.size(); ++i) {
      const uint32_t e = map.entry(i);
      table[4 * i + 0] = EntryR(e) / 255.0;
      table[4 * i + 1] = EntryG(e) / 255.0;
      table[4 * i + 2] = EntryB(e) / 255.0;
      table[4 * i + 3] = EntryA(e) / 128.0;
    }
    const uint16_t* vox = vol.data();
    const int64_t step = g.Step();
    // Once A = 1 exactly, w = 0 and nothing changes: stopping there is exact.
    double stop = p.skip ? 1.0 : 2.0;
    if (p.ert_threshold > 0) stop = std::min(stop, p.ert_threshold);
    res.stats.lossy = p.ert_threshold > 0 && p.ert_threshold < 1;
    const Skipping skipping = MakeSkipping(vol, map, p);
    const EmptySpace* empty = skipping.empty.get();
    const uint32_t n = g.samples_per_ray();
    std::atomic<uint64_t> visited{0};
    ParallelItems(g.v1 - g.v0, p, [&](uint32_t row) {
      const uint32_t v = g.v0 + row;
      thread_local std::vector<SampleRun> runs;
      uint64_t count = 0;
      for (uint32_t u = g.u0; u < g.u1; ++u) {
        if (empty) {
          if (u == g.u0 || u % kBlockEdge == 0) empty->RayRuns(g, u, v, &runs);
        } else {
          runs.assign(1, SampleRun{0, n});
        }
        double r = 0, gr = 0, b = 0, a = 0;
        for (const SampleRun& run : runs) {
          const uint16_t* s = vox + g.FirstSample(u, v) +
                              step * static_cast<int64_t>(run.begin);
          uint32_t i = run.begin;
          for (; i < run.end && a < stop; ++i, s += step) {
            const double* t = &table[4 * uint64_t{*s}];
            const double w = t[3] * (1.0 - a);
            r += t[0] * w;
            gr += t[1] * w;
            b += t[2] * w;
            a += w;
          }
          count += i - run.begin;
          if (a >= stop) break;
        }
        double* o = &res.real.data[(uint64_t{v} * g.width + u) * 4];
        o[0] = r;
        o[1] = gr;
        o[2] = b;
        o[3] = a;
      }
      visited += count;
    });
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = visited;
    res.stats.seconds = Seconds(start);
    return res;
  }
};

}  // namespace

const char* SoftwareIsaName() {
#if VRC_HAVE_X86
  switch (ChooseIsa()) {
    case Isa::kAvx512: return "avx512";
    case Isa::kAvx2: return "avx2";
    case Isa::kScalar: break;
  }
#endif
  return "scalar";
}

bool CpuHasIsa(const std::string& isa) {
  if (isa == "scalar") return true;
#if VRC_HAVE_X86
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") != 0;
  if (isa == "avx2") return avx2;
  if (isa == "avx512") {
    return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
  }
#endif
  return false;
}

std::unique_ptr<Renderer> MakeSoftwareRenderer() {
  return std::make_unique<SoftwareRenderer>();
}
std::unique_ptr<Renderer> MakeMaximumRenderer() {
  return std::make_unique<MaximumRenderer>();
}

}  // namespace vrc::host
