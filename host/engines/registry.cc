// SPDX-License-Identifier: MIT
#include "host/engines/registry.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "host/core/geometry.h"
#include "host/core/shade_options.h"
#include "host/engines/rtl/rtl_engine.h"
#include "host/engines/rtl/rtl_il_engine.h"
#include "host/engines/rtl/rtl_imp_engine.h"
#include "host/engines/rtl/rtl_rc_engine.h"
#include "host/engines/systemc/systemc_engine.h"
#include "host/engines/systemc/systemc_rc_engine.h"
#include "host/core/strings.h"

namespace vrc::host {

namespace {

using json = nlohmann::json;

// `reason` with each {name} spelled prefix + name.
std::string Spelled(const std::string& reason, const std::string& prefix) {
  std::string s;
  for (char ch : reason) {
    if (ch == '{') {
      s += prefix;
    } else if (ch != '}') {
      s += ch;
    }
  }
  return s;
}

std::string FieldMessage(const std::string& prefix, const std::string& field,
                   const std::string& value, const std::string& reason) {
  return prefix + field + (value.empty() ? "" : " " + value) + ": " +
         Spelled(reason, prefix);
}

std::vector<int> AllWidths() {
  std::vector<int> w;
  for (int b = kMinBits; b <= kMaxBits; ++b) w.push_back(b);
  return w;
}

std::unique_ptr<Renderer> MakeSoftware(const EngineChoice& c) {
  return c.maximum ? MakeMaximumRenderer() : MakeSoftwareRenderer();
}
std::unique_ptr<Renderer> MakeRtl(const EngineChoice& c) {
  return MakeRtlRenderer(c.rtl);
}
std::unique_ptr<Renderer> MakeSystemc(const EngineChoice& c) {
  if (c.core == "raycast") return MakeSystemcRaycastRenderer();
  SystemcOptions o;
  o.board = c.core == "improved" ? BoardKind::kImproved : BoardKind::kPaper;
  return MakeSystemcRenderer(o);
}

// The engines, each with its cores and its factory: the only place that
// names the concrete engines.
struct Entry {
  EngineInfo info;
  std::unique_ptr<Renderer> (*make)(const EngineChoice&);
};

const std::vector<Entry>& Table() {
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t;
    EngineInfo sw;
    sw.name = "software";
    sw.summary = "the C++ renderer (scalar, AVX2 or AVX-512; double at quality maximum)";
    sw.widths = AllWidths;
    sw.shades = true;
    t.push_back({sw, MakeSoftware});
    EngineInfo rtl;
    rtl.name = "rtl";
    rtl.summary = "the Verilated RTL board behind the emulated PCI driver";
    rtl.cores = {{"single", "the 1998 core, one ray at a time", RtlWidths},
                 {"interleaved", "the ray-interleaved core, rays of a row in flight",
                  RtlInterleavedWidths},
                 {"improved", "the improved core: FIFO bursts, a shading stage, MIP",
                  RtlImprovedWidths, true},
                 {"raycast",
                  "the ray-casting core: the volume in SDRAM, any view by itself, shading, MIP",
                  RtlRaycastWidths, true}};
    rtl.probes = true;
    t.push_back({rtl, MakeRtl});
    EngineInfo sc;
    sc.name = "systemc";
    sc.summary = "the SystemC/TLM board with the 1998 bus timing (modeled seconds)";
    sc.cores = {{"single", "the 1998 board (was --board paper)", SystemcWidths},
                {"improved",
                 "the board of the paper's conclusions, DMA bursts, a shading stage",
                 SystemcWidths, true},
                {"raycast",
                 "the ray-casting core's board: the volume in SDRAM, any view by itself, "
                 "shading, MIP, at the pipeline's iCE40 Fmax",
                 SystemcRaycastWidths, true}};
    sc.concurrent = false;
    t.push_back({sc, MakeSystemc});
    return t;
  }();
  return table;
}

const Entry* FindEntry(const std::string& name) {
  for (const Entry& e : Table()) {
    if (e.info.name == name) return &e;
  }
  return nullptr;
}

const CoreInfo* FindCore(const EngineInfo& e, const std::string& name) {
  for (const CoreInfo& c : e.cores) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

// "a, b or c" (`last` "and": "a, b and c").
std::string OrList(const std::vector<std::string>& names,
                   const std::string& last = "or") {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    s += (i == 0 ? "" : i + 1 == names.size() ? " " + last + " " : ", ") +
         names[i];
  }
  return s;
}

bool Has(const std::vector<int>& w, int bits) {
  for (int b : w) {
    if (b == bits) return true;
  }
  return false;
}

// The quality and the bits: the datapath's width, or maximum.
void ResolveQuality(const EngineRequest& r, EngineChoice* c) {
  if (r.bits && (r.bits < kMinBits || r.bits > kMaxBits)) {
    throw RequestError("bits", Num(r.bits), "must be 8 .. 16");
  }
  c->quality = r.quality.empty() ? (r.bits ? "custom" : "standard") : r.quality;
  if (c->quality == "standard") {
    if (r.bits && r.bits != kStandardBits) {
      throw RequestError("bits", Num(r.bits),
                         "quality standard is 12 bits; use {quality} custom");
    }
    c->datapath.bits = kStandardBits;
  } else if (c->quality == "custom") {
    if (!r.bits)
      throw RequestError("quality", "custom", "needs {bits} 8 .. 16");
    c->datapath.bits = r.bits;
  } else if (c->quality == "maximum") {
    if (r.bits) {
      throw RequestError("bits", Num(r.bits),
                         "quality maximum is double precision, it has no bits");
    }
    c->maximum = true;
  } else {
    throw RequestError("quality", c->quality,
                       "expected standard, maximum or custom");
  }
}

// The core of the request: --core, or the deprecated --board spelled as a
// core; empty: the engine's first.
std::string RequestedCore(const EngineRequest& r, const EngineInfo& e) {
  std::string core = r.core;
  if (!r.board.empty()) {
    if (r.board != "paper" && r.board != "improved") {
      throw RequestError("board", r.board, "expected paper or improved");
    }
    if (e.name != "systemc") {
      throw RequestError("board", r.board,
                         "only the systemc engine models boards");
    }
    const std::string as_core = r.board == "paper" ? "single" : "improved";
    if (!core.empty() && core != as_core) {
      throw RequestError("board", r.board,
                         "is {core} " + as_core + ", not {core} " + core);
    }
    core = as_core;
  }
  if (e.cores.empty()) {
    if (!core.empty() && core != "single") {
      std::vector<std::string> with;
      for (const Entry& x : Table()) {
        if (!x.info.cores.empty()) with.push_back("{engine} " + x.info.name);
      }
      throw RequestError("core", core,
                         "only " + OrList(with, "and") + " have cores (got {engine} " +
                             e.name + ")");
    }
    return "";
  }
  if (core.empty()) return e.cores.front().name;
  if (!FindCore(e, core)) {
    throw RequestError("core", core, "expected " + CoreNames(e));
  }
  return core;
}

// What only one engine has, asked of another, is refused.
void CheckEngineOptions(const EngineRequest& r, const EngineInfo& e,
                        const EngineChoice& c) {
  if (c.maximum && !e.cores.empty()) {
    throw RequestError("engine", e.name,
                       "quality maximum is double precision and has no " +
                           e.name + " engine");
  }
  if (!r.rtl.trace_path.empty() && !e.probes) {
    throw RequestError("trace", r.rtl.trace_path,
                       "only the rtl engine has waveforms");
  }
  if (r.rtl.inject && !e.probes) {
    throw RequestError("inject-fault", "",
                       "only the rtl engine has registers to fault");
  }
}

}  // namespace

RequestError::RequestError(std::string field, std::string value,
                           std::string reason)
    : UsageError(FieldMessage("--", field, value, reason)),
      field_(std::move(field)),
      value_(std::move(value)),
      reason_(std::move(reason)) {}

std::string RequestError::Reason(const std::string& prefix) const {
  return Spelled(reason_, prefix);
}

std::string RequestError::Message(const std::string& prefix) const {
  return FieldMessage(prefix, field_, value_, reason_);
}

EngineChoice ResolveEngine(const EngineRequest& r) {
  EngineChoice c;
  if (r.rounding != "trunc" && r.rounding != "nearest") {
    throw RequestError("rounding", r.rounding, "expected trunc or nearest");
  }
  c.datapath.rounding =
      r.rounding == "nearest" ? Rounding::kNearest : Rounding::kTrunc;
  ResolveQuality(r, &c);
  const EngineInfo* e = FindEngine(r.engine);
  if (!e) {
    throw RequestError("engine", r.engine, "expected " + EngineNames());
  }
  c.core = RequestedCore(r, *e);
  CheckEngineOptions(r, *e, c);
  c.engine = c.maximum ? "maximum" : r.engine;
  if (c.maximum || e->cores.empty()) return c;
  const std::vector<int> built = FindCore(*e, c.core)->widths();
  if (Has(built, c.datapath.bits)) {
    if (e->probes) {
      c.rtl = r.rtl;
      c.rtl.core = c.core;
    }
    return c;
  }
  if (!e->probes) {
    // No fallback: the SystemC engine is asked for its modeled time.
    throw RequestError("engine", e->name,
                       "no SystemC board is built for {bits} " +
                           Num(c.datapath.bits) + " (built: " +
                           WidthList(built) + ")");
  }
  if (r.strict) {
    throw RequestError("strict", "",
                       "no RTL model is built for {bits} " +
                           Num(c.datapath.bits));
  }
  c.notice = "no RTL model for " + Num(c.datapath.bits) +
             " bits; rendering in software";
  c.engine = "software";
  c.core.clear();
  return c;
}

std::unique_ptr<Renderer> MakeRenderer(const EngineChoice& c) {
  const Entry* e = FindEntry(c.engine == "maximum" ? "software" : c.engine);
  if (!e) throw Error("--engine " + c.engine + ": not resolved by the registry");
  return e->make(c);
}

std::unique_ptr<Renderer> MakeRenderer(const EngineRequest& request) {
  return MakeRenderer(ResolveEngine(request));
}

const std::vector<EngineInfo>& Engines() {
  static const std::vector<EngineInfo> infos = [] {
    std::vector<EngineInfo> v;
    for (const Entry& e : Table()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

const EngineInfo* FindEngine(const std::string& name) {
  const Entry* e = FindEntry(name);
  return e ? &e->info : nullptr;
}

std::string EngineNames() {
  std::vector<std::string> names;
  for (const Entry& e : Table()) names.push_back(e.info.name);
  return OrList(names);
}

std::string CoreNames(const EngineInfo& engine) {
  std::vector<std::string> names;
  for (const CoreInfo& c : engine.cores) names.push_back(c.name);
  return OrList(names);
}

namespace {
// Whether the engine, or any of its cores, shades.
bool Shades(const EngineInfo& e) {
  bool any = e.shades;
  for (const CoreInfo& c : e.cores) any = any || c.shades;
  return any;
}
}  // namespace

json EnginesJson() {
  json engines = json::array();
  for (const Entry& x : Table()) {
    const EngineInfo& e = x.info;
    json cores = json::array();
    json widths = json::array();
    if (e.widths) widths = e.widths();
    for (const CoreInfo& c : e.cores) {
      const std::vector<int> w = c.widths();
      cores.push_back(
          {{"name", c.name}, {"summary", c.summary}, {"widths", w}, {"shading", c.shades}});
      for (int b : w) {
        if (std::find(widths.begin(), widths.end(), json(b)) == widths.end()) {
          widths.push_back(b);
        }
      }
    }
    std::sort(widths.begin(), widths.end());
    engines.push_back({{"name", e.name},
                       {"summary", e.summary},
                       {"concurrent", e.concurrent},
                       {"probes", e.probes},
                       {"shading", Shades(e)},
                       {"widths", widths},
                       {"cores", cores}});
  }
  return engines;
}

std::string EngineHelp() {
  std::string s = "how the render is computed (default " +
                  Table().front().info.name + "):";
  for (const Entry& e : Table()) {
    s += "\n  " + e.info.name + ": " + e.info.summary;
  }
  return s;
}

std::string CoreHelp() {
  std::string s = "the hardware engine's datapath organisation (default its first):";
  for (const Entry& e : Table()) {
    if (e.info.cores.empty()) continue;
    s += "\n  " + e.info.name + ":";
    for (const CoreInfo& c : e.info.cores) {
      s += "\n    " + c.name + ": " + c.summary;
    }
  }
  return s;
}

json StatsJson(const EngineChoice& c, const RenderParams& p,
               const RenderResult& r) {
  json j;
  j["engine"] = r.engine;
  j["quality"] = c.quality;
  j["bits"] = c.maximum ? json(nullptr) : json(c.datapath.bits);
  j["rounding"] =
      c.maximum ? json(nullptr) : json(RoundingName(c.datapath.rounding));
  j["dir"] = p.view ? json(nullptr) : json(p.dir.Name());
  if (p.view) {
    // The view's integers (docs/DATAPATH.md "Any view direction"), the image's
    // place in it and the samples inside the box.
    const ViewBasis& b = *p.view;
    j["basis"] = {{"u", b.u}, {"v", b.v}, {"d", b.d}};
    // A world view of a non-cubic volume: the extent vectors of its image
    // (docs/DATAPATH.md "World-space views").
    if (b.world) j["extent"] = {{"u", b.eu}, {"v", b.ev}, {"d", b.ed}};
    j["u_lo"] = r.stats.u_lo;
    j["v_lo"] = r.stats.v_lo;
    j["samples_inside"] = r.stats.samples_total;
  }
  j["bbox"] = BBoxString(p.bbox);
  j["width"] = r.fixed_point ? r.accum.width : r.real.width;
  j["height"] = r.fixed_point ? r.accum.height : r.real.height;
  j["skip"] = p.skip;
  j["lossy"] = r.stats.lossy;
  j["samples_total"] = r.stats.samples_total;
  j["samples_visited"] = r.stats.samples_visited;
  j["seconds"] = r.stats.seconds;
  j["samples_per_second"] =
      r.stats.seconds > 0 ? r.stats.samples_visited / r.stats.seconds : 0.0;
  if (r.engine == "rtl" || r.engine == "systemc") {
    j["bus_writes"] = r.stats.bus_writes;
    j["bus_reads"] = r.stats.bus_reads;
    j["cycles"] = r.stats.cycles;
    j["modeled_seconds"] = r.stats.modeled_seconds;
  }
  if (r.engine == "rtl" || r.engine == "systemc") j["core"] = c.core;
  if (r.engine == "systemc") {
    // The older name of its core, kept for readers of the field.
    j["board"] = c.core == "improved" ? "improved" : c.core == "raycast" ? "raycast" : "paper";
  }
  if (r.engine == "rtl") j["model_flavour"] = r.stats.model_flavour;
  if ((r.engine == "rtl" || r.engine == "systemc") && c.core == "raycast") {
    // The frame's bus traffic, the upload apart (docs/RAYCAST.md "The board
    // and the driver").
    j["bus_bytes"] = r.stats.bus_bytes;
    j["upload_writes"] = r.stats.upload_writes;
    j["upload_bytes"] = r.stats.upload_bytes;
  }
  if (r.engine == "systemc" && c.core == "raycast") {
    // modeled_seconds is the frame's; the uploads before it apart.
    j["upload_modeled_seconds"] = r.stats.upload_modeled_seconds;
    j["board_clock_hz"] = r.stats.clock_hz;
  }
  return j;
}

}  // namespace vrc::host
