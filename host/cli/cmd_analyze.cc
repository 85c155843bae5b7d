// SPDX-License-Identifier: MIT
// vrc analyze: the paper's Render Analysis. Renders at maximum quality, then
// at every B in both roundings, and reports the error of each.
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "host/analysis/analysis.h"
#include "host/cli/commands.h"
#include "host/cli/render_args.h"
#include "host/cli/volume_args.h"
#include "host/core/shade_options.h"
#include "host/engines/renderer.h"
#include "host/core/view_world.h"
#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/json_stamp.h"
#include "host/io/image.h"
#include "host/io/image_io.h"
#include "host/io/load_volume.h"
#include "host/core/map_table.h"
#include "host/core/progress.h"
#include "host/core/volume.h"

namespace vrc::cli {

namespace {

using host::Error;
using host::UsageError;

struct AnalyzeArgs {
  std::string volume, map, dir = "+z", bbox, output, finish = "over", background;
  std::string view, basis;  // any view direction
  bool dir_given = false;
  int min_bits = host::kMinBits, max_bits = host::kMaxBits, threads = 0;
  bool json = false, anatomical = false;
  double step = 1;          // --step (docs/DATAPATH.md "A finer step")
  host::ShadeText shading;  // docs/DATAPATH.md "Shading"
};

void Run(const AnalyzeArgs& a) {
  host::AnalysisOptions o;
  o.dir = host::ParseDirection(a.dir, "--dir");
  host::ViewChoice view_req =
      host::ParseViewRequest(a.view, a.basis, "", a.dir_given, a.dir, a.anatomical);
  view_req.step = a.step;
  host::CheckStepRequest(view_req);
  o.display.finish = host::ParseFinish(a.finish, "--finish");
  if (!a.background.empty()) {
    double c[3];
    char extra;
    if (std::sscanf(a.background.c_str(), "%lf,%lf,%lf%c", &c[0], &c[1], &c[2],
                    &extra) != 3 ||
        !(c[0] >= 0 && c[0] <= 255 && c[1] >= 0 && c[1] <= 255 && c[2] >= 0 &&
          c[2] <= 255)) {
      throw UsageError("--background '" + a.background +
                  "': expected R,G,B each in 0 .. 255");
    }
    for (int i = 0; i < 3; ++i) o.display.background[i] = c[i] / 255.0;
  }
  for (int b : {a.min_bits, a.max_bits}) {
    if (b < host::kMinBits || b > host::kMaxBits) {
      throw UsageError("--min-bits/--max-bits " + std::to_string(b) + ": must be 8 .. 16");
    }
  }
  if (a.min_bits > a.max_bits) {
    throw UsageError("--min-bits " + std::to_string(a.min_bits) + ": above --max-bits " +
                std::to_string(a.max_bits));
  }
  const host::ShadeRequest shade = host::ParseShadeRequest(a.shading);
  o.mode = shade.mode;
  o.min_bits = a.min_bits;
  o.max_bits = a.max_bits;
  o.threads = a.threads;
  if (!a.output.empty()) {
    const std::string& p = a.output;
    host::RefuseStdoutImage(p, "-o");
    if (p.size() < 4 || (p.compare(p.size() - 4, 4, ".png") != 0 &&
                         p.compare(p.size() - 4, 4, ".PNG") != 0)) {
      throw UsageError("-o '" + p + "': the plot is written as PNG; use a .png name");
    }
  }
  const host::Volume vol = host::LoadVolume(a.volume, a.anatomical);
  // In world space, as vrc render's (docs/DATAPATH.md "World-space views").
  o.view = host::ResolveView(view_req, vol, true);
  // What the output names the view by.
  const std::string view_name = o.view ? "view " + o.view->ToString() : o.dir.Name();
  const ChosenMap chosen = LoadMapOrAuto(a.map, vol, a.volume, shade.mode);
  // A finer step: the map's opacity corrected for it (composite only).
  const host::MapTable map = shade.mode == host::RenderMode::kComposite
                                 ? host::StepOpacityMap(chosen.map, a.step)
                                 : chosen.map;
  if (!a.bbox.empty()) o.bbox = host::ParseBBox(a.bbox, vol, "--bbox");
  o.shade = host::MakeShadeSetup(shade, vol, view_req, true);

  host::ProgressBar bar("analyze");
  o.progress = bar.Callback();
  const std::vector<host::AnalysisRow> rows = host::Analyze(vol, map, o);

  if (!a.output.empty()) {
    host::PlotAnalysis(rows, a.volume + " " + view_name + ": error against maximum quality",
                       a.output);
  }
  if (a.json) {
    nlohmann::json j = host::AnalysisJson(rows);
    j["volume"] = a.volume;
    AddMapJson(chosen, j);
    j["dir"] = o.view ? nlohmann::json(nullptr) : nlohmann::json(o.dir.Name());
    if (o.view) j["basis"] = {{"u", o.view->u}, {"v", o.view->v}, {"d", o.view->d}};
    j["finish"] = a.finish;
    host::RenderParams shown;
    shown.dir = o.dir;
    shown.view = o.view;
    shown.shade = o.shade;
    host::AddShadeJson(shade, o.shade.get(), host::ViewerDirection(shown), j);
    host::StampJson(j);
    std::printf("%s\n",
                j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  } else {
    std::string how;
    if (shade.mode != host::RenderMode::kComposite) how = std::string(", ") + host::RenderModeName(shade.mode);
    if (shade.shade) how += ", shaded";
    if (!shade.fg.empty()) how += ", gradient opacity " + shade.gradient_opacity;
    std::printf("%s through %s, %s%s, against maximum quality (finish %s):\n",
                a.volume.c_str(), chosen.automatic ? "the auto map" : a.map.c_str(),
                view_name.c_str(), how.c_str(), a.finish.c_str());
    std::printf("%s", host::AnalysisTable(rows).c_str());
  }
}

}  // namespace

void RegisterAnalyze(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* c = app.add_subcommand(
      "analyze", "error of every B and rounding against maximum quality");
  c->add_option("volume", args->volume,
                "volume: .vdt or any file vrc import reads")->required();
  c->add_option("--map", args->map,
                "map table (.vmt); default: gray over a window chosen from the "
                "volume's histogram");
  c->add_option("--dir", args->dir, "view direction: +x -x +y -y +z -z (default +z)");
  c->add_option("--view", args->view, "any view direction AZ,EL in degrees (as vrc render)");
  c->add_option("--basis", args->basis,
                "any view as nine Q16 integers Ux,Uy,Uz,Vx,Vy,Vz,Dx,Dy,Dz (as vrc render)");
  c->add_option("--step", args->step,
                "with --view: a sample every STEP voxels, 1/16 .. 1 (as vrc render)");
  c->add_flag("--anatomical", args->anatomical,
              "turn the volume to RAS+ voxel order first (as vrc render --anatomical)");
  c->add_option("--bbox", args->bbox, "bounding box x0:x1,y0:y1,z0:z1");
  c->add_option("--finish", args->finish, "over (default) or paper");
  // Er of a shaded (or MIP) render against the maximum engine's, shaded alike.
  AddShadeOptions(c, &args->shading);
  c->add_option("--background", args->background, "background colour R,G,B (0..255)");
  c->add_option("--min-bits", args->min_bits, "smallest B (default 8)");
  c->add_option("--max-bits", args->max_bits, "largest B (default 16)");
  c->add_option("--threads", args->threads, "threads (0 = all cores)");
  c->add_option("-o,--output", args->output, "plot of error against bits (.png)");
  c->add_flag("--json", args->json, "print the rows as JSON");
  c->callback([args, c]() {
    args->dir_given = c->count("--dir") > 0;
    Run(*args);
  });
}

}  // namespace vrc::cli
