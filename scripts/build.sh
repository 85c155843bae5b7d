#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# cmake --build BUILD ARGS..., once more when the first stopped because a
# Verilated model's list of sources changed (cmake/verilator_guard.sh.in
# leaves BUILD/.vrc_relist): the second build reconfigures with the new
# list. Any other failure is the build's own.
#
# Usage: scripts/build.sh BUILD [cmake --build arguments...]
set -uo pipefail
build="$1"
shift
rm -f "$build/.vrc_relist"
cmake --build "$build" "$@" && exit 0
rc=$?
if [ -f "$build/.vrc_relist" ]; then
  rm -f "$build/.vrc_relist"
  echo "== build: a Verilated model's list of sources changed; building again with the new list" >&2
  exec cmake --build "$build" "$@"
fi
exit "$rc"
