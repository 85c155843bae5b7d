// SPDX-License-Identifier: MIT
// The AVX-512 stream's cut of each ray to its kept samples (TrimRays,
// software_view_avx512.cc: 64 rays leaping from both ends at once, over
// ViewSkip's blocks and then over the clear cells' radii) against a plain
// walk of every sample, and the cells' radii (CellRadii) against the
// Chebyshev distance found by search, on random volumes, maps and views;
// and the table's span and clear ends (LutSpan) against a plain scan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "host/core/empty_space.h"
#include "host/core/error.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/engines/software/software_internal.h"
#include "tests/host/test_util.h"

namespace vrc::host::software {
namespace {

// LutSpan's runs (sixteen entries a step) against the scan one entry at a
// time it replaced, on tables of every small size and random ones whose
// runs at both ends (equal entries, entries of opacity 0) end anywhere.
TEST(ViewSpan, LutSpanIsThePlainScan) {
  std::mt19937 rng(test::Seed());
  for (int t = 0; t < 3000; ++t) {
    const uint32_t n = t < 100 ? 1 + t % 40 : 1 + rng() % (t % 3 == 0 ? 70000 : 300);
    std::vector<uint32_t> lut(n);
    const uint32_t low = rng() % 3 == 0 ? 0 : rng(), high = rng() % 3 == 0 ? 0 : rng();
    const uint32_t lo_run = rng() % (n + 1), hi_run = rng() % (n + 1);
    for (uint32_t i = 0; i < n; ++i) {
      // Opacity 0 often, so that the clear ends are long too.
      lut[i] = rng() % 4 == 0 ? rng() & 0x00ffffffu : rng();
      if (i < lo_run) lut[i] = low;
      if (n - i <= hi_run) lut[i] = high;
    }
    ViewJob got;
    LutSpan(lut, &got);
    uint32_t a = 0, b = n - 1;
    while (a < b && lut[a + 1] == lut[0]) ++a;
    while (b > a && lut[b - 1] == lut[n - 1]) --b;
    int64_t lo = -1, hi = n;
    while (lo + 1 < n && EntryA(lut[lo + 1]) == 0) ++lo;
    while (hi - 1 > lo && EntryA(lut[hi - 1]) == 0) --hi;
    ASSERT_EQ(got.lut_lo, a) << "table " << t << " of " << n;
    ASSERT_EQ(got.lut_hi, b) << "table " << t << " of " << n;
    ASSERT_EQ(got.clear_lo, static_cast<int32_t>(lo)) << "table " << t << " of " << n;
    ASSERT_EQ(got.clear_hi, hi == n ? INT32_MAX : static_cast<int32_t>(hi))
        << "table " << t << " of " << n;
  }
}

#if VRC_HAVE_X86
bool HaveAvx512() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
}

// Every cell's radius: the Chebyshev distance to the nearest cell not
// clear, by search of the cube around it (outside cells count as clear),
// kMaxCellRadius where none lies within kMaxCellRadius - 1.
TEST(ViewTrim, CellRadiiAreTheChebyshevDistance) {
  if (!HaveAvx512()) GTEST_SKIP() << "no AVX-512 BW";
  std::mt19937 rng(test::Seed());
  const uint32_t sizes[][3] = {{1, 1, 1}, {70, 3, 5}, {13, 17, 9}, {64, 8, 8}, {65, 20, 11},
                               {5, 40, 33}};
  for (const auto& s : sizes) {
    for (const uint32_t per_mille : {0u, 2u, 30u, 300u}) {
      const uint32_t cx = s[0], cy = s[1], cz = s[2];
      ClearCells cells;
      cells.nx = cx;
      cells.nxy = cx * cy;
      cells.flag.assign(uint64_t{cx} * cy * cz + 4, 0);
      for (uint64_t i = 0; i + 4 < cells.flag.size(); ++i) {
        cells.flag[i] = rng() % 1000 < per_mille ? 0 : 1;
      }
      const std::vector<uint8_t> clear = cells.flag;
      CellRadii(cx, cy, cz, &cells);
      const int r = kMaxCellRadius;
      uint64_t radii = 0;
      for (int z = 0; z < static_cast<int>(cz); ++z) {
        for (int y = 0; y < static_cast<int>(cy); ++y) {
          for (int x = 0; x < static_cast<int>(cx); ++x) {
            int want = r;
            for (int dz = -r + 1; dz < r; ++dz) {
              for (int dy = -r + 1; dy < r; ++dy) {
                for (int dx = -r + 1; dx < r; ++dx) {
                  const int a = x + dx, b = y + dy, c = z + dz;
                  if (a < 0 || b < 0 || c < 0 || a >= static_cast<int>(cx) ||
                      b >= static_cast<int>(cy) || c >= static_cast<int>(cz)) {
                    continue;
                  }
                  if (clear[a + uint64_t{cx} * (b + uint64_t{cy} * c)] == 0) {
                    want = std::min(want, std::max({std::abs(dx), std::abs(dy), std::abs(dz)}));
                  }
                }
              }
            }
            const uint64_t i = x + uint64_t{cx} * (y + uint64_t{cy} * z);
            ASSERT_EQ(cells.flag[i], want) << cx << "x" << cy << "x" << cz << " at " << x
                                           << "," << y << "," << z << ", " << per_mille
                                           << " per mille not clear";
            radii += cells.flag[i];
          }
        }
      }
      for (int k = 0; k < 4; ++k) EXPECT_EQ(cells.flag[cells.flag.size() - 1 - k], 0);
      if (per_mille == 30 && cx * cy * cz > 1000) {
        // Radii of all sizes, not only 0 and the cap.
        EXPECT_GT(radii, 0u);
      }
    }
  }
}

// The reference: whether a sample's cell is clear, from the voxels the
// cell's samples read (the cell and a voxel more on the + side) and the
// table's clear ends.
bool CellClear(const Volume& vol, const Q16Point& p, int32_t clear_lo, int32_t clear_hi) {
  uint32_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const uint32_t c = static_cast<uint32_t>(p[a] >> 16) / kCellEdge;
    lo[a] = c * kCellEdge;
    hi[a] = std::min(lo[a] + kCellEdge, vol.dim(a) - 1);
  }
  int32_t mn = INT32_MAX, mx = -1;
  for (uint32_t z = lo[2]; z <= hi[2]; ++z) {
    for (uint32_t y = lo[1]; y <= hi[1]; ++y) {
      for (uint32_t x = lo[0]; x <= hi[0]; ++x) {
        mn = std::min<int32_t>(mn, vol.at(x, y, z));
        mx = std::max<int32_t>(mx, vol.at(x, y, z));
      }
    }
  }
  return mx <= clear_lo || mn >= clear_hi;
}

// Each ray's first and last kept sample: from the ray's first inside
// sample, the first the blocks keep (ViewSkip::Skip false), then from it
// on the first whose cell is not clear (with the cells); the last likewise
// from the end. A ray whose two do not leave a sample leaves the list, and
// the count returned is the samples before each kept ray's first and all
// of each ray that left.
TEST(ViewTrim, RaysAreCutToTheirFirstAndLastKeptSamples) {
  if (!HaveAvx512()) GTEST_SKIP() << "no AVX-512 BW";
  std::mt19937 rng(test::Seed());
  uint64_t kept_rays = 0, left_rays = 0, cut_by_cells = 0;
  for (int t = 0; t < 24; ++t) {
    const uint32_t nx = 8 + rng() % 90, ny = 8 + rng() % 90, nz = 8 + rng() % 90;
    Volume vol(nx, ny, nz, 12);
    // A few boxes of matter in empty space, values spread over the table.
    for (int b = 0, nb = 1 + rng() % 5; b < nb; ++b) {
      const uint32_t x0 = rng() % nx, y0 = rng() % ny, z0 = rng() % nz;
      const uint32_t sx = 1 + rng() % 20, sy = 1 + rng() % 20, sz = 1 + rng() % 20;
      for (uint32_t z = z0; z < std::min(nz, z0 + sz); ++z) {
        for (uint32_t y = y0; y < std::min(ny, y0 + sy); ++y) {
          for (uint32_t x = x0; x < std::min(nx, x0 + sx); ++x) {
            vol.at(x, y, z) = static_cast<uint16_t>(rng() % 4096);
          }
        }
      }
    }
    // Clear below lo and from hi on.
    MapTable map(12);
    const uint32_t lo = 1 + rng() % 2000, hi = lo + 1 + rng() % 2000;
    for (uint32_t v = lo; v < std::min<uint32_t>(hi, 4096); ++v) {
      map.set_entry(v, PackEntry(rng() % 256, rng() % 256, rng() % 256, 1 + rng() % 127));
    }
    ViewBasis basis = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                      static_cast<double>(rng() % 180) - 90);
    if (t % 4 == 3) basis = BasisFromAngles(90.0 * (rng() % 4), 0);  // rays along an axis
    const ViewGeometry geo(vol, basis, BBox::Whole(vol));
    const MinMaxBlocks blocks(vol, 1);
    const EmptySpace empty(blocks, map);
    const ViewSkip skip(empty);
    const ViewRays rays(vol, geo, &skip);
    ViewJob j;
    LutSpan(map.entries(), &j);
    const CellRanges ranges(vol, 1);
    ClearCells cells;
    BuildClearCells(ranges, j, &cells);
    CellRadii(ranges.cx, ranges.cy, ranges.cz, &cells);
    j.rays = &rays;
    for (const bool with_cells : {false, true}) {
      j.cells = with_cells ? &cells : nullptr;
      const std::string what = std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                               std::to_string(nz) + " view " + basis.ToString() +
                               (with_cells ? " with cells" : " blocks only");
      for (uint32_t row = 0; row < geo.height(); row += kViewBandRows) {
        std::vector<TrimmedRay> got;
        const uint64_t cut = TrimBandAvx512(j, row, &got);
        std::vector<TrimmedRay> want;
        uint64_t want_cut = 0;
        // In the stream's order: sixteen columns at a time through the rows.
        for (uint32_t i0 = 0; i0 < geo.width(); i0 += 16) {
          for (uint32_t v = row; v < std::min(geo.height(), row + kViewBandRows); ++v) {
            for (uint32_t u = i0; u < std::min(geo.width(), i0 + 16); ++u) {
              int64_t a = 0, b = 0;
              if (!geo.RayRange(u, v, &a, &b)) continue;
              const auto kept = [&](int64_t k) { return !skip.Skip(geo.Point(u, v, k)); };
              const auto seen = [&](int64_t k) {
                return !with_cells ||
                       !CellClear(vol, geo.Point(u, v, k), j.clear_lo, j.clear_hi);
              };
              int64_t f = a, l = b;
              while (f <= b && !kept(f)) ++f;
              while (f <= b && !seen(f)) ++f;
              while (l >= a && !kept(l)) --l;
              while (l >= a && !seen(l)) --l;
              if (f > l) {
                want_cut += static_cast<uint64_t>(b - a + 1);
                ++left_rays;
                continue;
              }
              int64_t fb = a;  // the blocks' cut alone
              while (!kept(fb)) ++fb;
              if (f > fb) ++cut_by_cells;
              want_cut += static_cast<uint64_t>(f - a);
              TrimmedRay r;
              r.pixel = u | v << 16;
              r.first = f;
              r.last = l;
              const Q16Point p = geo.Point(u, v, f);
              for (int x = 0; x < 3; ++x) {
                r.p[x] = static_cast<int32_t>(static_cast<uint32_t>(p[x]));
              }
              want.push_back(r);
              ++kept_rays;
            }
          }
        }
        ASSERT_EQ(got.size(), want.size()) << what << " band at row " << row;
        for (size_t r = 0; r < want.size(); ++r) {
          const std::string at = what + " pixel " + std::to_string(want[r].pixel & 0xffff) +
                                 "," + std::to_string(want[r].pixel >> 16);
          ASSERT_EQ(got[r].pixel, want[r].pixel) << at;
          ASSERT_EQ(got[r].first, want[r].first) << at;
          ASSERT_EQ(got[r].last, want[r].last) << at;
          for (int x = 0; x < 3; ++x) ASSERT_EQ(got[r].p[x], want[r].p[x]) << at;
        }
        ASSERT_EQ(cut, want_cut) << what << " band at row " << row;
      }
    }
  }
  // Both outcomes and the cells' own cut were exercised.
  EXPECT_GT(kept_rays, 1000u);
  EXPECT_GT(left_rays, 1000u);
  EXPECT_GT(cut_by_cells, 100u);
  std::printf("%llu rays kept, %llu left, %llu cut further by the cells\n",
              static_cast<unsigned long long>(kept_rays),
              static_cast<unsigned long long>(left_rays),
              static_cast<unsigned long long>(cut_by_cells));
}
#endif

}  // namespace
}  // namespace vrc::host::software
