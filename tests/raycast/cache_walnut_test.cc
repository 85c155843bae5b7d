// SPDX-License-Identifier: MIT
// The voxel cache on real ray orders: the walnut (128 x 96 x 114) at
// --view 35,25 with its automatic map, the cells of every composited sample
// from host/core's ray geometry (ViewGeometry, ViewSkip), in two orders a
// ray generator could take: scanline (one ray after another, row by row)
// and tiles (T x T rays stepped together, sample k of each before k + 1).
// It measures hit rates and SDRAM reads per voxel on the reference model
// for several cache sizes (docs/RAYCAST.md "Volume layout and voxel cache"),
// runs the RTL on two of them (every corner checked, counters equal to the
// model's) and checks the bound of the tiled order.
//
// The walnut: VRC_WALNUT (its .vvd), else <build>/data/walnut/walnut.vvd
// once `make data` has checked it; skipped when neither is there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "Vrc_cache.h"
#include "host/core/auto_map.h"
#include "host/core/empty_space.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/view_world.h"
#include "host/core/volume_layout.h"
#include "host/io/load_volume.h"
#include "tests/host/test_util.h"
#include "tests/raycast/cache_bench.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

using host::Volume;
using test::Cell;

std::string WalnutPath() {
  if (const char* p = std::getenv("VRC_WALNUT")) return p;
  const std::string d = test::DataDir();
  if (!d.empty() && std::filesystem::is_regular_file(d + "/walnut/walnut.vvd")) {
    return d + "/walnut/walnut.vvd";
  }
  return "";
}

Cell CellOf(const host::Q16Point& p) {
  return {static_cast<uint32_t>(p[0] >> 16), static_cast<uint32_t>(p[1] >> 16),
          static_cast<uint32_t>(p[2] >> 16)};
}

// One ray after another, row by row: the samples ViewRays composites.
std::vector<Cell> ScanlineCells(const host::ViewRays& rays) {
  std::vector<Cell> cells;
  const host::ViewGeometry& g = rays.geometry();
  for (uint32_t j = 0; j < g.height(); ++j) {
    for (uint32_t i = 0; i < g.width(); ++i) {
      rays.WalkPoints(i, j, [&cells](uint16_t, const host::Q16Point& p) {
        cells.push_back(CellOf(p));
        return true;
      });
    }
  }
  return cells;
}

// Tiles of t x t rays (row by row of tiles), the rays of a tile stepped
// together: at each k, the tile's samples k in row order. The same samples
// as ScanlineCells: those inside and not skipped (ViewSkip::Skip).
std::vector<Cell> TileCells(const host::ViewGeometry& g, const host::ViewSkip* skip,
                            uint32_t t) {
  std::vector<Cell> cells;
  std::vector<int64_t> k0(t * t), k1(t * t);
  for (uint32_t tj = 0; tj < g.height(); tj += t) {
    for (uint32_t ti = 0; ti < g.width(); ti += t) {
      int64_t lo = INT64_MAX, hi = INT64_MIN;
      for (uint32_t r = 0; r < t * t; ++r) {
        const uint32_t i = ti + r % t, j = tj + r / t;
        if (i >= g.width() || j >= g.height() || !g.RayRange(i, j, &k0[r], &k1[r])) {
          k0[r] = 1;
          k1[r] = 0;
          continue;
        }
        lo = std::min(lo, k0[r]);
        hi = std::max(hi, k1[r]);
      }
      for (int64_t k = lo; k <= hi; ++k) {
        for (uint32_t r = 0; r < t * t; ++r) {
          if (k < k0[r] || k > k1[r]) continue;
          const host::Q16Point p = g.Point(ti + r % t, tj + r / t, k);
          if (skip && skip->Skip(p)) continue;
          cells.push_back(CellOf(p));
        }
      }
    }
  }
  return cells;
}

struct Measure {
  uint64_t cells = 0, hits = 0, bursts = 0, bricks = 0;
  uint32_t max_reads = 0;
  double mean_reads = 0;
};

Measure RunModel(const host::BrickLayout& layout, int l, const std::vector<Cell>& cells) {
  test::CacheModel model(layout, l, l, l);
  std::vector<uint32_t> fetched;
  for (const Cell& c : cells) model.Access(c, &fetched);
  test::ReadCount reads;
  for (uint32_t a : fetched) reads.Add(a);
  return {cells.size(), model.hits(), model.bursts(), reads.per_burst.size(), reads.max(),
          reads.mean()};
}

void Print(const char* order, const char* skipping, int l, const Measure& m) {
  std::printf("%-10s %-8s lines %5d (%6d voxels): cells %8llu hit %6.2f %%  bursts %8llu  "
              "bricks read %6llu  reads/voxel mean %5.2f max %3u\n",
              order, skipping, 1 << (3 * l), 8 << (3 * l),
              static_cast<unsigned long long>(m.cells), 100.0 * m.hits / m.cells,
              static_cast<unsigned long long>(m.bursts),
              static_cast<unsigned long long>(m.bricks), m.mean_reads, m.max_reads);
}

// The bound of docs/RAYCAST.md on views at random angles of a random
// volume (no data needed, no skipping: every inside sample): tiles of 8 x 8
// rays stepped together through the default 512 lines read no brick more
// than 4 times, whereas a 64-line cache (the argument's premise false)
// does, and so does scanline order.
TEST(VoxelCacheBound, TilesOfEightReadEachVoxelAtMostFourTimes) {
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  Volume vol(48, 40, 44, 16);
  for (uint32_t z = 0; z < vol.nz(); ++z)
    for (uint32_t y = 0; y < vol.ny(); ++y)
      for (uint32_t x = 0; x < vol.nx(); ++x) vol.at(x, y, z) = static_cast<uint16_t>(rng());
  const host::BrickLayout layout = host::MakeBrickLayout(vol.dims(), 0);
  uint32_t worst_small = 0, worst_scan = 0;
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  for (int view = 0; view < 6; ++view) {
    const double az = angle(rng), el = angle(rng) / 2;
    const host::ViewBasis basis = host::BasisFromAngles(az, el);
    for (const host::Q16Vec* e : {&basis.u, &basis.v, &basis.d}) {
      const double len = std::sqrt(double((*e)[0]) * (*e)[0] + double((*e)[1]) * (*e)[1] +
                                   double((*e)[2]) * (*e)[2]);
      ASSERT_NEAR(len, 65536.0, 2.0) << "the bound assumes vectors one voxel long";
    }
    const host::ViewGeometry geo(vol, basis, host::BBox::Whole(vol));
    const std::vector<Cell> tiles = TileCells(geo, nullptr, 8);
    const Measure m = RunModel(layout, 3, tiles);
    EXPECT_LE(m.max_reads, 4u) << "view " << az << "," << el;
    worst_small = std::max(worst_small, RunModel(layout, 2, tiles).max_reads);
    worst_scan = std::max(worst_scan,
                          RunModel(layout, 3, ScanlineCells(host::ViewRays(vol, geo, nullptr)))
                              .max_reads);
    std::printf("view %7.2f,%6.2f: tiles 8, 512 lines: hit %.2f %%, reads/voxel mean %.2f max %u\n",
                az, el, 100.0 * m.hits / m.cells, m.mean_reads, m.max_reads);
  }
  std::printf("worst max reads: 64 lines %u, scanline %u\n", worst_small, worst_scan);
  EXPECT_GT(worst_small, 4u);
  EXPECT_GT(worst_scan, 4u);
}

TEST(VoxelCacheWalnut, RayOrdersAtView35_25) {
  const std::string path = WalnutPath();
  if (path.empty()) GTEST_SKIP() << "no walnut: set VRC_WALNUT to walnut.vvd or run `make data`";
  const Volume vol = host::LoadVolume(path);
  ASSERT_EQ(vol.dims(), (std::array<uint32_t, 3>{128, 96, 114}));
  const host::ViewChoice req = host::ParseViewRequest("35,25", "", "", false, "", false);
  const host::ViewBasis basis = *host::ResolveView(req, vol, true);
  const host::ViewGeometry geo(vol, basis, host::BBox::Whole(vol));
  const host::MinMaxBlocks blocks(vol);
  const host::EmptySpace empty(blocks, host::AutoMap(vol));
  const host::ViewSkip skip(empty);
  const host::BrickLayout layout = host::MakeBrickLayout(vol.dims(), 0);
  std::printf("walnut --view 35,25: image %ux%u, %.1f %% of blocks skippable\n", geo.width(),
              geo.height(), 100.0 * skip.skipped_fraction());

  const host::ViewRays brute(vol, geo, nullptr), skipped(vol, geo, &skip);
  const std::vector<Cell> scan_all = ScanlineCells(brute);
  const std::vector<Cell> scan = ScanlineCells(skipped);
  const std::vector<Cell> tile8 = TileCells(geo, &skip, 8);
  ASSERT_EQ(tile8.size(), scan.size());
  ASSERT_LT(scan.size(), scan_all.size());
  ASSERT_EQ(TileCells(geo, nullptr, 8).size(), scan_all.size());

  Measure tiled_default;
  for (int l : {3, 4}) {
    Print("scanline", "none", l, RunModel(layout, l, scan_all));
    Print("scanline", "skip", l, RunModel(layout, l, scan));
    for (uint32_t t : {4u, 8u, 16u}) {
      const std::vector<Cell> cells = t == 8 ? tile8 : TileCells(geo, &skip, t);
      const Measure m = RunModel(layout, l, cells);
      const std::string name = "tiles " + std::to_string(t);
      Print(name.c_str(), "skip", l, m);
      if (l == 3 && t == 8) tiled_default = m;
    }
  }
  // The bound of tiles of 8 x 8 stepped together (docs/RAYCAST.md): a
  // brick is read at most once per tile whose rays reach it, and at most
  // 2 x 2 tiles do.
  EXPECT_LE(tiled_default.max_reads, 4u);

  // The RTL on both orders (every corner checked against the volume) gives
  // the model's counters, under a latency of 10 and random stalls.
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  test::PortTiming t;
  t.latency = 10;
  t.req_stall = 0.2;
  t.rd_gap = 0.1;
  t.out_stall = 0.05;
  for (const std::vector<Cell>* cells : {&scan, &tile8}) {
    test::Dut<Vrc_cache> dut;
    test::ResetCache(*dut.m);
    const test::BenchResult r = test::RunCache(*dut.m, vol, layout, *cells, t, rng);
    const Measure m = RunModel(layout, 3, *cells);
    EXPECT_EQ(r.hits, m.hits);
    EXPECT_EQ(r.bursts, m.bursts);
    EXPECT_EQ(r.reads.max(), m.max_reads);
    EXPECT_FALSE(r.err);
    std::printf("RTL %s: %llu cells in %llu clocks (%.2f a cell), hits %llu, bursts %llu, "
                "max reads of a voxel %u\n", cells == &scan ? "scanline" : "tiles 8",
                static_cast<unsigned long long>(cells->size()),
                static_cast<unsigned long long>(r.cycles),
                static_cast<double>(r.cycles) / cells->size(),
                static_cast<unsigned long long>(r.hits),
                static_cast<unsigned long long>(r.bursts), r.reads.max());
  }
}

}  // namespace
}  // namespace vrc
