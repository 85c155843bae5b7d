#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The build's Verilator guard (cmake/verilator_guard.sh.in, docs/VERILATOR.md
# "A list that changed"): in a build whose Verilated list of sources changed
# it updates the configured copy, leaves the mark and stops with exit 3; with
# the same list, or at configure time (other arguments than the recorded
# ones), it passes Verilator's exit status through and changes nothing.
# Verilator runs for real (`--version`, which writes nothing).
#
# Usage: verilator_guard_test.sh GUARD WORKDIR
set -uo pipefail
guard="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work/m"
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1" >&2; fail=1; fi; }
export VRC_RELIST_MARK="$work/mark"
args=(--prefix Vt --Mdir "$work/m" --version)
record() { local c="$guard"; for a in "$@"; do c="$c;$a"; done; printf '%s' "$c" > "$work/m/verilator_args.txt"; }

# 1. A build, the list unchanged: exit 0, no mark.
printf 'set(Vt_CLASSES_FAST a.cpp)\n' > "$work/m/Vt.cmake"
cp "$work/m/Vt.cmake" "$work/m/Vt_copy.cmake"
record "${args[@]}"
"$guard" "${args[@]}" > "$work/1.out" 2> "$work/1.err"
rc=$?
check "same list: exit 0 (got $rc)" '[ "$rc" = 0 ]'
check "same list: no mark" '[ ! -e "$work/mark" ]'

# 2. A build, the list changed: exit 3, the copy is the new list, the mark,
# one line naming the model.
printf 'set(Vt_CLASSES_FAST a.cpp b.cpp)\n' > "$work/m/Vt.cmake"
"$guard" "${args[@]}" > "$work/2.out" 2> "$work/2.err"
rc=$?
check "changed list: exit 3 (got $rc)" '[ "$rc" = 3 ]'
check "changed list: the copy updated" 'cmp -s "$work/m/Vt.cmake" "$work/m/Vt_copy.cmake"'
check "changed list: the mark" '[ -e "$work/mark" ]'
check "changed list: a line naming the model" 'grep -q "^vrc: Vt: Verilator wrote another list" "$work/2.err"'
rm -f "$work/mark"

# 3. Configure time (the recorded command is another one): exit 0, the copy
# left for verilate() to replace, no mark.
printf 'set(Vt_CLASSES_FAST a.cpp b.cpp c.cpp)\n' > "$work/m/Vt.cmake"
record --prefix Vt --Mdir "$work/m" --other-args
"$guard" "${args[@]}" > "$work/3.out" 2> "$work/3.err"
rc=$?
check "configure time: exit 0 (got $rc)" '[ "$rc" = 0 ]'
check "configure time: the copy unchanged" '! cmp -s "$work/m/Vt.cmake" "$work/m/Vt_copy.cmake"'
check "configure time: no mark" '[ ! -e "$work/mark" ]'

# 4. Verilator's own failure is passed through, before any comparison.
record --prefix Vt --Mdir "$work/m" --no-such-option
"$guard" --prefix Vt --Mdir "$work/m" --no-such-option > "$work/4.out" 2> "$work/4.err"
rc=$?
check "Verilator's error passed through (got $rc)" '[ "$rc" != 0 ] && [ "$rc" != 3 ]'
check "Verilator's error: no mark" '[ ! -e "$work/mark" ]'

[ "$fail" = 0 ] && echo "verilator guard: 4 cases pass"
exit "$fail"
