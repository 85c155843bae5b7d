// SPDX-License-Identifier: MIT
// The SDRAM chip model driven straight from its pins: its data behaviour
// (bursts, CAS latency, DQM, auto precharge) and that its checker stops on
// each kind of violation, naming the command, bank, cycle and parameter.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "sim/sdram/sdram.h"

namespace vrc::sim {
namespace {

// Mode register words: BL code, sequential, CAS latency.
constexpr uint16_t Mode(int bl_code, int cl, bool single_write = false) {
  return static_cast<uint16_t>(bl_code | cl << 4 | (single_write ? 1 << 9 : 0));
}

class Driver {
 public:
  explicit Driver(const SdramTiming& t = SdramTiming()) : chip(t) {
    data_.dqm = 0;
  }

  // One edge with a command; data pins as given.
  void Edge(bool ras_n, bool cas_n, bool we_n, int ba = 0, int a = 0) {
    SdramPins p = data_;
    p.cs_n = false;
    p.ras_n = ras_n;
    p.cas_n = cas_n;
    p.we_n = we_n;
    p.ba = static_cast<uint8_t>(ba);
    p.a = static_cast<uint16_t>(a);
    Clock(p);
  }
  void Nop(int n = 1) {
    for (int i = 0; i < n; ++i) Edge(true, true, true);
  }
  void Act(int ba, int row) { Edge(false, true, true, ba, row); }
  void Read(int ba, int col, bool ap = false) {
    Edge(true, false, true, ba, col | (ap ? 1024 : 0));
  }
  void Write(int ba, int col, bool ap = false) {
    Edge(true, false, false, ba, col | (ap ? 1024 : 0));
  }
  void Pre(int ba) { Edge(false, true, false, ba, 0); }
  void PreAll() { Edge(false, true, false, 0, 1024); }
  void Refresh() { Edge(false, false, true); }
  void LoadMode(int word, int ba = 0) { Edge(false, false, false, ba, word); }
  void Bst() { Edge(true, true, false); }
  // The controller's side of DQ and DQM for the following edges.
  void Drive(uint16_t v, uint8_t dqm = 0) {
    data_.dq = v, data_.dq_oe = true, data_.dqm = dqm;
  }
  void Release(uint8_t dqm = 0) { data_.dq_oe = false, data_.dqm = dqm; }

  // The datasheet's power-up: 100 us of NOP, PRECHARGE ALL, two AUTO
  // REFRESH, LOAD MODE REGISTER, each after its wait.
  void PowerUp(uint16_t mode = Mode(3, 2)) {
    const SdramCycles& c = chip.cycles();
    Nop(static_cast<int>(c.power_up));
    PreAll();
    Nop(c.trp - 1);
    Refresh();
    Nop(c.trfc - 1);
    Refresh();
    Nop(c.trfc - 1);
    LoadMode(mode);
    Nop(c.tmrd - 1);
  }
  // A write burst: the WRITE with the first word, then a word an edge.
  void WriteBurst(int ba, int col, const std::vector<uint16_t>& words,
                  bool ap = false) {
    Drive(words[0]);
    Write(ba, col, ap);
    for (size_t i = 1; i < words.size(); ++i) {
      Drive(words[i]);
      Nop();
    }
    Release();
  }
  // NOPs for n edges, the words the chip drove for each of them.
  std::vector<uint16_t> Collect(int n) {
    std::vector<uint16_t> got;
    for (int i = 0; i < n; ++i) {
      Nop();
      if (chip.dq_oe()) got.push_back(chip.dq());
    }
    return got;
  }
  void Clock(const SdramPins& p) {
    // The word on DQ before the edge is what a controller samples at it.
    chip.Clock(p);
    if (chip.dq_oe()) driven.push_back(chip.dq());
  }

  SdramChip chip;
  std::vector<uint16_t> driven;

 private:
  SdramPins data_{};
};

// Runs f, which must stop on a violation whose message holds every part.
void ExpectViolation(const std::function<void()>& f,
                     const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no violation reported";
  } catch (const SdramViolation& e) {
    const std::string what = e.what();
    for (const std::string& p : parts)
      EXPECT_NE(what.find(p), std::string::npos) << what;
  }
}

std::string At(const Driver& d) {
  return "cycle " + std::to_string(d.chip.cycle() + 1);
}

TEST(SdramChip, TimingsInCyclesAt133MHz) {
  const SdramCycles c{SdramTiming()};
  EXPECT_EQ(c.trcd, 2);
  EXPECT_EQ(c.trp, 2);
  EXPECT_EQ(c.tras_min, 5);
  EXPECT_EQ(c.tras_max, 16000);
  EXPECT_EQ(c.trc, 8);
  EXPECT_EQ(c.trrd, 2);
  EXPECT_EQ(c.twr, 2);
  EXPECT_EQ(c.tmrd, 2);
  EXPECT_EQ(c.trfc, 9);
  EXPECT_EQ(c.trefi, 1041);
  EXPECT_EQ(c.power_up, 13334);
}

TEST(SdramChip, WriteThenReadBurstWithWrapAndDqm) {
  Driver d;
  d.PowerUp();
  d.Act(1, 4321);
  d.Nop(1);
  // Columns 13, 14, 15, 8, 9, ... (sequential, wrapping in the burst of 8);
  // the fourth word's high byte masked.
  d.Drive(0x1111);
  d.Write(1, 13);
  for (uint16_t v : {0x2222, 0x3333, 0x4444, 0x5555, 0x6666, 0x7777, 0x8888}) {
    d.Drive(v, v == 0x4444 ? 2 : 0);
    d.Nop();
  }
  d.Release();
  EXPECT_EQ(d.chip.Peek(1, 4321, 13), 0x1111);
  EXPECT_EQ(d.chip.Peek(1, 4321, 8), 0x0044);  // high byte kept (0)
  EXPECT_EQ(d.chip.Peek(1, 4321, 12), 0x8888);
  d.Read(1, 9);  // CL = 2: the first word is on DQ before the second edge on
  const std::vector<uint16_t> got = d.Collect(8);
  const std::vector<uint16_t> want = {0x5555, 0x6666, 0x7777, 0x8888,
                                      0x1111, 0x2222, 0x3333, 0x0044};
  EXPECT_EQ(got, want);
  EXPECT_EQ(d.chip.stats().read_beats, 8u);
  EXPECT_EQ(d.chip.stats().write_beats, 8u);  // one of them half masked
}

TEST(SdramChip, CasLatencyThreeAndReadDqmLatencyTwo) {
  SdramTiming t;
  t.tck_ns = 7.0;
  Driver d(t);
  d.PowerUp(Mode(3, 3));
  d.chip.Poke(0, 5, 0, 0xabcd);
  d.Act(0, 5);
  d.Nop(2);
  d.Read(0, 0);
  EXPECT_FALSE(d.chip.dq_oe());
  d.Nop();
  EXPECT_FALSE(d.chip.dq_oe());
  d.Release(3);  // DQM high at this edge: the word two edges on is masked
  d.Nop();
  d.Release(0);
  EXPECT_TRUE(d.chip.dq_oe());  // word 0, CL 3 after the READ
  EXPECT_EQ(d.chip.dq(), 0xabcd);
  d.Nop();
  EXPECT_FALSE(d.chip.dq_oe());  // word 1 masked
  d.Nop();
  EXPECT_TRUE(d.chip.dq_oe());  // word 2
}

TEST(SdramChip, BurstLengthsAndFullPage) {
  for (int code : {0, 1, 2, 7}) {
    Driver d;
    d.PowerUp(Mode(code, 2));
    for (int c = 0; c < 512; ++c)
      d.chip.Poke(2, 7, c, static_cast<uint16_t>(c));
    d.Act(2, 7);
    d.Nop(1);
    d.Read(2, code == 7 ? 510 : 3);
    const std::vector<uint16_t> got = d.Collect(code == 7 ? 5 : 12);
    std::vector<uint16_t> want;
    if (code == 0) want = {3};
    if (code == 1) want = {3, 2};
    if (code == 2) want = {3, 0, 1, 2};
    if (code == 7) want = {510, 511, 0, 1, 2};  // runs on until terminated
    EXPECT_EQ(got, want) << "burst code " << code;
  }
}

TEST(SdramChip, ReadInterruptedByReadAndTruncatedByPrecharge) {
  Driver d;
  d.PowerUp();
  for (int c = 0; c < 32; ++c)
    d.chip.Poke(3, 1, c, static_cast<uint16_t>(100 + c));
  d.Act(3, 1);
  d.Nop(4);
  d.driven.clear();
  d.Read(3, 0);
  d.Nop();
  d.Read(3, 16);  // two words of the first burst, then the second's
  d.Nop(4);
  d.Pre(3);  // the last word CL - 1 edges after the PRECHARGE
  d.Nop(12);
  EXPECT_EQ(d.driven,
            (std::vector<uint16_t>{100, 101, 116, 117, 118, 119, 120}));
}

TEST(SdramChip, AutoPrechargeClosesTheBank) {
  Driver d;
  d.PowerUp();
  const SdramCycles c = d.chip.cycles();
  d.Act(0, 9);
  d.Nop(c.tras_min - 1);
  d.Read(0, 0, true);  // internal precharge BL = 8 edges on
  ExpectViolation([&] { d.Read(0, 8); },
                  {"READ bank 0", "auto precharge is pending"});
  Driver e;
  e.PowerUp();
  e.Act(0, 9);
  e.Nop(c.tras_min - 1);
  e.Read(0, 0, true);
  e.Nop(8 + c.trp - 1);
  e.Act(0, 10);  // precharged and tRP over
  EXPECT_EQ(e.chip.stats().activates, 1u + 1u);
  Driver f;
  f.PowerUp();
  f.Act(0, 9);
  f.Nop(c.tras_min - 1);
  f.Read(0, 0, true);
  f.Nop(8 + c.trp - 2);
  ExpectViolation([&] { f.Act(0, 10); }, {"ACTIVE bank 0", "tRP"});
}

TEST(SdramChip, SingleLocationWriteMode) {
  Driver d;
  d.PowerUp(Mode(3, 2, true));
  d.Act(1, 2);
  d.Nop(1);
  d.WriteBurst(1, 4, {7, 8, 9});
  EXPECT_EQ(d.chip.Peek(1, 2, 4), 7);
  EXPECT_EQ(d.chip.Peek(1, 2, 5), 0);
}

// --- the checker: each violation stops the run with its name.

TEST(SdramChecker, CommandDuringPowerUpWait) {
  Driver d;
  d.Nop(100);
  ExpectViolation([&] { d.PreAll(); }, {"PRECHARGE", "power-up", "cycle 100"});
}

TEST(SdramChecker, ActiveBeforeModeRegister) {
  Driver d;
  const SdramCycles& c = d.chip.cycles();
  d.Nop(static_cast<int>(c.power_up));
  d.PreAll();
  d.Nop(c.trp - 1);
  d.Refresh();
  d.Nop(c.trfc - 1);
  d.Refresh();
  d.Nop(c.trfc - 1);
  ExpectViolation([&] { d.Act(2, 0); },
                  {"ACTIVE bank 2", "before initialisation"});
}

TEST(SdramChecker, RefreshBeforePrechargeAll) {
  Driver d;
  d.Nop(static_cast<int>(d.chip.cycles().power_up));
  ExpectViolation([&] { d.Refresh(); },
                  {"AUTO REFRESH", "PRECHARGE ALL first"});
}

TEST(SdramChecker, Trcd) {
  Driver d;
  d.PowerUp();
  d.Act(1, 100);
  const std::string at = At(d);
  ExpectViolation([&] { d.Read(1, 0); },
                  {"READ bank 1", "tRCD", at, "needs 2 cycles after ACTIVE"});
}

TEST(SdramChecker, ReadWithNoOpenRow) {
  Driver d;
  d.PowerUp();
  ExpectViolation([&] { d.Read(2, 0); }, {"READ bank 2", "no open row"});
}

TEST(SdramChecker, WriteWithNoOpenRow) {
  Driver d;
  d.PowerUp();
  d.Act(0, 1);
  d.Nop(d.chip.cycles().tras_min);
  d.Pre(0);
  d.Nop(3);
  ExpectViolation([&] { d.Write(0, 0); }, {"WRITE bank 0", "no open row"});
}

TEST(SdramChecker, ActivatingAnOpenBank) {
  Driver d;
  d.PowerUp();
  d.Act(3, 5);
  d.Nop(20);
  ExpectViolation([&] { d.Act(3, 6); },
                  {"ACTIVE bank 3", "open bank", "row 5"});
}

TEST(SdramChecker, Trp) {
  Driver d;
  d.PowerUp();
  d.Act(0, 5);
  d.Nop(10);
  d.Pre(0);
  ExpectViolation([&] { d.Act(0, 6); }, {"ACTIVE bank 0", "tRP"});
}

TEST(SdramChecker, TrasMin) {
  Driver d;
  d.PowerUp();
  d.Act(2, 5);
  d.Nop(2);
  ExpectViolation([&] { d.Pre(2); }, {"PRECHARGE bank 2", "tRAS", "needs 5"});
}

TEST(SdramChecker, TrasMax) {
  Driver d;
  d.PowerUp();
  d.Act(1, 5);
  // Refreshes cannot run with a row open, so this starves refresh first;
  // the limit that trips is the one that is reached first.
  ExpectViolation([&] { d.Nop(20000); }, {"refresh starvation"});
  SdramTiming t;
  t.tras_max_ns = 100 * t.tck_ns;  // a shorter part, to reach tRAS max alone
  Driver e(t);
  e.PowerUp();
  e.Act(1, 5);
  e.Nop(100);
  ExpectViolation([&] { e.Nop(); }, {"open row bank 1", "tRAS max"});
}

TEST(SdramChecker, Trc) {
  SdramTiming t;
  t.tras_min_ns = 15;  // so that PRECHARGE and tRP fit inside tRC
  Driver d(t);
  d.PowerUp();
  d.Act(0, 5);
  d.Nop(1);
  d.Pre(0);
  d.Nop(2);
  ExpectViolation([&] { d.Act(0, 6); }, {"ACTIVE bank 0", "tRC", "needs 8"});
}

TEST(SdramChecker, Trrd) {
  Driver d;
  d.PowerUp();
  d.Act(0, 5);
  ExpectViolation([&] { d.Act(1, 5); }, {"ACTIVE bank 1", "tRRD"});
}

TEST(SdramChecker, Twr) {
  Driver d;
  d.PowerUp();
  d.Act(0, 5);
  d.Nop(4);
  d.WriteBurst(0, 0, {1, 2, 3, 4, 5, 6, 7, 8});
  ExpectViolation([&] { d.Pre(0); }, {"PRECHARGE bank 0", "tWR"});
}

TEST(SdramChecker, Trfc) {
  Driver d;
  d.PowerUp();
  d.Refresh();
  d.Nop(3);
  ExpectViolation([&] { d.Act(0, 0); }, {"ACTIVE bank 0", "tRFC", "needs 9"});
}

TEST(SdramChecker, Tmrd) {
  Driver d;
  const SdramCycles& c = d.chip.cycles();
  d.Nop(static_cast<int>(c.power_up));
  d.PreAll();
  d.Nop(c.trp - 1);
  d.Refresh();
  d.Nop(c.trfc - 1);
  d.Refresh();
  d.Nop(c.trfc - 1);
  d.LoadMode(Mode(3, 2));
  ExpectViolation([&] { d.Act(0, 0); }, {"ACTIVE bank 0", "tMRD"});
}

TEST(SdramChecker, RefreshWithARowOpen) {
  Driver d;
  d.PowerUp();
  d.Act(2, 0);
  d.Nop(10);
  ExpectViolation([&] { d.Refresh(); }, {"AUTO REFRESH bank 2", "open row"});
}

TEST(SdramChecker, RefreshStarvation) {
  Driver d;
  d.PowerUp();
  const SdramCycles& c = d.chip.cycles();
  // The power-up's second refresh was tRFC + tMRD - 1 edges ago.
  int64_t last = d.chip.cycle() - (c.trfc + c.tmrd - 1);
  // Refreshing every tREFI exactly is enough, for as long as it goes on.
  for (int i = 0; i < 5; ++i) {
    d.Nop(static_cast<int>(last + c.trefi - d.chip.cycle() - 1));
    d.Refresh();
    last = d.chip.cycle();
  }
  EXPECT_EQ(d.chip.stats().refreshes, 2u + 5u);
  d.Nop(static_cast<int>(c.trefi));
  // One edge more without one: starved.
  const std::string at = "cycle " + std::to_string(last + c.trefi + 1);
  ExpectViolation([&] { d.Nop(); }, {"refresh starvation", "1041", at});
}

TEST(SdramChecker, BusContention) {
  Driver d;
  d.PowerUp();
  d.Act(0, 0);
  d.Nop(1);
  d.Read(0, 0);
  d.Nop(1);
  d.Drive(0x1234);  // the chip drives the first word now
  ExpectViolation([&] { d.Nop(); }, {"DQ", "contention"});
}

TEST(SdramChecker, WriteDataNotDriven) {
  Driver d;
  d.PowerUp();
  d.Act(0, 0);
  d.Nop(1);
  ExpectViolation([&] { d.Write(0, 0); }, {"WRITE bank 0", "not driven"});
}

TEST(SdramChecker, ModeRegisterFields) {
  for (int bad : {int{Mode(3, 1)}, int{Mode(4, 2)}, Mode(3, 2) | 8,
                  Mode(3, 2) | 1 << 11}) {
    Driver d;
    const SdramCycles& c = d.chip.cycles();
    d.Nop(static_cast<int>(c.power_up));
    d.PreAll();
    d.Nop(c.trp - 1);
    d.Refresh();
    d.Nop(c.trfc - 1);
    d.Refresh();
    d.Nop(c.trfc - 1);
    ExpectViolation([&] { d.LoadMode(bad); }, {"LOAD MODE REGISTER"});
  }
  // CAS latency 2 is rated down to 7.5 ns only.
  SdramTiming t;
  t.tck_ns = 7.0;
  Driver d(t);
  ExpectViolation([&] { d.PowerUp(Mode(3, 2)); },
                  {"LOAD MODE REGISTER", "CAS latency 2", "tCK"});
}

TEST(SdramChecker, AutoPrechargeBeforeTras) {
  Driver d;
  d.PowerUp(Mode(0, 2));  // BL 1: the internal precharge one edge on
  d.Act(1, 3);
  d.Nop(1);
  d.Read(1, 0, true);
  ExpectViolation([&] { d.Nop(); }, {"auto precharge bank 1", "tRAS"});
}

TEST(SdramChecker, CkeLowAfterPowerUp) {
  Driver d;
  d.PowerUp();
  SdramPins p;
  p.cke = false;
  ExpectViolation([&] { d.chip.Clock(p); }, {"CKE"});
}

TEST(SdramChecker, StaysStoppedAfterAViolation) {
  Driver d;
  d.PowerUp();
  ExpectViolation([&] { d.Read(0, 0); }, {"no open row"});
  EXPECT_THROW(d.Nop(), SdramViolation);
}

}  // namespace
}  // namespace vrc::sim
