#!/usr/bin/env bash
# make cross-sim: the RTL under a second simulator. For each width, the C++
# contract model writes seeded random vectors (tests/cross_sim/gen_vectors.cc)
# and Icarus Verilog replays them twice: into the whole coprocessor over its
# bus with an SRAM model (tests/cross_sim/vrc_top_tb.sv), and straight into
# the datapath (vrc_datapath_tb.sv). Both compare after every sample and stop
# at the first mismatch, naming its sample index. The RTL's VRC_ASSERT
# assertions are compiled in.
#
# Usage: scripts/cross_sim.sh [--quick] GEN_VECTORS OUT_DIR
# Env:   VRC_XSIM_WIDTHS  widths   (default 8 .. 16; quick: 8 12 16)
#        VRC_XSIM_RAYS    rays per width (default 400; quick: 150)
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
dp_files=("$rtl/vrc_opacity_acc.sv" "$rtl/vrc_color_acc.sv" "$rtl/vrc_datapath.sv")

echo "cross-sim: seed $seed (replay with VRC_SEED=$seed), widths $widths"
failures=0
summary=()
total=0
for w in $widths; do
  vec="$out/vectors_b$w.txt"
  if ! VRC_SEED="$seed" "$gen" --bits "$w" --rays "$rays" -o "$vec" 2> "$out/gen_b$w.log"; then
    cat "$out/gen_b$w.log" >&2
    failures=$((failures + 1))
    continue
  fi
  for tb in top datapath; do
    if [ "$tb" = top ]; then files=("${top_files[@]}"); else files=("${dp_files[@]}"); fi
    vvp_file="$out/${tb}_b$w.vvp"
    log="$out/${tb}_b$w.log"
    # The RTL's assertions sit in always_ff blocks, where Icarus notes that
    # $error is not synthesizable; that note alone is filtered out.
    if ! iverilog -g2012 -DVRC_ASSERT -P "vrc_${tb}_tb.AccWidth=$w" -s "vrc_${tb}_tb" \
         -o "$vvp_file" "${files[@]}" "$root/tests/cross_sim/vrc_${tb}_tb.sv" \
         > "$out/${tb}_b$w.compile.log" 2>&1; then
      cat "$out/${tb}_b$w.compile.log" >&2
      summary+=("B=$w $tb: COMPILE FAILED")
      failures=$((failures + 1))
      continue
    fi
    grep -v 'cannot be synthesized in an always_ff process' "$out/${tb}_b$w.compile.log" >&2 || true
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
      if [ "$tb" = top ]; then
        total=$((total + $(echo "$result" | sed -E 's/.*: ([0-9]+) samples agree.*/\1/')))
      fi
    fi
  done
  summary+=("  vectors: $(tail -n 1 "$out/gen_b$w.log" | sed 's/^gen_vectors: //')")
done

echo "cross-sim summary (vectors and logs in $out):"
printf '  %s\n' "${summary[@]}"
if [ "$failures" -ne 0 ]; then
  echo "cross-sim: $failures run(s) FAILED (seed $seed)" >&2
  exit 1
fi
echo "cross-sim: Icarus agrees with the C++ model on all $total samples through the bus (seed $seed)"
