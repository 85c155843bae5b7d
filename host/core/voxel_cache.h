// SPDX-License-Identifier: MIT
// The ray-casting core's voxel cache (rtl/raycast/vrc_rc_cache.sv) as a C++
// model of its organisation, and the tile order its rays are stepped in
// (docs/RAYCAST.md "Volume layout and voxel cache"): which cells hit, which
// bursts a miss reads, in the order the RTL asks for them. The cache's RTL
// tests hold the RTL to this model, and the board's timing model
// (host/engines/systemc/raycast_timing.h) runs one a pipeline.
#ifndef VRC_HOST_CORE_VOXEL_CACHE_H_
#define VRC_HOST_CORE_VOXEL_CACHE_H_

#include <algorithm>
#include <cstdint>
#include <vector>

#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/volume_layout.h"

namespace vrc::host {

// A sample's floor corner (x0, y0, z0): the cell the cache looks up.
struct CacheCell {
  uint32_t x = 0, y = 0, z = 0;
};

inline CacheCell CellOf(const Q16Point& p) {
  return {static_cast<uint32_t>(p[0] >> 16), static_cast<uint32_t>(p[1] >> 16),
          static_cast<uint32_t>(p[2] >> 16)};
}

// Direct mapped, a line a 2 x 2 x 2 brick, brick (bx, by, bz) in line
// {bz mod 2^lz, by mod 2^ly, bx mod 2^lx}; a cell looks up the bricks of its
// tag parts 0 .. 7 (part = brick parity, x lowest) and fetches the missing
// ones in part order.
class VoxelCacheModel {
 public:
  VoxelCacheModel(const BrickLayout& layout, int lx, int ly, int lz)
      : layout_(layout), lx_(lx), ly_(ly), lz_(lz),
        line_(size_t{1} << (lx + ly + lz), -1) {}
  // The lines a cell uses (the set index of each of its bricks, 0 .. 2^(lx +
  // ly + lz) - 1) and, bit u of `missing`, those its look-up refills.
  struct Lines {
    uint8_t used = 0, missing = 0;
    uint16_t line[8] = {};
  };
  // Looks cell c up; appends the burst addresses a miss reads to *fetched.
  bool Access(const CacheCell& c, std::vector<uint32_t>* fetched, Lines* lines = nullptr) {
    if (lines) *lines = Lines();
    const uint32_t c0[3] = {c.x, c.y, c.z};
    bool hit = true;
    for (uint32_t q = 0; q < 8; ++q) {
      uint32_t b[3];
      bool needed = true;
      for (int a = 0; a < 3; ++a) {
        const uint32_t qa = (q >> a) & 1, lo = c0[a] >> 1;
        const bool clamp = c0[a] + 1 >= layout_.dims[a];
        needed = needed && (qa == (lo & 1) || ((c0[a] & 1) && !clamp));
        b[a] = qa == (lo & 1) ? lo : lo + 1;
      }
      if (!needed) continue;
      const int64_t id = b[0] + int64_t{layout_.bricks[0]} *
                                    (b[1] + int64_t{layout_.bricks[1]} * b[2]);
      const size_t set = (b[0] & ((1u << lx_) - 1)) |
                         ((b[1] & ((1u << ly_) - 1)) << lx_) |
                         ((b[2] & ((1u << lz_) - 1)) << (lx_ + ly_));
      if (lines) lines->line[lines->used++] = static_cast<uint16_t>(set);
      if (line_[set] == id) continue;
      if (lines) lines->missing |= static_cast<uint8_t>(1u << (lines->used - 1));
      hit = false;
      line_[set] = id;
      ++bursts_;
      if (fetched) fetched->push_back(layout_.BrickAddress(b[0], b[1], b[2]));
    }
    ++(hit ? hits_ : misses_);
    return hit;
  }
  void Flush() { std::fill(line_.begin(), line_.end(), -1); }
  uint64_t hits() const { return hits_; }
  uint64_t misses() const { return misses_; }
  uint64_t bursts() const { return bursts_; }

 private:
  BrickLayout layout_;
  int lx_, ly_, lz_;
  std::vector<int64_t> line_;
  uint64_t hits_ = 0, misses_ = 0, bursts_ = 0;
};

// The rays of the t x t tile whose first pixel is (ti, tj), stepped
// together: at each k, the tile's rays in row order (r = row * t + column),
// each ray from its first inside sample (RayRange) to its last. With `skip`,
// a ray in skippable space leaps as ViewRays::WalkPoints does (ViewSkip::Leap,
// one step whatever its length): leap(r, k, n) is called and the ray's next
// step is k + n. Every other step is a sample: sample(r, k, p) is called and
// returns false to stop the ray there (early termination). Pixels past the
// image's edge have no ray. So each ray visits exactly the samples
// ViewRays::WalkPoints visits, in its order; only the order between rays
// differs.
template <typename Sample, typename Leap>
void WalkTile(const ViewGeometry& g, const ViewSkip* skip, uint32_t t, uint32_t ti,
              uint32_t tj, Sample&& sample, Leap&& leap) {
  constexpr int64_t kDone = INT64_MAX;
  std::vector<int64_t> next(size_t{t} * t, kDone), last(size_t{t} * t, 0);
  int64_t lo = kDone;
  for (uint32_t r = 0; r < t * t; ++r) {
    const uint32_t i = ti + r % t, j = tj + r / t;
    int64_t k0 = 0, k1 = -1;
    if (i >= g.width() || j >= g.height() || !g.RayRange(i, j, &k0, &k1)) continue;
    next[r] = k0;
    last[r] = k1;
    lo = std::min(lo, k0);
  }
  const Q16Vec& d = g.basis().d;
  for (int64_t k = lo; k != kDone;) {
    int64_t after = kDone;
    for (uint32_t r = 0; r < t * t; ++r) {
      if (next[r] == k) {
        const Q16Point p = g.Point(ti + r % t, tj + r / t, k);
        if (const uint32_t n = skip ? skip->Leap(p, d) : 0) {
          leap(r, k, n);
          next[r] = k + n;
        } else if (sample(r, k, p)) {
          next[r] = k + 1;
        } else {
          next[r] = kDone;
        }
        if (next[r] > last[r]) next[r] = kDone;
      }
      after = std::min(after, next[r]);
    }
    k = after;
  }
}

// The samples an 8^3 block of skippable space still holds after the one at
// p, on the ray of step d, at most 15: vrc_rc_raygen's leap (its 4-bit
// restoring division of each axis's room to the block's face by |d_a|).
inline uint32_t CoreBlockSteps(const Q16Point& p, const Q16Vec& d) {
  uint32_t c = 15;
  for (int a = 0; a < 3; ++a) {
    const int64_t off = p[a] & ((int64_t{1} << 19) - 1);
    const int64_t mag = d[a] < 0 ? -int64_t{d[a]} : d[a];
    const int64_t room = d[a] < 0 ? off : ((int64_t{1} << 19) - 1 - off);
    if (mag == 0 || room >= 16 * mag) continue;
    c = std::min(c, static_cast<uint32_t>(room / mag));
  }
  return c;
}

// Ray (i, j) as the wired core steps it (rtl/raycast/vrc_rc_raygen.sv and
// its consumer in vrc_rc_top.sv, docs/RAYCAST.md "The core wired"), a beat
// a clock from k_lo: outside the box before its first inside sample, a
// skip to k + max ceil(e / 65536) over the axes (e the Q16 distance
// outside) when that is 2 or more, else the next sample; after its last
// inside sample, a skip to its end; a skip's beat has a bubble after it.
// With `skip`, an inside sample whose block ViewSkip::Skip holds is dropped,
// and a next beat that lies in the same 8^3 block leaps past it
// (CoreBlockSteps, no bubble): two beats a block. sample(gap, p) is called
// for each beat that is an inside sample the map keeps, then end(gap,
// joined) for the ray's end beat (joined: it is the last sample's own);
// gap counts the clocks of the other beats and bubbles since the last call.
// Returns the leaps over blocks.
template <typename Sample, typename End>
uint32_t WalkCoreRay(const ViewGeometry& g, const ViewSkip* skip, uint32_t i, uint32_t j,
                     Sample&& sample, End&& end) {
  const Q16Vec& d = g.basis().d;
  const int64_t k_hi = g.k_hi();
  int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = int64_t{g.box().lo[a]} << 16;
    hi[a] = (int64_t{g.box().hi[a]} - 1) << 16;
  }
  uint32_t gap = 0, leaps = 0;
  bool seen_in = false, f_skipped = false;
  Q16Point f_p{};
  for (int64_t k = g.k_lo();;) {
    const Q16Point p = g.Point(i, j, k);
    const bool last = k >= k_hi;
    bool in_box = true;
    int64_t out = 0;  // max ceil(e / 65536)
    for (int a = 0; a < 3; ++a) {
      const int64_t e = p[a] < lo[a] ? lo[a] - p[a] : p[a] > hi[a] ? p[a] - hi[a] : 0;
      if (e) in_box = false;
      out = std::max(out, (e + 65535) >> 16);
    }
    const bool inside = in_box && k <= k_hi;
    const bool skipped = inside && skip && skip->Skip(p);
    const bool gen_skip = !last && !inside && (seen_in || out >= 2);
    bool in_fblk = f_skipped;
    for (int a = 0; a < 3 && in_fblk; ++a) {
      in_fblk = p[a] >= 0 && p[a] < (int64_t{1} << 25) && (p[a] >> 19) == ((f_p[a] >> 19) & 63);
    }
    const bool gen_leap = !gen_skip && in_fblk && !last;
    const bool is_sample = inside && !skipped;
    if (is_sample) {
      sample(gap, p);
      gap = 0;
    } else {
      ++gap;
    }
    if (last) {
      end(is_sample ? 0u : gap - 1, is_sample);
      return leaps;
    }
    if (gen_skip) {
      k = seen_in || out > k_hi - k ? k_hi + 1 : k + out;
      ++gap;  // the bubble
    } else if (gen_leap) {
      k += CoreBlockSteps(p, d) + 1;
      ++leaps;
    } else {
      ++k;
    }
    seen_in = seen_in || inside;
    f_skipped = skipped;
    f_p = p;
  }
}

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_VOXEL_CACHE_H_
