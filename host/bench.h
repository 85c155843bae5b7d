// Run time against error: `vrc bench` renders scenes with every engine and
// setting, times them, measures their error against maximum quality, and
// writes a table, bench.json and a plot of time against error.
#ifndef VRC_HOST_BENCH_H_
#define VRC_HOST_BENCH_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "host/map_table.h"
#include "host/renderer.h"
#include "host/volume.h"

namespace vrc::host {

// The yardstick of the speed targets: a plain scalar loop, one ray after
// another on one thread, every sample, no skipping (it ignores params.skip,
// threads and ert_threshold). Bit-exact, like the others.
std::unique_ptr<Renderer> MakeBaselineRenderer();

// A map that hides everything below `transparent_below`: grey ramp colour,
// opacity 0 below it, then rising from 1 to 64 over the rest of the range.
// With 20 on the hydrogen atom it is the skipping target's map.
MapTable CutoffMap(int bits, uint32_t transparent_below);

// A scene to measure: a volume and a map, named for the table.
struct BenchScene {
  std::string name;
  std::shared_ptr<const Volume> volume;
  MapTable map;
};

// The paper's sphere (size^3, 16-bit) through the gray preset; and, when
// `data_dir` is set, the real volumes in it (hydrogen_atom with a map that
// makes values below 20 transparent, walnut and nucleon with ramps).
std::vector<BenchScene> BenchScenes(uint32_t size, const std::string& data_dir);
// The hydrogen atom through its skipping map (values < 20 transparent).
BenchScene HydrogenScene(const std::string& data_dir);

// One measured configuration.
struct BenchRow {
  std::string scene, engine, rounding, dir;
  int bits = 0;  // 0: maximum (double)
  bool skip = false;
  double ert = 0;               // lossy threshold, 0: off
  double median_seconds = 0;    // over the runs
  double min_seconds = 0;
  uint64_t samples_total = 0, samples_visited = 0;
  double samples_per_second = 0;  // samples_total / median (brute-force rate)
  double er_percent = 0;          // against maximum quality, same scene
  double visited_per_second = 0;  // samples_visited / median
  bool blocks_cached = true;      // skip rows: min-max blocks built once
  uint64_t bus_writes = 0;        // rtl only
  bool pareto = false;            // on the time-error front of its scene
};

struct BenchOptions {
  uint32_t size = 128;
  int runs = 5;
  bool quick = false;     // fewer configurations and runs
  std::string data_dir;   // real volumes from here when not empty
  std::string out_dir;    // bench.json, bench.png (empty: none)
  bool rtl = true;        // include the RTL engine where a model is built
  std::function<void(double)> progress;
};

struct BenchReport {
  std::vector<BenchRow> rows;
  // The ratios the targets speak of (0 when not measured).
  // software's slowest direction against the scalar loop's fastest, brute
  // force, 12 bits trunc, on the sphere
  double software_over_scalar = 0;
  double slowest_over_fastest = 0;   // software, six directions, brute
  double skip_speedup = 0;           // hydrogen atom, skip against brute
  double skip_speedup_uncached = 0;  // the same, blocks built per render
  double skip_visited_fraction = 0;  // hydrogen atom, visited / total
  double scalar_samples_per_second = 0;    // its fastest direction
  double software_samples_per_second = 0;  // its slowest direction
  double rtl_samples_per_second = 0;
  std::string text;                  // the printed table and ratios
};

// Median of several runs' seconds.
double Median(std::vector<double> v);
// Marks each row on its scene's Pareto front of (median time, error): no
// other row of the scene is at least as fast and as accurate and better in one.
void MarkPareto(std::vector<BenchRow>& rows);

BenchReport RunBench(const BenchOptions& options);
// bench.json and bench.png into `dir` (created if missing), atomically.
void WriteBench(const BenchReport& report, const std::string& dir);

}  // namespace vrc::host

#endif  // VRC_HOST_BENCH_H_
