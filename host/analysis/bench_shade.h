// SPDX-License-Identifier: MIT
// Shading and MIP in `vrc bench` (issue 28): the software engine's shaded
// render and its MIP side by side with its plain composite of the same
// scene and view, per view; the issue asks a shaded render for at least
// half the plain one's speed and a MIP for at least its speed.
#ifndef VRC_HOST_ANALYSIS_BENCH_SHADE_H_
#define VRC_HOST_ANALYSIS_BENCH_SHADE_H_

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "host/analysis/bench.h"

namespace vrc::host {

struct ShadeBenchRow {
  std::string view;  // "+z" or "AZ,EL"
  bool skip = true;
  int threads = 1;
  // Median seconds a render: composite, shaded composite, MIP.
  double plain_seconds = 0, shaded_seconds = 0, mip_seconds = 0;
  double shaded_speed = 0;  // plain / shaded (target >= 0.5)
  double mip_speed = 0;     // plain / mip (target >= 1)
  // Samples read over samples inside: composite, MIP.
  double plain_visited = 0, mip_visited = 0;
};

struct ShadeBenchOptions {
  std::vector<std::string> views = {"+z", "35,25", "60,40"};
  std::vector<bool> skip = {true, false};
  std::vector<int> threads = {1, 2};
  int runs = 5;  // rounds: a batch of each of the three in turn
  double batch_seconds = 0.05;
  std::function<void(double)> progress;
};

// The walnut (16-bit CT) through a map that hides the air (a surface: few
// visible samples a ray) and through the gray preset (every sample visible,
// each shaded: the worst case), when data_dir holds it; else the generated
// sphere through the gray preset.
std::vector<BenchScene> ShadeScenes(const std::string& data_dir);
std::vector<ShadeBenchRow> RunShadeBench(const BenchScene& scene,
                                         const ShadeBenchOptions& o);
std::string ShadeBenchText(const std::vector<ShadeBenchRow>& rows,
                           const BenchScene& scene);

}  // namespace vrc::host

#endif  // VRC_HOST_ANALYSIS_BENCH_SHADE_H_
