// SPDX-License-Identifier: MIT
// The coprocessor board as a SystemC/TLM-2.0 module: a PCI target socket
// (blocking transport, loosely timed) in front of the Verilated SystemC model
// of the RTL and its four SRAM chips. Two organisations share the pins and
// this interface: the 1998 board (rtl/vrc_top.sv) and the improved one of the
// paper's conclusions (rtl/improved/vrc_imp_top.sv); docs/BOARD.md has both
// register maps.
//
// A transaction is a run of 32-bit words at incrementing addresses (a PCI
// burst; one word is a single transfer). The board first clocks its RTL
// forward to the transaction's start (sc_time_stamp() + delay), as far as
// the RTL still has work, then moves the words over the local bus one after
// the other, each held until the RTL is ready, and adds to `delay` the board
// time this took: the target's side of the transfer, wait states included.
#ifndef VRC_SIM_SYSTEMC_SC_BOARD_H_
#define VRC_SIM_SYSTEMC_SC_BOARD_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "sim/sram.h"

namespace vrc::sim {

// kRaycast: the ray-casting core (sim/systemc/sc_board_rc.h).
enum class BoardOrg { kPaper, kImproved, kRaycast };
const char* BoardOrgName(BoardOrg org);

class ScBoard : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<ScBoard> pci;

  ScBoard(const sc_core::sc_module_name& name, double clock_hz);

  virtual BoardOrg org() const = 0;
  virtual int bits() const = 0;
  // Asserts reset for two clocks (the SRAM keeps its contents).
  virtual void Reset() = 0;
  // Clock cycles the RTL has been simulated for.
  virtual uint64_t cycles() const = 0;
  // Bank A (chips a, R) and bank B (chips G, B), for tests.
  virtual SramBank& bank_a() = 0;
  virtual SramBank& bank_b() = 0;

  double clock_hz() const { return clock_hz_; }
  // The board's clock may change between transactions (timing studies).
  void set_clock_hz(double hz);
  sc_core::sc_time period() const { return period_; }

 protected:
  virtual void Transport(tlm::tlm_generic_payload& t,
                         sc_core::sc_time& delay) = 0;

 private:
  void BTransport(tlm::tlm_generic_payload& t, sc_core::sc_time& delay) {
    Transport(t, delay);
  }

  double clock_hz_;
  sc_core::sc_time period_;
};

// Widths of each organisation built into this binary (VRC_SC_WIDTHS).
std::vector<int> ScBuiltWidths();
// A board of `org` and width `bits` clocked at `clock_hz`, or nullptr when no
// model of that width is built. Only during elaboration (before sc_start).
std::unique_ptr<ScBoard> MakeScBoard(BoardOrg org, int bits,
                                     const std::string& name, double clock_hz);

}  // namespace vrc::sim

#endif  // VRC_SIM_SYSTEMC_SC_BOARD_H_
