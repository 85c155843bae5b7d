#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `make fpga-raycast` (and the last step of `make fpga`): one pipeline of the
# ray-casting core (rtl/fpga/vrc_rc_fpga_pipe.sv: ray generator, occupancy
# map, voxel cache, SDRAM controller, interpolator, map table, compositing)
# on an iCE40. First the UltraPlus UP5K (SG48, its DSPs and SPRAM:
# rtl/fpga/vrc_rc_fpga_up5k.sv, constraints/up5k_sg48_sdram.pcf); when it
# does not fit, the HX8K (CT256, the largest iCE40, no DSP or SPRAM: the
# pipeline alone, its IOs where nextpnr places them, a 256-entry map
# table). Each part: Yosys synth_ice40, nextpnr-ice40 --pack-only for the
# utilisation; if every resource fits, place and route at each seed and
# report Fmax per seed. When the whole pipeline fits no part, its two halves
# are built the same way for their Fmax (vrc_rc_fpga_pipe's Part): the back
# end (host-written beats -> cache, SDRAM, interpolator, table,
# compositing) and the front end (ray generator and occupancy map).
# Docs: docs/FPGA.md "The ray-casting pipeline".
#
# Writes $FPGA_OUT/raycast/report.json and summary.md. Exits 1 when a tool
# fails, or when a part that fits misses the clock at every seed; a design
# that fits no iCE40 is a result (the report says by how much), not an error.
#
# Environment:
#   FPGA_OUT         output folder (build/fpga); this script writes its raycast/
#   FPGA_RC_WIDTHS   accumulator widths B ("12")
#   FPGA_RC_SEEDS    nextpnr seeds, each one placed and timed ("1"; docs/FPGA.md
#                    quotes "1 2 3")
#   FPGA_RC_DESIGNS  what to build: whole, back, front ("whole", and back
#                    and front when the whole fits no part)
#   FPGA_RC_PARTS    parts to try in order, up5k and/or hx8k ("up5k hx8k");
#                    a later part is built only when the earlier ones do not fit
#   FPGA_RC_VOXBITS  the interpolated bits of each voxel, VoxWidth (16; 8 is
#                    the 1998 board's data and halves the interpolator)
#   FPGA_RC_MHZ      the clock constraint (24: the UP5K's 48 MHz oscillator / 2)
#   FPGA_RC_PACK_ONLY 1: synthesis and packing only, no placement (the CTest)
#   FPGA_RC_GRADIENT 1: also synthesise vrc_rc_gradient alone for the UP5K
#                    (Yosys only; it is not in the pipeline) (0)
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
out=${FPGA_OUT:-$repo/build/fpga}/raycast
widths=${FPGA_RC_WIDTHS:-12}
seeds=${FPGA_RC_SEEDS:-1}
parts=${FPGA_RC_PARTS:-"up5k hx8k"}
designs=${FPGA_RC_DESIGNS:-}
mhz=${FPGA_RC_MHZ:-24}
voxbits=${FPGA_RC_VOXBITS:-16}
export FPGA_RC_VOXBITS=$voxbits
gradient=${FPGA_RC_GRADIENT:-0}
pack_only=${FPGA_RC_PACK_ONLY:-0}

for tool in yosys nextpnr-ice40 python3; do
  if ! command -v "$tool" > /dev/null; then
    echo "fpga-raycast: $tool not found; run scripts/install-deps.sh (yosys, nextpnr-ice40, python3)" >&2
    exit 1
  fi
done
for b in $widths; do
  if ! [[ $b =~ ^[0-9]+$ ]] || [ "$b" -lt 8 ] || [ "$b" -gt 16 ]; then
    echo "fpga-raycast: FPGA_RC_WIDTHS: width '$b' outside 8..16" >&2
    exit 2
  fi
done
if ! [[ $voxbits =~ ^[0-9]+$ ]] || [ "$voxbits" -lt 8 ] || [ "$voxbits" -gt 16 ]; then
  echo "fpga-raycast: FPGA_RC_VOXBITS: '$voxbits' outside 8..16" >&2
  exit 2
fi
for s in $seeds; do
  [[ $s =~ ^[0-9]+$ ]] || { echo "fpga-raycast: FPGA_RC_SEEDS: seed '$s' is not a number" >&2; exit 2; }
done
for d in $designs; do
  case $d in whole|back|front) ;; *) echo "fpga-raycast: FPGA_RC_DESIGNS: unknown design '$d' (whole, back, front)" >&2; exit 2 ;; esac
done
for p in $parts; do
  case $p in up5k|hx8k) ;; *) echo "fpga-raycast: FPGA_RC_PARTS: unknown part '$p' (up5k, hx8k)" >&2; exit 2 ;; esac
done

mkdir -p "$out"
srcs=()
while read -r f; do [ -n "$f" ] && srcs+=("$repo/rtl/$f"); done < "$repo/rtl/vrc_files.f"
srcs+=("$repo/rtl/raycast/vrc_rc_raygen.sv" "$repo/rtl/raycast/vrc_rc_lerp.sv"
       "$repo/rtl/raycast/vrc_rc_interp.sv" "$repo/rtl/raycast/vrc_rc_cache_ram.sv"
       "$repo/rtl/raycast/vrc_rc_cache_occ.sv" "$repo/rtl/raycast/vrc_rc_cache.sv"
       "$repo/rtl/raycast/vrc_rc_sdram.sv" "$repo/rtl/fpga/vrc_fpga_spi.sv"
       "$repo/rtl/fpga/vrc_rc_fpga_table.sv" "$repo/rtl/fpga/vrc_rc_fpga_pipe.sv"
       "$repo/rtl/fpga/vrc_rc_fpga_up5k.sv")

# One JSON object a build, on stdout; logs in $dir.
build() {
  local design=$1 part=$2 bits=$3 name=${1}_${2}_b${3} pnum
  [ "$voxbits" = 16 ] || name+=_v$voxbits
  case $design in whole) pnum=0 ;; back) pnum=1 ;; front) pnum=2 ;; esac
  local dir=$out/$name top synth chparams pnr_args
  mkdir -p "$dir"
  if [ "$part" = up5k ]; then
    top=vrc_rc_fpga_up5k
    # The UP5K's 8 SB_MAC16 take the compositing's four B x 8 multipliers
    # and the interpolator's four x lerps (8 x 17), one each: synth_ice40's
    # own DSP mapping (-dsp) is run here on those alone, the other
    # multipliers (the generator's three 20 x 18, the interpolator's y and z
    # lerps, the cache's address products) are left to LUTs.
    local dsp="-D DSP_A_MAXWIDTH=16 -D DSP_B_MAXWIDTH=16 -D DSP_A_MINWIDTH=2 -D DSP_B_MINWIDTH=2"
    dsp+=" -D DSP_Y_MINWIDTH=11 -D DSP_NAME=\$__MUL16X16"
    synth="synth_ice40 -spram -top $top -run begin:coarse; opt -fast; wreduce; opt_clean;
      techmap -map +/mul2dsp.v -map +/ice40/dsp_map.v $dsp t:\$mul c:*u_datapath.* c:*g_x* %u %i;
      select a:mul2dsp; setattr -unset mul2dsp; opt_expr -fine; wreduce; select -clear;
      ice40_dsp t:\$mul %n; chtype -set \$mul t:\$__soft_mul;
      synth_ice40 -spram -top $top -run coarse: -json $dir/$name.json"
    chparams="-set AccWidth $bits -set VoxWidth $voxbits -set Part $pnum"
    pnr_args=(--up5k --package sg48 --pcf "$repo/constraints/up5k_sg48_sdram.pcf")
  else
    top=vrc_rc_fpga_pipe
    synth="synth_ice40 -top $top -json $dir/$name.json"
    chparams="-set AccWidth $bits -set VoxWidth $voxbits -set TableBits 8 -set Part $pnum"
    pnr_args=(--hx8k --package ct256)
  fi
  echo "fpga-raycast: $name: synth_ice40 ..." >&2
  nice -n 10 yosys -l "$dir/yosys.log" -q -p "read_verilog -sv ${srcs[*]};
    chparam $chparams $top; $synth;
    tee -q -o $dir/stat.txt stat;
    select -assert-none t:\$dlatch t:\$_DLATCH_*_ t:SB_LATCH*" > /dev/null \
    || { echo "fpga-raycast: $name: yosys failed, see $dir/yosys.log" >&2; return 1; }
  echo "fpga-raycast: $name: nextpnr-ice40 --pack-only ..." >&2
  nice -n 10 nextpnr-ice40 "${pnr_args[@]}" --freq "$mhz" --json "$dir/$name.json" --pack-only \
    -l "$dir/pack.log" -q \
    || { echo "fpga-raycast: $name: nextpnr --pack-only failed, see $dir/pack.log" >&2; return 1; }
  local fits
  fits=$(python3 "$repo/scripts/fpga_raycast_report.py" fits "$dir/pack.log")
  local results=()
  if [ "$fits" = yes ] && [ "$pack_only" != 1 ]; then
    for seed in $seeds; do
      echo "fpga-raycast: $name: nextpnr-ice40 --seed $seed ..." >&2
      nice -n 10 nextpnr-ice40 "${pnr_args[@]}" --freq "$mhz" --json "$dir/$name.json" \
        --seed "$seed" --timing-allow-fail --report "$dir/nextpnr_s$seed.json" \
        --asc "$dir/${name}_s$seed.asc" -l "$dir/nextpnr_s$seed.log" -q \
        || { echo "fpga-raycast: $name: nextpnr failed, see $dir/nextpnr_s$seed.log" >&2; return 1; }
      results+=("$seed=$dir/nextpnr_s$seed.json")
    done
  fi
  python3 "$repo/scripts/fpga_raycast_report.py" entry "$design" "$part" "$bits" "$top" "$mhz" \
    "$dir/stat.txt" "$dir/pack.log" "${results[@]}"
}

entries=()
failed=0
# Builds $1 at width $2 on the first part that fits; fits_any says whether one did.
build_first_fit() {
  local design=$1 bits=$2 part entry fit
  fits_any=0
  for part in $parts; do
    entry=$(build "$design" "$part" "$bits") || exit 1
    echo "fpga-raycast: ${design}_${part}_b$bits: $entry" >&2
    entries+=("$entry")
    fit=$(python3 -c 'import json,sys; e=json.loads(sys.argv[1]); print(int(e["fits"]), int(e.get("timing_met", True)))' "$entry")
    if [ "${fit% *}" = 1 ]; then
      [ "${fit#* }" = 1 ] || failed=1
      fits_any=1
      return
    fi
  done
}
for bits in $widths; do
  if [ -n "$designs" ]; then
    for design in $designs; do build_first_fit "$design" "$bits"; done
  else
    build_first_fit whole "$bits"
    if [ "$fits_any" = 0 ]; then
      build_first_fit back "$bits"
      build_first_fit front "$bits"
    fi
  fi
done

if [ "$gradient" = 1 ]; then
  dir=$out/gradient
  mkdir -p "$dir"
  echo "fpga-raycast: gradient: synth_ice40 -dsp (vrc_rc_gradient alone, 16-bit) ..." >&2
  nice -n 10 yosys -l "$dir/yosys.log" -q -p "read_verilog -sv $(grep -v '^//' "$repo/rtl/raycast/vrc_rc_front.f" | sed "s|^|$repo/rtl/|" | tr '\n' ' ');
    synth_ice40 -dsp -top vrc_rc_gradient; tee -q -o $dir/stat.txt stat" > /dev/null \
    || { echo "fpga-raycast: gradient: yosys failed, see $dir/yosys.log" >&2; exit 1; }
  entries+=("$(python3 "$repo/scripts/fpga_raycast_report.py" gradient "$dir/stat.txt")")
fi

python3 "$repo/scripts/fpga_raycast_report.py" summary "$out" "$seeds" "$mhz" "${entries[@]}"
if [ "$failed" != 0 ]; then
  echo "fpga-raycast: a part that fits missed $mhz MHz at every seed (see $out/summary.md)" >&2
  exit 1
fi
