// SPDX-License-Identifier: MIT
// The bound of the voxel cache's reads per voxel (docs/RAYCAST.md "The
// bound") on views at random angles of a random volume: no data needed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/volume.h"
#include "host/core/volume_layout.h"
#include "tests/raycast/cache_bench.h"
#include "tests/raycast/ray_orders.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

using host::Volume;
using test::Cell;
using test::Measure;
using test::RunModel;
using test::ScanlineCells;
using test::TileCells;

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

}  // namespace
}  // namespace vrc
