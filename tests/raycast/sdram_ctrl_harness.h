// SPDX-License-Identifier: MIT
// The SDRAM controller (rtl/raycast/vrc_rc_sdram.sv, Verilated) against the
// chip model with its checker, a shadow memory of what must be in the chip,
// and the traffic the tests and the bandwidth figures use.
#ifndef VRC_TESTS_RAYCAST_SDRAM_CTRL_HARNESS_H_
#define VRC_TESTS_RAYCAST_SDRAM_CTRL_HARNESS_H_

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "sim/sdram/sdram.h"
#include "sim/sdram/sdram_pins.h"
#include "tests/rtl/rtl_test_util.h"
#include "verilated.h"

namespace vrc::test {

using Line = std::array<uint16_t, 8>;

struct SdramRequest {
  bool write = false;
  uint32_t addr = 0;  // word address, a multiple of 8
  Line data{};
};

// Row hits and misses, and the words a clock of one stream of requests.
struct SdramFigures {
  uint64_t requests = 0, hits = 0, misses = 0, cycles = 0, refreshes = 0;
  double WordsPerClock() const { return cycles ? 8.0 * requests / cycles : 0; }
};

template <class Model>
class SdramCtrlHarness {
 public:
  static constexpr int kTagMask = 15;  // TagWidth = 4

  explicit SdramCtrlHarness(const sim::SdramTiming& timing = sim::SdramTiming())
      : ctx_(std::make_unique<VerilatedContext>()),
        m_(std::make_unique<Model>(ctx_.get(), "dut")),
        chip_(timing) {
    m_->clk_i = 0;
    m_->rst_ni = 1;
    m_->req_valid_i = 0;
    m_->proto_err_clr_i = 0;
    m_->eval();
    m_->rst_ni = 0;  // a falling edge: the asynchronous reset acts
    m_->eval();
    for (int i = 0; i < 4; ++i) Tick();
    m_->rst_ni = 1;
    m_->eval();
  }
  ~SdramCtrlHarness() {
    m_->final();
    WriteCoverage(*ctx_);
  }

  Model& m() { return *m_; }
  sim::SdramChip& chip() { return chip_; }
  uint64_t cycle() const { return cycle_; }

  // One clock; a read's data, when it comes, is checked against what the
  // shadow memory held when it was requested.
  void Tick() {
    if (trace_ != nullptr) TraceInputs();
    sim::ClockWithSdram(*m_, chip_);
    ++cycle_;
    if (trace_ != nullptr) TraceOutputs();
    if (m_->rd_valid_o) {
      ++reads_returned_;
      last_return_ = cycle_;
      if (expected_.empty()) {
        ADD_FAILURE() << "rd_valid_o at cycle " << cycle_
                      << " with no read outstanding";
        return;
      }
      const auto [tag, line] = expected_.front();
      expected_.pop_front();
      EXPECT_EQ(static_cast<int>(m_->rd_tag_o), tag) << "cycle " << cycle_;
      for (int k = 0; k < 8; ++k) {
        const uint16_t got =
            static_cast<uint16_t>(m_->rd_data_o[k / 2] >> (16 * (k % 2)));
        if (got != line[k]) {
          ADD_FAILURE() << "read tag " << tag << " word " << k << ": got "
                        << got << ", expected " << line[k] << " (cycle "
                        << cycle_ << ")";
          ++mismatches_;
        }
      }
    }
  }

  // Clocks until init_done_o, then once more: the LOAD MODE REGISTER that
  // ends the sequence reaches the chip at that edge.
  bool WaitInit(int limit) {
    while (!m_->init_done_o && limit-- > 0) Tick();
    if (!m_->init_done_o) return false;
    Tick();
    return true;
  }

  // Presents one request and clocks until it is taken.
  void Submit(const SdramRequest& r) {
    m_->req_valid_i = 1;
    m_->req_write_i = r.write;
    m_->req_addr_i = r.addr;
    for (int i = 0; i < 4; ++i) {
      m_->req_wdata_i[i] = static_cast<uint32_t>(r.data[2 * i]) |
                           static_cast<uint32_t>(r.data[2 * i + 1]) << 16;
    }
    const int tag = next_tag_;
    m_->req_tag_i = tag;
    m_->eval();
    int guard = 100000;
    while (!m_->req_ready_o && guard-- > 0) Tick();
    ASSERT_GT(guard, 0) << "req_ready_o stuck low at cycle " << cycle_;
    const bool aligned = (r.addr & 7) == 0;
    if (aligned) {
      const uint32_t line = r.addr >> 3;
      if (r.write) {
        shadow_[line] = r.data;
      } else {
        auto it = shadow_.find(line);
        expected_.push_back({tag, it == shadow_.end() ? Line{} : it->second});
        next_tag_ = (next_tag_ + 1) & kTagMask;
      }
    }
    Tick();
    m_->req_valid_i = 0;
  }

  // Clocks until every read has returned and the controller is idle.
  void Drain() {
    int guard = 100000;
    while ((m_->busy_o || !expected_.empty()) && guard-- > 0) Tick();
    EXPECT_GT(guard, 0) << "controller still busy at cycle " << cycle_;
    EXPECT_TRUE(expected_.empty());
  }

  // Runs a stream of requests back to back, then drains; the figures count
  // from the first request taken to the last data on the pins.
  SdramFigures Run(const std::vector<SdramRequest>& reqs) {
    const sim::SdramStats before = chip_.stats();
    const uint64_t start = cycle_;
    for (const SdramRequest& r : reqs) Submit(r);
    Drain();
    const sim::SdramStats& after = chip_.stats();
    SdramFigures f;
    f.requests = reqs.size();
    f.misses = after.activates - before.activates;
    f.refreshes = after.refreshes - before.refreshes;
    const uint64_t bursts =
        (after.reads - before.reads) + (after.writes - before.writes);
    f.hits = bursts - f.misses;
    EXPECT_EQ(bursts, reqs.size());
    // The last burst's data: the last read's return, or the last write beat.
    f.cycles = std::max<uint64_t>(last_return_, cycle_ - 1) - start;
    return f;
  }

  void CheckShadow() {
    for (const auto& [line, data] : shadow_) {
      const uint32_t addr = line << 3;
      for (int k = 0; k < 8; ++k) {
        const uint32_t a = addr + k;
        ASSERT_EQ(chip_.Peek((a >> 9) & 3, a >> 11, a & 511), data[k])
            << "word " << a;
      }
    }
  }

  // Every clock from now on, one line of hex fields: the inputs the edge
  // samples, then the outputs after it (tests/raycast/vrc_rc_sdram_tb.sv
  // replays them under Icarus).
  void SetTrace(std::FILE* f) { trace_ = f; }

  int mismatches() const { return mismatches_; }
  uint64_t reads_returned() const { return reads_returned_; }

 private:
  void TraceInputs() {
    const Model& m = *m_;
    const uint16_t dq = chip_.dq_oe() ? chip_.dq() : sim::kSdramFloatingDq;
    std::fprintf(trace_, "%x %x %x %06x %08x%08x%08x%08x %x %x %04x", m.rst_ni,
                 m.req_valid_i, m.req_write_i, m.req_addr_i, m.req_wdata_i[3],
                 m.req_wdata_i[2], m.req_wdata_i[1], m.req_wdata_i[0],
                 m.req_tag_i, m.proto_err_clr_i, dq);
  }
  void TraceOutputs() {
    const Model& m = *m_;
    std::fprintf(
        trace_, " %x %x %08x%08x%08x%08x %x %x %x %x %02x %x %04x %x %04x %x\n",
        m.req_ready_o, m.rd_valid_o, m.rd_data_o[3], m.rd_data_o[2],
        m.rd_data_o[1], m.rd_data_o[0], m.rd_tag_o, m.init_done_o, m.busy_o,
        m.proto_err_o,
        m.sdram_cke_o << 4 | m.sdram_cs_no << 3 | m.sdram_ras_no << 2 |
            m.sdram_cas_no << 1 | m.sdram_we_no,
        m.sdram_ba_o, m.sdram_a_o, m.sdram_dqm_o, m.sdram_dq_o,
        m.sdram_dq_oe_o);
  }

  std::FILE* trace_ = nullptr;
  std::unique_ptr<VerilatedContext> ctx_;
  std::unique_ptr<Model> m_;
  sim::SdramChip chip_;
  uint64_t cycle_ = 0, last_return_ = 0, reads_returned_ = 0;
  int next_tag_ = 0, mismatches_ = 0;
  std::unordered_map<uint32_t, Line> shadow_;
  std::deque<std::pair<int, Line>> expected_;
};

inline void PrintFigures(const char* what, const SdramFigures& f) {
  std::printf(
      "%-22s %6llu bursts %6llu row hits %5llu misses %7llu clocks %4llu "
      "refreshes"
      "  %.3f words/clock\n",
      what, static_cast<unsigned long long>(f.requests),
      static_cast<unsigned long long>(f.hits),
      static_cast<unsigned long long>(f.misses),
      static_cast<unsigned long long>(f.cycles),
      static_cast<unsigned long long>(f.refreshes), f.WordsPerClock());
}

// Random traffic: writes and reads over a few rows of every bank, so that
// hits, misses on an open bank and idle banks all occur.
inline std::vector<SdramRequest> RandomTraffic(std::mt19937_64& rng, int n,
                                               int rows_per_bank) {
  std::vector<SdramRequest> reqs(n);
  std::uniform_int_distribution<int> bank(0, 3), row(0, rows_per_bank - 1),
      col(0, 63);
  std::uniform_int_distribution<uint32_t> word(0, 0xffff);
  for (SdramRequest& r : reqs) {
    r.write = rng() & 1;
    // Spread the rows over the whole row range (top and bottom address bits).
    const uint32_t row_addr = static_cast<uint32_t>(row(rng)) * 1117u % 8192u;
    r.addr = row_addr << 11 | static_cast<uint32_t>(bank(rng)) << 9 |
             static_cast<uint32_t>(col(rng)) << 3;
    for (uint16_t& w : r.data) w = static_cast<uint16_t>(word(rng));
  }
  return reqs;
}

// n lines from word address base on, in order.
inline std::vector<SdramRequest> Sequential(std::mt19937_64& rng, uint32_t base,
                                            int n, bool write) {
  std::vector<SdramRequest> reqs(n);
  for (int i = 0; i < n; ++i) {
    reqs[i].write = write;
    reqs[i].addr = base + 8u * static_cast<uint32_t>(i);
    for (uint16_t& w : reqs[i].data) w = static_cast<uint16_t>(rng());
  }
  return reqs;
}

}  // namespace vrc::test

#endif  // VRC_TESTS_RAYCAST_SDRAM_CTRL_HARNESS_H_
