// SPDX-License-Identifier: MIT
#include "host/analysis/bench_shade.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "host/core/view.h"
#include "host/engines/renderer.h"

namespace vrc::host {

std::vector<BenchScene> ShadeScenes(const std::string& data_dir) {
  std::vector<BenchScene> scenes = BenchScenes(128, data_dir);
  for (BenchScene& s : scenes) {
    if (s.name == "walnut") {
      BenchScene surface = s;
      surface.name = "walnut (air clear)";
      // The shell and kernel opaque enough to show a surface.
      surface.map = CutoffMap(16, 12000);
      s.name = "walnut (gray)";
      return {surface, s};
    }
  }
  return {scenes[0]};
}

std::vector<ShadeBenchRow> RunShadeBench(const BenchScene& scene,
                                         const ShadeBenchOptions& o) {
  const Volume& vol = *scene.volume;
  const std::unique_ptr<Renderer> engine = MakeSoftwareRenderer();
  auto shade = std::make_shared<ShadeSetup>();
  shade->shade = true;
  std::vector<ShadeBenchRow> rows;
  const size_t total = o.views.size() * o.skip.size() * o.threads.size();
  for (const std::string& view : o.views) {
    for (bool skip : o.skip) {
      for (int threads : o.threads) {
        RenderParams plain;
        plain.datapath = {kStandardBits, Rounding::kTrunc};
        plain.skip = skip;
        plain.threads = threads;
        if (view[0] == '+' || view[0] == '-') {
          plain.dir = ParseDirection(view, "view");
        } else {
          const size_t comma = view.find(',');
          plain.view = BasisFromAngles(std::stod(view.substr(0, comma)),
                                       std::stod(view.substr(comma + 1)));
        }
        RenderParams shaded = plain, mip = plain;
        shaded.shade = shade;
        mip.mode = RenderMode::kMip;
        mip.want_values = false;  // the picture, as `vrc render` without --values-out
        const RenderStats sp = engine->Render(vol, scene.map, plain).stats;
        const RenderStats sm = engine->Render(vol, scene.map, mip).stats;
        std::vector<double> tp, ts, tm;
        for (int r = 0; r < o.runs; ++r) {
          tp.push_back(TimeBatch([&] { engine->Render(vol, scene.map, plain); },
                                 o.batch_seconds));
          ts.push_back(
              TimeBatch([&] { engine->Render(vol, scene.map, shaded); },
                        o.batch_seconds));
          tm.push_back(TimeBatch([&] { engine->Render(vol, scene.map, mip); },
                                 o.batch_seconds));
        }
        ShadeBenchRow row;
        row.view = view;
        row.skip = skip;
        row.threads = threads;
        row.plain_seconds = Median(tp);
        row.shaded_seconds = Median(ts);
        row.mip_seconds = Median(tm);
        row.shaded_speed = row.plain_seconds / row.shaded_seconds;
        row.mip_speed = row.plain_seconds / row.mip_seconds;
        row.plain_visited = static_cast<double>(sp.samples_visited) /
                            static_cast<double>(sp.samples_total);
        row.mip_visited = static_cast<double>(sm.samples_visited) /
                          static_cast<double>(sm.samples_total);
        rows.push_back(row);
        if (o.progress) o.progress(static_cast<double>(rows.size()) / total);
      }
    }
  }
  return rows;
}

std::string ShadeBenchText(const std::vector<ShadeBenchRow>& rows,
                           const BenchScene& scene) {
  const auto& d = scene.volume->dims();
  std::string s;
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "\nshading and MIP, software (%s), %s %ux%ux%u, 12 bits trunc, "
      "headlight, material 0.2,0.7,0.3,20\n"
      "(median ms a render, the three in turn batch by batch; speed: "
      "composite's time over theirs; issue 28's targets: shaded >= 0.5, "
      "mip >= 1)\n",
      SoftwareIsaName(), scene.name.c_str(), d[0], d[1], d[2]);
  s += buf;
  std::snprintf(buf, sizeof buf, "%-8s %5s %3s %12s %10s %8s %8s %8s %10s\n",
                "view", "skip", "thr", "composite ms", "shaded ms", "mip ms",
                "shaded", "mip", "read c/mip");
  s += buf;
  int shaded_ok = 0, mip_ok = 0;
  for (const ShadeBenchRow& r : rows) {
    shaded_ok += r.shaded_speed >= 0.5;
    mip_ok += r.mip_speed >= 1;
    std::snprintf(
        buf, sizeof buf,
        "%-8s %5s %3d %12.2f %10.2f %8.2f %8.3f %8.3f %4.2f/%4.2f%s%s\n",
        r.view.c_str(), r.skip ? "on" : "off", r.threads, r.plain_seconds * 1e3,
        r.shaded_seconds * 1e3, r.mip_seconds * 1e3, r.shaded_speed,
        r.mip_speed, r.plain_visited, r.mip_visited,
        r.shaded_speed >= 0.5 ? "" : "  shaded below 0.5",
        r.mip_speed >= 1 ? "" : "  mip below 1");
    s += buf;
  }
  std::snprintf(
      buf, sizeof buf,
      "targets: shaded >= 0.5 holds in %d of %zu rows, mip >= 1 in %d of %zu\n",
      shaded_ok, rows.size(), mip_ok, rows.size());
  s += buf;
  return s;
}

}  // namespace vrc::host
