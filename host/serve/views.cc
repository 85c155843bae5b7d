// SPDX-License-Identifier: MIT
#include "host/serve/views.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "host/analysis/analysis.h"
#include "host/analysis/plot.h"
#include "host/core/atomic_file.h"
#include "host/core/datapath.h"
#include "host/core/geometry.h"
#include "host/core/view_fit.h"
#include "host/serve/maps.h"
#include "host/serve/paths.h"

namespace vrc::host::serve {

namespace {

ViewRequest ParseView(const fs::path& root, Fields& f) {
  ViewRequest v;
  v.volume_rel = f.String("volume", "", true);
  v.volume_path = VolumePath(root, v.volume_rel, "volume");
  const json* map = f.Get("map");
  if (!map) throw ParamError("map", "", "required");
  v.map_spec = *map;
  EngineRequest request;
  request.engine = f.String("engine", "software");
  request.core = f.String("core", "");
  request.bits = static_cast<int>(f.Int("bits", 0, kMinBits, kMaxBits));
  request.quality = f.String("quality", "");
  request.rounding = f.String("rounding", "trunc");
  request.strict = f.Bool("strict", false);
  try {
    v.choice = ResolveEngine(request);
  } catch (const RequestError& e) {
    throw ParamError(e.field(), e.value(), e.Reason(""));
  }
  if (!FindEngine(request.engine)->concurrent) {
    // The SystemC kernel is one a process, run by one render at a time.
    std::string names;
    for (const EngineInfo& e : Engines()) {
      if (e.concurrent) names += (names.empty() ? "" : " or ") + e.name;
    }
    throw ParamError("engine", request.engine,
                     "the viewer renders with " + names);
  }
  v.params.datapath = v.choice.datapath;
  v.shading = ParseShadeFields(root, f);
  CheckShadingEngine(v.shading, v.choice);
  v.params.mode = v.shading.request.mode;
  const bool dir_given = f.Get("dir") != nullptr;
  v.params.dir = ParseDirection(
      f.Choice("dir", "+z", {"+x", "-x", "+y", "-y", "+z", "-z"}), "dir");
  if (const json* view = f.Get("view")) {
    // {"az", "el"[, "up"]}, {"name"} or {"frame": {"u", "v", "d"}[, ...]}:
    // the page's view (docs/DATAPATH.md "World-space views").
    Fields vf(*view, "view");
    if (dir_given) {
      throw ParamError(
          "view", Dumped(*view),
          "give dir or view, not both (dir is a view direction too)");
    }
    const std::vector<double> up = vf.Numbers("up", 3, -1e6, 1e6);
    if (!up.empty()) {
      if (!(up[0] != 0 || up[1] != 0 || up[2] != 0)) {
        throw ParamError("view.up", Dumped(*vf.Get("up")), "the up vector has no length");
      }
      v.up = Vec3{up[0], up[1], up[2]};
    }
    v.name = vf.String("name", "");
    if (const json* frame = vf.Get("frame")) {
      Fields ff(*frame, "view.frame");
      const std::vector<double> u = ff.Numbers("u", 3, -1e6, 1e6);
      const std::vector<double> fv = ff.Numbers("v", 3, -1e6, 1e6);
      const std::vector<double> d = ff.Numbers("d", 3, -1e6, 1e6);
      ff.CheckNoOthers();
      if (u.empty() || fv.empty() || d.empty()) {
        throw ParamError("view.frame", Dumped(*frame), "needs u, v and d, three numbers each");
      }
      WorldFrame w{{u[0], u[1], u[2]}, {fv[0], fv[1], fv[2]}, {d[0], d[1], d[2]}};
      Vec3 frame_up{};
      if (!AnglesOfFrame(w, &v.az, &frame_up)) {
        throw ParamError("view.frame", Dumped(*frame),
                         "not a right-handed frame (u x v along d, none of them zero)");
      }
      v.el = 0;
      v.up = frame_up;
      v.has_frame = true;
    } else if (!v.name.empty()) {
      double az = 0, el = 0;
      if (!NamedViewAngles(v.name, &az, &el)) {
        throw ParamError("view.name", v.name,
                         "expected anterior, posterior, left, right, superior or inferior");
      }
      if (v.up) throw ParamError("view.up", Dumped(*view), "a named view has its own up");
      v.az = az;
      v.el = el;
    } else {
      v.az = vf.RequiredNumber("az", -360, 360);
      v.el = vf.RequiredNumber("el", -90, 90);
    }
    vf.CheckNoOthers();
    v.has_angles = true;
  }
  const std::vector<double> dir_up = f.Numbers("up", 3, -1e6, 1e6);
  if (!dir_up.empty()) {
    if (v.has_angles) throw ParamError("up", "", "give a view's up as view.up");
    if (!(dir_up[0] != 0 || dir_up[1] != 0 || dir_up[2] != 0)) {
      throw ParamError("up", Dumped(*f.Get("up")), "the up vector has no length");
    }
    v.dir_up = Vec3{dir_up[0], dir_up[1], dir_up[2]};
  }
  v.params.skip = f.Bool("skip", true);
  v.bbox_text = f.String("bbox", "");
  v.display.finish =
      ParseFinish(f.Choice("finish", "over", {"over", "paper"}), "finish");
  v.filter = f.Choice("filter", "nearest", {"nearest", "bilinear"});
  v.display.bilinear = v.filter == "bilinear";
  v.display.scale = f.Number("scale", 1, 0, 16, true);
  v.aspect =
      f.Bool("aspect", true);  // spacing-true pictures (--no-aspect: false)
  v.step = f.Number("step", 1, kMinStep, 1);
  if (v.step != 1 && !v.has_angles) {
    throw ParamError("step", Dumped(*f.Get("step")),
                     "needs a view (an axis picture samples every voxel)");
  }
  v.background255 = f.Numbers("background", 3, 0, 255);
  for (size_t c = 0; c < v.background255.size(); ++c) {
    v.display.background[c] = v.background255[c] / 255.0;
  }
  const std::vector<double> center = f.Numbers("center", 2, -1e6, 1e6);
  if (!center.empty()) {
    v.display.has_center = true;
    v.display.center_x = center[0];
    v.display.center_y = center[1];
  }
  return v;
}

// Checks what needs the volume (bbox, output size) before any work starts.
void CheckViewAgainst(ViewRequest& v, const Volume& vol) {
  if (!v.bbox_text.empty()) v.params.bbox = ParseBBox(v.bbox_text, vol, "bbox");
  const BBox box = v.params.bbox.empty() ? BBox::Whole(vol) : v.params.bbox;
  double width = 0, height = 0;
  if (v.params.view) {
    // Refuses a view that makes no pixel or too wide an image, before any job.
    const ViewGeometry g(vol, *v.params.view, box);
    width = g.width();
    height = g.height();
  } else {
    const RayGeometry g(vol, v.params.dir, box);
    width = g.width;
    height = g.height;
  }
  const double out_px =
      std::ceil(width * v.display.scale * v.display.stretch_x) *
      std::ceil(height * v.display.scale * v.display.stretch_y);
  if (out_px > 16.0 * 1024 * 1024) {
    throw ParamError("scale", std::to_string(v.display.scale),
                     "the image would be above 16 Mpixel");
  }
}

std::string EncodePng(const ViewContext& ctx, const RgbImage& img) {
  const std::string path = ctx.temp_dir + "/img-" +
                           std::to_string(ctx.temp_seq->fetch_add(1)) + ".png";
  WriteImage(img, path);
  std::string bytes = ReadFile(path, size_t{1} << 30);
  std::error_code ec;
  fs::remove(path, ec);
  return bytes;
}

// The first differing pixel of two accumulator images, and how many differ.
json AccumDifference(const AccumImage& sw, const AccumImage& hw) {
  json res;
  uint64_t differing = 0;
  json first = nullptr;
  const uint64_t pixels = uint64_t{sw.width} * sw.height;
  const bool same_size = sw.width == hw.width && sw.height == hw.height;
  if (same_size) {
    for (uint32_t y = 0; y < sw.height; ++y) {
      for (uint32_t x = 0; x < sw.width; ++x) {
        const Accum a = sw.at(x, y), b = hw.at(x, y);
        if (a == b) continue;
        if (!differing) {
          first = {{"x", x},
                   {"y", y},
                   {"software", {a.r, a.g, a.b, a.a}},
                   {"rtl", {b.r, b.g, b.b, b.a}}};
        }
        ++differing;
      }
    }
  }
  res["equal"] = same_size && differing == 0;
  res["pixels"] = pixels;
  res["differing"] = same_size ? differing : pixels;
  res["first_difference"] = first;
  return res;
}

// What view a result is of: the angles (null for an axis direction) and the
// basis, an axis direction's too, so that the page shows one form for both.
void ViewFields(const ViewRequest& v, json* res) {
  json view = json(nullptr);
  if (v.has_angles && v.named_as_world) {
    // The named view's own angles (the page's light is in its frame).
    view = {{"az", v.name_az}, {"el", v.name_el}, {"name", v.name}};
  } else if (v.has_angles) {
    view = {{"az", v.az}, {"el", v.el}};
    if (v.up) view["up"] = *v.up;
    if (!v.name.empty()) view["name"] = v.name;
  }
  (*res)["view"] = view;
  // The world frame of the picture shown: the page drags it.
  (*res)["frame"] = {{"u", v.frame.u}, {"v", v.frame.v}, {"d", v.frame.d}};
  (*res)["basis"] =
      BasisJson(v.params.view ? *v.params.view : AxisBasis(v.params.dir));
}

// `engine` at the quality, bits and rounding of `c`, refusing a fallback.
EngineChoice Twin(const EngineChoice& c, const std::string& engine,
                  const std::string& core = "") {
  EngineRequest r;
  r.engine = engine;
  r.core = core;
  if (engine == c.engine) r.core = c.core;  // the same core on both
  r.quality = c.quality;
  r.bits = c.quality == "custom" ? c.datapath.bits : 0;
  r.rounding = RoundingName(c.datapath.rounding);
  r.strict = true;
  return ResolveEngine(r);
}

}  // namespace

ViewBasis AxisBasis(Direction dir) { return DirBasis(dir); }

json BasisJson(const ViewBasis& b) {
  return {{"u", b.u}, {"v", b.v}, {"d", b.d}};
}

// A dir picture's turn and the world frame it then shows. An up along the
// rays takes the top from the forward of that up (as the named superior
// and inferior views do).
void DirFrame(const Volume& vol, ViewRequest* v) {
  const Direction dir = v->params.dir;
  try {
    if (v->dir_up) {
      const Vec3& up = *v->dir_up;
      const double along = std::fabs(up[dir.axis]);
      const bool parallel = along > 0 && std::fabs(up[dir.u_axis()]) < 1e-6 * along &&
                            std::fabs(up[dir.v_axis()]) < 1e-6 * along;
      const Vec3 f0 = FrameFromAngles(0, 0, up, "up").d;
      v->turn = TurnForUp(dir, parallel ? Vec3{-f0[0], -f0[1], -f0[2]} : up, "up");
    } else {
      v->turn = DirPictureTurn(vol, dir, std::nullopt, "up");
    }
  } catch (const HttpError&) {
    throw;
  } catch (const Error& e) {
    throw ParamError("up", "", e.what());
  }
  Vec3 right{0, 0, 0}, down{0, 0, 0}, d{0, 0, 0};
  right[v->turn.transpose ? dir.v_axis() : dir.u_axis()] = v->turn.flip_x ? -1 : 1;
  down[v->turn.transpose ? dir.u_axis() : dir.v_axis()] = v->turn.flip_y ? -1 : 1;
  d[dir.axis] = dir.negative ? -1 : 1;
  v->frame = {right, down, d};
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// A shaded named view as the world view of its frame (ViewRequest's
// named_as_world): the frame's angles about its up, and the light's angles
// (anatomical, as the named view's) turned into angles about that up, each
// rounded to what its cli text reads back as.
void NamedAsWorld(const Volume& vol, ViewRequest* v) {
  Vec3 up{};
  double az = 0;
  if (!AnglesOfFrame(v->frame, &az, &up)) return;
  v->name_az = v->az;
  v->name_el = v->el;
  v->named_as_world = true;
  v->az = std::strtod(Shortest(az).c_str(), nullptr);
  v->el = 0;
  for (double& c : up) c = std::strtod(Shortest(c).c_str(), nullptr);
  v->up = up;
  v->frame = FrameFromAngles(v->az, 0, up, "view");
  ShadeRequest& r = v->shading.request;
  if (!r.shade || !r.light) return;
  const WorldFrame lit =
      InVoxelAxes(FrameFromAngles((*r.light)[0], (*r.light)[1], {0, 0, 1}), vol.orientation);
  // The rays of a camera at the light, about `up`: d = cos el f + sin el w.
  const WorldFrame zero = FrameFromAngles(0, 0, up);
  const double n = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
  const double s = (lit.d[0] * up[0] + lit.d[1] * up[1] + lit.d[2] * up[2]) / n;
  double light_az = std::atan2(lit.d[0] * zero.u[0] + lit.d[1] * zero.u[1] + lit.d[2] * zero.u[2],
                               lit.d[0] * zero.d[0] + lit.d[1] * zero.d[1] + lit.d[2] * zero.d[2]);
  double light_el = std::asin(std::min(1.0, std::max(-1.0, s)));
  light_az = std::strtod(Shortest(light_az * 180 / kPi).c_str(), nullptr);
  light_el = std::strtod(Shortest(light_el * 180 / kPi).c_str(), nullptr);
  r.light = std::array<double, 2>{light_az, light_el};
  v->shading.text.light = Shortest(light_az) + "," + Shortest(light_el);
}

}  // namespace

PreparedView Prepare(const ViewContext& ctx, Fields& f) {
  PreparedView p;
  p.view = ParseView(ctx.root, f);
  f.CheckNoOthers();
  p.volume = ctx.cache->Get(p.view.volume_path, "volume");
  p.map = std::make_shared<const MapTable>(
      BuildMap(ctx.root, p.view.map_spec, p.volume->bits(), p.view.volume_rel));
  // A finer step reads the map with its opacity corrected (a composite).
  if (p.view.step != 1 && p.view.params.mode == RenderMode::kComposite) {
    p.map = std::make_shared<const MapTable>(StepOpacityMap(*p.map, p.view.step));
  }
  // A view is spacing-true in itself (docs/DATAPATH.md "World-space views"), derived as
  // vrc render derives it; an axis direction is stretched instead.
  if (p.view.has_angles) {
    const Volume& vol = *p.volume;
    try {
      if (!p.view.name.empty()) {
        if (!vol.orientation.known) {
          throw ParamError("view.name", p.view.name,
                           "the volume gives no orientation, so it has no anatomical views");
        }
        p.view.frame =
            InVoxelAxes(FrameFromAngles(p.view.az, p.view.el, {0, 0, 1}), vol.orientation);
        if (p.view.shading.request.active()) NamedAsWorld(vol, &p.view);
      } else {
        const Vec3 up = p.view.up ? *p.view.up : DefaultUp(vol);
        p.view.frame = FrameFromAngles(p.view.az, p.view.el, up, "view");
      }
      p.view.params.view =
          VoxelBasis(p.view.frame, vol.spacing, p.view.aspect, "view", p.view.step);
    } catch (const HttpError&) {
      throw;
    } catch (const Error& e) {
      throw ParamError("view", "", e.what());
    }
  }
  if (!p.view.params.view) DirFrame(*p.volume, &p.view);
  try {
    // The light's frame is the view's, as vrc render takes it from the
    // options of the `cli` line.
    p.view.params.shade =
        MakeShadeSetup(p.view.shading.request, *p.volume, CommandView(p.view), p.view.aspect);
  } catch (const HttpError&) {
    throw;
  } catch (const Error& e) {
    throw ParamError("light", p.view.shading.text.light, e.what());
  }
  if (p.view.aspect && !p.view.params.view) {
    SpacingStretch(*p.volume, p.view.params.dir, &p.view.display.stretch_x,
                   &p.view.display.stretch_y);
  }
  CheckViewAgainst(p.view, *p.volume);
  p.view.params.threads = ctx.render_threads;
  p.view.params = Validate(*p.volume, *p.map, p.view.params);
  return p;
}

ViewChoice CommandView(const ViewRequest& v) {
  ViewChoice c;
  if (v.has_angles && !v.name.empty() && !v.named_as_world) {
    c.kind = ViewChoice::Kind::kNamed;
    c.text = v.name;
  } else if (v.has_angles) {
    c.kind = ViewChoice::Kind::kAngles;
    c.up = v.up;
  } else {
    c.up = v.dir_up;
  }
  c.az = v.az;
  c.el = v.el;
  return c;
}

json CliArgs(const ViewRequest& v, const std::string& engine) {
  json a = json::array();
  a.push_back("--engine");
  a.push_back(engine == "maximum" ? "software" : engine);
  const EngineInfo* info = FindEngine(engine);
  if (engine == v.choice.engine && info && !info->cores.empty() &&
      v.choice.core != info->cores.front().name) {
    a.push_back("--core");
    a.push_back(v.choice.core);
  }
  a.push_back("--quality");
  a.push_back(v.choice.quality);
  if (v.choice.quality == "custom") {
    a.push_back("--bits");
    a.push_back(std::to_string(v.params.datapath.bits));
  }
  if (!v.choice.maximum) {
    a.push_back("--rounding");
    a.push_back(RoundingName(v.params.datapath.rounding));
  }
  char buf[128];
  if (v.has_angles && !v.name.empty() && !v.named_as_world) {
    a.push_back("--anatomical");
    a.push_back("--view");
    a.push_back(v.name);
  } else if (v.has_angles) {
    a.push_back("--view");
    a.push_back(Shortest(v.az) + "," + Shortest(v.el));
    if (v.up) {
      a.push_back("--up");
      a.push_back(Shortest((*v.up)[0]) + "," + Shortest((*v.up)[1]) + "," +
                  Shortest((*v.up)[2]));
    }
  } else {
    a.push_back("--dir");
    a.push_back(v.params.dir.Name());
    if (v.dir_up) {
      a.push_back("--up");
      a.push_back(Shortest((*v.dir_up)[0]) + "," + Shortest((*v.dir_up)[1]) + "," +
                  Shortest((*v.dir_up)[2]));
    }
  }
  if (!v.bbox_text.empty()) {
    a.push_back("--bbox");
    a.push_back(v.bbox_text);
  }
  if (!v.params.skip) a.push_back("--no-skip");
  if (!v.aspect) a.push_back("--no-aspect");
  if (v.step != 1) {
    a.push_back("--step");
    a.push_back(Shortest(v.step));
  }
  std::snprintf(buf, sizeof buf, "%.17g", v.display.scale);
  a.push_back("--scale");
  a.push_back(buf);
  a.push_back("--filter");
  a.push_back(v.filter);
  a.push_back("--finish");
  a.push_back(v.display.finish == Finish::kPaper ? "paper" : "over");
  if (!v.background255.empty()) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", v.background255[0],
                  v.background255[1], v.background255[2]);
    a.push_back("--background");
    a.push_back(buf);
  }
  if (v.display.has_center) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g", v.display.center_x,
                  v.display.center_y);
    a.push_back("--center");
    a.push_back(buf);
  }
  for (const json& s : ShadeCliArgs(v.shading)) a.push_back(s);
  return a;
}

json MapCli(const ViewRequest& v, int bits) {
  const json& spec = v.map_spec;
  json out = json::object();
  std::string edited;
  if (spec.contains("edits") && spec["edits"].is_object()) {
    for (const char* c : {"r", "g", "b", "a"}) {
      if (spec["edits"].contains(c)) edited += c;
    }
  }
  const std::string path = spec.value("path", std::string());
  const std::string preset = spec.value("preset", std::string());
  std::string file = path;
  if (!preset.empty()) {
    std::string window;
    if (spec.contains("window") && spec["window"].is_array() &&
        spec["window"].size() == 2) {
      window = std::to_string(spec["window"][0].get<int64_t>()) + ":" +
               std::to_string(spec["window"][1].get<int64_t>());
      out["window"] = window;
    }
    file = preset + (window.empty() ? "" : "-" + window) + ".vmt";
    if (!window.empty()) file[file.find(':')] = '-';
    out["prepare"] = "vrc map preset " + preset +
                     (window.empty() ? " --bits " + std::to_string(bits)
                                     : " --from " + v.volume_rel + " --window " + window) +
                     " -o " + file;
  }
  if (!edited.empty()) {
    out["edited"] = edited;
    out.erase("prepare");
    file = "MAP.vmt";
  }
  out["args"] = json::array({"--map", file});
  return out;
}

void RenderJob(const ViewContext& ctx, Job& job, const PreparedView& pv) {
  const ViewRequest& v = pv.view;
  auto engine = MakeRenderer(v.choice);
  RenderParams p = v.params;
  if (p.shade && p.shade->active()) {
    job.SetStage("gradients");
    p.gradients = ctx.cache->Gradients(pv.volume, ctx.max_gradient_bytes);
  }
  // The rtl engine catches in every worker and joins before it rethrows,
  // so a cancel may throw out of any number of its threads.
  if (engine->name() == "rtl") p.threads = 0;
  p.progress = [&job](double f) { job.Step(f * 0.95); };
  job.SetStage("render " + engine->name());
  RenderResult r = engine->Render(*pv.volume, *pv.map, p);
  job.CheckCancel();
  job.SetStage("image");
  const RgbImage img =
      TurnImage(Display(r, v.display), v.turn.transpose, v.turn.flip_x, v.turn.flip_y);
  std::string png = EncodePng(ctx, img);
  json res = StatsJson(v.choice, v.params, r);
  ViewFields(v, &res);
  res["image_width"] = img.width;
  res["image_height"] = img.height;
  res["fixed_point"] = r.fixed_point;
  res["volume"] = v.volume_rel;
  AddShadeJson(v.shading.request, v.params.shade.get(), ViewerDirection(v.params), res);
  res["cli"] = CliArgs(v, r.engine);
  res["map_cli"] = MapCli(v, pv.volume->bits());
  if (!v.choice.notice.empty()) res["notice"] = v.choice.notice;
  // Encoded once: every download shares these bytes.
  std::string bytes(r.fixed_point ? r.accum.data.size() * 2 : 0, '\0');
  for (size_t i = 0; r.fixed_point && i < r.accum.data.size(); ++i) {
    bytes[2 * i] = static_cast<char>(r.accum.data[i] & 0xff);
    bytes[2 * i + 1] = static_cast<char>(r.accum.data[i] >> 8);
  }
  std::lock_guard<std::mutex> l(job.mu);
  job.result = std::move(res);
  job.png = std::make_shared<const std::string>(std::move(png));
  if (r.fixed_point) {
    job.accum = std::make_shared<const std::string>(std::move(bytes));
    job.accum_width = r.accum.width;
    job.accum_height = r.accum.height;
    job.accum_bits = r.accum.bits;
  }
}

void CompareJob(Job& job, const PreparedView& pv) {
  const ViewRequest& v = pv.view;
  json res;
  res["bits"] = v.params.datapath.bits;
  ViewFields(v, &res);  // both engines render this one view
  if (v.choice.maximum) {
    res["available"] = false;
    res["message"] =
        "quality maximum has no fixed-point accumulators to compare";
    std::lock_guard<std::mutex> l(job.mu);
    job.result = std::move(res);
    return;
  }
  EngineChoice sw_choice = Twin(v.choice, "software"), hw_choice;
  const bool shaded = v.params.shade && v.params.shade->active();
  // A shaded view is compared on the first core with a shading stage.
  std::string core;
  if (const EngineInfo* rtl = FindEngine("rtl"); shaded && rtl) {
    for (const CoreInfo& c : rtl->cores) {
      if (core.empty() && EngineShades("rtl", c.name)) core = c.name;
    }
  }
  try {
    hw_choice = Twin(v.choice, "rtl", core);
  } catch (const RequestError& e) {
    res["available"] = false;
    res["message"] = e.Reason("");
    std::lock_guard<std::mutex> l(job.mu);
    job.result = std::move(res);
    return;
  }
  if (shaded && !EngineShades(hw_choice.engine, hw_choice.core)) {
    res["available"] = false;
    res["message"] = "the rtl engine's core " + hw_choice.core +
                     " has no shading stage: nothing to compare a shaded render with";
    std::lock_guard<std::mutex> l(job.mu);
    job.result = std::move(res);
    return;
  }
  RenderParams p = v.params;
  p.progress = [&job](double f) { job.Step(f * 0.2); };
  job.SetStage("render software");
  const RenderResult sw =
      MakeRenderer(sw_choice)->Render(*pv.volume, *pv.map, p);
  job.CheckCancel();
  p.progress = [&job](double f) { job.Step(0.2 + f * 0.8); };
  job.SetStage("render rtl");
  p.threads = 0;
  const RenderResult hw =
      MakeRenderer(hw_choice)->Render(*pv.volume, *pv.map, p);
  job.CheckCancel();
  res.update(AccumDifference(sw.accum, hw.accum));
  res["available"] = true;
  res["software"] = StatsJson(sw_choice, v.params, sw);
  res["rtl"] = StatsJson(hw_choice, v.params, hw);
  std::lock_guard<std::mutex> l(job.mu);
  job.result = std::move(res);
}

// The render analysis (host/analysis/analysis.h): every fixed-point width and
// rounding against double precision for the current view, and its plot.
void AnalysisJob(const ViewContext& ctx, Job& job, const PreparedView& pv,
                 int bits_lo, int bits_hi) {
  const ViewRequest& v = pv.view;
  AnalysisOptions o;
  o.dir = v.params.dir;
  o.view = v.params.view;
  o.bbox = v.params.bbox;
  o.display = v.display;
  o.display.scale = 1;  // the figures are of the render's own pixels
  o.display.has_center = false;
  o.threads = 0;  // progress comes between renders: throwing there is safe
  o.min_bits = bits_lo;
  o.max_bits = bits_hi;
  // Every render of the analysis shaded alike, in the view's mode.
  o.mode = v.params.mode;
  o.shade = v.params.shade;
  o.progress = [&job](double f) { job.Step(f * 0.95); };
  job.SetStage("analysis: " + std::to_string(2 * (bits_hi - bits_lo + 1) + 1) +
               " renders");
  const std::vector<AnalysisRow> rows = Analyze(*pv.volume, *pv.map, o);
  job.CheckCancel();
  job.SetStage("plot");
  const std::string path = ctx.temp_dir + "/plot-" +
                           std::to_string(ctx.temp_seq->fetch_add(1)) + ".png";
  const std::string view_name =
      o.view ? "view " + o.view->ToString() : o.dir.Name();
  PlotAnalysis(rows, "render analysis: " + v.volume_rel + ", " + view_name,
               path);
  std::string png = ReadFile(path, size_t{1} << 28);
  std::error_code ec;
  fs::remove(path, ec);
  json res = AnalysisJson(rows);
  res["dir"] = o.view ? json(nullptr) : json(o.dir.Name());
  ViewFields(v, &res);
  res["volume"] = v.volume_rel;
  std::lock_guard<std::mutex> l(job.mu);
  job.result = std::move(res);
  job.png = std::make_shared<const std::string>(std::move(png));
}

}  // namespace vrc::host::serve
