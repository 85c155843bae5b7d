// SPDX-License-Identifier: MIT
// vrc.render and vrc.analyze: `vrc render` and `vrc analyze` from Python,
// with the registry's engines and the command's checks and messages; the
// accumulators come back as numpy, the statistics as `--json` prints them.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "host/analysis/analysis.h"
#include "host/core/auto_map.h"
#include "host/core/geometry.h"
#include "host/core/atomic_file.h"
#include "host/core/json_stamp.h"
#include "host/core/view.h"
#include "host/core/view_fit.h"
#include "host/core/view_world.h"
#include "host/engines/registry.h"
#include "host/engines/renderer.h"
#include "host/io/image.h"
#include "host/python/py_vrc.h"

namespace vrc::python {

namespace {

// A render: its accumulators (or the maximum engine's real image) and its
// statistics.
struct PyRender {
  host::RenderResult result;
  py::object stats;
  // What makes picture() spacing-true and upright, as `vrc render -o`: a
  // --dir render's stretch and turn (a view is spacing-true in itself).
  double stretch_x = 1, stretch_y = 1;
  host::PictureTurn turn;
};

// An option given as a string or as a sequence of numbers, as the command
// line spells it ("30,20"); empty for None.
std::string Joined(const py::object& value) {
  if (value.is_none()) return "";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  std::string text;
  for (const py::handle x : value)
    text += (text.empty() ? "" : ",") + py::str(x).cast<std::string>();
  return text;
}




std::array<double, 3> BackgroundArg(const py::object& background) {
  std::array<double, 3> c{0, 0, 0};
  if (background.is_none()) return c;
  const std::string text = Joined(background);
  char extra;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &c[0], &c[1], &c[2], &extra) !=
          3 ||
      !(c[0] >= 0 && c[0] <= 255 && c[1] >= 0 && c[1] <= 255 && c[2] >= 0 &&
        c[2] <= 255)) {
    throw ArgumentError("--background '" + text +
                        "': expected R,G,B each in 0 .. 255");
  }
  for (double& x : c) x /= 255.0;
  return c;
}

// The picture options of `vrc render -o` (--finish, --background, --scale).
host::DisplayOptions DisplayArgs(const std::string& finish,
                                 const py::object& background, double scale) {
  host::DisplayOptions d;
  d.finish = AsArgument([&] { return host::ParseFinish(finish, "--finish"); });
  d.background = BackgroundArg(background);
  if (!(scale > 0 && scale <= 16)) {
    throw ArgumentError("--scale " + std::to_string(scale) +
                        ": must be in (0, 16]");
  }
  d.scale = scale;
  return d;
}

// The picture `vrc render -o` writes of `r`: spacing-true and upright (the
// stretch and turn of a --dir render), at the display options given.
host::RgbImage PictureOf(const PyRender& r, const std::string& finish,
                         const py::object& background, double scale) {
  host::DisplayOptions d = DisplayArgs(finish, background, scale);
  d.stretch_x = r.stretch_x;
  d.stretch_y = r.stretch_y;
  return host::TurnImage(host::Display(r.result, d), r.turn.transpose,
                         r.turn.flip_x, r.turn.flip_y);
}

// The map a render uses: the one given (its bits checked against the
// volume's; not copied: a 16-bit table is 256 KB) or the automatic one,
// made into *automatic.
const PyMap& MapArg(const PyVolume& v, const PyMap* map, PyMap* automatic,
                    host::RenderMode mode = host::RenderMode::kComposite) {
  if (map == nullptr) {
    *automatic = AutoPyMap(v);
    // A MIP's automatic map is opaque above its window, as vrc render's.
    if (mode != host::RenderMode::kComposite) host::MakeOpaqueForMip(&automatic->map);
    return *automatic;
  }
  map->map.CheckFits(v.volume.bits(), map->source, v.name);
  return *map;
}

// vrc render's --max-pixels check, before anything is allocated for the image.
void CheckPixels(const host::Volume& vol, const host::RenderParams& p,
                 long long max_pixels) {
  const host::BBox box = p.bbox.empty() ? host::BBox::Whole(vol) : p.bbox;
  uint32_t width = 0, height = 0;
  if (p.view) {
    const host::ViewGeometry geo(vol, *p.view, box);
    width = geo.width();
    height = geo.height();
  } else {
    const host::RayGeometry g(vol, p.dir, box);
    width = g.width;
    height = g.height;
  }
  if (static_cast<double>(width) * height > static_cast<double>(max_pixels)) {
    throw ArgumentError("--max-pixels " + std::to_string(max_pixels) +
                        ": the render is " + std::to_string(width) + " x " +
                        std::to_string(height) + "; raise --max-pixels");
  }
}

struct RenderArgs {
  std::string engine, quality, rounding, core, board;
  int bits = 0;
  py::object dir, view, basis, bbox, up;
  bool aspect = true;
  bool skip = true, strict = false, checked = false;
  double ert_threshold = 0;
  py::object threads, max_pixels;
  py::object shade, gradient_opacity;  // docs/DATAPATH.md "Shading"
  std::string mode = "composite";
  double step = 1;  // docs/DATAPATH.md "A finer step"
};

PyRender Render(PyVolume& v, const PyMap* map, const RenderArgs& a) {
  host::RenderParams p;
  const bool dir_given = !a.dir.is_none();
  const std::string dir = dir_given ? a.dir.cast<std::string>() : "+z";
  p.dir = AsArgument([&] { return host::ParseDirection(dir, "--dir"); });
  host::ViewChoice view_req = AsArgument([&] {
    return host::ParseViewRequest(Joined(a.view), Joined(a.basis), Joined(a.up), dir_given,
                                  dir, v.volume.orientation.known);
  });
  view_req.step = a.step;
  AsArgument([&] { host::CheckStepRequest(view_req); });
  p.skip = a.skip;
  p.threads = static_cast<int>(OptionInt(a.threads, "--threads"));
  const long long max_pixels = OptionInt(a.max_pixels, "--max-pixels");
  if (!(a.ert_threshold >= 0 && a.ert_threshold <= 1)) {
    throw ArgumentError("--ert-threshold " + std::to_string(a.ert_threshold) +
                        ": must be in 0 .. 1");
  }
  p.ert_threshold = a.ert_threshold;
  const host::ShadeRequest shade = ShadeArgs(a.shade, a.gradient_opacity, a.mode, a.ert_threshold);
  p.mode = shade.mode;
  host::EngineRequest req;
  req.engine = a.engine;
  req.quality = a.quality;
  req.bits = a.bits;
  req.rounding = a.rounding;
  req.core = a.core;
  req.board = a.board;
  if (!a.board.empty() &&
      PyErr_WarnEx(PyExc_DeprecationWarning,
                   "vrc.render: board= is deprecated; use core='single' (for "
                   "paper) or core='improved'",
                   1) != 0) {
    throw py::error_already_set();
  }
  req.strict = a.strict;
  req.rtl.checked = a.checked;
  const host::EngineChoice choice = host::ResolveEngine(req);
  p.datapath = choice.datapath;
  host::CheckEngineFits(shade, choice.engine, choice.core);

  const host::Volume& vol = v.volume;
  vol.CheckRange(v.name);
  PyMap automatic;
  const PyMap& chosen = MapArg(v, map, &automatic, p.mode);
  if (!a.bbox.is_none()) {
    const std::string box = Joined(a.bbox);
    p.bbox = AsArgument([&] { return host::ParseBBox(box, vol, "--bbox"); });
  }
  PyRender out;
  AsArgument([&] {
    p.view = host::ResolveView(view_req, vol, a.aspect);
    if (!p.view) {
      out.turn = host::DirPictureTurn(vol, p.dir, view_req.up, "up");
      if (a.aspect) host::SpacingStretch(vol, p.dir, &out.stretch_x, &out.stretch_y);
    }
  });
  p.shade = AsArgument([&] { return host::MakeShadeSetup(shade, vol, view_req, a.aspect); });
  AsArgument([&] { CheckPixels(vol, p, max_pixels); });
  if (!choice.notice.empty()) {
    if (PyErr_WarnEx(PyExc_RuntimeWarning, ("vrc: " + choice.notice).c_str(),
                     1) != 0) {
      throw py::error_already_set();
    }
  }
  // The volume's min-max blocks: those kept from an earlier render while
  // they still describe the voxels (PyVolume), else built here and kept.
  if (p.skip) p.blocks = v.KeptBlocks();
  const bool build = p.skip && !p.blocks;
  const uint64_t generation = v.generation;
  std::shared_ptr<const host::MinMaxBlocks> built;
  host::RenderParams rendered;
  {
    py::gil_scoped_release release;
    if (build) {
      built = std::make_shared<const host::MinMaxBlocks>(vol, p.threads);
      p.blocks = built;
    }
    std::unique_ptr<host::Renderer> engine = host::MakeRenderer(choice);
    // A finer step reads the map with its opacity corrected (composite).
    const bool stepped = a.step != 1 && p.mode == host::RenderMode::kComposite;
    const host::MapTable stepped_map =
        stepped ? host::StepOpacityMap(chosen.map, a.step) : host::MapTable();
    const host::MapTable& read = stepped ? stepped_map : chosen.map;
    out.result = engine->Render(vol, read, p);
    rendered = host::Validate(vol, read, p);
  }
  if (build) {
    ++v.blocks_built;
    v.blocks = built;
    v.blocks_generation = generation;
  }
  nlohmann::json j = host::StatsJson(choice, rendered, out.result);
  host::AddShadeJson(shade, p.shade.get(), host::ViewerDirection(rendered), j);
  host::StampJson(j);
  AddMapJson(chosen, j);
  out.stats = ToPython(j);
  return out;
}

py::dict Analyze(const PyVolume& v, const PyMap* map, const py::object& dir_arg,
                 const py::object& view, const py::object& basis,
                 const py::object& bbox, const std::string& finish,
                 const py::object& background, int min_bits, int max_bits,
                 const py::object& threads, const py::object& shade_arg,
                 const py::object& gradient_opacity, const std::string& mode) {
  host::AnalysisOptions o;
  const host::ShadeRequest shade = ShadeArgs(shade_arg, gradient_opacity, mode, 0);
  o.mode = shade.mode;
  const bool dir_given = !dir_arg.is_none();
  const std::string dir = dir_given ? dir_arg.cast<std::string>() : "+z";
  o.dir = AsArgument([&] { return host::ParseDirection(dir, "--dir"); });
  const host::ViewChoice view_req = AsArgument([&] {
    return host::ParseViewRequest(Joined(view), Joined(basis), "", dir_given, dir,
                                  v.volume.orientation.known);
  });
  // In world space, as vrc analyze's (docs/DATAPATH.md "World-space views").
  o.view = AsArgument([&] { return host::ResolveView(view_req, v.volume, true); });
  o.display.finish =
      AsArgument([&] { return host::ParseFinish(finish, "--finish"); });
  o.display.background = BackgroundArg(background);
  for (int b : {min_bits, max_bits}) {
    if (b < host::kMinBits || b > host::kMaxBits) {
      throw ArgumentError("--min-bits/--max-bits " + std::to_string(b) +
                          ": must be 8 .. 16");
    }
  }
  if (min_bits > max_bits) {
    throw ArgumentError("--min-bits " + std::to_string(min_bits) +
                        ": above --max-bits " + std::to_string(max_bits));
  }
  o.min_bits = min_bits;
  o.max_bits = max_bits;
  o.threads = static_cast<int>(OptionInt(threads, "--threads"));
  const host::Volume& vol = v.volume;
  vol.CheckRange(v.name);
  PyMap automatic;
  const PyMap& chosen = MapArg(v, map, &automatic, o.mode);
  if (!bbox.is_none()) {
    const std::string box = Joined(bbox);
    o.bbox = AsArgument([&] { return host::ParseBBox(box, vol, "--bbox"); });
  }
  o.shade = AsArgument([&] { return host::MakeShadeSetup(shade, vol, view_req, true); });
  std::vector<host::AnalysisRow> rows;
  {
    py::gil_scoped_release release;
    rows = host::Analyze(vol, chosen.map, o);
  }
  nlohmann::json j = host::AnalysisJson(rows);
  j["volume"] = v.name;
  AddMapJson(chosen, j);
  j["dir"] = o.view ? nlohmann::json(nullptr) : nlohmann::json(o.dir.Name());
  if (o.view)
    j["basis"] = {{"u", o.view->u}, {"v", o.view->v}, {"d", o.view->d}};
  j["finish"] = finish;
  host::RenderParams shown;
  shown.dir = o.dir;
  shown.view = o.view;
  shown.shade = o.shade;
  host::AddShadeJson(shade, o.shade.get(), host::ViewerDirection(shown), j);
  host::StampJson(j);
  return ToPython(j);
}

}  // namespace

void RegisterRender(py::module_& m) {
  py::class_<PyRender>(m, "Render",
                       "One render: its accumulators and its statistics.")
      .def_property_readonly(
          "accum",
          [](py::object self) -> py::object {
            PyRender& r = self.cast<PyRender&>();
            if (!r.result.fixed_point) return py::none();
            host::AccumImage& a = r.result.accum;
            const auto s = static_cast<py::ssize_t>(sizeof(uint16_t));
            return py::array_t<uint16_t>(
                {static_cast<py::ssize_t>(a.height),
                 static_cast<py::ssize_t>(a.width), py::ssize_t{4}},
                {s * 4 * a.width, s * 4, s}, a.data.data(), self);
          },
          "The raw accumulators, a uint16 array of shape (height, width, 4): "
          "Cr, Cg, Cb, A "
          "of each pixel, row 0 at the top, the values and order of the file "
          "`vrc render --accum-out F.raw` writes (viewing the render's "
          "memory). None for "
          "quality maximum.")
      .def_property_readonly(
          "real",
          [](py::object self) -> py::object {
            PyRender& r = self.cast<PyRender&>();
            if (r.result.fixed_point) return py::none();
            host::FloatImage& f = r.result.real;
            const auto s = static_cast<py::ssize_t>(sizeof(double));
            return py::array_t<double>(
                {static_cast<py::ssize_t>(f.height),
                 static_cast<py::ssize_t>(f.width), py::ssize_t{4}},
                {s * 4 * f.width, s * 4, s}, f.data.data(), self);
          },
          "Quality maximum's image: premultiplied r, g, b, opacity in 0..1, "
          "float64 "
          "(height, width, 4); None for a fixed-point render.")
      .def_property_readonly(
          "values",
          [](py::object self) -> py::object {
            PyRender& r = self.cast<PyRender&>();
            if (r.result.values.empty()) return py::none();
            const bool f = r.result.fixed_point;
            const uint32_t w = f ? r.result.accum.width : r.result.real.width;
            const uint32_t h = f ? r.result.accum.height : r.result.real.height;
            const auto s = static_cast<py::ssize_t>(sizeof(uint16_t));
            return py::array_t<uint16_t>(
                {static_cast<py::ssize_t>(h), static_cast<py::ssize_t>(w)},
                {s * w, s}, r.result.values.data(), self);
          },
          "mode='mip' or 'minip': each ray's largest (smallest) sample value, "
          "a uint16 array of shape (height, width), row 0 at the top (0 for a "
          "ray that meets no sample; quality maximum: the double value "
          "rounded), the values and order of `vrc render --values-out F.raw` "
          "(viewing the render's memory). None in composite mode.")
      .def_readonly("stats", &PyRender::stats,
                    "The statistics `vrc render --json` prints (engine, bits, "
                    "dir, width, "
                    "height, samples_total, samples_visited, seconds, map, "
                    "...), as a dict.")
      .def_property_readonly("width",
                             [](const PyRender& r) {
                               return r.result.fixed_point
                                          ? r.result.accum.width
                                          : r.result.real.width;
                             },
                             "the render's width in pixels (before scale)")
      .def_property_readonly("height",
                             [](const PyRender& r) {
                               return r.result.fixed_point
                                          ? r.result.accum.height
                                          : r.result.real.height;
                             },
                             "the render's height in pixels (before scale)")
      .def(
          "picture",
          [](const PyRender& r, const std::string& finish,
             const py::object& background, double scale) {
            const host::RgbImage img = PictureOf(r, finish, background, scale);
            py::array_t<float> a({static_cast<py::ssize_t>(img.height),
                                  static_cast<py::ssize_t>(img.width),
                                  py::ssize_t{3}});
            std::copy(img.data.begin(), img.data.end(), a.mutable_data());
            return a;
          },
          py::arg("finish") = "over", py::arg("background") = py::none(),
          py::arg("scale") = 1.0,
          "picture(finish='over', background=None, scale=1.0): the picture "
          "`vrc render -o` writes, before the file: float32 RGB in 0..1, "
          "(height, width, 3), row 0 at the top (matplotlib's imshow takes "
          "it); `finish` over or paper, `background` R,G,B in 0..255, `scale` "
          "in (0, 16].")
      .def(
          "save",
          [](const PyRender& r, const py::object& path, const std::string& finish,
             const py::object& background, double scale) {
            const std::string p = PathArg(path);
            // Refused as `vrc render -o` refuses it, before the picture is made.
            AsArgument([&] { host::CheckImagePath(p, "-o"); });
            host::CheckSaveTarget(p);
            host::WriteImage(PictureOf(r, finish, background, scale), p);
          },
          py::arg("path"), py::arg("finish") = "over",
          py::arg("background") = py::none(), py::arg("scale") = 1.0,
          "save(path, finish='over', background=None, scale=1.0): writes "
          "picture(finish, background, scale) to `path` as `vrc render -o` "
          "does: PNG, TIFF or EXR by its extension (.png, .tif/.tiff, .exr), "
          "atomically; an unknown extension or '-' raises ValueError, a "
          "target that is a folder, pipe or device RuntimeError, with the "
          "command's message.")
      .def("__repr__", [](const PyRender& r) {
        const bool f = r.result.fixed_point;
        return "<vrc.Render " + r.result.engine + ": " +
               std::to_string(f ? r.result.accum.width : r.result.real.width) +
               " x " +
               std::to_string(f ? r.result.accum.height
                                : r.result.real.height) +
               ">";
      });

  m.def(
      "render",
      [](PyVolume& volume, const PyMap* map, const std::string& engine,
         const std::string& quality, int bits, const std::string& rounding,
         const py::object& dir, const py::object& view, const py::object& basis,
         const py::object& bbox, bool skip, double ert_threshold,
         const py::object& threads, const std::string& core,
         const std::string& board, bool strict, bool checked,
         const py::object& max_pixels, const py::object& up, bool aspect,
         const py::object& shade, const py::object& gradient_opacity,
         const std::string& mode, double step) {
        RenderArgs a;
        a.step = step;
        a.shade = shade;
        a.gradient_opacity = gradient_opacity;
        a.mode = mode;
        a.up = up;
        a.aspect = aspect;
        a.engine = engine;
        a.quality = quality;
        a.bits = bits;
        a.rounding = rounding;
        a.dir = dir;
        a.view = view;
        a.basis = basis;
        a.bbox = bbox;
        a.skip = skip;
        a.ert_threshold = ert_threshold;
        a.threads = threads;
        a.core = core;
        a.board = board;
        a.strict = strict;
        a.checked = checked;
        a.max_pixels = max_pixels;
        return Render(volume, map, a);
      },
      py::arg("volume"), py::arg("map") = nullptr,
      py::arg("engine") = "software", py::arg("quality") = "",
      py::arg("bits") = 0, py::arg("rounding") = "trunc",
      py::arg("dir") = py::none(), py::arg("view") = py::none(),
      py::arg("basis") = py::none(), py::arg("bbox") = py::none(),
      py::arg("skip") = true, py::arg("ert_threshold") = 0.0,
      py::arg("threads") = 0, py::arg("core") = "",
      py::arg("board") = "", py::arg("strict") = false,
      py::arg("checked") = false, py::arg("max_pixels") = 16LL << 20,
      py::arg("up") = py::none(), py::arg("aspect") = true,
      py::arg("shade") = py::none(), py::arg("gradient_opacity") = py::none(),
      py::arg("mode") = "composite", py::arg("step") = 1.0,
      "render(volume, map=None, engine='software', quality='', bits=0, "
      "rounding='trunc', dir=None, view=None, basis=None, bbox=None, "
      "skip=True, ert_threshold=0.0, threads=0, core='', board='', "
      "strict=False, checked=False, max_pixels=16777216, up=None, "
      "aspect=True, shade=None, gradient_opacity=None, mode='composite', step=1.0): vrc render: `volume` through `map` (None: the automatic "
      "map) with `engine` software, rtl or systemc; `quality` standard (12 "
      "bits), maximum (double) or custom (`bits` 8..16); `rounding` trunc or "
      "nearest; `dir` '+x' .. '-z' (default +z), or `view`=(AZ, EL) / "
      "'AZ,EL' (or a named view, 'anterior', ..., of a volume that gives its "
      "orientation: docs/DATAPATH.md, \"World-space views\"), or `basis` "
      "(nine Q16 integers); `bbox` 'x0:x1,y0:y1,z0:z1'; `skip`=False for "
      "--no-skip; `ert_threshold` (--ert-threshold, early ray termination at "
      "this opacity, 0 off); `threads` (--threads, 0 all); `core` the "
      "hardware engine's core (rtl single, interleaved or improved, systemc single or "
      "improved; default the first; `board` is its deprecated spelling for "
      "systemc); `strict` (--strict: refuse instead of falling back); "
      "`checked` (--checked: the rtl model with the RTL's assertions); "
      "`max_pixels` (--max-pixels, the largest render allowed); `up` '+z' / "
      "(X, Y, Z) the world direction at the top (default: superior for an "
      "oriented volume, else -y); `aspect`=False for views and pictures in "
      "voxel space (--no-aspect); `shade` True (--shade: a headlight, the "
      "default material) or a dict (or any object with such attributes) of "
      "`light` (AZ, EL) or 'AZ,EL' (--light), `material` (ka, kd, ks, p) "
      "(--material), `two_sided` (--two-sided), `gradient_opacity`; "
      "`gradient_opacity` (--gradient-opacity) a preset ('none', 'edges', "
      "'strong', 'soft'), a .csv file of M,factor rows or 256 factors 0..1; "
      "`mode` 'composite', 'mip' or 'minip' (--mode; .values then has each "
      "pixel's extreme value); `step` (--step, with `view`: a sample every "
      "`step` voxels, 1/16 .. 1, the map's opacity corrected for it: "
      "docs/DATAPATH.md, \"A finer step\"). Returns a Render (.accum, .values, .stats, "
      ".picture(), .save()).");
  m.def("analyze", &Analyze, py::arg("volume"), py::arg("map") = nullptr,
        py::arg("dir") = py::none(), py::arg("view") = py::none(),
        py::arg("basis") = py::none(), py::arg("bbox") = py::none(),
        py::arg("finish") = "over", py::arg("background") = py::none(),
        py::arg("min_bits") = host::kMinBits,
        py::arg("max_bits") = host::kMaxBits, py::arg("threads") = 0,
        py::arg("shade") = py::none(), py::arg("gradient_opacity") = py::none(),
        py::arg("mode") = "composite",
        "analyze(volume, map=None, dir=None, view=None, basis=None, "
        "bbox=None, finish='over', background=None, min_bits=8, "
        "max_bits=16, threads=0, shade=None, gradient_opacity=None, "
        "mode='composite'): vrc analyze: renders `volume` through "
        "`map` (None: the automatic map) at quality maximum, then at every "
        "bits from `min_bits` to `max_bits` in both roundings, at the view "
        "of `dir`, `view` or `basis` and the `bbox` as render takes them, "
        "the pictures made with `finish` and `background` as picture() "
        "does, on `threads` threads (every render shaded by `shade`, "
        "`gradient_opacity` and `mode` as render() takes them: vrc analyze "
        "--shade ...), and returns what `vrc analyze --json` "
        "prints: {'rows': [{'bits', 'rounding', 'er_percent', 'max_error', "
        "'psnr_db', 'pixels_off'}, ...], 'map', 'window', 'dir', 'finish', "
        "...}.");
}

}  // namespace vrc::python
