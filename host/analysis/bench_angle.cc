// SPDX-License-Identifier: MIT
#include "host/analysis/bench_angle.h"

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "host/core/auto_map.h"
#include "host/core/view.h"
#include "host/engines/renderer.h"

namespace vrc::host {

std::vector<AngleBenchRow> RunAngleBench(const std::vector<BenchScene>& scenes,
                                         const AngleBenchOptions& o) {
  std::vector<BenchScene> all = scenes;
  for (const BenchScene& s : scenes) {
    if (s.name != "walnut") continue;
    BenchScene w = s;
    w.name = "walnut_auto";
    w.map = AutoMap(*s.volume);
    all.push_back(w);
  }
  const std::unique_ptr<Renderer> engine = MakeSoftwareRenderer();
  std::vector<AngleBenchRow> rows;
  const size_t total = all.size() * o.angles.size();
  size_t done = 0;
  for (const BenchScene& sc : all) {
    for (const auto& [az, el] : o.angles) {
      // The configurations: skip x threads, [skip][thread index].
      const size_t nt = o.threads.size();
      std::vector<RenderParams> p(2 * nt);
      std::vector<AngleBenchRow> r(2 * nt);
      for (int skip = 0; skip < 2; ++skip) {
        for (size_t t = 0; t < nt; ++t) {
          RenderParams& q = p[skip * nt + t];
          q.datapath = {kStandardBits, Rounding::kTrunc};
          q.view = BasisFromAngles(az, el);
          q.skip = skip != 0;
          q.threads = o.threads[t];
          const RenderResult first = engine->Render(*sc.volume, sc.map, q);
          AngleBenchRow& row = r[skip * nt + t];
          row.scene = sc.name;
          row.az = az;
          row.el = el;
          row.threads = o.threads[t];
          row.skip = skip != 0;
          row.samples_total = first.stats.samples_total;
          row.samples_visited = first.stats.samples_visited;
        }
      }
      std::vector<std::vector<double>> secs(2 * nt), brute(2 * nt), one(2 * nt);
      for (int round = 0; round < o.runs; ++round) {
        std::vector<double> s(2 * nt);
        for (size_t c = 0; c < 2 * nt; ++c) {
          s[c] = TimeBatch([&] { engine->Render(*sc.volume, sc.map, p[c]); },
                           o.batch_seconds);
          secs[c].push_back(s[c]);
        }
        for (size_t c = 0; c < 2 * nt; ++c) {
          brute[c].push_back(s[c] / s[c % nt]);
          one[c].push_back(s[c] / s[c - c % nt]);
        }
      }
      for (size_t c = 0; c < 2 * nt; ++c) {
        r[c].median_seconds = Median(secs[c]);
        r[c].over_brute = c >= nt ? Median(brute[c]) : 0;
        r[c].over_one_thread = c % nt != 0 ? Median(one[c]) : 0;
        rows.push_back(r[c]);
      }
      if (o.progress) o.progress(static_cast<double>(++done) / total);
    }
  }
  return rows;
}

SideBySide RunSideBySide(const BenchScene& sc, double az, double el,
                         const AngleBenchOptions& o) {
  RenderParams q;
  q.datapath = {kStandardBits, Rounding::kTrunc};
  q.view = BasisFromAngles(az, el);
  q.skip = false;
  q.threads = 1;
  const std::unique_ptr<Renderer> first = MakeSoftwareRenderer();
  const std::unique_ptr<Renderer> second = MakeSoftwareRenderer();
  const auto render = [&](Renderer& e) { e.Render(*sc.volume, sc.map, q); };
  render(*first);  // warm: the volume in the caches, the pool's threads
  render(*second);
  std::vector<double> alone, side, ratio;
  for (int round = 0; round < std::max(1, o.runs); ++round) {
    const double a = TimeBatch([&] { render(*first); }, o.batch_seconds);
    // Side by side: both start together and time their own batch.
    std::atomic<int> ready{0};
    double other = 0;
    std::thread t([&] {
      ready.fetch_add(1);
      while (ready.load() < 2) {
      }
      other = TimeBatch([&] { render(*second); }, o.batch_seconds);
    });
    ready.fetch_add(1);
    while (ready.load() < 2) {
    }
    const double mine = TimeBatch([&] { render(*first); }, o.batch_seconds);
    t.join();
    const double b = (mine + other) / 2;
    alone.push_back(a);
    side.push_back(b);
    ratio.push_back(b / a);
  }
  SideBySide r;
  r.scene = sc.name;
  r.az = az;
  r.el = el;
  r.alone_seconds = Median(alone);
  r.side_seconds = Median(side);
  r.over_alone = Median(ratio);
  r.floor = r.over_alone / 2;
  return r;
}

std::string AngleBenchText(const std::vector<AngleBenchRow>& rows, const SideBySide& machine) {
  std::string s;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "\nthe software engine (%s) at an angle, 12 bits trunc, blocks "
                "built in every render\n(ratios: medians of the rounds; "
                "targets: skip/brute <= 1.03, 2 threads/1 <= 0.6 where 1 "
                "thread takes over 1 ms)\n",
                SoftwareIsaName());
  s += buf;
  std::snprintf(buf, sizeof buf, "%-14s %-7s %7s %5s %10s %8s %10s %10s\n",
                "scene", "view", "threads", "skip", "median ms", "visited",
                "skip/brute", "vs 1 thr");
  s += buf;
  // One thread's median of the same scene, view and skip, for the 1 ms rule.
  const auto one_thread = [&](const AngleBenchRow& r) {
    for (const AngleBenchRow& o : rows) {
      if (o.scene == r.scene && o.az == r.az && o.el == r.el &&
          o.skip == r.skip && o.threads == 1) {
        return o.median_seconds;
      }
    }
    return 0.0;
  };
  for (const AngleBenchRow& r : rows) {
    char view[32], skip_ratio[32] = "", thread_ratio[32] = "";
    std::snprintf(view, sizeof view, "%g,%g", r.az, r.el);
    if (r.over_brute > 0) {
      std::snprintf(skip_ratio, sizeof skip_ratio, "%.3f%s", r.over_brute,
                    r.over_brute > 1.03 ? "!" : "");
    }
    if (r.over_one_thread > 0) {
      const bool counts = one_thread(r) > 1e-3;
      std::snprintf(thread_ratio, sizeof thread_ratio, "%.3f%s",
                    r.over_one_thread,
                    counts && r.over_one_thread > 0.6 ? "!" : "");
    }
    const double visited =
        r.samples_total ? static_cast<double>(r.samples_visited) / r.samples_total : 0;
    std::snprintf(buf, sizeof buf, "%-14s %-7s %7d %5s %10.3f %8.3f %10s %10s\n",
                  r.scene.c_str(), view, r.threads, r.skip ? "on" : "off",
                  r.median_seconds * 1e3, visited, skip_ratio, thread_ratio);
    s += buf;
  }
  s += "(!: the target is missed; visited: samples composited over samples inside)\n";
  // The verdicts: the worst row of each target.
  double worst_skip = 0, worst_auto = 0, worst_threads = 0;
  std::string at_skip, at_auto, at_threads;
  const auto where = [](const AngleBenchRow& r) {
    char b[96];
    std::snprintf(b, sizeof b, "%s at %g,%g on %d thread%s", r.scene.c_str(), r.az, r.el,
                  r.threads, r.threads == 1 ? "" : "s");
    return std::string(b);
  };
  for (const AngleBenchRow& r : rows) {
    if (r.over_brute > worst_skip) {
      worst_skip = r.over_brute;
      at_skip = where(r);
    }
    if (r.scene == "walnut_auto" && r.over_brute > worst_auto) {
      worst_auto = r.over_brute;
      at_auto = where(r);
    }
    if (r.over_one_thread > worst_threads && one_thread(r) > 1e-3) {
      worst_threads = r.over_one_thread;
      at_threads = where(r);
    }
  }
  const auto verdict = [&](const char* what, double worst, const std::string& at,
                           bool holds, const char* target) {
    std::snprintf(buf, sizeof buf, "  %s: worst %.3f (%s): %s (target %s)\n", what, worst,
                  at.c_str(), holds ? "holds" : "MISSED", target);
    s += buf;
  };
  if (worst_skip > 0) {
    verdict("skipping against brute force", worst_skip, at_skip, worst_skip <= 1.03,
            "skip/brute <= 1.03 everywhere");
  }
  if (worst_auto > 0) {
    verdict("skipping where a quarter of the samples are empty", worst_auto, at_auto,
            worst_auto <= 0.8, "walnut_auto skip/brute <= 0.80");
  }
  if (worst_threads > 0) {
    verdict("two threads against one", worst_threads, at_threads, worst_threads <= 0.6,
            "2/1 <= 0.6 where 1 thread takes over 1 ms");
  }
  if (machine.over_alone > 0) {
    std::snprintf(buf, sizeof buf,
                  "  the machine: two one-thread renders side by side (%s at %g,%g, brute "
                  "force) each took %.3f of one alone (%.3f ms against %.3f ms), so a "
                  "render on two threads can reach about %.3f of one at best in this run\n",
                  machine.scene.c_str(), machine.az, machine.el, machine.over_alone,
                  machine.side_seconds * 1e3, machine.alone_seconds * 1e3, machine.floor);
    s += buf;
  }
  return s;
}

}  // namespace vrc::host
