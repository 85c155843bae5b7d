// SPDX-License-Identifier: MIT
// One case of a sweep: the engine under test against the software engine.
#include <algorithm>
#include <map>
#include <memory>
#include <mutex>

#include "host/core/auto_map.h"
#include "host/core/error.h"
#include "host/core/geometry.h"
#include "host/core/map_table.h"
#include "host/core/shade_options.h"
#include "host/core/view.h"
#include "host/core/view_world.h"
#include "host/parallel/regress.h"
#include "host/engines/registry.h"
#include "host/engines/renderer.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/engines/rtl/rtl_rc_engine.h"
#include "host/parallel/sweep.h"
#include "host/io/generate.h"
#include "host/io/load_volume.h"

namespace vrc::host {

namespace {

// Volumes and maps a process has loaded, shared by its cases.
std::shared_ptr<const Volume> VolumeOf(const std::string& spec) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const Volume>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(spec);
  if (it != cache.end()) return it->second;
  Volume v;
  if (IsGeneratorSpec(spec)) {
    const size_t c = spec.find(':');
    const std::string kind = spec.substr(0, c), rest = spec.substr(c + 1);
    const uint32_t n = static_cast<uint32_t>(std::stoul(rest));
    if (kind == "sphere") {
      SphereOptions o;
      o.dims = {n, n, n};
      v = GenerateSphere(o);
    } else if (kind == "onion") {
      OnionOptions o;
      o.dims = {n, n, n};
      v = GenerateOnion(o);
    } else if (kind == "marschner-lobb") {
      MarschnerLobbOptions o;
      o.dims = {n, n, n};
      v = GenerateMarschnerLobb(o);
    } else {
      BlobsOptions o;
      o.dims = {n, n, n};
      o.seed = std::stoull(rest.substr(rest.find(':') + 1));
      v = GenerateBlobs(o);
    }
  } else {
    v = LoadVolume(spec);
  }
  auto p = std::make_shared<const Volume>(std::move(v));
  cache[spec] = p;
  return p;
}

std::string AccumText(const Accum& a) {
  return "A " + std::to_string(a.a) + " Cr " + std::to_string(a.r) + " Cg " +
         std::to_string(a.g) + " Cb " + std::to_string(a.b);
}

// The first sample of ray (u, v) where the board and the contract part, the
// ray re-run alone (traced into `trace`, when not empty); -1 when none.
int64_t FirstBadSample(const Volume& vol, const MapTable& map, const RenderParams& p,
                       uint32_t u, uint32_t v, RtlOptions opt, const std::string& trace,
                       const std::string& core) {
  opt.trace_path = trace;
  // The improved core's ray re-runs on it (shaded too), the ray-casting
  // core's on it (a frame of that one pixel).
  if (core == "improved" || core == "raycast") opt.core = core;
  const std::vector<RaySample> rtl = ProbeRay(vol, map, p, u, v, opt);
  if (p.shaded()) {
    // A shaded ray against itself re-run without the fault: the first
    // sample the fault changed.
    RtlOptions clean = opt;
    clean.inject = false;
    clean.trace_path.clear();
    const std::vector<RaySample> ok = ProbeRay(vol, map, p, u, v, clean);
    for (size_t i = 0; i < rtl.size() && i < ok.size(); ++i) {
      if (rtl[i].accum != ok[i].accum) return rtl[i].index;
    }
    return -1;
  }
  Accum sw;
  for (const RaySample& s : rtl) {
    p.datapath.Sample(sw, map.entry(s.voxel));
    if (sw != s.accum) return s.index;
  }
  // The ray-casting core's ray may agree sample for sample and stop too
  // early or too late: the first sample it should or should not have taken.
  if (core == "raycast") {
    const size_t want = RaycastContractSamples(vol, map, p, u, v);
    if (want != rtl.size()) return static_cast<int64_t>(std::min(want, rtl.size()));
  }
  return -1;
}

}  // namespace

CaseResult RunCase(const Case& c, const std::string& trace_dir,
                   const std::string& coverage_path) {
  CaseResult res;
  res.index = c.index;
  res.id = c.Id();
  const std::shared_ptr<const Volume> vol = VolumeOf(c.volume);
  MapTable map;
  if (c.map == "auto") {
    map = AutoMap(*vol);
  } else {
    map = LoadVmt(c.map);
    map.CheckFits(vol->bits(), c.map, c.volume);
  }
  EngineRequest req;
  req.engine = c.engine;
  req.bits = c.bits;
  req.rounding = c.rounding;
  req.core = c.core;
  req.strict = true;
  EngineChoice test = ResolveEngine(req);
  req.engine = "software";
  req.core = "single";
  const EngineChoice sw = ResolveEngine(req);
  FaultReport report;
  const bool fault = c.fault != "none";
  if (fault) {
    test.rtl.inject = true;
    test.rtl.fault = ParseFaultSpec(c.fault, "faults");
    test.rtl.fault_report = &report;
  }
  if (!coverage_path.empty()) test.rtl.coverage_path = coverage_path;
  RenderParams p;
  ViewChoice view_req;
  if (c.view.empty()) {
    p.dir = ParseDirection(c.dir, "dirs");
  } else {
    ParseView(c.view, "views");  // its message names the list
    // In world space, as vrc render --view's (docs/DATAPATH.md "World-space views").
    view_req = ParseViewRequest(c.view, "", "", false, "+z", false);
    p.view = ResolveView(view_req, *vol, true);
  }
  // Shaded as vrc render shades: the light in the view's angles, the
  // picture's spacing (docs/DATAPATH.md "Shading").
  ShadeText shade_text = ParseShadeSpec(c.shade, "shades");
  shade_text.mode = c.mode;
  const ShadeRequest shade = ParseShadeRequest(shade_text);
  p.mode = shade.mode;
  p.shade = MakeShadeSetup(shade, *vol, view_req, true);
  p.datapath = test.datapath;
  p.threads = 1;
  p.skip = c.skip != "off";
  p.ert_threshold = ParseTermination(c.termination, "terminations");
  p = Validate(*vol, map, p);
  // At a view the engine counts a fault's sample among the samples it
  // sends, which skipping thins out; brute force, it is the ray's own
  // index, the one the probe counts (the rendered values are the same).
  RenderParams pt = p;
  if (fault && p.view) pt.skip = false;
  const RenderResult r = MakeRenderer(test)->Render(*vol, map, pt);
  const RenderResult s = MakeRenderer(sw)->Render(*vol, map, p);
  res.samples_total = r.stats.samples_total;
  res.seconds = r.stats.seconds + s.stats.seconds;
  // The image's pixels that have rays: a view's whole image, a direction's
  // box.
  uint32_t u0 = 0, u1 = r.accum.width, v0 = 0, v1 = r.accum.height;
  if (!p.view) {
    const RayGeometry g(*vol, p.dir, p.bbox);
    u0 = g.u0;
    u1 = g.u1;
    v0 = g.v0;
    v1 = g.v1;
  }
  if (r.accum.width != s.accum.width || r.accum.height != s.accum.height) {
    throw Error(res.id + ": the two engines' images differ in size");
  }
  for (uint32_t v = v0; v < v1 && res.u < 0; ++v) {
    for (uint32_t u = u0; u < u1; ++u) {
      if (r.accum.at(u, v) == s.accum.at(u, v)) continue;
      res.u = u;
      res.v = v;
      res.message = "pixel (" + std::to_string(u) + ", " + std::to_string(v) + "): " +
                    c.engine + " " + AccumText(r.accum.at(u, v)) + ", software " +
                    AccumText(s.accum.at(u, v));
      break;
    }
  }
  // MIP and MinIP: each ray's extreme value too.
  if (res.u < 0 && r.values != s.values) {
    const size_t n = std::min(r.values.size(), s.values.size());
    size_t i = 0;
    while (i < n && r.values[i] == s.values[i]) ++i;
    const uint32_t w = std::max<uint32_t>(r.accum.width, 1);
    res.u = static_cast<int64_t>(i % w);
    res.v = static_cast<int64_t>(i / w);
    res.message = "pixel (" + std::to_string(res.u) + ", " + std::to_string(res.v) + "): " +
                  c.engine + " " + c.mode + " value " +
                  (i < r.values.size() ? std::to_string(r.values[i]) : "none") + ", software " +
                  (i < s.values.size() ? std::to_string(s.values[i]) : "none");
  }
  const std::string trace =
      trace_dir.empty() || c.engine != "rtl" || res.u < 0
          ? ""
          : trace_dir + "/case_" + std::to_string(c.index) + "_ray_" + std::to_string(res.u) +
                "_" + std::to_string(res.v) + ".fst";
  if (!fault) {
    res.status = res.u < 0 ? "pass" : "fail";
    if (res.u < 0) {
      res.message = "identical";
    } else if (c.engine == "rtl" && c.mode == "composite" && c.shade == "off") {
      res.sample = FirstBadSample(*vol, map, p, res.u, res.v, {}, trace, c.core);
      res.trace = trace;
      res.message += ", first differing sample " + std::to_string(res.sample);
    }
    return res;
  }
  const std::string spec = FaultSpecString(test.rtl.fault);
  if (!report.fired) {
    res.status = "fail";
    res.message = "fault " + spec + " never struck (beyond the render's samples)";
    return res;
  }
  if (res.u < 0) {
    res.status = "fail";
    res.message = "fault " + spec + " struck at pixel (" + std::to_string(report.u) + ", " +
                  std::to_string(report.v) + ") but was masked: every pixel agrees";
    return res;
  }
  // Caught: where the engine says it struck, for a flip, to the sample (a
  // flip of one of the ray-casting core's registers stays, as a stuck bit:
  // its effect may show later, in a later ray).
  const bool flip = test.rtl.fault.kind == FaultSpec::Kind::kFlip &&
                    !FaultRegIsRaycast(test.rtl.fault.reg);
  RtlOptions probe;
  probe.inject = true;
  probe.fault = test.rtl.fault;
  const bool same_ray = res.u == report.u && res.v == report.v;
  probe.fault.sample =
      flip || (FaultRegIsRaycast(test.rtl.fault.reg) && same_ray) ? report.ray_sample : 0;
  // The ray-casting core's frame of a later ray: the fault on as it starts.
  probe.fault.at_start = c.core == "raycast" && !same_ray;
  if (flip && (res.u != report.u || res.v != report.v)) {
    res.status = "fail";
    res.message = "fault " + spec + " reported at pixel (" + std::to_string(report.u) + ", " +
                  std::to_string(report.v) + ") but the first difference is " + res.message;
    return res;
  }
  if (p.mode != RenderMode::kComposite) {
    // A MIP ray is one sample of its extreme value: caught at the pixel is
    // all there is to check (a probed ray is composite only).
    res.status = "pass";
    res.message = "fault " + spec + " caught at pixel (" + std::to_string(res.u) + ", " +
                  std::to_string(res.v) + ") of the " + c.mode;
    return res;
  }
  res.sample = FirstBadSample(*vol, map, p, static_cast<uint32_t>(res.u),
                              static_cast<uint32_t>(res.v), probe, "", c.core);
  if (flip && res.sample != static_cast<int64_t>(report.ray_sample)) {
    res.status = "fail";
    res.message = "fault " + spec + " reported at sample " + std::to_string(report.ray_sample) +
                  " of pixel (" + std::to_string(report.u) + ", " + std::to_string(report.v) +
                  ") but the ray first differs at sample " + std::to_string(res.sample);
    return res;
  }
  res.status = "pass";
  res.message = "fault " + spec + " caught at pixel (" + std::to_string(res.u) + ", " +
                std::to_string(res.v) + "), sample " + std::to_string(res.sample);
  return res;
}

}  // namespace vrc::host
