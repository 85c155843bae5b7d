// SPDX-License-Identifier: MIT
// The software engine at an angle in `vrc bench` (issue 30): every scene at
// a few views, skipping against brute force and two threads against one,
// each ratio the median of rounds whose batches run back to back.
#ifndef VRC_HOST_ANALYSIS_BENCH_ANGLE_H_
#define VRC_HOST_ANALYSIS_BENCH_ANGLE_H_

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "host/analysis/bench.h"

namespace vrc::host {

struct AngleBenchRow {
  std::string scene;
  double az = 0, el = 0;
  int threads = 1;
  bool skip = false;
  double median_seconds = 0;  // a render, median of the rounds' batches
  uint64_t samples_total = 0, samples_visited = 0;
  // Median over the rounds of this row's time over brute force's (same
  // threads), and over one thread's (same skip); 0 where not measured.
  double over_brute = 0, over_one_thread = 0;
};

struct AngleBenchOptions {
  std::vector<std::pair<double, double>> angles = {{35, 25}, {60, 40}};
  std::vector<int> threads = {1, 2};
  int runs = 5;  // rounds
  double batch_seconds = 0.05;
  std::function<void(double)> progress;
};

// `scenes` and, where the walnut is among them, the walnut once more
// through its automatic map (AutoMap: the map `vrc render` takes without
// --map; a quarter of its samples lie in empty space), at every angle,
// skipping on and off, on every thread count. The blocks are built inside
// every render, as in a one-shot `vrc render` or a Python render.
std::vector<AngleBenchRow> RunAngleBench(const std::vector<BenchScene>& scenes,
                                         const AngleBenchOptions& o);
// What the machine lets two threads do: two one-thread renders of the same
// scene and view side by side (each its own engine, on its own thread,
// started together) against one alone, batch by batch in turns. Where the
// two processors share a core, caches or memory, or the host takes time
// from one of them, each render side by side takes longer than alone, and
// a render split over two threads can take no less than about half that:
// `floor` = over_alone / 2.
struct SideBySide {
  std::string scene;
  double az = 0, el = 0;
  double alone_seconds = 0, side_seconds = 0;  // medians of the rounds' batches
  double over_alone = 0;                       // median of the rounds' side / alone
  double floor = 0;                            // over_alone / 2
};
// `scene` brute force at 12 bits, one thread each, `o.runs` rounds of
// `o.batch_seconds` batches.
SideBySide RunSideBySide(const BenchScene& scene, double az, double el,
                         const AngleBenchOptions& o);

// The printed table, with the targets: skipping at most 1.03 of brute
// force; two threads at most 0.6 of one where one takes over 1 ms. With
// `machine` (over_alone > 0), what two threads can reach on this machine,
// after the two threads' verdict.
std::string AngleBenchText(const std::vector<AngleBenchRow>& rows,
                           const SideBySide& machine = SideBySide());

}  // namespace vrc::host

#endif  // VRC_HOST_ANALYSIS_BENCH_ANGLE_H_
