// SPDX-License-Identifier: MIT
#include "host/core/empty_space.h"

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

#include "host/core/thread_pool.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace vrc::host {

namespace {

// Element-wise min and max of one row into the running row extrema; written
// plainly so that the compiler vectorizes it.
void MinMaxRow(const uint16_t* row, uint32_t n, uint16_t* mn, uint16_t* mx) {
  for (uint32_t x = 0; x < n; ++x) {
    const uint16_t v = row[x];
    mn[x] = v < mn[x] ? v : mn[x];
    mx[x] = v > mx[x] ? v : mx[x];
  }
}

#if defined(__x86_64__) || defined(__i386__)
// The extrema of the four kBlockEdge-wide blocks of columns x0 .. x0+31 over
// `rows` rows `row_stride` apart in each of `slices` slices `slice_stride`
// apart, in registers (AVX2: 16 voxels an instruction), each block's eight
// columns then reduced with SSE4.1's minpos (the maximum as the minimum of
// the complement).
__attribute__((target("avx2,sse4.1"))) void BlockMinMax32(
    const uint16_t* p, uint32_t rows, int64_t row_stride, uint32_t slices,
    int64_t slice_stride, uint16_t lo[4], uint16_t hi[4]) {
  static_assert(kBlockEdge == 8, "one block is eight 16-bit lanes");
  __m256i lo0 = _mm256_set1_epi16(-1), lo1 = lo0;
  __m256i hi0 = _mm256_setzero_si256(), hi1 = hi0;
  for (uint32_t z = 0; z < slices; ++z, p += slice_stride) {
    const uint16_t* q = p;
    for (uint32_t r = 0; r < rows; ++r, q += row_stride) {
      const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q));
      const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q + 16));
      lo0 = _mm256_min_epu16(lo0, a);
      hi0 = _mm256_max_epu16(hi0, a);
      lo1 = _mm256_min_epu16(lo1, b);
      hi1 = _mm256_max_epu16(hi1, b);
    }
  }
  const __m128i ones = _mm_set1_epi16(-1);
  const __m128i l[4] = {_mm256_castsi256_si128(lo0), _mm256_extracti128_si256(lo0, 1),
                        _mm256_castsi256_si128(lo1), _mm256_extracti128_si256(lo1, 1)};
  const __m128i h[4] = {_mm256_castsi256_si128(hi0), _mm256_extracti128_si256(hi0, 1),
                        _mm256_castsi256_si128(hi1), _mm256_extracti128_si256(hi1, 1)};
  for (int i = 0; i < 4; ++i) {
    lo[i] = static_cast<uint16_t>(_mm_extract_epi16(_mm_minpos_epu16(l[i]), 0));
    hi[i] = static_cast<uint16_t>(
        ~_mm_extract_epi16(_mm_minpos_epu16(_mm_xor_si128(h[i], ones)), 0));
  }
}

// VisibleBits of 64 entries: eight a compare.
__attribute__((target("avx2"))) uint64_t VisibleBits64(const uint32_t* e) {
  uint64_t bits = 0;
  const __m256i zero = _mm256_setzero_si256();
  for (int k = 0; k < 8; ++k) {
    const __m256i x = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(e + 8 * k));
    const __m256i a = _mm256_cmpgt_epi32(_mm256_srli_epi32(x, 24), zero);
    bits |= uint64_t{static_cast<uint32_t>(_mm256_movemask_ps(_mm256_castsi256_ps(a)))}
            << (8 * k);
  }
  return bits;
}

bool HaveAvx2() {
  static const bool have = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return have;
}
#endif

}  // namespace

MinMaxBlocks::MinMaxBlocks(const Volume& vol, int threads) : dims_(vol.dims()) {
  for (int a = 0; a < 3; ++a) nb_[a] = (dims_[a] + kBlockEdge - 1) / kBlockEdge;
  minmax_.assign(uint64_t{nb_[0]} * nb_[1] * nb_[2] * 2, 0);
  if (minmax_.empty()) return;
  const uint32_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
  // One block row (all bx of one by, bz) at a time: running extrema along x
  // over its up to 64 voxel rows, then reduced eight x at a time.
  auto slab = [&](uint32_t bz, std::vector<uint16_t>& mn,
                  std::vector<uint16_t>& mx) {
    for (uint32_t by = 0; by < nb_[1]; ++by) {
      std::fill(mn.begin(), mn.end(), uint16_t{0xffff});
      std::fill(mx.begin(), mx.end(), uint16_t{0});
      const uint32_t z1 = std::min(nz, (bz + 1) * kBlockEdge);
      const uint32_t y1 = std::min(ny, (by + 1) * kBlockEdge);
      uint32_t x = 0;
#if defined(__x86_64__) || defined(__i386__)
      // Four blocks at a time straight into the table, every voxel of them
      // in registers.
      if (HaveAvx2()) {
        const uint32_t y0 = by * kBlockEdge, z0 = bz * kBlockEdge;
        for (; x + 32 <= nx; x += 32) {
          uint16_t lo[4], hi[4];
          BlockMinMax32(vol.data() + vol.Index(x, y0, z0), y1 - y0,
                        static_cast<int64_t>(nx), z1 - z0,
                        static_cast<int64_t>(nx) * ny, lo, hi);
          for (uint32_t k = 0; k < 4; ++k) {
            const uint64_t i = Index(x / kBlockEdge + k, by, bz);
            minmax_[2 * i] = lo[k];
            minmax_[2 * i + 1] = hi[k];
          }
        }
      }
#endif
      const uint32_t x_rest = x;
      for (uint32_t z = bz * kBlockEdge; z < z1; ++z) {
        for (uint32_t y = by * kBlockEdge; y < y1; ++y) {
          MinMaxRow(vol.data() + vol.Index(x, y, z), nx - x, mn.data() + x,
                    mx.data() + x);
        }
      }
      for (uint32_t bx = x_rest / kBlockEdge; bx < nb_[0]; ++bx) {
        const uint32_t x0 = bx * kBlockEdge, x1 = std::min(nx, x0 + kBlockEdge);
        uint16_t lo = 0xffff, hi = 0;
        for (uint32_t x = x0; x < x1; ++x) {
          lo = std::min(lo, mn[x]);
          hi = std::max(hi, mx[x]);
        }
        const uint64_t i = Index(bx, by, bz);
        minmax_[2 * i] = lo;
        minmax_[2 * i + 1] = hi;
      }
    }
  };
  int n = ResolveThreads(threads);
  n = std::clamp<int>(n, 1, static_cast<int>(nb_[2]));
  // Below a megavoxel (a fraction of a millisecond) sharing out costs more
  // than it saves.
  if (uint64_t{nx} * ny * nz < (uint64_t{1} << 20)) n = 1;
  // On the process's thread pool, which the render that follows reuses.
  ParallelFor(nb_[2], n, [&](uint32_t bz) {
    std::vector<uint16_t> mn(nx), mx(nx);
    slab(bz, mn, mx);
  });
}

MinMaxBlocks::MinMaxBlocks(const std::array<uint32_t, 3>& dims,
                           std::vector<uint16_t> minmax)
    : dims_(dims), minmax_(std::move(minmax)) {
  for (int a = 0; a < 3; ++a) nb_[a] = (dims_[a] + kBlockEdge - 1) / kBlockEdge;
  if (minmax_.size() != uint64_t{nb_[0]} * nb_[1] * nb_[2] * 2) {
    throw std::invalid_argument("MinMaxBlocks: extrema of another size");
  }
}

namespace {

// Bit v - v0 of the result: whether entry v of `e` (v0 .. v0 + n - 1, n <=
// 64) is visible.
uint64_t VisibleBits(const uint32_t* e, uint32_t v0, uint32_t n) {
  uint64_t bits = 0;
  uint32_t i = 0;
#if defined(__x86_64__) || defined(__i386__)
  if (n == 64 && HaveAvx2()) return VisibleBits64(e + v0);
#endif
  for (; i < n; ++i) bits |= uint64_t{EntryA(e[v0 + i]) > 0} << i;
  return bits;
}

}  // namespace

VisibleCount::VisibleCount(const MapTable& map) {
  const uint32_t n = map.size();
  const uint32_t words = n / 64 + 1;  // Below(n) reads word n / 64
  bits_.assign(words, 0);
  before_.assign(words + 1, 0);
  const uint32_t* e = map.entries().data();
  for (uint32_t w = 0; w < words; ++w) {
    const uint32_t v0 = w * 64;
    if (v0 < n) bits_[w] = VisibleBits(e, v0, std::min<uint32_t>(64, n - v0));
    before_[w + 1] = before_[w] + static_cast<uint32_t>(__builtin_popcountll(bits_[w]));
  }
}

namespace {

// Each block's flag (1: empty) into `empty`; returns how many are.
__attribute__((always_inline)) inline uint64_t MarkEmptyBody(
    const MinMaxBlocks& blocks, const VisibleCount& visible, uint32_t top, uint8_t* empty) {
  uint64_t count = 0;
  for (uint64_t i = 0; i < blocks.count(); ++i) {
    // Values at or above the table's size never occur (the loader refuses
    // them); clamping keeps a corrupt volume from reading past the count.
    const uint32_t lo = std::min<uint32_t>(blocks.min(i), top);
    const uint32_t hi = std::min<uint32_t>(blocks.max(i), top);
    empty[i] = visible.AnyVisible(lo, hi) ? 0 : 1;
    count += empty[i];
  }
  return count;
}

uint64_t MarkEmpty(const MinMaxBlocks& blocks, const VisibleCount& visible, uint32_t top,
                   uint8_t* empty) {
  return MarkEmptyBody(blocks, visible, top, empty);
}

#if defined(__x86_64__) || defined(__i386__)
// The same with the popcnt instruction (the default build's popcount is a
// library call: two a block, a fifth of the walnut's flags' time).
__attribute__((target("popcnt"))) uint64_t MarkEmptyPopcnt(const MinMaxBlocks& blocks,
                                                           const VisibleCount& visible,
                                                           uint32_t top, uint8_t* empty) {
  return MarkEmptyBody(blocks, visible, top, empty);
}

bool HavePopcnt() {
  static const bool have = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("popcnt") != 0;
  }();
  return have;
}
#endif

}  // namespace

EmptySpace::EmptySpace(const MinMaxBlocks& blocks, const MapTable& map)
    : blocks_(&blocks), empty_(blocks.count(), 0) {
  const VisibleCount visible(map);
  const uint32_t top = map.size() - 1;
#if defined(__x86_64__) || defined(__i386__)
  if (HavePopcnt()) {
    empty_count_ = MarkEmptyPopcnt(blocks, visible, top, empty_.data());
    return;
  }
#endif
  empty_count_ = MarkEmpty(blocks, visible, top, empty_.data());
}

void EmptySpace::RayRuns(const RayGeometry& g, uint32_t u, uint32_t v,
                         std::vector<SampleRun>* runs) const {
  runs->clear();
  const int ka = g.dir.axis, ua = g.dir.u_axis(), va = g.dir.v_axis();
  std::array<uint32_t, 3> b{};
  b[ua] = u / kBlockEdge;
  b[va] = v / kBlockEdge;
  // Walk the blocks in k order and convert each visible k-range to indices.
  const uint32_t kb0 = g.k0 / kBlockEdge, kb1 = (g.k1 - 1) / kBlockEdge;
  for (uint32_t kb = kb0; kb <= kb1; ++kb) {
    b[ka] = kb;
    if (Empty(b[0], b[1], b[2])) continue;
    const uint32_t lo = std::max(g.k0, kb * kBlockEdge);
    const uint32_t hi = std::min(g.k1, (kb + 1) * kBlockEdge);
    SampleRun r = g.dir.negative ? SampleRun{g.k1 - hi, g.k1 - lo}
                                 : SampleRun{lo - g.k0, hi - g.k0};
    runs->push_back(r);
  }
  if (g.dir.negative) std::reverse(runs->begin(), runs->end());
  // Merge neighbours.
  size_t w = 0;
  for (size_t i = 0; i < runs->size(); ++i) {
    if (w > 0 && (*runs)[w - 1].end == (*runs)[i].begin) {
      (*runs)[w - 1].end = (*runs)[i].end;
    } else {
      (*runs)[w++] = (*runs)[i];
    }
  }
  runs->resize(w);
}

uint64_t EmptySpace::RunSamples(const std::vector<SampleRun>& runs) {
  uint64_t s = 0;
  for (const SampleRun& r : runs) s += r.end - r.begin;
  return s;
}

}  // namespace vrc::host
