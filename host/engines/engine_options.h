// SPDX-License-Identifier: MIT
// The options the hardware engines share, neutral of any one engine: the
// fault to inject into an accumulator register and where it struck, the
// window of rays a waveform records, the options of a hardware render
// (RtlOptions, which the registry's request carries) and the list of built
// widths an error message offers. The registry (host/engines/registry.h) and
// the layers above name these without including a concrete engine.
#ifndef VRC_HOST_ENGINES_ENGINE_OPTIONS_H_
#define VRC_HOST_ENGINES_ENGINE_OPTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

namespace vrc::host {

// One bit of one accumulator register (A, Cr, Cg, Cb) of the board's
// datapath, flipped once or stuck from then on, right after the board's
// voxel write number `sample` (from 0, over the whole render: with skipping
// on, only the samples actually sent count) has been composited. A render
// with a fault runs on one thread, so that the count is reproducible.
//
// The improved core (--core improved, sim/board_imp.h) has more: its
// shading stage's registers, loaded as a sample enters the stage (its
// sample number counts the same way), Fd and Fs (the reflectance entry of
// the sample's direction), ag (a' = a Fg, the opacity after the
// gradient-opacity factor) and rs (R', the shaded red), 8 bits each; and m,
// MIP's / MinIP's extreme value (16 bits), as sample `sample` updates it.
// Those take flips only.
//
// The ray-casting core (--core raycast, rtl/raycast/vrc_rc_fault.sv) has
// its new registers: STOP_AT (stop, 17 bits), the basis {D, V, U} (basis,
// 162 bits, 18 an axis), the ranges {K_HI, K_LO, V_LO, U_LO} (range, 80
// bits), the occupancy map's skip bit as read (occ, 1 bit), the cache
// line's 8 corners out (line, 128 bits, corner n at bit 16n) and the table
// entry into the datapath (entry, 32 bits). Its samples are those the
// datapath composites; a fault strikes after sample `sample`'s edge (an
// accumulator at it, as the other cores'), and a flip of those registers
// stays (a held register keeps a flipped bit). occ, line and entry take
// stuck bits only (they change every clock).
struct FaultSpec {
  enum class Kind { kFlip, kStuck0, kStuck1 };
  Kind kind = Kind::kFlip;
  // 'a' (A), 'r', 'g', 'b' (Cr, Cg, Cb); the improved core's 'd' (fd),
  // 's' (fs), 'o' (ag), 'c' (rs), 'm' (m); the ray-casting core's 'T'
  // (stop), 'U' (basis), 'K' (range), 'O' (occ), 'L' (line), 'E' (entry):
  // FaultRegName.
  char reg = 'a';
  int bit = 0;
  uint64_t sample = 0;
  // The ray-casting core's: on already as the frame starts, not after
  // `sample` (a probe's re-run of a ray after the one the fault struck in:
  // a stuck bit, or a held register's flip, was there from its start).
  bool at_start = false;
};

// "KIND:REG:BIT@SAMPLE": KIND flip, stuck0 or stuck1; REG a, r, g, b, or
// the improved core's fd, fs, ag, rs, m; e.g. "flip:a:3@1000". Throws Error
// naming `option` and the value. The bit is checked against the width only
// when the render starts.
FaultSpec ParseFaultSpec(const std::string& s, const std::string& option);
std::string FaultSpecString(const FaultSpec& f);
// REG as the spec spells it ("a", ..., "fd", "m").
const char* FaultRegName(char reg);
// Whether `reg` is one of the ray-casting core's registers (stop, basis,
// range, occ, line, entry).
inline bool FaultRegIsRaycast(char reg) {
  return reg == 'T' || reg == 'U' || reg == 'K' || reg == 'O' || reg == 'L' || reg == 'E';
}
// Whether `reg` is one of the improved core's stage registers (fd, fs, ag,
// rs, m), not an accumulator.
inline bool FaultRegIsStage(char reg) {
  return reg != 'a' && reg != 'r' && reg != 'g' && reg != 'b' && !FaultRegIsRaycast(reg);
}
// The register's width at datapath width `bits`.
inline int FaultRegBits(char reg, int bits) {
  switch (reg) {
    case 'T': return 17;
    case 'U': return 162;
    case 'K': return 80;
    case 'O': return 1;
    case 'L': return 128;
    case 'E': return 32;
    default: return !FaultRegIsStage(reg) ? bits : reg == 'm' ? 16 : 8;
  }
}
// A fault drawn from `seed`: any kind and register, bit 0 .. bits-3 (so
// that a flipped A stays far below 2 ONE), sample 0 .. samples-1.
FaultSpec RandomFault(uint64_t seed, int bits, uint64_t samples);

// Where an injected fault struck, filled in by the rtl engine's Render.
struct FaultReport {
  bool fired = false;       // its sample was sent to the board
  uint32_t u = 0, v = 0;    // the pixel whose ray was on the board
  uint32_t ray_sample = 0;  // the sample index along that ray (brute force)
  uint64_t cycle = 0;       // the board's clock cycle it struck
};

// Rays u0 <= u < u1, v0 <= v < v1 (image coordinates, half-open).
struct TraceWindow {
  bool on = false;
  uint32_t u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  bool Contains(uint32_t u, uint32_t v) const {
    return !on || (u >= u0 && u < u1 && v >= v0 && v < v1);
  }
};
// "u0:u1,v0:v1" (inclusive bounds, as in --bbox); throws Error naming
// `option`.
TraceWindow ParseTraceWindow(const std::string& s, const std::string& option);

struct RtlOptions {
  // Empty: no trace. .fst directly; .vcd recorded as FST and converted by
  // fst2vcd (GTKWave) when the render ends.
  std::string trace_path;
  TraceWindow trace_window;  // record only while these rays run
  bool inject = false;       // inject `fault` (either core)
  FaultSpec fault;
  FaultReport* fault_report = nullptr;  // where the fault struck (optional)
  // or "interleaved" (rtl/il/, docs/FPGA.md), "improved", "raycast"
  // (rtl/raycast/, docs/RAYCAST.md). The systemc engine's cores (single,
  // improved, raycast) are the registry's choice alone (registry.cc).
  std::string core = "single";
  // The asserting model flavour even without a trace or a fault (which
  // always take it): sim/board.h ModelFlavour.
  bool checked = false;
  // Not empty: the render runs on one board of the coverage model flavour
  // (the single core, at a width of RtlCoverageWidths()) and writes its
  // Verilator coverage counts to this file (for verilator_coverage).
  // Not with a trace or a fault.
  std::string coverage_path;
};

// Whether a render with these options runs on the checked model flavour
// (sim/board.h ModelFlavour: a trace, a fault or `checked`), not the render one.
inline bool UsesCheckedModel(const RtlOptions& options) {
  return options.checked || options.inject || !options.trace_path.empty();
}

// "8, 12, 16", or "none": the widths an error message offers.
std::string WidthList(const std::vector<int>& widths);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_ENGINE_OPTIONS_H_
