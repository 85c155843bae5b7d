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
#include "tests/raycast/sdram_replay.h"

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

// A frame's model that starts part way through the controller's refresh
// period (first_refresh_due): its first PRECHARGE ALL and REFRESH come at
// that edge, not REFI + 1, the next a REFI later; a request waiting then is
// taken after the refresh's tRFC.
TEST(SdramCtrlModel, TheFirstRefreshFallsDueWhereTheFrameSays) {
  SdramCtrlConfig cfg;
  cfg.timing.tck_ns = 7.5;
  const int64_t refi = SdramCtrlModel(cfg).refresh_interval();
  for (const int64_t due : {int64_t{0}, int64_t{40}, refi}) {
    SCOPED_TRACE("due " + std::to_string(due));
    cfg.first_refresh_due = due;
    SdramCtrlModel model(cfg);
    std::vector<SdramCommand> log;
    model.set_log(&log);
    const int64_t first = due ? due : refi + 1;
    int64_t data = 0;
    const int64_t taken = model.Request(first, false, 0, &data);
    model.IdleUntil(first + refi + 1);
    std::vector<int64_t> refreshes;
    for (const SdramCommand& c : log) {
      if (c.kind == SdramCommand::kPrechargeAll) refreshes.push_back(c.edge);
    }
    ASSERT_EQ(refreshes.size(), 2u);
    EXPECT_EQ(refreshes[0], first);
    EXPECT_EQ(refreshes[1], first + refi);
    EXPECT_GT(taken, first + 2);  // behind PRECHARGE ALL, tRP, REFRESH, tRFC
  }
}

}  // namespace
}  // namespace vrc::test
