// SPDX-License-Identifier: MIT
// VolumeBricks (software_internal.h): the volume copied into bricks with a
// one-voxel apron for the AVX-512 composite stream at an angle
// (software_view_avx512.cc), built once a volume and kept with the caller's
// blocks.
#include "host/engines/software/software_internal.h"

#if VRC_HAVE_X86

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>

namespace vrc::host::software {

namespace {

std::array<uint32_t, 3> BrickCounts(const std::array<uint32_t, 3>& dims) {
  std::array<uint32_t, 3> n;
  for (int a = 0; a < 3; ++a) n[a] = (dims[a] + kBrickEdge - 1) / kBrickEdge;
  return n;
}

// Slab bz of the bricks (every brick of that z), every voxel written (the
// apron past the volume's edge and the stride's padding 0).
void BuildSlab(const Volume& vol, VolumeBricks* b, uint32_t bz) {
  const auto& d = vol.dims();
  const uint64_t sy = d[0], sz = uint64_t{d[0]} * d[1];
  const uint16_t* src = vol.data();
  for (uint32_t by = 0; by < b->n[1]; ++by) {
    for (uint32_t bx = 0; bx < b->n[0]; ++bx) {
      uint16_t* out = const_cast<uint16_t*>(b->voxels) +
                      ((uint64_t{bz} * b->n[1] + by) * b->n[0] + bx) * kBrickStride;
      const uint32_t x0 = bx * kBrickEdge, y0 = by * kBrickEdge, z0 = bz * kBrickEdge;
      const uint32_t run = std::min(kBrickSide, d[0] - x0);
      for (uint32_t z = 0; z < kBrickSide; ++z) {
        for (uint32_t y = 0; y < kBrickSide; ++y) {
          uint16_t* row = out + (z * kBrickSide + y) * kBrickSide;
          uint32_t done = 0;
          if (y0 + y < d[1] && z0 + z < d[2]) {
            std::memcpy(row, src + x0 + (y0 + y) * sy + (z0 + z) * sz,
                        run * sizeof(uint16_t));
            done = run;
          }
          std::fill(row + done, row + kBrickSide, uint16_t{0});
        }
      }
      std::fill(out + kBrickSide * kBrickSide * kBrickSide, out + kBrickStride,
                uint16_t{0});
    }
  }
}

std::shared_ptr<const VolumeBricks> BuildBricks(const Volume& vol, int threads) {
  auto b = std::make_shared<VolumeBricks>();
  b->dims = vol.dims();
  b->n = BrickCounts(vol.dims());
  b->size = uint64_t{b->n[0]} * b->n[1] * b->n[2] * kBrickStride;
  b->store.reset(new uint16_t[b->size + 32]);  // written below, every voxel
  const uintptr_t at = reinterpret_cast<uintptr_t>(b->store.get());
  b->voxels = b->store.get() + ((64 - at % 64) % 64) / sizeof(uint16_t);
  RenderParams p;
  p.threads = threads;
  ParallelItems(b->n[2], p, [&](uint32_t bz) { BuildSlab(vol, b.get(), bz); });
  return b;
}

}  // namespace

uint64_t BrickBytes(const std::array<uint32_t, 3>& dims) {
  const std::array<uint32_t, 3> n = BrickCounts(dims);
  return uint64_t{n[0]} * n[1] * n[2] * kBrickStride * sizeof(uint16_t);
}

std::shared_ptr<const VolumeBricks> BricksFor(const Volume& vol, const RenderParams& p) {
  const char* env = std::getenv("VRC_VIEW_BRICKS");
  if (env && std::strcmp(env, "never") == 0) return nullptr;
  const auto& d = vol.dims();
  // (Each bound also keeps the bricked indices in 32-bit lanes.)
  if (d[0] < 2 || d[0] > 32768 || d[1] > 32768 || d[2] > 32768 ||
      BrickBytes(d) > kBricksAtMostBytes) {
    return nullptr;
  }
  if (!p.blocks || !p.blocks->Fits(vol)) {
    if (env && std::strcmp(env, "always") == 0) return BuildBricks(vol, p.threads);
    return nullptr;
  }
  static std::mutex mu;
  static std::weak_ptr<const MinMaxBlocks> key;
  static std::shared_ptr<const VolumeBricks> kept;
  {
    std::lock_guard<std::mutex> lock(mu);
    if (kept && key.lock() == p.blocks && kept->dims == d) return kept;
  }
  auto made = BuildBricks(vol, p.threads);
  std::lock_guard<std::mutex> lock(mu);
  key = p.blocks;
  kept = made;
  return made;
}

}  // namespace vrc::host::software

#endif  // VRC_HAVE_X86
