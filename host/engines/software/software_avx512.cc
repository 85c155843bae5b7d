// SPDX-License-Identifier: MIT
// The software engine's AVX-512 path, "the band engine": 32 rays at a time
// (software_renderer.cc says how). Compiled for AVX-512 by function
// attributes; run only where the CPU has it (ChooseIsa).
#include "host/engines/software/software_internal.h"
#include "host/engines/software/software_shade.h"

#if VRC_HAVE_X86

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <vector>

namespace vrc::host::software {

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

constexpr uint32_t kRegs = kBandRows / 2;  // 16-lane registers a tile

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
VRC_AVX512_INLINE void SampleEntry16(Lanes16& s, __m512i e, const Consts16& c) {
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

template <bool kStop>
VRC_AVX512_INLINE void Sample16(Lanes16& s, __m512i idx, const uint32_t* lut,
                                const Consts16& c) {
  SampleEntry16<kStop>(s, _mm512_i32gather_epi32(idx, lut, 4), c);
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

// One band: its chunks and tiles in the order of the direction, and the
// accumulators written out. Longer than a function should be, on purpose:
// the walk's lambdas (always_inline, AVX-512) share the band's constants and
// scratch in registers, which separate functions could spill at each call on
// the hottest path of the engine; left whole rather than risk its speed.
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

uint64_t Avx512Rows(const Job& j, const RenderParams& p) {
  const RayGeometry& g = *j.g;
  std::atomic<uint64_t> visited{0};
  const uint32_t b0 = g.v0 / kBandRows, b1 = (g.v1 + kBandRows - 1) / kBandRows;
  ParallelRows(b1 - b0, p, j.out->transposed(), [&](uint32_t i) {
    thread_local BandScratch scratch;
    const uint32_t vb = (b0 + i) * kBandRows;
    visited += j.stop <= j.dp.One() ? Band16<true>(j, vb, scratch)
                                    : Band16<false>(j, vb, scratch);
  });
  return visited;
}

// ---- Shading and MIP / MinIP along an axis (DATAPATH "Shading") ----
//
// As the AVX2 path's (software_avx2.cc): each lane's voxels by a 32-bit
// index, a sample's neighbours at offsets, shaded only when some lane's
// entry has an opacity; here sixteen neighbours along u, two aligned groups
// of eight (each with its own runs: a lane works the samples of its group's
// runs), every load a masked gather unless the sixteen lie inside a row
// along x (then contiguous, the lanes at the row's ends fixed up: the
// walnut's first and last group of a row were a quarter of the groups,
// and their eight gathers a sample more than the rest's work).

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// Voxels at indices idx of the lanes in `m` (0 in the others), no read
// past the volume's last voxel `last`.
VRC_AVX512_INLINE __m512i Voxels16(const uint16_t* vox, __m512i idx,
                                   __m512i last, __mmask16 m) {
  const __mmask16 at_end = _mm512_cmpeq_epi32_mask(idx, last);
  const __m512i at = _mm512_mask_sub_epi32(idx, at_end, idx, _mm512_set1_epi32(1));
  const __m512i g =
      _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), m, at, vox, 2);
  return _mm512_mask_srli_epi32(_mm512_and_si512(g, _mm512_set1_epi32(0xffff)),
                                at_end, g, 16);
}

struct AxisGroup16 {
  __m512i base, up, um;
  int64_t base0 = 0, vp = 0, vm = 0;
  int64_t size = 0;  // the volume's voxels
  bool contig = false;
  __mmask16 valid = 0;
  // Contiguous groups: the lanes at the volume's - and + face along u (x),
  // whose neighbour there is the voxel itself.
  __mmask16 face_m = 0, face_p = 0;
};

VRC_AVX512_INLINE AxisGroup16 MakeAxisGroup16(const RayGeometry& g,
                                              const std::array<uint32_t, 3>& n,
                                              uint32_t ug, uint32_t v) {
  AxisGroup16 a;
  const uint32_t valid = ValidLanes(g, ug) | ValidLanes(g, ug + kLanes) << kLanes;
  a.valid = static_cast<__mmask16>(valid);
  const uint32_t nu = n[g.dir.u_axis()], nv = n[g.dir.v_axis()];
  alignas(64) int32_t base[16], up[16], um[16];
  for (uint32_t l = 0; l < 16; ++l) {
    const uint32_t u = (valid >> l & 1) ? ug + l : g.u0;
    base[l] = static_cast<int32_t>(g.FirstSample(u, v));
    up[l] = u + 1 < nu ? static_cast<int32_t>(g.su) : 0;
    um[l] = u > 0 ? static_cast<int32_t>(g.su) : 0;
  }
  a.base = _mm512_load_si512(base);
  a.up = _mm512_load_si512(up);
  a.um = _mm512_load_si512(um);
  a.base0 = g.FirstSample(ug, v);
  a.vp = v + 1 < nv ? g.sv : 0;
  a.vm = v > 0 ? g.sv : 0;
  a.size = static_cast<int64_t>(uint64_t{n[0]} * n[1] * n[2]);
  // Every lane in the row (valid), so the sixteen are one run of a row
  // along x; the faces' lanes are fixed up (AxisVoxels16).
  a.contig = g.su == 1 && valid == 0xffff;
  a.face_m = _mm512_cmpeq_epi32_mask(a.um, _mm512_setzero_si512());
  a.face_p = _mm512_cmpeq_epi32_mask(a.up, _mm512_setzero_si512());
  return a;
}

VRC_AVX512_INLINE __m512i AxisVoxels16(const uint16_t* vox,
                                       const AxisGroup16& a, int64_t off,
                                       __m512i delta, int64_t d, __m512i last,
                                       __mmask16 m) {
  const int64_t at = a.base0 + off + d;
  if (a.contig && at >= 0 && at + 16 <= a.size) {
    const __m512i x = _mm512_cvtepu16_epi32(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(vox + at)));
    if (d == 0) return x;
    // A lane at the face reads its own voxel (the gradient's clamp), not
    // the next row's.
    const __mmask16 face = d > 0 ? a.face_p : a.face_m;
    if (face == 0) return x;
    const __m512i self = _mm512_cvtepu16_epi32(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(vox + at - d)));
    return _mm512_mask_mov_epi32(x, face, self);
  }
  return Voxels16(vox,
                  _mm512_add_epi32(_mm512_add_epi32(a.base, delta),
                                   _mm512_set1_epi32(static_cast<int32_t>(off))),
                  last, m);
}

// Where sample i lies in a group's runs: the cursor moves past the runs
// that end at or before i.
VRC_AVX512_INLINE bool InRuns(const std::vector<SampleRun>& runs, size_t* at,
                              uint32_t i) {
  while (*at < runs.size() && runs[*at].end <= i) ++*at;
  return *at < runs.size() && runs[*at].begin <= i;
}

template <bool kStop>
VRC_AVX512 uint64_t ShadeRow16(const Job& j, uint32_t v,
                               std::vector<SampleRun> (&runs)[2]) {
  const ShadeJob& sj = *j.shade;
  const RayGeometry& g = *j.g;
  const auto& n = sj.vol->dims();
  Consts16 c;
  c.one = _mm512_set1_epi32(static_cast<int>(j.dp.One()));
  c.max = _mm512_set1_epi32(static_cast<int>(j.dp.Max()));
  c.h = _mm512_set1_epi32(static_cast<int>(j.dp.Half()));
  c.stop = _mm512_set1_epi32(static_cast<int>(j.stop));
  c.m8 = _mm512_set1_epi32(0xff);
  c.inc = _mm512_set1_epi32(1);
  const __m512i last = _mm512_set1_epi32(
      static_cast<int32_t>(uint64_t{n[0]} * n[1] * n[2] - 1));
  const __m512i zero = _mm512_setzero_si512();
  const int ua = g.dir.u_axis(), va = g.dir.v_axis(), ka = g.dir.axis;
  const uint32_t nk = n[ka];
  const int64_t step = g.Step();
  uint64_t count = 0;
  for (uint32_t ug = g.u0 / 16 * 16; ug < g.u1; ug += 16) {
    const AxisGroup16 ag = MakeAxisGroup16(g, n, ug, v);
    uint32_t end = 0;
    for (int h = 0; h < 2; ++h) {
      runs[h].clear();
      if (ug + h * kLanes < g.u1) GroupRuns(j, ug + h * kLanes, v, &runs[h]);
      if (!runs[h].empty()) end = std::max(end, runs[h].back().end);
    }
    const __m512i um = _mm512_sub_epi32(zero, ag.um);
    Lanes16 s;
    s.a = s.r = s.g = s.b = s.n = zero;
    size_t at[2] = {0, 0};
    // One sample ahead: sample i + 1's entries are gathered before sample
    // i is shaded, so that the gather's latency overlaps the work (the
    // lanes' stop is applied when the sample is composited).
    const auto fetch = [&](uint32_t i, __mmask16* in, __m512i* e) VRC_AVX512_INLINE_LAMBDA {
      *in = static_cast<__mmask16>(((InRuns(runs[0], &at[0], i) ? 0x00ff : 0) |
                                    (InRuns(runs[1], &at[1], i) ? 0xff00 : 0)) &
                                   ag.valid);
      if (*in == 0) return;
      const __m512i val = AxisVoxels16(j.vox, ag, step * static_cast<int64_t>(i),
                                       zero, 0, last, *in);
      *e = _mm512_mask_i32gather_epi32(zero, *in, val, j.lut, 4);
    };
    __mmask16 in_next = 0;
    __m512i e_next = zero;
    if (end > 0) fetch(0, &in_next, &e_next);
    for (uint32_t i = 0; i < end; ++i) {
      const __mmask16 in = in_next;
      __m512i e = e_next;
      if (i + 1 < end) fetch(i + 1, &in_next, &e_next);
      __mmask16 todo = in;
      if (kStop) todo &= _mm512_cmpgt_epi32_mask(c.stop, s.a);
      if (todo == 0) {
        if (kStop && (_mm512_cmpgt_epi32_mask(c.stop, s.a) & ag.valid) == 0) break;
        continue;
      }
      const int64_t off = step * static_cast<int64_t>(i);
      const __mmask16 need =
          _mm512_mask_cmpgt_epi32_mask(todo, _mm512_srli_epi32(e, 24), zero);
      if (need != 0) {
        const uint32_t kc = g.dir.negative ? g.k1 - 1 - i : g.k0 + i;
        const int64_t kp = kc + 1 < nk ? g.sk : 0, km = kc > 0 ? g.sk : 0;
        __m512i gr[3];
        gr[ua] = _mm512_sub_epi32(
            AxisVoxels16(j.vox, ag, off, ag.up, 1, last, need),
            AxisVoxels16(j.vox, ag, off, um, -1, last, need));
        gr[va] = _mm512_sub_epi32(
            AxisVoxels16(j.vox, ag, off + ag.vp, zero, 0, last, need),
            AxisVoxels16(j.vox, ag, off - ag.vm, zero, 0, last, need));
        gr[ka] = _mm512_sub_epi32(
            AxisVoxels16(j.vox, ag, off + kp, zero, 0, last, need),
            AxisVoxels16(j.vox, ag, off - km, zero, 0, last, need));
        e = ShadeEntries16(e, gr[0], gr[1], gr[2], need, sj, c.h);
      }
      // Lanes outside `todo` composite an entry of 0: no change, not counted.
      const __m512i w_lanes = _mm512_maskz_mov_epi32(todo, e);
      const __m512i n0 = s.n;
      SampleEntry16<false>(s, w_lanes, c);
      s.n = _mm512_mask_add_epi32(n0, todo, n0, c.inc);
    }
    uint32_t w[5][16];  // a, r, g, b, n
    StoreLanes(s, w);
    for (uint32_t l = 0; l < 16; ++l) {
      if (!(ag.valid >> l & 1)) continue;
      j.out->set(ug + l, v, Accum{w[1][l], w[2][l], w[3][l], w[0][l]});
      count += w[4][l];
    }
  }
  return count;
}

// MIP / MinIP along an axis: each ray's extreme value over all its samples
// (transparency does not skip, opacity does not stop), then its entry once.
// The order of a ray's samples does not matter to a maximum, so the row is
// streamed: along y or z (u along x) every sample plane's row of the box
// into a row of maxima, 32 at a time; along x each ray's contiguous run.
// MinIP takes the largest of 65535 less each value. Every sample is read, as
// fast as memory streams (no skipping by value here: it would cost more
// than it saves on a stream), except where j.empty is given (ModeRowSkip16).
VRC_AVX512_INLINE uint32_t RunMax(const uint16_t* p, uint32_t len, uint16_t f) {
  const __m512i flip = _mm512_set1_epi16(static_cast<int16_t>(f));
  __m512i m = _mm512_setzero_si512();
  uint32_t i = 0;
  for (; i + 32 <= len; i += 32) {
    m = _mm512_max_epu16(m, _mm512_xor_si512(_mm512_loadu_si512(p + i), flip));
  }
  alignas(64) uint16_t w[32];
  _mm512_store_si512(w, m);
  uint32_t r = 0;
  for (uint16_t x : w) r = std::max<uint32_t>(r, x);
  for (; i < len; ++i) r = std::max<uint32_t>(r, p[i] ^ f);
  return r;
}

// The lanes ubeg .. uend - 1 (at most 32) whose block of u is kept
// (kept[u / kBlockEdge] nonzero), as a mask from bit 0 at ubeg.
inline uint32_t KeptLanes(const uint8_t* kept, uint32_t ubeg, uint32_t uend) {
  uint32_t mask = 0;
  for (uint32_t u = ubeg; u < uend;) {
    const uint32_t next = std::min(uend, (u / kBlockEdge + 1) * kBlockEdge);
    if (kept[u / kBlockEdge]) {
      mask |= static_cast<uint32_t>(((uint64_t{1} << (next - u)) - 1) << (u - ubeg));
    }
    u = next;
  }
  return mask;
}

// Row v of a MIP / MinIP of the picture (no values wanted) along an axis,
// leaving out the samples of the blocks j.empty shows empty: those of
// ModeSkipMap's map, whose every voxel lies in the map's transparent bottom
// (MinIP: top), which cannot make a ray's accumulators anything but cleared
// (docs/DATAPATH.md, "MIP and MinIP", the picture alone). A ray that read no
// sample ends cleared. The samples read.
template <bool kMax>
VRC_AVX512 uint64_t ModeRowSkip16(const Job& j, uint32_t v) {
  const RayGeometry& g = *j.g;
  const uint32_t width = g.u1 - g.u0;
  const uint16_t f = kMax ? 0 : 0xffff;
  const __m512i flip = _mm512_set1_epi16(static_cast<int16_t>(f));
  thread_local std::vector<uint16_t> row;
  thread_local std::vector<uint8_t> took, kept;
  row.assign(width, 0);
  took.assign(width, 0);
  const int ka = g.dir.axis, ua = g.dir.u_axis(), va = g.dir.v_axis();
  const uint64_t bv = v / kBlockEdge;  // the row's blocks on the v axis
  const uint32_t kb0 = g.k0 / kBlockEdge, kb1 = (g.k1 - 1) / kBlockEdge;
  const uint32_t ub0 = g.u0 / kBlockEdge, ub1 = (g.u1 - 1) / kBlockEdge;
  kept.assign(ub1 + 1, 0);
  // The blocks' flags (Index order) and each axis's stride among them.
  const uint8_t* empty = j.empty->flags().data();
  const std::array<uint32_t, 3>& nb = j.empty->blocks().blocks();
  const std::array<uint64_t, 3> bs = {1, nb[0], uint64_t{nb[0]} * nb[1]};
  uint64_t count = 0;
  // The order of a ray's samples does not matter to its extreme: k upwards.
  const uint16_t* base = j.vox + int64_t{v} * g.sv;
  if (g.su == 1) {
    const uint32_t chunks = (width + 31) / 32;
    // A chunk's kept lanes in this block of k, and those that took any.
    thread_local std::vector<uint32_t> masks, took_masks;
    masks.assign(chunks, 0);
    took_masks.assign(chunks, 0);
    uint32_t* m = masks.data();
    uint32_t* took_lanes = took_masks.data();
    for (uint32_t kb = kb0; kb <= kb1; ++kb) {
      // u along x: the row of blocks is contiguous in the flags.
      const uint8_t* e = empty + bv * bs[va] + uint64_t{kb} * bs[ka];
      bool any = false;
      for (uint32_t ub = ub0; ub <= ub1; ++ub) {
        kept[ub] = e[ub] == 0;
        any |= e[ub] == 0;
      }
      if (!any) continue;
      for (uint32_t c = 0; c < chunks; ++c) {
        const uint32_t lo = g.u0 + c * 32;
        m[c] = KeptLanes(kept.data(), lo, std::min(g.u1, lo + 32));
        took_lanes[c] |= m[c];
      }
      const uint32_t lo = std::max(g.k0, kb * kBlockEdge);
      const uint32_t hi = std::min(g.k1, (kb + 1) * kBlockEdge);
      for (uint32_t k = lo; k < hi; ++k) {
        const uint16_t* p = base + int64_t{k} * g.sk + g.u0;
        for (uint32_t c = 0; c < chunks; ++c) {
          if (m[c] == 0) continue;
          const __mmask32 mk = m[c];
          uint16_t* q = row.data() + c * 32;
          const __m512i x = _mm512_xor_si512(_mm512_maskz_loadu_epi16(mk, p + c * 32), flip);
          _mm512_mask_storeu_epi16(q, mk, _mm512_max_epu16(_mm512_maskz_loadu_epi16(mk, q), x));
          count += static_cast<uint32_t>(__builtin_popcount(m[c]));
        }
      }
    }
    for (uint32_t u = 0; u < width; ++u) took[u] = took_lanes[u / 32] >> (u % 32) & 1;
  } else {
    // Along x: each ray's kept runs of k, contiguous.
    for (uint32_t u = g.u0; u < g.u1; ++u) {
      const uint8_t* e = empty + bv * bs[va] + uint64_t{u / kBlockEdge} * bs[ua];
      const uint16_t* ray = base + int64_t{u} * g.su;
      uint32_t r = 0;
      for (uint32_t kb = kb0; kb <= kb1; ++kb) {
        if (e[kb * bs[ka]]) continue;
        const uint32_t lo = std::max(g.k0, kb * kBlockEdge);
        uint32_t hi = std::min(g.k1, (kb + 1) * kBlockEdge);
        // The next kept blocks in one run.
        while (hi < g.k1 && kb + 1 <= kb1) {
          if (e[(kb + 1) * bs[ka]]) break;
          ++kb;
          hi = std::min(g.k1, (kb + 1) * kBlockEdge);
        }
        r = std::max(r, RunMax(ray + lo * g.sk, hi - lo, f));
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
VRC_AVX512 uint64_t ModeRow16(const Job& j, uint32_t v) {
  if (j.empty) return ModeRowSkip16<kMax>(j, v);
  const RayGeometry& g = *j.g;
  const int64_t step = g.Step();
  const uint32_t len = g.samples_per_ray(), width = g.u1 - g.u0;
  const uint16_t f = kMax ? 0 : 0xffff;
  const __m512i flip = _mm512_set1_epi16(static_cast<int16_t>(f));
  thread_local std::vector<uint16_t> row;
  row.assign(width, 0);
  if (g.su == 1) {
    const uint16_t* p = j.vox + g.FirstSample(g.u0, v);
    for (uint32_t i = 0; i < len; ++i, p += step) {
      uint32_t u = 0;
      for (; u + 32 <= width; u += 32) {
        uint16_t* q = row.data() + u;
        const __m512i x = _mm512_xor_si512(_mm512_loadu_si512(p + u), flip);
        _mm512_storeu_si512(q, _mm512_max_epu16(_mm512_loadu_si512(q), x));
      }
      for (; u < width; ++u) row[u] = std::max<uint16_t>(row[u], p[u] ^ f);
    }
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

#pragma GCC diagnostic pop

uint64_t Avx512ShadeRows(const Job& j, const RenderParams& p) {
  const RayGeometry& g = *j.g;
  std::atomic<uint64_t> visited{0};
  // Rows handed out kBandRows at a time, each run's count added once: a
  // MIP of the picture that skips reads little a row (the walnut +z: 0.02
  // of its samples), and the counter, the finished count and `visited`,
  // each a cache line the two cores passed back and forth for every row,
  // left it 0.92 of one thread's time on two.
  const uint32_t rows = g.v1 - g.v0, runs_of = (rows + kBandRows - 1) / kBandRows;
  ParallelRows(runs_of, p, j.out->transposed(), [&](uint32_t k) {
    thread_local std::vector<SampleRun> runs[2];
    uint64_t n = 0;
    for (uint32_t i = k * kBandRows; i < std::min(rows, (k + 1) * kBandRows); ++i) {
      const uint32_t v = g.v0 + i;
      switch (j.shade->mode) {
        case RenderMode::kMip: n += ModeRow16<true>(j, v); continue;
        case RenderMode::kMinip: n += ModeRow16<false>(j, v); continue;
        case RenderMode::kComposite: break;
      }
      n += j.stop <= j.dp.One() ? ShadeRow16<true>(j, v, runs) : ShadeRow16<false>(j, v, runs);
    }
    visited += n;
  });
  return visited;
}

}  // namespace vrc::host::software

#endif  // VRC_HAVE_X86
