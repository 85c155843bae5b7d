// SPDX-License-Identifier: MIT
#include "host/analysis/bench_fresh.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/analysis/bench.h"
#include "host/core/error.h"
#include "host/core/subprocess.h"

namespace vrc::host {

namespace {

// One `vrc render --json` process on `threads` threads: its render's seconds.
double RenderOnce(const FreshBenchOptions& o, int threads) {
  std::vector<std::string> args = {o.exe, "render", o.volume, "--json", "--threads",
                                   std::to_string(threads)};
  args.insert(args.end(), o.args.begin(), o.args.end());
  const int status = RunLogged(args, o.scratch);
  std::ifstream in(o.scratch);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '{') continue;  // stderr's notes
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (status == 0 && j.is_object() && j.contains("seconds")) {
      return j["seconds"].get<double>();
    }
  }
  throw Error("bench: `vrc render " + o.volume + " --json` exited " +
              std::to_string(status) + " without its figures (see " + o.scratch + ")");
}

}  // namespace

FreshBenchRow RunFreshBench(const FreshBenchOptions& o) {
  FreshBenchRow r;
  r.volume = o.volume;
  for (const std::string& a : o.args) r.args += (r.args.empty() ? "" : " ") + a;
  r.processes = o.processes;
  std::vector<double> one, two, ratio;
  for (int i = 0; i < o.processes; ++i) {
    // Which goes first alternates, so that neither always follows the other.
    double a = 0, b = 0;
    if (i % 2 == 0) {
      a = RenderOnce(o, 1);
      b = RenderOnce(o, 2);
    } else {
      b = RenderOnce(o, 2);
      a = RenderOnce(o, 1);
    }
    one.push_back(a);
    two.push_back(b);
    ratio.push_back(b / a);
    if (o.progress) o.progress(static_cast<double>(i + 1) / o.processes);
  }
  std::remove(o.scratch.c_str());
  r.one_median = Median(one);
  r.two_median = Median(two);
  r.ratio = Median(ratio);
  return r;
}

std::string FreshBenchText(const std::vector<FreshBenchRow>& rows) {
  std::string s =
      "\na fresh process (vrc render --json), one thread against two, each the "
      "render's own seconds\n(medians of the processes; target: two threads "
      "never slower than one)\n";
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-28s %-10s %9s %10s %10s %8s %9s\n", "volume", "options",
                "processes", "1 thr ms", "2 thr ms", "2/1", "pairs 2/1");
  s += buf;
  for (const FreshBenchRow& r : rows) {
    const std::string name = r.volume.size() > 28 ? r.volume.substr(r.volume.size() - 28)
                                                  : r.volume;
    const double medians = r.one_median > 0 ? r.two_median / r.one_median : 0;
    std::snprintf(buf, sizeof buf, "%-28s %-10s %9d %10.3f %10.3f %7.3f%s %9.3f\n",
                  name.c_str(), r.args.c_str(), r.processes, r.one_median * 1e3,
                  r.two_median * 1e3, medians, medians > 1 ? "!" : " ", r.ratio);
    s += buf;
    s += std::string("  two threads in a fresh process: ") +
         (medians <= 1 ? "holds" : "MISSED") + " (target 2/1 <= 1)\n";
  }
  return s;
}

}  // namespace vrc::host
