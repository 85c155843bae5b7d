// SPDX-License-Identifier: MIT
// The ray-casting board's modelled frame time in `vrc bench` (issue 29,
// docs/RAYCAST.md "Modelled frame time"): a 256^3 shells phantom and, when
// the data folder has it, the walnut resampled to 256 voxels on its longest
// axis, at the views 35,25 and 60,40, on 1, 2 and 4 pipelines of the
// SystemC timing model (host/engines/systemc/raycast_timing.h), beside
// VolumePro 500's 30 frames/s at 256^3 and the 1998 boards.
#ifndef VRC_HOST_ANALYSIS_BENCH_RAYCAST_H_
#define VRC_HOST_ANALYSIS_BENCH_RAYCAST_H_

#include <functional>
#include <string>
#include <vector>

#include "host/analysis/bench.h"
#include "host/engines/systemc/raycast_timing.h"

namespace vrc::host {

struct RaycastBenchRow {
  std::string scene, view;
  std::string variant;  // "" the board as configured, else what differs
  RaycastFrame frame;
};

// RaycastBoardOptions at RaycastFpgaClock().
inline RaycastBoardOptions FpgaClockedBoard() {
  RaycastBoardOptions b;
  b.clock_hz = RaycastFpgaClock().hz;
  return b;
}

struct RaycastBenchOptions {
  uint32_t size = 256;
  std::vector<std::string> views = {"35,25", "60,40"};
  std::vector<int> pipelines = {1, 2, 4};
  // Pipelines set per row; the clock the pipeline reaches on the iCE40 in
  // `make fpga` (RaycastFpgaClock: its report, else the documented figure),
  // which `clock_source` names in the text.
  RaycastBoardOptions board = FpgaClockedBoard();
  std::string clock_source = RaycastFpgaClock().source;
  // What-if rows of the most pipelines at the first view: the SDRAM's own
  // rating (133 MHz) as the clock, tiles of 16 x 16 through 4096-line caches
  // (where the read bound holds again, docs/RAYCAST.md "The bound"), both.
  bool variants = true;
  std::function<void(double)> progress;
};

// The shells phantom (GenerateOnion, 4 shells, the outermost transparent
// under the gray preset) of size^3, the same with its innermost shell opaque
// (rays stop there); and the walnut resampled (trilinear) to
// `size` voxels on its longest axis through its automatic map, when
// data_dir holds it.
std::vector<BenchScene> RaycastScenes(uint32_t size, const std::string& data_dir);
std::vector<RaycastBenchRow> RunRaycastBench(const std::vector<BenchScene>& scenes,
                                             const RaycastBenchOptions& o);
// The table, the breakdown and the comparison with VolumePro 500 and the
// 1998 boards, each row's frame set against both.
std::string RaycastBenchText(const std::vector<RaycastBenchRow>& rows,
                             const RaycastBenchOptions& o);

}  // namespace vrc::host

#endif  // VRC_HOST_ANALYSIS_BENCH_RAYCAST_H_
