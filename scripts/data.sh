#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make data: the real volumes into BUILD/data/ by their content links
# (tests/data/*/*.sha256, cmake/data.cmake), from BUILD/data-objects, the
# store (VRC_DATA_STORE) or the public sources, each file's sha256 checked.
#   scripts/data.sh BUILD
# Prints one line. Exit 0 with BUILD/data/READY written (the list of files
# and hashes the data tests read); else exit 1 with BUILD/data/SKIPPED, the
# one line the data tests give as their reason to skip, and no READY.
set -uo pipefail
build=${1:?usage: data.sh BUILD}
if [ ! -d "$build" ]; then
  echo "data: $build is not a build folder: configure it first (make configure)" >&2
  exit 1
fi
build=$(cd "$build" && pwd)
data=$build/data
objects=$build/data-objects
manifest=$objects/manifest.sha256
log=$build/data.log
if [ ! -f "$manifest" ]; then
  echo "data: $manifest is missing: configure $build first (make configure)" >&2
  exit 1
fi
mkdir -p "$data"
rm -f "$data/READY" "$data/SKIPPED" "$objects/.public-unreachable"

# What an interrupted fetch left: ExternalData's temporary files (never read
# under a hash's name, but not left lying either).
clean_tmp() {
  find "$objects" "$data" -name '*.tmp*' -type f -delete 2>/dev/null
  rm -f "$data/READY.new" "$data/SKIPPED.new"
}
clean_tmp
trap 'clean_tmp; echo "data: interrupted: nothing kept but verified files; the data tests are skipped" >&2; exit 130' INT TERM

skip() {
  clean_tmp
  echo "$1" > "$data/SKIPPED.new" && mv -f "$data/SKIPPED.new" "$data/SKIPPED"
  echo "data: $1: the data tests are skipped (log: $log)" >&2
  exit 1
}

# The name of a hash's file, from the manifest.
name_of() { awk -v h="$1" '$1 == h { print $2; exit }' "$manifest"; }

# Where it may come from, as the build was configured (cmake/data.cmake).
cache_value() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt" 2>/dev/null; }
store=$(cache_value VRC_DATA_STORE)
store_state=""
if [ -z "$store" ]; then
  store_state="no store (VRC_DATA_STORE is empty); "
  if [ "$(cache_value VRC_DATA_PUBLIC)" = OFF ]; then store_state="no store (VRC_DATA_STORE is empty), no public source (VRC_DATA_PUBLIC=OFF)"; fi
elif [ ! -d "$store" ]; then
  store_state="the store $store is missing; "
elif [ ! -r "$store/SHA256" ] || [ ! -x "$store/SHA256" ]; then
  store_state="the store $store/SHA256 is not readable; "
fi

if ! cmake --build "$build" --target vrc_data -- -k >"$log" 2>&1; then
  # ExternalData says, of a file it could not have, "Object SHA256=<hash>
  # not found at:" (wrapped over lines), then a line a source tried,
  # "    <url> (<why>)".
  mapfile -t failed < <(grep -oE '^ *SHA256=[0-9a-f]{64} not' "$log" | awk '!seen[$1]++ { print substr($1, 8) }')
  if [ ${#failed[@]} -eq 0 ]; then
    skip "the build of vrc_data failed: $(grep -m1 -iE 'error' "$log" | cut -c1-200)"
  fi
  first=${failed[0]}
  why=$(awk -v h="$first" '
    index($0, "SHA256=" h " not") { on = 1; next }
    on && /^ +(file|https?|ExternalDataCustomScript):/ {
      src = $1
      sub(/^file:\/\//, "", src); sub(/\/SHA256\/.*/, "", src)
      if (src ~ /^ExternalDataCustomScript/) src = "public source"
      if (src ~ /\/data-objects\/none$/) next
      msg = $0; sub(/^ *[^ ]+ *\(?/, "", msg); sub(/\)$/, "", msg)
      out = out (out ? "; " : "") src ": " msg; next
    }
    on && /(gmake|make|CMake Error|^\[)/ { exit }
    END { print out }' "$log")
  why=$(sed -E 's/"//g; s/wrong hash SHA256=([0-9a-f]{12})[0-9a-f]*/wrong bytes (their sha256 \1...), refused/g; s/Couldn.t read a file:\/\/ file/no such file or not readable/g' <<< "$why")
  more=""
  if [ ${#failed[@]} -gt 1 ]; then more=" (and $(( ${#failed[@]} - 1 )) more)"; fi
  msg="$store_state$why"
  msg=${msg%; }
  skip "$(name_of "$first") (sha256 ${first:0:12}...) not had: ${msg:-see the log}$more"
fi

# Every file once more against its link's hash: a file edited or replaced in
# BUILD/data since it was fetched is not read either.
if ! (cd "$data" && sha256sum --quiet -c "$manifest") >>"$log" 2>&1; then
  bad=$(cd "$data" && sha256sum -c "$manifest" 2>/dev/null | grep -v ': OK$' | head -1 | cut -d: -f1)
  if [ -z "$bad" ]; then skip "the files in $data could not be checked (sha256sum)"; fi
  hash=$(awk -v f="$bad" '$2 == f { print $1; exit }' "$manifest")
  # The copy, its stamp and the object it came from: the next make data
  # fetches it again from the store or the public source, hashing it.
  rm -f "$data/$bad" "$data/$bad-hash-stamp" "$objects/SHA256/$hash"
  skip "$data/$bad does not match its sha256: removed (make data fetches it again)"
fi
clean_tmp
cp "$manifest" "$data/READY.new" && mv -f "$data/READY.new" "$data/READY"

# The picture volumes (tests/data/pictures/, docs/DATA.md): fetched and
# checked as the others, into BUILD/data/pictures (READY there), but only
# docs/img's pictures use them: without them make data still succeeds.
pictures=""
pmanifest=$objects/manifest_pictures.sha256
if [ -f "$pmanifest" ]; then
  plog=$build/data-pictures.log
  rm -f "$data/pictures/READY"
  if cmake --build "$build" --target vrc_data_pictures -- -k >"$plog" 2>&1 &&
     (cd "$data/pictures" && sha256sum --quiet -c "$pmanifest") >>"$plog" 2>&1; then
    cp "$pmanifest" "$data/pictures/READY"
    pictures="; $(wc -l < "$pmanifest") picture volume(s) in $data/pictures"
  else
    # A copy that does not match is removed with its stamp and object: the
    # next make data fetches it again.
    while read -r hash file; do
      if [ -f "$data/pictures/$file" ] && ! echo "$hash  $data/pictures/$file" | sha256sum --quiet -c - >/dev/null 2>&1; then
        rm -f "$data/pictures/$file" "$data/pictures/$file-hash-stamp" "$objects/SHA256/$hash"
      fi
    done < "$pmanifest"
    clean_tmp
    pictures="; not the picture volumes (only docs/img needs them; log: $plog)"
  fi
  clean_tmp
fi
echo "data: $(wc -l < "$manifest") files in $data, every sha256 checked$pictures"
