// SPDX-License-Identifier: MIT
// A regression sweep (`vrc regress`): the product of volumes, maps, engines,
// cores, widths, roundings, orientations (the six directions and any views)
// and faults, each case an engine under test checked against the software
// engine bit for bit.
#ifndef VRC_HOST_PARALLEL_SWEEP_H_
#define VRC_HOST_PARALLEL_SWEEP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "host/core/shade_options.h"

namespace vrc::host {

struct Sweep {
  std::vector<std::string> volumes;  // files, or generators "sphere:N" ...
  std::vector<std::string> maps = {"auto"};
  std::vector<std::string> engines = {"rtl"};
  std::vector<std::string> cores = {"single"};  // rtl only
  std::vector<int> bits = {12};
  std::vector<std::string> roundings = {"trunc"};
  // The orientations: the directions, then the views (any view direction
  // "AZ,EL", docs/DATAPATH.md). Both empty: +z alone.
  std::vector<std::string> dirs;
  std::vector<std::string> views;
  std::vector<std::string> faults = {"none"};  // rtl only: "none" or KIND:REG:BIT@SAMPLE
  // docs/DATAPATH.md "Shading": "off", or '+'-joined terms of on, two-sided,
  // light=AZ,EL, material=ka,kd,ks,p and go=PRESET|FILE.csv
  // ("on+light=-90,0+two-sided", "go=edges"); ParseShadeSpec.
  std::vector<std::string> shades = {"off"};
  std::vector<std::string> modes = {"composite"};  // composite, mip, minip
  // Empty-space skipping "on" or "off" (brute force, --no-skip); early ray
  // termination "exact" (no threshold: A = ONE with skipping, never
  // without) or a lossy threshold "T" in (0, 1] (--ert-threshold T; not
  // with mip / minip: such cases are left out).
  std::vector<std::string> skips = {"on"};
  std::vector<std::string> terminations = {"exact"};
};

struct Case {
  int index = 0;
  std::string volume, map, engine, core, rounding, dir, fault;
  std::string view;  // "AZ,EL" for a view case (dir empty then)
  std::string shade = "off", mode = "composite";
  std::string skip = "on", termination = "exact";
  int bits = 12;
  // "sphere:32|auto|rtl|single|12|trunc|+z|none" (a view case has
  // "view:30,20" in the direction's place; a shaded case ends in
  // "|shade:SPEC", a MIP or MinIP one in "|mode:mip", one without skipping
  // in "|skip:off", one with a lossy threshold in "|ert:T"): the case's name
  // in the result files, the same at any rank count.
  std::string Id() const;
};

// A sweep's shade entry as the options it stands for (--shade, --light,
// --material, --two-sided, --gradient-opacity). Throws Error naming `where`
// ("FILE: shades") and the entry: an unknown term, a term twice, "off"
// joined to others.
ShadeText ParseShadeSpec(const std::string& spec, const std::string& where);


// The most cases a sweep may have (each runs two renders: a day's run on
// one machine), and the deepest nesting of its file (an object of lists is 2).
inline constexpr uint64_t kMaxSweepCases = 100000;
inline constexpr size_t kMaxSweepDepth = 8;

// A terminations entry as --ert-threshold's value: 0 for "exact", else the
// threshold in (0, 1]. Throws Error naming `where` and the entry.
double ParseTermination(const std::string& t, const std::string& where);

// The number of cases ExpandSweep makes of `s`, without making them (held
// at 2^62 + 1 past 2^62).
uint64_t CountCases(const Sweep& s);

// Parses a sweep file's JSON (nested at most kMaxSweepDepth); throws Error naming `file`, the field and the
// value: an unknown field, a value of the wrong type, an empty list.
Sweep ParseSweep(const std::string& json_text, const std::string& file);

// The cases, in a fixed order; more than kMaxSweepCases are refused with
// one line naming their count, before any is made (volumes outermost, then
// faults, shades and modes innermost, the views after the directions; cores
// and faults only for the rtl engine; the ray-casting core's cases at the
// views only, its registers' faults on it only; a shaded case, or one of gradient
// opacity, neither with mip/minip nor on an engine without a shading stage:
// such pairs of the product are left out). Each value is checked first, so that
// a case that cannot run is refused before any runs: an engine without
// fixed-point accumulators, a width without a model, an unknown generator
// or a missing file, a malformed direction, view or fault. Throws Error naming
// `where` (the file, or "options"), the field and the value.
std::vector<Case> ExpandSweep(const Sweep& s, const std::string& where);

// "sphere:N", "onion:N", "marschner-lobb:N", "blobs:N:SEED" (N^3, 16 bits).
bool IsGeneratorSpec(const std::string& s);

}  // namespace vrc::host

#endif  // VRC_HOST_PARALLEL_SWEEP_H_
