// SPDX-License-Identifier: MIT
// An SdramChip answering a Verilated model's pins: any model with the SDRAM
// controller's pin names (rtl/raycast/vrc_rc_sdram.sv: sdram_*_o, sdram_dq_i)
// and a clk_i.
#ifndef VRC_SIM_SDRAM_SDRAM_PINS_H_
#define VRC_SIM_SDRAM_SDRAM_PINS_H_

#include "sim/sdram/sdram.h"

namespace vrc::sim {

// What DQ reads when neither side drives it: a pattern no test writes by
// chance, so a controller that samples at the wrong edge sees garbage.
inline constexpr uint16_t kSdramFloatingDq = 0x5a5a;

template <class Model>
SdramPins SdramPinsOf(const Model& m) {
  SdramPins p;
  p.cke = m.sdram_cke_o;
  p.cs_n = m.sdram_cs_no;
  p.ras_n = m.sdram_ras_no;
  p.cas_n = m.sdram_cas_no;
  p.we_n = m.sdram_we_no;
  p.ba = static_cast<uint8_t>(m.sdram_ba_o);
  p.a = static_cast<uint16_t>(m.sdram_a_o);
  p.dqm = static_cast<uint8_t>(m.sdram_dqm_o);
  p.dq = static_cast<uint16_t>(m.sdram_dq_o);
  p.dq_oe = m.sdram_dq_oe_o;
  return p;
}

// One clock: the controller and the chip both sample at the rising edge what
// the other drove before it (the controller's pins come from registers).
// Throws SdramViolation when the chip's checker sees a violation.
template <class Model>
void ClockWithSdram(Model& m, SdramChip& chip) {
  const SdramPins pins = SdramPinsOf(m);
  m.sdram_dq_i = chip.dq_oe() ? chip.dq() : kSdramFloatingDq;
  m.clk_i = 1;
  m.eval();
  chip.Clock(pins);
  m.clk_i = 0;
  m.eval();
}

}  // namespace vrc::sim

#endif  // VRC_SIM_SDRAM_SDRAM_PINS_H_
