#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The SDRAM controller (rtl/raycast/vrc_rc_sdram.sv) alone: `verilator
# --lint-only -Wall` at 133 MHz CL 2 and 143 MHz CL 3, with and without its
# assertions (and its protocol checker, vrc_rc_sdram_check.sv), and Yosys
# `synth` and `synth_ice40`, the checker `synth` alone. Any message fails.
# Usage: tests/raycast/sdram_lint.sh ROOT OUT_DIR
set -euo pipefail
root="$1"
out="$2"
mkdir -p "$out"
src="$root/rtl/raycast/vrc_rc_sdram_check.sv $root/rtl/raycast/vrc_rc_sdram.sv"
fail=0
for tool in verilator yosys; do
  command -v "$tool" > /dev/null || { echo "sdram_lint: $tool not found; run scripts/install-deps.sh" >&2; exit 2; }
done
i=0
for flags in "" "+define+VRC_ASSERT" "-GClkPeriodPs=7000 -GCasLatency=3 +define+VRC_ASSERT"; do
  i=$((i + 1))
  log="$out/verilator_$i.log"
  # shellcheck disable=SC2086
  if verilator --lint-only -Wall $flags --top-module vrc_rc_sdram $src > "$log" 2>&1 && [ ! -s "$log" ]; then
    echo "verilator -Wall $flags: clean"
  else
    echo "verilator -Wall $flags: FAILED"; cat "$log"; fail=1
  fi
done
# The controller, and its protocol checker alone (synthesizable too).
for job in vrc_rc_sdram:synth vrc_rc_sdram:synth_ice40 vrc_rc_sdram_check:synth; do
  top="${job%%:*}" flow="${job##*:}"
  log="$out/yosys_${top}_$flow.log"
  script="read_verilog -sv $src; hierarchy -check -top $top; proc;
          select -assert-none t:\$dlatch t:\$adlatch t:\$dlatchsr t:\$_DLATCH_* t:\$_DLATCHSR_*;
          $flow -top $top; check -assert; stat"
  if yosys -q -l "$log" -p "$script" > /dev/null 2>&1 &&
     ! grep 'Warning' "$log" | grep -qv '^ABC: Warning: The network is combinational'; then
    echo "yosys $top $flow: clean ($(awk '/Number of cells:/{n=$4} END{print n}' "$log") cells)"
  else
    echo "yosys $top $flow: FAILED ($log)"; grep -i 'warning\|error' "$log" | head -20; fail=1
  fi
done
exit "$fail"
