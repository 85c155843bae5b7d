// SPDX-License-Identifier: MIT
// vrc sheet: renders side by side with captions, like the paper's Figure 8
// (8-bit, standard, 16-bit, maximum). Either existing pictures, or one volume
// rendered at several qualities by the software engines.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "host/cli/commands.h"
#include "host/cli/volume_args.h"
#include "host/core/view_world.h"
#include "host/io/load_volume.h"
#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/io/image.h"
#include "host/io/image_io.h"
#include "host/core/map_table.h"
#include "host/analysis/plot.h"
#include "host/engines/registry.h"
#include "host/engines/renderer.h"
#include "host/core/volume.h"
#include "host/core/strings.h"

namespace vrc::cli {

namespace {

using host::Error;
using host::UsageError;

struct SheetArgs {
  std::vector<std::string> inputs;
  std::string captions, output, title, map, qualities, dir = "+z";
  std::string rounding = "trunc", finish = "over";
  std::string view;  // any view direction AZ,EL
  double step = 1;   // --step (docs/DATAPATH.md "A finer step")
  int columns = 0, scale = 1;
  bool anatomical = false, dir_given = false, scale_given = false;
};

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t p = s.find(',', start);
    out.push_back(s.substr(start, p == std::string::npos ? p : p - start));
    if (p == std::string::npos) break;
    start = p + 1;
  }
  return out;
}

host::PlotImage ToPlotImage(const host::RgbImage& in) {
  host::PlotImage out;
  out.width = in.width;
  out.height = in.height;
  out.rgb.resize(uint64_t{in.width} * in.height * 3);
  for (size_t i = 0; i < out.rgb.size(); ++i) {
    const float v = std::clamp(in.data[i], 0.0f, 1.0f);
    out.rgb[i] = static_cast<uint8_t>(std::lround(v * 255.0f));
  }
  return out;
}

// One quality of the sheet-from-volume form: "standard", "maximum" or a
// width 8..16 (custom quality).
struct Quality {
  bool maximum = false;
  int bits = host::kStandardBits;
  std::string caption;
};

Quality ParseQuality(const std::string& s) {
  Quality q;
  if (s == "standard") {
    q.caption = "standard";
    return q;
  }
  if (s == "maximum") {
    q.maximum = true;
    q.caption = "maximum";
    return q;
  }
  int bits = 0;
  char extra;
  if (std::sscanf(s.c_str(), "%d%c", &bits, &extra) != 1 ||
      bits < host::kMinBits || bits > host::kMaxBits) {
    throw UsageError("--qualities '" + s +
                "': expected standard, maximum or a width 8..16");
  }
  q.bits = bits;
  q.caption = std::to_string(bits) + "-bit";
  return q;
}

// The sheet's layout: cells of the largest picture at `scale`, captions
// under each, a title above.
struct SheetLayout {
  int cols = 1, rows = 1;
  uint32_t cw = 0, ch = 0;  // a cell's picture area
  int64_t width = 0, height = 0;
};
constexpr int kPad = 12, kCaptionH = 28, kTitleH = 34;

SheetLayout Layout(const std::vector<host::PlotImage>& images, const std::string& title,
                   int columns, int scale) {
  SheetLayout l;
  const int n = static_cast<int>(images.size());
  l.cols = columns > 0 ? std::min(columns, n) : n;
  l.rows = (n + l.cols - 1) / l.cols;
  for (const host::PlotImage& im : images) {
    l.cw = std::max(l.cw, im.width * scale);
    l.ch = std::max(l.ch, im.height * scale);
  }
  l.width = int64_t{l.cols} * (l.cw + kPad) + kPad;
  l.height = int64_t{l.rows} * (l.ch + kCaptionH + kPad) + kPad + (title.empty() ? 0 : kTitleH);
  return l;
}

// Without --scale: the least whole scale up to 8 that makes the sheet's
// longer side at least 512 pixels (vrc render's default picture side).
int DefaultScale(const std::vector<host::PlotImage>& images, const std::string& title,
                 int columns) {
  int k = 1;
  while (k < 8) {
    const SheetLayout l = Layout(images, title, columns, k);
    if (std::max(l.width, l.height) >= 512) break;
    ++k;
  }
  return k;
}

// Lays `images` out in a grid, captions under each, via gnuplot multiplot.
void ComposeSheet(const std::vector<host::PlotImage>& images,
                  const std::vector<std::string>& captions,
                  const std::string& title, int columns, int scale,
                  const std::string& png_path) {
  const int n = static_cast<int>(images.size());
  const SheetLayout l = Layout(images, title, columns, scale);
  const int cols = l.cols;
  const uint32_t cw = l.cw, ch = l.ch;
  const int pad = kPad, caption_h = kCaptionH, title_h = title.empty() ? 0 : kTitleH;
  const int64_t width = l.width, height = l.height;
  if (width > 16384 || height > 16384) {
    throw UsageError("sheet size " + std::to_string(width) + "x" +
                std::to_string(height) +
                ": above 16384 a side; use fewer --columns or a smaller --scale");
  }
  const int w = static_cast<int>(std::max<int64_t>(width, 64));
  const int h = static_cast<int>(std::max<int64_t>(height, 64));
  host::GnuplotJob job;
  std::string s = "set multiplot\nunset key\nunset border\nunset tics\n";
  s += "set object 1 rectangle from screen 0,0 to screen 1,1 behind "
       "fillcolor rgb 'white' fillstyle solid noborder\n";
  auto sx = [&](double px) { return px / w; };
  auto sy = [&](double py) { return 1.0 - py / h; };  // from the top
  char buf[256];
  int label = 1;
  if (!title.empty()) {
    std::snprintf(buf, sizeof buf, "set label %d %s at screen 0.5,%.6f center font ',14'\n",
                  label++, host::GnuplotQuote(title).c_str(), sy(title_h * 0.6));
    s += buf;
  }
  for (int i = 0; i < n; ++i) {
    const int r = i / cols, c = i % cols;
    const double cell_x = pad + c * double(cw + pad);
    const double cell_y = title_h + pad + r * double(ch + caption_h + pad);
    const double iw = images[i].width * scale, ih = images[i].height * scale;
    const double x0 = cell_x + (cw - iw) / 2, y0 = cell_y + (ch - ih) / 2;
    if (i < static_cast<int>(captions.size()) && !captions[i].empty()) {
      std::snprintf(buf, sizeof buf, "set label %d %s at screen %.6f,%.6f center\n",
                    label++, host::GnuplotQuote(captions[i]).c_str(),
                    sx(cell_x + cw / 2.0), sy(cell_y + ch + caption_h * 0.55));
      s += buf;
    }
    std::snprintf(buf, sizeof buf,
                  "set lmargin at screen %.6f\nset rmargin at screen %.6f\n"
                  "set tmargin at screen %.6f\nset bmargin at screen %.6f\n",
                  sx(x0), sx(x0 + iw), sy(y0), sy(y0 + ih));
    s += buf;
    s += "set xrange [0:" + std::to_string(images[i].width) + "]\n";
    s += "set yrange [0:" + std::to_string(images[i].height) + "]\n";
    s += "plot " + host::AddRgbImage(job, "image" + std::to_string(i) + ".bin",
                                     images[i]) +
         "\n";
    // Each label and the background are drawn by one plot only (a label
    // drawn again by later plots turns bold).
    s += "unset label\n";
    if (i == 0) s += "unset object 1\n";
  }
  s += "unset multiplot\n";
  job.Run(s, png_path, w, h);
}

void Run(const SheetArgs& a) {
  host::RefuseStdoutImage(a.output, "-o");
  if (!host::EndsWithNoCase(a.output, ".png")) {
    throw UsageError("-o '" + a.output + "': a sheet is written as PNG; use a .png name");
  }
  if (a.scale_given && (a.scale < 1 || a.scale > 8)) {
    throw UsageError("--scale " + std::to_string(a.scale) + ": must be 1..8");
  }
  if (a.columns < 0 || a.columns > 64) {
    throw UsageError("--columns " + std::to_string(a.columns) + ": must be 1..64");
  }
  host::CheckStep(a.step);
  std::vector<std::string> captions;
  if (!a.captions.empty()) captions = SplitList(a.captions);
  std::vector<host::PlotImage> images;

  // A volume is rendered through --map, or without it through the map
  // fitted to its histogram.
  const bool render_volume =
      !a.map.empty() ||
      (a.inputs.size() == 1 && host::IsVolumeFileName(a.inputs[0]));
  if (render_volume) {
    // One volume at several qualities.
    if (a.inputs.size() != 1) {
      throw UsageError("sheet --map: give exactly one volume (.vdt), got " +
                  std::to_string(a.inputs.size()) + " inputs");
    }
    std::vector<Quality> qs;
    for (const std::string& q : SplitList(
             a.qualities.empty() ? "8,standard,16,maximum" : a.qualities)) {
      qs.push_back(ParseQuality(q));
    }
    if (!captions.empty() && captions.size() != qs.size()) {
      throw UsageError("--captions: " + std::to_string(captions.size()) +
                  " captions for " + std::to_string(qs.size()) + " qualities");
    }
    host::RenderParams p;
    p.dir = host::ParseDirection(a.dir, "--dir");
    host::ViewChoice view_req =
        host::ParseViewRequest(a.view, "", "", a.dir_given, a.dir, a.anatomical);
    view_req.step = a.step;
    host::CheckStepRequest(view_req);
    p.datapath.rounding = host::ParseRounding(a.rounding, "--rounding");
    host::DisplayOptions d;
    d.finish = host::ParseFinish(a.finish, "--finish");
    const host::Volume vol = host::LoadVolume(a.inputs[0], a.anatomical);
    // A view is spacing-true in itself (docs/DATAPATH.md "World-space views"): no stretch.
    p.view = host::ResolveView(view_req, vol, true);
    const ChosenMap chosen = LoadMapOrAuto(a.map, vol, a.inputs[0]);
    const host::MapTable map = host::StepOpacityMap(chosen.map, a.step);  // a composite
    if (!p.view) AspectStretch(vol, p.dir, &d.stretch_x, &d.stretch_y);
    for (size_t i = 0; i < qs.size(); ++i) {
      host::EngineRequest req;  // the software engines, through the registry
      if (qs[i].maximum) {
        req.quality = "maximum";
      } else {
        req.bits = qs[i].bits;
      }
      req.rounding = a.rounding;
      const host::EngineChoice c = host::ResolveEngine(req);
      p.datapath.bits = qs[i].bits;
      const host::RenderResult r = host::MakeRenderer(c)->Render(vol, map, p);
      images.push_back(ToPlotImage(host::Display(r, d)));
      if (captions.size() < qs.size()) captions.push_back(qs[i].caption);
    }
  } else {
    if (!a.qualities.empty()) {
      throw UsageError("--qualities: only with --map (rendering a volume)");
    }
    if (a.step != 1) {
      throw UsageError("--step " + host::Num(a.step, 6) +
                       ": only with --map and --view (rendering a volume)");
    }
    if (a.inputs.empty()) throw UsageError("sheet: no images given");
    if (!captions.empty() && captions.size() != a.inputs.size()) {
      throw UsageError("--captions: " + std::to_string(captions.size()) +
                  " captions for " + std::to_string(a.inputs.size()) + " images");
    }
    for (const std::string& path : a.inputs) {
      if (host::IsVolumeFileName(path)) {
        throw UsageError(path + ": a volume among pictures; sheet renders one volume "
                    "(alone, with or without --map) or lays out pictures");
      }
      images.push_back(ToPlotImage(host::ReadImage(path)));
    }
  }
  const int scale = a.scale_given ? a.scale : DefaultScale(images, a.title, a.columns);
  ComposeSheet(images, captions, a.title, a.columns, scale, a.output);
}

}  // namespace

void RegisterSheet(CLI::App& app) {
  auto args = std::make_shared<SheetArgs>();
  CLI::App* c = app.add_subcommand(
      "sheet",
      "renders side by side with captions (the paper's Figure 8): either "
      "pictures IMG... or one VOL.vdt with --map and --qualities");
  c->add_option("inputs", args->inputs,
                "pictures, or one volume (.vdt or any file vrc import reads; "
                "without --map through the map fitted to its histogram)")
      ->required();
  c->add_option("--captions", args->captions,
                "comma-separated captions, one a picture");
  c->add_option("--title", args->title, "a title above the sheet");
  c->add_option("--columns", args->columns, "pictures a row (default all)");
  c->add_option("--scale", args->scale,
                "output pixels a picture pixel, 1..8 (default: the least that makes "
                "the sheet's longer side at least 512)");
  c->add_option("--map", args->map, "render the volume through this map table");
  c->add_option("--qualities", args->qualities,
                "with --map: comma-separated standard, maximum or widths 8..16 "
                "(default 8,standard,16,maximum)");
  c->add_option("--dir", args->dir, "with --map: view direction (default +z)");
  c->add_option("--view", args->view,
                "with --map: any view direction AZ,EL in degrees (as vrc render)");
  c->add_option("--step", args->step,
                "with --view: a sample every STEP voxels, 1/16 .. 1 (as vrc render)");
  c->add_flag("--anatomical", args->anatomical,
              "a volume: turn it to RAS+ voxel order first (as vrc render --anatomical)");
  c->add_option("--rounding", args->rounding, "with --map: trunc or nearest");
  c->add_option("--finish", args->finish, "with --map: over (default) or paper");
  c->add_option("-o,--output", args->output, "sheet (.png)")->required();
  c->callback([args, c]() {
    args->dir_given = c->count("--dir") > 0;
    args->scale_given = c->count("--scale") > 0;
    Run(*args);
  });
}

}  // namespace vrc::cli
