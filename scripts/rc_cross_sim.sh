#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The ray-casting core (rtl/raycast/vrc_rc_top.sv with its SDRAM controller)
# under Icarus against Verilator, one frame bit for bit: RECORDER
# (tests/cross_sim/rc_xsim_record.cc) renders a 16^3 volume at an oblique
# view on the Verilated board and writes every bus access with the word
# the Verilated core answered; tests/cross_sim/vrc_rc_top_tb.sv replays them
# into the RTL of TREE under Icarus (VRC_ASSERT on: the SDRAM protocol
# checker and the core's assertions), with behavioural SDRAM and SRAM
# models, and compares every read and the clock count. CTest
# verif_rc_cross_sim; scripts/mutate.py (rc_top_xsim) runs it on a mutated
# TREE with the unmutated build's RECORDER.
# Usage: scripts/rc_cross_sim.sh RECORDER OUT_DIR [TREE]   (TREE: default this one)
set -euo pipefail
if [ $# -lt 2 ] || [ $# -gt 3 ]; then
  echo "usage: scripts/rc_cross_sim.sh RECORDER OUT_DIR [TREE]" >&2
  exit 2
fi
rec="$1"
out="$2"
tree="${3:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
for tool in iverilog vvp; do
  command -v "$tool" > /dev/null || { echo "rc cross-sim: $tool not found; run scripts/install-deps.sh (Debian package iverilog)" >&2; exit 2; }
done
[ -x "$rec" ] || { echo "rc cross-sim: $rec: no recorder (cmake --build BUILD --target rc_xsim_record)" >&2; exit 2; }
mkdir -p "$out"
# The recording depends only on the build's RTL: kept when it is newer than the recorder.
if [ ! -s "$out/vectors.txt" ] || [ "$rec" -nt "$out/vectors.txt" ]; then
  "$rec" "$out/vectors.txt.tmp" 12
  mv "$out/vectors.txt.tmp" "$out/vectors.txt"
fi
mapfile -t files < <(sed -e 's/[[:space:]]*$//' -e '/^\/\//d' -e '/^$/d' "$tree/rtl/raycast/vrc_rc_files.f" | sed "s|^|$tree/rtl/|")
iverilog -g2012 -DVRC_ASSERT -s vrc_rc_top_tb -o "$out/tb.vvp" "${files[@]}" \
  "$tree/tests/cross_sim/vrc_rc_top_tb.sv" > "$out/iverilog.log" 2>&1 || {
  grep -v -E 'sorry: (constant selects|Case unique)|cannot be synthesized' "$out/iverilog.log" >&2; exit 1; }
start=$(date +%s)
# A time limit, so that a replay stuck in zero simulated time (as Icarus 11
# was before vrc_rc_regs.sv lost its glitching always_comb blocks,
# docs/VERIFICATION.md) fails, not hangs; the frame takes some 15 s.
rc=0
timeout "${VRC_RC_XSIM_TIMEOUT:-1200}" vvp -n "$out/tb.vvp" +vectors="$out/vectors.txt" > "$out/vvp.log" 2>&1 || rc=$?
if [ "$rc" = 124 ]; then echo "rc cross-sim: TIMEOUT: Icarus did not finish in ${VRC_RC_XSIM_TIMEOUT:-1200} s" >&2; exit 1; fi
grep -E 'rc top|MISMATCH|ERROR|FATAL|Error' "$out/vvp.log" | head -20
echo "rc cross-sim: Icarus took $(( $(date +%s) - start )) s"
grep -q 'rc top agrees' "$out/vvp.log" && ! grep -qE 'MISMATCH|ERROR|FATAL|Error' "$out/vvp.log"
