// SPDX-License-Identifier: MIT
// Skipping at an angle (host/core/view_rays.h): the radii a block holds and
// the leaps they allow. A leap or a run that claims a sample it should not
// would change an image (a visible sample skipped) or miss a saving: each
// is held to the per-sample rule, ViewSkip::Skip, along random rays of
// random scenes, and the radii to the distances counted block by block.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "host/core/empty_space.h"
#include "host/core/map_table.h"
#include "host/core/view.h"
#include "host/core/view_rays.h"
#include "host/core/volume.h"

namespace vrc::host {
namespace {

uint32_t Seed() {
  const char* s = std::getenv("VRC_SEED");
  const uint32_t seed = s ? static_cast<uint32_t>(std::strtoul(s, nullptr, 10))
                          : std::random_device{}();
  std::printf("seed %u (VRC_SEED=%u to replay)\n", seed, seed);
  return seed;
}

// A volume of zeros with a few random balls of random values, and a map
// whose opacity is 0 below a random cut: empty space in pieces of every
// size.
struct Scene {
  Volume vol;
  MapTable map;
};

Scene RandomScene(std::mt19937& rng) {
  const uint32_t nx = 9 + rng() % 60, ny = 9 + rng() % 60, nz = 9 + rng() % 60;
  Scene s{Volume(nx, ny, nz, 8), MapTable(8)};
  const int balls = 1 + static_cast<int>(rng() % 5);
  for (int b = 0; b < balls; ++b) {
    const double cx = rng() % nx, cy = rng() % ny, cz = rng() % nz;
    const double r = 1 + rng() % 12;
    const uint32_t hi = 1 + rng() % 255;
    for (uint32_t z = 0; z < nz; ++z)
      for (uint32_t y = 0; y < ny; ++y)
        for (uint32_t x = 0; x < nx; ++x)
          if (std::hypot(x - cx, y - cy, z - cz) < r)
            s.vol.at(x, y, z) = static_cast<uint16_t>(1 + rng() % hi);
  }
  const uint32_t cut = rng() % 64;
  for (uint32_t v = cut; v < 256; ++v) {
    s.map.set_entry(v, PackEntry(200, 100, 50, 1 + rng() % 128));
  }
  return s;
}

// Chebyshev distance in blocks from block b to the nearest block for which
// `want` holds (cap when none within cap), counted block by block.
uint32_t Distance(const ViewSkip& skip, const std::array<uint32_t, 3>& nb,
                  int64_t bx, int64_t by, int64_t bz, bool want_skip,
                  uint32_t cap) {
  for (uint32_t r = 1; r < cap; ++r) {
    for (int64_t z = bz - r; z <= bz + r; ++z)
      for (int64_t y = by - r; y <= by + r; ++y)
        for (int64_t x = bx - r; x <= bx + r; ++x) {
          if (x < 0 || y < 0 || z < 0 || x >= nb[0] || y >= nb[1] || z >= nb[2]) continue;
          const uint8_t f = skip.flags()[x + nb[0] * (y + uint64_t{nb[1]} * z)];
          if (((f & ViewSkip::kSkipBits) != 0) == want_skip) return r;
        }
  }
  return cap;
}

TEST(ViewSkip, RadiiAreTheDistancesToTheOtherKind) {
  std::mt19937 rng(Seed());
  for (int t = 0; t < 12; ++t) {
    const Scene s = RandomScene(rng);
    const MinMaxBlocks blocks(s.vol, 1);
    const EmptySpace empty(blocks, s.map);
    const ViewSkip skip(empty);
    const auto nb = skip.blocks();
    for (uint32_t bz = 0; bz < nb[2]; ++bz)
      for (uint32_t by = 0; by < nb[1]; ++by)
        for (uint32_t bx = 0; bx < nb[0]; ++bx) {
          const uint8_t f = skip.flags()[bx + nb[0] * (by + uint64_t{nb[1]} * bz)];
          const uint32_t r = f & ViewSkip::kSkipBits, keep = f >> ViewSkip::kKeepShift;
          // The + border rule itself: skippable iff the 2 x 2 x 2 blocks
          // from b that exist are empty.
          bool all = true;
          for (uint32_t z = bz; z <= std::min(bz + 1, nb[2] - 1); ++z)
            for (uint32_t y = by; y <= std::min(by + 1, nb[1] - 1); ++y)
              for (uint32_t x = bx; x <= std::min(bx + 1, nb[0] - 1); ++x)
                all = all && empty.Empty(x, y, z);
          ASSERT_EQ(r != 0, all) << "block " << bx << "," << by << "," << bz;
          if (r != 0) {
            ASSERT_EQ(keep, 0u);
            ASSERT_EQ(r, Distance(skip, nb, bx, by, bz, false, ViewSkip::kMaxRadius));
          } else {
            ASSERT_EQ(keep, Distance(skip, nb, bx, by, bz, true, ViewSkip::kMaxKeepRadius));
          }
        }
  }
}

// Along random rays: every sample a leap (a run) claims is one Skip holds
// (does not hold) for, and the leaps are long where the space is: a leap
// of 1 everywhere would pass the first check.
TEST(ViewSkip, LeapsAndRunsClaimOnlyTheirKind) {
  std::mt19937 rng(Seed());
  uint64_t leaps = 0, leapt = 0, runs = 0, run_samples = 0;
  for (int t = 0; t < 30; ++t) {
    const Scene s = RandomScene(rng);
    const MinMaxBlocks blocks(s.vol, 1);
    const EmptySpace empty(blocks, s.map);
    const ViewSkip skip(empty);
    const ViewBasis basis = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                            static_cast<double>(rng() % 180) - 90);
    const ViewGeometry geo(s.vol, basis, BBox::Whole(s.vol));
    const Q16Vec& d = basis.d;
    for (int ray = 0; ray < 200; ++ray) {
      const uint32_t i = rng() % geo.width(), j = rng() % geo.height();
      int64_t k0 = 0, k1 = 0;
      if (!geo.RayRange(i, j, &k0, &k1)) continue;
      for (int64_t k = k0; k <= k1; ++k) {
        const Q16Point p = geo.Point(i, j, k);
        const uint32_t leap = skip.Leap(p, d), run = skip.KeepRun(p, d);
        ASSERT_EQ(leap > 0, skip.Skip(p));
        ASSERT_EQ(run > 0, !skip.Skip(p));
        const uint32_t n = std::max(leap, run);
        for (int64_t q = k; q <= k1 && q < k + n; ++q) {
          ASSERT_EQ(skip.Skip(geo.Point(i, j, q)), leap > 0)
              << basis.ToString() << " pixel " << i << "," << j << " from k " << k
              << " claims " << n << ", wrong at " << q;
        }
        if (leap > 0) {
          ++leaps;
          leapt += std::min<int64_t>(leap, k1 - k + 1);
        } else {
          ++runs;
          run_samples += std::min<int64_t>(run, k1 - k + 1);
        }
      }
    }
  }
  ASSERT_GT(leaps, 1000u);
  ASSERT_GT(runs, 1000u);
  EXPECT_GT(static_cast<double>(leapt) / leaps, 4.0) << "leaps are too short";
  EXPECT_GT(static_cast<double>(run_samples) / runs, 2.0) << "runs are too short";
}

// The estimate before a render, on every ray (stride 1): its counts are
// those of the per-sample rule, ray by ray: the samples inside, and the
// samples from a ray's first kept one to its last (the entry and exit the
// AVX-512 stream clips to), with at least one step a kept sample between.
TEST(ViewSkip, EstimateCountsTheRaysEnds) {
  std::mt19937 rng(Seed());
  uint64_t cut = 0;
  for (int t = 0; t < 12; ++t) {
    const Scene s = RandomScene(rng);
    const MinMaxBlocks blocks(s.vol, 1);
    const EmptySpace empty(blocks, s.map);
    const ViewSkip skip(empty);
    const ViewBasis basis = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                            static_cast<double>(rng() % 180) - 90);
    const ViewGeometry geo(s.vol, basis, BBox::Whole(s.vol));
    const ViewRays rays(s.vol, geo, &skip);
    const uint32_t stride = t % 3 == 0 ? 3 : 1;
    const ViewRays::SkipEstimate e = rays.EstimateSkip(stride);
    uint64_t n = 0, samples = 0, clipped = 0, kept = 0;
    for (uint32_t j = stride / 2; j < geo.height(); j += stride) {
      for (uint32_t i = stride / 2; i < geo.width(); i += stride) {
        int64_t k0 = 0, k1 = 0;
        if (!geo.RayRange(i, j, &k0, &k1)) continue;
        ++n;
        samples += static_cast<uint64_t>(k1 - k0 + 1);
        int64_t first = INT64_MAX, last = INT64_MIN;
        for (int64_t k = k0; k <= k1; ++k) {
          if (skip.Skip(geo.Point(i, j, k))) continue;
          ++kept;
          first = std::min(first, k);
          last = std::max(last, k);
        }
        if (first <= last) clipped += static_cast<uint64_t>(last - first + 1);
      }
    }
    const std::string what = basis.ToString();
    EXPECT_EQ(e.rays, n) << what;
    EXPECT_EQ(e.samples, samples) << what;
    EXPECT_EQ(e.clipped, clipped) << what;
    EXPECT_GE(e.clipped_steps, kept) << what;
    EXPECT_LE(e.clipped_steps, clipped) << what;
    EXPECT_LE(e.clipped_steps, e.steps) << what;
    EXPECT_GE(e.steps, kept) << what;
    cut += samples - clipped;
  }
  EXPECT_GT(cut, 0u) << "no ray had a skippable end";
  // Without skipping there is nothing to estimate.
  const Scene s = RandomScene(rng);
  const ViewGeometry geo(s.vol, BasisFromAngles(30, 20), BBox::Whole(s.vol));
  EXPECT_EQ(ViewRays(s.vol, geo, nullptr).EstimateSkip(1).samples, 0u);
}

// Backwards (-D), as the stream's clipping leaps from a ray's last sample:
// a leap claims only samples Skip holds for.
TEST(ViewSkip, LeapsBackwardsClaimOnlySkippable) {
  std::mt19937 rng(Seed());
  uint64_t leaps = 0;
  for (int t = 0; t < 20; ++t) {
    const Scene s = RandomScene(rng);
    const MinMaxBlocks blocks(s.vol, 1);
    const EmptySpace empty(blocks, s.map);
    const ViewSkip skip(empty);
    const ViewBasis basis = BasisFromAngles(static_cast<double>(rng() % 720) - 360,
                                            static_cast<double>(rng() % 180) - 90);
    const ViewGeometry geo(s.vol, basis, BBox::Whole(s.vol));
    const Q16Vec& d = basis.d;
    const Q16Vec back = {-d[0], -d[1], -d[2]};
    for (int ray = 0; ray < 200; ++ray) {
      const uint32_t i = rng() % geo.width(), j = rng() % geo.height();
      int64_t k0 = 0, k1 = 0;
      if (!geo.RayRange(i, j, &k0, &k1)) continue;
      for (int64_t k = k1; k >= k0; --k) {
        const uint32_t leap = skip.Leap(geo.Point(i, j, k), back);
        ASSERT_EQ(leap > 0, skip.Skip(geo.Point(i, j, k)));
        if (leap > 0) ++leaps;
        for (int64_t q = k; q >= k0 && q > k - static_cast<int64_t>(leap); --q) {
          ASSERT_TRUE(skip.Skip(geo.Point(i, j, q)))
              << basis.ToString() << " pixel " << i << "," << j << " back from k " << k
              << " claims " << leap << ", wrong at " << q;
        }
      }
    }
  }
  ASSERT_GT(leaps, 1000u);
}

}  // namespace
}  // namespace vrc::host
