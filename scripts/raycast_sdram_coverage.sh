#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make coverage's raycast_sdram harness (scripts/coverage.sh): the board
# SDRAM's controller (rtl/raycast/vrc_rc_sdram.sv) and its protocol checker
# (vrc_rc_sdram_check.sv, inside the controller under VRC_ASSERT) with line
# and toggle coverage, through their existing tests:
#   1. tests/raycast/sdram_ctrl_test.cc and sdram_ctrl_cl3_test.cc: the
#      controller at CL 2 (133 MHz) and CL 3 (143 MHz) against the chip model
#      and its checker (sim/sdram/), every read checked against a shadow
#      memory (random traffic over few and over all rows, sequential streams,
#      refresh while idle, the unaligned request, read after write);
#   2. the checker's self-test (vrc_rc_sdram_check_tb, which CTest
#      rc_sdram_check runs under Icarus): a legal sequence raising nothing,
#      then each rule broken alone and raising only its own bit, Verilated
#      with --timing (tests/raycast/sdram_check_cov_main.cc), passing on the
#      same lines as tests/raycast/sdram_check.sh.
# Every model's counts go to DAT_DIR, merged into DAT_DIR/merged.dat.
# Usage: scripts/raycast_sdram_coverage.sh ROOT BUILD OUT DAT_DIR
# Env:   VRC_SEED (the random traffic's seed)
set -euo pipefail
root="$1" build="$2" out="$3" dat="$4"
sdram_lib="$build/sim/sdram/libvrc_sdram.a"
if [ ! -f "$sdram_lib" ]; then
  echo "raycast_sdram_coverage: $sdram_lib: no vrc_sdram (cmake --build $build --target vrc_sdram)" >&2
  exit 2
fi
rm -rf "$out" "$dat" && mkdir -p "$out" "$dat"
vroot="$(verilator --getenv VERILATOR_ROOT)"
rc="$root/rtl/raycast"
rtl=("$root/rtl/vrc.vlt" "$rc/vrc_rc_sdram_check.sv" "$rc/vrc_rc_sdram.sv")
cov=(--coverage-line --coverage-toggle --assert +define+VRC_ASSERT)
model() {  # PREFIX [params...]
  local prefix="$1"
  shift
  verilator --cc -Wall -Wno-fatal -O1 --x-assign fast --x-initial fast "${cov[@]}" \
    --top-module vrc_rc_sdram --prefix "$prefix" -Mdir "$out/$prefix" "$@" "${rtl[@]}" > /dev/null
  make -s -C "$out/$prefix" -f "$prefix.mk" "${prefix}__ALL.a" > /dev/null
}
model Vvrc_rc_sdram
model Vvrc_rc_sdram_cl3 -GClkPeriodPs=7000 -GCasLatency=3
inc=(-I"$root" -I"$vroot/include" -I"$vroot/include/vltstd")
vsrc=("$vroot/include/verilated.cpp" "$vroot/include/verilated_threads.cpp"
      "$vroot/include/verilated_cov.cpp")
g++ -std=c++17 -O1 -DVM_COVERAGE=1 "${inc[@]}" -I"$out/Vvrc_rc_sdram" -I"$out/Vvrc_rc_sdram_cl3" \
  "$root/tests/raycast/sdram_ctrl_test.cc" "$root/tests/raycast/sdram_ctrl_cl3_test.cc" \
  "${vsrc[@]}" "$out/Vvrc_rc_sdram/Vvrc_rc_sdram__ALL.a" \
  "$out/Vvrc_rc_sdram_cl3/Vvrc_rc_sdram_cl3__ALL.a" "$sdram_lib" -lz -lgtest -lgtest_main \
  -pthread -o "$out/sdram_ctrl_cov"
VRC_SEED="${VRC_SEED:-1}" VRC_COVERAGE_DIR="$dat" "$out/sdram_ctrl_cov" --gtest_brief=1

# The checker's self-test: its cases break each rule on purpose, so their
# $error lines are expected (+verilator+error+limit keeps the run going);
# each case checks which rule fired.
verilator --cc --exe --build -j 2 --timing -Wno-fatal -Wno-TIMESCALEMOD -O1 "${cov[@]}" \
  --top-module vrc_rc_sdram_check_tb --prefix Vsdram_check_tb -Mdir "$out/check_tb" \
  -o sdram_check_cov "$rc/vrc_rc_sdram_check.sv" "$rc/vrc_rc_sdram.sv" \
  "$root/tests/raycast/vrc_rc_sdram_check_tb.sv" "$root/tests/raycast/sdram_check_cov_main.cc" \
  > "$out/check_tb_build.log" 2>&1 || { tail -n 30 "$out/check_tb_build.log" >&2; exit 1; }
"$out/check_tb/sdram_check_cov" "$dat/check_tb.dat" +verilator+error+limit+1000000 \
  > "$out/check_tb.log" 2>&1 || { tail -n 30 "$out/check_tb.log" >&2; exit 1; }
grep -E '^  case|^sdram|MISMATCH' "$out/check_tb.log"
if grep -q MISMATCH "$out/check_tb.log" ||
   ! grep -q 'every rule fires alone' "$out/check_tb.log"; then
  echo "raycast_sdram_coverage: the checker's self-test failed (log: $out/check_tb.log)" >&2
  exit 1
fi
verilator_coverage --write "$dat/merged.dat" "$dat"/*.dat > /dev/null
