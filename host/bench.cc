#include "host/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "host/analysis.h"
#include "host/atomic_file.h"
#include "host/datapath.h"
#include "host/empty_space.h"
#include "host/error.h"
#include "host/generate.h"
#include "host/geometry.h"
#include "host/image.h"
#include "host/importers.h"
#include "host/plot.h"
#include "host/rtl_engine.h"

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
};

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
    // Every direction, brute force: the 1.3x target and the scalar yardstick.
    for (Direction d : AllDirections()) {
      if (d == z) continue;
      c.push_back({"software", d, 12, Rounding::kTrunc, false, 0, true});
      c.push_back({"scalar", d, 12, Rounding::kTrunc, false, 0, true});
    }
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

double BestRate(const BenchRow& r) {
  return r.min_seconds > 0 ? r.samples_total / r.min_seconds : 0;
}

const BenchRow* Find(const std::vector<BenchRow>& rows, const std::string& scene,
                     const std::string& engine, const std::string& dir, int bits,
                     const std::string& rounding, bool skip, double ert,
                     bool cached = true) {
  for (const BenchRow& r : rows) {
    if (r.scene == scene && r.engine == engine && r.dir == dir && r.bits == bits &&
        r.rounding == rounding && r.skip == skip && r.ert == ert &&
        r.blocks_cached == cached) {
      return &r;
    }
  }
  return nullptr;
}

}  // namespace

BenchReport RunBench(const BenchOptions& o) {
  if (o.runs < 1 || o.runs > 1000) {
    throw Error("--runs " + std::to_string(o.runs) + ": must be 1 .. 1000");
  }
  if (o.size < 8 || o.size > 1024) {
    throw Error("--size " + std::to_string(o.size) + ": must be 8 .. 1024");
  }
  const std::vector<BenchScene> scenes = BenchScenes(o.size, o.data_dir);
  std::vector<std::vector<Config>> configs;
  size_t total = 0;
  for (size_t i = 0; i < scenes.size(); ++i) {
    configs.push_back(SceneConfigs(o, i == 0));
    total += configs.back().size();
  }
  BenchReport rep;
  size_t done = 0;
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
    for (const Config& c : configs[si]) {
      auto engine = MakeEngine(c.engine);
      RenderParams p;
      p.dir = c.dir;
      p.datapath = {c.bits ? c.bits : kStandardBits, c.rounding};
      p.skip = c.skip;
      p.ert_threshold = c.ert;
      if (c.skip && c.blocks_cached) p.blocks = blocks;
      const int runs = c.engine == "rtl" ? std::min(o.runs, 3)
                       : c.engine == "scalar" ? std::min(o.runs, 5)
                                              : o.runs;
      std::vector<double> secs;
      RenderResult last;
      // One untimed warm-up run (page faults, caches, the model's start-up).
      last = engine->Render(vol, sc.map, p);
      for (int r = 0; r < runs; ++r) {
        last = engine->Render(vol, sc.map, p);
        secs.push_back(last.stats.seconds);
      }
      BenchRow row;
      row.scene = sc.name;
      row.engine = c.engine;
      row.dir = c.dir.Name();
      row.bits = c.engine == "maximum" ? 0 : c.bits;
      row.rounding = c.engine == "maximum" ? "double" : RoundingName(c.rounding);
      row.skip = c.skip;
      row.ert = c.ert;
      row.blocks_cached = c.blocks_cached;
      row.median_seconds = Median(secs);
      row.min_seconds = *std::min_element(secs.begin(), secs.end());
      row.samples_total = last.stats.samples_total;
      row.samples_visited = last.stats.samples_visited;
      if (row.median_seconds > 0) {
        row.samples_per_second = row.samples_total / row.median_seconds;
        row.visited_per_second = row.samples_visited / row.median_seconds;
      }
      row.bus_writes = last.stats.bus_writes;
      row.er_percent =
          CompareFinished(refs[row.dir], FinishImage(Normalize(last), {})).er_percent;
      rep.rows.push_back(row);
      ++done;
      if (o.progress) o.progress(static_cast<double>(done) / total);
    }
  }
  MarkPareto(rep.rows);

  // The ratios of the targets, from each configuration's fastest run: on a
  // shared machine the fastest run is the one least disturbed by others.
  const std::string main = scenes[0].name;
  double scalar_best = 0, sw_worst = std::numeric_limits<double>::infinity();
  double sw_best = 0;
  for (Direction d : AllDirections()) {
    const BenchRow* sc = Find(rep.rows, main, "scalar", d.Name(), 12, "trunc", false, 0);
    const BenchRow* sw = Find(rep.rows, main, "software", d.Name(), 12, "trunc", false, 0);
    if (sc) scalar_best = std::max(scalar_best, BestRate(*sc));
    if (sw) {
      sw_worst = std::min(sw_worst, BestRate(*sw));
      sw_best = std::max(sw_best, BestRate(*sw));
    }
  }
  if (scalar_best > 0 && std::isfinite(sw_worst)) {
    rep.scalar_samples_per_second = scalar_best;
    rep.software_samples_per_second = sw_worst;
    rep.software_over_scalar = sw_worst / scalar_best;
    rep.slowest_over_fastest = sw_best / sw_worst;
  }
  for (const BenchScene& sc : scenes) {
    if (sc.name != "hydrogen_atom") continue;
    const BenchRow* brute = Find(rep.rows, sc.name, "software", "+z", 12, "trunc", false, 0);
    const BenchRow* skip = Find(rep.rows, sc.name, "software", "+z", 12, "trunc", true, 0);
    const BenchRow* unc =
        Find(rep.rows, sc.name, "software", "+z", 12, "trunc", true, 0, false);
    if (brute && skip && skip->min_seconds > 0) {
      rep.skip_speedup = brute->min_seconds / skip->min_seconds;
      rep.skip_visited_fraction =
          static_cast<double>(skip->samples_visited) / skip->samples_total;
    }
    if (brute && unc && unc->min_seconds > 0) {
      rep.skip_speedup_uncached = brute->min_seconds / unc->min_seconds;
    }
  }
  if (const BenchRow* r = Find(rep.rows, main, "rtl", "+z", 12, "trunc", false, 0)) {
    rep.rtl_samples_per_second = BestRate(*r);
  }

  // The table.
  std::string& t = rep.text;
  char line[256];
  std::snprintf(line, sizeof line,
                "%-14s %-8s %-3s %4s %-7s %-4s %-4s %10s %10s %8s %9s %s\n", "scene",
                "engine", "dir", "bits", "round", "skip", "ert", "median ms",
                "Msamples/s", "visited", "Er %", "front");
  t += line;
  for (const BenchRow& r : rep.rows) {
    std::snprintf(line, sizeof line,
                  "%-14s %-8s %-3s %4s %-7s %-4s %-4s %10.3f %10.1f %7.1f%% %9.4f %s\n",
                  r.scene.c_str(), r.engine.c_str(), r.dir.c_str(),
                  r.bits ? std::to_string(r.bits).c_str() : "-", r.rounding.c_str(),
                  r.skip ? (r.blocks_cached ? "on" : "on*") : "off",
                  r.ert > 0 ? Fixed(r.ert, 2).c_str() + 1 : "-",
                  r.median_seconds * 1e3, r.samples_per_second / 1e6,
                  r.samples_total ? 100.0 * r.samples_visited / r.samples_total : 0.0,
                  r.er_percent, r.pareto ? "*" : "");
    t += line;
  }
  t += "(skip on*: min-max blocks built inside each render; on: built once a volume)\n";
  t += "targets (from each configuration's fastest run):\n";
  if (rep.software_over_scalar > 0) {
    std::snprintf(line, sizeof line,
                  "  software / scalar loop       %6.2fx  (software's slowest direction "
                  "%.0f M/s, scalar's fastest %.0f M/s; target >= 4)\n",
                  rep.software_over_scalar, rep.software_samples_per_second / 1e6,
                  rep.scalar_samples_per_second / 1e6);
    t += line;
    std::snprintf(line, sizeof line,
                  "  slowest / fastest direction  %6.2fx  (software, brute force; target "
                  "<= 1.3)\n",
                  rep.slowest_over_fastest);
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
                  "  rtl engine                   %6.1f M samples/s brute force (target "
                  ">= 30)\n",
                  rep.rtl_samples_per_second / 1e6);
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
    j["rows"].push_back({{"scene", r.scene},
                         {"engine", r.engine},
                         {"dir", r.dir},
                         {"bits", r.bits ? nlohmann::json(r.bits) : nlohmann::json(nullptr)},
                         {"rounding", r.rounding},
                         {"skip", r.skip},
                         {"blocks_cached", r.blocks_cached},
                         {"ert_threshold", r.ert},
                         {"lossy", r.ert > 0 && r.ert < 1},
                         {"median_seconds", r.median_seconds},
                         {"min_seconds", r.min_seconds},
                         {"samples_total", r.samples_total},
                         {"samples_visited", r.samples_visited},
                         {"samples_per_second", r.samples_per_second},
                         {"visited_per_second", r.visited_per_second},
                         {"er_percent", r.er_percent},
                         {"bus_writes", r.bus_writes},
                         {"pareto", r.pareto}});
  }
  j["scenes"] = scenes;
  j["ratios"] = {{"software_over_scalar", rep.software_over_scalar},
                 {"scalar_samples_per_second", rep.scalar_samples_per_second},
                 {"software_samples_per_second", rep.software_samples_per_second},
                 {"slowest_over_fastest_direction", rep.slowest_over_fastest},
                 {"hydrogen_skip_speedup", rep.skip_speedup},
                 {"hydrogen_skip_speedup_blocks_per_render", rep.skip_speedup_uncached},
                 {"hydrogen_visited_fraction", rep.skip_visited_fraction},
                 {"rtl_samples_per_second", rep.rtl_samples_per_second}};
  const std::string text = j.dump(2) + "\n";
  WriteFileAtomic(dir + "/bench.json", text.data(), text.size());
  for (size_t i = 0; i < scenes.size(); ++i) {
    PlotScene(rep.rows, scenes[i],
              dir + (i == 0 ? "/bench.png" : "/bench_" + scenes[i] + ".png"));
  }
}

}  // namespace vrc::host
