// SPDX-License-Identifier: MIT
#include "host/cli/render_args.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "host/cli/commands.h"
#include "host/core/error.h"
#include "host/core/orientation.h"
#include "host/io/load_volume.h"

namespace vrc::cli {

namespace {

std::array<double, 3> ParseTriple(const std::string& s,
                                  const std::string& option, double lo,
                                  double hi) {
  std::array<double, 3> v{};
  char extra;
  if (std::sscanf(s.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &extra) !=
      3) {
    throw host::UsageError(option + " '" + s + "': expected three numbers a,b,c");
  }
  for (double x : v) {
    if (!(x >= lo && x <= hi)) {
      throw host::UsageError(option + " '" + s + "': each value must be in " +
                        std::to_string(static_cast<int>(lo)) + " .. " +
                        std::to_string(static_cast<int>(hi)));
    }
  }
  return v;
}

}  // namespace

void AddVolumeOptions(CLI::App* c, RenderArgs* a) {
  c->add_option("volume", a->volume,
                "volume: .vdt or any file vrc import reads")
      ->required();
  c->add_option("--map", a->map,
                "map table (.vmt); default: gray over a window chosen from the "
                "volume's histogram");
  c->add_flag("--anatomical", a->anatomical,
              "turn the volume to RAS+ voxel order first (x to Right, y to "
              "Anterior, z to Superior) by whole axis flips and swaps");
  c->add_option("--spacing", a->spacing,
                "X,Y,Z: the voxel spacing in world units, in place of the file's");
}

void AddUpOption(CLI::App* c, RenderArgs* a) {
  c->add_option("--up", a->up,
                "the world direction shown at the top: +x -x +y -y +z -z or X,Y,Z "
                "(default: superior for an oriented volume, else -y; "
                "docs/DATAPATH.md, World-space views)");
}

void AddStepOption(CLI::App* c, RenderArgs* a) {
  c->add_option("--step", a->step,
                "with --view: a sample every STEP voxels along the rays, 1/16 .. 1 (default 1; "
                "finer steps take more samples and ease the rings of a surface nearly along "
                "the slices; the map's opacity is corrected for the step: docs/DATAPATH.md, "
                "A finer step)");
}

std::optional<std::array<float, 3>> ParseSpacing(const std::string& s) {
  if (s.empty()) return std::nullopt;
  std::array<double, 3> v{};
  char extra;
  if (std::sscanf(s.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &extra) != 3) {
    throw host::UsageError("--spacing '" + s + "': expected three numbers X,Y,Z");
  }
  std::array<float, 3> out{};
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(v[i]) && v[i] > 0 && v[i] < 1e30)) {
      throw host::UsageError("--spacing '" + s + "': each must be a finite number above 0");
    }
    out[i] = static_cast<float>(v[i]);
  }
  return out;
}

host::Volume LoadRenderVolume(const RenderArgs& a, const host::ViewChoice& req) {
  const auto spacing = ParseSpacing(a.spacing);
  const bool named = req.kind == host::ViewChoice::Kind::kNamed;
  host::Volume v = host::LoadVolume(a.volume, a.anatomical && !named);
  if (named) {
    if (!v.orientation.known) {
      throw host::UsageError("--view '" + req.text + "': " + a.volume +
                             " gives no orientation, so it has no anatomical views");
    }
    v = host::ReorientToRas(v, a.volume);
  }
  if (spacing) v.spacing = *spacing;
  return v;
}

host::PictureTurn DirTurn(const RenderArgs& a, const host::Volume& vol,
                          host::Direction dir) {
  std::optional<host::Vec3> up;
  if (!a.up.empty()) up = host::ParseUp(a.up, "--up");
  return host::DirPictureTurn(vol, dir, up, "--up");
}

void AddEngineOptions(CLI::App* c, RenderArgs* a) {
  // The engines and their cores: the registry's table.
  c->add_option("--engine", a->engine, host::EngineHelp());
  c->add_option("--core", a->core, host::CoreHelp());
  AddDeprecatedAlias(c, "--board", &a->board,
                     "--core single (for paper) or --core improved");
  c->add_option("--quality", a->quality,
                "standard (12 bits), maximum (double) or custom");
  c->add_option("--bits", a->bits, "accumulator width 8..16 (custom quality)");
  c->add_option("--rounding", a->rounding,
                "trunc (the 1998 hardware) or nearest");
  c->add_flag("--strict", a->strict,
              "rtl engine: refuse instead of falling back");
  c->add_flag(
      "--checked", a->checked,
      "rtl engine: the model flavour with the RTL's assertions (always so "
      "with --trace or --inject-fault); default: the faster render flavour");
}

void AddSamplingOptions(CLI::App* c, RenderArgs* a) {
  c->add_option("--bbox", a->bbox, "bounding box x0:x1,y0:y1,z0:z1");
  c->add_flag("--no-skip", a->no_skip, "brute force: no skipping at all");
  c->add_option("--ert-threshold", a->ert_threshold,
                "lossy early ray termination at this opacity (0 = off)");
  c->add_option("--threads", a->threads, "threads (0 = all cores)");
}

void AddPictureOptions(CLI::App* c, RenderArgs* a) {
  c->add_option("--scale", a->scale,
                "output pixels a ray, in (0, 16] (default: the least whole factor "
                "that makes the picture's longer side at least 512)")
      ->each([a](const std::string&) { a->scale_given = true; });
  c->add_option("--size", a->size,
                "the picture's longer side in pixels, 1..16384 (not with --scale)")
      ->each([a](const std::string&) { a->size_given = true; });
  c->add_option(
      "--max-pixels", a->max_pixels,
      "refuse a render or picture above this many pixels (default 16777216)");
  c->add_option("--filter", a->filter, "scaling filter: nearest or bilinear");
  c->add_option("--background", a->background,
                "background colour R,G,B (0..255)");
  c->add_option("--finish", a->finish, "over (default) or paper");
}

void AddShadeOptions(CLI::App* c, host::ShadeText* a) {
  c->add_flag("--shade", a->shade,
              "shade by the gradient (Blinn-Phong through a reflectance map; "
              "docs/DATAPATH.md, Shading)");
  c->add_option("--light", a->light,
                "with --shade: the direction towards the light AZ,EL in degrees, in the "
                "angles of --view (where a camera at that view would sit); default a "
                "headlight, from the viewer");
  c->add_option("--material", a->material,
                "with --shade: ka,kd,ks,p: ambient, diffuse, specular 0..1 and the "
                "exponent 1..128 (default 0.2,0.7,0.3,20)");
  c->add_flag("--two-sided", a->two_sided,
              "with --shade: light a surface from whichever side is seen");
  c->add_option("--gradient-opacity", a->gradient_opacity,
                "opacity times a factor of the gradient's magnitude: a preset (none, "
                "edges, strong, soft; docs/CLI.md) or a CSV of M,factor rows");
  c->add_option("--mode", a->mode,
                "composite (default), mip (each ray's largest value) or minip (its "
                "smallest)");
}

host::ShadeRequest ShadeRequestOf(const RenderArgs& a) {
  host::ShadeText t = a.shading;
  t.ert_threshold = a.ert_threshold;
  return host::ParseShadeRequest(t);
}

void CheckShadeEngine(const host::ShadeRequest& r, const host::EngineChoice& choice) {
  host::CheckEngineFits(r, choice.engine, choice.core);
}

host::EngineRequest Request(const RenderArgs& a) {
  host::EngineRequest req;
  req.engine = a.engine;
  req.quality = a.quality;
  req.bits = a.bits;
  req.rounding = a.rounding;
  req.core = a.core;
  req.board = a.board;
  req.strict = a.strict;
  req.rtl.trace_path = a.trace;
  req.rtl.checked = a.checked;
  req.rtl.inject = a.inject;
  return req;
}

void CheckErtThreshold(const RenderArgs& a) {
  if (!(a.ert_threshold >= 0 && a.ert_threshold <= 1)) {
    throw host::UsageError("--ert-threshold " + std::to_string(a.ert_threshold) +
                      ": must be in 0 .. 1");
  }
}

host::DisplayOptions ParseDisplay(const RenderArgs& a) {
  host::DisplayOptions d;
  d.finish = host::ParseFinish(a.finish, "--finish");
  if (a.filter != "nearest" && a.filter != "bilinear") {
    throw host::UsageError("--filter '" + a.filter +
                      "': expected nearest or bilinear");
  }
  d.bilinear = a.filter == "bilinear";
  if (a.scale_given && !(a.scale > 0 && a.scale <= 16)) {
    throw host::UsageError("--scale " + std::to_string(a.scale) +
                      ": must be in (0, 16]");
  }
  if (a.size_given) {
    if (a.size < 1 || a.size > 16384) {
      throw host::UsageError("--size " + std::to_string(a.size) + ": must be 1 .. 16384");
    }
    if (a.scale_given) {
      throw host::UsageError("--size " + std::to_string(a.size) + ": not with --scale");
    }
  }
  d.scale = a.scale_given ? a.scale : 1;  // else FitPicture's
  if (!a.background.empty()) {
    const auto bg = ParseTriple(a.background, "--background", 0, 255);
    for (int c = 0; c < 3; ++c) d.background[c] = bg[c] / 255.0;
  }
  return d;
}

void FitPicture(const RenderArgs& a, uint32_t width, uint32_t height,
                host::DisplayOptions* d) {
  if (a.scale_given) return;
  const double w = width * d->stretch_x, h = height * d->stretch_y;
  const double longer = std::max(w, h);
  if (!(longer > 0)) return;
  if (a.size_given) {
    d->scale = a.size / longer;
    return;
  }
  double k = std::max(1.0, std::ceil(kDefaultPictureSide / longer));
  while (k > 1 && std::ceil(w * k) * std::ceil(h * k) > static_cast<double>(a.max_pixels)) {
    --k;
  }
  d->scale = k;
}

}  // namespace vrc::cli
