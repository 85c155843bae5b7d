// SPDX-License-Identifier: MIT
// The one engine registry: the table of engines and their cores (what `vrc
// render --help`, the viewer's /api/info and its page list), and a request
// (engine, quality, bits, rounding, core, strict and the hardware engines'
// trace and fault options) made a renderer and, after the render, its
// statistics JSON, in this one place for `vrc render`, `vrc compare`, `vrc
// bench`, `vrc analyze`, `vrc regress`, the Python module and the viewer. A
// bad request gets the same error wherever it comes from. No concrete engine
// is named here: registry.cc alone lists them (docs/ARCHITECTURE.md
// "Glossary" has the words).
#ifndef VRC_HOST_ENGINES_REGISTRY_H_
#define VRC_HOST_ENGINES_REGISTRY_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/core/datapath.h"
#include "host/core/error.h"
#include "host/engines/engine_options.h"
#include "host/engines/renderer.h"

namespace vrc::host {

// One core of a hardware engine: a datapath organisation of the board
// (single: the 1998 core, one ray at a time; interleaved: rays of a row in
// flight at once, rtl/il/; improved: the board of the paper's conclusions,
// DMA bursts into a FIFO, rtl/improved/).
struct CoreInfo {
  std::string name;
  std::string summary;           // one line, for help texts and the viewer
  std::vector<int> (*widths)();  // the widths B built into this binary
  // Renders --shade and --gradient-opacity (a shading stage); every core
  // renders --mode mip and minip.
  bool shades = false;
};

// One engine: how a render is computed.
struct EngineInfo {
  std::string name;
  std::string summary;
  // Empty: the engine has no cores (software). The first is the default.
  std::vector<CoreInfo> cores;
  // The widths of an engine without cores (software: 8 .. 16).
  std::vector<int> (*widths)() = nullptr;
  // Renders run at once in one process (false: they take turns on one
  // process-wide kernel, as SystemC's; the viewer offers only concurrent
  // engines).
  bool concurrent = true;
  // Has registers to fault and waveforms to trace (--inject-fault, --trace).
  bool probes = false;
  // An engine without cores: renders --shade and --gradient-opacity (with
  // cores: CoreInfo::shades).
  bool shades = false;
};

// Every engine, in the order help texts list them.
const std::vector<EngineInfo>& Engines();
// The engine named `name`; null when there is none.
const EngineInfo* FindEngine(const std::string& name);
// "software, rtl or systemc": the names of every engine.
std::string EngineNames();
// "single or interleaved": the cores of `engine`.
std::string CoreNames(const EngineInfo& engine);
// The table as JSON: [{name, summary, concurrent, probes, shading, widths,
// cores: [{name, summary, widths, shading}]}] (widths: what this binary has
// built; shading: the core has the shading stage, EngineShades of
// host/core/shade_options.h; an engine's: it or every one of its cores).
// /api/info serves it, the viewer's page builds its engine and core lists
// from it.
nlohmann::json EnginesJson();
// The help text of --engine and of --core, from the table.
std::string EngineHelp();
std::string CoreHelp();

// What a caller asks for, as the user gave it (names, not enums).
struct EngineRequest {
  std::string engine = "software";  // software, rtl or systemc
  // standard (12 bits), maximum (double) or custom (needs bits); empty:
  // custom when bits is given, else standard.
  std::string quality;
  int bits = 0;                    // 0: not given
  std::string rounding = "trunc";  // trunc or nearest
  // A core of the engine (CoreInfo); empty: its first. "single" is also
  // taken by an engine without cores (it means no choice there).
  std::string core;
  // Deprecated spelling of the systemc engine's core: paper (core single) or
  // improved (core improved); empty: not given.
  std::string board;
  bool strict = false;  // rtl: refuse rather than fall back to software
  // rtl: trace, trace window, fault, checked flavour (`core` above wins over
  // rtl.core). Any of trace or inject with another engine is refused.
  RtlOptions rtl;
};

// A request the registry refuses: the field it names, the value given and
// why. The reason names other fields as {name}, spelled by the front end:
// what() is the command line's form, "--bits 9: quality standard is 12
// bits; use --quality custom"; Message("") the viewer's field names.
class RequestError : public UsageError {
 public:
  RequestError(std::string field, std::string value, std::string reason);
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  // The reason with each {name} spelled `prefix` + name.
  std::string Reason(const std::string& prefix) const;
  // "PREFIXfield value: reason" (no value: "PREFIXfield: reason").
  std::string Message(const std::string& prefix) const;

 private:
  std::string field_, value_, reason_;
};

// A request checked and resolved: what will render and how.
struct EngineChoice {
  // What renders: software, maximum, rtl or systemc (rtl without a model
  // of the width and without strict: software, with `notice` saying so).
  std::string engine;
  std::string quality;  // standard, maximum or custom
  bool maximum = false;
  Datapath datapath;  // bits and rounding (bits unused at maximum)
  std::string core;   // the hardware engine's core; empty: software
  RtlOptions rtl;      // rtl only; rtl.core == core
  std::string notice;  // a fallback, said once to the user; empty: none
};

// Checks a request (nothing is loaded yet, so only what needs no volume) and
// resolves it. Throws RequestError for a bad request.
EngineChoice ResolveEngine(const EngineRequest& request);

// The renderer of a resolved request.
std::unique_ptr<Renderer> MakeRenderer(const EngineChoice& choice);

// Both at once, for callers that need no notice or options in between.
std::unique_ptr<Renderer> MakeRenderer(const EngineRequest& request);

// The statistics of a render by `choice`'s renderer with `params` (as
// rendered: Validate()d, so that bbox is filled): engine, quality, bits,
// rounding, dir, bbox, width, height, skip, lossy, samples_total,
// samples_visited, seconds, samples_per_second; on the hardware engines
// bus_writes, bus_reads, cycles, modeled_seconds and core; systemc also
// board (paper or improved, the older name of its core); rtl: model_flavour; with a view: dir null, basis {u, v, d} (Q16 integers),
// u_lo, v_lo, samples_inside. `vrc render --json` prints it; the viewer's result has it.
nlohmann::json StatsJson(const EngineChoice& choice, const RenderParams& params,
                         const RenderResult& result);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_REGISTRY_H_
