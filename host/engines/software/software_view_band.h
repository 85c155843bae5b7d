// SPDX-License-Identifier: MIT
// What the vector paths at any view direction (software_view_avx2.cc,
// software_view_avx512.cc) share whatever their register width: a group's
// start (its lanes' sample ranges and first points), its write-out, the
// prefetch loop, and the band that takes the groups through k. Plain code,
// compiled for any x86-64: the lane work is the Path's, in functions
// compiled for its instruction set (the band calls them; they are not
// inlined into it).
#ifndef VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_BAND_H_
#define VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_BAND_H_

#include <xmmintrin.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <vector>

#include "host/engines/software/software_internal.h"

namespace vrc::host::software {

// The inside samples of one image row's pixels (ViewGeometry::RowRanges):
// first[i] > last[i] where pixel i has none.
struct RowRange {
  const int64_t* first = nullptr;
  const int64_t* last = nullptr;
};

// Pixels i0 .. i0 + kN - 1 of `row` (those below the width; `rr` the row's
// ranges): each lane's first and last sample (INT32_MAX and INT32_MIN for a
// lane without any: never inside, never live) and its point at the group's
// first sample kmin. False when no lane has a sample (nothing else is
// filled then).
template <uint32_t kN>
struct GroupStart {
  alignas(64) int32_t kf[kN], kl[kN], p[3][kN];
  int64_t kmin = INT64_MAX, kmax = INT64_MIN;
};

template <uint32_t kN>
inline bool StartGroup(const ViewGeometry& geo, const RowRange& rr, uint32_t i0,
                       uint32_t row, GroupStart<kN>* s) {
  for (uint32_t l = 0; l < kN; ++l) {
    const uint32_t i = i0 + l;
    if (i < geo.width() && rr.first[i] <= rr.last[i]) {
      const int64_t a = rr.first[i], b = rr.last[i];
      s->kmin = std::min(s->kmin, a);
      s->kmax = std::max(s->kmax, b);
      s->kf[l] = static_cast<int32_t>(a);
      s->kl[l] = static_cast<int32_t>(b);
    } else {
      s->kf[l] = INT32_MAX;
      s->kl[l] = INT32_MIN;
    }
  }
  if (s->kmin > s->kmax) return false;
  for (uint32_t l = 0; l < kN; ++l) {
    const Q16Point p =
        geo.Point(std::min(i0 + l, geo.width() - 1), row, s->kmin);
    for (int a = 0; a < 3; ++a) {
      s->p[a][l] = static_cast<int32_t>(static_cast<uint32_t>(p[a]));
    }
  }
  return true;
}

// A group's accumulators, lane by lane, as its registers hold them.
template <uint32_t kN>
struct GroupEnd {
  alignas(64) uint32_t a[kN], r[kN], g[kN], b[kN], n[kN];
};

// Writes pixels i0 .. of `row` (those below the width); the samples they
// composited.
template <uint32_t kN>
inline uint64_t WriteGroup(const ViewJob& j, uint32_t i0, uint32_t row,
                           const GroupEnd<kN>& e) {
  uint64_t count = 0;
  for (uint32_t l = 0; l < kN && i0 + l < j.out->width; ++l) {
    j.out->set(i0 + l, row, Accum{e.r[l], e.g[l], e.b[l], e.a[l]});
    count += e.n[l];
  }
  return count;
}

// How many samples ahead a group prefetches the voxel rows its rays will
// enter, and every how many lanes (neighbouring lanes share rows). Without
// it a render of a 256^3 volume waits on the rows not yet in the cache: at
// 30,20 the AVX-512 path gave 0.13 of +z's samples/s without and 0.16 with
// (one row or two, every lane or every second or fourth, 4 to 16 samples
// ahead, all measured on this machine: these were the best). The AVX-512
// composite stream prefetches every lane (docs/NUMERICS.md, "Prefetching
// again and the bands in order").
constexpr int32_t kPrefetchAhead = 8;
constexpr uint32_t kPrefetchLaneStep = 2;

// Prefetches the row at voxel index q[l] and the other row of its cell,
// `other_row` voxels away, every kStep lanes (the AVX-512 composite stream:
// every lane, whose lanes hold rays at samples of their own). An index may lie
// outside the volume (a lane past its last sample): a prefetch never faults,
// and the address is formed as an integer.
template <uint32_t kN, uint32_t kStep = kPrefetchLaneStep>
inline void PrefetchRows(const uint16_t* vox, const int32_t (&q)[kN],
                         int32_t other_row) {
  const uintptr_t base = reinterpret_cast<uintptr_t>(vox);
  const auto at = [base](int64_t i) {
    return reinterpret_cast<const char*>(base + static_cast<uintptr_t>(i * 2));
  };
  for (uint32_t l = 0; l < kN; l += kStep) {
    _mm_prefetch(at(q[l]), _MM_HINT_T0);
    _mm_prefetch(at(int64_t{q[l]} + other_row), _MM_HINT_T0);
  }
}

// Rows row .. row + kViewBandRows - 1 (those in the image) through a Path:
//   Path::kLanes            rays a group, along u
//   Path::Consts, Group     its constants and a group's registers (Group
//                           with k, kmax, live as plain members)
//   Path::MakeConsts(j, &c)
//   Path::Init(geo, rr, i0, row, &g)  the group's start (live false: empty;
//                                     rr the row's RowRange)
//   Path::Run(j, c, k_end, a, b)      a's and b's (b may be null) samples to
//                                     k_end, live false once finished (best
//                                     on a local copy of c: through the
//                                     reference the compiler must assume
//                                     the groups' stores may change it, and
//                                     reloads; 1.08x at 30,0)
//   Path::Finish(j, g)                 writes the group; its samples
// The band's rows go through k together, kViewChunk samples at a time, two
// groups a run, so that the voxels one row's rays read are still in the
// cache when the next row's rays, a voxel away, read them. The rows' inside
// samples are added to *j.inside (when set). A volume whose points or
// indices do not fit 32-bit lanes goes one ray at a time.
// Whether a volume's points and voxel indices fit 32-bit lanes.
inline bool FitsLanes(const Volume& vol) {
  const auto& n = vol.dims();
  return n[0] >= 2 && n[0] <= 32768 && n[1] <= 32768 && n[2] <= 32768 &&
         uint64_t{n[0]} * n[1] * n[2] < (uint64_t{1} << 31);
}

// Rows row .. row + rows - 1 one ray at a time (ViewRowScalar), their
// inside samples added to *j.inside; the samples composited.
inline uint64_t ScalarBand(const ViewJob& j, uint32_t row, uint32_t rows) {
  uint64_t count = 0;
  const ViewGeometry& geo = j.rays->geometry();
  std::vector<int64_t> first(geo.width()), last(geo.width());
  for (uint32_t r = row; r < row + rows; ++r) {
    count += ViewRowScalar(j, r);
    if (j.inside) {
      *j.inside += geo.RowRanges(0, geo.width(), r, first.data(), last.data());
    }
  }
  return count;
}

template <typename Path>
uint64_t RunViewBand(const ViewJob& j, uint32_t row) {
  uint64_t count = 0;
  if (!FitsLanes(j.rays->volume())) {
    return ScalarBand(j, row,
                      std::min(kViewBandRows, j.rays->geometry().height() - row));
  }
  typename Path::Consts c;
  Path::MakeConsts(j, &c);
  const ViewGeometry& geo = j.rays->geometry();
  const uint32_t rows = std::min(kViewBandRows, geo.height() - row);
  // Every ray's inside samples first, a row at a time.
  const uint32_t w = geo.width();
  std::vector<int64_t> first(uint64_t{rows} * w), last(uint64_t{rows} * w);
  RowRange rr[kViewBandRows];
  uint64_t inside = 0;
  for (uint32_t r = 0; r < rows; ++r) {
    inside += geo.RowRanges(0, w, row + r, &first[uint64_t{r} * w],
                            &last[uint64_t{r} * w]);
    rr[r] = {&first[uint64_t{r} * w], &last[uint64_t{r} * w]};
  }
  if (j.inside) *j.inside += inside;
  typename Path::Group groups[kViewBandRows];
  for (uint32_t i = 0; i < geo.width(); i += Path::kLanes) {
    int64_t k = INT64_MAX;
    for (uint32_t r = 0; r < rows; ++r) {
      Path::Init(geo, rr[r], i, row + r, &groups[r]);
      if (groups[r].live) k = std::min(k, groups[r].k);
    }
    for (bool any = k != INT64_MAX; any; k += kViewChunk) {
      any = false;
      // A live group waiting for its pair.
      typename Path::Group* pending = nullptr;
      for (uint32_t r = 0; r < rows; ++r) {
        if (!groups[r].live) continue;
        if (pending == nullptr) {
          pending = &groups[r];
          continue;
        }
        Path::Run(j, c, k + kViewChunk - 1, pending, &groups[r]);
        any = any || pending->live || groups[r].live;
        pending = nullptr;
      }
      if (pending != nullptr) {
        Path::Run(j, c, k + kViewChunk - 1, pending, nullptr);
        any = any || pending->live;
      }
    }
    for (uint32_t r = 0; r < rows; ++r) count += Path::Finish(j, groups[r]);
  }
  return count;
}

}  // namespace vrc::host::software

#endif  // VRC_HOST_ENGINES_SOFTWARE_SOFTWARE_VIEW_BAND_H_
