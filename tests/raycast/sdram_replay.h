// SPDX-License-Identifier: MIT
// Replays the SDRAM controller model's commands (sim/sdram/sdram_ctrl_model.h)
// into the chip model, whose checker throws on any violation.
#ifndef VRC_TESTS_RAYCAST_SDRAM_REPLAY_H_
#define VRC_TESTS_RAYCAST_SDRAM_REPLAY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "sim/sdram/sdram.h"
#include "sim/sdram/sdram_ctrl_model.h"

namespace vrc::test {

// The model's commands on the chip's pins, after the datasheet's power-up:
// command edge e reaches the chip at edge `origin + 1 + e`, origin the edge
// of the LOAD MODE REGISTER. A write drives DQ for its 8 beats. Returns the
// checker's message, or "" when it saw no violation.
inline std::string Replay(const sim::SdramTiming& timing, int cl,
                          const std::vector<sim::SdramCommand>& log, int64_t end) {
  sim::SdramChip chip(timing);
  const sim::SdramCycles& c = chip.cycles();
  auto cmd = [](bool ras_n, bool cas_n, bool we_n, int ba, int a) {
    sim::SdramPins p;
    p.cs_n = false;
    p.ras_n = ras_n;
    p.cas_n = cas_n;
    p.we_n = we_n;
    p.ba = static_cast<uint8_t>(ba);
    p.a = static_cast<uint16_t>(a);
    p.dqm = 0;
    return p;
  };
  const int64_t pre_all = c.power_up, ref1 = pre_all + c.trp, ref2 = ref1 + c.trfc;
  const int64_t origin = ref2 + c.trfc;
  const int mode = (cl << 4) | 3;  // burst of 8, sequential, CAS latency cl
  size_t next = 0;
  int write_beats = 0;
  try {
    for (int64_t e = 0; e <= origin + 1 + end; ++e) {
      sim::SdramPins p;
      p.dqm = 0;
      if (e == pre_all) p = cmd(false, true, false, 0, 1024);
      if (e == ref1 || e == ref2) p = cmd(false, false, true, 0, 0);
      if (e == origin) p = cmd(false, false, false, 0, mode);
      if (next < log.size() && origin + 1 + log[next].edge == e) {
        const sim::SdramCommand& k = log[next++];
        if (next < log.size() && log[next].edge <= k.edge) return "two commands at one edge";
        switch (k.kind) {
          case sim::SdramCommand::kActive: p = cmd(false, true, true, k.bank, k.row); break;
          case sim::SdramCommand::kRead: p = cmd(true, false, true, k.bank, k.col); break;
          case sim::SdramCommand::kWrite:
            p = cmd(true, false, false, k.bank, k.col);
            write_beats = 8;
            break;
          case sim::SdramCommand::kPrecharge: p = cmd(false, true, false, k.bank, 0); break;
          case sim::SdramCommand::kPrechargeAll: p = cmd(false, true, false, 0, 1024); break;
          case sim::SdramCommand::kRefresh: p = cmd(false, false, true, 0, 0); break;
        }
      }
      if (write_beats > 0) {
        p.dq_oe = true;
        p.dq = static_cast<uint16_t>(e);
        --write_beats;
      }
      chip.Clock(p);
    }
  } catch (const sim::SdramViolation& v) {
    return v.what();
  }
  if (next != log.size()) return "commands left over";
  if (chip.stats().refreshes <= 2) return "no refresh after the power-up";
  return "";
}

}  // namespace vrc::test

#endif  // VRC_TESTS_RAYCAST_SDRAM_REPLAY_H_
