// SPDX-License-Identifier: MIT
// Real ray orders for the voxel cache's tests: the cells of a view's
// composited samples from host/core's ray geometry (ViewGeometry, ViewSkip),
// in scanline order (one ray after another, row by row) or in tiles (T x T
// rays stepped together, sample k of each before k + 1), and what the
// reference model of the cache makes of them.
#ifndef VRC_TESTS_RAYCAST_RAY_ORDERS_H_
#define VRC_TESTS_RAYCAST_RAY_ORDERS_H_

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/volume_layout.h"
#include "host/core/voxel_cache.h"
#include "tests/raycast/cache_bench.h"

namespace vrc::test {

using host::CellOf;

// One ray after another, row by row: the samples ViewRays composites.
inline std::vector<Cell> ScanlineCells(const host::ViewRays& rays) {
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

// Strips of s columns, left to right, each from the top row to the bottom,
// in each row the strip's s rays one after another (each ray whole): an
// order a scanline generator reaches by stepping U s times, then V.
inline std::vector<Cell> StripCells(const host::ViewRays& rays, uint32_t s) {
  std::vector<Cell> cells;
  const host::ViewGeometry& g = rays.geometry();
  for (uint32_t i0 = 0; i0 < g.width(); i0 += s) {
    for (uint32_t j = 0; j < g.height(); ++j) {
      for (uint32_t i = i0; i < std::min(i0 + s, g.width()); ++i) {
        rays.WalkPoints(i, j, [&cells](uint16_t, const host::Q16Point& p) {
          cells.push_back(CellOf(p));
          return true;
        });
      }
    }
  }
  return cells;
}

// Tiles of t x t rays (row by row of tiles), the rays of a tile stepped
// together: at each k, the tile's samples k in row order. The same samples
// as ScanlineCells: those inside and not skipped (host::WalkTile).
inline std::vector<Cell> TileCells(const host::ViewGeometry& g, const host::ViewSkip* skip,
                                   uint32_t t) {
  std::vector<Cell> cells;
  for (uint32_t tj = 0; tj < g.height(); tj += t) {
    for (uint32_t ti = 0; ti < g.width(); ti += t) {
      host::WalkTile(
          g, skip, t, ti, tj,
          [&cells](uint32_t, int64_t, const host::Q16Point& p) {
            cells.push_back(CellOf(p));
            return true;
          },
          [](uint32_t, int64_t, uint32_t) {});
    }
  }
  return cells;
}

struct Measure {
  uint64_t cells = 0, hits = 0, bursts = 0, bricks = 0;
  uint32_t max_reads = 0;
  double mean_reads = 0;
};

inline Measure RunModel(const host::BrickLayout& layout, int l, const std::vector<Cell>& cells) {
  CacheModel model(layout, l, l, l);
  std::vector<uint32_t> fetched;
  for (const Cell& c : cells) model.Access(c, &fetched);
  ReadCount reads;
  for (uint32_t a : fetched) reads.Add(a);
  return {cells.size(), model.hits(), model.bursts(), reads.per_burst.size(), reads.max(),
          reads.mean()};
}

inline void Print(const char* order, const char* skipping, int l, const Measure& m) {
  std::printf("%-10s %-8s lines %5d (%6d voxels): cells %8llu hit %6.2f %%  bursts %8llu  "
              "bricks read %6llu  reads/voxel mean %5.2f max %3u\n",
              order, skipping, 1 << (3 * l), 8 << (3 * l),
              static_cast<unsigned long long>(m.cells), 100.0 * m.hits / m.cells,
              static_cast<unsigned long long>(m.bursts),
              static_cast<unsigned long long>(m.bricks), m.mean_reads, m.max_reads);
}

}  // namespace vrc::test

#endif  // VRC_TESTS_RAYCAST_RAY_ORDERS_H_
