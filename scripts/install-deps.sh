#!/usr/bin/env bash
# Installs the Debian 12 packages vrc builds and tests with; only what is missing.
# Called by the Makefile's `deps` target (and so by `make demo`, `make test`).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ccache
  verilator yosys iverilog
  libsystemc-dev
  libopenimageio-dev openimageio-tools libpng-dev
  libcli11-dev nlohmann-json3-dev zlib1g-dev
  liblz4-dev  # the FST writer of newer Verilators (make compat with 5.050)
  libgtest-dev libgmock-dev
  gnuplot-nox
  libcpp-httplib-dev chromium nodejs
  z3 clang libclang-rt-14-dev
  nextpnr-ice40 fpga-icestorm python3
  gtkwave time
  python3-nibabel libbz2-dev libnifti2-dev
  openmpi-bin libopenmpi-dev  # mpirun -n N vrc render (VRC_WITH_MPI)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

# npm for the browser test's playwright-core; some nodejs builds bundle it.
if ! command -v npm >/dev/null 2>&1; then missing+=(npm); fi

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
