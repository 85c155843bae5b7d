// SPDX-License-Identifier: MIT
// bench's batch timing (host/analysis/bench.h) and its rows of views along
// an axis (host/analysis/bench_axis.h).
#include "host/analysis/bench.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "host/analysis/bench_axis.h"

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

}  // namespace
}  // namespace vrc::host
