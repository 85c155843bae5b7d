// SPDX-License-Identifier: MIT
// A fresh process's render on one thread against two in `vrc bench` (issue
// 30): `vrc render --json` run as a new process again and again, one thread
// and two in turn, each render's own time (its "seconds") as the process
// reports it, so that starting the pool's threads, their first page faults
// and everything else a first render pays are in it.
#ifndef VRC_HOST_ANALYSIS_BENCH_FRESH_H_
#define VRC_HOST_ANALYSIS_BENCH_FRESH_H_

#include <functional>
#include <string>
#include <vector>

namespace vrc::host {

struct FreshBenchOptions {
  std::string exe;     // the vrc binary
  std::string volume;  // a volume file `vrc render` reads
  std::vector<std::string> args = {"--view", "35,25"};  // more render options
  int processes = 15;  // of each thread count
  std::string scratch;  // a file the processes' output goes to
  std::function<void(double)> progress;
};

struct FreshBenchRow {
  std::string volume, args;
  int processes = 0;
  double one_median = 0, two_median = 0;  // seconds, median of the processes
  // Median over the pairs (one process of each, back to back) of two
  // threads' time over one's.
  double ratio = 0;
};

// Throws Error when a process fails or prints no figures.
FreshBenchRow RunFreshBench(const FreshBenchOptions& o);
// The printed rows, with the target: two threads never slower than one
// (the median of the processes' times at most one thread's).
std::string FreshBenchText(const std::vector<FreshBenchRow>& rows);

}  // namespace vrc::host

#endif  // VRC_HOST_ANALYSIS_BENCH_FRESH_H_
