// SPDX-License-Identifier: MIT
#include "host/analysis/bench_axis.h"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "host/engines/renderer.h"

namespace vrc::host {

std::vector<std::pair<std::string, ViewBasis>> DefaultAxisViews() {
  std::vector<std::pair<std::string, ViewBasis>> v;
  for (const char* angles : {"0,0", "90,0", "180,0", "-90,0", "0,90", "0,-90"}) {
    v.emplace_back(std::string("--view ") + angles, ParseView(angles));
  }
  const char* basis = "0,65536,0,65536,0,0,0,0,-65536";
  v.emplace_back(std::string("--basis ") + basis, ParseBasis(basis));
  return v;
}

std::vector<AxisBenchRow> RunAxisBench(const std::vector<BenchScene>& scenes,
                                       const AxisBenchOptions& o) {
  const std::unique_ptr<Renderer> engine = MakeSoftwareRenderer();
  std::vector<AxisBenchRow> rows;
  const size_t total = scenes.size() * o.views.size() * o.threads.size() * 2;
  for (const BenchScene& sc : scenes) {
    const Volume& vol = *sc.volume;
    const auto blocks = std::make_shared<const MinMaxBlocks>(vol, 0);
    for (bool skip : {false, true}) {
      for (int threads : o.threads) {
        for (const auto& [name, basis] : o.views) {
          const std::optional<AxisView> ax = AsAxisView(basis);
          if (!ax) continue;
          RenderParams dir;
          dir.datapath = {kStandardBits, Rounding::kTrunc};
          dir.skip = skip;
          dir.threads = threads;
          if (skip) dir.blocks = blocks;
          dir.dir = ax->dir;
          RenderParams view = dir;
          view.view = basis;
          RenderParams general = view;
          general.axis_views = false;
          std::vector<double> tv, td, tg, ratio, general_ratio;
          const auto time_view = [&] {
            tv.push_back(TimeBatch([&] { engine->Render(vol, sc.map, view); }, o.batch_seconds));
          };
          const auto time_dir = [&] {
            td.push_back(TimeBatch([&] { engine->Render(vol, sc.map, dir); }, o.batch_seconds));
          };
          for (int r = 0; r < o.runs; ++r) {
            // The general path first (its renders leave the caches to
            // whoever comes next), then the view and the --dir in turns.
            tg.push_back(
                TimeBatch([&] { engine->Render(vol, sc.map, general); }, o.batch_seconds));
            if (r % 2 == 0) {
              time_view();
              time_dir();
            } else {
              time_dir();
              time_view();
            }
            ratio.push_back(tv.back() / td.back());
            general_ratio.push_back(tg.back() / td.back());
          }
          AxisBenchRow row;
          row.scene = sc.name;
          row.view = name;
          row.dir = ax->dir.Name();
          row.threads = threads;
          row.skip = skip;
          row.view_seconds = Median(tv);
          row.dir_seconds = Median(td);
          row.general_seconds = Median(tg);
          row.ratio = Median(ratio);
          row.general_ratio = Median(general_ratio);
          rows.push_back(row);
          if (o.progress) o.progress(static_cast<double>(rows.size()) / total);
        }
      }
    }
  }
  return rows;
}

std::string AxisBenchText(const std::vector<AxisBenchRow>& rows) {
  std::string s =
      "\nviews along an axis, software (" + std::string(SoftwareIsaName()) +
      "), 12 bits trunc: the view (its --dir path), the --dir render, the general view path\n"
      "(median ms a render; ratio: median of the rounds' view / --dir; target <= 1.10)\n";
  char buf[320];
  std::snprintf(buf, sizeof buf, "%-14s %-40s %-4s %7s %5s %9s %9s %9s %7s %9s\n", "scene",
                "view", "dir", "threads", "skip", "view ms", "dir ms", "general", "ratio",
                "general/dir");
  s += buf;
  for (const AxisBenchRow& r : rows) {
    std::snprintf(buf, sizeof buf, "%-14s %-40s %-4s %7d %5s %9.3f %9.3f %9.3f %7.3f %9.2f%s\n",
                  r.scene.c_str(), r.view.c_str(), r.dir.c_str(), r.threads,
                  r.skip ? "on" : "off", 1e3 * r.view_seconds, 1e3 * r.dir_seconds,
                  1e3 * r.general_seconds, r.ratio, r.general_ratio,
                  r.ratio <= 1.10 ? "" : "  above 1.10");
    s += buf;
  }
  return s;
}

}  // namespace vrc::host
