// SPDX-License-Identifier: MIT
// The Verilated ray-casting core itself in `vrc bench` (issue 29 item 4,
// docs/RAYCAST.md "Measured"): `--engine rtl --core raycast` on its render
// model (one evaluation a clock, no assertions) at B = 12, the 128^3 sphere
// (the gray preset) at 30,20 and, when the data folder has it, the walnut
// (128 x 96 x 114, its automatic map) at 35,25, skipping on. Per scene the
// frame's composited samples and clocks, and the simulation's composited
// samples a second of CPU time (std::clock: the machine may be shared) on
// one thread, the frame rendered a second time so that the volume's upload
// is not in it.
#ifndef VRC_HOST_ANALYSIS_BENCH_RAYCAST_RTL_H_
#define VRC_HOST_ANALYSIS_BENCH_RAYCAST_RTL_H_

#include <cstdint>
#include <string>
#include <vector>

namespace vrc::host {

struct RaycastRtlRow {
  std::string scene, view;
  uint64_t samples = 0;  // composited (the board's SAMPLES)
  uint64_t clocks = 0;   // the frame's (CYCLES)
  double cpu_seconds = 0;  // the second render, image read back included
  double samples_per_second() const { return cpu_seconds > 0 ? samples / cpu_seconds : 0; }
  double clocks_per_sample() const { return samples ? double(clocks) / samples : 0; }
};

// Empty when no 12-bit ray-casting model is built.
std::vector<RaycastRtlRow> RunRaycastRtlBench(const std::string& data_dir);
std::string RaycastRtlBenchText(const std::vector<RaycastRtlRow>& rows);

}  // namespace vrc::host

#endif  // VRC_HOST_ANALYSIS_BENCH_RAYCAST_RTL_H_
