#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make lint: the static checks of rtl/.
#
#  1. `verilator --lint-only -Wall` of every core (rtl/vrc_files.f, and the
#     file lists under rtl/il, rtl/improved, rtl/fpga when they exist), at
#     B = 8, 12 and 16, with and without the VRC_ASSERT assertions, and for
#     the single, interleaved and improved cores also with the simulation-only fault
#     port (VRC_FAULT, and the single core's expected-value port
#     VRC_EXPECT: the checked model flavour, sim/board.h). Waivers
#     live only in .vlt files (rtl/*.vlt and the sub-folders' own), each with
#     its reason; nothing here passes a -Wno.
#  2. Yosys 0.23: generic `synth` and `synth_ice40` of every core's top at
#     the same widths. Fails on any Yosys warning, on any latch that
#     proc_dlatch infers, and on any latch cell left after `proc`.
#     The render flavour's simulation-only tops (sim/tick/) get the same
#     Verilator check, without Yosys.
#  3. scripts/check_public_api.sh: no file names Verilator's generated
#     internals (vrc uses its documented API only).
#
# Usage: scripts/lint.sh [OUT_DIR]   (logs go to OUT_DIR, default build/lint)
# Env:   VRC_LINT_WIDTHS="8 12 16"   the widths to check
#        VRC_LINT_CORES="core il"    only these cores (default: all found)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/build/lint}"
widths="${VRC_LINT_WIDTHS:-8 12 16}"
rtl="$root/rtl"
mkdir -p "$out"

for tool in verilator yosys; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "lint: $tool not found; run scripts/install-deps.sh (Debian package $tool)" >&2
    exit 2
  fi
done

# The sources of one file list, one path a line: an entry is taken relative
# to the list's own folder if it is there, else relative to rtl/ (the
# sub-cores name the shared blocks that way). Comments and + options skipped.
list_sources() {
  local list="$1" dir line
  dir="$(dirname "$list")"
  while IFS= read -r line || [ -n "$line" ]; do
    line="${line%%//*}"
    line="$(echo "$line" | xargs)"
    case "$line" in ''|'#'*|'+'*|'-'*) continue ;; esac
    if [ -f "$dir/$line" ]; then
      echo "$dir/$line"
    elif [ -f "$rtl/$line" ]; then
      echo "$rtl/$line"
    else
      echo "lint: $list: no such source '$line'" >&2
      return 1
    fi
  done < "$list"
}

# Cores: "name|top|file list". The single core first; each sub-core is the
# shared blocks plus its own list, whose last entry is its top module.
cores=("core|vrc_top|$rtl/vrc_files.f")
skipped=()
for sub in il improved fpga raycast; do
  [ -d "$rtl/$sub" ] || continue
  if ! compgen -G "$rtl/$sub/*.f" > /dev/null; then
    compgen -G "$rtl/$sub/*.sv" > /dev/null && skipped+=("rtl/$sub: no *.f file list, not checked")
    continue
  fi
  for list in "$rtl/$sub"/*.f; do
    [ -f "$list" ] || continue
    last="$(list_sources "$list" | tail -n 1)"
    cores+=("$sub|$(basename "$last" .sv)|$list")
  done
done

failures=0
summary=()
note() { summary+=("$(printf '%-9s %-13s %-34s %s' "$1" "$2" "$3" "$4")"); }

for entry in "${cores[@]}"; do
  IFS='|' read -r name top list <<< "$entry"
  if [ -n "${VRC_LINT_CORES:-}" ] && [[ " $VRC_LINT_CORES " != *" $name "* ]]; then
    continue
  fi
  # Shared blocks first, then the core's own, each file once.
  mapfile -t files < <({ list_sources "$rtl/vrc_files.f"; list_sources "$list"; } | awk '!seen[$0]++')
  vlts=("$rtl"/*.vlt)
  if [ "$name" != core ]; then
    for v in "$(dirname "$list")"/*.vlt; do [ -f "$v" ] && vlts+=("$v"); done
  fi
  has_width=0
  grep -qE 'parameter +int( +unsigned)? +AccWidth' "$(printf '%s\n' "${files[@]}" | grep "/$top.sv$")" && has_width=1
  core_widths="$widths"
  [ "$has_width" = 1 ] || core_widths="default"

  for w in $core_widths; do
    gflag=(); [ "$w" = default ] || gflag=(-GAccWidth="$w")
    modes="off on"
    # cover: the functional cover points of the coverage model (vrc regress --coverage).
    case "$top" in
      vrc_top) modes="off on fault cover" ;;
      vrc_top_il|vrc_imp_top|vrc_rc_top) modes="off on fault" ;;
    esac
    for asserts in $modes; do
      dflag=()
      [ "$asserts" = on ] && dflag=(+define+VRC_ASSERT)
      [ "$asserts" = fault ] && dflag=(+define+VRC_ASSERT +define+VRC_FAULT +define+VRC_EXPECT)
      [ "$asserts" = cover ] && dflag=(+define+VRC_ASSERT +define+VRC_FUNC_COVER)
      log="$out/verilator_${top}_b${w}_assert_${asserts}.log"
      if verilator --lint-only -Wall "${gflag[@]}" "${dflag[@]}" --top-module "$top" \
           "${vlts[@]}" "${files[@]}" > "$log" 2>&1 && [ ! -s "$log" ]; then
        note "$name" "$top" "verilator -Wall B=$w asserts=$asserts" ok
      else
        note "$name" "$top" "verilator -Wall B=$w asserts=$asserts" "FAIL ($log)"
        sed 's/^/    /' "$log" | head -n 20 >&2
        failures=$((failures + 1))
      fi
    done

    flows="synth synth_ice40"
    # The whole ray-casting core (issue 29): its blocks are synthesised on
    # their own above, at every width the single core's datapath; the core
    # itself (about 270,000 generic cells, minutes of Yosys) once, generic
    # synth at the first width, so that the check stays inside its timeout.
    if [ "$top" = vrc_rc_top ]; then
      flows=""
      [ "$w" = "${core_widths%% *}" ] && flows="synth"
    fi
    for flow in $flows; do
      log="$out/yosys_${top}_b${w}_${flow}.log"
      chparam=""; [ "$w" = default ] || chparam="-chparam AccWidth $w"
      flatten=""; [ "$flow" = synth ] && flatten="-flatten"
      # After proc, no latch cell may exist (synth_ice40 would otherwise turn
      # latches into LUT loops, hiding them from the final statistics).
      script="read_verilog -sv ${files[*]}; hierarchy -check -top $top $chparam;
              proc; select -assert-none t:\$dlatch t:\$adlatch t:\$dlatchsr t:\$_DLATCH_* t:\$_DLATCHSR_*;
              $flow $flatten -top $top; check -assert; stat"
      status=ok
      if ! nice -n 10 yosys -q -l "$log" -p "$script" > /dev/null 2>&1; then
        status="FAIL: yosys error ($log)"
      fi
      # Yosys prints its warnings as "Warning: ..."; ABC's own
      # "ABC: Warning: The network is combinational" is ABC noting that a
      # partition it was handed has no flip-flops (synth_ice40 runs abc on
      # each combinational cone), not a Yosys warning about the design.
      warns="$(grep 'Warning' "$log" | grep -v '^ABC: Warning: The network is combinational' || true)"
      latches="$(grep 'Latch inferred' "$log" || true)"
      if [ -n "$warns" ]; then status="FAIL: warnings ($log)"; fi
      if [ -n "$latches" ]; then status="FAIL: latch inferred ($log)"; fi
      if [ "$status" = ok ]; then
        cells="$(awk '/=== '"$top"' ===/{f=1} f&&/Number of cells:/{print $4; exit}' "$log")"
        note "$name" "$top" "yosys $flow B=$w" "ok ($cells cells, 0 latches, 0 warnings)"
      else
        note "$name" "$top" "yosys $flow B=$w" "$status"
        [ -n "$warns" ] && echo "$warns" | sed 's/^/    /' | head -n 20 >&2
        [ -n "$latches" ] && echo "$latches" | sed 's/^/    /' | head -n 20 >&2
        failures=$((failures + 1))
      fi
    done
  done
done

# The render flavour's simulation-only tops (sim/tick/): never synthesised,
# so Verilator only, at the same widths, on each core they wrap.
for tick in "core|vrc_top_tick|$rtl/vrc_files.f" "il|vrc_top_il_tick|$rtl/il/vrc_il_files.f" \
            "raycast|vrc_rc_top_tick|$rtl/raycast/vrc_rc_files.f"; do
  IFS='|' read -r name top list <<< "$tick"
  [ -f "$list" ] || continue
  mapfile -t files < <({ list_sources "$rtl/vrc_files.f"; list_sources "$list"; } | awk '!seen[$0]++')
  vlts=("$rtl"/*.vlt)
  if [ "$name" != core ]; then
    for v in "$(dirname "$list")"/*.vlt; do [ -f "$v" ] && vlts+=("$v"); done
  fi
  for w in $widths; do
    log="$out/verilator_${top}_b${w}.log"
    if verilator --lint-only -Wall -GAccWidth="$w" --top-module "$top" -I"$root/sim/tick" \
         "${vlts[@]}" "${files[@]}" "$root/sim/tick/$top.sv" > "$log" 2>&1 && [ ! -s "$log" ]; then
      note "$name" "$top" "verilator -Wall B=$w (sim only)" ok
    else
      note "$name" "$top" "verilator -Wall B=$w (sim only)" "FAIL ($log)"
      sed 's/^/    /' "$log" | head -n 20 >&2
      failures=$((failures + 1))
    fi
  done
done

if bash "$root/scripts/check_public_api.sh" "$root" > "$out/public_api.log" 2>&1; then
  note all - "Verilator public API only" ok
else
  note all - "Verilator public API only" "FAIL ($out/public_api.log)"
  sed 's/^/    /' "$out/public_api.log" | head -n 20 >&2
  failures=$((failures + 1))
fi

echo
echo "lint summary (logs in $out):"
printf '  %s\n' "${summary[@]}"
for note in "${skipped[@]}"; do echo "  NOTE $note"; done
if [ "$failures" -ne 0 ]; then
  echo "lint: $failures check(s) FAILED" >&2
  exit 1
fi
echo "lint: all ${#summary[@]} checks passed"
