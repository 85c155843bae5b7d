#!/usr/bin/env bash
# make formal: the datapath's properties (tests/formal/vrc_datapath_formal.sv)
# proved with Yosys and yosys-smtbmc on z3, without SymbiYosys: for each
# width and each property group, Yosys writes the flattened harness as SMT2,
# then yosys-smtbmc runs bounded model checking from reset (-t DEPTH) and
# k-induction from an arbitrary state (-i -t K). A group is proved for all
# time when its induction succeeds; BMC alone says "no failure within DEPTH
# clocks of reset". The cover run shows the corners are reachable.
#
# Usage: scripts/formal.sh [--quick] [OUT_DIR]    (default OUT_DIR build/formal)
# Env:   VRC_FORMAL_WIDTHS   widths             (default 8 10 12 14 16; quick: 8 12 16)
#        VRC_FORMAL_BMC      BMC depth          (default 12; quick: 4)
#        VRC_FORMAL_IND      induction depth    (default 4; quick: 2)
#        VRC_FORMAL_GROUPS   property groups    (default all but NOSAT; quick: also
#                            not TRUNC; NOSAT, P8, is opt-in: z3 needs minutes a step)
#        VRC_FORMAL_TRUNC_MAX  widest B for TRUNC (default 8): its proof needs
#                            z3 to bound products, minutes at B = 8 already, so
#                            it runs BMC only to the induction depth
#        VRC_FORMAL_TIMEOUT  seconds a solver run may take (default 900; quick 240)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=0
if [ "${1:-}" = --quick ]; then quick=1; shift; fi
out="${1:-$root/build/formal}"
mkdir -p "$out"

if [ "$quick" = 1 ]; then
  widths="${VRC_FORMAL_WIDTHS:-8 12 16}"
  bmc="${VRC_FORMAL_BMC:-4}"
  ind="${VRC_FORMAL_IND:-2}"
  timeout_s="${VRC_FORMAL_TIMEOUT:-240}"
else
  widths="${VRC_FORMAL_WIDTHS:-8 10 12 14 16}"
  bmc="${VRC_FORMAL_BMC:-12}"
  ind="${VRC_FORMAL_IND:-4}"
  timeout_s="${VRC_FORMAL_TIMEOUT:-900}"
fi
# P1/P2 (A <= ONE, t in 0..ONE, w <= t) are in every group's run.
if [ "$quick" = 1 ]; then
  groups="${VRC_FORMAL_GROUPS:-OPACITY NOWRAP CLEAR CONTRACT FLAGS}"
else
  groups="${VRC_FORMAL_GROUPS:-OPACITY NOWRAP CLEAR CONTRACT FLAGS TRUNC}"
fi
trunc_max="${VRC_FORMAL_TRUNC_MAX:-8}"
cover_depth=4  # every cover is reached within 3 clocks of reset

for tool in yosys yosys-smtbmc z3; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "formal: $tool not found; run scripts/install-deps.sh (Debian packages yosys, z3)" >&2
    exit 2
  fi
done

rtl="$root/rtl"
sources="$rtl/vrc_opacity_acc.sv $rtl/vrc_color_acc.sv $rtl/vrc_datapath.sv"
sources="$sources $root/tests/formal/vrc_datapath_formal.sv"

describe() {
  case "$1" in
    OPACITY)  echo "P1 A <= ONE; P2 t in 0..ONE, w <= t, A + w <= ONE" ;;
    NOWRAP)   echo "P3 no accumulator decreases (wraps) except on clear; clamp holds 2^B-1" ;;
    CLEAR)    echo "P4 clear and reset zero all four accumulators" ;;
    CONTRACT) echo "P5 each sample is the contract's update (products as the RTL writes them)" ;;
    FLAGS)    echo "P7 opaque_o == (A == ONE); sat_o == an enabled clamping sample" ;;
    TRUNC)    echo "P6 trunc only since clear: 128*C <= 255*A, never saturates" ;;
    NOSAT)    echo "P8 C <= 2A; at B >= 15 C < 2A, no saturation (opt-in: slow)" ;;
    COVER)    echo "covers: A = ONE, a trunc and a nearest sample, a = 1 counts, saturation (B = 8)" ;;
  esac
}

# Writes $out/<group>_b<w>.smt2.
write_smt2() {
  local group="$1" w="$2" define="-DVRC_P_$1"
  [ "$group" = COVER ] && define="-DVRC_COVER"
  [ "$group" = OPACITY ] && define=""
  yosys -q -l "$out/${group}_b${w}.yosys.log" -p "
    read_verilog -sv -formal $define $sources;
    hierarchy -check -top vrc_datapath_formal -chparam AccWidth $w;
    prep -flatten -top vrc_datapath_formal;
    async2sync; wreduce; opt_clean; opt_merge; opt_expr; opt_merge; opt_clean;
    dffunmap;
    write_smt2 -wires $out/${group}_b${w}.smt2" > /dev/null
}

# Runs yosys-smtbmc; prints PASS, FAIL or TIMEOUT and the seconds it took.
smtbmc() {
  local log="$1"; shift
  local start end rc=0
  start=$(date +%s)
  timeout "$timeout_s" nice -n 10 yosys-smtbmc --noprogress -s z3 "$@" > "$log" 2>&1 || rc=$?
  end=$(date +%s)
  if [ "$rc" = 124 ]; then
    echo "TIMEOUT $((end - start))"
  elif [ "$rc" = 0 ] && grep -q 'Status: PASSED' "$log"; then
    echo "PASS $((end - start))"
  else
    echo "FAIL $((end - start))"
  fi
}

failures=0
summary=()
for w in $widths; do
  for group in $groups COVER; do
    [ "$group" = TRUNC ] && [ "$w" -gt "$trunc_max" ] && continue
    depth="$bmc"
    [ "$group" = TRUNC ] && depth=$((ind + 1))
    write_smt2 "$group" "$w"
    smt="$out/${group}_b${w}.smt2"
    if [ "$group" = COVER ]; then
      read -r st secs < <(smtbmc "$out/${group}_b${w}.cover.log" -c -t "$cover_depth" "$smt")
      line="$(printf 'B=%-2s %-8s cover depth %-3s %-7s %4ss' "$w" "$group" "$cover_depth" "$st" "$secs")"
      [ "$st" = PASS ] || failures=$((failures + 1))
    else
      read -r bst bsecs < <(smtbmc "$out/${group}_b${w}.bmc.log" -t "$depth" "$smt")
      read -r ist isecs < <(smtbmc "$out/${group}_b${w}.ind.log" -i -t "$ind" "$smt")
      line="$(printf 'B=%-2s %-8s BMC depth %-3s %-7s %4ss  induction k=%-2s %-7s %4ss' \
        "$w" "$group" "$depth" "$bst" "$bsecs" "$ind" "$ist" "$isecs")"
      [ "$bst" = PASS ] || failures=$((failures + 1))
      [ "$ist" = PASS ] || failures=$((failures + 1))
    fi
    echo "  $line   $(describe "$group")"
    summary+=("$line")
  done
done

echo
echo "formal summary (logs and SMT2 in $out):"
for g in $groups COVER; do echo "  $g: $(describe "$g")"; done
printf '  %s\n' "${summary[@]}"
if [ "$failures" -ne 0 ]; then
  echo "formal: $failures run(s) did not pass (see the .log files; a FAIL log names the assertion)" >&2
  exit 1
fi
echo "formal: all properties proved (BMC and induction) at B = $(echo $widths | tr ' ' ',')"
