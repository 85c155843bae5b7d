#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make cross-sim: the RTL under a second simulator. For each width, the C++
# contract model writes seeded random vectors (tests/cross_sim/gen_vectors.cc)
# and Icarus Verilog replays them twice: into the whole coprocessor over its
# bus with an SRAM model (tests/cross_sim/vrc_top_tb.sv), and straight into
# the datapath (vrc_datapath_tb.sv). Both compare after every sample and stop
# at the first mismatch, naming its sample index. The RTL's VRC_ASSERT
# assertions are compiled in.
#
# The ray-interleaved core (rtl/il/) gets the same: gen_vectors --slots 16
# writes groups of rays interleaved over the 16 ray slots, replayed into
# vrc_top_il over its bus (tests/cross_sim/vrc_top_il_tb.sv: per-slot voxel
# pages, slot clears, every read-back path) and straight into
# vrc_datapath_il (vrc_datapath_il_tb.sv); both check every sample as it is
# written back into the register file.
#
# Usage: scripts/cross_sim.sh [--quick] GEN_VECTORS OUT_DIR
# Env:   VRC_XSIM_WIDTHS  widths   (default 8 .. 16; quick: 8 12 16)
#        VRC_XSIM_RAYS    rays per width (default 400; quick: 150)
#        VRC_XSIM_CORES   cores (default "single interleaved")
#        VRC_SEED         the vectors' seed (default: the time; printed)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=0
if [ "${1:-}" = --quick ]; then quick=1; shift; fi
if [ $# -ne 2 ]; then
  echo "usage: scripts/cross_sim.sh [--quick] GEN_VECTORS OUT_DIR" >&2
  exit 2
fi
gen="$1"
out="$2"
mkdir -p "$out"
if [ "$quick" = 1 ]; then
  widths="${VRC_XSIM_WIDTHS:-8 12 16}"
  rays="${VRC_XSIM_RAYS:-150}"
else
  widths="${VRC_XSIM_WIDTHS:-8 9 10 11 12 13 14 15 16}"
  rays="${VRC_XSIM_RAYS:-400}"
fi
seed="${VRC_SEED:-$(date +%s)}"
cores="${VRC_XSIM_CORES:-single interleaved}"
il_slots=16  # vrc_top_il's default SlotBits = 4

for tool in iverilog vvp; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "cross-sim: $tool not found; run scripts/install-deps.sh (Debian package iverilog)" >&2
    exit 2
  fi
done
if [ ! -x "$gen" ]; then
  echo "cross-sim: $gen: no vector generator (cmake --build BUILD --target gen_vectors)" >&2
  exit 2
fi

rtl="$root/rtl"
mapfile -t top_files < <(sed -e 's/[[:space:]]*$//' -e '/^$/d' "$rtl/vrc_files.f" | sed "s|^|$rtl/|")
# (The register map package, ONE, first: rtl/vrc_files.f names it first too.)
dp_files=("$rtl/vrc_pkg.sv" "$rtl/vrc_opacity_acc.sv" "$rtl/vrc_color_acc.sv" "$rtl/vrc_datapath.sv")
mapfile -t il_files < <(sed -e 's/[[:space:]]*$//' -e '/^$/d' "$rtl/il/vrc_il_files.f" | sed "s|^|$rtl/il/|")
top_il_files=("${top_files[@]}" "${il_files[@]}")
dp_il_files=("$rtl/vrc_pkg.sv" "$rtl/il/vrc_il_mul.sv" "$rtl/il/vrc_datapath_il.sv")

echo "cross-sim: seed $seed (replay with VRC_SEED=$seed), widths $widths"
failures=0
summary=()
total=0

# The contract's anchor table checked by a testbench of its own (literal
# numbers in SystemVerilog, no vectors from the C++ model): vrc_datapath at
# B = 8, 12, 16, both roundings.
anchor_log="$out/anchor.log"
if iverilog -g2012 -DVRC_ASSERT -s vrc_anchor_tb -o "$out/anchor.vvp" "${dp_files[@]}" \
     "$root/tests/cross_sim/vrc_anchor_tb.sv" > "$out/anchor.compile.log" 2>&1 &&
   vvp -n "$out/anchor.vvp" > "$anchor_log" 2>&1 &&
   grep -q 'anchors agree' "$anchor_log" && ! grep -qE 'MISMATCH|FATAL|ERROR|Error' "$anchor_log"; then
  summary+=("$(grep 'anchors agree' "$anchor_log") [vrc_anchor_tb, the docs/DATAPATH.md table]")
else
  cat "$out/anchor.compile.log" >&2
  sed 's/^/    /' "$anchor_log" 2>/dev/null | tail -n 8 >&2 || true
  summary+=("anchor table (vrc_anchor_tb): FAILED: $(grep -m1 MISMATCH "$anchor_log" 2>/dev/null || echo 'see anchor.log')")
  failures=$((failures + 1))
fi
# The improved core's shading stage and MIP modes (issue 28): their anchors
# in SystemVerilog alone, vrc_imp_top at B = 8, 12, 16 through its bus.
mapfile -t imp_files < <(sed -e 's/[[:space:]]*$//' -e '/^$/d' "$rtl/improved/vrc_imp_files.f" | sed "s|^|$rtl/|")
for w in 8 12 16; do
  imp_log="$out/imp_shade_b$w.log"
  if iverilog -g2012 -DVRC_ASSERT -I "$root/tests/cross_sim" -P "vrc_imp_shade_tb.AccWidth=$w" \
       -s vrc_imp_shade_tb -o "$out/imp_shade_b$w.vvp" "${imp_files[@]}" \
       "$root/tests/cross_sim/vrc_imp_shade_tb.sv" > "$out/imp_shade_b$w.compile.log" 2>&1 &&
     vvp -n "$out/imp_shade_b$w.vvp" > "$imp_log" 2>&1 &&
     grep -q 'imp shading agrees' "$imp_log" && ! grep -qE 'MISMATCH|FATAL|ERROR|Error' "$imp_log"; then
    summary+=("$(grep 'imp shading agrees' "$imp_log") [vrc_imp_shade_tb, improved core]")
  else
    cat "$out/imp_shade_b$w.compile.log" >&2
    sed 's/^/    /' "$imp_log" 2>/dev/null | tail -n 8 >&2 || true
    summary+=("improved core shading B=$w (vrc_imp_shade_tb): FAILED: $(grep -m1 MISMATCH "$imp_log" 2>/dev/null || echo "see $imp_log")")
    failures=$((failures + 1))
  fi
done
for core in $cores; do
  case "$core" in
    single) sfx=""; slots_arg=(); tbs="top datapath" ;;
    interleaved) sfx="_il"; slots_arg=(--slots "$il_slots"); tbs="top_il datapath_il" ;;
    *) echo "cross-sim: VRC_XSIM_CORES: unknown core '$core' (single, interleaved)" >&2; exit 2 ;;
  esac
  for w in $widths; do
    vec="$out/vectors${sfx}_b$w.txt"
    if ! VRC_SEED="$seed" "$gen" --bits "$w" --rays "$rays" "${slots_arg[@]}" -o "$vec" \
         2> "$out/gen${sfx}_b$w.log"; then
      cat "$out/gen${sfx}_b$w.log" >&2
      failures=$((failures + 1))
      continue
    fi
    for tb in $tbs; do
      case "$tb" in
        top) files=("${top_files[@]}") ;;
        datapath) files=("${dp_files[@]}") ;;
        top_il) files=("${top_il_files[@]}") ;;
        datapath_il) files=("${dp_il_files[@]}") ;;
      esac
      vvp_file="$out/${tb}_b$w.vvp"
      log="$out/${tb}_b$w.log"
      # The RTL's assertions sit in always_ff blocks, where Icarus notes that
      # $error is not synthesizable; that note alone is filtered out.
      if ! iverilog -g2012 -DVRC_ASSERT -I "$root/tests/cross_sim" -P "vrc_${tb}_tb.AccWidth=$w" -s "vrc_${tb}_tb" \
           -o "$vvp_file" "${files[@]}" "$root/tests/cross_sim/vrc_${tb}_tb.sv" \
           > "$out/${tb}_b$w.compile.log" 2>&1; then
        cat "$out/${tb}_b$w.compile.log" >&2
        summary+=("B=$w $tb: COMPILE FAILED")
        failures=$((failures + 1))
        continue
      fi
      # Icarus also says it reads a constant select in an always_comb as the
      # whole vector (the sensitivity only); that note is filtered too.
      grep -v -e 'cannot be synthesized in an always_ff process' \
        -e 'constant selects in always_\* processes are not currently supported' \
        "$out/${tb}_b$w.compile.log" >&2 || true
      start=$(date +%s)
      rc=0
      nice -n 10 vvp -n "$vvp_file" "+vectors=$vec" > "$log" 2>&1 || rc=$?
      secs=$(( $(date +%s) - start ))
      result="$(grep -E 'samples agree' "$log" || true)"
      if [ "$rc" -ne 0 ] || [ -z "$result" ] || grep -qE 'MISMATCH|FATAL|ERROR|Error' "$log"; then
        summary+=("B=$w $tb: FAILED (${secs}s): $(grep -m1 -E 'MISMATCH|FATAL|ERROR|Error' "$log" || tail -n 1 "$log")")
        sed 's/^/    /' "$log" | tail -n 8 >&2
        failures=$((failures + 1))
      else
        summary+=("$result (${secs}s)")
        if [ "$tb" = top ] || [ "$tb" = top_il ]; then
          total=$((total + $(echo "$result" | sed -E 's/.*: ([0-9]+) samples agree.*/\1/')))
        fi
      fi
    done
    summary+=("  vectors: $(tail -n 1 "$out/gen${sfx}_b$w.log" | sed 's/^gen_vectors: //')")
  done
done

echo "cross-sim summary (vectors and logs in $out):"
printf '  %s\n' "${summary[@]}"
if [ "$failures" -ne 0 ]; then
  echo "cross-sim: $failures run(s) FAILED (seed $seed)" >&2
  exit 1
fi
echo "cross-sim: Icarus agrees with the C++ model on all $total samples through the bus (seed $seed; cores: $cores)"
