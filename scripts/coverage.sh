#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make coverage: Verilator line, branch and toggle coverage of every module
# under rtl/, per file, through four harnesses that drive the designs by
# their pins, each check every value it reads back against the vectors:
#
#   single       vrc_top (rtl/*.sv) over the local bus, replaying the
#                cross-simulation vectors (gen_vectors.cc: random tables and
#                rays aimed at opacity 0, 1, 127, 128, t = 0, saturation,
#                both roundings), then every register and address bit
#                (tests/cross_sim/coverage_main.cc)
#   interleaved  vrc_top_il (rtl/il/), the same file with -DVRC_COV_IL=1 over
#                the interleaved vectors (gen_vectors --slots 16) and the
#                slot pages
#   improved     vrc_imp_top (rtl/improved/): the table through WINDOW_A,
#                passes of rays streamed two voxels a word in bursts through
#                the FIFO, the image read back from WINDOW_B
#                (tests/cross_sim/coverage_imp_main.cc)
#   fpga         vrc_fpga_top (rtl/fpga/) with either core behind it, the
#                SRAM on its pins (tests/cross_sim/vrc_fpga_cov_top.sv),
#                driven only by the clock, the button and SPI frames
#                (tests/cross_sim/coverage_fpga_main.cc); the single core with
#                SramWait = 2, the interleaved one with SramWait = 7
#   raycast      vrc_rc_top (rtl/raycast/, issue 29): `vrc regress --coverage`
#                of the sweep tests/cross_sim/coverage_raycast_sweep.json on
#                the core's coverage model (sim/board_rc.cmake; the build's
#                vrc, B = VRC_COVERAGE_WIDTHS), every case's accumulators
#                (and MIP values) checked bit for bit against the software
#                engine, and the same of coverage_raycast_grad.json (shaded)
#                on its volumes and on a slab whose gradients reach 65535 in
#                all three components; then rc_cov_harness (tests/cross_sim/coverage_rc_main.cc)
#                on the same model: every register and refusal, the fault
#                block on every bit of each register it reaches, images of
#                32767 pixels a row or a column, a volume 256 long, each
#                frame against the contract; its functional cover points
#                (the datapath's, under VRC_FUNC_COVER) as the other harnesses'
#   raycast_cache  the voxel caches alone (rtl/raycast/vrc_rc_cache*.sv: the
#                FPGA pipeline's blocking cache, which vrc_rc_top does not
#                use, and the core's non-blocking one at both sizes, and the
#                occupancy map): tests/raycast/cache_test.cc and layout_test.cc
#                (random streams against the C++ reference, counters, protocol
#                errors, the whole SDRAM, the extreme shapes at the top of it)
#                on models with coverage (scripts/raycast_cache_check.sh,
#                VRC_CACHE_COVERAGE), the counters run past bit
#                VRC_COV_CACHE_COUNTER_BITS
#   raycast_sdram  the board SDRAM's controller and its protocol checker
#                (rtl/raycast/vrc_rc_sdram*.sv): tests/raycast/sdram_ctrl_test.cc
#                and sdram_ctrl_cl3_test.cc against the chip model, and the
#                checker's self-test (every rule broken alone) under Verilator
#                --timing (scripts/raycast_sdram_coverage.sh)
#   rc_fpga      the ray-casting pipeline's FPGA build (rtl/fpga/vrc_rc_fpga_*.sv:
#                the UP5K wrapper at Part 0, 1 and 2 with the iCE40 primitives'
#                stand-ins, tests/cross_sim/vrc_rc_fpga_cov_top.sv and
#                vrc_ice40_sim.sv), driven by its clock, SPI frames and the
#                SDRAM chip model; every pixel's accumulators, the cache's
#                counters and the front end's signature checked against
#                host/core (tests/cross_sim/rc_fpga_main.cc, CTest
#                verif_rc_fpga without coverage), B = VRC_COV_RC_FPGA_BITS
#
# All coverage files merge into one report (scripts/coverage_report.py): a
# point of a source file is covered when any harness covers it at any width.
# It fails when a file under rtl/ that declares a module has no coverage
# points (outside the scope), when a file's line or branch coverage is below
# 95 % or its toggle coverage below 90 % (per file, not only overall), or
# when a harness's functional cover point is never hit. Uncovered points
# that cannot be reached are waived in tests/cross_sim/coverage_waivers.txt,
# each with its reason; the report lists them.
#
# Writes BUILD/coverage/coverage.json, BUILD/coverage/annotated/ (the
# sources with counts; lines under the threshold marked %000000) and each
# harness's build, vectors, .dat and cover points in BUILD/coverage/HARNESS/.
#
# Usage: scripts/coverage.sh [BUILD]       (default build)
# Env:   VRC_COV_WIDTHS (default 8 12 16), VRC_COV_RAYS (default 300),
#        VRC_COV_FPGA_WIDTHS (default 12), VRC_COV_FPGA_RAYS (default 40: every
#        transfer is an SPI frame of some 500 clocks), VRC_SEED,
#        VRC_COV_HARNESSES (default "single interleaved improved fpga raycast
#        raycast_cache raycast_sdram rc_fpga";
#        a subset leaves files out of the scope, and the report fails on them),
#        VRC_COV_RC_BITS (default 12: the raycast harness's widths, each one
#        of the build's VRC_COVERAGE_WIDTHS), VRC_COV_RC_FPGA_BITS (default 12),
#        VRC_COV_CACHE_COUNTER_BITS (default 18: the caches' counters count to
#        2^18, some 20 s a cache)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
out="$build/coverage"
widths="${VRC_COV_WIDTHS:-8 12 16}"
rays="${VRC_COV_RAYS:-300}"
fpga_widths="${VRC_COV_FPGA_WIDTHS:-12}"
fpga_rays="${VRC_COV_FPGA_RAYS:-40}"
seed="${VRC_SEED:-$(date +%s)}"
harnesses="${VRC_COV_HARNESSES:-single interleaved improved fpga raycast raycast_cache raycast_sdram rc_fpga}"
rc_fpga_bits="${VRC_COV_RC_FPGA_BITS:-12}"
cache_counter_bits="${VRC_COV_CACHE_COUNTER_BITS:-18}"
rc_bits="${VRC_COV_RC_BITS:-12}"
mkdir -p "$out"

for tool in verilator verilator_coverage python3; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "coverage: $tool not found; run scripts/install-deps.sh" >&2
    exit 2
  fi
done
for h in $harnesses; do
  case "$h" in
    single|interleaved|improved|fpga|raycast|raycast_cache|raycast_sdram|rc_fpga) ;;
    *) echo "coverage: VRC_COV_HARNESSES: unknown harness '$h' (single, interleaved, improved, fpga, raycast, raycast_cache, raycast_sdram, rc_fpga)" >&2
       exit 2 ;;
  esac
done

gen="$build/tests/cross_sim/gen_vectors"
if [ ! -x "$gen" ]; then
  bash "$root/scripts/build.sh" "$build" --target gen_vectors -j 2 > "$out/gen_build.log" 2>&1 || {
    cat "$out/gen_build.log" >&2; exit 1; }
fi

rtl="$root/rtl"
tests="$root/tests/cross_sim"
list() { sed -e 's/[[:space:]]*$//' -e '/^$/d' "$1" | sed "s|^|$2/|"; }
mapfile -t core_files < <(list "$rtl/vrc_files.f" "$rtl")
mapfile -t il_files < <(list "$rtl/il/vrc_il_files.f" "$rtl/il")
mapfile -t imp_files < <(list "$rtl/improved/vrc_imp_files.f" "$rtl")
fpga_files=("$rtl/fpga/vrc_fpga_spi.sv" "$rtl/fpga/vrc_fpga_top.sv" "$tests/vrc_fpga_cov_top.sv")
echo "coverage: seed $seed (replay with VRC_SEED=$seed); harnesses: $harnesses"

dats=()
points=()
# One model: $1 name, $2 width, $3 vectors, $4 top, $5 C++ flags, $6 harness
# source, the rest Verilator arguments (parameters, then sources).
run_model() {
  local name="$1" w="$2" vectors="$3" top="$4" cflags="$5" main="$6"
  shift 6
  local dir="$out/$name" obj="$out/$name/obj_b$w"
  mkdir -p "$dir"
  if ! nice -n 10 verilator --cc --exe --build -j 2 -O1 --coverage-line --coverage-toggle \
       --assert +define+VRC_ASSERT -GAccWidth="$w" --top-module "$top" --prefix Vcov \
       -Mdir "$obj" -CFLAGS "-DVRC_COV_BITS=$w -O1 $cflags" -o coverage_model \
       "$rtl/vrc.vlt" "$@" "$main" > "$dir/build_b$w.log" 2>&1; then
    tail -n 30 "$dir/build_b$w.log" >&2
    echo "coverage: $name B=$w: the model does not build (log: $dir/build_b$w.log)" >&2
    exit 1
  fi
  if ! "$obj/coverage_model" "$vectors" "$dir/coverage_b$w.dat" "$dir/points_b$w.json"; then
    echo "coverage: $name B=$w: the harness failed (a read-back differs, see above)" >&2
    exit 1
  fi
  dats+=("$dir/coverage_b$w.dat")
  points+=(--points "$dir/points_b$w.json")
}

vectors() {  # $1 width, $2 rays, $3 file, the rest gen_vectors arguments
  local w="$1" n="$2" file="$3"
  shift 3
  VRC_SEED="$seed" "$gen" --bits "$w" --rays "$n" "$@" -o "$file" 2> "$file.log" || {
    cat "$file.log" >&2; exit 1; }
}

# The ray-casting core: the build's vrc runs the sweep on the coverage model
# of each width of rc_bits (one fresh board a case, merged by vrc regress),
# with the automatic map and an opaque, bright one (coverage_raycast_map.csv,
# its values scaled to the volume's 16 bits: rays that reach A = ONE,
# colours that clamp); the functional cover points, summed over the cases, are the
# harness's.
run_raycast() {
  local vrc="$build/host/vrc" sweep="$tests/coverage_raycast_sweep.json" w dir
  # Always through the build (up to date: a few seconds), so that the
  # coverage model is of these sources.
  nice -n 10 bash "$root/scripts/build.sh" "$build" --target vrc rc_cov_harness -j 2 > "$out/vrc_build.log" 2>&1 || {
    tail -n 30 "$out/vrc_build.log" >&2; echo "coverage: raycast: vrc does not build" >&2; exit 1; }
  for w in $rc_bits; do
    dir="$out/raycast/b$w"
    rm -rf "$dir"
    mkdir -p "$dir"
    # The sweep's generated volume has 16-bit voxels (whatever B), so the map too.
    awk -F, -v m=65535 'NR == 1 { print; next }
      { printf "%d,%s,%s,%s,%s\n", int($1 * m / 4095 + 0.5), $2, $3, $4, $5 }' \
      "$tests/coverage_raycast_map.csv" > "$dir/opaque.csv"
    "$vrc" map from-csv "$dir/opaque.csv" --voxel-bits 16 -o "$dir/opaque.vmt" \
      > "$dir/map.log" 2>&1 || { cat "$dir/map.log" >&2; exit 1; }
    # The sweep, then coverage_raycast_grad.json (shaded views of volumes
    # with sharp edges, sphere:12 and onion:12: gradients of every bit).
    local s sdir
    for s in "$sweep" "$tests/coverage_raycast_grad.json"; do
      sdir="$dir"
      [ "$s" = "$sweep" ] || sdir="$dir/grad"
      mkdir -p "$sdir"
      if ! VRC_SEED="$seed" nice -n 10 "$vrc" regress "$s" --bits "$w" \
           --maps "auto,$dir/opaque.vmt" --coverage --no-progress --out "$sdir" \
           > "$sdir/regress.log" 2>&1; then
        tail -n 30 "$sdir/regress.log" >&2
        echo "coverage: raycast B=$w: vrc regress $(basename "$s") failed (a case differs from the software engine, or no coverage model of B=$w; log: $sdir/regress.log)" >&2
        exit 1
      fi
    done
    # A slab of 136 x 136 x 8 voxels cut by the plane x + y - z = 136
    # (0 below it, 65535 above): central differences of 65535 in all three
    # components, Gz < 0, so that the gradient indices' widest sums (L up to
    # 196605, X + L up to 327675, |G|^2 above 2^33) and remainders toggle;
    # and, seen almost face on, a shaded image of more than 16384 pixels
    # (the gradient's tags, pixel bits 10 .. 14). One case, some 20 s.
    python3 - "$dir/slab.raw" <<'PY'
import array, sys
nx, ny, nz, t = 136, 136, 8, 136
a = array.array("H", bytes(2 * nx * ny * nz))
for z in range(nz):
    for y in range(ny):
        for x in range(nx):
            if x + y - z > t:
                a[(z * ny + y) * nx + x] = 65535
with open(sys.argv[1], "wb") as f:
    f.write(a.tobytes())
PY
    "$vrc" import raw "$dir/slab.raw" --dims 136,136,8 --type u16 -o "$dir/slab.vdt" \
      > "$dir/slab.log" 2>&1 || { cat "$dir/slab.log" >&2; exit 1; }
    mkdir -p "$dir/slab"
    if ! VRC_SEED="$seed" nice -n 10 "$vrc" regress "$tests/coverage_raycast_grad.json" \
         --volumes "$dir/slab.vdt" --views 10,5 --bits "$w" --maps auto --coverage \
         --no-progress --out "$dir/slab" > "$dir/slab/regress.log" 2>&1; then
      tail -n 30 "$dir/slab/regress.log" >&2
      echo "coverage: raycast B=$w: vrc regress of the slab failed (log: $dir/slab/regress.log)" >&2
      exit 1
    fi
    # Then what the sweep cannot reach (tests/cross_sim/coverage_rc_main.cc):
    # the registers and refusals, the fault block on every bit, the largest
    # images, each frame checked against the contract.
    if ! VRC_SEED="$seed" nice -n 10 "$build/tests/cross_sim/rc_cov_harness" \
         "$dir/harness.dat" "$w" > "$dir/harness.log" 2>&1; then
      tail -n 30 "$dir/harness.log" >&2
      echo "coverage: raycast B=$w: rc_cov_harness failed (log: $dir/harness.log)" >&2
      exit 1
    fi
    verilator_coverage --write "$dir/all.dat" "$dir/coverage/merged.dat" \
      "$dir/grad/coverage/merged.dat" "$dir/slab/coverage/merged.dat" "$dir/harness.dat" \
      > /dev/null
    python3 "$root/scripts/coverage_report.py" --user-points "$dir/all.dat" \
      --harness raycast --bits "$w" > "$dir/points.json"
    dats+=("$dir/all.dat")
    points+=(--points "$dir/points.json")
  done
}

run_raycast_cache() {
  local dir="$out/raycast_cache"
  mkdir -p "$dir"
  nice -n 10 bash "$root/scripts/build.sh" "$build" --target vrc_core -j 2 > "$dir/build.log" 2>&1 || {
    tail -n 30 "$dir/build.log" >&2; echo "coverage: raycast_cache: vrc_core does not build" >&2; exit 1; }
  if ! VRC_SEED="$seed" VRC_CACHE_COVERAGE="$dir/dat" \
       VRC_CACHE_COUNTER_BITS="$cache_counter_bits" nice -n 10 \
       bash "$root/scripts/raycast_cache_check.sh" "$root" "$build" "$dir/obj" \
       > "$dir/run.log" 2>&1; then
    tail -n 30 "$dir/run.log" >&2
    echo "coverage: raycast_cache: the cache tests failed (log: $dir/run.log)" >&2
    exit 1
  fi
  dats+=("$dir/dat/merged.dat")
}

# The ray-casting pipeline's FPGA build: tests/cross_sim/rc_fpga_main.cc on
# a coverage model of vrc_rc_fpga_cov_top (the sources as the CTest's,
# tests/cross_sim/CMakeLists.txt), linked against the build's host/core and
# SDRAM chip model.
run_rc_fpga() {
  local dir="$out/rc_fpga" w obj src=() f lib
  mkdir -p "$dir"
  lib="$(cd "$build" && pwd)"
  nice -n 10 bash "$root/scripts/build.sh" "$build" --target vrc_core vrc_sdram -j 2 > "$dir/lib_build.log" 2>&1 || {
    tail -n 30 "$dir/lib_build.log" >&2; echo "coverage: rc_fpga: vrc_core or vrc_sdram does not build" >&2; exit 1; }
  src=("$tests/vrc_rc_fpga_cov.vlt" "$rtl/vrc.vlt" "$rtl/fpga/vrc_rc_fpga.vlt" "${core_files[@]}")
  for f in raycast/vrc_rc_raygen raycast/vrc_rc_lerp raycast/vrc_rc_interp raycast/vrc_rc_cache_ram \
           raycast/vrc_rc_cache_occ raycast/vrc_rc_cache raycast/vrc_rc_sdram raycast/vrc_rc_sdram_check \
           fpga/vrc_fpga_spi fpga/vrc_rc_fpga_table fpga/vrc_rc_fpga_pipe fpga/vrc_rc_fpga_up5k; do
    src+=("$rtl/$f.sv")
  done
  src+=("$tests/vrc_ice40_sim.sv" "$tests/vrc_rc_fpga_cov_top.sv")
  for w in $rc_fpga_bits; do
    obj="$dir/obj_b$w"
    if ! nice -n 10 verilator --cc --exe --build -j 2 -O1 --coverage-line --coverage-toggle \
         --assert +define+VRC_ASSERT -GAccWidth="$w" --top-module vrc_rc_fpga_cov_top \
         --prefix Vrc_fpga_cov -Mdir "$obj" -CFLAGS "-DVRC_COV_BITS=$w -O1 -std=c++17 -I$root" \
         -LDFLAGS "$lib/host/core/libvrc_core.a $lib/sim/sdram/libvrc_sdram.a -lz -pthread" \
         -o coverage_model "${src[@]}" "$tests/rc_fpga_main.cc" > "$dir/build_b$w.log" 2>&1; then
      tail -n 30 "$dir/build_b$w.log" >&2
      echo "coverage: rc_fpga B=$w: the model does not build (log: $dir/build_b$w.log)" >&2
      exit 1
    fi
    if ! VRC_SEED="$seed" "$obj/coverage_model" "$dir/coverage_b$w.dat" > "$dir/run_b$w.log" 2>&1; then
      tail -n 30 "$dir/run_b$w.log" >&2
      echo "coverage: rc_fpga B=$w: the harness failed (a read-back differs, see above)" >&2
      exit 1
    fi
    dats+=("$dir/coverage_b$w.dat")
  done
}

run_raycast_sdram() {
  local dir="$out/raycast_sdram"
  mkdir -p "$dir"
  nice -n 10 bash "$root/scripts/build.sh" "$build" --target vrc_sdram -j 2 > "$dir/build.log" 2>&1 || {
    tail -n 30 "$dir/build.log" >&2; echo "coverage: raycast_sdram: vrc_sdram does not build" >&2; exit 1; }
  if ! VRC_SEED="$seed" nice -n 10 bash "$root/scripts/raycast_sdram_coverage.sh" "$root" \
       "$build" "$dir/obj" "$dir/dat" > "$dir/run.log" 2>&1; then
    tail -n 30 "$dir/run.log" >&2
    echo "coverage: raycast_sdram: the controller's tests or the checker's self-test failed (log: $dir/run.log)" >&2
    exit 1
  fi
  dats+=("$dir/dat/merged.dat")
}

mkdir -p "$out/vectors"
declare -A made
for h in $harnesses; do
  if [ "$h" = raycast ]; then
    run_raycast
    continue
  fi
  if [ "$h" = raycast_cache ]; then
    run_raycast_cache
    continue
  fi
  if [ "$h" = rc_fpga ]; then
    run_rc_fpga
    continue
  fi
  if [ "$h" = raycast_sdram ]; then
    run_raycast_sdram
    continue
  fi
  if [ "$h" = fpga ]; then
    for w in $fpga_widths; do
      v="$out/vectors/fpga_b$w.txt"
      vectors "$w" "$fpga_rays" "$v"
      run_model fpga_single "$w" "$v" vrc_fpga_cov_top "" "$tests/coverage_fpga_main.cc" \
        "-GInterleaved=1'b0" -GSramWait=2 "${core_files[@]}" "${fpga_files[@]}"
      run_model fpga_interleaved "$w" "$v" vrc_fpga_cov_top "-DVRC_COV_FPGA_IL=1" \
        "$tests/coverage_fpga_main.cc" "-GInterleaved=1'b1" -GSramWait=7 \
        "${core_files[@]}" "${il_files[@]}" "${fpga_files[@]}"
    done
    continue
  fi
  for w in $widths; do
    v="$out/vectors/single_b$w.txt"
    [ -n "${made[$w]:-}" ] || vectors "$w" "$rays" "$v"  # single and improved share them
    made[$w]=1
    case "$h" in
      single)
        run_model single "$w" "$v" vrc_top "" "$tests/coverage_main.cc" "${core_files[@]}" ;;
      interleaved)
        vi="$out/vectors/interleaved_b$w.txt"
        vectors "$w" "$rays" "$vi" --slots 16
        run_model interleaved "$w" "$vi" vrc_top_il "-DVRC_COV_IL=1" "$tests/coverage_main.cc" \
          "${core_files[@]}" "${il_files[@]}" ;;
      improved)
        run_model improved "$w" "$v" vrc_imp_top "" "$tests/coverage_imp_main.cc" \
          "${imp_files[@]}" ;;
    esac
  done
done

verilator_coverage --write "$out/merged.dat" "${dats[@]}" > /dev/null
rm -rf "$out/annotated"
verilator_coverage --annotate "$out/annotated" --annotate-all --annotate-min 1 "$out/merged.dat" \
  > "$out/annotate.log" 2>&1
python3 "$root/scripts/coverage_report.py" --rtl "$rtl" --out "$out" \
  --waivers "$tests/coverage_waivers.txt" "${points[@]}" "${dats[@]}"
