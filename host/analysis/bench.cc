#include "host/analysis/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "host/analysis/analysis.h"
#include "host/core/atomic_file.h"
#include "host/core/datapath.h"
#include "host/core/empty_space.h"
#include "host/core/error.h"
#include "host/io/generate.h"
#include "host/core/geometry.h"
#include "host/io/image.h"
#include "host/io/importers.h"
#include "host/analysis/plot.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/core/thread_pool.h"

namespace vrc::host {

namespace {

class BaselineRenderer : public Renderer {
 public:
  std::string name() const override { return "scalar"; }

  RenderResult Render(const Volume& vol, const MapTable& map,
                      const RenderParams& params) override {
    const RenderParams p = Validate(vol, map, params);
    const auto start = std::chrono::steady_clock::now();
    const RayGeometry g(vol, p.dir, p.bbox);
    RenderResult res;
    res.engine = name();
    res.accum = AccumImage(g.width, g.height, p.datapath.bits);
    const Datapath dp = p.datapath;
    const uint32_t* lut = map.entries().data();
    const uint32_t n = g.samples_per_ray();
    const int64_t step = g.Step();
    for (uint32_t v = g.v0; v < g.v1; ++v) {
      for (uint32_t u = g.u0; u < g.u1; ++u) {
        const uint16_t* s = vol.data() + g.FirstSample(u, v);
        Accum a;
        for (uint32_t i = 0; i < n; ++i, s += step) dp.Sample(a, lut[*s]);
        res.accum.set(u, v, a);
      }
    }
    res.stats.samples_total = g.samples_total();
    res.stats.samples_visited = g.samples_total();
    res.stats.seconds = std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - start)
                            .count();
    return res;
  }
};

}  // namespace

MapTable CutoffMap(int bits, uint32_t transparent_below) {
  MapTable m(bits);
  const uint32_t max = m.size() - 1;
  for (uint32_t v = 0; v <= max; ++v) {
    const uint32_t grey = (v * 255 + max / 2) / max;
    uint32_t a = 0;
    if (v >= transparent_below) {
      const uint32_t span = std::max<uint32_t>(1, max - transparent_below);
      a = 1 + (v - transparent_below) * 63 / span;
    }
    m.set_entry(v, PackEntry(grey, grey, grey, a));
  }
  return m;
}

std::unique_ptr<Renderer> MakeBaselineRenderer() {
  return std::make_unique<BaselineRenderer>();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void MarkPareto(std::vector<BenchRow>& rows) {
  for (BenchRow& r : rows) {
    r.pareto = true;
    for (const BenchRow& o : rows) {
      if (&o == &r || o.scene != r.scene) continue;
      const bool no_worse = o.median_seconds <= r.median_seconds &&
                            o.er_percent <= r.er_percent;
      const bool better = o.median_seconds < r.median_seconds ||
                          o.er_percent < r.er_percent;
      if (no_worse && better) {
        r.pareto = false;
        break;
      }
    }
  }
}

namespace {

Volume LoadRaw(const std::string& path, std::array<uint64_t, 3> dims, SampleType t) {
  RawOptions o;
  o.dims = dims;
  o.type = t;
  return ImportRaw(path, o);
}

bool Exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

}  // namespace

BenchScene HydrogenScene(const std::string& data_dir) {
  BenchScene s;
  s.name = "hydrogen_atom";
  s.volume = std::make_shared<Volume>(LoadRaw(
      data_dir + "/hydrogen_atom/hydrogenatom.raw", {128, 128, 128}, SampleType::kU8));
  s.map = CutoffMap(8, 20);
  return s;
}

std::vector<BenchScene> BenchScenes(uint32_t size, const std::string& data_dir) {
  std::vector<BenchScene> scenes;
  BenchScene sphere;
  sphere.name = "sphere" + std::to_string(size);
  SphereOptions so;
  so.dims = {size, size, size};
  sphere.volume = std::make_shared<Volume>(GenerateSphere(so));
  sphere.map = PresetMap("gray", 16);
  scenes.push_back(std::move(sphere));
  if (data_dir.empty()) return scenes;
  if (Exists(data_dir + "/hydrogen_atom/hydrogenatom.raw")) {
    scenes.push_back(HydrogenScene(data_dir));
  }
  if (Exists(data_dir + "/walnut/walnut.raw")) {
    BenchScene w;
    w.name = "walnut";
    w.volume = std::make_shared<Volume>(
        LoadRaw(data_dir + "/walnut/walnut.raw", {128, 96, 114}, SampleType::kU16));
    w.map = PresetMap("gray", 16);
    scenes.push_back(std::move(w));
  }
  if (Exists(data_dir + "/nucleon/nucleon.raw")) {
    BenchScene n;
    n.name = "nucleon";
    n.volume = std::make_shared<Volume>(
        LoadRaw(data_dir + "/nucleon/nucleon.raw", {41, 41, 41}, SampleType::kU8));
    n.map = CutoffMap(8, 60);
    scenes.push_back(std::move(n));
  }
  return scenes;
}

namespace {

struct Config {
  std::string engine;  // software, maximum, scalar, rtl
  Direction dir;
  int bits = 12;
  Rounding rounding = Rounding::kTrunc;
  bool skip = false;
  double ert = 0;
  bool blocks_cached = true;
  int threads = 0;  // 0: all cores
  // One of the speed targets' rows (main scene, brute force, 12 bits trunc,
  // software or scalar, every direction): timed apart, see RunBench.
  bool target = false;
};

bool IsTarget(const Config& c) {
  return (c.engine == "software" || c.engine == "scalar") && c.bits == 12 &&
         c.rounding == Rounding::kTrunc && !c.skip && c.ert == 0 &&
         c.blocks_cached;
}

std::vector<Config> SceneConfigs(const BenchOptions& o, bool main_scene) {
  std::vector<Config> c;
  const Direction z = ParseDirection("+z", "bench");
  std::vector<int> bits;
  if (o.quick) {
    bits = {8, 12, 16};
  } else {
    for (int b = kMinBits; b <= kMaxBits; ++b) bits.push_back(b);
  }
  for (bool skip : {false, true}) c.push_back({"maximum", z, 0, Rounding::kTrunc, skip, 0, true});
  c.push_back({"scalar", z, 12, Rounding::kTrunc, false, 0, true});
  if (!o.quick) c.push_back({"scalar", z, 16, Rounding::kNearest, false, 0, true});
  const std::vector<double> erts = o.quick ? std::vector<double>{0.95}
                                           : std::vector<double>{0.9, 0.95, 0.99};
  for (int b : bits) {
    for (Rounding r : {Rounding::kTrunc, Rounding::kNearest}) {
      c.push_back({"software", z, b, r, false, 0, true});
      c.push_back({"software", z, b, r, true, 0, true});
      for (double e : erts) c.push_back({"software", z, b, r, true, e, true});
    }
  }
  c.push_back({"software", z, 12, Rounding::kTrunc, true, 0, false});
  if (o.rtl) {
    for (int b : o.quick ? std::vector<int>{12} : std::vector<int>{8, 12, 16}) {
      if (!RtlWidthAvailable(b)) continue;
      for (bool skip : {false, true}) c.push_back({"rtl", z, b, Rounding::kTrunc, skip, 0, true});
    }
  }
  if (main_scene) {
    // Every direction, brute force: the 1.3x target and the scalar
    // yardstick; and the software engine again on one thread, for its
    // scaling over the cores.
    for (Direction d : AllDirections()) {
      if (d == z) continue;
      c.push_back({"software", d, 12, Rounding::kTrunc, false, 0, true});
      c.push_back({"scalar", d, 12, Rounding::kTrunc, false, 0, true});
    }
    for (Direction d : AllDirections()) {
      c.push_back({"software", d, 12, Rounding::kTrunc, false, 0, true, 1});
    }
    // The RTL engine's one-core target: one board on one thread.
    if (o.rtl && RtlWidthAvailable(12)) {
      c.push_back({"rtl", z, 12, Rounding::kTrunc, false, 0, true, 1});
    }
    for (Config& x : c) x.target = IsTarget(x);
  }
  return c;
}

std::unique_ptr<Renderer> MakeEngine(const std::string& name) {
  if (name == "software") return MakeSoftwareRenderer();
  if (name == "maximum") return MakeMaximumRenderer();
  if (name == "scalar") return MakeBaselineRenderer();
  return MakeRtlRenderer();
}

std::string Fixed(double v, int prec) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

double MedianRate(const BenchRow& r) {
  return r.median_seconds > 0 ? r.samples_total / r.median_seconds : 0;
}

const BenchRow* Find(const std::vector<BenchRow>& rows,
                     const std::string& scene, const std::string& engine,
                     const std::string& dir, int bits,
                     const std::string& rounding, bool skip, double ert,
                     bool cached = true, int threads = 0) {
  for (const BenchRow& r : rows) {
    if (r.scene == scene && r.engine == engine && r.dir == dir &&
        r.bits == bits && r.rounding == rounding && r.skip == skip &&
        r.ert == ert && r.blocks_cached == cached && r.threads == threads) {
      return &r;
    }
  }
  return nullptr;
}

}  // namespace

double ProcessCpuSeconds() {
  timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return 0;
  return static_cast<double>(ts.tv_sec) +
         1e-9 * static_cast<double>(ts.tv_nsec);
}

double TimeBatch(const std::function<void()>& render, double batch_seconds,
                 uint64_t* count, double* cpu_seconds) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const double cpu_start = ProcessCpuSeconds();
  uint64_t n = 0;
  double elapsed = 0;
  do {
    render();
    ++n;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < batch_seconds);
  if (count) *count = n;
  if (cpu_seconds)
    *cpu_seconds = (ProcessCpuSeconds() - cpu_start) / static_cast<double>(n);
  return elapsed / static_cast<double>(n);
}

namespace {

// A configuration being measured: its engine, parameters and batch times.
struct Trial {
  Config c;
  std::unique_ptr<Renderer> engine;
  RenderParams p;
  std::vector<double> batches;  // mean seconds a render, one a batch
  std::vector<double> cpu;      // the same in the process's CPU time
  uint64_t renders = 0;
  BenchRow row;
};

// The target rows of one engine and thread count, the six directions,
// whose batches of each round ran back to back.
struct TargetGroup {
  std::vector<const Trial*> rows;
  // Per round: the geometric mean of the rows' batch times (the group's
  // level in that round, which moves with the load from elsewhere).
  std::vector<double> level;
  std::vector<double> cpu_level;  // the same of the CPU times
  // Per row: the median over the rounds of its batch time over the level,
  // what a direction costs against the others with the load divided out.
  std::vector<double> rel;
  double min_rel = 0, max_rel = 0;
};

TargetGroup MakeGroup(const std::vector<Trial>& trials,
                      const std::string& engine, int threads, int rounds) {
  TargetGroup g;
  for (const Trial& tr : trials) {
    if (tr.c.target && tr.c.engine == engine && tr.c.threads == threads &&
        static_cast<int>(tr.batches.size()) >= rounds) {
      g.rows.push_back(&tr);
    }
  }
  if (g.rows.empty()) return g;
  for (int r = 0; r < rounds; ++r) {
    double log_sum = 0, cpu_sum = 0;
    for (const Trial* tr : g.rows) {
      log_sum += std::log(tr->batches[r]);
      cpu_sum += std::log(std::max(tr->cpu[r], 1e-9));
    }
    g.level.push_back(std::exp(log_sum / g.rows.size()));
    g.cpu_level.push_back(std::exp(cpu_sum / g.rows.size()));
  }
  for (const Trial* tr : g.rows) {
    std::vector<double> rel;
    for (int r = 0; r < rounds; ++r) rel.push_back(tr->batches[r] / g.level[r]);
    g.rel.push_back(Median(rel));
  }
  g.min_rel = *std::min_element(g.rel.begin(), g.rel.end());
  g.max_rel = *std::max_element(g.rel.begin(), g.rel.end());
  return g;
}

// Median over the rounds of a's level over b's.
double LevelRatio(const TargetGroup& a, const TargetGroup& b) {
  std::vector<double> q;
  for (size_t r = 0; r < a.level.size() && r < b.level.size(); ++r) {
    q.push_back(a.level[r] / b.level[r]);
  }
  return Median(q);
}

// The ratios of the speed targets. A ratio of two medians taken at
// different times carries the changes of the machine's load between them,
// and the largest over the smallest of six noisy figures is biased upwards
// even when they are all the same; so each direction's cost is taken
// against its group's level in the same round (median over the rounds), and
// groups are compared by the ratio of their levels round by round.
void TargetRatios(const std::vector<Trial>& trials, int rounds,
                  BenchReport* rep) {
  const TargetGroup all = MakeGroup(trials, "software", 0, rounds);
  const TargetGroup one = MakeGroup(trials, "software", 1, rounds);
  const TargetGroup scalar = MakeGroup(trials, "scalar", 0, rounds);
  if (!all.rows.empty()) rep->slowest_over_fastest = all.max_rel / all.min_rel;
  if (!one.rows.empty())
    rep->slowest_over_fastest_one_thread = one.max_rel / one.min_rel;
  // software's slowest direction's time is level * max_rel, the scalar
  // loop's fastest level * min_rel (all rows have the same samples).
  if (!all.rows.empty() && !scalar.rows.empty()) {
    rep->software_over_scalar =
        LevelRatio(scalar, all) * scalar.min_rel / all.max_rel;
  }
  if (!one.rows.empty() && !scalar.rows.empty()) {
    rep->software_over_scalar_one_thread =
        LevelRatio(scalar, one) * scalar.min_rel / one.max_rel;
  }
  if (!all.rows.empty() && !one.rows.empty()) {
    rep->thread_scaling = LevelRatio(one, all);
    std::vector<double> cpu, share;
    for (int r = 0; r < rounds; ++r) {
      cpu.push_back(all.cpu_level[r] / one.cpu_level[r]);
      share.push_back(one.cpu_level[r] / one.level[r]);
    }
    rep->thread_cpu_ratio = Median(cpu);
    rep->one_thread_core_share = Median(share);
  }
  rep->target_rounds = rounds;
}

}  // namespace

BenchReport RunBench(const BenchOptions& o) {
  if (o.runs < 1 || o.runs > 1000) {
    throw Error("--runs " + std::to_string(o.runs) + ": must be 1 .. 1000");
  }
  if (o.size < 8 || o.size > 1024) {
    throw Error("--size " + std::to_string(o.size) + ": must be 8 .. 1024");
  }
  if (!(o.batch_seconds >= 0 && o.batch_seconds <= 10)) {
    throw Error("--batch-ms " + std::to_string(o.batch_seconds * 1e3) +
                ": must be 0 .. 10000");
  }
  const std::vector<BenchScene> scenes = BenchScenes(o.size, o.data_dir);
  std::vector<std::vector<Config>> configs;
  size_t total = 0;
  // The target rows take more, shorter-spaced rounds of their own (below).
  const int target_rounds = std::max(o.runs, o.quick ? 7 : 15);
  for (size_t i = 0; i < scenes.size(); ++i) {
    configs.push_back(SceneConfigs(o, i == 0));
    for (const Config& c : configs.back()) {
      total += 1 + static_cast<size_t>(c.target ? target_rounds : o.runs);
    }
  }
  BenchReport rep;
  rep.threads = ResolveThreads(0);
  rep.runs = o.runs;
  rep.batch_seconds = o.batch_seconds;
  size_t done = 0;
  auto step = [&] {
    ++done;
    if (o.progress) o.progress(static_cast<double>(done) / total);
  };
  for (size_t si = 0; si < scenes.size(); ++si) {
    const BenchScene& sc = scenes[si];
    const Volume& vol = *sc.volume;
    auto blocks = std::make_shared<MinMaxBlocks>(vol);
    // The maximum-quality reference of each direction, finished over black.
    std::map<std::string, RgbImage> refs;
    for (const Config& c : configs[si]) {
      const std::string dn = c.dir.Name();
      if (refs.count(dn)) continue;
      RenderParams p;
      p.dir = c.dir;
      p.blocks = blocks;
      refs[dn] = FinishImage(Normalize(MakeMaximumRenderer()->Render(vol, sc.map, p)), {});
    }
    // One untimed render a configuration (page faults, caches, the model's
    // start-up), which also gives its samples and error.
    std::vector<Trial> trials;
    for (const Config& c : configs[si]) {
      Trial tr;
      tr.c = c;
      tr.engine = MakeEngine(c.engine);
      tr.p.dir = c.dir;
      tr.p.datapath = {c.bits ? c.bits : kStandardBits, c.rounding};
      tr.p.skip = c.skip;
      tr.p.ert_threshold = c.ert;
      tr.p.threads = c.threads;
      if (c.skip && c.blocks_cached) tr.p.blocks = blocks;
      const RenderResult first = tr.engine->Render(vol, sc.map, tr.p);
      BenchRow& row = tr.row;
      row.scene = sc.name;
      row.engine = c.engine;
      row.dir = c.dir.Name();
      row.bits = c.engine == "maximum" ? 0 : c.bits;
      row.threads = c.threads;
      row.rounding = c.engine == "maximum" ? "double" : RoundingName(c.rounding);
      row.skip = c.skip;
      row.ert = c.ert;
      row.blocks_cached = c.blocks_cached;
      row.samples_total = first.stats.samples_total;
      row.samples_visited = first.stats.samples_visited;
      row.bus_writes = first.stats.bus_writes;
      row.er_percent =
          CompareFinished(refs[row.dir], FinishImage(Normalize(first), {}))
              .er_percent;
      trials.push_back(std::move(tr));
      step();
    }
    // The timed batches, every configuration taking its turn each round. The
    // RTL engine takes seconds a render: one render a batch, three at most.
    // The target rows go through their rounds on their own, one round of
    // all of them taking well under a second, so that the ratios between
    // them are taken from batches run back to back (per round, below).
    for (bool target : {false, true}) {
      const int rounds = target ? target_rounds : o.runs;
      for (int round = 0; round < rounds; ++round) {
        for (Trial& tr : trials) {
          if (tr.c.target != target) continue;
          const bool rtl = tr.c.engine == "rtl";
          if (rtl && round >= 3) {
            step();
            continue;
          }
          uint64_t n = 0;
          double cpu = 0;
          const double secs =
              TimeBatch([&] { tr.engine->Render(vol, sc.map, tr.p); },
                        rtl ? 0 : o.batch_seconds, &n, &cpu);
          tr.batches.push_back(secs);
          tr.cpu.push_back(cpu);
          tr.renders += n;
          step();
        }
      }
    }
    if (si == 0) TargetRatios(trials, target_rounds, &rep);
    for (Trial& tr : trials) {
      BenchRow& row = tr.row;
      row.median_seconds = Median(tr.batches);
      row.min_seconds = *std::min_element(tr.batches.begin(), tr.batches.end());
      row.renders = tr.renders;
      if (row.median_seconds > 0) {
        row.samples_per_second = row.samples_total / row.median_seconds;
        row.visited_per_second = row.samples_visited / row.median_seconds;
      }
      rep.rows.push_back(row);
    }
  }
  MarkPareto(rep.rows);

  // The rates beside the ratios, from the target rows' medians.
  const std::string main = scenes[0].name;
  for (const BenchRow& r : rep.rows) {
    if (r.scene != main || r.bits != 12 || r.rounding != "trunc" || r.skip ||
        r.ert > 0 || !r.blocks_cached) {
      continue;
    }
    const double rate = MedianRate(r);
    if (r.engine == "scalar") {
      rep.scalar_samples_per_second =
          std::max(rep.scalar_samples_per_second, rate);
    } else if (r.engine == "software") {
      double& slowest = r.threads == 1
                            ? rep.software_one_thread_samples_per_second
                            : rep.software_samples_per_second;
      slowest = slowest == 0 ? rate : std::min(slowest, rate);
    }
  }
  for (const BenchScene& sc : scenes) {
    if (sc.name != "hydrogen_atom") continue;
    const BenchRow* brute = Find(rep.rows, sc.name, "software", "+z", 12, "trunc", false, 0);
    const BenchRow* skip = Find(rep.rows, sc.name, "software", "+z", 12, "trunc", true, 0);
    const BenchRow* unc =
        Find(rep.rows, sc.name, "software", "+z", 12, "trunc", true, 0, false);
    if (brute && skip && skip->median_seconds > 0) {
      rep.skip_speedup = brute->median_seconds / skip->median_seconds;
      rep.skip_visited_fraction =
          static_cast<double>(skip->samples_visited) / skip->samples_total;
    }
    if (brute && unc && unc->median_seconds > 0) {
      rep.skip_speedup_uncached = brute->median_seconds / unc->median_seconds;
    }
  }
  if (const BenchRow* r = Find(rep.rows, main, "rtl", "+z", 12, "trunc", false, 0)) {
    rep.rtl_samples_per_second = MedianRate(*r);
  }
  if (const BenchRow* r =
          Find(rep.rows, main, "rtl", "+z", 12, "trunc", false, 0, true, 1)) {
    rep.rtl_one_thread_samples_per_second = MedianRate(*r);
  }

  // The table.
  std::string& t = rep.text;
  char line[256];
  std::snprintf(line, sizeof line,
                "%-14s %-8s %-3s %4s %-7s %-4s %-4s %3s %10s %10s %8s %9s %s\n",
                "scene", "engine", "dir", "bits", "round", "skip", "ert", "thr",
                "median ms", "Msamples/s", "visited", "Er %", "front");
  t += line;
  for (const BenchRow& r : rep.rows) {
    // The scalar loop is one thread; every other engine takes all cores.
    const int thr = r.engine == "scalar" ? 1
                    : r.threads > 0      ? r.threads
                                         : rep.threads;
    std::snprintf(
        line, sizeof line,
        "%-14s %-8s %-3s %4s %-7s %-4s %-4s %3d %10.3f %10.1f %7.1f%% %9.4f "
        "%s\n",
        r.scene.c_str(), r.engine.c_str(), r.dir.c_str(),
        r.bits ? std::to_string(r.bits).c_str() : "-", r.rounding.c_str(),
        r.skip ? (r.blocks_cached ? "on" : "on*") : "off",
        r.ert > 0 ? Fixed(r.ert, 2).c_str() + 1 : "-", thr,
        r.median_seconds * 1e3, r.samples_per_second / 1e6,
        r.samples_total ? 100.0 * r.samples_visited / r.samples_total : 0.0,
        r.er_percent, r.pareto ? "*" : "");
    t += line;
  }
  t += "(skip on*: min-max blocks built inside each render; on: built once a volume)\n";
  uint64_t renders = 0;
  for (const BenchRow& r : rep.rows) renders += r.renders;
  std::snprintf(
      line, sizeof line,
      "(median ms: the median of %d batches (%d for the target rows) of at "
      "least %.0f ms each, the configurations taking turns; %llu timed renders "
      "in all)\n",
      o.runs, rep.target_rounds, o.batch_seconds * 1e3,
      static_cast<unsigned long long>(renders));
  t += line;
  std::snprintf(
      line, sizeof line,
      "targets (brute force, 12 bits trunc; from %d rounds of the target rows' "
      "batches\n  run back to back, each direction against the others of its "
      "round; rates: the rows' medians):\n",
      rep.target_rounds);
  t += line;
  if (rep.software_over_scalar > 0) {
    std::snprintf(
        line, sizeof line,
        "  software / scalar loop       %6.2fx  (software's slowest direction "
        "%.0f M/s on %d threads, scalar's fastest %.0f M/s; target >= 4)\n",
        rep.software_over_scalar, rep.software_samples_per_second / 1e6,
        rep.threads, rep.scalar_samples_per_second / 1e6);
    t += line;
    std::snprintf(line, sizeof line,
                  "  slowest / fastest direction  %6.2fx  (software on %d "
                  "threads; target "
                  "<= 1.3)\n",
                  rep.slowest_over_fastest, rep.threads);
    t += line;
  }
  if (rep.software_over_scalar_one_thread > 0) {
    std::snprintf(
        line, sizeof line,
        "  one thread: software / scalar %5.2fx  (slowest direction %.0f M/s), "
        "slowest / fastest direction %.2fx\n",
        rep.software_over_scalar_one_thread,
        rep.software_one_thread_samples_per_second / 1e6,
        rep.slowest_over_fastest_one_thread);
    t += line;
  }
  if (rep.thread_scaling > 0) {
    std::snprintf(
        line, sizeof line,
        "  %d threads against 1         %6.2fx  (software, all directions)\n",
        rep.threads, rep.thread_scaling);
    t += line;
    // On a shared machine the second core may be taken: say how much of a
    // core one thread got, and what all threads' CPU time a render was.
    std::snprintf(line, sizeof line,
                  "    one thread got %.0f%% of a core; %d threads used %.2fx "
                  "one thread's "
                  "CPU time a render\n",
                  100 * rep.one_thread_core_share, rep.threads,
                  rep.thread_cpu_ratio);
    t += line;
  }
  if (rep.skip_speedup > 0) {
    std::snprintf(line, sizeof line,
                  "  hydrogen atom skip speed-up  %6.2fx  (%.2fx with blocks built per "
                  "render; target >= 2), visited %.1f%% (target <= 50%%)\n",
                  rep.skip_speedup, rep.skip_speedup_uncached,
                  100 * rep.skip_visited_fraction);
    t += line;
  } else {
    t += "  hydrogen atom: not measured (set VRC_DATA_DIR)\n";
  }
  if (rep.rtl_samples_per_second > 0) {
    std::snprintf(line, sizeof line,
                  "  rtl engine                   %6.1f M samples/s brute force on %d "
                  "threads, a board each (target >= 30)\n",
                  rep.rtl_samples_per_second / 1e6, rep.threads);
    t += line;
  }
  if (rep.rtl_one_thread_samples_per_second > 0) {
    std::snprintf(line, sizeof line,
                  "  rtl engine, one thread       %6.1f M samples/s brute force, PCI "
                  "emulation and table upload included (target >= 20)\n",
                  rep.rtl_one_thread_samples_per_second / 1e6);
    t += line;
  }
  return rep;
}

namespace {

void PlotScene(const std::vector<BenchRow>& rows, const std::string& scene,
               const std::string& png) {
  Plot p;
  p.title = scene + ": render time against error (Pareto front marked)";
  p.xlabel = "median render time (ms)";
  p.ylabel = "Er against maximum quality (%)";
  p.log_x = true;
  p.log_y = true;
  p.key = "top right";
  double floor = std::numeric_limits<double>::infinity();
  for (const BenchRow& r : rows) {
    if (r.scene == scene && r.er_percent > 0) floor = std::min(floor, r.er_percent);
  }
  floor = std::isfinite(floor) ? floor / 3 : 1e-4;
  auto y = [&](const BenchRow& r) { return r.er_percent > 0 ? r.er_percent : floor; };
  const std::vector<std::pair<std::string, std::string>> engines = {
      {"software", "#0060c0"}, {"maximum", "#000000"}, {"scalar", "#c08000"}, {"rtl", "#c00000"}};
  int pt = 5;
  for (const auto& [e, colour] : engines) {
    for (bool lossy : {false, true}) {
      PlotSeries s;
      s.title = e + (lossy ? " (lossy ert)" : "");
      s.style = PlotStyle::kPoints;
      s.color = colour;
      s.point_type = lossy ? 6 : pt;
      for (const BenchRow& r : rows) {
        if (r.scene != scene || r.engine != e || (r.ert > 0) != lossy) continue;
        if (r.median_seconds <= 0) continue;
        s.x.push_back(r.median_seconds * 1e3);
        s.y.push_back(y(r));
      }
      if (!s.x.empty()) p.series.push_back(s);
    }
    pt += 2;
  }
  std::vector<const BenchRow*> front;
  for (const BenchRow& r : rows) {
    if (r.scene == scene && r.pareto && r.median_seconds > 0) front.push_back(&r);
  }
  std::sort(front.begin(), front.end(), [](const BenchRow* a, const BenchRow* b) {
    return a->median_seconds < b->median_seconds;
  });
  if (!front.empty()) {
    PlotSeries f;
    f.title = "Pareto front";
    f.style = PlotStyle::kSteps;
    f.color = "#20a020";
    f.line_width = 2;
    for (const BenchRow* r : front) {
      f.x.push_back(r->median_seconds * 1e3);
      f.y.push_back(y(*r));
    }
    p.series.push_back(f);
  }
  RenderPlot(p, png, 900, 600);
}

}  // namespace

void WriteBench(const BenchReport& rep, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("--out " + dir + ": cannot create the folder: " + ec.message());
  nlohmann::json j;
  j["rows"] = nlohmann::json::array();
  std::vector<std::string> scenes;
  for (const BenchRow& r : rep.rows) {
    if (std::find(scenes.begin(), scenes.end(), r.scene) == scenes.end()) {
      scenes.push_back(r.scene);
    }
    j["rows"].push_back(
        {{"scene", r.scene},
         {"engine", r.engine},
         {"dir", r.dir},
         {"bits", r.bits ? nlohmann::json(r.bits) : nlohmann::json(nullptr)},
         {"rounding", r.rounding},
         {"skip", r.skip},
         {"blocks_cached", r.blocks_cached},
         {"ert_threshold", r.ert},
         {"lossy", r.ert > 0 && r.ert < 1},
         {"threads", r.threads},
         {"median_seconds", r.median_seconds},
         {"min_seconds", r.min_seconds},
         {"renders", r.renders},
         {"samples_total", r.samples_total},
         {"samples_visited", r.samples_visited},
         {"samples_per_second", r.samples_per_second},
         {"visited_per_second", r.visited_per_second},
         {"er_percent", r.er_percent},
         {"bus_writes", r.bus_writes},
         {"pareto", r.pareto}});
  }
  j["scenes"] = scenes;
  j["runs"] = rep.runs;
  j["batch_seconds"] = rep.batch_seconds;
  j["ratios"] = {
      {"software_over_scalar", rep.software_over_scalar},
      {"scalar_samples_per_second", rep.scalar_samples_per_second},
      {"software_samples_per_second", rep.software_samples_per_second},
      {"software_over_scalar_one_thread", rep.software_over_scalar_one_thread},
      {"slowest_over_fastest_direction_one_thread",
       rep.slowest_over_fastest_one_thread},
      {"software_one_thread_samples_per_second",
       rep.software_one_thread_samples_per_second},
      {"thread_scaling", rep.thread_scaling},
      {"thread_cpu_ratio", rep.thread_cpu_ratio},
      {"one_thread_core_share", rep.one_thread_core_share},
      {"threads", rep.threads},
      {"slowest_over_fastest_direction", rep.slowest_over_fastest},
      {"hydrogen_skip_speedup", rep.skip_speedup},
      {"hydrogen_skip_speedup_blocks_per_render", rep.skip_speedup_uncached},
      {"hydrogen_visited_fraction", rep.skip_visited_fraction},
      {"rtl_samples_per_second", rep.rtl_samples_per_second},
      {"rtl_one_thread_samples_per_second", rep.rtl_one_thread_samples_per_second}};
  const std::string text = j.dump(2) + "\n";
  WriteFileAtomic(dir + "/bench.json", text.data(), text.size());
  for (size_t i = 0; i < scenes.size(); ++i) {
    PlotScene(rep.rows, scenes[i],
              dir + (i == 0 ? "/bench.png" : "/bench_" + scenes[i] + ".png"));
  }
}

}  // namespace vrc::host
