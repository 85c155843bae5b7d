// SPDX-License-Identifier: MIT
#include "sim/sdram/sdram_ctrl_model.h"

#include <algorithm>
#include <cmath>

namespace vrc::sim {
namespace {

constexpr int kBurst = 8;

int Clocks(double ns, double tck) { return static_cast<int>(std::ceil(ns / tck - 1e-9)); }

}  // namespace

SdramCtrlModel::SdramCtrlModel(const SdramCtrlConfig& c) {
  const double tck = c.timing.tck_ns;
  trcd_ = Clocks(c.timing.trcd_ns, tck);
  trp_ = Clocks(c.timing.trp_ns, tck);
  tras_ = Clocks(c.timing.tras_min_ns, tck);
  trc_ = Clocks(c.timing.trc_ns, tck);
  trrd_ = Clocks(c.timing.trrd_ns, tck);
  twr_ = Clocks(c.timing.twr_ns, tck);
  trfc_ = Clocks(c.timing.trfc_ns, tck);
  tmrd_ = c.timing.tmrd_ck;
  cl_ = c.cas_latency;
  refi_ = static_cast<int>(std::min(std::floor(c.refresh_ns / tck + 1e-9), 1e9));
  cmd_ok_ = tmrd_;      // after the LOAD MODE REGISTER at edge 0
  free_ = 0;
  next_due_ = refi_ + 1;  // the RTL's counter reloads at edge 0 and runs out at REFI
  if (c.first_refresh_due > 0) next_due_ = c.first_refresh_due;
}

void SdramCtrlModel::Issue(int64_t edge, SdramCommand::Kind kind, int bank, int row,
                           int col) {
  if (log_) {
    SdramCommand cmd;
    cmd.edge = edge;
    cmd.kind = kind;
    cmd.bank = static_cast<uint8_t>(bank);
    cmd.row = static_cast<uint16_t>(row);
    cmd.col = static_cast<uint16_t>(col);
    log_->push_back(cmd);
  }
}

int64_t SdramCtrlModel::Refreshes(int64_t edge) {
  // A refresh pending at `edge` (or before) is served before a request is
  // taken: PRECHARGE ALL once the current READ/WRITE has gone and every
  // bank's tRAS, burst and tWR allow it, REFRESH once every bank's tRP (and
  // tRC) has passed, then no command for tRFC.
  while (next_due_ <= edge) {
    int64_t pa = std::max({next_due_, last_rw_ + 1, cmd_ok_});
    for (int b = 0; b < 4; ++b) pa = std::max(pa, pre_ok_[b]);
    Issue(pa, SdramCommand::kPrechargeAll, 0, 0, 0);
    int64_t ref = std::max(pa + 1, cmd_ok_);
    for (int b = 0; b < 4; ++b) {
      open_[b] = false;
      act_ok_[b] = std::max(act_ok_[b], pa + trp_);
      ref = std::max(ref, act_ok_[b]);
    }
    Issue(ref, SdramCommand::kRefresh, 0, 0, 0);
    ++stats_.refreshes;
    for (int b = 0; b < 4; ++b) act_ok_[b] = std::max(act_ok_[b], ref + trfc_);
    cmd_ok_ = ref + trfc_;
    // The refresh counter runs on regardless: the next falls due REFI
    // edges after this one did.
    next_due_ += refi_;
    edge = std::max(edge, ref + 1);
  }
  return edge;
}

void SdramCtrlModel::IdleUntil(int64_t edge) { Refreshes(edge); }

int64_t SdramCtrlModel::Request(int64_t arrive, bool write, uint32_t addr,
                                int64_t* data_edge) {
  const int64_t want = std::max(arrive, free_);
  const int64_t take = Refreshes(want);
  stats_.refresh_stall_edges += static_cast<uint64_t>(take - want);
  const int bank = (addr >> 9) & 3, row = (addr >> 11) & 8191, col = addr & 511;
  int64_t e = std::max(take + 1, cmd_ok_);
  if (open_[bank] && row_[bank] == row) {
    ++stats_.row_hits;
  } else {
    if (open_[bank]) {
      ++stats_.row_conflicts;
      const int64_t pre = std::max(e, pre_ok_[bank]);
      Issue(pre, SdramCommand::kPrecharge, bank, 0, 0);
      open_[bank] = false;
      act_ok_[bank] = std::max(act_ok_[bank], pre + trp_);
      e = pre + 1;
    } else {
      ++stats_.idle_bank;
    }
    const int64_t act = std::max({e, act_ok_[bank], rrd_ok_});
    Issue(act, SdramCommand::kActive, bank, row, 0);
    open_[bank] = true;
    row_[bank] = row;
    act_ok_[bank] = std::max(act_ok_[bank], act + trc_);
    rw_ok_[bank] = act + trcd_;
    pre_ok_[bank] = std::max(pre_ok_[bank], act + tras_);
    rrd_ok_ = act + trrd_;
    e = act + 1;
  }
  const int64_t rw = std::max({e, rw_ok_[bank], write ? wr_ok_ : rd_ok_});
  Issue(rw, write ? SdramCommand::kWrite : SdramCommand::kRead, bank, row, col);
  if (write) {
    ++stats_.writes;
    pre_ok_[bank] = std::max(pre_ok_[bank], rw + kBurst - 1 + twr_);
    rd_ok_ = std::max(rd_ok_, rw + kBurst);
    wr_ok_ = std::max(wr_ok_, rw + kBurst);
    if (data_edge) *data_edge = rw + kBurst - 1;
  } else {
    ++stats_.reads;
    pre_ok_[bank] = std::max(pre_ok_[bank], rw + kBurst);
    rd_ok_ = std::max(rd_ok_, rw + kBurst);
    wr_ok_ = std::max(wr_ok_, rw + cl_ + kBurst + 1);
    if (data_edge) *data_edge = rw + cl_ + kBurst;
  }
  last_rw_ = rw;
  free_ = rw;
  return take;
}

}  // namespace vrc::sim
