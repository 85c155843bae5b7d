// SPDX-License-Identifier: MIT
// Exact empty-space skipping, shared by every engine: a min-max block
// structure over a volume (built once per volume, small) and, per map table,
// a prefix count of visible entries, so that "this block holds no voxel the
// map makes visible" is two loads and a compare. A sample whose table opacity
// is 0 changes no accumulator (docs/DATAPATH.md "Exact skipping"), so skipping
// the samples of such blocks leaves every image identical to brute force.
#ifndef VRC_HOST_CORE_EMPTY_SPACE_H_
#define VRC_HOST_CORE_EMPTY_SPACE_H_

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "host/core/geometry.h"
#include "host/core/map_table.h"
#include "host/core/volume.h"

namespace vrc::host {

// Edge of a block in voxels. The software engine walks rays in groups of
// eight neighbours along u, aligned to 8, so that a group lies in one block.
inline constexpr uint32_t kBlockEdge = 8;

// The smallest and largest voxel value of every kBlockEdge^3 block (the last
// block on an axis may be shorter). 4 bytes a block: 1/256 of the volume.
class MinMaxBlocks {
 public:
  MinMaxBlocks() = default;
  // One pass over the volume on `threads` threads (0: all cores).
  explicit MinMaxBlocks(const Volume& vol, int threads = 0);
  // The extrema of a volume of `dims` voxels built elsewhere (min, max a
  // block in Index order: an engine's pass that builds finer cells in the
  // same reads); `minmax` must hold two values a block.
  MinMaxBlocks(const std::array<uint32_t, 3>& dims, std::vector<uint16_t> minmax);

  const std::array<uint32_t, 3>& blocks() const { return nb_; }  // per axis
  const std::array<uint32_t, 3>& dims() const { return dims_; }  // voxels
  uint64_t count() const { return minmax_.size() / 2; }
  uint64_t Index(uint32_t bx, uint32_t by, uint32_t bz) const {
    return bx + uint64_t{nb_[0]} * (by + uint64_t{nb_[1]} * bz);
  }
  uint16_t min(uint64_t i) const { return minmax_[2 * i]; }
  uint16_t max(uint64_t i) const { return minmax_[2 * i + 1]; }
  // Whether this structure describes a volume of these dims (a cheap guard
  // against passing the blocks of another volume; it cannot see the data).
  bool Fits(const Volume& vol) const { return dims_ == vol.dims(); }

 private:
  std::array<uint32_t, 3> dims_ = {0, 0, 0};
  std::array<uint32_t, 3> nb_ = {0, 0, 0};
  std::vector<uint16_t> minmax_;  // min, max a block
};

// Below(v) = number of table entries below v whose opacity is above 0, for
// v = 0 .. size: entries lo .. hi are all transparent iff
// Below(hi + 1) == Below(lo). Held as a bit an entry and the count before
// each 64 of them (built 8 entries an instruction: a 16-bit table's 65536
// entries in every render of a view).
class VisibleCount {
 public:
  explicit VisibleCount(const MapTable& map);
  uint32_t Below(uint32_t v) const {
    const uint64_t below = bits_[v >> 6] & ((uint64_t{1} << (v & 63)) - 1);
    return before_[v >> 6] + static_cast<uint32_t>(__builtin_popcountll(below));
  }
  bool AnyVisible(uint32_t lo, uint32_t hi) const {
    return Below(hi + 1) != Below(lo);
  }
  uint32_t visible() const { return before_.back(); }

 private:
  std::vector<uint64_t> bits_;     // bit v % 64 of word v / 64: entry v visible
  std::vector<uint32_t> before_;   // visible entries before each word; the total
};

// A run of samples of one ray, [begin, end) in visiting order: index 0 is the
// ray's first sample (RayGeometry::FirstSample), index i is i steps further.
struct SampleRun {
  uint32_t begin = 0, end = 0;
  bool operator==(const SampleRun& o) const {
    return begin == o.begin && end == o.end;
  }
};

// The empty blocks of one volume for one map: a flag a block. `blocks` must
// outlive it.
class EmptySpace {
 public:
  EmptySpace(const MinMaxBlocks& blocks, const MapTable& map);

  const MinMaxBlocks& blocks() const { return *blocks_; }
  bool Empty(uint64_t block) const { return empty_[block] != 0; }
  bool Empty(uint32_t bx, uint32_t by, uint32_t bz) const {
    return Empty(blocks_->Index(bx, by, bz));
  }
  uint64_t empty_blocks() const { return empty_count_; }
  // A byte a block, 1 where it is empty (Index order).
  const std::vector<uint8_t>& flags() const { return empty_; }
  // True when the map makes nothing of the volume visible.
  bool AllEmpty() const { return empty_count_ == empty_.size(); }

  // The runs of ray (u, v) of `g` that must be composited (or sent to the
  // board): every sample outside an empty block, in increasing order,
  // adjacent runs merged. Replaces the contents of `runs`. The rays of one
  // kBlockEdge-aligned group of u share their runs.
  void RayRuns(const RayGeometry& g, uint32_t u, uint32_t v,
               std::vector<SampleRun>* runs) const;
  // The number of samples in those runs.
  static uint64_t RunSamples(const std::vector<SampleRun>& runs);

 private:
  const MinMaxBlocks* blocks_;
  std::vector<uint8_t> empty_;
  uint64_t empty_count_ = 0;
};

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_EMPTY_SPACE_H_
