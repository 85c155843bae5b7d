// SPDX-License-Identifier: MIT
// A timing model of the board's SDRAM controller (rtl/raycast/vrc_rc_sdram.sv,
// docs/SDRAM.md "Policy") that computes, request by request, the clock of
// every command it would give the chip, without stepping the clocks in
// between: open row per bank, requests served in order, one command a clock,
// the next request taken as the current one's READ or WRITE goes out, each
// command gated by the datasheet's tRCD, tRP, tRAS, tRC, tRRD, tWR, tRFC, CAS
// latency and bursts of 8 (the same gaps the RTL's counters hold), and an
// AUTO REFRESH (PRECHARGE ALL, tRP, REFRESH, tRFC) every refresh interval,
// which stops the taking of requests until it is done.
//
// Edge numbers: edge 0 is the one that gives the LOAD MODE REGISTER ending
// the power-up (the RTL's state enters StRun after it), so the first refresh
// falls due at edge REFI + 1 and the first command may go at edge tMRD. A
// command "at edge e" is the one the controller decides at e; the chip sees
// it at e + 1 (the RTL registers its pins). tests/raycast/sdram_model_test.cc
// holds this model to the Verilated RTL clock for clock and replays its
// commands into the chip model (sim/sdram/sdram.h), whose checker must pass.
#ifndef VRC_SIM_SDRAM_SDRAM_CTRL_MODEL_H_
#define VRC_SIM_SDRAM_SDRAM_CTRL_MODEL_H_

#include <array>
#include <cstdint>
#include <vector>

#include "sim/sdram/sdram.h"

namespace vrc::sim {

struct SdramCtrlConfig {
  SdramTiming timing;             // the datasheet's ns and the clock (tck_ns)
  int cas_latency = 2;            // 2 or 3
  double refresh_ns = 7000;       // one AUTO REFRESH this often (the RTL's RefreshPs)
  // The edge the first refresh falls due at: REFI + 1 when 0 (edge 0 the
  // power-up's end); a model of a frame that starts later in the
  // controller's refresh period gives its own (1 .. REFI).
  int64_t first_refresh_due = 0;
};

// One command as the controller decides it.
struct SdramCommand {
  enum Kind : uint8_t { kActive, kRead, kWrite, kPrecharge, kPrechargeAll, kRefresh };
  int64_t edge = 0;
  Kind kind = kActive;
  uint8_t bank = 0;
  uint16_t row = 0, col = 0;
};

struct SdramCtrlStats {
  uint64_t reads = 0, writes = 0;     // bursts
  uint64_t row_hits = 0;              // to the bank's open row
  uint64_t idle_bank = 0;             // ACTIVE only
  uint64_t row_conflicts = 0;         // PRECHARGE, then ACTIVE
  uint64_t refreshes = 0;
  uint64_t refresh_stall_edges = 0;   // edges a waiting request was held off by a refresh
};

class SdramCtrlModel {
 public:
  explicit SdramCtrlModel(const SdramCtrlConfig& config);

  // The clock counts the RTL derives from the ns (rounded up; the refresh
  // interval rounded down).
  int trcd() const { return trcd_; }
  int trp() const { return trp_; }
  int refresh_interval() const { return refi_; }

  // A request of one burst (word address addr, a multiple of 8) presented
  // from edge `arrive` on. Requests are served in the order of the calls: one
  // that arrives before free_edge() waits for it (a client queued behind the
  // requests already made). Returns the
  // edge at which the controller takes it (*taken too, when given) and
  // serves it; for a read, *data_edge gets the edge after which its 8 words
  // are back (the RTL's rd_valid_o), for a write the edge of its last beat.
  int64_t Request(int64_t arrive, bool write, uint32_t addr, int64_t* data_edge);
  // Gives the refreshes that fall due up to `edge` with nothing to serve.
  void IdleUntil(int64_t edge);

  // The earliest edge a new request could be taken.
  int64_t free_edge() const { return free_; }
  const SdramCtrlStats& stats() const { return stats_; }
  // When set, every command is appended here.
  void set_log(std::vector<SdramCommand>* log) { log_ = log; }

 private:
  void Issue(int64_t edge, SdramCommand::Kind kind, int bank, int row, int col);
  // Serves the refreshes due before `edge` (at which a request waits, or
  // none). Returns the first edge a request may be taken at or after edge.
  int64_t Refreshes(int64_t edge);

  int trcd_, trp_, tras_, trc_, trrd_, twr_, trfc_, tmrd_, cl_, refi_;
  std::array<bool, 4> open_{};
  std::array<int, 4> row_{};
  // The earliest edge of each command the RTL's counters allow.
  std::array<int64_t, 4> act_ok_{}, rw_ok_{}, pre_ok_{};
  int64_t rrd_ok_ = 0, rd_ok_ = 0, wr_ok_ = 0, cmd_ok_ = 0;
  int64_t free_ = 0;          // a request may be taken from here (the last READ/WRITE)
  int64_t last_rw_ = -1;      // the edge of the last READ or WRITE
  int64_t next_due_ = 0;      // the edge the next refresh is pending from
  SdramCtrlStats stats_;
  std::vector<SdramCommand>* log_ = nullptr;
};

}  // namespace vrc::sim

#endif  // VRC_SIM_SDRAM_SDRAM_CTRL_MODEL_H_
