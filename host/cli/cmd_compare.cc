// SPDX-License-Identifier: MIT
// vrc compare: a hardware engine (the RTL board, any core, or the SystemC
// board) against the software engine, raw accumulator for raw accumulator,
// along the axes or at any view direction; the first difference traced down
// to its sample (on the ray-casting core also to its stage).
#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/analysis/sample_shading.h"
#include "host/core/atomic_file.h"
#include "host/cli/commands.h"
#include "host/cli/compare_gtkw.h"
#include "host/cli/volume_args.h"
#include "host/core/datapath.h"
#include "host/engines/registry.h"
#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/json_stamp.h"
#include "host/core/view.h"
#include "host/core/view_world.h"
#include "host/cli/render_args.h"
#include "host/io/load_volume.h"
#include "host/core/map_table.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/engines/rtl/rtl_rc_engine.h"
#include "host/core/volume.h"
#include "host/core/shade_options.h"
#include "host/core/strings.h"

namespace vrc::cli {

namespace {

using host::Accum;
using host::Error;

struct CompareArgs {
  std::string volume, map, rounding = "trunc", dir = "+z", bbox, fault, trace_dir, junit;
  std::string view, basis;  // any view direction: AZ,EL or nine Q16 integers
  std::string up, spacing;  // docs/DATAPATH.md "World-space views"
  double step = 1;          // --step (docs/DATAPATH.md "A finer step")
  bool no_aspect = false;
  std::string engine = "rtl", core, board;  // core empty: the engine's first
  int bits = host::kStandardBits;
  int threads = 0;
  bool all_dirs = false, no_skip = false, inject = false, json = false, dir_given = false;
  long long seed = -1;
  host::ShadeText shading;  // docs/DATAPATH.md "Shading"
};

using host::Printf;  // printf into a string

// One configuration compared: a testcase of the JUnit report.
struct CaseResult {
  std::string name;     // "dir +z, B 12, trunc" or "view 30,20, B 12, trunc"
  std::string dir;      // an axis direction, or empty at a view
  std::string basis;    // a view's nine Q16 integers, or empty
  uint64_t pixels = 0;  // compared (up to the first difference)
  double seconds = 0;
  std::string failure;  // empty: identical; else the report of the first mismatch
  std::string waveform, gtkw;  // the traced ray (--trace-dir), when there is one
  long long marker_ns = -1;    // the first differing sample's time in its waveform
};

std::string XmlEscape(const std::string& s) {
  std::string e;
  for (const char c : s) {
    switch (c) {
      case '&': e += "&amp;"; break;
      case '<': e += "&lt;"; break;
      case '>': e += "&gt;"; break;
      case '"': e += "&quot;"; break;
      case '\'': e += "&apos;"; break;
      default: e += c;
    }
  }
  return e;
}

// JUnit XML as CI servers (Jenkins, GitLab) read it: one testsuite, one
// testcase a configuration, the first mismatch as the failure's text and the
// traced ray's waveform as a property.
std::string JunitXml(const std::string& volume, const std::vector<CaseResult>& cases) {
  size_t failures = 0;
  double seconds = 0;
  for (const CaseResult& c : cases) {
    failures += !c.failure.empty();
    seconds += c.seconds;
  }
  const std::string counts = Printf("tests=\"%zu\" failures=\"%zu\" time=\"%.3f\"",
                                    cases.size(), failures, seconds);
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"vrc compare\" " + counts + ">\n";
  x += "  <testsuite name=\"vrc compare " + XmlEscape(volume) + "\" " + counts + ">\n";
  for (const CaseResult& c : cases) {
    x += "    <testcase classname=\"vrc.compare\" name=\"" + XmlEscape(c.name) +
         "\" time=\"" + Printf("%.3f", c.seconds) + "\"";
    if (c.failure.empty() && c.waveform.empty() && c.basis.empty()) {
      x += "/>\n";
      continue;
    }
    x += ">\n";
    if (!c.waveform.empty() || !c.basis.empty()) {
      x += "      <properties>\n";
      if (!c.basis.empty()) {
        x += "        <property name=\"basis\" value=\"" + XmlEscape(c.basis) + "\"/>\n";
      }
      if (!c.waveform.empty()) {
        x += "        <property name=\"waveform\" value=\"" + XmlEscape(c.waveform) + "\"/>\n";
        x += "        <property name=\"gtkwave\" value=\"" + XmlEscape(c.gtkw) + "\"/>\n";
      }
      x += "      </properties>\n";
    }
    if (!c.failure.empty()) {
      const std::string first = c.failure.substr(0, c.failure.find('\n'));
      x += "      <failure type=\"mismatch\" message=\"" + XmlEscape(first) + "\">" +
           XmlEscape(c.failure) + "</failure>\n";
    }
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

std::string AccumText(const Accum& a) {
  return "A " + std::to_string(a.a) + " Cr " + std::to_string(a.r) + " Cg " +
         std::to_string(a.g) + " Cb " + std::to_string(a.b);
}

// The unit of a waveform's time (sim/CMakeLists.txt: --timescale 1ns/1ns).
constexpr const char* kTimeUnit = "ns";

// The entry as the report prints it: hex, and split into a, r, g, b.
std::string EntryText(uint32_t e) {
  return Printf("0x%08x: a 0x%02x r 0x%02x g 0x%02x b 0x%02x", e, e >> 24, (e >> 16) & 0xff,
                (e >> 8) & 0xff, e & 0xff);
}

// The ray-casting core's stage of a differing sample (its probe shows the
// entry the datapath took beside the accumulators): the value's (ray
// generator, occupancy map, cache, SDRAM, interpolator, table) when the
// entry differs from the contract's at that step, else the datapath's.
std::string RaycastStage(const host::RaySample& s, uint32_t contract_entry) {
  if (s.entry != contract_entry) {
    return Printf("    stage: the sample's value or its table entry (ray generator, occupancy "
                  "map, cache, SDRAM, interpolator, table): the datapath took entry %s, the "
                  "contract's value %u at step k = %lld gives %s\n",
                  EntryText(s.entry).c_str(), s.voxel, static_cast<long long>(s.k),
                  EntryText(contract_entry).c_str());
  }
  return "    stage: the datapath (compositing): the same entry, other accumulators\n";
}


// Reports the first differing sample of the ray of (u, v) into c.failure
// (and the traced ray into c.waveform, c.gtkw); returns whether the probe
// found one.
bool ReportSample(const host::Volume& vol, const host::MapTable& map,
                  const host::RenderParams& p, uint32_t u, uint32_t v,
                  const host::RtlOptions& probe_opt, const std::string& trace_dir,
                  CaseResult* c) {
  host::RtlOptions opt = probe_opt;
  const std::string stem = "ray_" + std::to_string(u) + "_" + std::to_string(v);
  if (!trace_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(trace_dir, ec);
    if (ec) throw Error("--trace-dir " + trace_dir + ": cannot create it: " + ec.message());
    opt.trace_path = trace_dir + "/" + stem + ".fst";
  }
  if (p.mode != host::RenderMode::kComposite) {
    // One sample of the ray's extreme value: nothing to follow along it.
    c->failure += std::string("  a ") + host::RenderModeName(p.mode) +
                  " ray's accumulators are one sample of its extreme value\n";
    return false;
  }
  const std::vector<host::RaySample> rtl =
      host::ProbeRay(vol, map, p, u, v, opt);
  // What shading makes of each sample (the contract's, as the software
  // engine computes it): its gradient, the tables' entries, the shaded entry.
  // The improved core sends every sample of a ray (no skipping).
  const bool shaded = p.shade && p.shade->active();
  const bool raycast = opt.core == "raycast";
  std::vector<host::SampleShade> shading;
  if (shaded) {
    host::RenderParams q = p;
    if (opt.core == "improved") q.skip = false;
    shading = host::RayShading(vol, map, q, u, v);
  }
  long long marker = -1;
  Accum sw;
  for (const host::RaySample& s : rtl) {
    const uint32_t entry = map.entry(s.voxel);
    const host::SampleShade* sh =
        shaded && s.index < shading.size() ? &shading[s.index] : nullptr;
    p.datapath.Sample(sw, sh ? sh->shaded : entry);
    if (sw != s.accum) {
      // The rising edge that composited it (the registers took its values
      // there): its time in the re-run ray's waveform.
      marker = static_cast<long long>(s.trace_ns());
      c->failure += Printf(
          "  first differing sample %u of %zu: voxel %u (entry 0x%08x: a 0x%02x r 0x%02x "
          "g 0x%02x b 0x%02x)\n"
          "    composited at board cycle %llu of the ray re-run alone: t = %lld %s in its "
          "waveform (cycle %llu x %llu %s)\n"
          "    rtl      %s\n    software %s\n",
          s.index, rtl.size(), s.voxel, entry, entry >> 24, (entry >> 16) & 0xff,
          (entry >> 8) & 0xff, entry & 0xff, static_cast<unsigned long long>(s.cycle),
          marker, kTimeUnit, static_cast<unsigned long long>(s.cycle),
          static_cast<unsigned long long>(host::kTraceNsPerCycle), kTimeUnit,
          AccumText(s.accum).c_str(), AccumText(sw).c_str());
      if (sh) c->failure += "    " + host::SampleShadeText(*sh) + "\n";
      if (raycast) c->failure += RaycastStage(s, entry);
      c->marker_ns = marker;
      break;
    }
  }
  bool explained = marker >= 0;
  if (marker < 0 && raycast) {
    // Every sample the board took agrees: it took too few or too many.
    const size_t want = host::RaycastContractSamples(vol, map, p, u, v);
    if (want != rtl.size()) {
      c->failure += Printf(
          "  stage: early termination or skipping: the board composited %zu samples of the "
          "ray, the contract %zu (STOP_AT %u)\n",
          rtl.size(), want, host::StopRule(p).at);
      if (!rtl.empty()) c->marker_ns = static_cast<long long>(rtl.back().trace_ns());
      marker = c->marker_ns;
      explained = true;
    }
  }
  if (!explained) c->failure += "  the ray re-run alone agrees sample for sample\n";
  if (!trace_dir.empty()) {
    const std::string title = Printf("vrc compare: ray (%u, %u) re-run alone, B %d, %s", u, v,
                                     p.datapath.bits, host::RoundingName(p.datapath.rounding)) +
                              (marker < 0 ? "" : Printf("; marker A at the first difference, "
                                                        "t = %lld ns", marker));
    const long long end = rtl.empty() ? -1 : static_cast<long long>(rtl.back().trace_ns());
    // The save file names the signals of the core that ran the ray.
    const std::string gtkw =
        opt.core == "improved"
            ? ImprovedGtkw(stem + ".fst", p.datapath.bits, marker, title + "; improved core", end)
        : raycast
            ? RaycastGtkw(stem + ".fst", p.datapath.bits, marker, title + "; ray-casting core",
                          end)
            : DatapathGtkw(stem + ".fst", p.datapath.bits, marker, title, end);
    host::WriteFileAtomic(trace_dir + "/" + stem + ".gtkw", gtkw.data(), gtkw.size());
    c->waveform = trace_dir + "/" + stem + ".fst";
    c->gtkw = trace_dir + "/" + stem + ".gtkw";
    c->failure += Printf("  waveform %s, GTKWave save file %s (opens on the marker)\n",
                         c->waveform.c_str(), c->gtkw.c_str());
  }
  return explained;
}

// How to re-run the differing ray (u, v) alone: with the fault where it
// struck in it, or (a stuck bit) from its start; a flip in another ray
// cannot be re-run there.
host::RtlOptions ProbeOptions(const host::RtlOptions& o, const host::FaultReport& report,
                              uint32_t u, uint32_t v, const std::string& core,
                              std::string* text) {
  host::RtlOptions probe;
  // The improved core's ray re-runs on the improved core (either engine's:
  // the rtl engine's Verilated one), the ray-casting core's on it (a frame
  // of that one pixel); the others' on the 1998 core.
  if (core == "improved" || core == "raycast") probe.core = core;
  if (!(o.inject && report.fired)) return probe;
  *text += Printf("  fault %s struck at pixel (%u, %u), sample %u, board cycle %llu of the render\n",
              host::FaultSpecString(o.fault).c_str(), report.u, report.v,
              report.ray_sample, static_cast<unsigned long long>(report.cycle));
  probe.inject = true;
  probe.fault = o.fault;
  if (report.u == u && report.v == v) {
    probe.fault.sample = report.ray_sample;
  } else if (o.fault.kind == host::FaultSpec::Kind::kFlip &&
             !host::FaultRegIsRaycast(o.fault.reg)) {
    probe.inject = false;
  } else {
    probe.fault.sample = 0;  // a stuck bit is stuck from the start
    // The ray-casting core's frame of the ray: on as it starts.
    probe.fault.at_start = core == "raycast";
  }
  return probe;
}

// The rtl engine's options with --inject-fault's fault (a random one is
// drawn once the volume is there), reporting into `report`.
host::RtlOptions FaultOptions(const CompareArgs& a, host::RtlOptions opt,
                              host::FaultReport* report) {
  if (a.inject || !a.fault.empty()) {
    opt.inject = true;
    opt.fault_report = report;
  }
  if (!a.fault.empty()) opt.fault = host::ParseFaultSpec(a.fault, "--inject-fault");
  const int width = host::FaultRegBits(opt.fault.reg, a.bits);
  if (opt.inject && opt.fault.bit >= width) {
    throw Error("--inject-fault " + a.fault + ": bit " + std::to_string(opt.fault.bit) +
                " outside the " + std::to_string(width) + "-bit register");
  }
  return opt;
}

// A case's figures for --json: its view (dir or basis), pixels compared,
// whether it was identical and, if not, the report of its first difference.
nlohmann::json CaseJson(const CaseResult& c) {
  nlohmann::json j;
  j["name"] = c.name;
  j["dir"] = c.dir.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.dir);
  j["basis"] = c.basis.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.basis);
  j["pixels"] = c.pixels;
  j["identical"] = c.failure.empty();
  j["failure"] = c.failure.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.failure);
  if (!c.waveform.empty()) j["waveform"] = c.waveform;
  if (c.marker_ns >= 0) j["waveform_time_ns"] = c.marker_ns;
  j["seconds"] = c.seconds;
  return j;
}

int Run(const CompareArgs& a) {
  // With the JUnit report or the JSON on standard output, the text goes to
  // stderr.
  FILE* out = host::IsStdout(a.junit) || a.json ? stderr : stdout;
  if (a.json && host::IsStdout(a.junit)) {
    throw Error("--junit -: standard output has the --json figures; give --junit a file");
  }
  if (!(a.shading.ert_threshold >= 0 && a.shading.ert_threshold <= 1)) {
    throw Error("--ert-threshold " + std::to_string(a.shading.ert_threshold) +
                ": must be in 0 .. 1");
  }
  host::RenderParams p;
  host::ViewChoice view_req =
      host::ParseViewRequest(a.view, a.basis, a.up, a.dir_given, a.dir, false);
  view_req.step = a.step;
  host::CheckStepRequest(view_req);
  const auto spacing = ParseSpacing(a.spacing);
  const bool has_view = view_req.kind != host::ViewChoice::Kind::kNone;
  if (has_view && a.all_dirs) {
    throw Error(std::string(a.view.empty() ? "--basis '" + a.basis : "--view '" + a.view) +
                "': not with --all-dirs");
  }
  std::vector<host::Direction> dirs;
  if (a.all_dirs) {
    for (const host::Direction& d : host::AllDirections()) dirs.push_back(d);
  } else {
    dirs.push_back(host::ParseDirection(a.dir, "--dir"));
  }
  // What the output names a view by.
  const std::string view_name =
      !has_view ? "" : !a.view.empty() ? "view " + a.view : "basis " + view_req.basis.ToString();
  if (a.engine != "rtl" && a.engine != "systemc") {
    throw Error("--engine '" + a.engine +
                "': expected rtl or systemc (each is compared with software)");
  }
  if (a.engine != "rtl" && (a.inject || !a.fault.empty())) {
    throw Error("--inject-fault: the rtl engine's registers only (--engine rtl)");
  }
  // Through the registry, as `vrc render --engine rtl --strict` (compare
  // has no fallback: without a model there is nothing to compare).
  host::EngineRequest req;
  req.engine = a.engine;
  req.bits = a.bits;
  req.rounding = a.rounding;
  req.core = a.core;
  req.board = a.board;
  req.strict = true;
  const host::EngineChoice hw_choice = host::ResolveEngine(req);
  const host::ShadeRequest shade = host::ParseShadeRequest(a.shading);
  CheckShadeEngine(shade, hw_choice);
  p.mode = shade.mode;
  req = host::EngineRequest{};
  req.engine = "software";
  req.bits = a.bits;
  req.rounding = a.rounding;
  const host::EngineChoice sw_choice = host::ResolveEngine(req);
  const std::string hw =
      hw_choice.core != "single" ? a.engine + " " + hw_choice.core : a.engine;
  p.datapath = hw_choice.datapath;
  p.skip = !a.no_skip;
  p.ert_threshold = a.shading.ert_threshold;
  p.threads = a.threads;
  host::FaultReport report;
  host::RtlOptions opt = FaultOptions(a, hw_choice.rtl, &report);

  // The folder is made when a trace is written (on a difference only); a
  // path that is something else already is refused before anything runs.
  if (!a.trace_dir.empty() && std::filesystem::exists(a.trace_dir) &&
      !std::filesystem::is_directory(a.trace_dir)) {
    throw Error("--trace-dir " + a.trace_dir + ": exists and is not a directory");
  }
  // The report is saved when every configuration has run: a folder that
  // is not there is refused first.
  if (!a.junit.empty() && !host::IsStdout(a.junit)) {
    const std::filesystem::path parent = std::filesystem::path(a.junit).parent_path();
    std::error_code ec;
    if (std::filesystem::is_directory(a.junit, ec)) {
      throw Error("--junit " + a.junit + ": is a directory");
    }
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      throw Error("--junit " + a.junit + ": folder " + parent.string() + " does not exist");
    }
  }
  host::Volume vol = host::LoadVolume(a.volume);
  if (spacing) vol.spacing = *spacing;
  p.view = host::ResolveView(view_req, vol, !a.no_aspect);
  const ChosenMap chosen = LoadMapOrAuto(a.map, vol, a.volume, p.mode);
  // A finer step: the map's opacity corrected for it (composite only).
  const host::MapTable map = p.mode == host::RenderMode::kComposite
                                 ? host::StepOpacityMap(chosen.map, a.step)
                                 : chosen.map;
  if (!a.bbox.empty()) p.bbox = host::ParseBBox(a.bbox, vol, "--bbox");
  p.shade = host::MakeShadeSetup(shade, vol, view_req, !a.no_aspect);
  p.dir = dirs[0];
  p = host::Validate(vol, map, p);  // fills in the whole-volume box
  // A view's image, refused (too big, or no pixel) before anything renders.
  std::unique_ptr<host::ViewGeometry> view_geo;
  if (p.view) view_geo = std::make_unique<host::ViewGeometry>(vol, *p.view, p.bbox);
  if (opt.inject && a.fault.empty()) {
    const uint64_t seed =
        a.seed >= 0 ? static_cast<uint64_t>(a.seed) : std::random_device{}();
    const uint64_t samples = view_geo ? view_geo->SamplesInside()
                                      : host::RayGeometry(vol, dirs[0], p.bbox).samples_total();
    opt.fault = host::RandomFault(seed, a.bits, samples);
    std::fprintf(out, "injecting fault %s (seed %llu)\n",
                host::FaultSpecString(opt.fault).c_str(),
                static_cast<unsigned long long>(seed));
  }

  auto sw_engine = host::MakeRenderer(sw_choice);
  uint64_t pixels = 0;
  std::vector<CaseResult> cases;
  int rc = 0;
  for (size_t di = 0; di < dirs.size(); ++di) {
    const auto start = std::chrono::steady_clock::now();
    p.dir = dirs[di];
    CaseResult result;
    const std::string where = p.view ? view_name : "dir " + p.dir.Name();
    result.name = where + ", B " + std::to_string(a.bits) + ", " +
                  host::RoundingName(p.datapath.rounding);
    if (a.engine != "rtl" || hw_choice.core != "single") result.name += ", " + hw;
    if (p.mode != host::RenderMode::kComposite) result.name += std::string(", ") + host::RenderModeName(p.mode);
    if (shade.shade) result.name += ", shaded";
    if (!shade.fg.empty()) result.name += ", gradient opacity " + shade.gradient_opacity;
    if (p.view) {
      result.basis = p.view->ToString();
    } else {
      result.dir = p.dir.Name();
    }
    // The fault strikes in the first direction's render only.
    host::RtlOptions o = opt;
    if (di > 0) o.inject = false;
    host::EngineChoice c = hw_choice;
    c.rtl = o;
    auto hw_engine = host::MakeRenderer(c);
    host::RenderResult r;
    try {
      r = hw_engine->Render(vol, map, p);
    } catch (const host::UsageError&) {
      throw;
    } catch (const Error& e) {
      // Under a fault the board may stop with an error of its own (its
      // cache's, its SDRAM controller's): the fault is caught.
      if (!o.inject) throw;
      result.failure = Printf("vrc compare: the board failed under fault %s, %s, B %d, %s: %s\n",
                              host::FaultSpecString(o.fault).c_str(), where.c_str(), a.bits,
                              host::RoundingName(p.datapath.rounding), e.what());
      result.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      cases.push_back(result);
      std::fputs(result.failure.c_str(), out);
      rc = 1;
      break;
    }
    const host::RenderResult s = sw_engine->Render(vol, map, p);
    // The pixels of the render: the box's along an axis, the whole image
    // (the box's extent) at a view.
    uint32_t u0 = 0, u1 = 0, v0 = 0, v1 = 0;
    if (p.view) {
      u1 = view_geo->width();
      v1 = view_geo->height();
    } else {
      const host::RayGeometry g(vol, p.dir, p.bbox);
      u0 = g.u0, u1 = g.u1, v0 = g.v0, v1 = g.v1;
    }
    if (r.accum.width != s.accum.width || r.accum.height != s.accum.height) {
      throw Error(Printf("compare: %s's image is %u x %u, software's %u x %u", hw.c_str(),
                         r.accum.width, r.accum.height, s.accum.width, s.accum.height));
    }
    for (uint32_t v = v0; v < v1 && result.failure.empty(); ++v) {
      for (uint32_t u = u0; u < u1; ++u) {
        const Accum x = r.accum.at(u, v), y = s.accum.at(u, v);
        ++pixels;
        ++result.pixels;
        if (x == y) continue;
        result.failure = Printf(
            "vrc compare: difference at pixel (%u, %u), %s, B %d, %s\n"
            "  %-8s %s\n  software %s\n",
            u, v, where.c_str(), a.bits, host::RoundingName(p.datapath.rounding),
            a.engine.c_str(), AccumText(x).c_str(), AccumText(y).c_str());
        if (p.mode != host::RenderMode::kComposite && !r.values.empty() && !s.values.empty()) {
          // The extreme values each engine found, and the entry of the contract's.
          const size_t i = size_t{v} * r.accum.width + u;
          result.failure += Printf("  %s value m: %s %u, software %u (entry 0x%08x)\n",
                                   host::RenderModeName(p.mode), a.engine.c_str(), r.values[i],
                                   s.values[i], map.entry(s.values[i]));
        }
        const host::RtlOptions probe =
            ProbeOptions(o, report, u, v, hw_choice.core, &result.failure);
        ReportSample(vol, map, p, u, v, probe, a.trace_dir, &result);
        break;
      }
    }
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cases.push_back(result);
    if (result.failure.empty()) continue;
    std::fputs(result.failure.c_str(), out);
    rc = 1;
    // Without a report the first difference ends the run; a report has a
    // testcase for every configuration.
    if (a.junit.empty() && !a.json) break;
  }
  if (!a.junit.empty()) {
    const std::string xml = JunitXml(a.volume, cases);
    host::WriteFileAtomic(a.junit, xml.data(), xml.size());
  }
  if (a.json) {
    nlohmann::json j;
    j["volume"] = a.volume;
    AddMapJson(chosen, j);
    j["engine"] = a.engine;
    j["core"] = hw_choice.core;
    // The older name of the systemc engine's core, kept for readers.
    if (a.engine == "systemc") {
      j["board"] = hw_choice.core == "improved" || hw_choice.core == "raycast" ? hw_choice.core
                                                                               : "paper";
    }
    j["bits"] = a.bits;
    j["rounding"] = host::RoundingName(p.datapath.rounding);
    j["skip"] = p.skip;
    j["mode"] = host::RenderModeName(p.mode);
    j["shade"] = shade.shade;
    j["gradient_opacity"] = shade.fg.empty() ? "none" : shade.gradient_opacity;
    j["identical"] = rc == 0;
    j["pixels"] = pixels;
    if (!a.fault.empty() || opt.inject) {
      j["fault"] = host::FaultSpecString(opt.fault);
      j["fault_fired"] = report.fired;
    }
    j["cases"] = nlohmann::json::array();
    for (const CaseResult& c : cases) j["cases"].push_back(CaseJson(c));
    host::StampJson(j);
    std::printf("%s\n",
                j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  }
  if (rc != 0) return rc;
  const std::string what =
      p.view ? view_name : std::to_string(dirs.size()) + (dirs.size() == 1 ? " direction" : " directions");
  std::string how = a.engine != "rtl" || hw_choice.core != "single" ? ", " + hw : "";
  if (p.mode != host::RenderMode::kComposite) how += std::string(", ") + host::RenderModeName(p.mode);
  if (shade.shade) how += ", shaded";
  if (!shade.fg.empty()) how += ", gradient opacity " + shade.gradient_opacity;
  std::fprintf(out, "vrc compare: identical: %llu pixels in %s, B %d, %s%s%s\n",
              static_cast<unsigned long long>(pixels), what.c_str(), a.bits,
              host::RoundingName(p.datapath.rounding), how.c_str(),
              opt.inject ? (report.fired ? " (the injected fault was masked)"
                                         : " (the injected fault never struck)")
                         : "");
  return 0;
}

}  // namespace

void RegisterCompare(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* c = app.add_subcommand(
      "compare", "rtl engine against software, accumulator for accumulator");
  c->add_option("volume", args->volume, "volume: .vdt or any file vrc import reads");
  c->add_option("--map", args->map,
                "map table (.vmt); default: gray over a window chosen from the "
                "volume's histogram");
  c->add_option("--bits", args->bits, "accumulator width 8..16 (default 12)");
  c->add_option("--rounding", args->rounding, "trunc (default) or nearest");
  c->add_option("--engine", args->engine,
                "the engine compared with software: rtl (default) or systemc");
  c->add_option("--core", args->core, host::CoreHelp());
  AddDeprecatedAlias(c, "--board", &args->board,
                     "--core single (for paper) or --core improved");
  c->add_option("--dir", args->dir, "view direction +x -x +y -y +z -z (default +z)");
  c->add_flag("--all-dirs", args->all_dirs, "all six directions");
  c->add_option("--view", args->view,
                "any view direction AZ,EL in degrees (as vrc render); not with --dir, "
                "--all-dirs or --basis");
  c->add_option("--basis", args->basis,
                "any view as nine Q16 integers Ux,Uy,Uz,Vx,Vy,Vz,Dx,Dy,Dz (as vrc render)");
  c->add_option("--up", args->up, "with --view: the world direction at the top (as vrc render)");
  c->add_option("--step", args->step,
                "with --view: a sample every STEP voxels, 1/16 .. 1 (as vrc render)");
  c->add_option("--spacing", args->spacing, "X,Y,Z: the voxel spacing, in place of the file's");
  c->add_flag("--no-aspect", args->no_aspect, "--view in voxel space, whatever the spacing");
  c->add_option("--bbox", args->bbox, "bounding box x0:x1,y0:y1,z0:z1");
  c->add_flag("--no-skip", args->no_skip, "brute force: no skipping at all");
  c->add_option("--ert-threshold", args->shading.ert_threshold,
                "lossy early ray termination at this opacity, 0 .. 1 (0 = off), both engines");
  c->add_option("--threads", args->threads, "threads (0 = all cores)");
  // Both engines shade alike; a mismatch names the sample's gradient, its
  // direction and magnitude indices, (Fd, Fs) and Fg.
  AddShadeOptions(c, &args->shading);
  c->add_option("--inject-fault", args->fault,
                "fault KIND:REG:BIT@SAMPLE (flip|stuck0|stuck1, a|r|g|b; --core improved "
                "also fd|fs|ag|rs|m, flip only; --core raycast also stop|basis|range, "
                "occ|line|entry stuck only), or a seeded random one without a value")
      ->expected(0, 1);
  c->add_option("--seed", args->seed, "seed of the random fault");
  c->add_option("--trace-dir", args->trace_dir,
                "on a difference: re-run its ray traced into DIR/ray_U_V.fst with "
                "a GTKWave save file DIR/ray_U_V.gtkw (the failing sample marked)");
  c->add_option("--junit", args->junit,
                "also write a JUnit XML report to FILE (- for standard output, the "
                "text then on stderr): a testcase per direction, the first mismatch "
                "as its failure, the view's basis and the traced waveform (--trace-dir) "
                "as properties");
  c->add_flag("--json", args->json,
              "print the cases (dir or basis, pixels, identical, the first difference) "
              "as JSON on standard output, the text then on stderr");
  c->callback([args, c]() {
    args->inject = c->count("--inject-fault") > 0;
    args->dir_given = c->count("--dir") > 0;
    int rc = 0;
    try {
      if (args->volume.empty()) throw Error("compare: needs VOLUME");
      if (args->all_dirs && c->count("--dir") > 0) {
        throw Error("--dir " + args->dir + ": not with --all-dirs");
      }
      rc = Run(*args);
    } catch (const Error& e) {
      std::fprintf(stderr, "vrc: %s\n", e.what());
      rc = 2;
    }
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace vrc::cli
