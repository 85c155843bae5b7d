#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The installed vrc end to end, with nothing of the build folder: installed
# into a scratch prefix and moved elsewhere (`install`), or packaged with
# CPack and unpacked with dpkg -x (`deb`). It must find its OpenImageIO module
# relative to itself, render the sphere in RTL and software to the same
# accumulators, write PNG and TIFF, and serve its page.
#   installed_vrc.sh install|deb BUILD_DIR SCRATCH_DIR
set -euo pipefail
mode=$1
build=$2
scratch=$3
rm -rf "$scratch"
mkdir -p "$scratch"
scratch=$(realpath "$scratch")
fail() { echo "installed_vrc ($mode): $*" >&2; exit 1; }

case $mode in
  install)
    cmake --install "$build" --prefix "$scratch/staged" > "$scratch/install.log"
    # Moved: nothing may point back at the prefix it was installed to.
    mv "$scratch/staged" "$scratch/moved"
    prefix=$scratch/moved
    ;;
  deb)
    command -v dpkg-deb > /dev/null || fail "needs dpkg-deb (apt-get install dpkg)"
    (cd "$build" && cpack --config CPackConfig.cmake -B "$scratch/pkg") > "$scratch/cpack.log" 2>&1 ||
      { cat "$scratch/cpack.log" >&2; fail "cpack failed"; }
    # The package goes where `make package` puts it (CPACK_OUTPUT_FILE_PREFIX).
    deb=$(sed -n 's/^CPack: - package: \(.*\.deb\) generated\.$/\1/p' "$scratch/cpack.log")
    [ -f "$deb" ] || { cat "$scratch/cpack.log" >&2; fail "no .deb named in cpack's output"; }
    echo "$deb: $(stat -c %s "$deb") bytes"
    depends=$(dpkg-deb -f "$deb" Depends)
    echo "Depends: $depends"
    for lib in libopenimageio libpng zlib1g libstdc++6 libc6; do
      [[ $depends == *"$lib"* ]] || fail "Depends: names no $lib: $depends"
    done
    [[ $(dpkg-deb -f "$deb" Recommends) == *gnuplot* ]] || fail "Recommends: no gnuplot"
    if [ -n "${VRC_PYTHON:-}" ]; then
      [[ $(dpkg-deb -f "$deb" Recommends) == *python3-numpy* ]] || fail "Recommends: no python3-numpy"
    fi
    dpkg -x "$deb" "$scratch/root"
    prefix=$scratch/root/usr
    ;;
  *) fail "mode $mode: install or deb" ;;
esac

vrc=$prefix/bin/vrc
[ -x "$vrc" ] || fail "no $vrc"
for f in lib/vrc/libvrc_image_oiio.so share/vrc/gtkwave/vrc_datapath.gtkw share/vrc/gtkwave/vrc_imp_datapath.gtkw share/vrc/gtkwave/vrc_rc_datapath.gtkw \
         share/vrc/web/index.html share/doc/vrc/README.md share/doc/vrc/ARCHITECTURE.md \
         lib/cmake/vrc/vrcConfig.cmake lib/cmake/vrc/vrcConfigVersion.cmake \
         include/vrc/host/core/volume.h include/vrc/rtl/vrc_pkg.h; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done

# The environment of a user who never built vrc.
run() { env -u VRC_IMAGE_MODULE -u VRC_BIN "$vrc" "$@"; }
version=$(run version)
echo "$version"
[[ $version == *"image module $prefix/lib/vrc/libvrc_image_oiio.so"* ]] ||
  fail "the module is not the installed one"
[[ $version != *"not found"* ]] || fail "module not found"

cd "$scratch"
run generate sphere --size 32 -o sphere.vdt > /dev/null
run render sphere.vdt --engine rtl --no-skip -o rtl.png --accum-out rtl.raw > /dev/null
run render sphere.vdt --engine software -o software.tif --accum-out software.raw > /dev/null
cmp rtl.raw software.raw || fail "RTL and software accumulators differ"
[ "$(head -c 8 rtl.png | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "rtl.png is no PNG"
[ "$(head -c 4 software.tif | od -An -tx1 | tr -d ' \n')" = 49492a00 ] ||
  [ "$(head -c 4 software.tif | od -An -tx1 | tr -d ' \n')" = 4d4d002a ] || fail "software.tif is no TIFF"
echo "RTL and software accumulators identical ($(stat -c %s rtl.raw) bytes), PNG and TIFF written"

# The installed Python module (when built): imported from the prefix alone,
# it finds its OpenImageIO module there and renders rtl.raw's accumulators.
if [ -n "${VRC_PYTHON:-}" ]; then
  pydir=$prefix/${VRC_PYTHONDIR:-lib/python3/dist-packages}
  ls "$pydir"/vrc.*.so > /dev/null 2>&1 || fail "not installed: the Python module in $pydir"
  env -u VRC_IMAGE_MODULE -u VRC_BIN PYTHONPATH="$pydir" "$VRC_PYTHON" - "$prefix" <<'PY' ||
import sys
import numpy as np
import vrc
prefix = sys.argv[1]
assert vrc.__file__.startswith(prefix), vrc.__file__
assert vrc.image_module() == prefix + "/lib/vrc/libvrc_image_oiio.so", vrc.image_module()
r = vrc.render(vrc.load("sphere.vdt"), engine="rtl", skip=False)
want = np.fromfile("rtl.raw", dtype="<u2").reshape(r.height, r.width, 4)
assert np.array_equal(r.accum, want), "the module's accumulators differ from rtl.raw"
print("python: import vrc from %s, rtl accumulators equal rtl.raw" % vrc.__file__)
PY
    fail "the installed Python module"
fi

# The page and /api/info from the installed server.
if ! run help serve > /dev/null 2>&1; then
  echo "installed_vrc ($mode): ok, $prefix (no viewer built: vrc serve not checked)"
  exit 0
fi
port=$((20000 + $$ % 20000))
# Not through run(): $! must be the server itself (env execs vrc), or the
# trap would kill a subshell and leave the server running.
env -u VRC_IMAGE_MODULE -u VRC_BIN "$vrc" serve --root "$scratch" --port "$port" --quiet \
  > serve.log 2>&1 &
server=$!
trap 'kill "$server" 2> /dev/null || true' EXIT
page=""
for _ in $(seq 1 50); do
  page=$(curl -sf "http://127.0.0.1:$port/" 2> /dev/null) && break
  sleep 0.2
done
[[ $page == *"<html"* ]] || { cat serve.log >&2; fail "no page from vrc serve on port $port"; }
info=$(curl -sf "http://127.0.0.1:$port/api/info")
[[ $info == *'"vrc serve"'* ]] || fail "/api/info: $info"
echo "vrc serve: the page and /api/info"
echo "installed_vrc ($mode): ok, $prefix"
