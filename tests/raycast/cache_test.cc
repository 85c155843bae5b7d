// SPDX-License-Identifier: MIT
// The voxel caches (rtl/raycast/vrc_rc_cache.sv, vrc_rc_cache_nb.sv) on random cell streams:
// every corner equals the volume's voxel, the bursts it reads are exactly
// those of the reference model in the same order (so the RTL's address
// function is host/core/volume_layout.h's), the counters agree, whatever the
// SDRAM port's latency and stalls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <vector>

#include "Vrc_cache.h"
#include "Vrc_cache_nb.h"
#include "Vrc_cache_nb_small.h"
#include "Vrc_cache_small.h"
#include "host/core/volume.h"
#include "host/core/volume_layout.h"
#include "tests/raycast/cache_bench.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

using host::BrickLayout;
using host::Volume;
using test::Cell;

Volume RandomVolume(std::mt19937& rng, uint32_t max_edge) {
  std::uniform_int_distribution<uint32_t> edge(1, max_edge);
  Volume v(edge(rng), edge(rng), edge(rng), 16);
  std::uniform_int_distribution<uint32_t> val(0, 65535);
  for (uint32_t z = 0; z < v.nz(); ++z)
    for (uint32_t y = 0; y < v.ny(); ++y)
      for (uint32_t x = 0; x < v.nx(); ++x) v.at(x, y, z) = static_cast<uint16_t>(val(rng));
  return v;
}

// Half uniform cells, half a random walk (the locality of a ray), every
// floor corner inside the volume, the far faces (the clamped corners)
// included.
std::vector<Cell> RandomCells(std::mt19937& rng, const Volume& v, size_t n) {
  std::vector<Cell> cells;
  Cell c;
  for (size_t i = 0; i < n; ++i) {
    if ((i / 64) % 2 == 0) {
      c = {static_cast<uint32_t>(rng() % v.nx()), static_cast<uint32_t>(rng() % v.ny()),
           static_cast<uint32_t>(rng() % v.nz())};
    } else {
      const auto step = [&rng](uint32_t a, uint32_t n_a) {
        const int d = static_cast<int>(rng() % 3) - 1;
        const int64_t b = static_cast<int64_t>(a) + d;
        return static_cast<uint32_t>(std::clamp<int64_t>(b, 0, n_a - 1));
      };
      c = {step(c.x, v.nx()), step(c.y, v.ny()), step(c.z, v.nz())};
    }
    cells.push_back(c);
  }
  return cells;
}

template <typename M>
void RandomStreams(int lx, uint32_t max_edge, int rounds) {
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  for (int round = 0; round < rounds; ++round) {
    const Volume vol = RandomVolume(rng, max_edge);
    const uint64_t base = 8 * (rng() % 4096);
    const BrickLayout layout = host::MakeBrickLayout(vol.dims(), base);
    const std::vector<Cell> cells = RandomCells(rng, vol, 3000);
    test::PortTiming t;
    t.latency = 1 + rng() % 20;
    t.req_stall = (rng() % 4) * 0.2;
    t.rd_gap = (rng() % 4) * 0.2;
    t.out_stall = (rng() % 3) * 0.3;
    t.in_gap = (rng() % 3) * 0.3;
    SCOPED_TRACE(testing::Message() << "round " << round << ": " << vol.nx() << "x" << vol.ny()
                                    << "x" << vol.nz() << " at " << base << ", latency "
                                    << t.latency << ", stalls " << t.req_stall << " "
                                    << t.rd_gap << " " << t.out_stall << " " << t.in_gap);
    test::Dut<M> dut;
    test::ResetCache(*dut.m);
    const test::BenchResult r = test::RunCache(*dut.m, vol, layout, cells, t, rng);
    test::CacheModel model(layout, lx, lx, lx);
    std::vector<uint32_t> want;
    for (const Cell& c : cells) model.Access(c, &want);
    ASSERT_EQ(r.requests, want);
    EXPECT_EQ(r.hits, model.hits());
    EXPECT_EQ(r.misses, model.misses());
    EXPECT_EQ(r.bursts, model.bursts());
    EXPECT_EQ(r.hits + r.misses, cells.size());
    EXPECT_GT(r.misses, 0u);
    EXPECT_FALSE(r.err);
    if (testing::Test::HasFailure()) return;
  }
}

TEST(VoxelCache, RandomStreamsGiveTheVolumesVoxels) {
  RandomStreams<Vrc_cache>(3, 40, 12);
}

// 64 lines: a 20^3 volume has 1000 bricks, so lines are evicted and read
// again all the time.
TEST(VoxelCache, SmallCacheUnderConflicts) {
  RandomStreams<Vrc_cache_small>(2, 20, 12);
}

// The non-blocking cache (vrc_rc_cache_nb.sv, the wired core's): the same
// bursts in the same order, the same counters, every corner the volume's,
// with cells waiting on their bursts while later ones are looked up.
TEST(VoxelCacheNb, RandomStreamsGiveTheVolumesVoxels) {
  RandomStreams<Vrc_cache_nb>(3, 40, 12);
}
TEST(VoxelCacheNb, SmallCacheUnderConflicts) {
  RandomStreams<Vrc_cache_nb_small>(2, 20, 12);
}

// The largest volumes: 256^3 fills the SDRAM from word 0, and 511 voxels
// (the largest coordinate) on x; the bursts are the model's, the corners
// the volume's.
template <typename M>
void LargeVolumes() {
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  struct Case {
    uint32_t nx, ny, nz;
    uint64_t base;
  };
  for (const Case& k : {Case{256, 256, 256, 0}, Case{511, 300, 100, 8 * 4321}}) {
    Volume vol(k.nx, k.ny, k.nz, 16);
    uint16_t* d = vol.data();
    for (uint64_t i = 0; i < vol.size(); ++i) d[i] = static_cast<uint16_t>(rng());
    const BrickLayout layout = host::MakeBrickLayout(vol.dims(), k.base);
    const std::vector<Cell> cells = RandomCells(rng, vol, 2000);
    test::Dut<M> dut;
    test::ResetCache(*dut.m);
    test::PortTiming t;
    const test::BenchResult r = test::RunCache(*dut.m, vol, layout, cells, t, rng);
    test::CacheModel model(layout, 3, 3, 3);
    std::vector<uint32_t> want;
    for (const Cell& c : cells) model.Access(c, &want);
    EXPECT_EQ(r.requests, want) << k.nx << "x" << k.ny << "x" << k.nz;
    // The top eighth of the SDRAM reached (the high address bits exercised).
    EXPECT_GE(*std::max_element(want.begin(), want.end()), host::kSdramWords * 7 / 8);
    EXPECT_FALSE(r.err);
  }
}
TEST(VoxelCache, LargeVolumesAddressTheWholeSdram) { LargeVolumes<Vrc_cache>(); }
TEST(VoxelCacheNb, LargeVolumesAddressTheWholeSdram) { LargeVolumes<Vrc_cache_nb>(); }

// The extreme legal shapes, each at the highest base that holds it (the
// volume ends at the SDRAM's last word): 512 voxels (coordinate 511, the
// ports' widest) along each axis in turn, and 254 (127 bricks) on two; so
// the dims', the base's and the coordinates' top bits and every tag bit are
// set. The bursts are the model's, the corners the volume's.
template <typename M>
void ExtremeShapes(int lx) {
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  struct Shape {
    uint32_t nx, ny, nz;
  };
  for (const Shape& k : {Shape{512, 6, 6}, Shape{6, 512, 6}, Shape{6, 6, 512},
                         Shape{254, 254, 6}, Shape{6, 254, 254}}) {
    Volume vol(k.nx, k.ny, k.nz, 16);
    uint16_t* d = vol.data();
    for (uint64_t i = 0; i < vol.size(); ++i) d[i] = static_cast<uint16_t>(rng());
    const uint64_t words = host::MakeBrickLayout(vol.dims(), 0).words();
    const BrickLayout layout = host::MakeBrickLayout(vol.dims(), host::kSdramWords - words);
    // The far corner first (x0 = 511 where the axis has 512 voxels, each
    // corner clamped), then random cells.
    std::vector<Cell> cells = {Cell{k.nx - 1, k.ny - 1, k.nz - 1}};
    for (const Cell& c : RandomCells(rng, vol, 1000)) cells.push_back(c);
    test::Dut<M> dut;
    test::ResetCache(*dut.m);
    test::PortTiming t;
    const test::BenchResult r = test::RunCache(*dut.m, vol, layout, cells, t, rng);
    test::CacheModel model(layout, lx, lx, lx);
    std::vector<uint32_t> want;
    for (const Cell& c : cells) model.Access(c, &want);
    EXPECT_EQ(r.requests, want) << k.nx << "x" << k.ny << "x" << k.nz;
    EXPECT_EQ(r.hits, model.hits());
    EXPECT_EQ(r.misses, model.misses());
    EXPECT_FALSE(r.err);
  }
}
TEST(VoxelCache, ExtremeShapesAtTheTopOfTheSdram) { ExtremeShapes<Vrc_cache>(3); }
TEST(VoxelCache, SmallCacheExtremeShapes) { ExtremeShapes<Vrc_cache_small>(2); }
TEST(VoxelCacheNb, ExtremeShapesAtTheTopOfTheSdram) { ExtremeShapes<Vrc_cache_nb>(3); }
TEST(VoxelCacheNb, SmallCacheExtremeShapes) { ExtremeShapes<Vrc_cache_nb_small>(2); }

// The counters count past 2^B (B = $VRC_CACHE_COUNTER_BITS, 10 unless set;
// make coverage's raycast_cache harness sets more, so that their high bits
// toggle): 2^B + 1 cells of one brick (a miss, then hits), then 2^B cells
// alternating between two bricks that share a line of the 64-line cache
// (bricks 0 and 4 on x: each a miss and one burst). Every corner is
// checked; the counters must equal the model's.
template <typename M>
void CountersPastBit() {
  const char* env = std::getenv("VRC_CACHE_COUNTER_BITS");
  const long bits = env != nullptr ? std::strtol(env, nullptr, 10) : 10;
  ASSERT_TRUE(bits >= 1 && bits <= 24) << "VRC_CACHE_COUNTER_BITS " << env << ": not 1 .. 24";
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  Volume vol(10, 2, 2, 16);
  uint16_t* d = vol.data();
  for (uint64_t i = 0; i < vol.size(); ++i) d[i] = static_cast<uint16_t>(rng());
  const BrickLayout layout = host::MakeBrickLayout(vol.dims(), 8 * 1234);
  const size_t n = size_t{1} << bits;
  std::vector<Cell> cells(n + 1, Cell{0, 0, 0});
  for (size_t i = 0; i < n; ++i) cells.push_back(Cell{i % 2 ? 0u : 8u, 0, 0});
  test::Dut<M> dut;
  test::ResetCache(*dut.m);
  test::PortTiming t;
  t.latency = 1;
  const test::BenchResult r = test::RunCache(*dut.m, vol, layout, cells, t, rng);
  test::CacheModel model(layout, 2, 2, 2);
  std::vector<uint32_t> want;
  for (const Cell& c : cells) model.Access(c, &want);
  ASSERT_EQ(r.requests, want);
  EXPECT_EQ(model.hits(), n);  // the first cell misses, then every cell of the second stream
  EXPECT_EQ(model.misses(), n + 1);
  EXPECT_EQ(r.hits, model.hits());
  EXPECT_EQ(r.misses, model.misses());
  EXPECT_EQ(r.bursts, model.bursts());
  EXPECT_FALSE(r.err);
}
TEST(VoxelCache, CountersCountPastTheirLowBits) { CountersPastBit<Vrc_cache_small>(); }
TEST(VoxelCacheNb, CountersCountPastTheirLowBits) { CountersPastBit<Vrc_cache_nb_small>(); }

// The counters clear on cnt_clear_i, a warm cache hits what a cold one
// missed, and flush_i makes it cold again.
template <typename M>
void CountersAndFlush() {
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  const Volume vol = RandomVolume(rng, 12);
  const BrickLayout layout = host::MakeBrickLayout(vol.dims(), 64);
  const std::vector<Cell> cells = RandomCells(rng, vol, 500);
  test::Dut<M> dut;
  test::ResetCache(*dut.m);
  test::PortTiming t;
  const test::BenchResult cold = test::RunCache(*dut.m, vol, layout, cells, t, rng);
  ASSERT_GT(cold.misses, 0u);
  dut.m->cnt_clear_i = 1;
  dut.Tick();
  dut.m->cnt_clear_i = 0;
  dut.Settle();
  EXPECT_EQ(dut.m->cnt_hits_o, 0u);
  EXPECT_EQ(dut.m->cnt_misses_o, 0u);
  EXPECT_EQ(dut.m->cnt_bursts_o, 0u);
  // A 12^3 volume is 216 bricks: all of them stay in 512 lines.
  const test::BenchResult warm = test::RunCache(*dut.m, vol, layout, cells, t, rng);
  EXPECT_EQ(warm.misses, 0u);
  EXPECT_EQ(warm.bursts, 0u);
  EXPECT_EQ(warm.hits, cells.size());
  dut.m->cnt_clear_i = 1;
  dut.m->flush_i = 1;
  dut.Tick();
  dut.m->cnt_clear_i = 0;
  dut.m->flush_i = 0;
  for (int i = 0; i < 100 && !dut.m->in_ready_o; ++i) dut.Tick();
  const test::BenchResult again = test::RunCache(*dut.m, vol, layout, cells, t, rng);
  EXPECT_EQ(again.requests, cold.requests);
  EXPECT_EQ(again.misses, cold.misses);
  EXPECT_EQ(again.hits, cold.hits);
}
TEST(VoxelCache, CountersClearAndFlushEmpties) { CountersAndFlush<Vrc_cache>(); }
TEST(VoxelCacheNb, CountersClearAndFlushEmpties) { CountersAndFlush<Vrc_cache_nb>(); }

// A burst nobody asked for, and a cell outside the configured dims, raise
// the sticky error.
template <typename M>
void ProtocolErrors() {
  {
    test::Dut<M> dut;
    test::ResetCache(*dut.m);
    dut.m->cfg_nx_i = dut.m->cfg_ny_i = dut.m->cfg_nz_i = 8;
    dut.Tick();
    EXPECT_EQ(dut.m->err_o, 0u);
    dut.m->rd_valid_i = 1;
    dut.m->rd_tag_i = 15;  // whatever its tag (the controller's are 0 .. 7)
    dut.Tick();
    dut.m->rd_valid_i = 0;
    dut.Tick();
    EXPECT_EQ(dut.m->err_o, 1u);
  }
  for (const uint32_t x0 : {7u, 8u}) {  // the last voxel, and one beyond
    test::Dut<M> dut;
    test::ResetCache(*dut.m);
    dut.m->cfg_nx_i = dut.m->cfg_ny_i = dut.m->cfg_nz_i = 8;
    dut.m->in_valid_i = 1;
    dut.m->in_x0_i = x0;
    dut.Settle();
    ASSERT_EQ(dut.m->in_ready_o, 1u);
    dut.Tick();
    EXPECT_EQ(dut.m->err_o, x0 == 8 ? 1u : 0u) << "x0 " << x0;
  }
}
TEST(VoxelCache, ProtocolErrorsAreFlagged) { ProtocolErrors<Vrc_cache>(); }
TEST(VoxelCacheNb, ProtocolErrorsAreFlagged) { ProtocolErrors<Vrc_cache_nb>(); }

}  // namespace
}  // namespace vrc
