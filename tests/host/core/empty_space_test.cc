// SPDX-License-Identifier: MIT
#include "host/core/empty_space.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "host/core/geometry.h"
#include "tests/host/test_util.h"

namespace vrc::host {
namespace {

// Zeros with a few random boxes of random values: real empty space.
Volume SparseVolume(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz,
                    int bits) {
  Volume v(nx, ny, nz, bits);
  // Half the 8^3 cells hold a narrow band of values, so that whole blocks
  // have narrow ranges that the map's visible entries decide.
  for (uint32_t cz = 0; cz < nz; cz += 8)
    for (uint32_t cy = 0; cy < ny; cy += 8)
      for (uint32_t cx = 0; cx < nx; cx += 8) {
        if (rng() % 2) continue;
        const uint32_t base = rng() % (v.max_value() + 1), band = 1 + rng() % 4;
        for (uint32_t z = cz; z < std::min(nz, cz + 8); ++z)
          for (uint32_t y = cy; y < std::min(ny, cy + 8); ++y)
            for (uint32_t x = cx; x < std::min(nx, cx + 8); ++x)
              v.at(x, y, z) = static_cast<uint16_t>(
                  std::min<uint32_t>(v.max_value(), base + rng() % band));
      }
  const int boxes = 1 + static_cast<int>(rng() % 4);
  for (int b = 0; b < boxes; ++b) {
    const uint32_t x0 = rng() % nx, y0 = rng() % ny, z0 = rng() % nz;
    const uint32_t x1 = std::min<uint32_t>(nx, x0 + 1 + rng() % 6);
    const uint32_t y1 = std::min<uint32_t>(ny, y0 + 1 + rng() % 6);
    const uint32_t z1 = std::min<uint32_t>(nz, z0 + 1 + rng() % 6);
    for (uint32_t z = z0; z < z1; ++z)
      for (uint32_t y = y0; y < y1; ++y)
        for (uint32_t x = x0; x < x1; ++x)
          v.at(x, y, z) = static_cast<uint16_t>(rng() % (v.max_value() + 1));
  }
  return v;
}

TEST(MinMaxBlocks, HoldsEachBlocksExtremes) {
  std::mt19937 rng(test::Seed());
  for (int threads : {1, 2, 3}) {
    // Odd dims: the last block on every axis is short, and x has 32-wide
    // vector parts (one or two) and a tail; 12 and 16 bits (the extremes
    // 0 and 0xffff included).
    for (const uint32_t nx : {45u, 70u}) {
      for (const int bits : {12, 16}) {
        const uint32_t ny = 13, nz = 10, nbx = (nx + 7) / 8;
        Volume vol = test::RandomVolume(rng, nx, ny, nz, bits);
        vol.at(nx - 1, 0, 0) = 0;
        vol.at(0, ny - 1, nz - 1) = static_cast<uint16_t>(vol.max_value());
        const MinMaxBlocks mm(vol, threads);
        ASSERT_EQ(mm.blocks()[0], nbx);
        ASSERT_EQ(mm.blocks()[1], 2u);
        ASSERT_EQ(mm.blocks()[2], 2u);
        for (uint32_t bz = 0; bz < 2; ++bz)
          for (uint32_t by = 0; by < 2; ++by)
            for (uint32_t bx = 0; bx < nbx; ++bx) {
              uint32_t lo = 0xffff, hi = 0;
              for (uint32_t z = bz * 8; z < std::min(nz, bz * 8 + 8); ++z)
                for (uint32_t y = by * 8; y < std::min(ny, by * 8 + 8); ++y)
                  for (uint32_t x = bx * 8; x < std::min(nx, bx * 8 + 8); ++x) {
                    lo = std::min<uint32_t>(lo, vol.at(x, y, z));
                    hi = std::max<uint32_t>(hi, vol.at(x, y, z));
                  }
              const uint64_t i = mm.Index(bx, by, bz);
              EXPECT_EQ(mm.min(i), lo) << bx << "," << by << "," << bz << " nx " << nx;
              EXPECT_EQ(mm.max(i), hi) << bx << "," << by << "," << bz << " nx " << nx;
            }
        EXPECT_TRUE(mm.Fits(vol));
        EXPECT_FALSE(mm.Fits(Volume(nx, ny, nz + 1, bits)));
      }
    }
  }
}

TEST(VisibleCount, AnswersEveryRange) {
  std::mt19937 rng(test::Seed());
  MapTable map(8);
  // Sparse opacity: long transparent stretches.
  for (uint32_t v = 0; v < 256; ++v) {
    map.set_entry(v, PackEntry(rng() % 256, 0, 0, rng() % 9 == 0 ? 1 + rng() % 128 : 0));
  }
  const VisibleCount count(map);
  uint32_t visible = 0;
  for (uint32_t lo = 0; lo < 256; ++lo) {
    bool any = false;
    for (uint32_t hi = lo; hi < 256; ++hi) {
      any = any || EntryA(map.entry(hi)) > 0;
      ASSERT_EQ(count.AnyVisible(lo, hi), any) << lo << ".." << hi;
    }
    visible += EntryA(map.entry(lo)) > 0;
  }
  EXPECT_EQ(count.visible(), visible);
}

// A 16-bit table (1024 words of the bit set), visible entries in runs and
// alone, against a plain prefix count at every value and in random ranges
// (the ends of words and of the table among them).
TEST(VisibleCount, SixteenBitTable) {
  const uint32_t seed = test::Seed();
  std::mt19937 rng(seed);
  MapTable map(16);
  const uint32_t n = map.size();
  for (uint32_t v = 0; v < n; ++v) {
    const bool run = (v / 700) % 3 == 1;  // runs of 700 visible entries
    const bool lone = rng() % 97 == 0;
    map.set_entry(v, PackEntry(1, 2, 3, run || lone ? 1 + rng() % 128 : 0));
  }
  map.set_entry(n - 1, PackEntry(0, 0, 0, 5));  // the last entry
  std::vector<uint32_t> below(n + 1, 0);
  for (uint32_t v = 0; v < n; ++v) below[v + 1] = below[v] + (EntryA(map.entry(v)) > 0);
  const VisibleCount count(map);
  for (uint32_t v = 0; v <= n; ++v) ASSERT_EQ(count.Below(v), below[v]) << v << " seed " << seed;
  EXPECT_EQ(count.visible(), below[n]);
  for (int t = 0; t < 20000; ++t) {
    uint32_t lo = rng() % n, hi = rng() % n;
    if (t % 4 == 0) hi = std::min<uint32_t>(n - 1, lo + rng() % 70);
    if (lo > hi) std::swap(lo, hi);
    ASSERT_EQ(count.AnyVisible(lo, hi), below[hi + 1] != below[lo])
        << lo << ".." << hi << " seed " << seed;
  }
}

// Every skipped sample lies in a block the map makes wholly transparent, and
// every sample with opacity above 0 is in a run.
TEST(EmptySpace, RunsCoverEveryVisibleSample) {
  std::mt19937 rng(test::Seed());
  uint64_t skipped_total = 0;
  for (int scene = 0; scene < 6; ++scene) {
    const Volume vol = SparseVolume(rng, 21, 17, 26, 8);
    MapTable map = test::RandomMap(rng, 8);
    // One entry in four visible; the background (0) transparent.
    for (uint32_t i = 0; i < 256; ++i) {
      if (i == 0 || rng() % 4 != 0) map.set_entry(i, map.entry(i) & 0x00ffffffu);
    }
    const MinMaxBlocks mm(vol);
    const EmptySpace es(mm, map);
    for (Direction d : AllDirections()) {
      for (bool box : {false, true}) {
        const BBox b = box ? ParseBBox("3:20,1:15,5:23", vol, "--bbox") : BBox::Whole(vol);
        const RayGeometry g(vol, d, b);
        std::vector<SampleRun> runs;
        for (uint32_t v = g.v0; v < g.v1; ++v) {
          for (uint32_t u = g.u0; u < g.u1; ++u) {
            es.RayRuns(g, u, v, &runs);
            std::vector<bool> in(g.samples_per_ray(), false);
            for (size_t r = 0; r < runs.size(); ++r) {
              ASSERT_LT(runs[r].begin, runs[r].end);
              ASSERT_LE(runs[r].end, g.samples_per_ray());
              if (r > 0) {
                ASSERT_LT(runs[r - 1].end, runs[r].begin) << "unmerged or unsorted";
              }
              for (uint32_t i = runs[r].begin; i < runs[r].end; ++i) in[i] = true;
            }
            for (uint32_t i = 0; i < g.samples_per_ray(); ++i) {
              const int64_t s = g.FirstSample(u, v) + g.Step() * int64_t{i};
              if (in[i]) continue;
              ++skipped_total;
              ASSERT_EQ(EntryA(map.entry(vol.data()[s])), 0u)
                  << d.Name() << " ray " << u << "," << v << " sample " << i;
              // Its whole block is transparent.
              uint32_t c[3];
              c[d.u_axis()] = u;
              c[d.v_axis()] = v;
              c[d.axis] = d.negative ? g.k1 - 1 - i : g.k0 + i;
              EXPECT_TRUE(es.Empty(c[0] / 8, c[1] / 8, c[2] / 8));
            }
            ASSERT_EQ(EmptySpace::RunSamples(runs),
                      static_cast<uint64_t>(std::count(in.begin(), in.end(), true)));
          }
        }
      }
    }
  }
  // The scenes are mostly empty: skipping must find something to skip.
  EXPECT_GT(skipped_total, 0u);
}

TEST(EmptySpace, BlockIsEmptyOnlyWhenItsWholeRangeIsTransparent) {
  Volume vol(16, 8, 8, 8);
  vol.at(3, 3, 3) = 40;   // block (0,0,0) holds 0 .. 40
  vol.at(12, 2, 2) = 9;   // block (1,0,0) holds 0 .. 9
  MapTable map(8);
  map.set_entry(20, PackEntry(1, 1, 1, 1));  // only value 20 visible
  const MinMaxBlocks mm(vol);
  const EmptySpace es(mm, map);
  // Value 20 lies in 0 .. 40 though no voxel has it: conservative, not empty.
  EXPECT_FALSE(es.Empty(0, 0, 0));
  EXPECT_TRUE(es.Empty(1, 0, 0));
  EXPECT_EQ(es.empty_blocks(), 1u);
  EXPECT_FALSE(es.AllEmpty());
  const EmptySpace none(mm, MapTable(8));
  EXPECT_TRUE(none.AllEmpty());
}

}  // namespace
}  // namespace vrc::host
