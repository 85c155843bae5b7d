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
//
// So that a ray crosses empty space in a few steps instead of one a sample,
// and an engine need not look a sample up where it knows its ray is in
// visible matter, each block holds a radius, one byte:
//   - a block whose samples may be skipped: the Chebyshev distance in blocks
//     to the nearest block whose samples may not be (1 .. kMaxRadius, in
//     the low five bits; blocks outside the volume hold no sample and count
//     as skippable). Every block within radius - 1 of it is skippable, and
//     a ray may leap over all its samples inside that cube of blocks (Leap).
//   - any other block: 0 in the low five bits, and in the top three the
//     distance to the nearest skippable block (1 .. kMaxKeepRadius; 7 where
//     there is none): every block within it less 1 is one whose samples
//     are all composited (KeepRun).
class ViewSkip {
 public:
  // Radii above these are stored as them (so that the room of a leap, in
  // Q16, stays below 2^24 and is exact as a float: see LeapRoom).
  static constexpr uint32_t kMaxRadius = 31;
  static constexpr uint32_t kMaxKeepRadius = 7;
  static constexpr uint8_t kSkipBits = 31;  // the low five bits
  static constexpr int kKeepShift = 5;      // the top three

  explicit ViewSkip(const EmptySpace& empty);
  // Whether the sample at inside point p changes nothing.
  bool Skip(const Q16Point& p) const {
    return (flag_[Block(p)] & kSkipBits) != 0;
  }
  // The number of samples p, p + d, p + 2d, ... that Skip holds for as long
  // as they are inside the volume, counted conservatively (at least 1 where
  // Skip(p) holds; 0 where it does not). p must be inside.
  uint32_t Leap(const Q16Point& p, const Q16Vec& d) const;
  // The same of the samples Skip does not hold for (0 where it holds).
  uint32_t KeepRun(const Q16Point& p, const Q16Vec& d) const;
  // One byte a block, its radii as above (skip: the low five bits not 0),
  // x fastest, then four bytes of padding so that a 32-bit read at any block
  // stays inside.
  const uint8_t* flags() const { return flag_.data(); }
  const std::array<uint32_t, 3>& blocks() const { return nb_; }
  uint64_t skipped_blocks() const { return skipped_; }
  // The fraction of the volume's blocks whose samples may be skipped.
  double skipped_fraction() const;

 private:
  // Samples from p on, stepping d, inside the cube of blocks within r - 1
  // of p's block (r >= 1).
  static uint32_t CubeRun(const Q16Point& p, const Q16Vec& d, int32_t r);
  uint64_t Block(const Q16Point& p) const {
    const uint32_t bx = static_cast<uint32_t>(p[0] >> 16) / kBlockEdge;
    const uint32_t by = static_cast<uint32_t>(p[1] >> 16) / kBlockEdge;
    const uint32_t bz = static_cast<uint32_t>(p[2] >> 16) / kBlockEdge;
    return bx + uint64_t{nb_[0]} * (by + uint64_t{nb_[1]} * bz);
  }

  std::array<uint32_t, 3> nb_{};
  std::vector<uint8_t> flag_;
  uint64_t skipped_ = 0;
};

// Q16 coordinates a block spans (kBlockEdge voxels of 65536).
inline constexpr int kBlockQ16Shift = 19;
static_assert(kBlockEdge << 16 == 1u << kBlockQ16Shift, "8 voxels a block");

// What a leap along one axis is made of, the same in every engine's lanes:
// at coordinate q (Q16, inside the volume) of a point in a block of radius
// r >= 1, stepping by d != 0, the steps t such that q + t d stays in the
// cube of blocks within r - 1 of the point's block are t = 0 .. room / |d|
// (floor), with room the Q16 distance to the cube's last coordinate that
// way. Both below 2^24 (r <= kMaxRadius): exact as floats.
inline int32_t LeapRoom(int32_t q, int32_t r, bool positive) {
  const int32_t off = q & ((1 << kBlockQ16Shift) - 1);
  return positive ? (r << kBlockQ16Shift) - 1 - off
                  : off + ((r - 1) << kBlockQ16Shift);
}
// A float a little below 1 / |d| (d != 0), such that for every room below
// 2^24, truncating float(room) * LeapScale(d) (in float) never exceeds
// floor(room / |d|): it lies 2^-20 below 1 / |d| before rounding, and the
// two roundings move it by at most 2^-24 each.
inline float LeapScale(int32_t d) {
  const double m = d < 0 ? -static_cast<double>(d) : static_cast<double>(d);
  return static_cast<float>((1.0 - 0x1p-20) / m);
}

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
      if (skip_) {
        // A leap over the samples that change nothing (one at least).
        if (const uint32_t leap = skip_->Leap(p, d)) {
          const int64_t more = leap - 1;  // this sample is the first
          k += more;
          for (int a = 0; a < 3; ++a) p[a] += more * d[a];
          continue;
        }
      }
      ++n;
      if (!visit(TrilinearFast(vol_.data(), vol_.dims(), p), p)) break;
    }
    return n;
  }
  // What skipping saves, on the rays of every `stride`-th pixel on both
  // image axes (about `stride` squared times faster than the render it
  // predicts): an engine that steps each ray a sample or a leap at a time,
  // and one that first clips each ray to its first and last sample the
  // skipping keeps (its entry and exit). All 0 without skipping.
  struct SkipEstimate {
    uint64_t rays = 0;     // the probed rays with samples inside
    uint64_t samples = 0;  // their samples inside
    uint64_t steps = 0;    // samples kept plus leaps
    uint64_t clipped = 0;  // the samples from each ray's first kept to its last
    uint64_t clipped_steps = 0;  // the steps between the same two
  };
  SkipEstimate EstimateSkip(uint32_t stride) const;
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
