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
// No fault port, no trace, no coverage: those throw std::invalid_argument.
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

}  // namespace vrc::sim

#endif  // VRC_SIM_BOARD_RC_H_
