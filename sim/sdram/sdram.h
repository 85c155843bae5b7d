// SPDX-License-Identifier: MIT
// A Micron MT48LC16M16A2-7E SDR SDRAM (256 Mbit, x16: 4 banks x 8192 rows x
// 512 columns) driven cycle by cycle from its pins, with a checker that stops
// the simulation (throws SdramViolation) on any timing or protocol violation.
//
// Datasheet numbers (Micron 256Mb SDRAM MT48LC16M16A2, speed grade -7E, the
// part's timing table; the model is run at 133 MHz, tCK = 7.5 ns):
//   tCK min 7.5 ns at CL = 2, 7 ns at CL = 3 (143 MHz)
//   tRCD 15 ns    ACTIVE to READ or WRITE
//   tRP  15 ns    PRECHARGE to ACTIVE or AUTO REFRESH
//   tRAS 37 ns min, 120,000 ns max   ACTIVE to PRECHARGE
//   tRC  60 ns    ACTIVE to ACTIVE, same bank
//   tRRD 14 ns    ACTIVE to ACTIVE, another bank
//   tWR  1 tCK + 7 ns (15 ns with manual precharge)   last data in to PRECHARGE
//   tMRD 2 tCK    LOAD MODE REGISTER to any command
//   tRFC 66 ns    AUTO REFRESH to ACTIVE or AUTO REFRESH
//   refresh: 8192 AUTO REFRESH commands every 64 ms (tREFI = 7.8125 us)
//   power-up: 100 us of NOP or COMMAND INHIBIT, PRECHARGE ALL, two AUTO
//   REFRESH, then LOAD MODE REGISTER before any ACTIVE.
// At 7.5 ns: tRCD 2, tRP 2, tRAS 5 .. 16000, tRC 8, tRRD 2, tWR 2, tMRD 2,
// tRFC 9 clocks, tREFI 1041 clocks, power-up 13334 clocks.
//
// Rules the checker applies beyond the datasheet's letter (stricter, never
// looser): refresh is checked as a maximum gap, no two AUTO REFRESH commands
// (the first after the power-up ones) more than tREFI apart, which implies
// 8192 per 64 ms; the power-up order is exactly the one above; CKE must stay
// high after the power-up wait (power-down and self refresh are not
// modelled); the mode register's reserved bits must be 0 and the burst type
// sequential; tRAS also holds for a READ or WRITE with auto precharge (the
// internal precharge must not start before tRAS). DQ is checked for
// contention: the controller may not drive it while the chip does.
//
// Storage is allocated a row at a time on first write; a never-written word
// reads as 0.
#ifndef VRC_SIM_SDRAM_SDRAM_H_
#define VRC_SIM_SDRAM_SDRAM_H_

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace vrc::sim {

// A timing or protocol violation; what() names the command, bank, cycle and
// the violated parameter.
class SdramViolation : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The datasheet's parameters in ns (MT48LC16M16A2-7E) and the clock period.
struct SdramTiming {
  double tck_ns = 7.5;
  double trcd_ns = 15, trp_ns = 15, tras_min_ns = 37, tras_max_ns = 120000;
  double trc_ns = 60, trrd_ns = 14, twr_ns = 15, trfc_ns = 66;
  double tck_min_cl2_ns = 7.5, tck_min_cl3_ns = 7.0;
  int tmrd_ck = 2;
  double trefi_ns = 64e6 / 8192;  // 7812.5 ns
  double power_up_ns = 100000;
};

// The same in clock cycles (rounded up).
struct SdramCycles {
  explicit SdramCycles(const SdramTiming& t);
  int trcd, trp, tras_min, tras_max, trc, trrd, twr, tmrd, trfc;
  int64_t trefi, power_up;
};

// The pins at one rising edge, as the controller drives them.
struct SdramPins {
  bool cke = true;
  bool cs_n = true, ras_n = true, cas_n = true, we_n = true;
  uint8_t ba = 0;      // BA[1:0]
  uint16_t a = 0;      // A[12:0]
  uint8_t dqm = 3;     // DQM[1:0]: bit 1 masks DQ[15:8], bit 0 DQ[7:0]
  uint16_t dq = 0;     // the controller's DQ, valid when dq_oe
  bool dq_oe = false;  // the controller drives DQ
};

// Command and data counts since power-up, for hit rates and bandwidth.
struct SdramStats {
  uint64_t cycles = 0, activates = 0, reads = 0, writes = 0, precharges = 0;
  uint64_t refreshes = 0, read_beats = 0, write_beats = 0;
};

class SdramChip {
 public:
  static constexpr int kBanks = 4, kRows = 8192, kCols = 512;

  explicit SdramChip(const SdramTiming& timing = SdramTiming());

  // One rising clock edge with the pins the controller set up before it.
  // Throws SdramViolation on a violation (and stays failed afterwards).
  void Clock(const SdramPins& pins);

  // What the chip drives on DQ until the next edge (sampled by the
  // controller at that edge).
  bool dq_oe() const { return dq_oe_; }
  uint16_t dq() const { return dq_out_; }

  bool initialised() const { return init_ == kInitDone; }
  int cas_latency() const { return cas_latency_; }
  int burst_length() const { return burst_length_; }
  int64_t cycle() const { return cycle_; }
  const SdramStats& stats() const { return stats_; }
  const SdramCycles& cycles() const { return cyc_; }

  // Backdoor access for tests: bank, row, column as the pins address them.
  uint16_t Peek(int bank, int row, int col) const;
  void Poke(int bank, int row, int col, uint16_t v);

 private:
  enum InitStep {
    kPowerUp,
    kNeedPrechargeAll,
    kNeedRefresh1,
    kNeedRefresh2,
    kNeedMode,
    kInitDone
  };
  struct Bank {
    bool open = false;
    int row = 0;
    int64_t activated = -1000000;   // edge of the last ACTIVE
    int64_t idle_from = 0;          // earliest ACTIVE after a precharge (tRP)
    int64_t auto_pre_at = -1;       // internal precharge pending at this edge
    int64_t last_write_in = -1000;  // edge of the last data beat written
  };
  // A read or write burst on the data pins.
  struct Burst {
    bool active = false;
    int bank = 0, row = 0, col = 0, length = 0;
    int64_t first = 0, end = 0;  // edges [first, end) carry data
  };

  [[noreturn]] void Fail(const std::string& cmd, int bank,
                         const std::string& what);
  void CheckGap(const std::string& cmd, int bank, int64_t since, int need,
                const char* param, const char* after);
  void Activate(const SdramPins& p);
  void ReadWrite(const SdramPins& p, bool write);
  void Precharge(const SdramPins& p);
  void Refresh();
  void LoadMode(const SdramPins& p);
  void BurstTerminate();
  void StartInternalPrecharge(int bank, int64_t at);
  void RetireAutoPrecharges();
  void WriteBeat(const SdramPins& p);
  void DriveReadData();
  uint16_t* Cell(int bank, int row, int col, bool alloc);
  int BurstColumn(const Burst& b, int64_t edge) const;

  SdramCycles cyc_;
  SdramTiming timing_;
  int64_t cycle_ = -1;
  InitStep init_ = kPowerUp;
  int init_refreshes_ = 0;
  int cas_latency_ = 0, burst_length_ = 0;
  bool single_write_ = false;
  std::array<Bank, kBanks> banks_{};
  int64_t last_activate_ = -1000000, last_refresh_ = -1000000,
          last_mode_ = -1000000;
  int64_t refresh_deadline_from_ = 0;  // edge from which tREFI counts
  Burst read_, read_prev_, write_;
  uint8_t dqm_hist_[2] = {3, 3};  // DQM at the last two edges (read latency 2)
  bool dq_oe_ = false;
  uint16_t dq_out_ = 0;
  bool failed_ = false;
  SdramStats stats_;
  std::unordered_map<uint32_t, std::unique_ptr<uint16_t[]>> rows_;
};

}  // namespace vrc::sim

#endif  // VRC_SIM_SDRAM_SDRAM_H_
