// SPDX-License-Identifier: MIT
#include "sim/systemc/sc_board.h"

#include <cmath>
#include <stdexcept>

namespace vrc::sim {

const char* BoardOrgName(BoardOrg org) {
  switch (org) {
    case BoardOrg::kPaper: return "paper";
    case BoardOrg::kImproved: return "improved";
    default: return "raycast";
  }
}

ScBoard::ScBoard(const sc_core::sc_module_name& name, double clock_hz)
    : sc_core::sc_module(name), pci("pci") {
  pci.register_b_transport(this, &ScBoard::BTransport);
  set_clock_hz(clock_hz);
}

void ScBoard::set_clock_hz(double hz) {
  if (!(hz >= 1e3 && hz <= 1e10)) {
    throw std::invalid_argument("board clock " + std::to_string(hz) +
                                " Hz: must be 1 kHz .. 10 GHz");
  }
  clock_hz_ = hz;
  const double res = sc_core::sc_get_time_resolution().to_seconds();
  period_ = sc_core::sc_time::from_value(
      static_cast<uint64_t>(std::llround(1.0 / hz / res)));
}

}  // namespace vrc::sim

// libsystemc's own main() refers to sc_main; vrc and its tests bring their
// own main(), so this one is never called. Weak, so that a program with a
// real sc_main takes precedence.
__attribute__((weak)) int sc_main(int, char**) { return 1; }
