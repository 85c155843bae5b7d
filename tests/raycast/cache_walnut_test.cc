// SPDX-License-Identifier: MIT
// The voxel cache on real ray orders: the walnut (128 x 96 x 114) at
// --view 35,25 with its automatic map, the cells of every composited sample
// from host/core's ray geometry (ViewGeometry, ViewSkip), in two orders a
// ray generator could take: scanline (one ray after another, row by row)
// and tiles (T x T rays stepped together, sample k of each before k + 1).
// It measures hit rates and SDRAM reads per voxel on the reference model
// for several cache sizes (docs/RAYCAST.md "Volume layout and voxel cache"),
// runs the RTL on two of them (every corner checked, counters equal to the
// model's) and checks the bound of the tiled order (label `data`: skipped
// without the real volumes, unless VRC_WALNUT names the walnut's .vvd).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "Vrc_cache.h"
#include "Vrc_cache_nb.h"
#include "host/core/auto_map.h"
#include "host/core/empty_space.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/view_world.h"
#include "host/core/volume_layout.h"
#include "host/io/load_volume.h"
#include "tests/host/test_util.h"
#include "tests/raycast/cache_bench.h"
#include "tests/raycast/ray_orders.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

using host::Volume;
using test::Cell;
using test::Measure;
using test::Print;
using test::RunModel;
using test::ScanlineCells;
using test::StripCells;
using test::TileCells;

// The walnut: VRC_WALNUT (its .vvd), else the .vvd `make data` checked into
// <build>/data/walnut.
Volume LoadWalnut() {
  if (const char* p = std::getenv("VRC_WALNUT")) return host::LoadVolume(p);
  return host::LoadVolume(test::DataDir() + "/walnut/walnut.vvd");
}

TEST(VoxelCacheWalnut, RayOrdersAtView35_25) {
  if (!std::getenv("VRC_WALNUT")) VRC_REQUIRE_DATA();
  const Volume vol = LoadWalnut();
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
    for (uint32_t w : {2u, 4u}) {
      const std::string name = "strips " + std::to_string(w);
      Print(name.c_str(), "skip", l, RunModel(layout, l, StripCells(skipped, w)));
    }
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
    // One model at a time (each its own context; two alive at once hang
    // Verilator 5.006's teardown).
    test::BenchResult r;
    {
      test::Dut<Vrc_cache> dut;
      test::ResetCache(*dut.m);
      r = test::RunCache(*dut.m, vol, layout, *cells, t, rng);
    }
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
    // The wired core's non-blocking cache: the same counters, fewer clocks.
    test::Dut<Vrc_cache_nb> nb;
    test::ResetCache(*nb.m);
    const test::BenchResult q = test::RunCache(*nb.m, vol, layout, *cells, t, rng);
    EXPECT_EQ(q.hits, m.hits);
    EXPECT_EQ(q.bursts, m.bursts);
    EXPECT_FALSE(q.err);
    EXPECT_LT(q.cycles, r.cycles);
    std::printf("RTL non-blocking %s: %llu clocks (%.2f a cell)\n",
                cells == &scan ? "scanline" : "tiles 8",
                static_cast<unsigned long long>(q.cycles),
                static_cast<double>(q.cycles) / cells->size());
  }
}

}  // namespace
}  // namespace vrc
