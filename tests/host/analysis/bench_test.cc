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

}  // namespace
}  // namespace vrc::host
