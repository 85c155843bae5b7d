#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The voxel cache's fast tests (tests/raycast/layout_test.cc and
# cache_test.cc) built from a tree of its own: the five models of
# tests/raycast/cache.cmake (the blocking cache and the wired core's
# non-blocking one, vrc_rc_cache_nb.sv, each at both sizes, and the
# occupancy map) verilated from TREE, the tests compiled
# against TREE's headers and host/core/volume_layout.cc, the rest of
# host/core linked from BUILD (an unmutated build's libvrc_core.a). What
# scripts/mutate.py runs for a mutant of the cache ("rc_cache"), VRC_SEED=1.
# Lint warnings do not stop it (-Wno-fatal): a mutant must fail a test.
#
# With VRC_CACHE_COVERAGE=DIR (make coverage's raycast_cache harness,
# scripts/coverage.sh), the models have line and toggle coverage and every
# model's counts are written into DIR (tests/rtl/rtl_test_util.h's Dut), then
# merged into DIR/merged.dat.
#
# Usage: scripts/raycast_cache_check.sh TREE BUILD OUT
set -euo pipefail
tree="$1" build="$2" out="$3"
cov_dir="${VRC_CACHE_COVERAGE:-}"
vflags=() cflags=() cov_src=()
if [ -n "$cov_dir" ]; then
  vflags=(--coverage-line --coverage-toggle)
  cflags=(-DVM_COVERAGE=1)
fi
core="$build/host/core/libvrc_core.a"
if [ ! -f "$core" ]; then
  echo "raycast_cache_check: $core: no vrc_core (cmake --build $build --target vrc_core)" >&2
  exit 2
fi
rm -rf "$out" && mkdir -p "$out"
root="$(verilator --getenv VERILATOR_ROOT)"
[ -z "$cov_dir" ] || cov_src=("$root/include/verilated_cov.cpp")
srcs=("$tree/rtl/vrc.vlt")
while IFS= read -r f; do srcs+=("$tree/rtl/raycast/$f"); done < "$tree/rtl/raycast/vrc_rc_cache_files.f"
libs=()
build_model() {  # PREFIX TOP [params...]
  local prefix="$1" top="$2"
  shift 2
  verilator --cc -Wall -Wno-fatal -O1 --assert +define+VRC_ASSERT --x-assign fast --x-initial fast \
    "${vflags[@]}" --top-module "$top" --prefix "$prefix" -Mdir "$out/$prefix" "$@" "${srcs[@]}" > /dev/null
  make -s -C "$out/$prefix" -f "$prefix.mk" "${prefix}__ALL.a" > /dev/null
  libs+=("$out/$prefix/${prefix}__ALL.a")
}
build_model Vrc_cache vrc_rc_cache
build_model Vrc_cache_small vrc_rc_cache -GLX=2 -GLY=2 -GLZ=2
build_model Vrc_cache_occ vrc_rc_cache_occ -GOB=4
srcs+=("$tree/rtl/raycast/vrc_rc_cache_nb.sv")
build_model Vrc_cache_nb vrc_rc_cache_nb
build_model Vrc_cache_nb_small vrc_rc_cache_nb -GLX=2 -GLY=2 -GLZ=2
g++ -std=c++17 -O1 "${cflags[@]}" -I"$tree" -I"$root/include" -I"$root/include/vltstd" \
  -I"$out/Vrc_cache" -I"$out/Vrc_cache_small" -I"$out/Vrc_cache_occ" \
  -I"$out/Vrc_cache_nb" -I"$out/Vrc_cache_nb_small" \
  "$tree/tests/raycast/layout_test.cc" "$tree/tests/raycast/cache_test.cc" \
  "$tree/host/core/volume_layout.cc" "$root/include/verilated.cpp" \
  "$root/include/verilated_threads.cpp" "${cov_src[@]}" "${libs[@]}" "$core" -lz \
  -lgtest -lgtest_main -pthread -o "$out/raycast_cache_check"
if [ -z "$cov_dir" ]; then
  VRC_SEED=1 "$out/raycast_cache_check" --gtest_brief=1
else
  rm -rf "$cov_dir" && mkdir -p "$cov_dir"
  VRC_SEED="${VRC_SEED:-1}" VRC_COVERAGE_DIR="$cov_dir" "$out/raycast_cache_check" --gtest_brief=1
  verilator_coverage --write "$cov_dir/merged.dat" "$cov_dir"/dut_*.dat > /dev/null
fi
