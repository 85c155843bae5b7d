#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make compat VERILATOR_ROOT=DIR: vrc built against another Verilator in its
# own build folder, and the RTL, simulation, board, engine and bit-exact
# tests run there (the tests that need only vrc's own code and models).
#
# Usage: scripts/compat.sh VERILATOR_ROOT [BUILD_DIR]   (default build-verilator-VERSION)
#   VERILATOR_ROOT  a Verilator tree (bin/verilator, verilator-config.cmake),
#                   e.g. the release in shared/tools unpacked.
# Env:   VRC_COMPAT_WIDTHS   RTL widths to build (default all, 8 to 16, as make
#                            test: some bit-exact tests cover every width)
#        JOBS                parallel build jobs (default: nproc)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
vroot="${1:-}"
build="${2:-}"
jobs="${JOBS:-$(nproc)}"
widths="${VRC_COMPAT_WIDTHS:-8;9;10;11;12;13;14;15;16}"
min="$(sed -n 's/^set(VRC_MIN_VERILATOR \([0-9.]*\)).*/\1/p' "$root/CMakeLists.txt")"

fail() { echo "compat: $*" >&2; exit 1; }
[ -n "$vroot" ] || fail "VERILATOR_ROOT is not set (make compat VERILATOR_ROOT=DIR)"
[ -d "$vroot" ] || fail "VERILATOR_ROOT=$vroot: no such folder"
vroot="$(cd "$vroot" && pwd)"
[ -x "$vroot/bin/verilator" ] && [ -f "$vroot/verilator-config.cmake" ] ||
  fail "VERILATOR_ROOT=$vroot: no Verilator there (bin/verilator and verilator-config.cmake)"
ver="$(VERILATOR_ROOT="$vroot" "$vroot/bin/verilator" --version 2>/dev/null | awk '{print $2; exit}')" ||
  fail "VERILATOR_ROOT=$vroot: bin/verilator --version failed"
[[ "$ver" =~ ^[0-9]+\.[0-9]+$ ]] || fail "VERILATOR_ROOT=$vroot: cannot read its version ('$ver')"
if [ "$(printf '%s\n%s\n' "$min" "$ver" | sort -V | head -n 1)" != "$min" ]; then
  fail "VERILATOR_ROOT=$vroot: Verilator $ver is older than $min, the oldest vrc supports"
fi

[ -n "$build" ] || build="$root/build-verilator-$ver"
export VERILATOR_ROOT="$vroot"
echo "compat: Verilator $ver at $vroot, build folder $build, widths $widths"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -Dverilator_DIR="$vroot" \
  -DVRC_RTL_WIDTHS="$widths" > "$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
grep -q "vrc: Verilator $ver " "$build/configure.log" ||
  fail "the build folder $build was configured with another Verilator (see $build/configure.log)"

targets=(vrc sim_board_tests rtl_block_tests interleaved_tests rtl_engine_tests
         rtl_il_engine_tests compare_tests core_tests software_tests systemc_paper_tests
         systemc_improved_tests systemc_tlm_tests systemc_kernel_tests
         sim_board_anchor_tests software_anchor_tests parallel_tests rtl_imp_shade_tests
         shade_render_tests shade_simd_tests rtl_imp_tests rc_fpga_sim)
# The Python module when this build has one: the install rules (package
# tests) and python_bindings need it. (Not grep -q: under pipefail its early
# exit would fail the pipeline.)
if cmake --build "$build" --target help | grep -w vrc_python > /dev/null; then
  targets+=(vrc_python)
fi
bash "$root/scripts/build.sh" "$build" -j "$jobs" --target "${targets[@]}"
# Only what was built (gtest_discover_tests names the rest *_NOT_BUILT), and
# none of the flows that do not involve Verilator's C++ (lint, formal, FPGA,
# browser, fuzzers) or need the real volumes; nor the docs' examples, which
# show what Debian's Verilator prints (coverage counts points differently
# from one release to the next: docs/CLI.md's regress --coverage line).
cd "$build"
ctest --output-on-failure -j "$jobs" -E '_NOT_BUILT$' \
  -LE 'data|browser|fpga|verif|fuzz|lint|perf|io|docs'
echo "compat: Verilator $ver passed"
