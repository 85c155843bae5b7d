#!/usr/bin/env bash
# Installs the Debian 12 packages vrc needs; only what is missing.
#   install-deps.sh minimal   build and run vrc (make demo, make package)
#   install-deps.sh [full]    and test it: GoogleTest, the browser test's
#                             Chromium and npm, Yosys, Icarus, the FPGA flow,
#                             fuzzing, the real scans' tools, ffmpeg (make test,
#                             vrc orbit --mp4, ...)
# Called by the Makefile's deps and deps-minimal targets.
set -euo pipefail
set_name=${1:-full}

minimal=(
  build-essential cmake pkg-config git ccache python3
  verilator
  libsystemc-dev
  libopenimageio-dev libpng-dev
  libcli11-dev nlohmann-json3-dev zlib1g-dev libbz2-dev libnifti2-dev
  libcpp-httplib-dev  # the viewer, vrc serve (-DVRC_BUILD_VIEWER=OFF needs none)
  gnuplot-nox         # vrc sheet, histogram and map plots
  pybind11-dev python3-dev  # the Python module (-DVRC_BUILD_PYTHON=OFF needs neither)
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

case $set_name in
  minimal) packages=("${minimal[@]}") ;;
  full) packages=("${full[@]}") ;;
  *) echo "install-deps: '$set_name': minimal or full" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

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
