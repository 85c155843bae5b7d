// SPDX-License-Identifier: MIT
#include "sim/sdram/sdram.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vrc::sim {
namespace {

int Ceil(double ns, double tck) {
  // A hair below an integer is that integer: 15 / 7.5 is 2, not 3.
  return static_cast<int>(std::ceil(ns / tck - 1e-9));
}

enum Cmd {
  kInhibit,
  kNop,
  kActive,
  kRead,
  kWrite,
  kBurstTerm,
  kPrecharge,
  kRefresh,
  kMode
};

Cmd Decode(const SdramPins& p) {
  if (p.cs_n) return kInhibit;
  const int code = (p.ras_n ? 4 : 0) | (p.cas_n ? 2 : 0) | (p.we_n ? 1 : 0);
  static constexpr Cmd kByCode[8] = {kMode,  kRefresh, kPrecharge, kActive,
                                     kWrite, kRead,    kBurstTerm, kNop};
  return kByCode[code];
}

const char* Name(Cmd c) {
  static constexpr const char* kNames[] = {"COMMAND INHIBIT",
                                           "NOP",
                                           "ACTIVE",
                                           "READ",
                                           "WRITE",
                                           "BURST TERMINATE",
                                           "PRECHARGE",
                                           "AUTO REFRESH",
                                           "LOAD MODE REGISTER"};
  return kNames[c];
}

}  // namespace

SdramCycles::SdramCycles(const SdramTiming& t)
    : trcd(Ceil(t.trcd_ns, t.tck_ns)),
      trp(Ceil(t.trp_ns, t.tck_ns)),
      tras_min(Ceil(t.tras_min_ns, t.tck_ns)),
      tras_max(static_cast<int>(std::floor(t.tras_max_ns / t.tck_ns + 1e-9))),
      trc(Ceil(t.trc_ns, t.tck_ns)),
      trrd(Ceil(t.trrd_ns, t.tck_ns)),
      twr(Ceil(t.twr_ns, t.tck_ns)),
      tmrd(t.tmrd_ck),
      trfc(Ceil(t.trfc_ns, t.tck_ns)),
      trefi(static_cast<int64_t>(std::floor(t.trefi_ns / t.tck_ns + 1e-9))),
      power_up(Ceil(t.power_up_ns, t.tck_ns)) {}

SdramChip::SdramChip(const SdramTiming& timing)
    : cyc_(timing), timing_(timing) {}

void SdramChip::Fail(const std::string& cmd, int bank,
                     const std::string& what) {
  failed_ = true;
  std::ostringstream os;
  os << "sdram: cycle " << cycle_ << ": " << cmd;
  if (bank >= 0) os << " bank " << bank;
  os << ": " << what;
  throw SdramViolation(os.str());
}

void SdramChip::CheckGap(const std::string& cmd, int bank, int64_t since,
                         int need, const char* param, const char* after) {
  if (cycle_ - since >= need) return;
  std::ostringstream os;
  os << param << " violated: needs " << need << " cycles after " << after
     << " at cycle " << since << ", got " << (cycle_ - since);
  Fail(cmd, bank, os.str());
}

uint16_t* SdramChip::Cell(int bank, int row, int col, bool alloc) {
  const uint32_t key = static_cast<uint32_t>(bank * kRows + row);
  auto it = rows_.find(key);
  if (it == rows_.end()) {
    if (!alloc) return nullptr;
    it = rows_.emplace(key, std::make_unique<uint16_t[]>(kCols))
             .first;  // zeroed
  }
  return &it->second[col];
}

uint16_t SdramChip::Peek(int bank, int row, int col) const {
  auto it = rows_.find(static_cast<uint32_t>(bank * kRows + row));
  return it == rows_.end() ? 0 : it->second[col];
}

void SdramChip::Poke(int bank, int row, int col, uint16_t v) {
  *Cell(bank, row, col, true) = v;
}

int SdramChip::BurstColumn(const Burst& b, int64_t edge) const {
  const int i = static_cast<int>(edge - b.first);
  if (b.length >= kCols) return (b.col + i) % kCols;
  const int mask = b.length - 1;
  return (b.col & ~mask) | ((b.col + i) & mask);
}

void SdramChip::Clock(const SdramPins& p) {
  if (failed_) throw SdramViolation("sdram: clocked after a violation");
  ++cycle_;
  ++stats_.cycles;
  const Cmd cmd = Decode(p);
  RetireAutoPrecharges();

  if (init_ == kPowerUp && cycle_ >= cyc_.power_up) init_ = kNeedPrechargeAll;
  if (!p.cke && init_ != kPowerUp) {
    Fail("CKE low", -1,
         "power-down and self refresh are not modelled (CKE must stay high)");
  }
  if (p.dq_oe && dq_oe_)
    Fail("DQ", -1,
         "bus contention: the controller drives DQ while the chip does");
  if (initialised() && cycle_ - last_refresh_ > cyc_.trefi) {
    std::ostringstream os;
    os << "refresh starvation: no AUTO REFRESH since cycle " << last_refresh_
       << " (" << (cycle_ - last_refresh_)
       << " cycles; tREFI = 64 ms / 8192 = " << cyc_.trefi << " cycles)";
    Fail(Name(cmd), -1, os.str());
  }
  for (int b = 0; b < kBanks; ++b) {
    if (banks_[b].open && cycle_ - banks_[b].activated > cyc_.tras_max) {
      Fail("open row", b,
           "tRAS max violated: row open for " +
               std::to_string(cycle_ - banks_[b].activated) + " cycles (max " +
               std::to_string(cyc_.tras_max) + ")");
    }
  }
  if (init_ == kPowerUp && cmd != kNop && cmd != kInhibit) {
    Fail(Name(cmd), cmd == kActive || cmd == kRead || cmd == kWrite ? p.ba : -1,
         "command during the 100 us power-up wait (cycle " +
             std::to_string(cyc_.power_up) + " is the first allowed)");
  }

  switch (cmd) {
    case kInhibit:
    case kNop:
      break;
    case kActive:
      Activate(p);
      break;
    case kRead:
      ReadWrite(p, false);
      break;
    case kWrite:
      ReadWrite(p, true);
      break;
    case kBurstTerm:
      BurstTerminate();
      break;
    case kPrecharge:
      Precharge(p);
      break;
    case kRefresh:
      Refresh();
      break;
    case kMode:
      LoadMode(p);
      break;
  }
  WriteBeat(p);
  dqm_hist_[1] = dqm_hist_[0];
  dqm_hist_[0] = p.dqm;
  DriveReadData();
}

void SdramChip::RetireAutoPrecharges() {
  for (int b = 0; b < kBanks; ++b) {
    Bank& bk = banks_[b];
    if (bk.auto_pre_at < 0 || bk.auto_pre_at > cycle_) continue;
    const int64_t s = bk.auto_pre_at;
    if (s - bk.activated < cyc_.tras_min) {
      Fail("auto precharge", b,
           "tRAS violated: the internal precharge starts " +
               std::to_string(s - bk.activated) + " cycles after ACTIVE (min " +
               std::to_string(cyc_.tras_min) + ")");
    }
    bk.open = false;
    bk.auto_pre_at = -1;
    bk.idle_from = s + cyc_.trp;
  }
}

void SdramChip::Activate(const SdramPins& p) {
  const int b = p.ba;
  Bank& bk = banks_[b];
  if (!initialised()) {
    Fail("ACTIVE", b,
         "before initialisation (PRECHARGE ALL, 2 AUTO REFRESH, LOAD MODE "
         "REGISTER)");
  }
  if (bk.open) {
    Fail("ACTIVE", b,
         "activating an open bank (row " + std::to_string(bk.row) + " is open" +
             (bk.auto_pre_at >= 0 ? ", auto precharge pending)" : ")"));
  }
  if (cycle_ < bk.idle_from) {
    Fail("ACTIVE", b,
         "tRP violated: the bank precharges until cycle " +
             std::to_string(bk.idle_from));
  }
  CheckGap("ACTIVE", b, bk.activated, cyc_.trc, "tRC", "ACTIVE");
  CheckGap("ACTIVE", b, last_activate_, cyc_.trrd, "tRRD", "the last ACTIVE");
  CheckGap("ACTIVE", b, last_refresh_, cyc_.trfc, "tRFC", "AUTO REFRESH");
  CheckGap("ACTIVE", b, last_mode_, cyc_.tmrd, "tMRD", "LOAD MODE REGISTER");
  bk.open = true;
  bk.row = p.a & (kRows - 1);
  bk.activated = cycle_;
  last_activate_ = cycle_;
  ++stats_.activates;
}

void SdramChip::ReadWrite(const SdramPins& p, bool write) {
  const char* cmd = write ? "WRITE" : "READ";
  const int b = p.ba;
  Bank& bk = banks_[b];
  if (!initialised()) {
    Fail(cmd, b,
         "before initialisation (PRECHARGE ALL, 2 AUTO REFRESH, LOAD MODE "
         "REGISTER)");
  }
  if (!bk.open) Fail(cmd, b, "no open row (ACTIVE first)");
  if (bk.auto_pre_at >= 0) Fail(cmd, b, "the bank's auto precharge is pending");
  CheckGap(cmd, b, bk.activated, cyc_.trcd, "tRCD", "ACTIVE");
  CheckGap(cmd, b, last_mode_, cyc_.tmrd, "tMRD", "LOAD MODE REGISTER");
  const bool auto_pre = (p.a >> 10) & 1;
  const int length = write && single_write_ ? 1 : burst_length_;
  if (auto_pre && length >= kCols)
    Fail(cmd, b, "auto precharge with a full-page burst");
  // A burst still running is cut short; one that carries an auto precharge
  // may not be (concurrent auto precharge is not modelled).
  for (Burst* other : {&read_, &write_}) {
    const int64_t cut = other == &read_ ? cycle_ + cas_latency_ : cycle_;
    if (other->active && other->end > cut &&
        banks_[other->bank].auto_pre_at >= 0) {
      Fail(cmd, b,
           "interrupts a burst with auto precharge on bank " +
               std::to_string(other->bank));
    }
  }
  Burst nb;
  nb.active = true;
  nb.bank = b;
  nb.row = bk.row;
  nb.col = p.a & (kCols - 1);
  nb.length = length;
  if (write) {
    if (read_.active) read_.end = std::min(read_.end, cycle_);
    if (read_prev_.active) read_prev_.end = std::min(read_prev_.end, cycle_);
    nb.first = cycle_;
    nb.end = cycle_ + (length >= kCols ? (int64_t{1} << 40) : length);
    write_ = nb;
    if (auto_pre) bk.auto_pre_at = nb.end - 1 + cyc_.twr;
    ++stats_.writes;
  } else {
    if (write_.active) write_.end = std::min(write_.end, cycle_);
    if (read_.active) {
      read_prev_ = read_;
      read_prev_.end = std::min(read_prev_.end, cycle_ + cas_latency_);
    }
    nb.first = cycle_ + cas_latency_;
    nb.end = nb.first + (length >= kCols ? (int64_t{1} << 40) : length);
    read_ = nb;
    if (auto_pre) bk.auto_pre_at = cycle_ + length;
    ++stats_.reads;
  }
}

void SdramChip::Precharge(const SdramPins& p) {
  const bool all = (p.a >> 10) & 1;
  if (init_ == kNeedPrechargeAll) {
    if (!all)
      Fail("PRECHARGE", p.ba,
           "initialisation needs PRECHARGE ALL (A10 high) first");
    init_ = kNeedRefresh1;
  } else if (init_ != kInitDone) {
    Fail("PRECHARGE", all ? -1 : p.ba,
         "out of the initialisation order (AUTO REFRESH x2, then "
         "LOAD MODE REGISTER)");
  }
  const char* cmd = all ? "PRECHARGE ALL" : "PRECHARGE";
  CheckGap(cmd, all ? -1 : p.ba, last_mode_, cyc_.tmrd, "tMRD",
           "LOAD MODE REGISTER");
  for (int b = 0; b < kBanks; ++b) {
    if (!all && b != p.ba) continue;
    Bank& bk = banks_[b];
    if (bk.auto_pre_at >= 0)
      Fail(cmd, b, "the bank's auto precharge is in progress");
    if (!bk.open) continue;  // an idle bank: a NOP for it
    CheckGap(cmd, b, bk.activated, cyc_.tras_min, "tRAS", "ACTIVE");
    CheckGap(cmd, b, bk.last_write_in, cyc_.twr, "tWR (after the last data in)",
             "the last data in");
    bk.open = false;
    bk.idle_from = cycle_ + cyc_.trp;
    if (read_.active && read_.bank == b)
      read_.end = std::min(read_.end, cycle_ + cas_latency_);
    if (write_.active && write_.bank == b)
      write_.end = std::min(write_.end, cycle_);
  }
  ++stats_.precharges;
}

void SdramChip::Refresh() {
  if (init_ == kNeedRefresh1) {
    init_ = kNeedRefresh2;
  } else if (init_ == kNeedRefresh2) {
    init_ = kNeedMode;
  } else if (init_ != kInitDone) {
    Fail("AUTO REFRESH", -1,
         init_ == kNeedMode
             ? "initialisation needs LOAD MODE REGISTER after two refreshes"
             : "initialisation needs PRECHARGE ALL first");
  }
  for (int b = 0; b < kBanks; ++b) {
    if (banks_[b].open)
      Fail("AUTO REFRESH", b, "bank has an open row (precharge all first)");
    if (cycle_ < banks_[b].idle_from) {
      Fail("AUTO REFRESH", b,
           "tRP violated: the bank precharges until cycle " +
               std::to_string(banks_[b].idle_from));
    }
  }
  CheckGap("AUTO REFRESH", -1, last_refresh_, cyc_.trfc, "tRFC",
           "AUTO REFRESH");
  CheckGap("AUTO REFRESH", -1, last_mode_, cyc_.tmrd, "tMRD",
           "LOAD MODE REGISTER");
  last_refresh_ = cycle_;
  ++stats_.refreshes;
}

void SdramChip::LoadMode(const SdramPins& p) {
  const char* cmd = "LOAD MODE REGISTER";
  if (init_ != kNeedMode && init_ != kInitDone) {
    Fail(cmd, -1,
         "initialisation needs PRECHARGE ALL and two AUTO REFRESH first");
  }
  for (int b = 0; b < kBanks; ++b) {
    if (banks_[b].open || cycle_ < banks_[b].idle_from)
      Fail(cmd, b, "bank not idle");
  }
  CheckGap(cmd, -1, last_refresh_, cyc_.trfc, "tRFC", "AUTO REFRESH");
  CheckGap(cmd, -1, last_mode_, cyc_.tmrd, "tMRD", "LOAD MODE REGISTER");
  if (read_.active && read_.end > cycle_)
    Fail(cmd, -1, "a read burst is still running");
  if (write_.active && write_.end > cycle_)
    Fail(cmd, -1, "a write burst is still running");
  const int bl_code = p.a & 7;
  static constexpr int kLengths[8] = {1, 2, 4, 8, 0, 0, 0, kCols};
  if (kLengths[bl_code] == 0)
    Fail(cmd, -1, "reserved burst length code " + std::to_string(bl_code));
  if ((p.a >> 3) & 1)
    Fail(cmd, -1, "interleaved burst type is not modelled (M3 must be 0)");
  const int cl = (p.a >> 4) & 7;
  if (cl != 2 && cl != 3)
    Fail(cmd, -1, "CAS latency " + std::to_string(cl) + " is reserved");
  const double tck_min =
      cl == 2 ? timing_.tck_min_cl2_ns : timing_.tck_min_cl3_ns;
  if (timing_.tck_ns < tck_min - 1e-9) {
    Fail(cmd, -1,
         "CAS latency " + std::to_string(cl) +
             " needs tCK >= " + std::to_string(tck_min) + " ns");
  }
  if ((p.a >> 7) & 3)
    Fail(cmd, -1, "operating mode M8:M7 must be 0 (standard)");
  if ((p.a >> 10) != 0 || p.ba != 0)
    Fail(cmd, -1, "reserved bits M14:M10 must be 0");
  burst_length_ = kLengths[bl_code];
  cas_latency_ = cl;
  single_write_ = (p.a >> 9) & 1;
  init_ = kInitDone;
  last_mode_ = cycle_;
}

void SdramChip::BurstTerminate() {
  if (!initialised()) Fail("BURST TERMINATE", -1, "before initialisation");
  for (Burst* b : {&read_, &write_}) {
    if (b->active && banks_[b->bank].auto_pre_at >= 0) {
      Fail("BURST TERMINATE", b->bank,
           "terminates a burst with auto precharge");
    }
  }
  if (read_.active) read_.end = std::min(read_.end, cycle_ + cas_latency_);
  if (write_.active) write_.end = std::min(write_.end, cycle_);
}

void SdramChip::WriteBeat(const SdramPins& p) {
  if (!write_.active) return;
  if (cycle_ >= write_.end) {
    write_.active = false;
    return;
  }
  if (cycle_ >= write_.first) {
    if (!p.dq_oe && p.dqm != 3) {
      Fail("WRITE", write_.bank,
           "data beat not driven (DQ floating with DQM low)");
    }
    const int col = BurstColumn(write_, cycle_);
    if (p.dqm != 3) {
      uint16_t* c = Cell(write_.bank, write_.row, col, true);
      const uint16_t keep = static_cast<uint16_t>((p.dqm & 1 ? 0x00ff : 0) |
                                                  (p.dqm & 2 ? 0xff00 : 0));
      *c = static_cast<uint16_t>((*c & keep) | (p.dq & ~keep));
      banks_[write_.bank].last_write_in = cycle_;
      ++stats_.write_beats;
    }
  }
  if (cycle_ + 1 >= write_.end) write_.active = false;
}

void SdramChip::DriveReadData() {
  const int64_t e = cycle_ + 1;
  const Burst* b = nullptr;
  if (read_.active && e >= read_.first && e < read_.end) {
    b = &read_;
  } else if (read_prev_.active && e >= read_prev_.first && e < read_prev_.end) {
    b = &read_prev_;
  }
  if (read_.active && e >= read_.end) read_.active = false;
  if (read_prev_.active &&
      (e >= read_prev_.end || (read_.active && e >= read_.first))) {
    read_prev_.active = false;
  }
  const uint8_t mask = dqm_hist_[1];  // DQM read latency 2
  if (b == nullptr || mask == 3) {
    dq_oe_ = false;
    return;
  }
  const uint16_t v = Peek(b->bank, b->row, BurstColumn(*b, e));
  const uint16_t keep =
      static_cast<uint16_t>((mask & 1 ? 0 : 0x00ff) | (mask & 2 ? 0 : 0xff00));
  dq_oe_ = true;
  dq_out_ = static_cast<uint16_t>(v & keep);
  ++stats_.read_beats;
}

}  // namespace vrc::sim
