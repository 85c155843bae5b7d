#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make formal: the datapath's properties (tests/formal/vrc_datapath_formal.sv)
# proved with Yosys and yosys-smtbmc on z3, without SymbiYosys: for each
# width and each property group, Yosys writes the flattened harness as SMT2,
# then yosys-smtbmc runs bounded model checking from reset (-t DEPTH) and
# k-induction from an arbitrary state (-i -t K). A group is proved for all
# time when its induction succeeds; BMC alone says "no failure within DEPTH
# clocks of reset". The cover run shows the corners are reachable.
#
# P5, each sample is the contract's update, is three groups: P5A and P5B
# prove vrc_opacity_acc and vrc_color_acc equal to tests/formal/
# vrc_contract_ref.sv, the contract in another form in its own hierarchy
# (its products shift-and-add chains, not `*`; floor plus a remainder
# rounding bit in 32 bits; a compare clamp), by BMC and induction at B = 8
# and by exhaustive simulation above (tests/formal/vrc_blocks_formal.sv,
# vrc_opacity_exhaustive_tb.sv, vrc_color_exhaustive_tb.sv); CONTRACT (P5c)
# the datapath's wiring of them. --wrong-ref checks that P5A fails against a
# reference whose weight drops its rounding bit.
#
# The ray-interleaved core (rtl/il/) is proved the same way, its properties
# included into its modules under `ifdef VRC_FORMAL_IL (they name pipeline
# registers and the register file): MUL, tests/formal/vrc_il_mul_props.svh,
# that the pipelined multiplier is x * y + 64 round three clocks later (its
# adder tree's invariants make it 1-inductive; BMC of the reset state is
# the base); DATAPATH, tests/formal/vrc_datapath_il_props.svh, every slot's
# contract invariants, write-back, independence and bookkeeping, with the
# multipliers replaced by tests/formal/vrc_il_mul_spec.sv (equal to them by
# MUL), BMC from reset past the first write-backs and 4-induction; COVER.
# MULX checks the multiplier exhaustively (every operand, Verilator,
# tests/formal/vrc_il_mul_exhaustive.cc) at the widths MUL leaves to it.
#
# The improved core's shading stage (rtl/improved/vrc_shade_color.sv,
# vrc_shade_opacity.sv; group SHADE) is proved against the contract's shaded
# sample written another way (tests/formal/vrc_shade_ref.sv): S1 and S2 are
# combinational miters (tests/formal/vrc_shade_formal.sv), every input free,
# which Yosys bit-blasts to an AIGER file that ABC proves (iprove: UNSAT is a
# proof for all inputs), and in the full run yosys-smtbmc on z3 a second time
# (one step of a circuit without state, word-level); S3 the gradient-opacity
# table's clamp (tests/formal/vrc_imp_gtable_formal.sv, BMC from a free
# state). The stage has no width parameter: WIDTHS checks that vrc_imp_top
# elaborates exactly these modules, unparameterised, at every B = 8..16,
# so one proof is the proof at every width. --wrong-ref also runs S1 and S2
# against three wrong references (the colour's rounding bit or its clamp
# dropped, the opacity's rounding bit dropped): each must be refuted.
#
# The ray-casting core's trilinear interpolator (rtl/raycast/vrc_rc_interp.sv,
# vrc_rc_lerp.sv; group RCINTERP, core "raycast"), against the contract's
# trilinear value in three parts (tests/formal/vrc_rc_interp_formal.sv):
# R1 the composition (which corner and weight reach which lerp, the widths,
# the rounding) for every input, the flip-flops made wires, ABC iprove, at
# VRC_FORMAL_RC_CONFIGS; R2 the algebra in integers, z3
# (tests/formal/vrc_rc_interp_algebra.smt2); R3 vrc_rc_lerp against
# (256 - f) a + f b for each of the 256 weights with a and b free, by ABC's
# BDDs, at VRC_FORMAL_RC_LERP_WIDTHS (9 and 13: the first stage of 8- and
# 12-bit data; wider lerps do not finish, docs/RAYCAST.md); R4 vrc_rc_lerp
# with a, b and the weight all free against 256 a + f (b - a) modulo
# 2^(InWidth + 8), ABC iprove, at every InWidth 9 .. 33 (every lerp of 8- to
# 16-bit data and of the 17-bit gradient), which with R2's A1 and A3 is the
# contract's lerp exactly at every width. --wrong-ref also runs R1 without
# the rounding bit, R3 and R4 on a lerp with 128 a for 256 a, R4 on a lerp
# whose weight is sign-extended.
#
# Usage: scripts/formal.sh [--quick] [--wrong-ref] [OUT_DIR]    (default OUT_DIR build/formal)
# Env:   VRC_FORMAL_WIDTHS   widths             (default 8 10 12 14 16; quick: 8 12 16)
#        VRC_FORMAL_BMC      BMC depth          (default 12; quick: 4)
#        VRC_FORMAL_IND      induction depth    (default 4; quick: 2)
#        VRC_FORMAL_GROUPS   property groups    (default all but NOSAT; quick: also
#                            not TRUNC; NOSAT, P8, is opt-in: z3 needs minutes a step)
#        VRC_FORMAL_P5_MAX   widest B for P5A, P5B (default 12)
#        VRC_FORMAL_P5A_IND_MAX  widest B for P5A's induction (default 8; above it
#                            P5A is proved by exhaustive simulation under Icarus)
#        VRC_FORMAL_P5B_IND_MAX  the same for P5B (default 8; z3 takes over 4 minutes
#                            at B = 12 against the shift-and-add reference)
#        VRC_FORMAL_TRUNC_MAX  widest B for TRUNC (default 8): its proof needs
#                            z3 to bound products, minutes at B = 8 already, so
#                            it runs BMC only to the induction depth
#        VRC_FORMAL_TIMEOUT  seconds a solver run may take (default 900; quick 240)
#        VRC_FORMAL_CORES    cores (default "single interleaved improved raycast";
#                            improved is the shading stage alone, group SHADE
#                            below; raycast the interpolator, RCINTERP)
#        VRC_FORMAL_RC_CONFIGS  interpolator configurations VOX:SIGNED for R1
#                            (default "8:0 12:0 16:0 17:1")
#        VRC_FORMAL_RC_LERP_WIDTHS  lerp widths for R3 (default "9 13"; quick 9)
#        VRC_FORMAL_RC_MOD_WIDTHS   lerp widths for R4 (default 9 .. 33, quick too)
#        VRC_FORMAL_SHADE_TIMEOUT  seconds a SHADE solver run may take (default
#                            1800; quick 500): ABC needs some 20 s of CPU for S1,
#                            z3 3 minutes, many times that in wall time on a
#                            loaded machine
#        VRC_FORMAL_SHADE_Z3 1: SHADE's miters also by yosys-smtbmc on z3, a second
#                            solver (default 1; quick 0: z3 needs minutes of CPU
#                            for S1, ABC seconds)
#        VRC_FORMAL_IL_CONFIGS    interleaved datapaths as B:SLOTBITS (default
#                            "8:1 8:2 12:1", quick "8:1"): the properties are
#                            written for any slot count; 2 and 4 slots keep z3 fast
#        VRC_FORMAL_IL_MUL_WIDTHS multiplier widths (default 8 12; quick 8): z3
#                            takes seconds at 8, minutes at 12, more at 16
#        VRC_FORMAL_IL_BMC   interleaved BMC depth (default 12; quick 6)
#        VRC_FORMAL_IL_MULX_WIDTHS  multiplier widths checked exhaustively
#                            (default 9 10 11 13 14 15 16; quick none)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=0
wrong_ref=0
ref_define=""
if [ "${1:-}" = --quick ]; then quick=1; shift; fi
# --wrong-ref: P5a against a reference whose weight drops its rounding bit
# (tests/formal/vrc_contract_ref.sv, VRC_REF_WRONG) must FAIL at every width
# given; the script succeeds only if it does (CTest verif_formal_wrong_ref).
if [ "${1:-}" = --wrong-ref ]; then wrong_ref=1; ref_define="-DVRC_REF_WRONG"; shift; fi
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
  groups="${VRC_FORMAL_GROUPS:-OPACITY NOWRAP CLEAR CONTRACT P5A P5B FLAGS}"
else
  groups="${VRC_FORMAL_GROUPS:-OPACITY NOWRAP CLEAR CONTRACT P5A P5B FLAGS TRUNC}"
fi
trunc_max="${VRC_FORMAL_TRUNC_MAX:-8}"
# P5a, P5b (the blocks against the independent reference) up to this width;
# their induction only up to VRC_FORMAL_P5A_IND_MAX, _P5B_IND_MAX (exhaustion above).
p5_max="${VRC_FORMAL_P5_MAX:-12}"
p5a_ind_max="${VRC_FORMAL_P5A_IND_MAX:-8}"
p5b_ind_max="${VRC_FORMAL_P5B_IND_MAX:-8}"
cover_depth=4  # every cover is reached within 3 clocks of reset
cores="${VRC_FORMAL_CORES:-single interleaved improved raycast}"
if [ "$quick" = 1 ]; then shade_z3="${VRC_FORMAL_SHADE_Z3:-0}"; else shade_z3="${VRC_FORMAL_SHADE_Z3:-1}"; fi
if [ "$quick" = 1 ]; then shade_timeout="${VRC_FORMAL_SHADE_TIMEOUT:-500}"; else shade_timeout="${VRC_FORMAL_SHADE_TIMEOUT:-1800}"; fi
case " $cores " in *" improved "*) run_imp=1 ;; *) run_imp=0 ;; esac
case " $cores " in *" raycast "*) run_rc=1 ;; *) run_rc=0 ;; esac
rc_configs="${VRC_FORMAL_RC_CONFIGS:-8:0 12:0 16:0 17:1}"
if [ "$quick" = 1 ]; then rc_lerp_widths="${VRC_FORMAL_RC_LERP_WIDTHS:-9}"; else rc_lerp_widths="${VRC_FORMAL_RC_LERP_WIDTHS:-9 13}"; fi
rc_mod_widths="${VRC_FORMAL_RC_MOD_WIDTHS:-$(seq -s ' ' 9 33)}"
if [ "$quick" = 1 ]; then
  il_configs="${VRC_FORMAL_IL_CONFIGS:-8:1}"
  il_mul_widths="${VRC_FORMAL_IL_MUL_WIDTHS:-8}"
  il_bmc="${VRC_FORMAL_IL_BMC:-6}"
  il_mulx_widths="${VRC_FORMAL_IL_MULX_WIDTHS:-}"
else
  il_configs="${VRC_FORMAL_IL_CONFIGS:-8:1 8:2 12:1}"
  il_mul_widths="${VRC_FORMAL_IL_MUL_WIDTHS:-8 12}"
  il_bmc="${VRC_FORMAL_IL_BMC:-12}"
  il_mulx_widths="${VRC_FORMAL_IL_MULX_WIDTHS:-9 10 11 13 14 15 16}"
fi
il_ind=4           # the multiplier specification's three registers, and one
il_cover_depth=13  # the first write-back is ten clocks after reset

for tool in yosys yosys-smtbmc yosys-abc z3 iverilog vvp; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "formal: $tool not found; run scripts/install-deps.sh (Debian packages yosys, z3)" >&2
    exit 2
  fi
done

rtl="$root/rtl"
# The register map package (ONE) first, as in every file list.
sources="$rtl/vrc_pkg.sv $rtl/vrc_opacity_acc.sv $rtl/vrc_color_acc.sv $rtl/vrc_datapath.sv"
sources="$sources $root/tests/formal/vrc_datapath_formal.sv"
# P5a, P5b: the accumulators against the independent reference.
block_sources="$rtl/vrc_pkg.sv $rtl/vrc_opacity_acc.sv $rtl/vrc_color_acc.sv $root/tests/formal/vrc_contract_ref.sv"
block_sources="$block_sources $root/tests/formal/vrc_blocks_formal.sv"

describe() {
  case "$1" in
    OPACITY)  echo "P1 A <= ONE; P2 t in 0..ONE, w <= t, A + w <= ONE" ;;
    NOWRAP)   echo "P3 no accumulator decreases (wraps) except on clear; clamp holds 2^B-1" ;;
    CLEAR)    echo "P4 clear and reset zero all four accumulators" ;;
    CONTRACT) echo "P5c the datapath wires its blocks as the contract says (expressions restated)" ;;
    P5A)      echo "P5a vrc_opacity_acc == vrc_contract_ref.sv weight (shift-add product, floor + remainder bit, own hierarchy)" ;;
    P5B)      echo "P5b vrc_color_acc == vrc_contract_ref.sv channel, every w <= ONE (shift-add product, compare-clamp, own hierarchy)" ;;
    FLAGS)    echo "P7 opaque_o == (A == ONE); sat_o == an enabled clamping sample" ;;
    TRUNC)    echo "P6 trunc only since clear: 128*C <= 255*A, never saturates" ;;
    NOSAT)    echo "P8 C <= 2A; at B >= 15 C < 2A, no saturation (opt-in: slow)" ;;
    COVER)    echo "covers: A = ONE, a trunc and a nearest sample, a = 1 counts, saturation (B = 8)" ;;
  esac
}

# Writes $out/<group>_b<w>.smt2.
write_smt2() {
  local group="$1" w="$2" define="-DVRC_P_$1" top=vrc_datapath_formal src="$sources"
  [ "$group" = COVER ] && define="-DVRC_COVER"
  [ "$group" = OPACITY ] && define=""
  # P5a, P5b: a block and the reference (its own hierarchy: flatten and
  # opt_merge leave it apart); VRC_REF_WRONG (--wrong-ref) breaks the reference.
  case "$group" in
    P5A) top=vrc_opacity_acc_formal; src="$block_sources"; define="$ref_define" ;;
    P5B) top=vrc_color_acc_formal; src="$block_sources"; define="$ref_define" ;;
  esac
  yosys -q -l "$out/${group}_b${w}.yosys.log" -p "
    read_verilog -sv -formal $define $src;
    hierarchy -check -top $top -chparam AccWidth $w;
    prep -flatten -top $top;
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

# The shading stage (group SHADE). shade_miter NAME TOP DEFINE: Yosys writes
# the miter TOP as $out/NAME.aig (every cell bit-blasted, every assertion a
# bad-state output) and $out/NAME.smt2 (word level, the reference in its own
# hierarchy); ABC proves it. Prints PASS, FAIL (with ABC's line naming the
# failing output) or TIMEOUT, the seconds, then ABC's line.
shade_sources="$rtl/improved/vrc_shade_color.sv $rtl/improved/vrc_shade_opacity.sv"
shade_sources="$shade_sources $root/tests/formal/vrc_contract_ref.sv $root/tests/formal/vrc_shade_ref.sv"
shade_sources="$shade_sources $root/tests/formal/vrc_shade_formal.sv"
shade_describe() {
  case "$1" in
    S1) echo "vrc_shade_color == min((X Fd + 255 Fs + h) >> 7, 255) (shift-add products, floor + remainder bit, compare clamp), every X, Fd, Fs, rounding; Fd 128, Fs 0 is X" ;;
    S2) echo "vrc_shade_opacity == (a Fg + h) >> 7 (shift-add product, floor + remainder bit), every a, Fg <= 128, rounding; a' <= a; Fg 128 is a" ;;
    S3) echo "vrc_imp_gtable: a byte written at any address is read back clamped to 128 (BMC from a free table)" ;;
    WIDTHS) echo "vrc_imp_top at B = 8..16 elaborates vrc_shade_color 3 times, vrc_shade_opacity and vrc_imp_gtable once, unparameterised" ;;
  esac
}
shade_miter() {
  local name="$1" top="$2" define="$3" outputs="$4" start rc=0 line
  yosys -q -l "$out/$name.yosys.log" -p "
    read_verilog -sv -formal $define $shade_sources;
    hierarchy -check -top $top;
    prep -flatten -top $top;
    write_smt2 -wires $out/$name.smt2;
    setattr -mod -unset keep_hierarchy; flatten; opt_clean;
    techmap; opt -fast; aigmap; opt_clean;
    write_aiger -zinit $out/$name.aig" > /dev/null
  start=$(date +%s)
  timeout "$shade_timeout" nice -n 10 yosys-abc -c "read_aiger $out/$name.aig; print_stats; iprove" \
    > "$out/$name.abc.log" 2>&1 || rc=$?
  line="$(grep -m1 -E 'SATISFIABLE|UNDECIDED' "$out/$name.abc.log" || true)"
  # The AIGER must have one output an assertion: none dropped, none vacuous.
  if [ "$rc" = 124 ]; then
    echo "TIMEOUT $(( $(date +%s) - start )) $line"
  elif ! grep -q "i/o = *[0-9]*/ *$outputs " "$out/$name.abc.log"; then
    echo "FAIL $(( $(date +%s) - start )) not $outputs assertions: $(grep -m1 -o 'i/o = *[0-9/ ]*' "$out/$name.abc.log")"
  elif echo "$line" | grep -q '^UNSATISFIABLE'; then
    echo "PASS $(( $(date +%s) - start )) $line"
  else
    echo "FAIL $(( $(date +%s) - start )) $line"
  fi
}

# The ray-casting core's interpolator (group RCINTERP, core "raycast";
# tests/formal/vrc_rc_interp_formal.sv, docs/RAYCAST.md "How it is proved").
# R1: the composition for every input at each configuration VOX:SIGNED, the
# flip-flops made wires, ABC iprove. R2: the algebra, z3 on integers. R3: the
# lerp at every weight 0..255 with a and b free, at each InWidth in
# VRC_FORMAL_RC_LERP_WIDTHS, ABC BDDs (collapse; the miter must be constant).
rc_sources="$rtl/raycast/vrc_rc_lerp.sv $rtl/raycast/vrc_rc_interp.sv $root/tests/formal/vrc_rc_interp_formal.sv"
rc_describe() {
  case "$1" in
    R1) echo "vrc_rc_interp == (sum of the x, y, z lerps + 2^23) >>> 24, every corner and weight, registers as wires (not the latency)" ;;
    R2) echo "z3, integers: 256a + f(b-a) = (256-f)a + fb; the x-y-z regrouping = the contract's 8 products; no stage wraps; the rounded value in range" ;;
    R3) echo "vrc_rc_lerp == (256 - f) a + f b exactly, every weight f, every a, b (BDD)" ;;
    R4) echo "vrc_rc_lerp == 256a + f(b-a) mod 2^(InWidth+8), a, b, f all free (ABC iprove); with R2 A1, A3: (256-f)a + fb exactly" ;;
  esac
}
# rc_r1 NAME VOX SIGNED DEFINE: writes $out/NAME.aig, prints PASS/FAIL/TIMEOUT, seconds, ABC's line.
rc_r1() {
  local name="$1" vox="$2" sgn="$3" define="$4" start rc=0 line
  yosys -q -l "$out/$name.yosys.log" -p "
    read_verilog -sv -formal $define -DVRC_RC_VOX=$vox -DVRC_RC_SIGNED=$sgn $rc_sources;
    hierarchy -check -top vrc_rc_interp_formal;
    prep -flatten -top vrc_rc_interp_formal;
    async2sync; opt;
    select -assert-none t:\$dffe t:\$sdff t:\$sdffe t:\$adff t:\$aldff;
    techmap -map $root/tests/formal/vrc_ff_to_wire.v t:\$dff;
    select -assert-none t:\$dff;
    opt; techmap; opt -fast; aigmap; opt_clean;
    write_aiger -zinit $out/$name.aig" > /dev/null 2>&1 || true
  start=$(date +%s)
  timeout "$shade_timeout" nice -n 10 yosys-abc -c "read_aiger $out/$name.aig; print_stats; iprove" \
    > "$out/$name.abc.log" 2>&1 || rc=$?
  line="$(grep -m1 -E 'SATISFIABLE|UNDECIDED' "$out/$name.abc.log" || true)"
  if [ "$rc" = 124 ]; then echo "TIMEOUT $(( $(date +%s) - start )) $line"
  elif [ ! -s "$out/$name.aig" ]; then echo "FAIL 0 no AIGER (see $out/$name.yosys.log)"
  elif echo "$line" | grep -q '^UNSATISFIABLE'; then echo "PASS $(( $(date +%s) - start )) $line"
  else echo "FAIL $(( $(date +%s) - start )) $line"; fi
}
# rc_r4 NAME WIDTH LERP_FILE: one AIGER, ABC iprove; prints PASS/FAIL/TIMEOUT,
# seconds, ABC's line.
rc_r4() {
  local name="$1" w="$2" lerp="$3" start rc=0 line
  start=$(date +%s)
  rm -f "$out/$name.aig"
  nice -n 10 yosys -q -l "$out/$name.yosys.log" -p "
    read_verilog -sv -formal -DVRC_RC_LERP_MOD_W=$w $lerp $root/tests/formal/vrc_rc_interp_formal.sv;
    hierarchy -check -top vrc_rc_lerp_mod_formal; prep -flatten -top vrc_rc_lerp_mod_formal;
    opt; techmap; opt -fast; aigmap; opt_clean; write_aiger -zinit $out/$name.aig" > /dev/null 2>&1 || true
  timeout "$shade_timeout" nice -n 10 yosys-abc -c "read_aiger $out/$name.aig; print_stats; iprove" \
    > "$out/$name.abc.log" 2>&1 || rc=$?
  line="$(grep -m1 -E 'SATISFIABLE|UNDECIDED' "$out/$name.abc.log" || true)"
  if [ "$rc" = 124 ]; then echo "TIMEOUT $(( $(date +%s) - start )) $line"
  elif [ ! -s "$out/$name.aig" ]; then echo "FAIL 0 no AIGER (see $out/$name.yosys.log)"
  elif echo "$line" | grep -q '^UNSATISFIABLE'; then echo "PASS $(( $(date +%s) - start )) $line"
  else echo "FAIL $(( $(date +%s) - start )) $line"; fi
}
# rc_r3 NAME WIDTH LERP_FILE WEIGHTS: one AIGER a weight, then one ABC run;
# prints PASS/FAIL, seconds, and how many weights were proved.
rc_r3() {
  local name="$1" w="$2" lerp="$3" weights="$4" scr="" abc="" f n start
  start=$(date +%s)
  for f in $weights; do
    scr="$scr design -reset; read_verilog -sv -formal -DVRC_RC_LERP_W=$w -DVRC_RC_LERP_F=$f $lerp $root/tests/formal/vrc_rc_interp_formal.sv;
         hierarchy -check -top vrc_rc_lerp_formal; prep -flatten -top vrc_rc_lerp_formal;
         opt; techmap; opt -fast; aigmap; opt_clean; write_aiger -zinit $out/${name}_f$f.aig;"
    abc="$abc read_aiger $out/${name}_f$f.aig; strash; collapse -r; strash; sat;"
  done
  rm -f "$out/${name}"_f*.aig
  nice -n 10 yosys -q -l "$out/$name.yosys.log" -p "$scr" > /dev/null 2>&1 || true
  timeout "$shade_timeout" nice -n 10 yosys-abc -c "$abc" > "$out/$name.abc.log" 2>&1 || true
  # Proved: the miter's BDD is constant 0 (UNSATISFIABLE); refuted: SATISFIABLE.
  n="$(grep -c '^UNSATISFIABLE' "$out/$name.abc.log" || true)"
  m="$(grep -c '^SATISFIABLE' "$out/$name.abc.log" || true)"
  if [ "$n" = "$(echo $weights | wc -w)" ]; then echo "PASS $(( $(date +%s) - start )) $n $m"
  else echo "FAIL $(( $(date +%s) - start )) $n $m"; fi
}

if [ "$wrong_ref" = 1 ]; then
  # The check that P5a can fail: the wrong reference must be refuted (BMC
  # finds a counterexample, under nearest rounding) at every width.
  bad=0
  case " $cores " in *" single "*) wr_widths="$widths" ;; *) wr_widths="" ;; esac
  for w in $wr_widths; do
    write_smt2 P5A "$w"
    read -r st secs < <(smtbmc "$out/P5A_b${w}.wrong.log" -t "$bmc" "$out/P5A_b${w}.smt2")
    if [ "$st" = FAIL ] && grep -q 'Assert failed in vrc_opacity_acc_formal' "$out/P5A_b${w}.wrong.log"; then
      echo "  B=$w P5a against the wrong reference (rounding bit dropped): FAILS as it must (${secs}s): $(grep -m1 'Assert failed' "$out/P5A_b${w}.wrong.log" | sed 's/^.*Assert failed/assert failed/')"
    else
      echo "  B=$w P5a against the wrong reference: $st (${secs}s), but it must fail: the proof does not see the rounding bit" >&2
      bad=$((bad + 1))
    fi
  done
  if [ "$run_imp" = 1 ]; then
    # The shading stage's proof must be able to fail: S1 against a colour
    # without its rounding bit or its clamp, S2 against an opacity without
    # its rounding bit.
    for v in S1:vrc_shade_color_formal:ROUND:2 S1:vrc_shade_color_formal:CLAMP:2 \
             S2:vrc_shade_opacity_formal:ALPHA:3; do
      IFS=: read -r g top what outs <<< "$v"
      read -r st secs rest < <(shade_miter "${g}_wrong_$what" "$top" "-DVRC_SHADE_WRONG_$what" "$outs")
      if [ "$st" = FAIL ] && echo "$rest" | grep -q '^SATISFIABLE'; then
        echo "  $g against the wrong reference (VRC_SHADE_WRONG_$what): FAILS as it must (${secs}s): ABC $rest"
      else
        echo "  $g against the wrong reference (VRC_SHADE_WRONG_$what): $st (${secs}s) $rest, but it must fail" >&2
        bad=$((bad + 1))
      fi
    done
  fi
  if [ "$run_rc" = 1 ]; then
    # The interpolator's proof must be able to fail: R1 against a reference
    # without its rounding bit, R3 against a lerp whose 256 a is 128 a.
    read -r st secs rest < <(rc_r1 RC_R1_wrong_round 16 0 -DVRC_RC_WRONG_ROUND)
    if [ "$st" = FAIL ] && echo "$rest" | grep -q '^SATISFIABLE'; then
      echo "  R1 against the wrong reference (VRC_RC_WRONG_ROUND): FAILS as it must (${secs}s): ABC $rest"
    else
      echo "  R1 against the wrong reference (VRC_RC_WRONG_ROUND): $st (${secs}s) $rest, but it must fail" >&2
      bad=$((bad + 1))
    fi
    sed 's/(a_ext <<< 8)/(a_ext <<< 7)/' "$rtl/raycast/vrc_rc_lerp.sv" > "$out/vrc_rc_lerp_mutant.sv"
    if cmp -s "$rtl/raycast/vrc_rc_lerp.sv" "$out/vrc_rc_lerp_mutant.sv"; then
      echo "  R3 mutant: the pattern (a_ext <<< 8) is gone from vrc_rc_lerp.sv" >&2; bad=$((bad + 1))
    else
      read -r st secs n m < <(rc_r3 RC_R3_mutant 9 "$out/vrc_rc_lerp_mutant.sv" "0 77 255")
      if [ "$n" = 0 ] && [ "$m" = 3 ]; then
        echo "  R3 against a lerp with 128 a for 256 a: FAILS as it must at weights 0, 77, 255 (${secs}s)"
      else
        echo "  R3 against a lerp with 128 a for 256 a: $n of 3 weights proved, but none may be" >&2
        bad=$((bad + 1))
      fi
      for w in 9 17 33; do
        read -r st secs rest < <(rc_r4 "RC_R4_mutant_w$w" "$w" "$out/vrc_rc_lerp_mutant.sv")
        if [ "$st" = FAIL ] && echo "$rest" | grep -q '^SATISFIABLE'; then
          echo "  R4 at InWidth $w against a lerp with 128 a for 256 a: FAILS as it must (${secs}s): ABC $rest"
        else
          echo "  R4 at InWidth $w against a lerp with 128 a for 256 a: $st (${secs}s) $rest, but it must fail" >&2
          bad=$((bad + 1))
        fi
      done
    fi
    sed "s/assign f9    = \$signed({1'b0, f_i});/assign f9    = \$signed({f_i[7], f_i});/" \
      "$rtl/raycast/vrc_rc_lerp.sv" > "$out/vrc_rc_lerp_mutant_f.sv"
    if cmp -s "$rtl/raycast/vrc_rc_lerp.sv" "$out/vrc_rc_lerp_mutant_f.sv"; then
      echo "  R4 mutant: the weight's zero extension is gone from vrc_rc_lerp.sv" >&2; bad=$((bad + 1))
    else
      read -r st secs rest < <(rc_r4 RC_R4_mutant_f 33 "$out/vrc_rc_lerp_mutant_f.sv")
      if [ "$st" = FAIL ] && echo "$rest" | grep -q '^SATISFIABLE'; then
        echo "  R4 at InWidth 33 against a lerp whose weight is sign-extended: FAILS as it must (${secs}s): ABC $rest"
      else
        echo "  R4 at InWidth 33 against a lerp whose weight is sign-extended: $st (${secs}s) $rest, but it must fail" >&2
        bad=$((bad + 1))
      fi
    fi
  fi
  [ "$bad" = 0 ] || exit 1
  echo "formal: the wrong reference is refuted$([ -n "$wr_widths" ] && echo " at B = $(echo $wr_widths | tr ' ' ',')")$([ "$run_imp" = 1 ] && echo ', and the three wrong shading references')$([ "$run_rc" = 1 ] && echo ', and the interpolator against a wrong reference and a wrong lerp')"
  exit 0
fi

failures=0
summary=()
case " $cores " in *" single "*) run_single=1 ;; *) run_single=0 ;; esac
case " $cores " in *" interleaved "*) run_il=1 ;; *) run_il=0 ;; esac
for w in $widths; do
  [ "$run_single" = 1 ] || break
  for group in $groups COVER; do
    [ "$group" = TRUNC ] && [ "$w" -gt "$trunc_max" ] && continue
    case "$group" in P5A|P5B) [ "$w" -gt "$p5_max" ] && continue ;; esac
    depth="$bmc"
    [ "$group" = TRUNC ] && depth=$((ind + 1))
    exh=""
    [ "$group" = P5A ] && [ "$w" -gt "$p5a_ind_max" ] && exh=opacity
    [ "$group" = P5B ] && [ "$w" -gt "$p5b_ind_max" ] && exh=color
    if [ -n "$exh" ]; then
      # z3 does not finish these above B = 8 in useful time: the reference's
      # product is a shift-and-add chain (tests/formal/vrc_contract_ref.sv),
      # so the solver has to prove it equal to the RTL's `*`. The blocks'
      # next state is a function of their inputs and state alone, so P5a and
      # P5b are proved here by exhaustion instead, under Icarus: every A <= ONE,
      # a <= 128 and rounding (tests/formal/vrc_opacity_exhaustive_tb.sv);
      # every increment, then every C and increment through the clamp
      # (tests/formal/vrc_color_exhaustive_tb.sv).
      start=$(date +%s)
      st=FAIL
      tb="vrc_${exh}_exhaustive_tb"
      x="${group}X_b$w"
      if iverilog -g2012 $ref_define -P "$tb.AccWidth=$w" -s "$tb" -o "$out/$x.vvp" \
           "$rtl/vrc_pkg.sv" "$rtl/vrc_${exh}_acc.sv" "$root/tests/formal/vrc_contract_ref.sv" \
           "$root/tests/formal/$tb.sv" > "$out/$x.compile.log" 2>&1 &&
         nice -n 10 vvp -n "$out/$x.vvp" > "$out/$x.log" 2>&1 &&
         grep -q 'cases agree' "$out/$x.log" && ! grep -q MISMATCH "$out/$x.log"; then
        st=PASS
      fi
      line="$(printf 'B=%-2s %-8s exhaustive    %-7s %4ss  (%s)' "$w" "$group" "$st" \
        "$(( $(date +%s) - start ))" "$(grep -m1 -o '[0-9]* cases agree' "$out/$x.log" 2>/dev/null || echo 'see log')")"
      [ "$st" = PASS ] || failures=$((failures + 1))
      echo "  $line   $(describe "$group")"
      summary+=("$line")
      continue
    fi
    write_smt2 "$group" "$w"
    smt="$out/${group}_b${w}.smt2"
    if [ "$group" = COVER ]; then
      read -r st secs < <(smtbmc "$out/${group}_b${w}.cover.log" -c -t "$cover_depth" "$smt")
      line="$(printf 'B=%-2s %-8s cover depth %-3s %-7s %4ss' "$w" "$group" "$cover_depth" "$st" "$secs")"
      [ "$st" = PASS ] || failures=$((failures + 1))
    else
      # P5A, P5B compare one step with the reference: 1-induction suffices,
      # on a base case of three steps from reset (z3 slows down sharply with
      # a fourth step at B = 12).
      k="$ind"
      case "$group" in P5A|P5B) k=1; [ "$depth" -gt 3 ] && depth=3 ;; esac
      read -r bst bsecs < <(smtbmc "$out/${group}_b${w}.bmc.log" -t "$depth" "$smt")
      read -r ist isecs < <(smtbmc "$out/${group}_b${w}.ind.log" -i -t "$k" "$smt")
      line="$(printf 'B=%-2s %-8s BMC depth %-3s %-7s %4ss  induction k=%-2s %-7s %4ss' \
        "$w" "$group" "$depth" "$bst" "$bsecs" "$k" "$ist" "$isecs")"
      [ "$bst" = PASS ] || failures=$((failures + 1))
      [ "$ist" = PASS ] || failures=$((failures + 1))
    fi
    echo "  $line   $(describe "$group")"
    summary+=("$line")
  done
done


# The interleaved core: Yosys writes $out/il_<group>_b<w>[_s<slotbits>].smt2.
il_rtl="$rtl/il"
il_formal="$root/tests/formal"
il_describe() {
  case "$1" in
    MUL)      echo "M1 vrc_il_mul: prod == x * y + 64 round three clocks later; M2 its adder tree" ;;
    MULX)     echo "M1 for every operand, by exhaustive simulation (Verilator)" ;;
    DATAPATH) echo "I1-I7 every slot: A <= ONE, t in 0..ONE, w <= t, write-back == contract, no wrap, clamp and flag, slots independent, busy bookkeeping, read port" ;;
    COVER)    echo "covers: a slot reaches ONE, opacity 1 counts, both roundings retire, two slots in flight" ;;
  esac
}
il_write_smt2() {
  local name="$1" top="$2" define="$3"; shift 3
  yosys -q -l "$out/$name.yosys.log" -p "
    read_verilog -sv -formal -DVRC_FORMAL_IL $define -I$il_formal $*;
    hierarchy -check -top $top $chparams;
    prep -flatten -top $top;
    memory_map; opt_clean;
    async2sync; wreduce; opt_clean; opt_merge; opt_expr; opt_merge; opt_clean;
    dffunmap;
    write_smt2 -wires $out/$name.smt2" > /dev/null
}
il_summary=()
if [ "$run_il" = 1 ]; then
  for w in $il_mul_widths; do
    name="il_MUL_b$w"
    chparams="-chparam AccWidth $w"
    il_write_smt2 "$name" vrc_il_mul "" "$il_rtl/vrc_il_mul.sv"
    read -r bst bsecs < <(smtbmc "$out/$name.bmc.log" -t 1 "$out/$name.smt2")
    read -r ist isecs < <(smtbmc "$out/$name.ind.log" -i -t 1 "$out/$name.smt2")
    line="$(printf 'B=%-2s      %-8s BMC depth %-3s %-7s %4ss  induction k=%-2s %-7s %4ss' \
      "$w" MUL 1 "$bst" "$bsecs" 1 "$ist" "$isecs")"
    [ "$bst" = PASS ] || failures=$((failures + 1))
    [ "$ist" = PASS ] || failures=$((failures + 1))
    echo "  interleaved $line   $(il_describe MUL)"
    il_summary+=("$line")
  done
  for w in $il_mulx_widths; do
    name="il_MULX_b$w"
    start=$(date +%s)
    st=FAIL
    if nice -n 10 verilator --cc --exe --build -j 2 -O3 -GAccWidth="$w" --top-module vrc_il_mul \
         --prefix Vmul -Mdir "$out/$name.obj" -CFLAGS "-DVRC_MUL_BITS=$w -O2" -o mulx \
         "$rtl/vrc.vlt" "$il_rtl/vrc_il_mul.sv" "$il_formal/vrc_il_mul_exhaustive.cc" \
         > "$out/$name.build.log" 2>&1 &&
       "$out/$name.obj/mulx" > "$out/$name.log" 2>&1; then
      st=PASS
    fi
    line="$(printf 'B=%-2s      %-8s exhaustive    %-7s %4ss' "$w" MULX "$st" "$(( $(date +%s) - start ))")"
    [ "$st" = PASS ] || failures=$((failures + 1))
    echo "  interleaved $line   $(il_describe MULX)"
    il_summary+=("$line")
  done
  for cfg in $il_configs; do
    w="${cfg%%:*}" sb="${cfg##*:}"
    chparams="-chparam AccWidth $w -chparam SlotBits $sb"
    for group in DATAPATH COVER; do
      name="il_${group}_b${w}_s$sb"
      define=""
      [ "$group" = COVER ] && define="-DVRC_COVER"
      il_write_smt2 "$name" vrc_datapath_il "$define" \
        "$rtl/vrc_pkg.sv" "$il_formal/vrc_il_mul_spec.sv" "$il_rtl/vrc_datapath_il.sv"
      # --unroll: z3 stalls on the register file's slot-indexed selects
      # without it.
      if [ "$group" = COVER ]; then
        read -r st secs < <(smtbmc "$out/$name.cover.log" --unroll -c -t "$il_cover_depth" \
          "$out/$name.smt2")
        line="$(printf 'B=%-2s S=%-2s %-8s cover depth %-3s %-7s %4ss' "$w" "$((1 << sb))" \
          "$group" "$il_cover_depth" "$st" "$secs")"
        [ "$st" = PASS ] || failures=$((failures + 1))
      else
        read -r bst bsecs < <(smtbmc "$out/$name.bmc.log" --unroll -t "$il_bmc" "$out/$name.smt2")
        read -r ist isecs < <(smtbmc "$out/$name.ind.log" --unroll -i -t "$il_ind" \
          "$out/$name.smt2")
        line="$(printf 'B=%-2s S=%-2s %-8s BMC depth %-3s %-7s %4ss  induction k=%-2s %-7s %4ss' \
          "$w" "$((1 << sb))" "$group" "$il_bmc" "$bst" "$bsecs" "$il_ind" "$ist" "$isecs")"
        [ "$bst" = PASS ] || failures=$((failures + 1))
        [ "$ist" = PASS ] || failures=$((failures + 1))
      fi
      echo "  interleaved $line   $(il_describe "$group")"
      il_summary+=("$line")
    done
  done
fi

# The improved core's shading stage: WIDTHS, S1, S2 (ABC, then z3), S3.
imp_summary=()
if [ "$run_imp" = 1 ]; then
  start=$(date +%s)
  st=PASS
  for w in 8 9 10 11 12 13 14 15 16; do
    if ! yosys -q -l "$out/SHADE_widths_b$w.log" -p "
         read_verilog -sv $(sed "s|^|$rtl/|" "$rtl/improved/vrc_imp_files.f" | tr '\n' ' ');
         hierarchy -check -top vrc_imp_top -chparam AccWidth $w;
         select -assert-count 3 t:vrc_shade_color;
         select -assert-count 1 t:vrc_shade_opacity;
         select -assert-count 1 t:vrc_imp_gtable;
         select -assert-none t:*paramod*vrc_shade* t:*paramod*vrc_imp_gtable*" > /dev/null 2>&1; then
      st=FAIL
    fi
  done
  line="$(printf 'B=8..16 %-7s exact instances      %-7s %4ss' WIDTHS "$st" "$(( $(date +%s) - start ))")"
  [ "$st" = PASS ] || failures=$((failures + 1))
  echo "  improved $line   $(shade_describe WIDTHS)"
  imp_summary+=("$line")
  for v in S1:vrc_shade_color_formal:2 S2:vrc_shade_opacity_formal:3; do
    IFS=: read -r g top outs <<< "$v"
    read -r st secs rest < <(shade_miter "SHADE_$g" "$top" "" "$outs")
    [ "$st" = PASS ] || failures=$((failures + 1))
    line="$(printf 'all B   %-7s ABC iprove           %-7s %4ss' "$g" "$st" "$secs")"
    if [ "$shade_z3" = 1 ]; then
      read -r zst zsecs < <(timeout_s="$shade_timeout" smtbmc "$out/SHADE_$g.z3.log" -t 1 "$out/SHADE_$g.smt2")
      [ "$zst" = PASS ] || failures=$((failures + 1))
      line="$line$(printf '  z3 (smtbmc -t 1) %-7s %4ss' "$zst" "$zsecs")"
    fi
    echo "  improved $line   $(shade_describe "$g")"
    imp_summary+=("$line")
  done
  yosys -q -l "$out/SHADE_S3.yosys.log" -p "
    read_verilog -sv -formal $rtl/improved/vrc_imp_gtable.sv $root/tests/formal/vrc_imp_gtable_formal.sv;
    hierarchy -check -top vrc_imp_gtable_formal;
    prep -flatten -top vrc_imp_gtable_formal;
    async2sync; opt_clean; dffunmap;
    write_smt2 -wires $out/SHADE_S3.smt2" > /dev/null
  read -r st secs < <(smtbmc "$out/SHADE_S3.bmc.log" -t 3 "$out/SHADE_S3.smt2")
  [ "$st" = PASS ] || failures=$((failures + 1))
  line="$(printf 'all B   %-7s BMC depth 3 (z3)     %-7s %4ss' S3 "$st" "$secs")"
  echo "  improved $line   $(shade_describe S3)"
  imp_summary+=("$line")
fi

# The ray-casting interpolator: R1 at each configuration, R2, R3 at each width.
rc_summary=()
if [ "$run_rc" = 1 ]; then
  for cfg in $rc_configs; do
    vox="${cfg%%:*}" sgn="${cfg##*:}"
    read -r st secs rest < <(rc_r1 "RC_R1_v${vox}_s$sgn" "$vox" "$sgn" "")
    [ "$st" = PASS ] || failures=$((failures + 1))
    line="$(printf 'V=%-2s %-8s R1 ABC iprove    %-7s %4ss' "$vox" "$([ "$sgn" = 1 ] && echo signed || echo unsigned)" "$st" "$secs")"
    echo "  raycast $line   $(rc_describe R1)"
    rc_summary+=("$line")
  done
  start=$(date +%s)
  st=FAIL
  if timeout "$shade_timeout" z3 "$root/tests/formal/vrc_rc_interp_algebra.smt2" > "$out/RC_R2.log" 2>&1 &&
     [ "$(grep -c '^unsat$' "$out/RC_R2.log")" = 4 ] && [ "$(wc -l < "$out/RC_R2.log")" = 4 ]; then
    st=PASS
  fi
  [ "$st" = PASS ] || failures=$((failures + 1))
  line="$(printf 'all  %-8s R2 z3 (4 checks) %-7s %4ss' integers "$st" "$(( $(date +%s) - start ))")"
  echo "  raycast $line   $(rc_describe R2)"
  rc_summary+=("$line")
  for w in $rc_lerp_widths; do
    read -r st secs n m < <(rc_r3 "RC_R3_w$w" "$w" "$rtl/raycast/vrc_rc_lerp.sv" "$(seq 0 255)")
    [ "$st" = PASS ] || failures=$((failures + 1))
    line="$(printf 'InWidth=%-2s R3 BDD, %3s/256 weights %-7s %4ss' "$w" "$n" "$st" "$secs")"
    echo "  raycast $line   $(rc_describe R3)"
    rc_summary+=("$line")
  done
  r4_start=$(date +%s) r4_pass=0 r4_bad=""
  for w in $rc_mod_widths; do
    read -r st secs rest < <(rc_r4 "RC_R4_w$w" "$w" "$rtl/raycast/vrc_rc_lerp.sv")
    if [ "$st" = PASS ]; then r4_pass=$((r4_pass + 1)); else r4_bad="$r4_bad $w:$st"; failures=$((failures + 1)); fi
  done
  st=PASS; [ -z "$r4_bad" ] || st="FAIL($r4_bad )"
  line="$(printf 'InWidth=%s..%s R4 ABC iprove, %s/%s widths %-7s %4ss' "$(echo $rc_mod_widths | cut -d' ' -f1)" \
    "$(echo $rc_mod_widths | rev | cut -d' ' -f1 | rev)" "$r4_pass" "$(echo $rc_mod_widths | wc -w)" "$st" "$(( $(date +%s) - r4_start ))")"
  echo "  raycast $line   $(rc_describe R4)"
  rc_summary+=("$line")
fi

echo
echo "formal summary (logs and SMT2 in $out):"
if [ "$run_single" = 1 ]; then
  for g in $groups COVER; do echo "  $g: $(describe "$g")"; done
  printf '  %s\n' "${summary[@]}"
fi
if [ "$run_il" = 1 ]; then
  echo "  interleaved core (S = ray slots):"
  for g in MUL MULX DATAPATH COVER; do echo "    $g: $(il_describe "$g")"; done
  printf '    %s\n' "${il_summary[@]}"
fi
if [ "$run_imp" = 1 ]; then
  echo "  improved core, the shading stage:"
  for g in WIDTHS S1 S2 S3; do echo "    $g: $(shade_describe "$g")"; done
  printf '    %s\n' "${imp_summary[@]}"
fi
if [ "$run_rc" = 1 ]; then
  echo "  ray-casting core, the interpolator:"
  for g in R1 R2 R3 R4; do echo "    $g: $(rc_describe "$g")"; done
  printf '    %s\n' "${rc_summary[@]}"
fi
if [ "$failures" -ne 0 ]; then
  echo "formal: $failures run(s) did not pass (see the .log files; a FAIL log names the assertion)" >&2
  exit 1
fi
if [ "$run_single" = 1 ]; then
  echo "formal: all properties proved (BMC and induction) at B = $(echo $widths | tr ' ' ',')"
fi
if [ "$run_imp" = 1 ]; then
  echo "formal: the improved core's shading stage proved equal to the contract (ABC$([ "$shade_z3" = 1 ] && echo ' and z3')) for every input, at every B = 8..16"
fi
if [ "$run_rc" = 1 ]; then
  echo "formal: the ray-casting interpolator's composition proved (ABC) at VOX:SIGNED = $rc_configs, its algebra (z3), its lerp at every weight for InWidth = $(echo $rc_lerp_widths | tr ' ' ',') (BDD) and modulo its width with every input free for InWidth = $(echo $rc_mod_widths | tr ' ' ',') (ABC)"
fi
if [ "$run_il" = 1 ]; then
  echo "formal: interleaved core proved (BMC and induction): multiplier at B = $(echo $il_mul_widths | tr ' ' ',')$([ -n "$il_mulx_widths" ] && echo " (exhaustively at $(echo $il_mulx_widths | tr ' ' ','))"), datapath at B:slots = $(for c in $il_configs; do printf '%s:%s ' "${c%%:*}" $((1 << ${c##*:})); done)"
fi
