// SPDX-License-Identifier: MIT
// vrc orbit: N views around a volume at one elevation, numbered PNGs of one
// size (and an MP4 through ffmpeg), each frame the render `vrc render --view
// AZ,EL` makes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/cli/commands.h"
#include "host/cli/render_args.h"
#include "host/cli/volume_args.h"
#include "host/core/atomic_file.h"
#include "host/core/empty_space.h"
#include "host/core/error.h"
#include "host/core/json_stamp.h"
#include "host/core/progress.h"
#include "host/core/shade_options.h"
#include "host/core/subprocess.h"
#include "host/core/view.h"
#include "host/core/view_world.h"
#include "host/core/volume.h"
#include "host/engines/registry.h"
#include "host/engines/renderer.h"
#include "host/io/export.h"
#include "host/io/image.h"
#include "host/io/load_volume.h"

namespace vrc::cli {

namespace {

using host::Error;

constexpr int kMaxFrames = 3600;

struct OrbitArgs {
  RenderArgs r;
  int frames = 36;
  double el = 20;
  int fps = 24;
  std::string dir, accum_dir;
  bool mp4 = false;
};

// One frame: its view, where its render sits on the common canvas.
struct Frame {
  double azimuth = 0;
  host::ViewBasis basis;
  uint32_t width = 0, height = 0;
  int64_t u_lo = 0, v_lo = 0;
  uint32_t x = 0, y = 0;  // the render's top left corner on the canvas
  std::string png, raw;
};

// Runs `f`; an Error it throws is bad usage (main: one line, exit 2).
template <typename F>
void AsUsage(F f) {
  host::AsUsageError(f);
}

// A folder to write into: made when missing; refused when it is something
// else, or cannot be made.
void CheckOutputDir(const std::string& dir, const std::string& option) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) &&
      !std::filesystem::is_directory(dir, ec)) {
    throw Error(option + " " + dir + ": exists and is not a directory");
  }
  const std::filesystem::path parent = std::filesystem::path(dir).parent_path();
  if (!parent.empty() && std::filesystem::exists(parent, ec) &&
      !std::filesystem::is_directory(parent, ec)) {
    throw Error(option + " " + dir + ": " + parent.string() +
                " is not a directory");
  }
}

void MakeOutputDir(const std::string& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw Error(option + " " + dir + ": cannot create it: " + ec.message());
}

std::string FrameName(const std::string& dir, int k, const char* ext) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.%s", k, ext);
  return (std::filesystem::path(dir) / name).string();
}

// The pixel (in picture coordinates, a pixel i covering [i, i + 1)) where
// the box's centre falls in a view: its ray is the one through
// (u_lo + i) U, so the centre c lies at c . EU / 65536 - u_lo + 1/2 (EU the
// extent vector, U itself but for a world view of a non-cubic volume: the
// dual of U times 65536, to its rounding).
double CentreAt(const host::BBox& box, const host::Q16Vec& axis, int64_t lo) {
  double at = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = (box.lo[a] + box.hi[a] - 1) / 2.0;
    at += c * axis[a] / static_cast<double>(host::kQ16);
  }
  return at - static_cast<double>(lo) + 0.5;
}

// The smallest even side (an MP4 needs even ones) whose middle the centre
// of every frame can be put on with all of the frame inside.
uint32_t CanvasSide(const std::vector<double>& centre,
                    const std::vector<uint32_t>& side) {
  double half = 0;
  for (size_t k = 0; k < centre.size(); ++k) {
    half = std::max({half, centre[k], side[k] - centre[k]});
  }
  uint32_t s = static_cast<uint32_t>(std::ceil(2 * half - 1e-9));
  return s + (s & 1);
}

uint32_t Place(double centre, uint32_t side, uint32_t canvas) {
  const double at = std::floor(canvas / 2.0 - centre + 0.5);
  return static_cast<uint32_t>(
      std::clamp(at, 0.0, static_cast<double>(canvas - side)));
}

// The render `r` at (x, y) on a canvas of w x h whose other pixels are what
// a ray that meets nothing gives: zero accumulators (or zero colour and
// opacity at maximum quality), the background once finished.
host::RenderResult OnCanvas(const host::RenderResult& r, uint32_t w, uint32_t h,
                            uint32_t x, uint32_t y) {
  host::RenderResult out;
  out.fixed_point = r.fixed_point;
  out.stats = r.stats;
  out.engine = r.engine;
  if (r.fixed_point) {
    out.accum = host::AccumImage(w, h, r.accum.bits);
    for (uint32_t j = 0; j < r.accum.height; ++j) {
      std::copy_n(&r.accum.data[uint64_t{j} * r.accum.width * 4],
                  uint64_t{r.accum.width} * 4,
                  &out.accum.data[(uint64_t{y + j} * w + x) * 4]);
    }
  } else {
    out.real = host::FloatImage(w, h);
    for (uint32_t j = 0; j < r.real.height; ++j) {
      std::copy_n(&r.real.data[uint64_t{j} * r.real.width * 4],
                  uint64_t{r.real.width} * 4,
                  &out.real.data[(uint64_t{y + j} * w + x) * 4]);
    }
  }
  return out;
}

// ffmpeg's image2 input reads '%' in its pattern as a format: a literal one
// is "%%".
std::string PatternOf(const std::string& dir) {
  std::string s;
  for (char c : (std::filesystem::path(dir) / "frame_").string()) {
    s += c;
    if (c == '%') s += '%';
  }
  return s + "%04d.png";
}

void WriteMp4(const OrbitArgs& a, const std::string& path) {
  host::AtomicFile file(path);
  const int rc = host::RunQuietly({"ffmpeg",
                                   "-nostdin",
                                   "-y",
                                   "-v",
                                   "error",
                                   "-framerate",
                                   std::to_string(a.fps),
                                   "-start_number",
                                   "0",
                                   "-i",
                                   PatternOf(a.dir),
                                   "-frames:v",
                                   std::to_string(a.frames),
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v",
                                   "libx264",
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-f",
                                   "mp4",
                                   file.temp_path()});
  if (rc != 0) {
    throw Error("--mp4 " + path + ": ffmpeg failed (exit status " +
                std::to_string(rc) + ")");
  }
  file.Commit();
}

int Run(const OrbitArgs& a) {
  // Everything the options alone decide is checked before anything is read.
  host::EngineChoice choice;
  host::DisplayOptions d;
  std::vector<Frame> frames;
  std::optional<host::Vec3> up;
  AsUsage([&] {
    host::CheckStep(a.r.step);
    if (a.dir.empty())
      throw Error("orbit: needs -o DIR, the folder of the frames");
    if (a.frames < 1 || a.frames > kMaxFrames) {
      throw Error("--frames " + std::to_string(a.frames) + ": must be 1 .. " +
                  std::to_string(kMaxFrames));
    }
    if (!(a.el >= -90 && a.el <= 90)) {
      throw Error("--el " + std::to_string(a.el) +
                  ": must be in -90 .. 90 degrees");
    }
    if (a.fps < 1 || a.fps > 240) {
      throw Error("--fps " + std::to_string(a.fps) + ": must be 1 .. 240");
    }
    CheckOutputDir(a.dir, "-o");
    if (!a.accum_dir.empty()) CheckOutputDir(a.accum_dir, "--accum-dir");
    CheckErtThreshold(a.r);
    choice = host::ResolveEngine(Request(a.r));
    if (choice.maximum && !a.accum_dir.empty()) {
      throw Error(
          "--accum-dir: quality maximum has no fixed-point accumulators");
    }
    d = ParseDisplay(a.r);
    if (!a.r.up.empty()) up = host::ParseUp(a.r.up, "--up");
    ParseSpacing(a.r.spacing);
    for (int k = 0; k < a.frames; ++k) {
      Frame f;
      f.azimuth = 360.0 * k / a.frames;
      f.png = FrameName(a.dir, k, "png");
      if (!a.accum_dir.empty()) f.raw = FrameName(a.accum_dir, k, "raw");
      frames.push_back(f);
    }
  });
  // Its own errors are bad usage, a bad gradient-opacity CSV a bad file.
  const host::ShadeRequest shade = ShadeRequestOf(a.r);
  CheckShadeEngine(shade, choice);
  if (a.mp4 && !host::OnPath("ffmpeg")) {
    throw Error(
        "--mp4: ffmpeg is not installed (Debian package ffmpeg; "
        "scripts/install-deps.sh full installs it)");
  }

  auto volume = std::make_unique<host::Volume>(LoadRenderVolume(a.r, {}));
  const host::Volume& vol = *volume;
  // Every frame a world view turning about up (docs/DATAPATH.md "World-space views").
  const host::Vec3 about = up ? *up : host::DefaultUp(vol);
  AsUsage([&] {
    for (Frame& f : frames) {
      f.basis = host::VoxelBasis(host::FrameFromAngles(f.azimuth, a.el, about, "--el"),
                                 vol.spacing, !a.r.no_aspect, "--el", a.r.step);
    }
  });
  const ChosenMap chosen = LoadMapOrAuto(a.r.map, vol, a.r.volume, shade.mode);
  // A finer step: the map's opacity corrected for it (composite only).
  const host::MapTable map = shade.mode == host::RenderMode::kComposite
                                 ? host::StepOpacityMap(chosen.map, a.r.step)
                                 : chosen.map;
  host::RenderParams p;
  p.skip = !a.r.no_skip;
  p.threads = a.r.threads;
  p.ert_threshold = a.r.ert_threshold;
  p.datapath = choice.datapath;
  AsUsage([&] {
    if (!a.r.bbox.empty()) p.bbox = host::ParseBBox(a.r.bbox, vol, "--bbox");
  });
  const host::BBox box = p.bbox.empty() ? host::BBox::Whole(vol) : p.bbox;
  // The frames' shading: a --light fixed in the world about the orbit's up
  // (the frames turn, the light stays); a headlight follows the camera.
  p.mode = shade.mode;
  {
    host::ViewChoice turning;
    turning.kind = host::ViewChoice::Kind::kAngles;
    turning.up = about;
    AsUsage([&] { p.shade = host::MakeShadeSetup(shade, vol, turning, !a.r.no_aspect); });
  }

  // One canvas for every frame, each frame's box centre at its middle: the
  // volume turns in place and the MP4's frames are all one size.
  std::vector<double> cx, cy;
  std::vector<uint32_t> ws, hs;
  AsUsage([&] {
    for (Frame& f : frames) {
      const host::ViewGeometry geo(vol, f.basis,
                                   box);  // refuses an image too big
      f.width = geo.width();
      f.height = geo.height();
      f.u_lo = geo.u_lo();
      f.v_lo = geo.v_lo();
      cx.push_back(CentreAt(box, f.basis.extent_u(), f.u_lo));
      cy.push_back(CentreAt(box, f.basis.extent_v(), f.v_lo));
      ws.push_back(f.width);
      hs.push_back(f.height);
    }
  });
  const uint32_t canvas_w = CanvasSide(cx, ws), canvas_h = CanvasSide(cy, hs);
  for (size_t k = 0; k < frames.size(); ++k) {
    frames[k].x = Place(cx[k], ws[k], canvas_w);
    frames[k].y = Place(cy[k], hs[k], canvas_h);
  }
  AsUsage([&] {
    FitPicture(a.r, canvas_w, canvas_h, &d);
    const double picture =
        std::ceil(canvas_w * d.scale) * std::ceil(canvas_h * d.scale);
    if (static_cast<double>(canvas_w) * canvas_h >
            static_cast<double>(a.r.max_pixels) ||
        picture > static_cast<double>(a.r.max_pixels)) {
      throw Error("--max-pixels " + std::to_string(a.r.max_pixels) +
                  ": the frames are " + std::to_string(canvas_w) + " x " +
                  std::to_string(canvas_h) +
                  " (or their picture at --scale); raise --max-pixels or lower "
                  "--scale");
    }
  });

  MakeOutputDir(a.dir, "-o");
  if (!a.accum_dir.empty()) MakeOutputDir(a.accum_dir, "--accum-dir");
  if (!choice.notice.empty())
    std::fprintf(stderr, "vrc: notice: %s\n", choice.notice.c_str());
  std::unique_ptr<host::Renderer> engine = host::MakeRenderer(choice);
  // The blocks of empty-space skipping, built once for all the frames.
  if (p.skip) p.blocks = std::make_shared<host::MinMaxBlocks>(vol, p.threads);
  // And the voxel gradients of a shaded orbit.
  if (p.shaded()) p.gradients = std::make_shared<host::GradientVolume>(vol, p.threads);

  host::ProgressBar bar("orbit " + choice.engine);
  nlohmann::json frames_json = nlohmann::json::array();
  uint32_t picture_w = 0, picture_h = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const Frame& f = frames[k];
    host::RenderParams fp = p;
    fp.view = f.basis;
    if (bar.enabled()) {
      const double n = static_cast<double>(frames.size());
      fp.progress = [&bar, k, n](double x) { bar.Update((k + x) / n); };
    }
    const host::RenderResult r = engine->Render(vol, map, fp);
    if (!f.raw.empty()) {
      host::WriteAccum(r.accum, f.raw);
      host::WriteAccumNhdr(r.accum, f.raw);
    }
    const host::RgbImage img =
        host::Display(OnCanvas(r, canvas_w, canvas_h, f.x, f.y), d);
    host::WriteImage(img, f.png);
    picture_w = img.width;
    picture_h = img.height;
    if (a.r.json) {
      const host::RenderParams rendered = host::Validate(vol, map, fp);
      nlohmann::json j = host::StatsJson(choice, rendered, r);
      host::AddShadeJson(shade, fp.shade.get(), host::ViewerDirection(rendered), j);
      j["frame"] = k;
      j["azimuth"] = f.azimuth;
      j["elevation"] = a.el;
      j["file"] = f.png;
      if (!f.raw.empty()) j["accum"] = f.raw;
      j["offset"] = {f.x, f.y};
      frames_json.push_back(j);
    }
    bar.Update(static_cast<double>(k + 1) / frames.size());
  }
  volume.reset();

  const std::string mp4 = (std::filesystem::path(a.dir) / "orbit.mp4").string();
  if (a.mp4) WriteMp4(a, mp4);
  if (a.r.json) {
    nlohmann::json j;
    j["volume"] = a.r.volume;
    AddMapJson(chosen, j);
    j["engine"] = choice.engine;
    j["elevation"] = a.el;
    j["canvas"] = {canvas_w, canvas_h};
    j["image"] = {picture_w, picture_h};
    j["mp4"] = a.mp4 ? nlohmann::json(mp4) : nlohmann::json(nullptr);
    j["fps"] = a.fps;
    j["frames"] = frames_json;
    host::StampJson(j);
    std::printf("%s\n",
                j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                    .c_str());
  } else {
    std::printf("vrc orbit: %d frame%s of %u x %u at elevation %g in %s%s\n",
                a.frames, a.frames == 1 ? "" : "s", picture_w, picture_h, a.el,
                a.dir.c_str(), a.mp4 ? (", and " + mp4).c_str() : "");
  }
  return 0;
}

}  // namespace

void RegisterOrbit(CLI::App& app) {
  auto args = std::make_shared<OrbitArgs>();
  RenderArgs* r = &args->r;
  CLI::App* c = app.add_subcommand(
      "orbit",
      "N views around a volume at one elevation: numbered PNGs, and an MP4");
  AddVolumeOptions(c, r);
  c->add_option("--frames", args->frames,
                "views, at azimuths 0, 360/N, ... 360 (N-1)/N degrees (default "
                "36; at most " +
                    std::to_string(kMaxFrames) + ")");
  c->add_option("--el", args->el,
                "elevation in degrees, -90 .. 90 (default 20; positive tilts the rays "
                "toward up)");
  AddUpOption(c, r);
  AddStepOption(c, r);
  c->add_flag("--no-aspect", r->no_aspect, "views in voxel space, whatever the spacing");
  c->add_option(
      "-o,--output", args->dir,
      "folder of the frames DIR/frame_0000.png ... (made if missing); all one "
      "size, each frame's render placed with the box's centre in the middle");
  c->add_option(
      "--accum-dir", args->accum_dir,
      "also each frame's raw accumulators at its own size, as vrc render "
      "--view AZ,EL --accum-out writes them: DIR/frame_0000.raw (+ .nhdr) ...");
  c->add_flag("--mp4", args->mp4,
              "also DIR/orbit.mp4 (H.264), made by ffmpeg from the frames");
  c->add_option("--fps", args->fps, "frames a second of the MP4 (default 24)");
  AddEngineOptions(c, r);
  AddSamplingOptions(c, r);
  AddPictureOptions(c, r);
  AddShadeOptions(c, &r->shading);
  c->add_flag(
      "--json", r->json,
      "print every frame's figures (azimuth, basis, size, offset) as JSON");
  c->callback([args]() {
    const int rc = Run(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace vrc::cli
