#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian 12 packages vrc needs; only what is missing.
#   install-deps.sh demo      build vrc and run make demo (PNG only: no OpenImageIO)
#   install-deps.sh minimal   build and run vrc, every format (make install, make package)
#   install-deps.sh [full]    and test it: GoogleTest, the browser test's
#                             Chromium and npm, Yosys, Icarus, the FPGA flow,
#                             fuzzing, the real scans' tools, ffmpeg (make test,
#                             vrc orbit --mp4, ...)
#   install-deps.sh peer      make bench-peer: VTK 9.1's Python module (the fixed-point
#                             ray caster vrc is timed against), numpy, and Xvfb for
#                             VTK's offscreen render window (no display needed)
#   install-deps.sh check     installs nothing: says what is missing, and exits
#                             1 when a package the build cannot do without is
#                             (plain `make` and `make build`)
# Called by the Makefile: `make deps` installs, `make demo` and `make test`
# install what they need, `make` and `make build` only check.
set -euo pipefail
set_name=${1:-full}

demo=(
  build-essential cmake pkg-config git ccache python3
  verilator
  libsystemc-dev
  libpng-dev
  libcli11-dev nlohmann-json3-dev zlib1g-dev libbz2-dev libnifti2-dev
  libcpp-httplib-dev  # the viewer, vrc serve (-DVRC_BUILD_VIEWER=OFF needs none)
  gnuplot-nox         # vrc sheet, histogram and map plots
  # The Python module (-DVRC_BUILD_PYTHON=OFF needs neither). Not built by
  # the demo, but it makes every object position-independent: a build
  # configured without it would compile everything again once it came.
  pybind11-dev python3-dev
)
minimal=(
  "${demo[@]}"
  # The image module (TIFF, EXR, reading images): some 270 packages, 230 MB,
  # that the demo (PNG only) does without.
  libopenimageio-dev
  file  # make package: CPack's dpkg-shlibdeps step needs it (missing on a minimal Debian)
)
full=(
  "${minimal[@]}"
  yosys iverilog
  openimageio-tools
  liblz4-dev  # the FST writer of newer Verilators (make compat with 5.050)
  libgtest-dev libgmock-dev
  chromium nodejs
  z3 clang libclang-rt-14-dev
  nextpnr-ice40 fpga-icestorm
  gtkwave time
  python3-nibabel
  python3-numpy  # the Python module's arrays and its test
  openmpi-bin libopenmpi-dev  # mpirun -n N vrc render and regress (VRC_WITH_MPI)
  ffmpeg      # vrc orbit --mp4 (started as a program; ffprobe for its test)
)
# make bench-peer (scripts/bench_peer.py), on top of what builds vrc's Python
# module: Debian's VTK links X11 and OpenGL, so its render window needs a
# display; xvfb-run (xvfb, xauth) gives it one.
peer=(
  python3-vtk9 python3-numpy
  xvfb xauth
)

# Of the minimal set, what CMake cannot configure or build without (the rest
# is speed, a command's extra or the optional Python module).
required=(
  build-essential cmake pkg-config
  verilator
  libsystemc-dev
  libpng-dev
  libcli11-dev nlohmann-json3-dev zlib1g-dev libbz2-dev libnifti2-dev
  libcpp-httplib-dev
)

# The packages of "$@" that are not installed, one a line.
not_installed() {
  local p
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      echo "$p"
    fi
  done
}

case $set_name in
  demo) packages=("${demo[@]}") ;;
  minimal) packages=("${minimal[@]}") ;;
  full) packages=("${full[@]}") ;;
  peer) packages=("${peer[@]}") ;;
  check)
    if ! command -v dpkg-query >/dev/null 2>&1; then
      echo "install-deps check: no dpkg-query (not Debian): the packages are not checked" >&2
      exit 0
    fi
    mapfile -t need < <(not_installed "${required[@]}")
    mapfile -t opt < <(not_installed "${minimal[@]}" | grep -vxF -f <(printf '%s\n' "${required[@]}"))
    mapfile -t tests < <(not_installed "${full[@]}" | grep -vxF -f <(printf '%s\n' "${minimal[@]}"))
    if [ ${#opt[@]} -gt 0 ]; then
      echo "install-deps check: optional, not installed: ${opt[*]} (make deps installs them)" >&2
    fi
    if [ ${#tests[@]} -gt 0 ]; then
      echo "install-deps check: for the tests, not installed: ${tests[*]} (make test installs them)" >&2
    fi
    if [ ${#need[@]} -gt 0 ]; then
      echo "install-deps check: the build needs ${need[*]}: run \`make deps\` (or DEPS=minimal make deps)" >&2
      exit 1
    fi
    exit 0 ;;
  *) echo "install-deps: '$set_name': demo, minimal, full, peer or check" >&2; exit 2 ;;
esac

mapfile -t missing < <(not_installed "${packages[@]}")

# npm for the browser test's playwright-core; some nodejs builds bundle it.
if [ "$set_name" = full ] && ! command -v npm >/dev/null 2>&1; then missing+=(npm); fi

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps ($set_name): installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
