// SPDX-License-Identifier: MIT
#include "host/analysis/bench_raycast_rtl.h"

#include <cstdio>
#include <ctime>
#include <memory>

#include "host/analysis/bench.h"
#include "host/core/auto_map.h"
#include "host/core/view.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_rc_engine.h"

namespace vrc::host {

std::vector<RaycastRtlRow> RunRaycastRtlBench(const std::string& data_dir) {
  std::vector<RaycastRtlRow> rows;
  constexpr int kBits = 12;
  if (!RtlRaycastWidthAvailable(kBits)) return rows;
  for (BenchScene& s : BenchScenes(128, data_dir)) {
    std::string view;
    if (s.name == "sphere128") {
      view = "30,20";
    } else if (s.name == "walnut") {
      view = "35,25";
      s.map = AutoMap(*s.volume);
    } else {
      continue;
    }
    RenderParams p;
    p.datapath = {kBits, Rounding::kTrunc};
    p.view = ParseView(view);
    p.skip = true;
    p.threads = 1;
    // The first render uploads the volume; the second is the frame alone.
    std::unique_ptr<Renderer> rc = MakeRtlRaycastRenderer();
    rc->Render(*s.volume, s.map, p);
    const std::clock_t t0 = std::clock();
    const RenderResult r = rc->Render(*s.volume, s.map, p);
    RaycastRtlRow row;
    row.cpu_seconds = double(std::clock() - t0) / CLOCKS_PER_SEC;
    row.scene = s.name == "walnut" ? "walnut128" : s.name;
    row.view = view;
    row.samples = r.stats.samples_visited;
    row.clocks = r.stats.cycles;
    rows.push_back(row);
  }
  return rows;
}

std::string RaycastRtlBenchText(const std::vector<RaycastRtlRow>& rows) {
  if (rows.empty()) return "\nThe Verilated ray-casting core: no 12-bit model built.\n";
  std::string t =
      "\nThe Verilated ray-casting core (--engine rtl --core raycast, render model, B = 12, "
      "skipping on), one thread, CPU time:\n";
  char buf[320];
  for (const RaycastRtlRow& r : rows) {
    std::snprintf(buf, sizeof buf,
                  "  %-10s %-6s %9llu samples, %10llu clocks (%.2f a sample), %.2f s CPU: "
                  "%.3f M samples/s, %.2f M clocks/s\n",
                  r.scene.c_str(), r.view.c_str(), static_cast<unsigned long long>(r.samples),
                  static_cast<unsigned long long>(r.clocks), r.clocks_per_sample(),
                  r.cpu_seconds, r.samples_per_second() / 1e6,
                  r.cpu_seconds > 0 ? r.clocks / r.cpu_seconds / 1e6 : 0.0);
    t += buf;
  }
  return t;
}

}  // namespace vrc::host
