// SPDX-License-Identifier: MIT
// The voxel cache's RTL (Vrc_cache) behind the SDRAM controller's timing
// model (sim/sdram/sdram_ctrl_model.h) as its port, against the clocks the
// board's SystemC model (sim/systemc/sc_raycast.cc) charges a pipeline: a
// hit one clock, a miss from its look-up to the clock after the look-up
// again, its bursts asked for back to back from the clock after. The same
// stream of cells (tiles of 8 x 8 rays of a random view) through both.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "Vrc_cache.h"
#include "host/core/view.h"
#include "host/core/volume.h"
#include "host/core/volume_layout.h"
#include "sim/sdram/sdram_ctrl_model.h"
#include "sim/systemc/sc_raycast.h"
#include "tests/raycast/cache_bench.h"
#include "tests/raycast/ray_orders.h"
#include "tests/rtl/rtl_test_util.h"

namespace vrc {
namespace {

using test::Cell;

sim::SdramCtrlConfig Port() {
  sim::SdramCtrlConfig c;
  c.timing.tck_ns = 10;
  c.refresh_ns = 1e9;  // no refresh: the two runs start at different edges
  return c;
}

// The RTL: every cell offered back to back, the output always taken;
// returns the clocks from the first cell taken to the last cell out.
uint64_t RtlClocks(Vrc_cache& m, const host::Volume& vol, const host::BrickLayout& layout,
                   const std::vector<Cell>& cells) {
  sim::SdramCtrlModel ctrl(Port());
  m.cfg_nx_i = vol.nx();
  m.cfg_ny_i = vol.ny();
  m.cfg_nz_i = vol.nz();
  m.cfg_base_i = layout.base;
  struct Due {
    int64_t at;
    uint32_t tag;
  };
  std::vector<Due> due;
  size_t next_due = 0, next_in = 0, out = 0;
  int64_t take = -1, first = -1, last = 0;
  for (int64_t c = 0; out < cells.size() && c < 40 * static_cast<int64_t>(cells.size()) + 1000;
       ++c) {
    m.in_valid_i = next_in < cells.size();
    if (next_in < cells.size()) {
      m.in_x0_i = cells[next_in].x;
      m.in_y0_i = cells[next_in].y;
      m.in_z0_i = cells[next_in].z;
    }
    m.out_ready_i = 1;
    m.req_ready_i = 0;
    m.rd_valid_i = next_due < due.size() && due[next_due].at == c;
    if (m.rd_valid_i) m.rd_tag_i = due[next_due].tag;
    m.eval();
    // A request seen this clock is taken at the edge the controller takes it.
    if (m.req_valid_o && take < 0) {
      int64_t data = 0;
      take = ctrl.Request(c, false, m.req_addr_o, &data);
      due.push_back({data + 1, static_cast<uint32_t>(m.req_tag_o)});
    }
    if (m.req_valid_o && take == c) {
      m.req_ready_i = 1;
      m.eval();
      take = -1;
    }
    if (m.in_valid_i && m.in_ready_o) {
      if (first < 0) first = c;
      ++next_in;
    }
    if (m.out_valid_o) {
      ++out;
      last = c;
    }
    if (m.rd_valid_i) ++next_due;
    m.clk_i = 1;
    m.eval();
    m.clk_i = 0;
    m.eval();
  }
  EXPECT_EQ(out, cells.size());
  return static_cast<uint64_t>(last - first);
}

// The SystemC model's charge for the same cells (its Pipeline loop: a hit a
// clock, a miss ServeCacheMiss).
uint64_t ModelClocks(const host::BrickLayout& layout, const std::vector<Cell>& cells) {
  sim::SdramCtrlModel ctrl(Port());
  host::VoxelCacheModel cache(layout, 3, 3, 3);
  std::vector<uint32_t> fetched;
  int64_t t = 0;
  for (const Cell& c : cells) {
    fetched.clear();
    if (cache.Access(c, &fetched)) {
      ++t;
      continue;
    }
    t = sim::ServeCacheMiss(ctrl, t, fetched.data(), static_cast<int>(fetched.size()));
  }
  return static_cast<uint64_t>(t);
}

TEST(VoxelCacheTiming, TheBoardModelChargesWhatTheRtlTakes) {
  std::mt19937 rng(static_cast<uint32_t>(test::TestSeed()));
  host::Volume vol(40, 36, 44, 16);
  const host::BrickLayout layout = host::MakeBrickLayout(vol.dims(), 0);
  for (int view = 0; view < 3; ++view) {
    const host::ViewBasis basis =
        host::BasisFromAngles(static_cast<double>(rng() % 360), static_cast<double>(rng() % 120) - 60);
    const host::ViewGeometry geo(vol, basis, host::BBox::Whole(vol));
    const std::vector<Cell> cells = test::TileCells(geo, nullptr, 8);
    test::Dut<Vrc_cache> dut;
    test::ResetCache(*dut.m);
    const uint64_t rtl = RtlClocks(*dut.m, vol, layout, cells);
    const uint64_t model = ModelClocks(layout, cells);
    std::printf("view %d: %zu cells, RTL %llu clocks, the board model %llu\n", view, cells.size(),
                static_cast<unsigned long long>(rtl), static_cast<unsigned long long>(model));
    EXPECT_EQ(model, rtl) << "view " << view;
  }
}

}  // namespace
}  // namespace vrc
