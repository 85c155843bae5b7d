// SPDX-License-Identifier: MIT
// What the voxel cache's tests share: the reference model of its organisation
// (host/core/voxel_cache.h: which cells hit, which bursts a miss reads, in the
// order the RTL asks for them), a behavioural model of the SDRAM controller's client port (in-order
// returns after a configurable latency, random stalls of the request and
// return handshakes), and the bench that runs a Verilated vrc_rc_cache on a
// stream of cells and checks every corner against the volume itself.
#ifndef VRC_TESTS_RAYCAST_CACHE_BENCH_H_
#define VRC_TESTS_RAYCAST_CACHE_BENCH_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "host/core/volume.h"
#include "host/core/volume_layout.h"
#include "host/core/voxel_cache.h"

namespace vrc::test {

// The cache's organisation in C++ (host/core/voxel_cache.h).
using Cell = host::CacheCell;
using CacheModel = host::VoxelCacheModel;

// Reads a burst's count of SDRAM reads per voxel: every voxel of a brick is
// read as often as its brick's burst.
struct ReadCount {
  std::unordered_map<uint32_t, uint32_t> per_burst;
  void Add(uint32_t addr) { ++per_burst[addr]; }
  uint32_t max() const {
    uint32_t m = 0;
    for (const auto& kv : per_burst) m = std::max(m, kv.second);
    return m;
  }
  uint64_t total() const {
    uint64_t t = 0;
    for (const auto& kv : per_burst) t += kv.second;
    return t;
  }
  // Mean reads of the bricks read at all.
  double mean() const {
    return per_burst.empty() ? 0.0 : static_cast<double>(total()) / per_burst.size();
  }
};

// The client port's timing.
struct PortTiming {
  uint32_t latency = 6;       // clocks from an accepted request to its data
  double req_stall = 0.0;     // chance a clock that req_ready is low
  double rd_gap = 0.0;        // chance a clock that a due return waits
  double out_stall = 0.0;     // chance a clock that out_ready is low
  double in_gap = 0.0;        // chance a clock that no cell is offered
};

struct BenchResult {
  uint64_t cycles = 0;
  uint64_t hits = 0, misses = 0, bursts = 0;  // the RTL's counters
  bool err = false;
  std::vector<uint32_t> requests;             // burst addresses, in order
  ReadCount reads;
};

// Cell i's payload: i times an odd constant, modulo 2^24 (PayloadWidth):
// one to one, so that the order is checked, and every bit of the payload
// port set and cleared by a few cells.
inline uint32_t CellPayload(size_t i) {
  return static_cast<uint32_t>(i * 0x9e3779b1u) & 0xffffffu;
}

// Runs `cells` through a Verilated vrc_rc_cache (model M) holding `vol` at
// `layout`, checking each output's eight corners against vol (clamped as the
// contract's x1 = min(x0 + 1, N - 1)) and its payload (CellPayload of the
// cell's index) in order. Stops at the first wrong output (a gtest failure).
template <typename M>
BenchResult RunCache(M& m, const host::Volume& vol, const host::BrickLayout& layout,
                     const std::vector<Cell>& cells, const PortTiming& t, std::mt19937& rng,
                     uint64_t max_cycles = 0) {
  const std::vector<uint16_t> image = host::PackBricks(vol, layout);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  BenchResult r;
  struct Pending {
    uint64_t due;
    uint32_t addr, tag;
  };
  std::deque<Pending> inflight;
  size_t next_in = 0, next_out = 0;
  bool failed = false;
  if (max_cycles == 0) max_cycles = 200 * cells.size() + 10000;
  m.cfg_nx_i = vol.nx();
  m.cfg_ny_i = vol.ny();
  m.cfg_nz_i = vol.nz();
  m.cfg_base_i = layout.base;
  const auto tick = [&m]() {
    m.clk_i = 1;
    m.eval();
    m.clk_i = 0;
    m.eval();
  };
  const auto corner = [&vol](const Cell& c, int n) {
    const uint32_t x = std::min(c.x + (n & 1), vol.nx() - 1);
    const uint32_t y = std::min(c.y + ((n >> 1) & 1), vol.ny() - 1);
    const uint32_t z = std::min(c.z + (n >> 2), vol.nz() - 1);
    return vol.at(x, y, z);
  };
  for (; r.cycles < max_cycles && next_out < cells.size() && !failed; ++r.cycles) {
    const bool offer = next_in < cells.size() && u01(rng) >= t.in_gap;
    m.in_valid_i = offer;
    if (offer) {
      m.in_x0_i = cells[next_in].x;
      m.in_y0_i = cells[next_in].y;
      m.in_z0_i = cells[next_in].z;
      m.in_payload_i = CellPayload(next_in);
    }
    m.out_ready_i = u01(rng) >= t.out_stall;
    m.req_ready_i = u01(rng) >= t.req_stall;
    const bool ret = !inflight.empty() && inflight.front().due <= r.cycles && u01(rng) >= t.rd_gap;
    m.rd_valid_i = ret;
    if (ret) {
      const Pending& p = inflight.front();
      m.rd_tag_i = p.tag;
      for (int w = 0; w < 4; ++w) {
        uint32_t v = 0;
        for (int h = 0; h < 2; ++h) {
          const uint64_t a = uint64_t{p.addr} + 2 * w + h;
          const uint16_t word =
              a >= layout.base && a - layout.base < image.size() ? image[a - layout.base] : 0xdead;
          v |= uint32_t{word} << (16 * h);
        }
        m.rd_data_i[w] = v;
      }
    }
    m.eval();
    if (offer && m.in_ready_o) ++next_in;
    if (m.out_valid_o && m.out_ready_i) {
      const Cell& c = cells[next_out];
      EXPECT_EQ(m.out_payload_o, CellPayload(next_out)) << "output " << next_out;
      for (int n = 0; n < 8; ++n) {
        const uint32_t got = (m.out_vox_o[n / 2] >> (16 * (n % 2))) & 0xffff;
        if (got != corner(c, n)) {
          ADD_FAILURE() << "cell " << next_out << " (" << c.x << "," << c.y << "," << c.z
                        << ") corner " << n << ": " << got << ", the volume holds "
                        << corner(c, n);
          failed = true;
          break;
        }
      }
      ++next_out;
    }
    if (m.req_valid_o && m.req_ready_i) {
      EXPECT_EQ(m.req_write_o, 0u);
      EXPECT_EQ(m.req_addr_o % 8, 0u);
      const uint32_t a = m.req_addr_o;
      EXPECT_TRUE(a >= layout.base && a - layout.base < layout.words())
          << "burst " << a << " outside the volume";
      inflight.push_back({r.cycles + t.latency, a, static_cast<uint32_t>(m.req_tag_o)});
      r.requests.push_back(a);
      r.reads.Add(a);
    }
    if (ret) inflight.pop_front();
    tick();
  }
  EXPECT_EQ(next_out, cells.size()) << "the cache stopped after " << r.cycles << " clocks";
  m.in_valid_i = 0;
  m.rd_valid_i = 0;
  m.eval();
  r.hits = m.cnt_hits_o;
  r.misses = m.cnt_misses_o;
  r.bursts = m.cnt_bursts_o;
  r.err = m.err_o;
  return r;
}

// Resets the model and waits out the flush of its tags.
template <typename M>
void ResetCache(M& m) {
  m.clk_i = 0;
  m.rst_ni = 0;
  m.flush_i = 0;
  m.cnt_clear_i = 0;
  m.in_valid_i = 0;
  m.out_ready_i = 0;
  m.req_ready_i = 0;
  m.rd_valid_i = 0;
  m.eval();
  m.rst_ni = 1;
  m.eval();
  for (int i = 0; i < 200 && !m.in_ready_o; ++i) {
    m.clk_i = 1;
    m.eval();
    m.clk_i = 0;
    m.eval();
  }
}

}  // namespace vrc::test

#endif  // VRC_TESTS_RAYCAST_CACHE_BENCH_H_
