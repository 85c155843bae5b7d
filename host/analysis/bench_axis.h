// SPDX-License-Identifier: MIT
// Views along an axis in `vrc bench` (issue 30): a view whose basis is a
// signed permutation (--view 0,0, 90,0, ..., a permuted --basis) takes the
// --dir path (RenderAlongAxis) and must run within 10 % of the --dir render
// of its direction; the general view path of the same view is timed beside
// them, for the record. The software engine, 12 bits trunc, brute force and
// with skipping (the min-max blocks built once, as the viewer keeps them).
#ifndef VRC_HOST_ANALYSIS_BENCH_AXIS_H_
#define VRC_HOST_ANALYSIS_BENCH_AXIS_H_

#include <functional>
#include <string>
#include <vector>

#include "host/analysis/bench.h"
#include "host/core/view.h"

namespace vrc::host {

struct AxisBenchRow {
  std::string scene, view;  // "--view 0,0", "--basis ..."
  std::string dir;          // the --dir it equals ("+z")
  int threads = 1;
  bool skip = false;
  double view_seconds = 0, dir_seconds = 0, general_seconds = 0;  // medians
  double ratio = 0;  // view over --dir, the median of the rounds' ratios
  double general_ratio = 0;  // the general path over --dir, likewise
};

struct AxisBenchOptions {
  // The views measured: named views and one permuted basis.
  std::vector<std::pair<std::string, ViewBasis>> views;
  std::vector<int> threads = {1, 2};
  int runs = 5;  // rounds: a batch each of the general path, then the view and the --dir in turns
  double batch_seconds = 0.05;
  std::function<void(double)> progress;
};

// The default views: --view 0,0 90,0 180,0 -90,0 0,90 0,-90 and the basis
// U = +y, V = +x, D = -z (transposed, and reversed along its rays).
std::vector<std::pair<std::string, ViewBasis>> DefaultAxisViews();

// Measures every view, thread count and skip setting on each scene.
std::vector<AxisBenchRow> RunAxisBench(const std::vector<BenchScene>& scenes,
                                       const AxisBenchOptions& o);
// The printed table (target: ratio <= 1.10).
std::string AxisBenchText(const std::vector<AxisBenchRow>& rows);

}  // namespace vrc::host

#endif  // VRC_HOST_ANALYSIS_BENCH_AXIS_H_
