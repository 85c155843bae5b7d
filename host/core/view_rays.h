// SPDX-License-Identifier: MIT
// The samples a view's rays hand the datapath (docs/DATAPATH.md "Any view
// direction"): each pixel's inside samples in visiting order, resampled by
// the contract's integer trilinear value, less those that skipping shows
// change nothing. Every engine that renders a view takes its samples here,
// so that they all composite the same integers.
#ifndef VRC_HOST_CORE_VIEW_RAYS_H_
#define VRC_HOST_CORE_VIEW_RAYS_H_

#include <cstdint>
#include <vector>

#include "host/core/empty_space.h"
#include "host/core/view.h"
#include "host/core/volume.h"

namespace vrc::host {

// Empty-space skipping at an angle. A sample whose floor corner (x0, y0, z0)
// lies in block b reads voxels x0 .. x0 + 1 on each axis: block b and its
// one-voxel border on the + side, which lies in the next block. So a sample
// may be skipped when b and its + neighbours on each axis (the 2 x 2 x 2
// blocks from b; fewer at the volume's far faces) are all empty: all its
// eight voxels map to opacity 0, and so (the value lies in their range)
// does the sample. Coarser than the border alone, exact all the same.
class ViewSkip {
 public:
  explicit ViewSkip(const EmptySpace& empty);
  // Whether the sample at inside point p changes nothing.
  bool Skip(const Q16Point& p) const {
    const uint32_t bx = static_cast<uint32_t>(p[0] >> 16) / kBlockEdge;
    const uint32_t by = static_cast<uint32_t>(p[1] >> 16) / kBlockEdge;
    const uint32_t bz = static_cast<uint32_t>(p[2] >> 16) / kBlockEdge;
    return flag_[bx + uint64_t{nb_[0]} * (by + uint64_t{nb_[1]} * bz)] != 0;
  }
  // One byte a block (1: skip), x fastest, then four bytes of padding so
  // that a 32-bit read at any block stays inside.
  const uint8_t* flags() const { return flag_.data(); }
  const std::array<uint32_t, 3>& blocks() const { return nb_; }
  uint64_t skipped_blocks() const { return skipped_; }

 private:
  std::array<uint32_t, 3> nb_{};
  std::vector<uint8_t> flag_;
  uint64_t skipped_ = 0;
};

// The contract's trilinear value at inside point p of `vol`, on raw data:
// the same integer as TrilinearSample, evaluated axis by axis (exact: every
// partial sum is an integer that fits its type, and nothing is rounded
// until the end).
inline uint16_t TrilinearFast(const uint16_t* vox,
                              const std::array<uint32_t, 3>& n,
                              const Q16Point& p) {
  const uint32_t x0 = static_cast<uint32_t>(p[0] >> 16);
  const uint32_t y0 = static_cast<uint32_t>(p[1] >> 16);
  const uint32_t z0 = static_cast<uint32_t>(p[2] >> 16);
  const uint32_t fx = static_cast<uint32_t>((p[0] >> 8) & 255);
  const uint32_t fy = static_cast<uint32_t>((p[1] >> 8) & 255);
  const uint64_t fz = static_cast<uint64_t>((p[2] >> 8) & 255);
  const uint64_t sy = n[0], sz = uint64_t{n[0]} * n[1];
  const uint16_t* b = vox + x0 + y0 * sy + z0 * sz;
  const uint64_t dx = x0 + 1 < n[0] ? 1 : 0;
  const uint64_t dy = y0 + 1 < n[1] ? sy : 0;
  const uint64_t dz = z0 + 1 < n[2] ? sz : 0;
  const auto row = [&](const uint16_t* q) {
    return (256 - fx) * q[0] + fx * q[dx];  // < 2^24
  };
  const uint32_t c0 = (256 - fy) * row(b) + fy * row(b + dy);  // < 2^32
  const uint32_t c1 = (256 - fy) * row(b + dz) + fy * row(b + dz + dy);
  return static_cast<uint16_t>(
      ((256 - fz) * c0 + fz * c1 + (uint64_t{1} << 23)) >> 24);
}

// One view of one volume: the rays' samples.
class ViewRays {
 public:
  // `skip` null: brute force (every inside sample). Both must outlive this.
  ViewRays(const Volume& vol, const ViewGeometry& geo, const ViewSkip* skip)
      : vol_(vol), geo_(geo), skip_(skip) {}

  const ViewGeometry& geometry() const { return geo_; }
  const Volume& volume() const { return vol_; }
  const ViewSkip* skip() const { return skip_; }

  // Calls visit(s) for each sample of pixel (i, j) to composite, in order,
  // until visit returns false. Returns the number of samples visited.
  template <typename Visit>
  uint32_t Walk(uint32_t i, uint32_t j, Visit&& visit) const {
    return WalkPoints(i, j, [&visit](uint16_t s, const Q16Point&) { return visit(s); });
  }
  // The same, visit(s, p) also given the sample's Q16 point (a shaded
  // sample's gradient is taken there).
  template <typename Visit>
  uint32_t WalkPoints(uint32_t i, uint32_t j, Visit&& visit) const {
    int64_t k0 = 0, k1 = -1;
    if (!geo_.RayRange(i, j, &k0, &k1)) return 0;
    const Q16Vec& d = geo_.basis().d;
    Q16Point p = geo_.Point(i, j, k0);
    uint32_t n = 0;
    for (int64_t k = k0; k <= k1;
         ++k, p[0] += d[0], p[1] += d[1], p[2] += d[2]) {
      if (skip_ && skip_->Skip(p)) continue;
      ++n;
      if (!visit(TrilinearFast(vol_.data(), vol_.dims(), p), p)) break;
    }
    return n;
  }
  // Pixel (i, j)'s samples to composite, all of them, in order: replaces
  // the contents of `out`.
  void Samples(uint32_t i, uint32_t j, std::vector<uint16_t>* out) const;

 private:
  const Volume& vol_;
  const ViewGeometry& geo_;
  const ViewSkip* skip_;
};

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_VIEW_RAYS_H_
