// SPDX-License-Identifier: MIT
#include "host/core/volume_layout.h"

#include <string>

#include "host/core/error.h"

namespace vrc::host {

BrickLayout MakeBrickLayout(const std::array<uint32_t, 3>& dims, uint64_t base,
                            const char* option) {
  if (base % kBurstWords != 0) {
    throw UsageError(std::string(option) + " " + std::to_string(base) +
                     ": not a multiple of 8 words (one burst)");
  }
  BrickLayout l;
  l.dims = dims;
  for (int a = 0; a < 3; ++a) l.bricks[a] = (dims[a] + 1) / 2;
  if (base >= kSdramWords || l.words() > kSdramWords - base) {
    throw UsageError(std::string(option) + " " + std::to_string(base) + ": a " +
                     std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                     std::to_string(dims[2]) + " volume needs " +
                     std::to_string(l.words()) + " words, the SDRAM has " +
                     std::to_string(kSdramWords) + " (from word 0)");
  }
  l.base = static_cast<uint32_t>(base);
  return l;
}

std::vector<uint16_t> PackBricks(const Volume& vol, const BrickLayout& layout) {
  std::vector<uint16_t> words(layout.words(), 0);
  const uint16_t* v = vol.data();
  const uint64_t sy = vol.nx(), sz = uint64_t{vol.nx()} * vol.ny();
  for (uint32_t z = 0; z < vol.nz(); ++z) {
    for (uint32_t y = 0; y < vol.ny(); ++y) {
      for (uint32_t x = 0; x < vol.nx(); ++x) {
        words[layout.WordAddress(x, y, z) - layout.base] = v[x + y * sy + z * sz];
      }
    }
  }
  return words;
}

std::vector<uint16_t> OccupancyWords(const ViewSkip& skip, int ob) {
  const std::array<uint32_t, 3>& nb = skip.blocks();
  if (ob < 4 || ob > 6 || nb[0] > (1u << ob) || nb[1] > (1u << ob) || nb[2] > (1u << ob)) {
    throw UsageError("occupancy map: " + std::to_string(nb[0]) + "x" +
                     std::to_string(nb[1]) + "x" + std::to_string(nb[2]) +
                     " blocks do not fit " + std::to_string(1u << ob) + " an axis");
  }
  std::vector<uint16_t> words(size_t{1} << (3 * ob - 4), 0);
  const uint8_t* flags = skip.flags();
  for (uint32_t bz = 0; bz < nb[2]; ++bz) {
    for (uint32_t by = 0; by < nb[1]; ++by) {
      for (uint32_t bx = 0; bx < nb[0]; ++bx) {
        const uint64_t i = bx + uint64_t{nb[0]} * (by + uint64_t{nb[1]} * bz);
        if ((flags[i] & ViewSkip::kSkipBits) == 0) continue;
        const uint32_t b = bx | (by << ob) | (bz << (2 * ob));
        words[b >> 4] |= static_cast<uint16_t>(1u << (b & 15));
      }
    }
  }
  return words;
}

}  // namespace vrc::host
