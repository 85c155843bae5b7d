#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The summariser of `make coverage` (scripts/coverage.sh): merges Verilator
coverage files, reports line, branch and toggle coverage per source file of
rtl/, and fails below the thresholds.

    coverage_report.py --rtl RTL_DIR --out OUT_DIR [--waivers FILE]
                       [--points JSON ...] [--line-min 95] [--toggle-min 90]
                       DAT [DAT ...]

A coverage file (Verilator's coverage.dat) has one point a line,
"C '<\\x01key\\x02value...>' count". A point of the source is keyed by its
kind (line, branch or toggle, from the page), file, line, column and object
(the block, the branch or the signal bit); a point is covered when any
harness, at any width, in any instance covers it (Verilator already merges
the instances of one module inside a model, as `u_*`).

Thresholds, PER FILE (an overall figure can hide a weak file behind a big
well-covered one): every .sv file under RTL_DIR that declares a module (a
package alone has nothing to cover) must have coverage points
(the scope: a file no harness instruments fails), its line points and its
branch points each at least --line-min percent, its toggle points at least
--toggle-min percent. Waived points (--waivers, see tests/cross_sim/
coverage_waivers.txt) leave the count only while they are uncovered, each
with its written reason in the report; a waiver whose reason is missing is an
error.

Functional cover points: each --points file is a harness's JSON, {"harness":
NAME, "bits": B, "cover": {POINT: COUNT, ...}, ...}; a point whose count is
zero summed over the widths of its harness fails the run.

Writes OUT_DIR/coverage.json (atomically) and prints the table. Exit 0 when
every bar is met, 1 when one is not, 2 on bad input (one line on stderr).

    coverage_report.py --user-points DAT --harness NAME --bits B

prints such a harness JSON of the functional cover points (Verilator's user
coverage, the `cover` statements under VRC_FUNC_COVER) of one coverage file,
for a harness whose model counts them there (the ray-casting core's, run by
`vrc regress --coverage`).
"""
import argparse
import json
import os
import re
import sys
import tempfile

KINDS = ("line", "branch", "toggle")


class InputError(Exception):
    pass


def read_dat(path, rtl, points):
    """Adds the rtl/ points of one coverage file into `points`."""
    try:
        f = open(path, encoding="latin-1")
    except OSError as e:
        raise InputError("%s: cannot open (%s)" % (path, e.strerror))
    with f:
        for n, line in enumerate(f, 1):
            if not line.startswith("C '"):
                continue
            try:
                body, count = line[3:].rstrip("\n").rsplit("' ", 1)
                count = int(count)
            except ValueError:
                raise InputError("%s:%d: not a coverage point" % (path, n))
            fields = dict(kv.split("\x02", 1) for kv in body.split("\x01") if "\x02" in kv)
            src = os.path.realpath(fields.get("f", ""))
            if not src.startswith(rtl + os.sep):
                continue  # a harness's own file
            kind = fields.get("page", "").split("/")[0].replace("v_", "")
            if kind not in KINDS:
                continue
            key = (kind, os.path.relpath(src, os.path.dirname(rtl)), int(fields.get("l", "0")),
                   fields.get("n", ""), fields.get("o", ""))
            points[key] = points.get(key, 0) + count


def user_points(path):
    """The functional cover points (Verilator's page v_user) of one coverage
    file: {hierarchy: count}."""
    cover = {}
    try:
        f = open(path, encoding="latin-1")
    except OSError as e:
        raise InputError("%s: cannot open (%s)" % (path, e.strerror))
    with f:
        for n, line in enumerate(f, 1):
            if not line.startswith("C '"):
                continue
            try:
                body, count = line[3:].rstrip("\n").rsplit("' ", 1)
                count = int(count)
            except ValueError:
                raise InputError("%s:%d: not a coverage point" % (path, n))
            fields = dict(kv.split("\x02", 1) for kv in body.split("\x01") if "\x02" in kv)
            page = fields.get("page", "")
            if not page.startswith("v_user"):
                continue
            # Named as vrc regress names them: by the cover's hierarchy.
            name = fields.get("h") or "%s:%s %s" % (
                os.path.basename(fields.get("f", "")), fields.get("l", ""), fields.get("o", ""))
            cover[name] = cover.get(name, 0) + count
    return cover


WAIVER_RE = re.compile(r"^(line|branch|toggle)\s+(\S+?)(?::(\d+))?\s+(\S+)\s*\|\s*(.*)$")
RANGE_RE = re.compile(r"^(.*)\[(\d+):(\d+)\]$")


def read_waivers(path):
    """KIND FILE[:LINE] OBJECT | REASON, one a line; OBJECT is exact, '*' or
    NAME[HI:LO] (the bits LO .. HI of NAME)."""
    waivers = []
    try:
        f = open(path, encoding="utf-8")
    except OSError as e:
        raise InputError("%s: cannot open (%s)" % (path, e.strerror))
    with f:
        for n, line in enumerate(f, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            m = WAIVER_RE.match(text)
            if not m or not m.group(5).strip():
                raise InputError("%s:%d: a waiver is 'KIND FILE[:LINE] OBJECT | REASON', "
                                 "the reason written out" % (path, n))
            kind, file, lno, obj, reason = m.groups()
            r = RANGE_RE.match(obj)
            waivers.append({"kind": kind, "file": file, "line": int(lno) if lno else None,
                            "object": obj, "range": (r.group(1), int(r.group(3)), int(r.group(2)))
                            if r else None, "reason": reason.strip(), "where": "%s:%d" % (path, n),
                            "used": 0})
    return waivers


def waiver_for(waivers, kind, file, line, obj):
    for w in waivers:
        if w["kind"] != kind or w["file"] != file or (w["line"] is not None and w["line"] != line):
            continue
        if w["object"] == "*" or w["object"] == obj:
            return w
        if w["range"]:
            m = RANGE_RE.match(obj) or re.match(r"^(.*)\[(\d+)\]$", obj)
            if m and m.group(1) == w["range"][0] and w["range"][1] <= int(m.group(2)) <= w["range"][2]:
                return w
    return None


def read_points(paths):
    """Sums each harness's functional cover points over its widths."""
    harnesses = {}
    for p in paths:
        try:
            with open(p) as f:
                d = json.load(f)
            name, cover = d["harness"], d["cover"]
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise InputError("%s: not a harness's cover points (%s)" % (p, e))
        h = harnesses.setdefault(name, {"widths": [], "cover": {}})
        h["widths"].append(d.get("bits"))
        for k, v in cover.items():
            h["cover"][k] = h["cover"].get(k, 0) + int(v)
    return harnesses


def declares_module(path):
    """Whether a source declares a module (a package alone has no points)."""
    with open(path, encoding="utf-8", errors="replace") as f:
        return any(re.match(r"\s*module\s", line) for line in f)


def pct(c, t):
    return 100.0 * c / t if t else 100.0


def print_table(report, per_file, total, waiver_file):
    """The per-file table, the cover points, waivers and misses."""
    harnesses, waived, missed = report["harnesses"], report["waived"], report["not_covered"]
    print("coverage of rtl/ (%d files; a point counts when any harness covers it):" % len(per_file))
    print("  %-34s %-22s %-22s %-22s" % ("file", "line", "branch", "toggle"))
    for f, d in sorted(per_file.items()):
        print("  %-34s %s" % (f, " ".join(
            "%-22s" % ("%.1f %% (%d/%d)" % (pct(c, t), c, t) if t else "-")
            for t, c in (d[k] for k in KINDS))))
    print("  %-34s %s" % ("overall", " ".join(
        "%-22s" % ("%.1f %% (%d/%d)" % (pct(c, t), c, t)) for t, c in (total[k] for k in KINDS))))
    for name, h in sorted(harnesses.items()):
        print("cover points, %s (B = %s): %s" % (name, ",".join(str(b) for b in sorted(h["widths"])),
              ", ".join("%s %d" % kv for kv in sorted(h["cover"].items()))))
    if waived:
        print("waived: %d uncovered points, each with its reason in coverage.json (%s); "
              "before waivers: %s" % (len(waived), waiver_file, ", ".join(
                  "%s %.2f %%" % (k, report["overall"][k]["percent_before_waivers"])
                  for k in KINDS)))
    for w in report["unused_waivers"]:
        print("note: waiver %s matched no uncovered point" % w)
    if missed:
        print("not covered: %d points, e.g. %s" % (len(missed), "; ".join(missed[:8])))


def summarise(args):
    rtl = os.path.realpath(args.rtl)
    points = {}
    for dat in args.dat:
        read_dat(dat, rtl, points)
    waivers = read_waivers(args.waivers) if args.waivers else []
    harnesses = read_points(args.points)

    sources = sorted(os.path.relpath(os.path.join(d, n), os.path.dirname(rtl))
                     for d, _, names in os.walk(rtl) for n in names
                     if n.endswith(".sv") and declares_module(os.path.join(d, n)))
    per_file = {s: {k: [0, 0] for k in KINDS} for s in sources}
    missed, waived, pf_waived, waived_kind = [], [], {}, {}
    for (kind, file, line, _, obj), count in sorted(points.items()):
        pf = per_file.setdefault(file, {k: [0, 0] for k in KINDS})
        if count == 0:
            w = waiver_for(waivers, kind, file, line, obj)
            if w:
                w["used"] += 1
                pf_waived[file] = pf_waived.get(file, 0) + 1
                waived_kind[kind] = waived_kind.get(kind, 0) + 1
                waived.append({"point": "%s:%d %s %s" % (file, line, kind, obj),
                               "reason": w["reason"]})
                continue
            missed.append("%s:%d %s %s" % (file, line, kind, obj))
        pf[kind][0] += 1
        pf[kind][1] += count > 0

    failures = []
    for file, kinds in sorted(per_file.items()):
        if sum(t for t, _ in kinds.values()) == 0:
            failures.append("%s: no coverage points (no harness instruments it)" % file)
            continue
        for kind in KINDS:
            t, c = kinds[kind]
            bar = args.toggle_min if kind == "toggle" else args.line_min
            if t and pct(c, t) < bar:
                failures.append("%s: %s %.2f %% (%d/%d) below %g %%" %
                                (file, kind, pct(c, t), c, t, bar))
    for name, h in sorted(harnesses.items()):
        for k, v in sorted(h["cover"].items()):
            if v == 0:
                failures.append("harness %s: cover point %s never hit" % (name, k))

    total = {k: [sum(pf[k][0] for pf in per_file.values()),
                 sum(pf[k][1] for pf in per_file.values())] for k in KINDS}
    report = {
        "scope": sources,
        "thresholds": {"per_file": True, "line_and_branch_min": args.line_min,
                       "toggle_min": args.toggle_min},
        "overall": {k: {"percent": round(pct(c, t), 2), "points": [c, t],
                        "waived": waived_kind.get(k, 0),
                        "percent_before_waivers": round(pct(c, t + waived_kind.get(k, 0)), 2)}
                    for k, (t, c) in total.items()},
        "per_file": {f: dict({k: {"percent": round(pct(c, t), 2), "points": [c, t]}
                              for k, (t, c) in d.items() if t}, waived=pf_waived.get(f, 0))
                     for f, d in sorted(per_file.items())},
        "harnesses": harnesses,
        "not_covered": missed,
        "waived": waived,
        "unused_waivers": [w["where"] for w in waivers if not w["used"]],
        "failures": failures,
        "passed": not failures,
    }
    os.makedirs(args.out, exist_ok=True)
    tmp = tempfile.NamedTemporaryFile("w", dir=args.out, delete=False, suffix=".json")
    json.dump(report, tmp, indent=2)
    tmp.close()
    os.replace(tmp.name, os.path.join(args.out, "coverage.json"))

    print_table(report, per_file, total, args.waivers)
    print("wrote %s" % os.path.join(args.out, "coverage.json"))
    if failures:
        for f in failures:
            print("coverage: FAILED: %s" % f, file=sys.stderr)
        return 1
    print("coverage: every file at or above line/branch %g %%, toggle %g %%" %
          (args.line_min, args.toggle_min))
    return 0


def main_user_points():
    ap = argparse.ArgumentParser(description="a harness's functional cover points")
    ap.add_argument("--user-points", required=True, metavar="DAT")
    ap.add_argument("--harness", required=True)
    ap.add_argument("--bits", type=int, required=True)
    args = ap.parse_args()
    try:
        cover = user_points(args.user_points)
    except InputError as e:
        print("coverage_report: %s" % e, file=sys.stderr)
        return 2
    if not cover:
        print("coverage_report: %s: no functional cover points (a model without "
              "VRC_FUNC_COVER?)" % args.user_points, file=sys.stderr)
        return 2
    json.dump({"harness": args.harness, "bits": args.bits, "cover": cover}, sys.stdout,
              indent=2, sort_keys=True)
    print()
    return 0


def main():
    if any(a == "--user-points" or a.startswith("--user-points=") for a in sys.argv[1:]):
        return main_user_points()
    ap = argparse.ArgumentParser(description="per-file coverage of rtl/ with thresholds")
    ap.add_argument("--rtl", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--waivers")
    ap.add_argument("--points", action="append", default=[])
    ap.add_argument("--line-min", type=float, default=95.0)
    ap.add_argument("--toggle-min", type=float, default=90.0)
    ap.add_argument("dat", nargs="+")
    args = ap.parse_args()
    if not os.path.isdir(args.rtl):
        print("coverage_report: %s: no such folder" % args.rtl, file=sys.stderr)
        return 2
    try:
        return summarise(args)
    except InputError as e:
        print("coverage_report: %s" % e, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
