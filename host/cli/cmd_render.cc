// SPDX-License-Identifier: MIT
// vrc render: one view of a volume through a map table, by any engine.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/cli/commands.h"
#include "host/cli/render_args.h"
#include "host/cli/volume_args.h"
#include "host/engines/registry.h"
#include "host/core/atomic_file.h"
#include "host/core/error.h"
#include "host/io/export.h"
#include "host/core/geometry.h"
#include "host/core/json_stamp.h"
#include "host/core/thread_pool.h"
#include "host/io/image.h"
#include "host/io/load_volume.h"
#include "host/core/map_table.h"
#include "host/core/progress.h"
#include "host/core/shade_options.h"
#include "host/core/strings.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/core/view.h"
#include "host/core/view_world.h"
#include "host/core/volume.h"
#include "host/core/auto_map.h"
#include "host/core/value_mapping.h"
#include "host/core/view_fit.h"
#include "host/parallel/agree.h"
#include "host/parallel/comm.h"
#include "host/parallel/split_render.h"

namespace vrc::cli {

namespace {

using host::Error;
using host::UsageError;

// The render's size in pixels (rays), before anything renders; at a view
// it refuses an image side above kMaxViewExtent, or none.
std::array<uint32_t, 2> RenderSize(const host::Volume& vol, const host::RenderParams& p) {
  const host::BBox box = p.bbox.empty() ? host::BBox::Whole(vol) : p.bbox;
  if (p.view) {
    const host::ViewGeometry geo(vol, *p.view, box);
    return {geo.width(), geo.height()};
  }
  const host::RayGeometry g(vol, p.dir, box);
  return {g.width, g.height};
}

// The render's and the picture's sizes against --max-pixels, before any
// memory is taken for them.
void CheckPixels(uint32_t width, uint32_t height, const host::DisplayOptions& d,
                 long long max_pixels) {
  const double render_px = static_cast<double>(width) * height;
  const double out_px = std::ceil(width * d.scale) * std::ceil(height * d.scale);
  if (render_px > static_cast<double>(max_pixels) || out_px > static_cast<double>(max_pixels)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "--max-pixels %lld: the render is %u x %u and the picture %.0f x %.0f "
                  "(--scale %g); raise --max-pixels or lower --scale",
                  max_pixels, width, height, std::ceil(width * d.scale),
                  std::ceil(height * d.scale), d.scale);
    throw UsageError(buf);
  }
}

void ParseCenter(const std::string& center, host::DisplayOptions* d) {
  double cx, cy;
  char extra;
  if (std::sscanf(center.c_str(), "%lf,%lf%c", &cx, &cy, &extra) != 2) {
    throw UsageError("--center '" + center + "': expected CX,CY");
  }
  if (!(std::fabs(cx) <= 1e6 && std::fabs(cy) <= 1e6)) {
    throw UsageError("--center '" + center + "': each value must be in -1e6 .. 1e6");
  }
  d->has_center = true;
  d->center_x = cx;
  d->center_y = cy;
}

// The rtl engine's trace window and fault (a seeded random one when
// --inject-fault has no value), once the volume is there.
void ArmRtl(const RenderArgs& a, const host::Volume& vol, const host::MapTable& map,
            const host::RenderParams& p, host::EngineChoice* choice) {
  if (choice->engine != "rtl") return;
  if (!a.trace_window.empty()) {
    choice->rtl.trace_window = host::AsUsageError(
        [&] { return host::ParseTraceWindow(a.trace_window, "--trace-window"); });
  }
  if (!a.inject) return;
  if (!a.fault.empty()) {
    choice->rtl.fault =
        host::AsUsageError([&] { return host::ParseFaultSpec(a.fault, "--inject-fault"); });
    return;
  }
  const uint64_t seed = a.seed >= 0 ? static_cast<uint64_t>(a.seed) : std::random_device{}();
  const host::RenderParams vp = host::Validate(vol, map, p);
  const uint64_t samples = vp.view ? host::ViewGeometry(vol, *vp.view, vp.bbox).SamplesInside()
                                   : host::RayGeometry(vol, vp.dir, vp.bbox).samples_total();
  choice->rtl.fault = host::RandomFault(seed, p.datapath.bits, samples);
  std::fprintf(stderr, "vrc: injecting fault %s (seed %llu)\n",
               host::FaultSpecString(choice->rtl.fault).c_str(),
               static_cast<unsigned long long>(seed));
}

// --values-out: only with mip or minip, a .raw name (or - for standard
// output); the target checked before anything renders.
// Without --map a MIP or MinIP shows the grey of each ray's extreme value
// (host::MakeOpaqueForMip; docs/CLI.md).
void OpaqueAutoMapForModes(host::RenderMode mode, ChosenMap* c) {
  if (c->automatic && mode != host::RenderMode::kComposite) host::MakeOpaqueForMip(&c->map);
}

void CheckValuesOut(const RenderArgs& a, const host::ShadeRequest& shade) {
  const std::string& f = a.values_out;
  if (f.empty()) return;
  if (shade.mode == host::RenderMode::kComposite) {
    throw UsageError("--values-out '" + f + "': needs --mode mip or --mode minip");
  }
  if (!host::IsStdout(f) && host::LowerExtension(f) != ".raw") {
    throw UsageError("--values-out '" + f +
                     "': expected a .raw name (its NRRD header goes beside it) or -");
  }
  if (!host::IsStdout(f)) {
    host::AsUsageError([&] {
      host::CheckSaveTarget(f);
      host::CheckSaveTarget(host::AccumNhdrPath(f));
    });
  }
  if (host::IsStdout(f) && host::IsStdout(a.accum_out)) {
    throw UsageError("--values-out -: standard output has --accum-out's accumulators already");
  }
  if (!host::IsStdout(f) && !a.accum_out.empty() &&
      (f == a.accum_out || host::AccumNhdrPath(f) == host::AccumNhdrPath(a.accum_out))) {
    throw UsageError("--values-out '" + f + "': the same file (or header) as --accum-out '" +
                     a.accum_out + "'");
  }
}

// --accum-out (with a NRRD header beside raw accumulators, for numpy,
// ParaView, Slicer) and -o; the picture's size (0 x 0 without -o).
std::array<uint32_t, 2> WriteOutputs(const RenderArgs& a, const host::RenderResult& r,
                                     const host::DisplayOptions& d,
                                     const host::PictureTurn& turn = {}) {
  const std::string& f = a.accum_out;
  const bool nhdr = f.size() > 4 && f.compare(f.size() - 4, 4, ".raw") == 0;
  // Every target is checked before the first is written: a refused header
  // (an input of the render) must not leave the raw accumulators written.
  const std::string& values = a.values_out;
  for (const std::string& target :
       {f, nhdr ? host::AccumNhdrPath(f) : std::string(), a.output, values,
        values.empty() || host::IsStdout(values) ? std::string() : host::AccumNhdrPath(values)}) {
    if (!target.empty() && !host::IsStdout(target)) host::CheckSaveTarget(target);
  }
  if (!f.empty()) {
    host::WriteAccum(r.accum, f);
    if (nhdr) host::WriteAccumNhdr(r.accum, f);
  }
  if (!values.empty()) {
    const uint32_t w = r.fixed_point ? r.accum.width : r.real.width;
    const uint32_t h = r.fixed_point ? r.accum.height : r.real.height;
    host::WriteValues(r.values, w, h, a.shading.mode, values);
  }
  if (a.output.empty()) return {0, 0};
  const host::RgbImage img =
      host::TurnImage(host::Display(r, d), turn.transpose, turn.flip_x, turn.flip_y);
  host::WriteImage(img, a.output);
  return {img.width, img.height};
}

// Runs `f` on every rank; when any rank fails, every rank throws the first
// failure (rank 0 says it; the others are quiet, host/cli/main.cc).
template <typename F>
void OnEveryRank(host::Comm& comm, F f) {
  std::string mine;
  try {
    f();
  } catch (const std::exception& e) {
    mine = e.what();
    if (mine.empty()) mine = "failed";
  }
  const std::string first = comm.FirstError(mine);
  if (!first.empty()) throw Error(first);
}

std::string CountsBytes(const std::vector<uint64_t>& c) {
  return std::string(reinterpret_cast<const char*>(c.data()), c.size() * sizeof(uint64_t));
}

bool IsVdt(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".vdt") == 0;
}

// `mpirun -n N vrc render ...`: the image's rows split across the ranks, each
// rank holding only its part of the volume (read straight from a .vdt; other
// formats are read whole by each rank, then cut), rank 0 writing the outputs.
int RunSplit(const RenderArgs& a, host::Comm& comm, host::RenderParams p,
             const host::EngineChoice& choice, host::DisplayOptions d) {
  if (!a.trace.empty() || a.inject) {
    throw UsageError(std::string(a.inject ? "--inject-fault" : "--trace") +
                ": one process only (run without mpirun, or with -n 1)");
  }
  if (p.view) {
    throw UsageError(std::string(a.view.empty() ? "--basis " + a.basis : "--view " + a.view) +
                ": one process only: mpirun splits the six axis directions' renders");
  }
  const bool part_read = IsVdt(a.volume) && !a.anatomical;
  std::array<uint32_t, 3> dims{};
  int bits = 16;
  std::array<float, 3> spacing{};
  host::Provenance provenance;  // for the window's file values
  host::Orientation orientation;
  std::unique_ptr<host::Volume> whole;
  OnEveryRank(comm, [&] {
    if (part_read) {
      const host::VdtInfo info = host::ReadVdtInfo(a.volume);
      dims = info.dims;
      bits = info.bits;
      spacing = info.spacing;
      provenance = info.provenance;
      // The orientation, from one voxel of it (LoadVdtBox keeps the file's).
      host::BBox one;
      one.hi = {1, 1, 1};
      orientation = host::LoadVdtBox(a.volume, one).orientation;
    } else {
      whole = std::make_unique<host::Volume>(host::LoadVolume(a.volume, a.anatomical));
      dims = whole->dims();
      bits = whole->bits();
      spacing = whole->spacing;
      provenance = whole->provenance;
      orientation = whole->orientation;
    }
  });
  // Every rank checks what it reads: it reads the whole .vdt once, a chunk
  // at a time, for its checksum and the histogram an automatic map needs,
  // then holds only its part. What each read is compared below.
  std::vector<uint64_t> hist;
  std::string digest;
  OnEveryRank(comm, [&] {
    hist = part_read ? host::CheckVdtVoxels(a.volume) : host::ValueCounts(*whole);
    const std::string counts = CountsBytes(hist);
    char buf[96];
    std::snprintf(buf, sizeof buf, "voxels %016llx",
                  static_cast<unsigned long long>(
                      part_read ? host::Digest(counts.data(), counts.size())
                                : host::Digest(whole->data(), whole->size() * 2)));
    digest = (part_read ? host::VdtHeaderDigest(a.volume) + ", " : "") + buf;
  });

  ChosenMap chosen;
  host::BBox box;
  OnEveryRank(comm, [&] {
    if (!a.map.empty()) {
      chosen.path = a.map;
      chosen.map = host::LoadVmt(a.map);
      chosen.map.CheckFits(bits, a.map, a.volume);
    } else {
      chosen.automatic = true;
      chosen.window = host::AutoWindowOfCounts(hist);
      host::Volume stored_as(1, 1, 1, bits);
      stored_as.provenance = provenance;
      chosen.values = host::ValueMappingOf(stored_as);
      chosen.map = host::WindowedPreset("gray", bits, chosen.window);
      OpaqueAutoMapForModes(ShadeRequestOf(a).mode, &chosen);
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, ", map %016llx",
                  static_cast<unsigned long long>(host::Digest(
                      chosen.map.entries().data(), chosen.map.entries().size() * 4)));
    digest = a.volume + ": " + digest + buf;
    box.hi = dims;
    if (!a.bbox.empty()) box = host::ParseBBox(a.bbox, dims, "--bbox");
    host::Volume probe(1, 1, 1, bits);
    probe.spacing = spacing;
    if (!a.no_aspect) host::SpacingStretch(probe, p.dir, &d.stretch_x, &d.stretch_y);
    if (!a.center.empty()) ParseCenter(a.center, &d);
    const double w = dims[p.dir.u_axis()], h = dims[p.dir.v_axis()];
    FitPicture(a, dims[p.dir.u_axis()], dims[p.dir.v_axis()], &d);
    if (w * h > static_cast<double>(a.max_pixels) ||
        std::ceil(w * d.scale) * std::ceil(h * d.scale) > static_cast<double>(a.max_pixels)) {
      throw UsageError("--max-pixels " + std::to_string(a.max_pixels) + ": the render is " +
                  std::to_string(dims[p.dir.u_axis()]) + " x " +
                  std::to_string(dims[p.dir.v_axis()]) + " (or its picture); raise it");
    }
  });

  // The same volume and map on every rank (a rank whose copy of the file
  // differs would render its rows of another volume into the image).
  const std::string diff = host::Disagreement(comm, "volume and map", digest);
  if (!diff.empty()) throw Error(diff);
  if (chosen.automatic && comm.rank() == 0) {
    std::fprintf(stderr, "vrc: no --map: gray over %s of %s\n",
                 host::WindowText(chosen.window, chosen.values).c_str(),
                 a.volume.c_str());
  }

  const int va = p.dir.v_axis();
  const host::RowRange rows = host::RowsOfRank(box.lo[va], box.hi[va], comm.rank(), comm.size());
  const host::BBox part = host::PartOfBox(box, p.dir, rows);
  host::RenderResult mine;
  if (!choice.notice.empty() && comm.rank() == 0) {
    std::fprintf(stderr, "vrc: notice: %s\n", choice.notice.c_str());
  }
  OnEveryRank(comm, [&] {
    if (part.empty()) return;
    host::Volume sub = part_read ? host::LoadVdtBox(a.volume, part) : host::CropVolume(*whole, part);
    whole.reset();
    host::RenderParams rp = p;
    rp.bbox = host::BBox{};
    if (rp.threads == 0) {
      rp.threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / comm.size());
    }
    std::unique_ptr<host::Renderer> engine = host::MakeRenderer(choice);
    mine = engine->Render(sub, chosen.map, rp);
  });
  whole.reset();
  host::SplitResult all;
  OnEveryRank(comm, [&] {
    all = host::GatherParts(comm, mine, part, p.dir, dims, !choice.maximum,
                            choice.datapath.bits, mine.engine.empty() ? choice.engine : mine.engine);
  });
  if (comm.rank() != 0) return 0;
  if (all.result.engine.empty()) all.result.engine = choice.engine;
  // The picture turned to its up as one process turns it.
  host::Volume probe(1, 1, 1, bits);
  probe.orientation = orientation;
  const host::PictureTurn turn = DirTurn(a, probe, p.dir);
  const std::array<uint32_t, 2> image = WriteOutputs(a, all.result, d, turn);
  if (a.json) {
    host::RenderParams rendered = p;
    rendered.bbox = box;
    nlohmann::json j = host::StatsJson(choice, rendered, all.result);
    host::StampJson(j);
    AddMapJson(chosen, j);
    if (!a.output.empty()) j["image"] = {image[0], image[1]};
    j["ranks"] = comm.size();
    j["samples_per_rank"] = all.samples_per_rank;
    j["peak_rss_per_rank"] = all.peak_rss_per_rank;
    std::printf("%s\n",
                j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  }
  return 0;
}

int Run(const RenderArgs& a) {
  // Everything that can be checked without loading is checked first.
  host::RenderParams p;
  p.dir = host::ParseDirection(a.dir, "--dir");
  host::ViewChoice req =
      host::ParseViewRequest(a.view, a.basis, a.up, a.dir_given, a.dir, a.anatomical);
  req.step = a.step;
  host::CheckStepRequest(req);
  ParseSpacing(a.spacing);
  p.skip = !a.no_skip;
  p.threads = a.threads;
  p.ert_threshold = a.ert_threshold;
  CheckErtThreshold(a);
  const host::ShadeRequest shade = ShadeRequestOf(a);
  p.mode = shade.mode;
  p.want_values = !a.values_out.empty();
  CheckValuesOut(a, shade);
  host::EngineChoice choice = host::ResolveEngine(Request(a));
  CheckShadeEngine(shade, choice);
  p.datapath = choice.datapath;
  host::DisplayOptions d = ParseDisplay(a);
  if (!a.output.empty()) host::CheckImagePath(a.output, "-o");
  if (!a.trace_window.empty() && a.trace.empty()) {
    throw UsageError("--trace-window '" + a.trace_window + "': needs --trace FILE");
  }
  host::AsUsageError([&] {
    if (!a.trace_window.empty()) host::ParseTraceWindow(a.trace_window, "--trace-window");
    if (!a.fault.empty()) host::ParseFaultSpec(a.fault, "--inject-fault");
  });
  if (choice.maximum && !a.accum_out.empty()) {
    throw UsageError("--accum-out: quality maximum has no fixed-point accumulators");
  }

  host::Comm comm;
  if (comm.size() > 1) {
    if (req.kind != host::ViewChoice::Kind::kNone) {
      throw Error(std::string(a.view.empty() ? "--basis " + a.basis : "--view " + a.view) +
                  ": one process only: mpirun splits the six axis directions' renders");
    }
    if (shade.active()) {
      // A rank holds only its rows of the volume; a gradient at their edge
      // reads its neighbour's.
      throw UsageError(std::string(shade.shade ? "--shade" : "--gradient-opacity") +
                       ": one process only (run without mpirun, or with -n 1)");
    }
    if (!a.values_out.empty()) {
      throw UsageError("--values-out " + a.values_out +
                       ": one process only (run without mpirun, or with -n 1)");
    }
    if (!a.up.empty() || !a.spacing.empty()) {
      throw Error(std::string(a.up.empty() ? "--spacing " + a.spacing : "--up " + a.up) +
                  ": one process only (run without mpirun, or with -n 1)");
    }
    return RunSplit(a, comm, p, choice, d);
  }

  // The software engines' threads start now, while the volume is read, and
  // wait for the render awake (host/core/thread_pool.h, ThreadsAwake; at
  // most 50 ms, released once the render is done).
  std::optional<host::ThreadsAwake> awake;
  if (choice.engine == "software" || choice.maximum) awake.emplace(p.threads);
  // Held by pointer so that it can go before the pictures are made: a big
  // render's peak memory is then the volume or the pictures, not both.
  auto volume = std::make_unique<host::Volume>(LoadRenderVolume(a, req));
  const host::Volume& vol = *volume;
  // A view is spacing-true in itself (docs/DATAPATH.md "World-space views"): no stretch.
  p.view = host::ResolveView(req, vol, !a.no_aspect);
  const host::PictureTurn turn = p.view ? host::PictureTurn{} : DirTurn(a, vol, p.dir);
  const ChosenMap chosen = LoadMapOrAuto(a.map, vol, a.volume, p.mode);
  // A finer step: the map's opacity corrected for it (composite only: a MIP
  // shows one sample's entry).
  const host::MapTable map = p.mode == host::RenderMode::kComposite
                                 ? host::StepOpacityMap(chosen.map, req.step)
                                 : chosen.map;
  if (!a.no_aspect && !p.view) AspectStretch(vol, p.dir, &d.stretch_x, &d.stretch_y);
  if (!a.bbox.empty()) p.bbox = host::ParseBBox(a.bbox, vol, "--bbox");
  p.shade = host::MakeShadeSetup(shade, vol, req, !a.no_aspect);
  if (!a.center.empty()) ParseCenter(a.center, &d);
  const std::array<uint32_t, 2> size = RenderSize(vol, p);
  FitPicture(a, size[0], size[1], &d);
  CheckPixels(size[0], size[1], d, a.max_pixels);

  if (!choice.notice.empty()) {
    std::fprintf(stderr, "vrc: notice: %s\n", choice.notice.c_str());
  }
  ArmRtl(a, vol, map, p, &choice);
  std::unique_ptr<host::Renderer> engine = host::MakeRenderer(choice);
  host::ProgressBar bar("render " + choice.engine);
  p.progress = bar.Callback();
  const host::RenderResult r = engine->Render(vol, map, p);
  awake.reset();  // the pictures are written on this thread alone
  const host::RenderParams rendered = host::Validate(vol, map, p);
  volume.reset();

  const std::array<uint32_t, 2> image = WriteOutputs(a, r, d, turn);
  if (a.json) {
    nlohmann::json j = host::StatsJson(choice, rendered, r);
    if (!p.view && !turn.identity()) {
      j["picture_turn"] = {{"transpose", turn.transpose}, {"flip_x", turn.flip_x},
                           {"flip_y", turn.flip_y}};
    }
    host::AddShadeJson(shade, p.shade.get(), host::ViewerDirection(rendered), j);
    if (!a.values_out.empty()) j["values_out"] = a.values_out;
    host::StampJson(j);
    AddMapJson(chosen, j);
    if (!a.output.empty()) j["image"] = {image[0], image[1]};
    std::printf("%s\n",
                j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  }
  return 0;
}

}  // namespace

void RegisterRender(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* c = app.add_subcommand("render", "render a volume through a map table");
  AddVolumeOptions(c, args.get());
  c->add_flag("--no-aspect", args->no_aspect,
              "one picture pixel a ray on both axes, whatever the spacing; --view in "
              "voxel space");
  AddEngineOptions(c, args.get());
  c->add_option("--dir", args->dir, "view direction: +x -x +y -y +z -z (default +z)");
  c->add_option("--view", args->view,
                "any view direction AZ,EL in degrees, in world space (docs/DATAPATH.md, World-space views; "
                "0,0 is +z with the default up), or with --anatomical a named view: anterior, "
                "posterior, left, right, superior, inferior; not with --dir or --basis");
  AddUpOption(c, args.get());
  AddStepOption(c, args.get());
  c->add_option("--basis", args->basis,
                "any view as nine Q16 integers Ux,Uy,Uz,Vx,Vy,Vz,Dx,Dy,Dz (65536 = 1.0); "
                "not with --dir or --view");
  AddSamplingOptions(c, args.get());
  c->add_option("-o,--output", args->output, "image (.png, .tif, .exr)");
  c->add_option("--accum-out", args->accum_out,
                "raw accumulators: .raw (uint16 LE Cr,Cg,Cb,A, with a NRRD header F.nhdr "
                "beside it) or a 16-bit RGBA image");
  AddShadeOptions(c, &args->shading);
  c->add_option("--values-out", args->values_out,
                "with --mode mip or minip: each pixel's extreme value, W x H uint16 "
                "LE, x fastest, row 0 at the top, to F.raw with a NRRD header F.nhdr "
                "beside it (- for standard output, no header)");
  c->add_option("--trace", args->trace,
                "rtl engine: waveform file, .fst, or .vcd (converted from FST by "
                "GTKWave's fst2vcd); one thread while tracing");
  c->add_option("--trace-window", args->trace_window,
                "with --trace: record only the rays u0..u1, v0..v1 (inclusive), as u0:u1,v0:v1");
  c->add_option("--inject-fault", args->fault,
                "rtl engine: fault KIND:REG:BIT@SAMPLE (flip|stuck0|stuck1, a|r|g|b; --core "
                "improved also fd|fs|ag|rs|m, flip only), or a seeded random one without a value")
      ->expected(0, 1);
  c->add_option("--seed", args->seed, "rtl engine: seed of the random --inject-fault");
  AddPictureOptions(c, args.get());
  c->add_option("--center", args->center, "render pixel CX,CY shown at the image centre");
  c->add_flag("--json", args->json, "print the render's figures as JSON");
  c->callback([args, c]() {
    args->inject = c->count("--inject-fault") > 0;
    args->dir_given = c->count("--dir") > 0;
    const int rc = Run(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace vrc::cli
