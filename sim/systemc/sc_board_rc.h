// SPDX-License-Identifier: MIT
// The ray-casting board (issue 29) as a SystemC/TLM-2.0 module: the PCI
// target socket of every ScBoard in front of the board of sim/board_rc.h,
// the Verilated vrc_rc_top (the model the rtl engine runs) with the SDRAM
// chip model and its checker and the SRAM chips, which this module wraps
// and clocks through its documented interface (sim::Board) only.
//
// Time, as ScBoard's other boards keep it: the RTL's clock n is board time
// n periods after the transaction that started it. A transaction starts at
// sc_time_stamp() + delay; while a frame runs (from a write of START until a
// read shows the core idle: WAIT, or STATUS with BUSY low) the board first
// clocks the RTL up to that time, reading STATUS (which changes nothing), as
// the real core keeps rendering while the host does something else. The
// words then go over the local bus one after the other, each held until
// the RTL is ready; `delay` grows by the clocks they took, so a read of
// WAIT ends when the frame has. An idle board does not clock between
// transactions (nothing on it changes: its SDRAM controller's refreshes are
// not simulated in those gaps).
#ifndef VRC_SIM_SYSTEMC_SC_BOARD_RC_H_
#define VRC_SIM_SYSTEMC_SC_BOARD_RC_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/board.h"
#include "sim/systemc/sc_board.h"

namespace vrc::sim {

class ScBoardRc final : public ScBoard {
 public:
  // The Verilated board is made at the first transaction or Reset() (its
  // SDRAM power-up, about 13,300 clocks, is not board time).
  ScBoardRc(const sc_core::sc_module_name& name, int bits, double clock_hz);

  BoardOrg org() const override { return BoardOrg::kRaycast; }
  int bits() const override { return bits_; }
  // Resets the core and powers the SDRAM up again (sim/board_rc.h: what the
  // SDRAM held is lost to the host, which must upload again).
  void Reset() override;
  uint64_t cycles() const override;
  // The image and table live in sim::Board's chips (board().chip()): these throw
  // std::invalid_argument.
  SramBank& bank_a() override;
  SramBank& bank_b() override;
  // The wrapped board (made on first use).
  Board& board();
  // Clocks the RTL ran to catch up with a frame between transactions.
  uint64_t catch_up_cycles() const { return catch_up_; }

 protected:
  void Transport(tlm::tlm_generic_payload& t, sc_core::sc_time& delay) override;

 private:
  void CatchUp(uint64_t until, uint64_t period_ticks);

  const int bits_;
  std::unique_ptr<Board> board_;
  uint64_t board_ticks_ = 0;  // board time, in SystemC resolution ticks
  bool running_ = false;      // a frame may run
  uint64_t catch_up_ = 0;
};

// Widths with a ray-casting model built (sim/board_rc.h BuiltRcWidths).
std::vector<int> ScBuiltRcWidths();
// The ray-casting board of width `bits` clocked at `clock_hz`, or nullptr
// when no model of that width is built. Only during elaboration.
std::unique_ptr<ScBoard> MakeScBoardRc(int bits, const std::string& name, double clock_hz);

}  // namespace vrc::sim

#endif  // VRC_SIM_SYSTEMC_SC_BOARD_RC_H_
