// SPDX-License-Identifier: MIT
#include "host/core/view_rays.h"

#include <algorithm>
#include <vector>

namespace vrc::host {

namespace {

// Along one line of n values `stride` apart from v: each becomes
// min over the line of max(distance, value), capped at `cap`: the Chebyshev
// distance transform's pass along one axis (the others done before it).
// Scans outwards and stops where the distance reaches the best so far, so
// that its cost is about the distances themselves.
void MinMaxPass(uint8_t* v, uint32_t n, uint64_t stride, uint8_t cap,
                std::vector<uint8_t>* line) {
  line->resize(n);
  for (uint32_t i = 0; i < n; ++i) (*line)[i] = v[i * stride];
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t best = (*line)[i];
    // No further than the line's farther end (a block's distance may
    // exceed the line's length: the cap).
    const uint32_t reach = std::min(best, std::max(i, n - 1 - i) + 1);
    for (uint32_t dist = 1; dist < reach && dist < best; ++dist) {
      if (i >= dist) best = std::min(best, std::max<uint32_t>(dist, (*line)[i - dist]));
      if (i + dist < n) best = std::min(best, std::max<uint32_t>(dist, (*line)[i + dist]));
    }
    v[i * stride] = static_cast<uint8_t>(std::min<uint32_t>(best, cap));
  }
}

}  // namespace

ViewSkip::ViewSkip(const EmptySpace& empty) : nb_(empty.blocks().blocks()) {
  const uint64_t count = uint64_t{nb_[0]} * nb_[1] * nb_[2];
  // First the distances to a kept block (in `skip`) and to a skipped one
  // (in `keep`), then both in one byte.
  std::vector<uint8_t> skip(count, 0), keep(count, 0);
  const uint8_t cap = static_cast<uint8_t>(kMaxRadius);
  // The keep radii are stored up to kMaxKeepRadius: their transform capped
  // there is the same, min(max(a, b), c) being max(min(a, c), min(b, c)),
  // and each pass's loop then at most that long.
  const uint8_t keep_cap = static_cast<uint8_t>(kMaxKeepRadius);
  // Skippable: the blocks b .. b + 1 on each axis that exist are all empty,
  // an AND with the + neighbour along x, then y, then z (the last block on
  // an axis has none: itself). In increasing order, so that each reads its
  // neighbour before the pass changes it.
  const uint64_t sy = nb_[0], sz = uint64_t{nb_[0]} * nb_[1];
  for (uint64_t i = 0; i < count; ++i) skip[i] = empty.Empty(i) ? 1 : 0;
  for (uint64_t row = 0; row < uint64_t{nb_[1]} * nb_[2]; ++row) {
    uint8_t* r = skip.data() + row * sy;
    for (uint32_t bx = 0; bx + 1 < nb_[0]; ++bx) r[bx] &= r[bx + 1];
  }
  for (uint32_t bz = 0; bz < nb_[2]; ++bz) {
    for (uint32_t by = 0; by + 1 < nb_[1]; ++by) {
      uint8_t* r = skip.data() + by * sy + bz * sz;
      for (uint32_t bx = 0; bx < nb_[0]; ++bx) r[bx] &= r[bx + sy];
    }
  }
  for (uint64_t i = 0; i + sz < count; ++i) skip[i] &= skip[i + sz];
  for (uint64_t i = 0; i < count; ++i) {
    skipped_ += skip[i];
    keep[i] = skip[i] ? 0 : keep_cap;
    skip[i] = skip[i] ? cap : 0;
  }
  // The radii: the Chebyshev distance transform (separable: a pass along
  // each axis of min over the line of max(distance, value)).
  std::vector<uint8_t> line;
  for (uint8_t* f : {skip.data(), keep.data()}) {
    if (skipped_ == 0 || skipped_ == count) break;
    const uint8_t pass_cap = f == keep.data() ? keep_cap : cap;
    for (uint64_t z = 0; z < nb_[2]; ++z)
      for (uint64_t y = 0; y < nb_[1]; ++y)
        MinMaxPass(f + y * sy + z * sz, nb_[0], 1, pass_cap, &line);
    for (uint64_t z = 0; z < nb_[2]; ++z)
      for (uint64_t x = 0; x < nb_[0]; ++x)
        MinMaxPass(f + x + z * sz, nb_[1], sy, pass_cap, &line);
    for (uint64_t y = 0; y < nb_[1]; ++y)
      for (uint64_t x = 0; x < nb_[0]; ++x)
        MinMaxPass(f + x + y * sy, nb_[2], sz, pass_cap, &line);
  }
  flag_.assign(count + 4, 0);
  for (uint64_t i = 0; i < count; ++i) {
    flag_[i] = skip[i] != 0
                   ? skip[i]
                   : static_cast<uint8_t>(
                         std::min<uint32_t>(keep[i], kMaxKeepRadius)
                         << kKeepShift);
  }
}

double ViewSkip::skipped_fraction() const {
  const uint64_t count = uint64_t{nb_[0]} * nb_[1] * nb_[2];
  return count ? static_cast<double>(skipped_) / static_cast<double>(count) : 0;
}

uint32_t ViewSkip::CubeRun(const Q16Point& p, const Q16Vec& d, int32_t r) {
  uint32_t t = UINT32_MAX;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) continue;
    const int32_t room = LeapRoom(static_cast<int32_t>(p[a]), r, d[a] > 0);
    t = std::min(t, static_cast<uint32_t>(static_cast<float>(room) *
                                          LeapScale(d[a])));
  }
  return t == UINT32_MAX ? UINT32_MAX : t + 1;
}

uint32_t ViewSkip::Leap(const Q16Point& p, const Q16Vec& d) const {
  const int32_t r = flag_[Block(p)] & kSkipBits;
  return r == 0 ? 0 : CubeRun(p, d, r);
}

uint32_t ViewSkip::KeepRun(const Q16Point& p, const Q16Vec& d) const {
  const uint8_t f = flag_[Block(p)];
  if ((f & kSkipBits) != 0) return 0;
  return CubeRun(p, d, f >> kKeepShift);
}

ViewRays::SkipEstimate ViewRays::EstimateSkip(uint32_t stride) const {
  SkipEstimate e;
  if (skip_ == nullptr || stride == 0) return e;
  const Q16Vec& d = geo_.basis().d;
  for (uint32_t j = stride / 2; j < geo_.height(); j += stride) {
    for (uint32_t i = stride / 2; i < geo_.width(); i += stride) {
      int64_t k0 = 0, k1 = -1;
      if (!geo_.RayRange(i, j, &k0, &k1)) continue;
      ++e.rays;
      e.samples += static_cast<uint64_t>(k1 - k0 + 1);
      Q16Point p = geo_.Point(i, j, k0);
      // The ray's first kept sample and the end of its last run of them,
      // with the steps taken before each.
      // (k may be negative.)
      bool kept = false;
      int64_t first = 0, end = 0;
      uint64_t steps = 0, steps_first = 0, steps_end = 0;
      for (int64_t k = k0; k <= k1;) {
        // A leap is one step; a run of kept samples one a sample.
        const uint32_t leap = skip_->Leap(p, d);
        const int64_t n = std::min<int64_t>(
            leap ? leap : std::max<uint32_t>(1, skip_->KeepRun(p, d)), k1 - k + 1);
        if (!leap && !kept) {
          kept = true;
          first = k;
          steps_first = steps;
        }
        steps += leap ? 1 : static_cast<uint64_t>(n);
        k += n;
        if (!leap) {
          end = k;
          steps_end = steps;
        }
        for (int a = 0; a < 3; ++a) p[a] += n * d[a];
      }
      e.steps += steps;
      if (kept) {
        e.clipped += static_cast<uint64_t>(end - first);
        e.clipped_steps += steps_end - steps_first;
      }
    }
  }
  return e;
}

void ViewRays::Samples(uint32_t i, uint32_t j,
                       std::vector<uint16_t>* out) const {
  out->clear();
  Walk(i, j, [out](uint16_t s) {
    out->push_back(s);
    return true;
  });
}

}  // namespace vrc::host
