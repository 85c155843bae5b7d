#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The SDRAM protocol checker (rtl/raycast/vrc_rc_sdram_check.sv) under Icarus:
# every rule fires alone and a legal sequence raises none
# (vrc_rc_sdram_check_tb), then the controller under seeded random requests
# with only the RTL checker on its pins (vrc_rc_sdram_traffic_tb).
# Usage: tests/raycast/sdram_check.sh ROOT OUT_DIR [CLOCKS]
# Env:   VRC_SEED  the traffic's seed (default: fresh, printed)
set -euo pipefail
root="$1"
out="$2"
clocks="${3:-40000}"
for tool in iverilog vvp; do
  command -v "$tool" > /dev/null || { echo "sdram check: $tool not found; run scripts/install-deps.sh (Debian package iverilog)" >&2; exit 2; }
done
mkdir -p "$out"
seed="${VRC_SEED:-$(( $(date +%s) % 100000 + 1 ))}"
rc="$root/rtl/raycast"
tb="$root/tests/raycast/vrc_rc_sdram_check_tb.sv"
fail=0
for top in vrc_rc_sdram_check_tb vrc_rc_sdram_traffic_tb; do
  iverilog -g2012 -DVRC_ASSERT -s "$top" -o "$out/$top.vvp" "$rc/vrc_rc_sdram_check.sv" \
    "$rc/vrc_rc_sdram.sv" "$tb" 2> "$out/$top.iverilog.log" || { cat "$out/$top.iverilog.log" >&2; exit 1; }
  vvp -n "$out/$top.vvp" +seed="$seed" +cycles="$clocks" > "$out/$top.log" 2>&1 || true
  # The self-test breaks each rule on purpose: its $error lines are expected
  # (each case checks which rule fired); in the traffic run any is a failure.
  bad='MISMATCH'
  [ "$top" = vrc_rc_sdram_traffic_tb ] && bad='MISMATCH|ERROR'
  grep -E "case|^sdram|$bad" "$out/$top.log" | head -40
  if grep -qE "$bad" "$out/$top.log" ||
     ! grep -qE 'every rule fires alone|checker saw no violation' "$out/$top.log"; then
    fail=1
  fi
done
[ "$fail" = 0 ] || { echo "sdram check: FAILED (VRC_SEED=$seed replays; logs in $out)" >&2; exit 1; }
