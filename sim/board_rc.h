// SPDX-License-Identifier: MIT
// The board with the ray-casting core (rtl/raycast/vrc_rc_top.sv, issue 29):
// the core Verilated with its assertions (the checked flavour) or without
// them, one evaluation a clock (the render flavour), the board SDRAM as the
// MT48LC16M16A2 chip model whose checker stops the simulation on any timing
// or protocol violation (sim/sdram/sdram.h: the SdramViolation leaves the
// bus access that was running), and the image and table in the same SRAM
// chips as the other boards (sim/sram.h). A sim::Board on the core's
// documented ports only; docs/BOARD.md "--core raycast" has the registers,
// host/driver/rc_driver.h the driver.
//
// Reset() powers the SDRAM up (the controller's 100 us, about 13,300
// clocks) and returns when STATUS.INIT_DONE is set. A bus access waits at
// most kRcTimeoutCycles for ready (a read of WAIT waits for a whole frame).
//
// The test ports (rtl/raycast/vrc_rc_top.sv, docs/RAYCAST.md "Faults,
// probes and traces"): Board::samples counts the samples the datapath
// composites (probe_take_o); Board::InjectFault drives the fault block
// (rtl/raycast/vrc_rc_fault.sv) for sim::Fault's accumulators and the
// registers kStop .. kEntry; RcTestPorts logs each composited sample.
// Traces are FST, one ns a half clock as the other boards' (sim/board.h).
// The coverage flavour (MakeBoardRcCoverage) has neither trace nor the
// accumulators' fault masks.
#ifndef VRC_SIM_BOARD_RC_H_
#define VRC_SIM_BOARD_RC_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "sim/board.h"

namespace vrc::sim {

// The most clocks a bus access may wait: a frame (WAIT) of 2^31 clocks.
inline constexpr uint64_t kRcTimeoutCycles = uint64_t{1} << 31;

// Widths B with a ray-casting model built into this binary.
std::vector<int> BuiltRcWidths();
// A board with the ray-casting core of width `bits`, or nullptr when none
// is built. kRender: the one-eval-a-clock top without the RTL's assertions
// (sim/tick/vrc_rc_top_tick.sv), clock for clock the checked model's; any
// other flavour: the checked model.
std::unique_ptr<Board> MakeBoardRc(int bits, ModelFlavour flavour = ModelFlavour::kChecked);
// The same on the coverage model (VRC_COVERAGE_WIDTHS), or nullptr.
std::vector<int> BuiltRcCoverageWidths();
std::unique_ptr<Board> MakeBoardRcCoverage(int bits);

// One sample the datapath composited: the cycle whose rising edge took it
// (in a trace at kTraceTimePerCycle * cycle), its pixel (the frame's, row
// by row, whatever the rays' order: RcRayPixel), the table entry it took and the accumulators after it.
struct RcSample {
  uint64_t cycle = 0;
  uint32_t pixel = 0;
  uint32_t entry = 0;
  uint32_t a = 0, r = 0, g = 0, b = 0;
};

// The ray-casting board's own test ports.
class RcTestPorts {
 public:
  virtual ~RcTestPorts() = default;
  // Appends each sample composited from now on to `log` (null: stops).
  virtual void LogSamples(std::vector<RcSample>* log) = 0;
  // Where the armed fault struck (when fault_fired): the pixel of the
  // sample after whose edge it did, and that sample's index among its ray's
  // composited samples.
  virtual uint32_t fault_pixel() const = 0;
  virtual uint32_t fault_ray_sample() const = 0;
  // cycles() just after the edge whose LOAD MODE REGISTER ended the SDRAM
  // chip's power-up (the controller's refresh counter runs from there,
  // docs/SDRAM.md), and just before the last write of START: together the
  // refresh's phase at a frame's start, for a timing model of the frame.
  virtual uint64_t sdram_ready_cycle() const = 0;
  virtual uint64_t start_cycle() const = 0;
};
// The board's test ports, or null when `board` is not a ray-casting one.
inline RcTestPorts* RcPorts(Board& board) { return dynamic_cast<RcTestPorts*>(&board); }

// sim::Fault's registers on this core: the accumulators, or one of these
// (their codes on fault_reg_i, rtl/raycast/vrc_rc_fault.sv).
inline constexpr int kRcFaultRegCode[6] = {5, 6, 7, 8, 9, 10};  // kStop .. kEntry

// The pixel (row by row, p = j W + i) of the ray the core takes n-th: its
// generator's order, strips of kRcStripColumns columns from the left, each
// top to bottom and left to right in a row (rtl/raycast/vrc_rc_pixorder.sv;
// the last strip narrower when W is not a multiple).
inline constexpr uint32_t kRcStripColumns = 2;
inline uint32_t RcRayPixel(uint32_t n, uint32_t w, uint32_t h) {
  if (w == 0 || h == 0) return n;
  const uint32_t full = kRcStripColumns * h;
  const uint32_t strip = n / full, r = n % full;
  const uint32_t left = strip * kRcStripColumns;
  const uint32_t cols = w - left < kRcStripColumns ? w - left : kRcStripColumns;
  return (r / cols) * w + left + r % cols;
}

}  // namespace vrc::sim

#endif  // VRC_SIM_BOARD_RC_H_
