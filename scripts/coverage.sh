#!/usr/bin/env bash
# make coverage: Verilator line and toggle coverage of rtl/. For each width,
# vrc_top is verilated with --coverage-line --coverage-toggle (assertions on)
# around tests/cross_sim/coverage_main.cc, which replays the cross-simulation
# vectors (gen_vectors.cc: random tables and rays aimed at opacity 0, 1, 127,
# 128, t = 0, saturation, both roundings) over the bus, checks every
# read-back sample, touches every register, and counts the functional cover
# points. verilator_coverage merges the widths and annotates the sources.
#
# Writes BUILD/coverage/coverage.json ({line_percent, toggle_percent, ...,
# cover_points}) and BUILD/coverage/annotated/ (sources with counts; lines
# under the threshold are marked %000000).
#
# The ray-interleaved core (rtl/il/) gets the same: vrc_top_il verilated
# with coverage around coverage_main.cc built with -DVRC_COV_IL=1, replaying
# the interleaved vectors (gen_vectors --slots 16) over the slot pages, with
# the same 95 % line threshold and cover points, into BUILD/coverage/il/
# (coverage.json, annotated/).
#
# Usage: scripts/coverage.sh [BUILD]       (default build)
# Env:   VRC_COV_WIDTHS (default 8 12 16), VRC_COV_RAYS (default 300), VRC_SEED,
#        VRC_COV_CORES (default "single interleaved")
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
out="$build/coverage"
widths="${VRC_COV_WIDTHS:-8 12 16}"
rays="${VRC_COV_RAYS:-300}"
seed="${VRC_SEED:-$(date +%s)}"
cores="${VRC_COV_CORES:-single interleaved}"
mkdir -p "$out"

for tool in verilator verilator_coverage python3; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "coverage: $tool not found; run scripts/install-deps.sh" >&2
    exit 2
  fi
done

gen="$build/tests/cross_sim/gen_vectors"
if [ ! -x "$gen" ]; then
  cmake --build "$build" --target gen_vectors -j 2 > "$out/gen_build.log" 2>&1 || {
    cat "$out/gen_build.log" >&2; exit 1; }
fi

rtl="$root/rtl"
mapfile -t core_files < <(sed -e 's/[[:space:]]*$//' -e '/^$/d' "$rtl/vrc_files.f" | sed "s|^|$rtl/|")
mapfile -t il_files < <(sed -e 's/[[:space:]]*$//' -e '/^$/d' "$rtl/il/vrc_il_files.f" | sed "s|^|$rtl/il/|")
single_out="$out"
status=0

# One core: $1 single or interleaved. Each writes its own folder; a core
# below the threshold fails the run, after the other core has run too.
run_core() {
core="$1"
if [ "$core" = interleaved ]; then
  out="$single_out/il"; top=vrc_top_il; files=("${core_files[@]}" "${il_files[@]}")
  gen_args=(--slots 16); cflags="-DVRC_COV_IL=1"
else
  out="$single_out"; top=vrc_top; files=("${core_files[@]}"); gen_args=(); cflags=""
fi
mkdir -p "$out"
if [ "$core" = single ]; then
  echo "coverage: seed $seed (replay with VRC_SEED=$seed), widths $widths"
else
  echo "coverage ($core core): seed $seed (replay with VRC_SEED=$seed), widths $widths"
fi
dats=()
points=()
for w in $widths; do
  obj="$out/obj_b$w"
  VRC_SEED="$seed" "$gen" --bits "$w" --rays "$rays" "${gen_args[@]}" -o "$out/vectors_b$w.txt" \
    2> "$out/gen_b$w.log" || {
    cat "$out/gen_b$w.log" >&2; exit 1; }
  if ! nice -n 10 verilator --cc --exe --build -j 2 -O1 --coverage-line --coverage-toggle \
       --assert +define+VRC_ASSERT -GAccWidth="$w" --top-module "$top" --prefix Vcov \
       -Mdir "$obj" -CFLAGS "-DVRC_COV_BITS=$w -O1 $cflags" -o coverage_model \
       "$rtl/vrc.vlt" "${files[@]}" "$root/tests/cross_sim/coverage_main.cc" \
       > "$out/build_b$w.log" 2>&1; then
    tail -n 30 "$out/build_b$w.log" >&2
    exit 1
  fi
  "$obj/coverage_model" "$out/vectors_b$w.txt" "$out/coverage_b$w.dat" "$out/points_b$w.json"
  dats+=("$out/coverage_b$w.dat")
  points+=("$out/points_b$w.json")
done

verilator_coverage --write "$out/merged.dat" "${dats[@]}" > /dev/null
rm -rf "$out/annotated"
verilator_coverage --annotate "$out/annotated" --annotate-all --annotate-min 1 "$out/merged.dat" \
  > "$out/annotate.log" 2>&1

python3 - "$out" "$rtl" "${points[@]}" <<'PY' || status=1
import json, os, sys, tempfile
out, rtl, point_files = sys.argv[1], os.path.realpath(sys.argv[2]), sys.argv[3:]

# coverage.dat: "C '<\x01key\x02value...>' count", one point a line. Each
# width is its own parameterised module (page v_line/vrc_bus_if__A8, ...):
# a point of the source is covered when any width covers it, so points are
# keyed by file, line, kind, object and instance, not by that module name.
points = {}
with open(os.path.join(out, "merged.dat"), encoding="latin-1") as f:
    for line in f:
        if not line.startswith("C '"):
            continue
        body, count = line[3:].rsplit("' ", 1)
        fields = dict(kv.split("\x02", 1) for kv in body.split("\x01") if "\x02" in kv)
        path = os.path.realpath(fields.get("f", ""))
        if not path.startswith(rtl + os.sep):
            continue
        kind = fields.get("page", "").split("/")[0].replace("v_", "")
        key = (kind, path, fields.get("l", "?"), fields.get("o", ""),
               fields.get("S", ""), fields.get("h", ""))
        points[key] = points.get(key, 0) + int(count)
kinds = {}
missed = {}
per_file = {}
for (kind, path, l, o, _, _), count in sorted(points.items()):
    total, covered = kinds.get(kind, (0, 0))
    kinds[kind] = (total + 1, covered + (count > 0))
    pf = per_file.setdefault(os.path.relpath(path, os.path.dirname(rtl)), {})
    t, c = pf.get(kind, (0, 0))
    pf[kind] = (t + 1, c + (count > 0))
    if count == 0:
        where = "%s:%s %s" % (os.path.relpath(path, os.path.dirname(rtl)), l, o)
        missed.setdefault(kind, []).append(where.strip())

def pct(kind_list):
    t = sum(kinds.get(k, (0, 0))[0] for k in kind_list)
    c = sum(kinds.get(k, (0, 0))[1] for k in kind_list)
    return (100.0 * c / t if t else 0.0), c, t

# Verilator's --coverage-line counts blocks ("line") and branches; both
# are statement coverage of the source lines.
line_p, line_c, line_t = pct(["line", "branch"])
tog_p, tog_c, tog_t = pct(["toggle"])
cover = {}
for pf in point_files:
    with open(pf) as f:
        d = json.load(f)
    cover["b%d" % d["bits"]] = d
totals = {k: sum(d[k] for d in cover.values()) for k in
          ["samples", "trunc_samples", "nearest_samples", "saturated_reads",
           "after_opaque_samples", "alpha0", "alpha1", "alpha127", "alpha128"]}
report = {
    "line_percent": round(line_p, 2),
    "line_points": [line_c, line_t],
    "toggle_percent": round(tog_p, 2),
    "toggle_points": [tog_c, tog_t],
    "widths": sorted(d["bits"] for d in cover.values()),
    "cover_points": {
        "saturation_reached": totals["saturated_reads"],
        "early_opacity_one": totals["after_opaque_samples"],
        "rounding_trunc": totals["trunc_samples"],
        "rounding_nearest": totals["nearest_samples"],
        "opacity_0": totals["alpha0"], "opacity_1": totals["alpha1"],
        "opacity_127": totals["alpha127"], "opacity_128": totals["alpha128"],
        "per_width": cover,
    },
    "not_covered": {k: v for k, v in missed.items()},
    "per_file": {f: {k: {"percent": round(100.0 * c / t, 2), "points": [c, t]}
                     for k, (t, c) in sorted(d.items())}
                 for f, d in sorted(per_file.items())},
}
tmp = tempfile.NamedTemporaryFile("w", dir=out, delete=False, suffix=".json")
json.dump(report, tmp, indent=2)
tmp.close()
os.replace(tmp.name, os.path.join(out, "coverage.json"))
print("coverage of rtl/: line %.2f %% (%d/%d), toggle %.2f %% (%d/%d)" %
      (line_p, line_c, line_t, tog_p, tog_c, tog_t))
cp = report["cover_points"]
for f, d in sorted(per_file.items()):
    print("  %-28s %s" % (f, ", ".join("%s %.1f %% (%d/%d)" % (k, 100.0 * c / t, c, t)
                                       for k, (t, c) in sorted(d.items()))))
print("cover points: saturation %d, early opacity 1.0 %d, trunc %d, nearest %d, widths %s" %
      (cp["saturation_reached"], cp["early_opacity_one"], cp["rounding_trunc"],
       cp["rounding_nearest"], report["widths"]))
for k, v in missed.items():
    print("not covered (%s): %d points, e.g. %s" % (k, len(v), "; ".join(v[:6])))
print("wrote %s and %s/" % (os.path.join(out, "coverage.json"), os.path.join(out, "annotated")))
bad = [k for k, v in cp.items() if k != "per_width" and v == 0]
if line_p < 95.0 or tog_p < 90.0 or bad:
    print("coverage: FAILED (line below 95 %%, toggle below 90 %% or cover points never "
          "hit: %s)" % bad, file=sys.stderr)
    sys.exit(1)
PY
}

for core in $cores; do
  case "$core" in
    single|interleaved) run_core "$core" ;;
    *) echo "coverage: VRC_COV_CORES: unknown core '$core' (single, interleaved)" >&2; exit 2 ;;
  esac
done
exit "$status"
