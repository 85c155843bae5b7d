#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The SDRAM controller under Icarus: rc_sdram_vectors (the Verilated
# controller against the chip model and its checker) writes every clock's
# inputs and outputs, and tests/raycast/vrc_rc_sdram_tb.sv replays them into
# the same RTL under Icarus, assertions on, comparing every output.
# Usage: tests/raycast/sdram_cross_sim.sh ROOT VECTORS_BIN OUT_DIR [REQUESTS]
# Env:   VRC_SEED  the traffic's seed (default: fresh, printed)
set -euo pipefail
root="$1"
gen="$2"
out="$3"
requests="${4:-3000}"
for tool in iverilog vvp; do
  command -v "$tool" > /dev/null || { echo "sdram cross-sim: $tool not found; run scripts/install-deps.sh (Debian package iverilog)" >&2; exit 2; }
done
mkdir -p "$out"
"$gen" "$out/vectors.txt" "$requests"
iverilog -g2012 -DVRC_ASSERT -s vrc_rc_sdram_tb -o "$out/tb.vvp" \
  "$root/rtl/raycast/vrc_rc_sdram_check.sv" "$root/rtl/raycast/vrc_rc_sdram.sv" \
  "$root/tests/raycast/vrc_rc_sdram_tb.sv" 2> "$out/iverilog.log" || {
  cat "$out/iverilog.log" >&2; exit 1; }
vvp -n "$out/tb.vvp" +vectors="$out/vectors.txt" | tee "$out/vvp.log"
grep -q 'sdram controller agrees' "$out/vvp.log" && ! grep -qE 'MISMATCH|ERROR' "$out/vvp.log"
