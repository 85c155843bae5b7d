// SPDX-License-Identifier: MIT
// The volume's layout in board SDRAM and the occupancy map
// (host/core/volume_layout.h), and the RTL occupancy map
// (rtl/raycast/vrc_rc_cache_occ.sv) answering as the software's skipping.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "Vrc_cache_occ.h"
#include "host/core/empty_space.h"
#include "host/core/error.h"
#include "host/core/map_table.h"
#include "host/core/view_rays.h"
#include "host/core/volume.h"
#include "host/core/volume_layout.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

using host::BrickLayout;
using host::Volume;

Volume RandomVolume(std::mt19937& rng, uint32_t nx, uint32_t ny, uint32_t nz,
                    uint32_t max_value) {
  Volume v(nx, ny, nz, 16);
  std::uniform_int_distribution<uint32_t> val(0, max_value);
  for (uint32_t z = 0; z < v.nz(); ++z)
    for (uint32_t y = 0; y < v.ny(); ++y)
      for (uint32_t x = 0; x < v.nx(); ++x) v.at(x, y, z) = static_cast<uint16_t>(val(rng));
  return v;
}
Volume RandomVolume(std::mt19937& rng, uint32_t max_edge, uint32_t max_value) {
  std::uniform_int_distribution<uint32_t> edge(1, max_edge);
  const uint32_t nx = edge(rng), ny = edge(rng), nz = edge(rng);
  return RandomVolume(rng, nx, ny, nz, max_value);
}

// Every voxel has its own word, inside the volume's span; a brick's eight
// voxels fill one aligned burst; the packed image holds each voxel there.
TEST(VolumeLayout, BricksAreBurstsAndEveryVoxelItsOwnWord) {
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  for (int round = 0; round < 20; ++round) {
    const Volume vol = RandomVolume(rng, 17, 65535);
    const uint64_t base = 8 * (rng() % 100000);
    const BrickLayout l = host::MakeBrickLayout(vol.dims(), base);
    EXPECT_EQ(l.words(), 8ull * ((vol.nx() + 1) / 2) * ((vol.ny() + 1) / 2) *
                             ((vol.nz() + 1) / 2));
    const std::vector<uint16_t> image = host::PackBricks(vol, l);
    ASSERT_EQ(image.size(), l.words());
    std::set<uint32_t> seen;
    for (uint32_t z = 0; z < vol.nz(); ++z) {
      for (uint32_t y = 0; y < vol.ny(); ++y) {
        for (uint32_t x = 0; x < vol.nx(); ++x) {
          const uint32_t a = l.WordAddress(x, y, z);
          ASSERT_GE(a, base);
          ASSERT_LT(a - base, l.words());
          EXPECT_TRUE(seen.insert(a).second) << x << "," << y << "," << z;
          EXPECT_EQ(a / 8, l.WordAddress(x & ~1u, y & ~1u, z & ~1u) / 8);
          EXPECT_EQ(a % 8, (x & 1) + 2 * (y & 1) + 4 * (z & 1));
          EXPECT_EQ(image[a - base], vol.at(x, y, z));
        }
      }
    }
    // Brick (bx, by, bz) follows x fastest, 8 words a brick.
    EXPECT_EQ(l.BrickAddress(1, 0, 0), base + 8);
    EXPECT_EQ(l.BrickAddress(0, 1, 0), base + 8 * ((vol.nx() + 1) / 2));
    EXPECT_EQ(l.BrickAddress(0, 0, 1), base + 8 * ((vol.nx() + 1) / 2) * ((vol.ny() + 1) / 2));
  }
}

// A cell's eight corners (clamped at the far faces) come from 2 bursts on
// each axis where x0 is odd and not the last voxel, 1 on the others.
TEST(VolumeLayout, ACellReadsOneToEightBursts) {
  const Volume vol(9, 6, 5, 16);
  const BrickLayout l = host::MakeBrickLayout(vol.dims(), 0);
  for (uint32_t z = 0; z < 5; ++z) {
    for (uint32_t y = 0; y < 6; ++y) {
      for (uint32_t x = 0; x < 9; ++x) {
        std::set<uint32_t> bursts;
        for (int n = 0; n < 8; ++n) {
          bursts.insert(l.WordAddress(std::min(x + (n & 1), 8u), std::min(y + ((n >> 1) & 1), 5u),
                                      std::min(z + (n >> 2), 4u)) / 8);
        }
        const size_t want = ((x & 1) && x < 8 ? 2 : 1) * ((y & 1) && y < 5 ? 2 : 1) *
                            ((z & 1) && z < 4 ? 2 : 1);
        EXPECT_EQ(bursts.size(), want) << x << "," << y << "," << z;
      }
    }
  }
}

// The SDRAM's 2^24 words hold 256^3 from word 0 and no more; the base is
// a burst's.
TEST(VolumeLayout, SizeAndBaseChecked) {
  EXPECT_EQ(host::MakeBrickLayout({256, 256, 256}, 0).words(), host::kSdramWords);
  EXPECT_EQ(host::MakeBrickLayout({255, 255, 255}, 0).words(), host::kSdramWords);
  EXPECT_THROW(host::MakeBrickLayout({256, 256, 256}, 8), host::UsageError);
  EXPECT_THROW(host::MakeBrickLayout({257, 256, 256}, 0), host::UsageError);
  EXPECT_THROW(host::MakeBrickLayout({8, 8, 8}, host::kSdramWords), host::UsageError);
  try {
    host::MakeBrickLayout({8, 8, 8}, 12, "--sdram-base");
    ADD_FAILURE() << "a base of 12 taken";
  } catch (const host::UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "--sdram-base 12: not a multiple of 8 words (one burst)");
  }
}

// A map that makes values below `cut` transparent (the gray ramp above).
host::MapTable CutMap(uint32_t cut) {
  host::MapTable m = host::PresetMap("gray", 16);
  for (uint32_t v = 0; v < std::min(cut, m.size()); ++v) {
    m.set_entry(v, host::WithComponent(m.entry(v), host::MapComponent::kA, 0));
  }
  return m;
}

// The occupancy map answers every floor corner as ViewSkip::Skip does for
// every point in that cell, on random volumes and maps; the RTL map, loaded
// with the same words, answers the same.
TEST(OccupancyMap, EqualsTheSoftwaresSkip) {
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  test::Dut<Vrc_cache_occ> dut;
  uint64_t skipped = 0, kept = 0;
  for (int round = 0; round < 13; ++round) {
    // Mostly low values with a few bright blobs, so that both answers occur;
    // the last round as wide as the map reaches (16 blocks on x: every bit
    // of its words).
    Volume vol = round < 12 ? RandomVolume(rng, 70, 900) : RandomVolume(rng, 128, 9, 9, 900);
    for (int b = 0; b < 3; ++b) {
      const uint32_t cx = rng() % vol.nx(), cy = rng() % vol.ny(), cz = rng() % vol.nz();
      for (uint32_t z = cz; z < std::min(cz + 4, vol.nz()); ++z)
        for (uint32_t y = cy; y < std::min(cy + 4, vol.ny()); ++y)
          for (uint32_t x = cx; x < std::min(cx + 4, vol.nx()); ++x) vol.at(x, y, z) = 40000;
    }
    const host::MinMaxBlocks blocks(vol, 1);
    const host::EmptySpace empty(blocks, CutMap(round % 3 == 0 ? 950 : 1000 + rng() % 30000));
    const host::ViewSkip skip(empty);
    const std::vector<uint16_t> words = host::OccupancyWords(skip, 4);
    ASSERT_EQ(words.size(), 256u);
    for (uint32_t w = 0; w < words.size(); ++w) {
      dut.m->wr_valid_i = 1;
      dut.m->wr_addr_i = w;
      dut.m->wr_data_i = words[w];
      dut.Tick();
    }
    dut.m->wr_valid_i = 0;
    for (uint32_t z = 0; z < vol.nz(); ++z) {
      for (uint32_t y = 0; y < vol.ny(); ++y) {
        for (uint32_t x = 0; x < vol.nx(); ++x) {
          const auto frac = [&rng](bool inner) { return inner ? static_cast<int64_t>(rng() & 0xffff) : int64_t{0}; };
          const host::Q16Point p = {(int64_t{x} << 16) + frac(x + 1 < vol.nx()),
                                    (int64_t{y} << 16) + frac(y + 1 < vol.ny()),
                                    (int64_t{z} << 16) + frac(z + 1 < vol.nz())};
          const bool want = skip.Skip(p);
          ASSERT_EQ(host::OccupancySkip(words, 4, x, y, z), want) << x << "," << y << "," << z;
          dut.m->q_valid_i = 1;
          dut.m->q_x0_i = x;
          dut.m->q_y0_i = y;
          dut.m->q_z0_i = z;
          dut.Tick();
          ASSERT_EQ(dut.m->skip_valid_o, 1u);
          ASSERT_EQ(dut.m->skip_o, want ? 1u : 0u) << "RTL " << x << "," << y << "," << z;
          ++(want ? skipped : kept);
          if (round == 12) {
            // Beyond the map's reach (2^OB blocks = 128 voxels an axis) the
            // coordinates alias: the core queries every cell, also of wider
            // volumes whose skipping is off, and ignores the answer there.
            // So bits 7 and 8 of x0, y0, z0 take no part: + 128, 256 or 384.
            dut.m->q_x0_i = x + 128 * (1 + (x + y + z) % 3);
            dut.m->q_y0_i = y + 128 * (1 + (x + 2 * y + z) % 3);
            dut.m->q_z0_i = z + 128 * (1 + (2 * x + y + z) % 3);
            dut.Tick();
            ASSERT_EQ(dut.m->skip_o, want ? 1u : 0u) << "RTL, aliased " << x << "," << y << "," << z;
          }
        }
      }
    }
  }
  EXPECT_GT(skipped, 1000u);
  EXPECT_GT(kept, 1000u);
  // 17 blocks of 8 on an axis do not fit 2^4.
  const Volume big(17 * 8, 8, 8, 16);
  const host::MinMaxBlocks bb(big, 1);
  const host::EmptySpace be(bb, CutMap(1));
  EXPECT_THROW(host::OccupancyWords(host::ViewSkip(be), 4), host::UsageError);
}

}  // namespace
}  // namespace vrc
