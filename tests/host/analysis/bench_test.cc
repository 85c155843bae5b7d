// SPDX-License-Identifier: MIT
// bench's batch timing (host/analysis/bench.h), its rows of views along an
// axis (host/analysis/bench_axis.h) and its angle rows (host/analysis/bench_angle.h).
#include "host/analysis/bench.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "host/analysis/bench_angle.h"
#include "host/analysis/bench_axis.h"
#include "host/analysis/bench_fresh.h"
#include "host/core/error.h"
#include "host/io/generate.h"

namespace vrc::host {
namespace {

TEST(Bench, BatchRepeatsAFastRenderUntilLongEnough) {
  uint64_t n = 0;
  int calls = 0;
  const double per = TimeBatch(
      [&] {
        ++calls;
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      },
      0.02, &n);
  EXPECT_EQ(n, static_cast<uint64_t>(calls));
  EXPECT_GE(calls, 2);
  EXPECT_LE(calls, 40);  // each call sleeps at least 0.5 ms
  EXPECT_GE(per, 0.0005);
  EXPECT_GE(per * calls, 0.02);
  // A zero batch is one call.
  calls = 0;
  TimeBatch([&] { ++calls; }, 0, &n);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(n, 1u);
}

// Every default view is along an axis, each row names the --dir its view
// equals, and a view that is not along an axis gets no row.
TEST(Bench, AxisRowsNameTheirDirections) {
  AxisBenchOptions o;
  o.views = DefaultAxisViews();
  ASSERT_EQ(o.views.size(), 7u);
  o.views.emplace_back("--view 30,0", BasisFromAngles(30, 0));
  o.threads = {1};
  o.runs = 1;
  o.batch_seconds = 0;
  const std::vector<BenchScene> scenes = {BenchScenes(16, "")[0]};
  const std::vector<AxisBenchRow> rows = RunAxisBench(scenes, o);
  ASSERT_EQ(rows.size(), 14u);  // 7 views, skipping off and on
  const char* dirs[] = {"+z", "+x", "-z", "-x", "-y", "+y", "-z"};
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].view, o.views[i % 7].first);
    EXPECT_EQ(rows[i].dir, dirs[i % 7]) << rows[i].view;
    EXPECT_EQ(rows[i].skip, i >= 7);
    EXPECT_GT(rows[i].view_seconds, 0);
    EXPECT_GT(rows[i].dir_seconds, 0);
    EXPECT_GT(rows[i].general_seconds, 0);
  }
  const std::string text = AxisBenchText(rows);
  EXPECT_NE(text.find("--basis 0,65536,0,65536,0,0,0,0,-65536"), std::string::npos) << text;
  EXPECT_EQ(text.find("30,0"), std::string::npos) << text;
}

// A sphere and the same sphere named "walnut" (so that its automatic-map
// twin is added): every scene, angle, skip and thread count one row, the
// ratios filled where they are defined and in range, the counts a render's.
TEST(Bench, AngleRowsCoverEveryConfiguration) {
  SphereOptions so;
  so.dims = {40, 40, 40};
  so.radius = 8;
  BenchScene a{"sphere", std::make_shared<Volume>(GenerateSphere(so)), PresetMap("gray", 16)};
  BenchScene w = a;
  w.name = "walnut";
  w.map = CutoffMap(16, 30000);  // a ball inside empty space
  AngleBenchOptions o;
  o.angles = {{35, 25}};
  o.threads = {1, 2};
  o.runs = 2;
  o.batch_seconds = 0;
  const std::vector<AngleBenchRow> rows = RunAngleBench({a, w}, o);
  ASSERT_EQ(rows.size(), 3u * 2 * 2);  // sphere, walnut, walnut_auto
  EXPECT_EQ(rows.back().scene, "walnut_auto");
  for (const AngleBenchRow& r : rows) {
    const std::string what = r.scene + (r.skip ? " skip" : " brute") + " threads " +
                             std::to_string(r.threads);
    EXPECT_GT(r.median_seconds, 0) << what;
    EXPECT_GT(r.samples_total, 0u) << what;
    EXPECT_LE(r.samples_visited, r.samples_total) << what;
    if (!r.skip) {
      EXPECT_EQ(r.samples_visited, r.samples_total) << what;
    }
    EXPECT_EQ(r.over_brute > 0, r.skip) << what;
    EXPECT_EQ(r.over_one_thread > 0, r.threads == 2) << what;
    EXPECT_LT(r.over_brute, 100) << what;
    EXPECT_LT(r.over_one_thread, 100) << what;
  }
  // The cut-off sphere skips: fewer samples visited than inside.
  EXPECT_LT(rows[6].samples_visited, rows[6].samples_total);
  const std::string text = AngleBenchText(rows);
  EXPECT_NE(text.find("walnut_auto"), std::string::npos);
  EXPECT_NE(text.find("skip/brute"), std::string::npos);
}

// The verdicts under the angle rows: the worst row of each target, and
// whether it holds.
TEST(Bench, AngleVerdictsNameTheWorstRow) {
  std::vector<AngleBenchRow> rows(4);
  for (AngleBenchRow& r : rows) {
    r.scene = "walnut_auto";
    r.az = 35;
    r.el = 25;
    r.median_seconds = 0.004;
  }
  rows[1].skip = rows[3].skip = true;
  rows[2].threads = rows[3].threads = 2;
  rows[1].over_brute = 0.78;
  rows[3].over_brute = 0.84;  // the worst, above 0.80
  rows[2].over_one_thread = 0.55;
  rows[3].over_one_thread = 0.58;
  std::string text = AngleBenchText(rows);
  EXPECT_NE(text.find("skipping against brute force: worst 0.840 (walnut_auto at 35,25 on 2 "
                      "threads): holds"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("empty: worst 0.840 (walnut_auto at 35,25 on 2 threads): MISSED"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("two threads against one: worst 0.580"), std::string::npos) << text;
  EXPECT_NE(text.find("on 2 threads): holds (target 2/1"), std::string::npos) << text;
  rows[3].over_brute = 1.05;
  rows[3].over_one_thread = 0.7;
  text = AngleBenchText(rows);
  EXPECT_NE(text.find("worst 1.050 (walnut_auto at 35,25 on 2 threads): MISSED (target "
                      "skip/brute <= 1.03"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("worst 0.700 (walnut_auto at 35,25 on 2 threads): MISSED"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("the machine:"), std::string::npos) << text;
  // With the machine's side-by-side figure: what two threads can reach.
  SideBySide m;
  m.scene = "walnut";
  m.az = 35;
  m.el = 25;
  m.alone_seconds = 0.005;
  m.side_seconds = 0.006;
  m.over_alone = 1.2;
  m.floor = 0.6;
  text = AngleBenchText(rows, m);
  EXPECT_NE(text.find("the machine: two one-thread renders side by side (walnut at 35,25, "
                      "brute force) each took 1.200 of one alone (6.000 ms against 5.000 "
                      "ms), so a render on two threads can reach about 0.600 of one"),
            std::string::npos)
      << text;
}

// Two one-thread renders side by side: each batch measured, the ratio the
// median of the rounds', the floor half of it.
TEST(Bench, SideBySideTimesTwoRendersAtOnce) {
  SphereOptions so;
  so.dims = {32, 32, 32};
  so.radius = 10;
  const BenchScene a{"sphere", std::make_shared<Volume>(GenerateSphere(so)),
                     PresetMap("gray", 16)};
  AngleBenchOptions o;
  o.runs = 3;
  o.batch_seconds = 0.01;
  const SideBySide r = RunSideBySide(a, 35, 25, o);
  EXPECT_EQ(r.scene, "sphere");
  EXPECT_EQ(r.az, 35);
  EXPECT_GT(r.alone_seconds, 0);
  EXPECT_GT(r.side_seconds, 0);
  // Two renders at once are not 20 times faster or slower than one.
  EXPECT_GT(r.over_alone, 0.05);
  EXPECT_LT(r.over_alone, 20);
  EXPECT_DOUBLE_EQ(r.floor, r.over_alone / 2);
}

TEST(Bench, FreshRowsSayWhetherTwoThreadsHelp) {
  FreshBenchRow r;
  r.volume = "walnut.vvd";
  r.args = "--view 35,25";
  r.processes = 15;
  r.one_median = 0.004;
  r.two_median = 0.003;
  r.ratio = 0.74;
  FreshBenchRow slow = r;
  slow.two_median = 0.0045;
  const std::string text = FreshBenchText({r, slow});
  const size_t first = text.find("holds (target 2/1 <= 1)");
  ASSERT_NE(first, std::string::npos) << text;
  EXPECT_NE(text.find("MISSED (target 2/1 <= 1)", first), std::string::npos) << text;
  EXPECT_NE(text.find("1.125!"), std::string::npos) << text;
  // A binary that does not run is an error, not a row of zeros.
  FreshBenchOptions o;
  o.exe = "/nonexistent/vrc";
  o.volume = "walnut.vvd";
  o.processes = 1;
  o.scratch = ::testing::TempDir() + "/fresh.log";
  EXPECT_THROW(RunFreshBench(o), Error);
}

}  // namespace
}  // namespace vrc::host
