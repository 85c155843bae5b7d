// SPDX-License-Identifier: MIT
// The board with the improved core (rtl/improved/vrc_imp_top.sv: the voxel
// FIFO, the table in bank A, the image in bank B, the shading stage and
// MIP / MinIP) in place of vrc_top: the same pins, so the same Board
// (sim/board.h) on another Verilated model, driven through its documented
// ports only. docs/BOARD.md "--core improved" has its registers; the host's
// driver is host/driver/imp_driver.h.
//
// One model flavour, the checked one: assertions, FST tracing and the
// simulation-only fault port. Its samples (Board::samples) are the samples
// the sequencer has taken (composited, or in MIP / MinIP compared with m),
// in the order the FIFO got them, counted by the RTL's own strobe
// (fault_take_o). A fault (Board::InjectFault) strikes sample `sample` of
// that count: in A, Cr, Cg, Cb at the edge that composites it (flip, stuck0
// or stuck1, as the single core's); in Fd, Fs, a', R' at the end of its HI
// clock, where the stage's registers take it (fault_hi_o); in m at the
// edge where it updates m. The last two flip only.
#ifndef VRC_SIM_BOARD_IMP_H_
#define VRC_SIM_BOARD_IMP_H_

#include <memory>
#include <vector>

#include "sim/board.h"

namespace vrc::sim {

// Widths B with an improved model built into this binary.
std::vector<int> BuiltImpWidths();
// A board with the improved model of width `bits` (the checked flavour),
// or nullptr when none is built.
std::unique_ptr<Board> MakeBoardImp(int bits);

// The width of fault register `reg` on the improved core at width `bits`.
inline int ImpFaultRegBits(Fault::Reg reg, int bits) {
  return reg <= Fault::kB ? bits : reg == Fault::kM ? 16 : 8;
}

}  // namespace vrc::sim

#endif  // VRC_SIM_BOARD_IMP_H_
