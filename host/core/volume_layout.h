// SPDX-License-Identifier: MIT
// How the ray-casting core (rtl/raycast/) finds a volume in board memory
// (docs/RAYCAST.md "Volume layout and voxel cache"): the voxels as bricks of
// 2 x 2 x 2 in SDRAM, one 8-word burst a brick, so that a trilinear cell's
// eight corners come from 1, 2, 4 or 8 bursts and the cache's eight banks
// each hold one corner; and the occupancy map of empty-space skipping, one
// bit a block, exactly ViewSkip::Skip. Pure functions: the driver uploads
// what they give, the RTL computes the same addresses (vrc_rc_cache.sv,
// vrc_rc_cache_occ.sv) and tests/raycast/ holds the two to each other.
#ifndef VRC_HOST_CORE_VOLUME_LAYOUT_H_
#define VRC_HOST_CORE_VOLUME_LAYOUT_H_

#include <array>
#include <cstdint>
#include <vector>

#include "host/core/view_rays.h"
#include "host/core/volume.h"

namespace vrc::host {

// Words of the board's SDRAM (a 256 Mbit x16 part: 2^24 words of 16 bits).
inline constexpr uint64_t kSdramWords = uint64_t{1} << 24;
// Words of one SDRAM burst, and so of one brick (2 x 2 x 2 voxels).
inline constexpr uint32_t kBurstWords = 8;

struct BrickLayout {
  std::array<uint32_t, 3> dims{};    // voxels an axis
  std::array<uint32_t, 3> bricks{};  // ceil(dims / 2)
  uint32_t base = 0;                 // word address of brick 0 (a multiple of 8)

  // The volume's words in SDRAM: 8 a brick (a brick past an odd face holds
  // zeros where it has no voxel; no corner ever reads them).
  uint64_t words() const {
    return uint64_t{kBurstWords} * bricks[0] * bricks[1] * bricks[2];
  }
  // The burst of brick (bx, by, bz): base + 8 (bx + NBx (by + NBy bz)).
  uint32_t BrickAddress(uint32_t bx, uint32_t by, uint32_t bz) const {
    return base + kBurstWords * (bx + bricks[0] * (by + bricks[1] * bz));
  }
  // Voxel (x, y, z): word (x & 1) + 2 (y & 1) + 4 (z & 1) of its brick.
  uint32_t WordAddress(uint32_t x, uint32_t y, uint32_t z) const {
    return BrickAddress(x >> 1, y >> 1, z >> 1) + (x & 1) + 2 * (y & 1) + 4 * (z & 1);
  }
};

// The layout of a volume of `dims` at word `base`. Throws UsageError naming
// `option` when base is not a multiple of 8 or the volume does not fit in
// the SDRAM from base on.
BrickLayout MakeBrickLayout(const std::array<uint32_t, 3>& dims, uint64_t base,
                            const char* option = "--sdram-base");

// The words the host uploads from layout.base on, in address order
// (layout.words() of them; the upload is one burst a brick).
std::vector<uint16_t> PackBricks(const Volume& vol, const BrickLayout& layout);

// The occupancy map: bit b of word w is block 16 w + b, block (bx, by, bz)
// (of kBlockEdge^3 voxels) being bx + 2^ob by + 2^(2 ob) bz, set where
// ViewSkip::Skip holds for the samples whose floor corner lies in it. Words
// 2^(3 ob - 4). Throws UsageError when the volume has more than 2^ob blocks
// on an axis (ob 4 .. 6).
std::vector<uint16_t> OccupancyWords(const ViewSkip& skip, int ob);
// The query the ray generator makes of the map: whether the samples whose
// floor corner is (x0, y0, z0) (inside the volume) are skipped.
inline bool OccupancySkip(const std::vector<uint16_t>& words, int ob, uint32_t x0,
                          uint32_t y0, uint32_t z0) {
  const uint32_t b = (x0 / kBlockEdge) | ((y0 / kBlockEdge) << ob) |
                     ((z0 / kBlockEdge) << (2 * ob));
  return (words[b >> 4] >> (b & 15)) & 1;
}

}  // namespace vrc::host

#endif  // VRC_HOST_CORE_VOLUME_LAYOUT_H_
