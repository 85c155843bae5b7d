#!/usr/bin/env bash
# The main job: the 1998 paper's test sphere (Figure 8: 128^3, 16-bit, radius
# 64, inside 60000, outside 10000) rendered by the simulated hardware and by
# software, and the raw accumulators of the two compared integer for integer.
set -euo pipefail
vrc=$1
out=$2
mkdir -p "$out"

echo "== generating the paper's sphere (128^3, 16 bits) and a map table"
"$vrc" generate sphere --size 128 -o "$out/sphere.vdt"
"$vrc" map preset spectral --bits 16 -o "$out/spectral.vmt"

echo "== rendering with the RTL engine (Verilated coprocessor over emulated PCI)"
"$vrc" render "$out/sphere.vdt" --map "$out/spectral.vmt" --engine rtl \
  -o "$out/sphere_rtl.png" --accum-out "$out/sphere_rtl.raw" --json
echo "== rendering with the fixed-point software engine"
"$vrc" render "$out/sphere.vdt" --map "$out/spectral.vmt" --engine software \
  -o "$out/sphere_software.png" --accum-out "$out/sphere_software.raw" --json
echo "== rendering at maximum quality (double precision)"
"$vrc" render "$out/sphere.vdt" --map "$out/spectral.vmt" --quality maximum \
  -o "$out/sphere_maximum.png"

if cmp -s "$out/sphere_rtl.raw" "$out/sphere_software.raw"; then
  n=$(( $(stat -c %s "$out/sphere_rtl.raw") / 8 ))
  echo "== RTL and software accumulators are identical, integer for integer ($n pixels x 4 accumulators)"
else
  echo "== RTL and software accumulators DIFFER" >&2
  exit 1
fi
echo "pictures: $out/sphere_rtl.png $out/sphere_software.png $out/sphere_maximum.png"
