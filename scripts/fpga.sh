#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `make fpga`: the coprocessor on an iCE40 HX8K (Olimex iCE40HX8K-EVB, ct256)
# for each core and width: Yosys synth_ice40, nextpnr-ice40 with
# constraints/olimex_hx8k_evb.pcf, icepack. Writes $FPGA_OUT/report.json,
# $FPGA_OUT/summary.md and one bitstream a core; fails when a core misses
# its clock.
#
# Environment:
#   FPGA_OUT    output folder (build/fpga)
#   FPGA_SEEDS  nextpnr placement seeds to try, in order, for each core
#               until one meets its clock ("4 1 7 10 2 5"); the seed used is
#               in the report. Fixed, so results repeat; the interleaved
#               core's margin at 100 MHz depends on the seed (docs/FPGA.md).
#               FPGA_SEED=N tries N alone.
#   FPGA_CORES  the cores to build, KIND:B, KIND single, interleaved or
#               improved ("single:8 single:12 single:16 interleaved:8
#               interleaved:12 interleaved:16 improved:12 improved:16")
#               improved is vrc_imp_top (rtl/improved/) alone, its pins on
#               the FPGA's IOs as nextpnr places them (the board has one
#               SRAM, the improved core wants two banks): for its Fmax and
#               size, no bitstream to run.
#   FPGA_SINGLE_MHZ       clock of the single core, made by the PLL (30)
#   FPGA_INTERLEAVED_MHZ  clock of the interleaved core (100: the
#                         oscillator itself, no PLL)
#   FPGA_IMPROVED_MHZ     clock constraint of the improved core (30)
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
out=${FPGA_OUT:-$repo/build/fpga}
seeds=${FPGA_SEEDS:-${FPGA_SEED:-"4 1 7 10 2 5"}}
cores=${FPGA_CORES:-"single:8 single:12 single:16 interleaved:8 interleaved:12 interleaved:16 improved:12 improved:16"}
single_mhz=${FPGA_SINGLE_MHZ:-30}
il_mhz=${FPGA_INTERLEAVED_MHZ:-100}
imp_mhz=${FPGA_IMPROVED_MHZ:-30}
pcf=$repo/constraints/olimex_hx8k_evb.pcf
osc_mhz=100

for tool in yosys nextpnr-ice40 icepack icepll python3; do
  if ! command -v "$tool" > /dev/null; then
    echo "fpga: $tool not found; run scripts/install-deps.sh (yosys, nextpnr-ice40, fpga-icestorm, python3)" >&2
    exit 1
  fi
done

mkdir -p "$out"
srcs=()
while read -r f; do [ -n "$f" ] && srcs+=("$repo/rtl/$f"); done < "$repo/rtl/vrc_files.f"
while read -r f; do [ -n "$f" ] && srcs+=("$repo/rtl/il/$f"); done < "$repo/rtl/il/vrc_il_files.f"
srcs+=("$repo/rtl/fpga/vrc_fpga_spi.sv" "$repo/rtl/fpga/vrc_fpga_top.sv")
imp_srcs=()
while read -r f; do [ -n "$f" ] && imp_srcs+=("$repo/rtl/$f"); done < "$repo/rtl/improved/vrc_imp_files.f"

# PLL parameters for a clock of $1 MHz from the oscillator, as
# "-set PllDivr R -set PllDivf F -set PllDivq Q -set PllFilter L" (empty for
# the oscillator's own frequency); the achieved frequency in $pll_mhz.
pll_params() {
  local mhz=$1
  pll_mhz=$mhz
  if [ "$mhz" = "$osc_mhz" ]; then
    pll_args=""
    return
  fi
  local log
  log=$(icepll -i "$osc_mhz" -o "$mhz")
  local r f q l
  r=$(awk '/^DIVR:/ {print $2}' <<< "$log")
  f=$(awk '/^DIVF:/ {print $2}' <<< "$log")
  q=$(awk '/^DIVQ:/ {print $2}' <<< "$log")
  l=$(awk '/^FILTER_RANGE:/ {print $2}' <<< "$log")
  pll_mhz=$(awk '/^Achieved output frequency:/ {print $4}' <<< "$log")
  if [ -z "$r" ] || [ -z "$f" ] || [ -z "$q" ] || [ -z "$l" ]; then
    echo "fpga: icepll cannot make $mhz MHz from $osc_mhz MHz" >&2
    exit 1
  fi
  pll_args="-set PllDivr $r -set PllDivf $f -set PllDivq $q -set PllFilter $l"
}

entries=()
failed=0
for core in $cores; do
  kind=${core%%:*}
  bits=${core##*:}
  case $kind in
    single) il=0; mhz=$single_mhz ;;
    interleaved) il=1; mhz=$il_mhz ;;
    improved) il=0; mhz=$imp_mhz ;;
    *) echo "fpga: unknown core kind '$kind' in FPGA_CORES (single, interleaved or improved)" >&2; exit 1 ;;
  esac
  if ! [[ $bits =~ ^[0-9]+$ ]] || [ "$bits" -lt 8 ] || [ "$bits" -gt 16 ]; then
    echo "fpga: bits '$bits' in FPGA_CORES outside 8..16" >&2
    exit 1
  fi
  name=${kind}_b${bits}
  dir=$out/$name
  mkdir -p "$dir"
  if [ "$kind" = improved ]; then
    read_top="read_verilog -sv ${imp_srcs[*]}; chparam -set AccWidth $bits vrc_imp_top"
    top=vrc_imp_top
    pnr_args=(--freq "$mhz")
    pll_mhz=$mhz
  else
    pll_params "$mhz"
    read_top="read_verilog -sv ${srcs[*]};
      chparam -set AccWidth $bits -set Interleaved $il $pll_args vrc_fpga_top"
    top=vrc_fpga_top
    pnr_args=(--pcf "$pcf")
  fi
  echo "fpga: $name: synth_ice40 ..." >&2
  nice -n 10 yosys -l "$dir/yosys.log" -q -p "$read_top;
    synth_ice40 -top $top -json $dir/$name.json;
    tee -q -o $dir/stat.txt stat;
    select -assert-none t:\$dlatch t:\$_DLATCH_*_ t:SB_LATCH*" > /dev/null \
    || { echo "fpga: $name: yosys failed, see $dir/yosys.log" >&2; exit 1; }
  for seed in $seeds; do
  echo "fpga: $name: nextpnr-ice40 --hx8k --package ct256 --seed $seed ..." >&2
  nice -n 10 nextpnr-ice40 --hx8k --package ct256 "${pnr_args[@]}" --json "$dir/$name.json" \
    --seed "$seed" --timing-allow-fail --report "$dir/nextpnr.json" --asc "$dir/$name.asc" \
    -l "$dir/nextpnr.log" -q \
    || { echo "fpga: $name: nextpnr failed, see $dir/nextpnr.log" >&2; exit 1; }
  entry=$(python3 - "$dir" "$name" "$kind" "$bits" "$pll_mhz" "$seed" <<'EOF'
import json, re, sys
d, name, kind, bits, clock, seed = sys.argv[1:]
stat = open(f"{d}/stat.txt").read()
def count(pattern):
    return sum(int(n) for n in re.findall(r"^\s+" + pattern + r"\s+(\d+)\s*$", stat, re.M))
cells = int(re.findall(r"Number of cells:\s+(\d+)", stat)[-1])
rep = json.load(open(f"{d}/nextpnr.json"))
# The core's clock: the slowest constrained clock in the design.
clocks = [(v["achieved"], v["constraint"], k) for k, v in rep["fmax"].items()]
achieved, target, net = min(clocks)
util = rep["utilization"]
print(json.dumps({
    "name": name, "core": kind, "bits": int(bits),
    "luts": count(r"SB_LUT4"), "ffs": count(r"SB_DFF\w*"), "cells": cells,
    "carries": count(r"SB_CARRY"), "brams": count(r"SB_RAM40_4K\w*"),
    "logic_cells": util["ICESTORM_LC"]["used"],
    "fmax_mhz": round(achieved, 2), "target_mhz": round(target, 2),
    "timing_met": achieved >= target, "clock_net": net, "seed": int(seed),
    "bitstream": f"{d}/{name}.bin"}))
EOF
)
  met=$(python3 -c 'import json,sys; print(int(json.loads(sys.argv[1])["timing_met"]))' "$entry")
  echo "fpga: $name: $entry" >&2
  [ "$met" = 1 ] && break
  echo "fpga: $name: seed $seed misses the clock; next seed" >&2
  done
  icepack "$dir/$name.asc" "$dir/$name.bin"
  entries+=("$entry")
  if [ "$met" != 1 ]; then failed=1; fi
done

python3 - "$out" "$seeds" "${entries[@]}" <<'EOF'
import json, os, sys
out, seeds, *entries = sys.argv[1:]
cores = [json.loads(e) for e in entries]
def atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
atomic(f"{out}/report.json", json.dumps({"device": "iCE40HX8K-CT256",
       "board": "Olimex iCE40HX8K-EVB", "seeds_tried_in_order": [int(x) for x in seeds.split()],
       "cores": cores},
       indent=2) + "\n")
lines = ["# vrc on the iCE40 HX8K", "",
         f"`make fpga` (scripts/fpga.sh): Yosys synth_ice40, nextpnr-ice40 --hx8k "
         f"--package ct256 (seeds tried in order: {seeds}), constraints/olimex_hx8k_evb.pcf.", "",
         "| core | B | LUT4 | flip-flops | cells | logic cells | BRAM | Fmax (MHz) | clock (MHz) | met | seed |",
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
for c in cores:
    lines.append(f"| {c['core']} | {c['bits']} | {c['luts']} | {c['ffs']} | {c['cells']} | "
                 f"{c['logic_cells']} | {c['brams']} | {c['fmax_mhz']:.2f} | "
                 f"{c['target_mhz']:.2f} | {'yes' if c['timing_met'] else '**NO**'} | {c['seed']} |")
atomic(f"{out}/summary.md", "\n".join(lines) + "\n")
print("\n".join(lines))
EOF
if [ "$failed" != 0 ]; then
  echo "fpga: timing not met for at least one core (see $out/summary.md)" >&2
  exit 1
fi
