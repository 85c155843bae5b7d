// SPDX-License-Identifier: MIT
// The one-pass min-max blocks and cell ranges (BuildBlocksAndCells,
// software_view_cells.cc) against the two passes they replace, at sizes
// that leave every remainder of a block and a cell on each axis.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>

#include "host/core/empty_space.h"
#include "host/engines/software/software_internal.h"
#include "tests/host/test_util.h"

namespace vrc::host::software {
namespace {

#if VRC_HAVE_X86
TEST(ViewCells, OnePassMatchesBlocksAndCellRanges) {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512bw")) GTEST_SKIP() << "no AVX-512 BW";
  const uint32_t seed = std::random_device{}();
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  const uint32_t sizes[][3] = {{1, 1, 1},   {5, 9, 13},  {33, 17, 8},  {70, 41, 37},
                               {12, 4, 29}, {64, 3, 60}, {130, 97, 90}};
  for (const auto& s : sizes) {
    Volume vol(s[0], s[1], s[2], 12);
    // Smooth ramps (so that neighbouring cells differ by little) with rare
    // spikes (so that a voxel read by one cell and not its neighbour shows).
    for (uint32_t z = 0; z < s[2]; ++z) {
      for (uint32_t y = 0; y < s[1]; ++y) {
        for (uint32_t x = 0; x < s[0]; ++x) {
          uint32_t v = (3 * x + 5 * y + 7 * z + rng() % 4) % 4096;
          if (rng() % 61 == 0) v = rng() % 4096;
          vol.data()[vol.Index(x, y, z)] = static_cast<uint16_t>(v);
        }
      }
    }
    for (int threads : {1, 2}) {
      SCOPED_TRACE(testing::Message() << s[0] << "x" << s[1] << "x" << s[2] << ", "
                                      << threads << " threads");
      const BlocksAndCells both = BuildBlocksAndCells(vol, threads);
      const MinMaxBlocks blocks(vol, threads);
      const CellRanges cells(vol, threads);
      ASSERT_EQ(both.blocks->blocks(), blocks.blocks());
      ASSERT_EQ(both.blocks->dims(), vol.dims());
      ASSERT_EQ(both.blocks->count(), blocks.count());
      for (uint64_t i = 0; i < blocks.count(); ++i) {
        ASSERT_EQ(both.blocks->min(i), blocks.min(i)) << "block " << i;
        ASSERT_EQ(both.blocks->max(i), blocks.max(i)) << "block " << i;
      }
      EXPECT_EQ(both.cells->dims, cells.dims);
      ASSERT_EQ(both.cells->cx, cells.cx);
      ASSERT_EQ(both.cells->cy, cells.cy);
      ASSERT_EQ(both.cells->cz, cells.cz);
      EXPECT_EQ(both.cells->lo, cells.lo);
      EXPECT_EQ(both.cells->hi, cells.hi);
      EXPECT_EQ(both.clear, nullptr);  // no table's ends asked for
    }
  }
}

// With a table's clear ends, the same pass flags the clear cells as
// BuildClearCells does from the cell ranges: both ends, one, or none.
TEST(ViewCells, OnePassFlagsTheClearCells) {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512bw")) GTEST_SKIP() << "no AVX-512 BW";
  const uint32_t seed = std::random_device{}();
  std::printf("seed %u\n", seed);
  std::mt19937 rng(seed);
  const uint32_t sizes[][3] = {{1, 1, 1}, {5, 9, 13}, {70, 41, 37}, {130, 97, 90}};
  for (const auto& s : sizes) {
    Volume vol(s[0], s[1], s[2], 12);
    // Blobs of high values in a low background: cells of every kind.
    for (uint32_t z = 0; z < s[2]; ++z) {
      for (uint32_t y = 0; y < s[1]; ++y) {
        for (uint32_t x = 0; x < s[0]; ++x) {
          const bool blob = ((x / 11 + y / 7 + z / 5) % 3) == 0;
          uint32_t v = blob ? 2000 + rng() % 2000 : rng() % 300;
          if (rng() % 97 == 0) v = rng() % 4096;
          vol.data()[vol.Index(x, y, z)] = static_cast<uint16_t>(v);
        }
      }
    }
    const CellRanges cells(vol, 1);
    const int32_t ends[][2] = {{299, 3500}, {299, INT32_MAX}, {-1, 2100}, {-1, INT32_MAX}};
    for (const auto& e : ends) {
      ViewJob j;
      j.clear_lo = e[0];
      j.clear_hi = e[1];
      ClearCells want;
      BuildClearCells(cells, j, &want);
      uint64_t flagged = 0;
      for (uint8_t f : want.flag) flagged += f;
      for (int threads : {1, 2}) {
        SCOPED_TRACE(testing::Message() << s[0] << "x" << s[1] << "x" << s[2] << ", ends "
                                        << e[0] << " " << e[1] << ", " << threads
                                        << " threads, " << flagged << " flagged");
        const BlocksAndCells both = BuildBlocksAndCells(vol, threads, &j);
        ASSERT_NE(both.clear, nullptr);
        EXPECT_EQ(both.clear->nx, want.nx);
        EXPECT_EQ(both.clear->nxy, want.nxy);
        EXPECT_EQ(both.clear->flag, want.flag);
      }
    }
  }
}

// The bricked copy (VolumeBricks, BricksFor): every voxel of every cell and
// its + side neighbours at Index + 0, 1, kBrickSide, kBrickSide^2, the
// apron past the volume's edge 0; kept with the caller's blocks (the same
// copy while they live, a new one for new blocks), none without unless
// VRC_VIEW_BRICKS=always, none under VRC_VIEW_BRICKS=never.
TEST(ViewCells, BricksHoldEveryVoxelOfEveryCell) {
  std::mt19937 rng(vrc::test::Seed());
  const uint32_t sizes[][3] = {{2, 1, 1}, {9, 8, 7}, {17, 3, 33}, {40, 31, 16}, {23, 40, 1}};
  for (const auto& s : sizes) {
    SCOPED_TRACE(testing::Message() << s[0] << "x" << s[1] << "x" << s[2]);
    Volume vol(s[0], s[1], s[2], 16);
    for (uint64_t i = 0; i < vol.size(); ++i) vol.data()[i] = static_cast<uint16_t>(1 + rng() % 65535);
    RenderParams p;
    p.threads = 2;
    EXPECT_EQ(BricksFor(vol, p), nullptr);  // no kept blocks
    p.blocks = std::make_shared<const MinMaxBlocks>(vol, 1);
    const std::shared_ptr<const VolumeBricks> b = BricksFor(vol, p);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(BricksFor(vol, p), b);  // kept
    EXPECT_EQ(b->size * 2, BrickBytes(vol.dims()));
    EXPECT_EQ(reinterpret_cast<uintptr_t>(b->data()) % 64, 0u);
    const auto at = [&](uint32_t x, uint32_t y, uint32_t z) -> uint16_t {
      return x < s[0] && y < s[1] && z < s[2] ? vol.at(x, y, z) : 0;
    };
    for (uint32_t z = 0; z < s[2]; ++z) {
      for (uint32_t y = 0; y < s[1]; ++y) {
        for (uint32_t x = 0; x < s[0]; ++x) {
          const uint64_t i = b->Index(x, y, z);
          ASSERT_LT(i + kBrickSide * kBrickSide + kBrickSide + 1, b->size);
          for (uint32_t dz = 0; dz < 2; ++dz) {
            for (uint32_t dy = 0; dy < 2; ++dy) {
              for (uint32_t dx = 0; dx < 2; ++dx) {
                ASSERT_EQ(b->data()[i + dx + dy * kBrickSide + dz * kBrickSide * kBrickSide],
                          at(x + dx, y + dy, z + dz))
                    << x << "," << y << "," << z << " +" << dx << dy << dz;
              }
            }
          }
        }
      }
    }
    p.blocks = std::make_shared<const MinMaxBlocks>(vol, 1);  // new blocks: rebuilt
    EXPECT_NE(BricksFor(vol, p), b);
    setenv("VRC_VIEW_BRICKS", "never", 1);
    EXPECT_EQ(BricksFor(vol, p), nullptr);
    p.blocks = nullptr;
    setenv("VRC_VIEW_BRICKS", "always", 1);
    EXPECT_NE(BricksFor(vol, p), nullptr);
    unsetenv("VRC_VIEW_BRICKS");
  }
  // A volume whose bricks would pass kBricksAtMostBytes gets none (checked
  // before any allocation: the dims alone).
  EXPECT_GT(BrickBytes({4096, 4096, 4}), kBricksAtMostBytes);
  EXPECT_LE(BrickBytes({256, 256, 256}), kBricksAtMostBytes);
}
#endif

}  // namespace
}  // namespace vrc::host::software
