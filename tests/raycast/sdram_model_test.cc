// SPDX-License-Identifier: MIT
// The controller's timing model (sim/sdram/sdram_ctrl_model.h) held to the
// Verilated RTL controller clock for clock (the edge every request is taken,
// the edge the last data is back, the ACTIVE and REFRESH counts), and its
// commands replayed into the chip model, whose checker throws on any
// violation of the datasheet's timing.
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "Vvrc_rc_sdram.h"
#include "Vvrc_rc_sdram_cl3.h"
#include "sim/sdram/sdram_ctrl_model.h"
#include "tests/raycast/sdram_ctrl_harness.h"

namespace vrc::test {
namespace {

using sim::SdramCommand;
using sim::SdramCtrlConfig;
using sim::SdramCtrlModel;

// Requests with idle gaps between some of them (a gap of 0: presented the
// edge after the previous one was taken).
struct Timed {
  SdramRequest r;
  int gap = 0;
};

std::vector<Timed> WithGaps(std::mt19937_64& rng, const std::vector<SdramRequest>& reqs) {
  std::vector<Timed> out;
  for (const SdramRequest& r : reqs) {
    const int g = rng() % 8 == 0 ? static_cast<int>(rng() % 40)
                                 : (rng() % 200 == 0 ? static_cast<int>(rng() % 3000) : 0);
    out.push_back({r, g});
  }
  return out;
}

// Runs `stream` and a last read through the RTL and the model side by side
// and compares them.
template <class Model>
void CompareWithRtl(const sim::SdramTiming& timing, int cl, const std::vector<Timed>& stream) {
  std::vector<Timed> reqs = stream;
  reqs.push_back({});  // a read of word 0: its return is the last thing on the pins
  SdramCtrlHarness<Model> h(timing);
  ASSERT_TRUE(h.WaitInit(20000));
  // WaitInit stops one edge after the one that took the controller into its
  // run state (the edge of the LOAD MODE REGISTER): the model's edge 0.
  const int64_t origin = static_cast<int64_t>(h.cycle()) - 2;
  SdramCtrlConfig cfg;
  cfg.timing = timing;
  cfg.cas_latency = cl;
  SdramCtrlModel model(cfg);
  const sim::SdramStats before = h.chip().stats();
  int64_t last_data = 0;
  uint64_t reads = 0, mismatched = 0;
  for (size_t i = 0; i < reqs.size(); ++i) {
    for (int g = 0; g < reqs[i].gap; ++g) h.Tick();
    const int64_t arrive = static_cast<int64_t>(h.cycle()) - origin;
    int64_t data = 0;
    const int64_t want = model.Request(arrive, reqs[i].r.write, reqs[i].r.addr, &data);
    h.Submit(reqs[i].r);
    const int64_t got = static_cast<int64_t>(h.cycle()) - 1 - origin;
    if (want != got && mismatched++ < 5) {
      ADD_FAILURE() << "request " << i << " (addr " << reqs[i].r.addr << ", write "
                    << reqs[i].r.write << ", arrived at edge " << arrive
                    << "): the RTL took it at edge " << got << ", the model at " << want;
    }
    if (!reqs[i].r.write) {
      ++reads;
      last_data = data;
    }
  }
  EXPECT_EQ(mismatched, 0u);
  while (h.reads_returned() < reads) h.Tick();
  EXPECT_EQ(static_cast<int64_t>(h.cycle()) - 1 - origin, last_data)
      << "the edge the last read's data is back";
  h.Drain();
  model.IdleUntil(static_cast<int64_t>(h.cycle()) - origin);
  const sim::SdramStats& after = h.chip().stats();
  const sim::SdramCtrlStats& s = model.stats();
  EXPECT_EQ(after.activates - before.activates, s.idle_bank + s.row_conflicts);
  EXPECT_EQ(after.reads - before.reads, s.reads);
  EXPECT_EQ(after.writes - before.writes, s.writes);
  // The chip has counted the refresh of the edge it sees the command at.
  EXPECT_NEAR(static_cast<double>(after.refreshes - before.refreshes),
              static_cast<double>(s.refreshes), 1.0);
  EXPECT_GT(s.refreshes, 3u);
  EXPECT_GT(s.row_hits, 0u);
  EXPECT_GT(s.row_conflicts, 0u);
  std::printf("model = RTL over %zu requests: %llu row hits, %llu idle banks, %llu conflicts, "
              "%llu refreshes, last data at edge %lld\n",
              reqs.size(), static_cast<unsigned long long>(s.row_hits),
              static_cast<unsigned long long>(s.idle_bank),
              static_cast<unsigned long long>(s.row_conflicts),
              static_cast<unsigned long long>(s.refreshes), static_cast<long long>(last_data));
}

TEST(SdramCtrlModel, EqualsTheRtlClockForClockAt133MHz) {
  const uint64_t seed = TestSeed();
  std::mt19937_64 rng(seed);
  std::vector<SdramRequest> reqs = RandomTraffic(rng, 3000, 3);
  const std::vector<SdramRequest> seq = Sequential(rng, 0x20000, 2048, false);
  reqs.insert(reqs.end(), seq.begin(), seq.end());
  const std::vector<SdramRequest> wide = RandomTraffic(rng, 1500, 8192);
  reqs.insert(reqs.end(), wide.begin(), wide.end());
  CompareWithRtl<Vvrc_rc_sdram>(sim::SdramTiming(), 2, WithGaps(rng, reqs));
}

TEST(SdramCtrlModel, EqualsTheRtlClockForClockAt143MHzCl3) {
  const uint64_t seed = TestSeed();
  std::mt19937_64 rng(seed);
  sim::SdramTiming t;
  t.tck_ns = 7.0;
  CompareWithRtl<Vvrc_rc_sdram_cl3>(t, 3, WithGaps(rng, RandomTraffic(rng, 3000, 3)));
}

// The model's commands on the chip's pins, after the datasheet's power-up:
// command edge e reaches the chip at edge `origin + 1 + e`, origin the edge
// of the LOAD MODE REGISTER. A write drives DQ for its 8 beats. Returns the
// checker's message, or "" when it saw no violation.
std::string Replay(const sim::SdramTiming& timing, int cl,
                   const std::vector<SdramCommand>& log, int64_t end) {
  sim::SdramChip chip(timing);
  const sim::SdramCycles& c = chip.cycles();
  auto cmd = [](bool ras_n, bool cas_n, bool we_n, int ba, int a) {
    sim::SdramPins p;
    p.cs_n = false;
    p.ras_n = ras_n;
    p.cas_n = cas_n;
    p.we_n = we_n;
    p.ba = static_cast<uint8_t>(ba);
    p.a = static_cast<uint16_t>(a);
    p.dqm = 0;
    return p;
  };
  const int64_t pre_all = c.power_up, ref1 = pre_all + c.trp, ref2 = ref1 + c.trfc;
  const int64_t origin = ref2 + c.trfc;
  const int mode = (cl << 4) | 3;  // burst of 8, sequential, CAS latency cl
  size_t next = 0;
  int write_beats = 0;
  try {
    for (int64_t e = 0; e <= origin + 1 + end; ++e) {
      sim::SdramPins p;
      p.dqm = 0;
      if (e == pre_all) p = cmd(false, true, false, 0, 1024);
      if (e == ref1 || e == ref2) p = cmd(false, false, true, 0, 0);
      if (e == origin) p = cmd(false, false, false, 0, mode);
      if (next < log.size() && origin + 1 + log[next].edge == e) {
        const SdramCommand& k = log[next++];
        if (next < log.size() && log[next].edge <= k.edge) return "two commands at one edge";
        switch (k.kind) {
          case SdramCommand::kActive: p = cmd(false, true, true, k.bank, k.row); break;
          case SdramCommand::kRead: p = cmd(true, false, true, k.bank, k.col); break;
          case SdramCommand::kWrite:
            p = cmd(true, false, false, k.bank, k.col);
            write_beats = 8;
            break;
          case SdramCommand::kPrecharge: p = cmd(false, true, false, k.bank, 0); break;
          case SdramCommand::kPrechargeAll: p = cmd(false, true, false, 0, 1024); break;
          case SdramCommand::kRefresh: p = cmd(false, false, true, 0, 0); break;
        }
      }
      if (write_beats > 0) {
        p.dq_oe = true;
        p.dq = static_cast<uint16_t>(e);
        --write_beats;
      }
      chip.Clock(p);
    }
  } catch (const sim::SdramViolation& v) {
    return v.what();
  }
  if (next != log.size()) return "commands left over";
  if (chip.stats().refreshes <= 2) return "no refresh after the power-up";
  return "";
}

// Random traffic with idle gaps through a model; its command log.
std::vector<SdramCommand> ModelLog(const SdramCtrlConfig& cfg, std::mt19937_64& rng,
                                   int64_t* end) {
  SdramCtrlModel model(cfg);
  std::vector<SdramCommand> log;
  model.set_log(&log);
  int64_t edge = 0, last = 0;
  std::vector<SdramRequest> reqs = RandomTraffic(rng, 4000, 3);
  const std::vector<SdramRequest> wide = RandomTraffic(rng, 2000, 8192);
  reqs.insert(reqs.end(), wide.begin(), wide.end());
  for (const Timed& r : WithGaps(rng, reqs)) {
    edge = model.Request(edge + 1 + r.gap, r.r.write, r.r.addr, &last);
  }
  *end = last + 3000;
  model.IdleUntil(*end);
  return log;
}

TEST(SdramCtrlModel, ItsCommandsPassTheChipsChecker) {
  const uint64_t seed = TestSeed();
  std::mt19937_64 rng(seed);
  // The board's clock (100 MHz) and the part's own ratings.
  for (const auto& [tck, cl] : {std::pair<double, int>{10.0, 2}, {7.5, 2}, {7.0, 3}}) {
    SdramCtrlConfig cfg;
    cfg.timing.tck_ns = tck;
    cfg.cas_latency = cl;
    int64_t end = 0;
    const std::vector<SdramCommand> log = ModelLog(cfg, rng, &end);
    EXPECT_GT(log.size(), 6000u);
    EXPECT_EQ(Replay(cfg.timing, cl, log, end), "") << "tCK " << tck << " ns, CL " << cl;
  }
}

// The replay catches a model that gets a datasheet figure wrong: one that
// takes tRCD as one clock (5 ns) on a chip that needs two, and one whose
// refresh comes too seldom.
TEST(SdramCtrlModel, TheReplayCatchesAWrongModel) {
  std::mt19937_64 rng(1);
  SdramCtrlConfig cfg;
  cfg.timing.tck_ns = 10.0;
  SdramCtrlConfig fast_trcd = cfg;
  fast_trcd.timing.trcd_ns = 5;
  int64_t end = 0;
  std::vector<SdramCommand> log = ModelLog(fast_trcd, rng, &end);
  EXPECT_NE(Replay(cfg.timing, 2, log, end).find("tRCD violated"), std::string::npos);
  SdramCtrlConfig slow_refresh = cfg;
  slow_refresh.refresh_ns = 9000;
  log = ModelLog(slow_refresh, rng, &end);
  EXPECT_NE(Replay(cfg.timing, 2, log, end), "");
  // And the right model passes on the same traffic.
  std::mt19937_64 again(1);
  log = ModelLog(cfg, again, &end);
  EXPECT_EQ(Replay(cfg.timing, 2, log, end), "");
}

}  // namespace
}  // namespace vrc::test
