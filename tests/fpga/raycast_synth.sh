#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The ray-casting pipeline's FPGA build (docs/FPGA.md "The ray-casting
# pipeline"), as CTest runs it.
#
#   raycast_synth.sh lint REPO VERILATOR
#     verilator --lint-only -Wall of rtl/fpga/vrc_rc_fpga_pipe.sv at B = 8,
#     12, 16, whole and each half (Part 0, 1, 2): any message but
#     Verilator's own report fails.
#   raycast_synth.sh synth REPO WORK
#     scripts/fpga_raycast.sh, the whole pipeline for the UP5K at B = 12, synthesis and packing
#     only (no placement), then checks its report: no latch, no Yosys
#     warning, and every block still there after Yosys (the outputs make all
#     of it observable): the 8 SB_MAC16 of the DSP budget (4 compositing
#     multipliers, 4 interpolator lerps), the map table's 4 SPRAM, the
#     cache's 24 and the occupancy map's 1 block RAM, all 39 IOs; and the
#     report's fit verdict agrees with its utilisation.
set -euo pipefail
mode=$1
repo=$2

if [ "$mode" = lint ]; then
  verilator=$3
  srcs=("$repo/rtl/vrc.vlt" "$repo/rtl/fpga/vrc_rc_fpga.vlt")
  while read -r f; do [ -n "$f" ] && srcs+=("$repo/rtl/$f"); done < "$repo/rtl/vrc_files.f"
  for f in raycast/vrc_rc_raygen raycast/vrc_rc_lerp raycast/vrc_rc_interp raycast/vrc_rc_cache_ram \
           raycast/vrc_rc_cache_occ raycast/vrc_rc_cache raycast/vrc_rc_sdram fpga/vrc_fpga_spi \
           fpga/vrc_rc_fpga_table fpga/vrc_rc_fpga_pipe; do
    srcs+=("$repo/rtl/$f.sv")
  done
  failed=0
  for part in 0 1 2; do
    for b in 8 12 16; do
      out=$("$verilator" --lint-only -Wall -GAccWidth="$b" -GPart="$part" --top-module vrc_rc_fpga_pipe \
            "${srcs[@]}" 2>&1 | grep -v -e '^- V e r i l a t i o n   R e p o r t' -e '^- Verilator: ' || true)
      if [ -n "$out" ]; then
        echo "lint vrc_rc_fpga_pipe Part=$part B=$b: FAILED"
        echo "$out"
        failed=1
      else
        echo "lint vrc_rc_fpga_pipe Part=$part B=$b: clean"
      fi
    done
  done
  # 8-bit voxels (FPGA_RC_VOXBITS=8): the value is narrower than the table's index.
  out=$("$verilator" --lint-only -Wall -GAccWidth=12 -GVoxWidth=8 -GPart=1 --top-module vrc_rc_fpga_pipe \
        "${srcs[@]}" 2>&1 | grep -v -e '^- V e r i l a t i o n   R e p o r t' -e '^- Verilator: ' || true)
  if [ -n "$out" ]; then echo "lint VoxWidth=8: FAILED"; echo "$out"; failed=1; else echo "lint VoxWidth=8: clean"; fi
  exit $failed
fi

[ "$mode" = synth ] || { echo "raycast_synth: mode '$mode' is neither lint nor synth" >&2; exit 2; }
work=$3
rm -rf "$work"
mkdir -p "$work"
FPGA_OUT=$work FPGA_RC_DESIGNS=whole FPGA_RC_PARTS=up5k FPGA_RC_WIDTHS=12 FPGA_RC_PACK_ONLY=1 \
  bash "$repo/scripts/fpga_raycast.sh" > "$work/run.log" 2>&1 \
  || { tail -30 "$work/run.log"; echo "raycast_synth: scripts/fpga_raycast.sh failed" >&2; exit 1; }
cat "$work/raycast/summary.md"
python3 - "$work/raycast/report.json" "$work/raycast/whole_up5k_b12/yosys.log" <<'EOF'
import json, re, sys
report, log = sys.argv[1:]
b = json.load(open(report))["builds"]
errors = []
if len(b) != 1 or b[0]["design"] != "whole" or b[0]["part"] != "up5k" or b[0]["bits"] != 12:
    sys.exit(f"raycast_synth: expected one UP5K build at B = 12 in {report}")
e = b[0]
warnings = [l for l in open(log) if re.match(r"^Warning", l)]
if warnings:
    errors.append(f"{len(warnings)} Yosys warnings, the first: {warnings[0].strip()}")
if re.search(r"Latch inferred", open(log).read()) or e["latches"]:
    errors.append("a latch")
expect = {"mac16": 8, "sprams": 4, "brams": 25}
for k, v in expect.items():
    if e[k] != v:
        errors.append(f"{k} = {e[k]}, expected {v}")
u = e["utilisation"]
if u["SB_IO"][0] != 39:
    errors.append(f"{u['SB_IO'][0]} IOs used, expected all 39 ports")
if e["ffs"] < 2000 or e["luts"] < 3000:
    errors.append(f"only {e['luts']} LUT4 and {e['ffs']} flip-flops: part of the pipeline was removed")
over = {k for k, (used, avail) in u.items() if used > avail}
if e["fits"] != (not over) or set(e["over"]) != over:
    errors.append(f"fit verdict {e['fits']} / {e['over']} disagrees with the utilisation {u}")
for k in ("ICESTORM_DSP", "ICESTORM_RAM", "ICESTORM_SPRAM"):
    if u[k][0] > u[k][1]:
        errors.append(f"{k} {u[k][0]} of {u[k][1]}: the budget does not fit")
if errors:
    sys.exit("raycast_synth: " + "; ".join(errors))
print(f"raycast_synth: UP5K B=12: {e['luts']} LUT4, {e['ffs']} flip-flops, {e['mac16']} SB_MAC16, "
      f"{e['brams']} SB_RAM40_4K, {e['sprams']} SPRAM, logic cells {u['ICESTORM_LC'][0]} of "
      f"{u['ICESTORM_LC'][1]}, fits: {e['fits']}")
EOF
