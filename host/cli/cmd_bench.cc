// SPDX-License-Identifier: MIT
// vrc bench: run time against error for every engine and setting.
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <memory>
#include <string>
#include <utility>

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/analysis/bench.h"
#include "host/analysis/bench_angle.h"
#include "host/analysis/bench_axis.h"
#include "host/analysis/bench_fresh.h"
#include "host/analysis/bench_raycast.h"
#include "host/analysis/bench_raycast_rtl.h"
#include "host/analysis/bench_shade.h"
#include "host/analysis/bench_view.h"
#include "host/core/atomic_file.h"
#include "host/cli/commands.h"
#include "host/core/error.h"
#include "host/core/progress.h"

namespace vrc::cli {

namespace {

using host::Error;
using host::UsageError;

struct BenchArgs {
  int64_t size = 128;
  int runs = 5;
  double batch_ms = -1;  // default: 50, 20 with --quick
  std::string out, data_dir;
  bool quick = false, no_rtl = false, no_data = false;
  // Any view direction against +z (issue 17), on a sphere of view_size^3.
  int64_t view_size = 256;
  bool no_views = false, views_only = false;
  bool raycast_only = false;
  bool raycast_rtl_only = false;
  // The fresh-process rows alone, and how many processes of each.
  bool fresh_only = false;
  int fresh_processes = -1;  // -1: 15, 5 with --quick
};

// The any-angle rows: printed, and bench_view.json into --out.
void RunViews(const BenchArgs& a, double batch_seconds, int runs) {
  const host::BenchScene scene = host::BenchScenes(static_cast<uint32_t>(a.view_size), "")[0];
  host::ViewBenchOptions vo;
  vo.runs = runs;
  vo.batch_seconds = batch_seconds;
  host::ProgressBar bar("bench views");
  vo.progress = bar.Callback();
  const std::vector<host::ViewBenchRow> rows = host::RunViewBench(scene, vo);
  std::printf("%s", host::ViewBenchText(rows, scene).c_str());
  if (a.out.empty()) return;
  nlohmann::json j = nlohmann::json::array();
  for (const host::ViewBenchRow& r : rows) {
    j.push_back({{"scene", scene.name},
                 {"view", {r.az, r.el}},
                 {"threads", r.threads},
                 {"isa", host::SoftwareIsaName()},
                 {"axis_samples", r.axis_samples},
                 {"view_samples", r.view_samples},
                 {"axis_samples_per_second", r.axis_samples_per_second},
                 {"view_samples_per_second", r.view_samples_per_second},
                 {"ratio", r.ratio}});
  }
  std::filesystem::create_directories(a.out);
  const std::string text = j.dump(2) + "\n";
  host::WriteFileAtomic(a.out + "/bench_view.json", text.data(), text.size());
  std::printf("wrote %s/bench_view.json\n", a.out.c_str());
}

// The shading and MIP rows (issue 28): printed, and bench_shade.json into
// --out.
void RunShade(const BenchArgs& a, const std::string& data_dir,
              double batch_seconds, int runs) {
  nlohmann::json j = nlohmann::json::array();
  for (const host::BenchScene& scene : host::ShadeScenes(data_dir)) {
    host::ShadeBenchOptions so;
    so.runs = runs;
    so.batch_seconds = batch_seconds;
    host::ProgressBar bar("bench shading");
    so.progress = bar.Callback();
    const std::vector<host::ShadeBenchRow> rows = host::RunShadeBench(scene, so);
    std::printf("%s", host::ShadeBenchText(rows, scene).c_str());
    for (const host::ShadeBenchRow& r : rows) {
      j.push_back({{"scene", scene.name},
                   {"view", r.view},
                   {"skip", r.skip},
                   {"threads", r.threads},
                   {"isa", host::SoftwareIsaName()},
                   {"composite_seconds", r.plain_seconds},
                   {"shaded_seconds", r.shaded_seconds},
                   {"mip_seconds", r.mip_seconds},
                   {"shaded_speed", r.shaded_speed},
                   {"mip_speed", r.mip_speed}});
    }
  }
  if (a.out.empty()) return;
  std::filesystem::create_directories(a.out);
  const std::string text = j.dump(2) + "\n";
  host::WriteFileAtomic(a.out + "/bench_shade.json", text.data(), text.size());
  std::printf("wrote %s/bench_shade.json\n", a.out.c_str());
}

// The rows of views along an axis (issue 30): printed, and bench_axis.json
// into --out. On the any-view sphere and, when there, the walnut.
void RunAxisViews(const BenchArgs& a, const std::string& data_dir, double batch_seconds,
                  int runs) {
  std::vector<host::BenchScene> scenes = {
      host::BenchScenes(static_cast<uint32_t>(a.view_size), "")[0]};
  if (!data_dir.empty()) {
    for (host::BenchScene& s : host::BenchScenes(8, data_dir)) {
      if (s.name == "walnut") scenes.push_back(std::move(s));
    }
  }
  host::AxisBenchOptions ao;
  ao.views = host::DefaultAxisViews();
  ao.runs = runs;
  ao.batch_seconds = batch_seconds;
  host::ProgressBar bar("bench axis views");
  ao.progress = bar.Callback();
  const std::vector<host::AxisBenchRow> rows = host::RunAxisBench(scenes, ao);
  std::printf("%s", host::AxisBenchText(rows).c_str());
  if (a.out.empty()) return;
  nlohmann::json j = nlohmann::json::array();
  for (const host::AxisBenchRow& r : rows) {
    j.push_back({{"scene", r.scene},
                 {"view", r.view},
                 {"dir", r.dir},
                 {"threads", r.threads},
                 {"skip", r.skip},
                 {"isa", host::SoftwareIsaName()},
                 {"view_seconds", r.view_seconds},
                 {"dir_seconds", r.dir_seconds},
                 {"general_seconds", r.general_seconds},
                 {"ratio", r.ratio},
                 {"general_ratio", r.general_ratio}});
  }
  std::filesystem::create_directories(a.out);
  const std::string text = j.dump(2) + "\n";
  host::WriteFileAtomic(a.out + "/bench_axis.json", text.data(), text.size());
  std::printf("wrote %s/bench_axis.json\n", a.out.c_str());
}

// The angle rows (issue 30): every scene at 35,25 and 60,40, skipping on and
// off, one and two threads; printed, and bench_angle.json into --out.
void RunAngles(const BenchArgs& a, const std::string& data_dir,
               double batch_seconds, int runs) {
  const std::vector<host::BenchScene> scenes =
      host::BenchScenes(static_cast<uint32_t>(a.size), data_dir);
  host::AngleBenchOptions ao;
  ao.runs = runs;
  ao.batch_seconds = batch_seconds;
  host::ProgressBar bar("bench angles");
  ao.progress = bar.Callback();
  const std::vector<host::AngleBenchRow> rows = host::RunAngleBench(scenes, ao);
  // What two threads can reach here: the heaviest scene (the walnut's gray
  // map where the data has it) at the first angle, two renders side by side.
  host::SideBySide machine;
  if (!scenes.empty()) {
    const host::BenchScene* heavy = &scenes.front();
    for (const host::BenchScene& s : scenes) {
      if (s.name == "walnut") heavy = &s;
    }
    machine = host::RunSideBySide(*heavy, ao.angles.front().first, ao.angles.front().second, ao);
  }
  std::printf("%s", host::AngleBenchText(rows, machine).c_str());
  if (a.out.empty()) return;
  nlohmann::json j = nlohmann::json::array();
  for (const host::AngleBenchRow& r : rows) {
    j.push_back({{"scene", r.scene},
                 {"view", {r.az, r.el}},
                 {"threads", r.threads},
                 {"skip", r.skip},
                 {"isa", host::SoftwareIsaName()},
                 {"median_seconds", r.median_seconds},
                 {"samples_total", r.samples_total},
                 {"samples_visited", r.samples_visited},
                 {"over_brute", r.over_brute},
                 {"over_one_thread", r.over_one_thread}});
  }
  if (machine.over_alone > 0) {
    j.push_back({{"scene", machine.scene},
                 {"view", {machine.az, machine.el}},
                 {"side_by_side", true},
                 {"alone_seconds", machine.alone_seconds},
                 {"side_seconds", machine.side_seconds},
                 {"over_alone", machine.over_alone},
                 {"floor", machine.floor}});
  }
  std::filesystem::create_directories(a.out);
  const std::string text = j.dump(2) + "\n";
  host::WriteFileAtomic(a.out + "/bench_angle.json", text.data(), text.size());
  std::printf("wrote %s/bench_angle.json\n", a.out.c_str());
}

// The fresh-process rows (issue 30): `vrc render --json` of the walnut CT
// (when the data folder has it) at 35,25 and 60,40, one thread against two,
// each a new process; printed, and bench_fresh.json into --out.
void RunFresh(const BenchArgs& a, const std::string& data_dir, int processes) {
  const std::string walnut = data_dir + "/walnut/walnut.vvd";
  std::error_code ec;
  if (data_dir.empty() || !std::filesystem::exists(walnut, ec)) {
    std::printf("\n(a fresh process, one thread against two: no walnut.vvd in the data "
                "folder, left out)\n");
    return;
  }
  host::FreshBenchOptions fo;
  fo.exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  if (fo.exe.empty()) throw Error("bench: /proc/self/exe: cannot find the vrc binary");
  fo.volume = walnut;
  fo.processes = processes;
  fo.scratch = (std::filesystem::temp_directory_path(ec) /
                ("vrc-bench-fresh-" + std::to_string(getpid()) + ".log"))
                   .string();
  std::vector<host::FreshBenchRow> rows;
  for (const char* view : {"35,25", "60,40"}) {
    fo.args = {"--view", view};
    host::ProgressBar bar(std::string("bench fresh processes ") + view);
    fo.progress = bar.Callback();
    rows.push_back(host::RunFreshBench(fo));
  }
  std::printf("%s", host::FreshBenchText(rows).c_str());
  if (a.out.empty()) return;
  nlohmann::json j = nlohmann::json::array();
  for (const host::FreshBenchRow& r : rows) {
    j.push_back({{"volume", r.volume},
                 {"options", r.args},
                 {"processes", r.processes},
                 {"one_thread_median_seconds", r.one_median},
                 {"two_threads_median_seconds", r.two_median},
                 {"pairs_ratio", r.ratio}});
  }
  std::filesystem::create_directories(a.out);
  const std::string text = j.dump(2) + "\n";
  host::WriteFileAtomic(a.out + "/bench_fresh.json", text.data(), text.size());
  std::printf("wrote %s/bench_fresh.json\n", a.out.c_str());
}

// The ray-casting board's modelled frame times (issue 29): printed, and
// bench_raycast.json into --out. A 256^3 shells phantom and, when the data
// folder has it, the walnut resampled to 256. Then the Verilated core's own
// clocks a sample and samples a second (bench_raycast_rtl.json).
// The Verilated core's rows alone (--raycast-rtl-only): clocks a sample,
// samples a second of CPU, bench_raycast_rtl.json into --out.
void RunRaycastRtl(const BenchArgs& a, const std::string& data_dir) {
  const std::vector<host::RaycastRtlRow> rtl = host::RunRaycastRtlBench(data_dir);
  std::printf("%s", host::RaycastRtlBenchText(rtl).c_str());
  if (a.out.empty()) return;
  nlohmann::json jr = nlohmann::json::array();
  for (const host::RaycastRtlRow& r : rtl) {
    jr.push_back({{"scene", r.scene},
                  {"view", r.view},
                  {"samples", r.samples},
                  {"clocks", r.clocks},
                  {"clocks_per_sample", r.clocks_per_sample()},
                  {"cpu_seconds", r.cpu_seconds},
                  {"samples_per_cpu_second", r.samples_per_second()}});
  }
  std::filesystem::create_directories(a.out);
  const std::string rtl_text = jr.dump(2) + "\n";
  host::WriteFileAtomic(a.out + "/bench_raycast_rtl.json", rtl_text.data(), rtl_text.size());
  std::printf("wrote %s/bench_raycast_rtl.json\n", a.out.c_str());
}

void RunRaycast(const BenchArgs& a, const std::string& data_dir) {
  host::RaycastBenchOptions ro;
  host::ProgressBar bar("bench raycast model");
  ro.progress = bar.Callback();
  const std::vector<host::RaycastBenchRow> rows =
      host::RunRaycastBench(host::RaycastScenes(ro.size, data_dir), ro);
  std::printf("%s", host::RaycastBenchText(rows, ro).c_str());
  // The Verilated core itself: clocks a sample, samples a second of CPU.
  RunRaycastRtl(a, data_dir);
  if (a.out.empty()) return;
  nlohmann::json j = nlohmann::json::array();
  for (const host::RaycastBenchRow& r : rows) {
    const host::RaycastFrame& f = r.frame;
    j.push_back({{"scene", r.scene},
                 {"view", r.view},
                 {"variant", r.variant},
                 {"pipelines", f.pipelines},
                 {"clock_hz", f.clock_hz},
                 {"clock_source", f.clock_hz == ro.board.clock_hz ? ro.clock_source : "what if"},
                 {"frame_seconds", f.frame_seconds},
                 {"render_seconds", f.render_seconds},
                 {"frames_per_second", f.frame_seconds > 0 ? 1.0 / f.frame_seconds : 0.0},
                 {"samples_inside", f.samples_inside},
                 {"samples", f.samples},
                 {"leaps", f.leaps},
                 {"clocks", {{"samples", f.busy_samples},
                             {"leaps", f.busy_leaps},
                             {"loop_wait", f.loop_wait},
                             {"tile_setup", f.tile_setup},
                             {"miss_stall", f.miss_stall},
                             {"refresh_held", f.refresh_held},
                             {"idle", f.idle}}},
                 {"cells_missed", f.cells_missed},
                 {"bursts", f.bursts},
                 {"bricks_read", f.bricks_read},
                 {"reads_per_voxel", f.reads_per_voxel},
                 {"sdram_words_per_clock", f.sdram_words_per_clock},
                 {"refreshes", f.refreshes},
                 {"readback_seconds", f.readback_seconds},
                 {"upload_seconds", f.upload_seconds},
                 {"map_upload_seconds", f.map_upload_seconds}});
  }
  std::filesystem::create_directories(a.out);
  const std::string text = j.dump(2) + "\n";
  host::WriteFileAtomic(a.out + "/bench_raycast.json", text.data(), text.size());
  std::printf("wrote %s/bench_raycast.json\n", a.out.c_str());
}

void Run(const BenchArgs& a) {
  if (a.size < 8 || a.size > 1024) {
    throw UsageError("--size " + std::to_string(a.size) + ": must be 8 .. 1024");
  }
  if (a.runs < 1 || a.runs > 1000) {
    throw UsageError("--runs " + std::to_string(a.runs) + ": must be 1 .. 1000");
  }
  if (a.batch_ms != -1 && !(a.batch_ms >= 0 && a.batch_ms <= 10000)) {
    throw UsageError("--batch-ms " + std::to_string(a.batch_ms) +
                ": must be 0 .. 10000");
  }
  if (a.view_size < 8 || a.view_size > 1024) {
    throw UsageError("--view-size " + std::to_string(a.view_size) + ": must be 8 .. 1024");
  }
  if (a.no_views && a.views_only) {
    throw UsageError("--views-only: contradicts --no-views");
  }
  host::BenchOptions o;
  o.size = static_cast<uint32_t>(a.size);
  o.runs = a.quick ? std::min(a.runs, 3) : a.runs;
  o.batch_seconds = (a.batch_ms >= 0 ? a.batch_ms : a.quick ? 20 : 50) / 1e3;
  o.quick = a.quick;
  o.rtl = !a.no_rtl;
  o.out_dir = a.out;
  o.data_dir = a.data_dir;
  if (o.data_dir.empty() && !a.no_data) {
    const char* env = std::getenv("VRC_DATA_DIR");
    if (env) o.data_dir = env;
  }
  if (a.fresh_processes != -1 && (a.fresh_processes < 1 || a.fresh_processes > 1000)) {
    throw UsageError("--fresh-processes " + std::to_string(a.fresh_processes) +
                     ": must be 1 .. 1000");
  }
  const int fresh = a.fresh_processes > 0 ? a.fresh_processes : a.quick ? 5 : 15;
  if (a.raycast_rtl_only && (a.no_views || a.views_only || a.raycast_only || a.fresh_only)) {
    throw UsageError("--raycast-rtl-only: contradicts --no-views, --views-only, --raycast-only "
                     "and --fresh-only");
  }
  if (a.fresh_only && (a.no_views || a.views_only || a.raycast_only)) {
    throw UsageError(std::string("--fresh-only: contradicts ") +
                     (a.no_views ? "--no-views" : a.views_only ? "--views-only" : "--raycast-only"));
  }
  if (a.fresh_only) {
    RunFresh(a, o.data_dir, fresh);
    return;
  }
  if (a.raycast_only) {
    RunRaycast(a, o.data_dir);
    return;
  }
  if (a.raycast_rtl_only) {
    RunRaycastRtl(a, o.data_dir);
    return;
  }
  if (!a.views_only) {
    host::ProgressBar bar("bench");
    o.progress = bar.Callback();
    const host::BenchReport rep = host::RunBench(o);
    if (!a.out.empty()) host::WriteBench(rep, a.out);
    std::printf("%s", rep.text.c_str());
    if (!a.out.empty()) {
      std::printf("wrote %s/bench.json and %s/bench.png\n", a.out.c_str(), a.out.c_str());
    }
  }
  if (!a.no_views) {
    RunViews(a, o.batch_seconds, o.runs);
    RunAngles(a, o.data_dir, o.batch_seconds, o.runs);
    RunFresh(a, o.data_dir, fresh);
    RunShade(a, o.data_dir, o.batch_seconds, o.runs);
    RunAxisViews(a, o.data_dir, o.batch_seconds, o.runs);
    RunRaycast(a, o.data_dir);
  }
}

}  // namespace

void RegisterBench(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* c = app.add_subcommand(
      "bench", "render time, samples per second and error of every engine and setting");
  c->add_option("--size", args->size, "edge of the generated sphere (default 128)");
  c->add_option(
      "--runs", args->runs,
      "timed batches a configuration (median; default 5, 3 with --quick)");
  c->add_option(
      "--batch-ms", args->batch_ms,
      "least length of a batch: a fast render is repeated until it has "
      "run this long (default 50, 20 with --quick; 0: one render)");
  c->add_option("--out", args->out, "folder for bench.json and bench.png");
  c->add_option("--data-dir", args->data_dir,
                "folder of the real volumes (default $VRC_DATA_DIR)");
  c->add_flag("--quick", args->quick, "fewer configurations and runs");
  c->add_flag("--no-rtl", args->no_rtl, "leave out the RTL engine");
  c->add_flag("--no-data", args->no_data, "leave out the real volumes");
  c->add_option("--view-size", args->view_size,
                "edge of the sphere of the any-view rows (default 256)");
  c->add_flag("--no-views", args->no_views,
              "leave out the any-view rows (software at 30,0 30,20 45,45 against +z; "
              "every scene at 35,25 and 60,40, skipping on and off, 1 and 2 threads; the walnut "
              "in fresh processes, 1 thread against 2; views "
              "along an axis against --dir) and the shading and MIP rows (software, shaded "
              "and MIP against composite)");
  c->add_flag("--views-only", args->views_only,
              "only the any-view, angle, axis-view, shading and MIP rows (and the "
              "ray-casting board's modelled frame times)");
  c->add_flag("--fresh-only", args->fresh_only,
              "only the fresh-process rows (the walnut at 35,25 and 60,40, `vrc render` "
              "on 1 and 2 threads as new processes in turn; needs the data folder)");
  c->add_option("--fresh-processes", args->fresh_processes,
                "processes of each thread count in the fresh-process rows (1 .. 1000; "
                "default 15, 5 with --quick)");
  c->add_flag("--raycast-only", args->raycast_only,
              "only the ray-casting board's modelled frame times (256^3, 1, 2 and 4 "
              "pipelines; docs/RAYCAST.md)");
  c->add_flag("--raycast-rtl-only", args->raycast_rtl_only,
              "only the Verilated ray-casting core's rows (the 128^3 sphere and the walnut: "
              "clocks a sample, samples a second of CPU; bench_raycast_rtl.json)");
  c->callback([args, c]() {
    if (c->count("--batch-ms") > 0 && args->batch_ms == -1) {  // -1 is "unset" only
      throw UsageError("--batch-ms -1: must be 0 .. 10000");
    }
    if (c->count("--fresh-processes") > 0 && args->fresh_processes == -1) {
      throw UsageError("--fresh-processes -1: must be 1 .. 1000");
    }
    Run(*args);
  });
}

}  // namespace vrc::cli
