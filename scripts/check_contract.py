#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""docs/DATAPATH.md against the tests' copies of its numbers.

Usage: check_contract.py [ROOT]            every disagreement on a line, exit 1 if any
       check_contract.py --self-test ROOT  changes one number in each copy (and
                                           plants one stale citation) in a scratch
                                           copy and checks each is caught

The contract's anchors are printed in docs/DATAPATH.md ("More anchors": the
four entries and the accumulators after each) and copied by hand, never computed, into
tests/contract_anchors.h (C++) and tests/cross_sim/vrc_anchor_tb.sv
(SystemVerilog), which every level's test compares itself with. This check
reads all three and fails when they differ. It also recomputes the anchors,
the worked example and the table of view bases from the page's own rules
(an independent implementation here, in Python), so that a typo on the page
is caught too; likewise every table of "Shading" (the direction and
magnitude indices, the reflectance entries, the gradient anchors, the shaded
entries and accumulators, MIP's accumulators and the map's worst angle),
recomputed with scripts/shade_ref.py and compared with the header's copies, and fails when any file cites the contract at its old place
outside the repository (only .ci/run, which lays out the CI, may name
anything there but the data store).
"""

import functools
import math
import os
import re
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import shade_ref  # noqa: E402  (the Shading rules, written from the page alone)

DOC = "docs/DATAPATH.md"
HEADER = "tests/contract_anchors.h"
BENCH = "tests/cross_sim/vrc_anchor_tb.sv"
# The contract's old place, spelt in two parts so that this file does not cite it.
OLD_PLACE = re.compile(r"shared" + r"/spec\b")
MAY_CITE = {".ci/run"}


class Fail(Exception):
    pass


# ---------------------------------------------------------------- the page


def doc_tables(text, heading):
    """The tables (lists of rows of cell strings, header row dropped) between
    `heading` and the next heading."""
    m = re.search(r"^#+ %s\s*$" % re.escape(heading), text, re.M)
    if not m:
        raise Fail("%s: no heading '%s'" % (DOC, heading))
    tables, rows = [], None
    for line in text[m.end():].splitlines():
        line = line.strip()
        if line.startswith("#"):
            break
        if not line.startswith("|"):
            rows = None
            continue
        if rows is None:
            rows = []
            tables.append(rows)
        cells = [c.strip() for c in line.strip("|").split("|")]
        if not all(re.fullmatch(r"-+", c) for c in cells):
            rows.append(cells)
    return [t[1:] for t in tables]


def doc_table(text, heading, index=0):
    """The rows of table `index` after `heading`, without the header row."""
    tables = doc_tables(text, heading)
    if len(tables) <= index or not tables[index]:
        raise Fail("%s: no table %d after '%s'" % (DOC, index + 1, heading))
    return tables[index]


def ints(cell, what):
    try:
        return [int(x) for x in cell.split(",")]
    except ValueError:
        raise Fail("%s: %s: '%s' is not a list of integers" % (DOC, what, cell))


def parse_doc(text):
    entries = []
    for row in doc_table(text, "More anchors", 0):
        entries.append(tuple(ints(",".join(row[1:5]), "anchor entry " + row[0])))
    table = {}
    for row in doc_table(text, "More anchors", 1):
        key = (int(row[0]), row[1])
        table[key] = [tuple(ints(c, "anchor B=%s %s" % key)) for c in row[2:6]]
    worked = []
    for row in doc_table(text, "Worked example"):
        if row[0].startswith("("):
            continue  # the cleared row
        worked.append(tuple(int(c) for c in row[1:7]))
    bases = []
    for row in doc_table(text, "The basis"):
        bases.append((float(row[0]), float(row[1]),
                      tuple(tuple(ints(c, "basis " + row[0] + "," + row[1])) for c in row[2:5])))
    return entries, table, worked, bases


# ---------------------------------------------------------------- the copies


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def parse_header(text):
    text = strip_comments(text)
    m = re.search(r"kAnchorEntries\[4\]\s*=\s*\{(.*?)\};", text, re.S)
    if not m:
        raise Fail("%s: no kAnchorEntries" % HEADER)
    nums = [int(x) for x in re.findall(r"\d+", m.group(1))]
    if len(nums) != 16:
        raise Fail("%s: kAnchorEntries holds %d numbers, not 16" % (HEADER, len(nums)))
    # The header's order is (a, r, g, b), the page's (a, R, G, B): the same.
    entries = [tuple(nums[4 * i:4 * i + 4]) for i in range(4)]
    m = re.search(r"kAnchorRows\[6\]\s*=\s*\{(.*?)\};", text, re.S)
    if not m:
        raise Fail("%s: no kAnchorRows" % HEADER)
    tokens = re.findall(r"\d+|true|false", m.group(1))
    if len(tokens) != 6 * 18:
        raise Fail("%s: kAnchorRows holds %d values, not 108" % (HEADER, len(tokens)))
    table = {}
    for r in range(6):
        t = tokens[18 * r:18 * r + 18]
        if t[1] not in ("true", "false"):
            raise Fail("%s: row %d: rounding '%s' is not true or false" % (HEADER, r + 1, t[1]))
        key = (int(t[0]), "nearest" if t[1] == "true" else "trunc")
        vals = [int(x) for x in t[2:]]
        table[key] = [tuple(vals[4 * i:4 * i + 4]) for i in range(4)]
    return entries, table


def parse_bench(text):
    text = strip_comments(text)
    entries = [None] * 4
    for i, a, r, g, b in re.findall(
            r"entries\[(\d)\]\s*=\s*\{8'd(\d+),\s*8'd(\d+),\s*8'd(\d+),\s*8'd(\d+)\}", text):
        entries[int(i)] = (int(a), int(r), int(g), int(b))
    if None in entries:
        raise Fail("%s: not all four entries[] found" % BENCH)
    widths, roundings = (8, 12, 16), ("trunc", "nearest")
    table = {}
    for w, rnd, s, a, r, g, b in re.findall(
            r"want\[(\d)\]\[(\d)\]\[(\d)\]\s*=\s*\{16'd(\d+),\s*16'd(\d+),\s*16'd(\d+),\s*16'd(\d+)\}",
            text):
        key = (widths[int(w)], roundings[int(rnd)])
        table.setdefault(key, [None] * 4)[int(s)] = (int(a), int(r), int(g), int(b))
    if len(table) != 6 or any(None in v for v in table.values()):
        raise Fail("%s: not all 24 want[][][] found" % BENCH)
    return entries, table


# ---------------------------------------------------------------- shading
# docs/DATAPATH.md "Shading" against tests/contract_anchors.h and against
# scripts/shade_ref.py.

NUM = r"-?0x[0-9a-fA-F]+|-?\d+"


def nums(cell, what):
    try:
        return tuple(int(x, 0) for x in re.findall(NUM, cell))
    except ValueError:
        raise Fail("%s: %s: '%s' is not a list of integers" % (DOC, what, cell))


def section(text, heading):
    m = re.search(r"^#+ %s\s*$" % re.escape(heading), text, re.M)
    if not m:
        raise Fail("%s: no heading '%s'" % (DOC, heading))
    end = re.search(r"^#", text[m.end():], re.M)
    return text[m.end():m.end() + end.start()] if end else text[m.end():]


def parse_doc_shading(text):
    d = {}
    d["direction"] = [(nums(r[0], "direction G"), int(r[1]), nums(",".join(r[2:5]), "magnitude"))
                      for r in doc_table(text, "The direction index (octahedral map, 128 x 128 + 1)")]
    refl = []
    for r in doc_table(text, "The reflectance map (filled by the host)"):
        light = "headlight" if r[0] == "headlight" else "side"
        if light == "side" and "(1, 0, -1) / sqrt 2" not in r[0]:
            raise Fail("%s: reflectance anchor light '%s' is not known to this check" % (DOC, r[0]))
        refl.append((light, nums(r[1], "reflectance G"), int(r[2]),
                     nums(r[3], "Fd, Fs one-sided"), nums(r[4], "Fd, Fs two-sided")))
    d["reflect"] = refl
    d["samples"] = [(nums(r[1], "shaded entry"), nums(r[2], "factors"), nums(r[3], "shaded trunc"),
                     nums(r[4], "shaded nearest")) for r in doc_table(text, "The shaded sample", 0)]
    d["rows"] = {(int(r[0]), r[1]): [nums(c, "shaded B=%s %s" % (r[0], r[1])) for c in r[2:6]]
                 for r in doc_table(text, "The shaded sample", 1)}
    sec = section(text, "The shaded sample")
    m = re.search(r"\*\*Gradient anchors\*\*(.*?)\n\n", sec, re.S)
    if not m:
        raise Fail("%s: no **Gradient anchors** paragraph" % DOC)
    para = " ".join(m.group(1).split())
    if "(7 x^2 + 13 y + 29 z) mod 60" not in para or "4 x 3 x 2" not in para:
        raise Fail("%s: the gradient anchors' volume is not the 4 x 3 x 2 (7 x^2 + 13 y + 29 z) "
                   "mod 60 this check knows" % DOC)
    d["voxel_grad"] = [(tuple(int(x) for x in g[:3]), tuple(int(x) for x in g[3:]))
                       for g in re.findall(r"G\((\d+),\s*(\d+),\s*(\d+)\) = \((-?\d+), (-?\d+), (-?\d+)\)", para)]
    d["sample_grad"] = [(nums(p, "point"), nums(g, "gradient")) for p, g in re.findall(
        r"`\(((?:0x[0-9a-fA-F]+|\d+)(?:, (?:0x[0-9a-fA-F]+|\d+)){2})\)`[^`]*?`\((-?\d+, -?\d+, -?\d+)\)`",
        para)]
    mip = section(text, "MIP and MinIP")
    rows = [l.strip() for l in mip.splitlines() if l.strip().startswith("|")]
    if len(rows) < 3:
        raise Fail("%s: no MIP anchor table" % DOC)
    header = [c.strip() for c in rows[0].strip("|").split("|")]
    d["mip_entries"] = [nums(c.split("->")[1], "MIP entry") for c in header[2:4]]
    d["mip"] = {}
    for line in rows[2:]:
        r = [c.strip() for c in line.strip("|").split("|")]
        d["mip"][(int(r[0]), r[1])] = [nums(c, "MIP B=%s %s" % (r[0], r[1])) for c in r[2:4]]
    m = re.search(r"at most \*\*([\d.]+) degrees\*\*, ([\d.]+) on average", text)
    if not m:
        raise Fail("%s: no 'at most **X degrees**, Y on average' of the direction map" % DOC)
    d["angle"] = (m.group(1), m.group(2))
    return d


def header_array(text, name, per, count):
    m = re.search(r"%s\[%d\]\s*=\s*\{(.*?)\};" % (re.escape(name), count), text, re.S)
    if not m:
        raise Fail("%s: no %s[%d]" % (HEADER, name, count))
    toks = re.findall(NUM + r"|true|false", m.group(1))
    if len(toks) != per * count:
        raise Fail("%s: %s holds %d values, not %d" % (HEADER, name, len(toks), per * count))
    val = [True if t == "true" else False if t == "false" else int(t, 0) for t in toks]
    return [val[per * i:per * i + per] for i in range(count)]


def rnd(b):
    return "nearest" if b else "trunc"


def parse_header_shading(text):
    text = strip_comments(text)
    d = {}
    d["direction"] = [(tuple(r[:3]), r[3], tuple(r[4:])) for r in header_array(text, "kDirectionAnchors", 7, 9)]
    d["reflect"] = [("headlight" if r[0] else "side", tuple(r[1:4]), r[4], tuple(r[5:7]), tuple(r[7:9]))
                    for r in header_array(text, "kReflectAnchors", 9, 6)]
    d["samples"] = [(tuple(r[0:4]), tuple(r[4:7]), tuple(r[7:11]), tuple(r[11:15]))
                    for r in header_array(text, "kShadeSamples", 15, 4)]
    d["rows"] = {(r[0], rnd(r[1])): [tuple(r[2 + 4 * i:6 + 4 * i]) for i in range(4)]
                 for r in header_array(text, "kShadeRows", 18, 6)}
    d["voxel_grad"] = [(tuple(r[:3]), tuple(r[3:])) for r in header_array(text, "kVoxelGradientAnchors", 6, 3)]
    d["sample_grad"] = [(tuple(r[:3]), tuple(r[3:])) for r in header_array(text, "kSampleGradientAnchors", 6, 2)]
    d["mip_entries"] = [tuple(r) for r in header_array(text, "kMipEntries", 4, 2)]
    d["mip"] = {(r[0], rnd(r[1])): [tuple(r[2:6]), tuple(r[6:10])] for r in header_array(text, "kMipRows", 10, 6)}
    return d


ANCHOR_DIMS = (4, 3, 2)


def anchor_volume():
    nx, ny, nz = ANCHOR_DIMS
    return [(7 * x * x + 13 * y + 29 * z) % 60 for z in range(nz) for y in range(ny) for x in range(nx)]


@functools.lru_cache(maxsize=1)
def angle_figures():
    worst, mean = shade_ref.angular_error()
    return "%.2f" % worst, "%.2f" % mean


def recompute_shading(d):
    """The page's shading tables as shade_ref computes them from the page's
    inputs (the G, the entries and factors, the points)."""
    r = {}
    r["direction"] = [(g, shade_ref.direction_index(g),
                       tuple(shade_ref.magnitude_index(g, b) for b in (8, 12, 16)))
                      for g, _, _ in d["direction"]]
    view = (0.0, 0.0, -1.0)
    side = shade_ref.normalize((1.0, 0.0, -1.0))
    material = (0.2, 0.7, 0.3, 20)
    refl = []
    for light, g, _, _, _ in d["reflect"]:
        idx = shade_ref.direction_index(g)
        lv = view if light == "headlight" else side
        refl.append((light, g, idx, shade_ref.reflectance(idx, lv, view, material),
                     shade_ref.reflectance(idx, lv, view, material, two_sided=True)))
    r["reflect"] = refl
    r["samples"] = [(e, f, shade_ref.shade_entry(e, *f, False), shade_ref.shade_entry(e, *f, True))
                    for e, f, _, _ in d["samples"]]
    rows = {}
    for bits in (8, 12, 16):
        for nearest in (False, True):
            acc, after = [0, 0, 0, 0], []
            for e, f, _, _ in d["samples"]:
                acc = shade_ref.sample(acc, shade_ref.shade_entry(e, *f, nearest), bits, nearest)
                after.append(tuple(acc))
            rows[(bits, rnd(nearest))] = after
    r["rows"] = rows
    vol = anchor_volume()
    r["voxel_grad"] = [(p, shade_ref.voxel_gradient(vol, ANCHOR_DIMS, *p)) for p, _ in d["voxel_grad"]]
    r["sample_grad"] = [(p, shade_ref.trilinear_gradient(vol, ANCHOR_DIMS, p)) for p, _ in d["sample_grad"]]
    r["mip_entries"] = d["mip_entries"]
    r["mip"] = {(bits, rnd(n)): [shade_ref.mip_accumulators(e, bits, n) for e in d["mip_entries"]]
                for bits in (8, 12, 16) for n in (False, True)}
    return r


SHADING_TABLES = (("direction", "direction index anchor"), ("reflect", "reflectance anchor"),
                  ("samples", "shaded entry anchor"), ("voxel_grad", "voxel gradient anchor"),
                  ("sample_grad", "interpolated gradient anchor"), ("mip_entries", "MIP entry"))
SHADING_KEYED = (("rows", "shaded anchor"), ("mip", "MIP anchor"))


def compare_shading(a, b, a_name, b_name):
    out = []
    for key, what in SHADING_TABLES:
        if len(a[key]) != len(b[key]):
            out.append("%s: %d %ss, %s has %d" % (a_name, len(a[key]), what, b_name, len(b[key])))
        for i, (x, y) in enumerate(zip(a[key], b[key])):
            if x != y:
                out.append("%s: %s %d is %s, %s has %s" % (a_name, what, i + 1, x, b_name, y))
    for key, what in SHADING_KEYED:
        for k in sorted(set(a[key]) | set(b[key])):
            x, y = a[key].get(k), b[key].get(k)
            if x is None or y is None:
                out.append("%s: %s B=%d %s missing (%s has %s)" % (a_name, what, k[0], k[1], b_name, y))
                continue
            for i, (p, q) in enumerate(zip(x, y)):
                if p != q:
                    out.append("%s: %s B=%d %s column %d is %s, %s has %s" %
                               (a_name, what, k[0], k[1], i + 1, fmt(p), b_name, fmt(q)))
    return out


def check_shading(doc_text, header_text):
    d = parse_doc_shading(doc_text)
    out = compare_shading(parse_header_shading(header_text), d, HEADER, DOC)
    out += compare_shading(d, recompute_shading(d), DOC, "scripts/shade_ref.py from the page's rules")
    if d["angle"] != angle_figures():
        out.append("%s: the direction map's worst and mean angle are %s and %s degrees; "
                   "scripts/shade_ref.py measures %s and %s" % ((DOC,) + d["angle"] + angle_figures()))
    return out


# ---------------------------------------------------------------- the rules


def sample(bits, nearest, acc, entry):
    """One sample, as the page's "One sample" says. acc = (A, Cr, Cg, Cb)."""
    one, top, h = 1 << (bits - 1), (1 << bits) - 1, 64 if nearest else 0
    a, r, g, b = entry
    t = one - acc[0]
    w = (t * a + h) >> 7
    cs = [min(c + ((w * x + h) >> 7), top) for c, x in zip(acc[1:], (r, g, b))]
    return t, w, (acc[0] + w, *cs)


def anchors(entries):
    table = {}
    for bits in (8, 12, 16):
        for rnd in ("trunc", "nearest"):
            acc, after = (0, 0, 0, 0), []
            for e in entries:
                _, _, acc = sample(bits, rnd == "nearest", acc, e)
                after.append(acc)
            table[(bits, rnd)] = after
    return table


def q16(x):
    """x * 65536 rounded half away from zero (exact: |x * 65536| < 2^17)."""
    y = x * 65536.0
    return int(math.copysign(math.floor(abs(y) + 0.5), y))


def basis(az, el):
    a, e = az * math.pi / 180.0, el * math.pi / 180.0  # as host/core/view.cc
    ca, sa, ce, se = math.cos(a), math.sin(a), math.cos(e), math.sin(e)
    return ((q16(ca), 0, q16(-sa)), (q16(sa * se), q16(ce), q16(ca * se)),
            (q16(sa * ce), q16(-se), q16(ca * ce)))


def fmt(v):
    return ", ".join(str(x) for x in v)


def check(root):
    def read(rel):
        with open(os.path.join(root, rel)) as f:
            return f.read()

    out = []
    entries, table, worked, bases = parse_doc(read(DOC))
    if len(entries) != 4 or len(table) != 6:
        raise Fail("%s: %d anchor entries and %d anchor rows, not 4 and 6" %
                   (DOC, len(entries), len(table)))
    for name, (c_entries, c_table) in ((HEADER, parse_header(read(HEADER))),
                                       (BENCH, parse_bench(read(BENCH)))):
        for i, (d, c) in enumerate(zip(entries, c_entries)):
            if d != c:
                out.append("%s: anchor entry %d is (%s), %s has (%s)" % (name, i + 1, fmt(c), DOC, fmt(d)))
        for key in sorted(table):
            for s in range(4):
                d, c = table[key][s], c_table.get(key, [None] * 4)[s]
                if d != c:
                    out.append("%s: anchor B=%d %s after %d is %s, %s has %s" %
                               (name, key[0], key[1], s + 1, c and fmt(c), DOC, fmt(d)))
    for key, after in sorted(anchors(entries).items()):
        for s in range(4):
            if table[key][s] != after[s]:
                out.append("%s: anchor B=%d %s after %d is %s; its rules give %s" %
                           (DOC, key[0], key[1], s + 1, fmt(table[key][s]), fmt(after[s])))
    acc = (0, 0, 0, 0)
    for s, row in enumerate(worked):
        t, w, acc = sample(12, False, acc, (64, 255, 128, 0))
        if row != (t, w, *acc):
            out.append("%s: worked example sample %d is %s; its rules give %s" %
                       (DOC, s + 1, fmt(row), fmt((t, w, *acc))))
    if len(worked) != 2:
        out.append("%s: the worked example has %d samples, not 2" % (DOC, len(worked)))
    for az, el, b in bases:
        if b != basis(az, el):
            out.append("%s: basis of %g,%g is %s; its rules give %s" %
                       (DOC, az, el, " | ".join(fmt(v) for v in b),
                        " | ".join(fmt(v) for v in basis(az, el))))
    if not bases:
        out.append("%s: no view bases" % DOC)
    out += check_shading(read(DOC), read(HEADER))
    out += stale_citations(root)
    return out


def stale_citations(root):
    out = []
    for dirpath, dirnames, files in os.walk(root):
        rel_dir = os.path.relpath(dirpath, root)
        # Not the repository's own: git, build trees, installed node modules.
        dirnames[:] = [d for d in dirnames
                       if not d.startswith((".git", "build")) and d != "node_modules"
                       and not os.path.exists(os.path.join(dirpath, d, "CMakeCache.txt"))]
        for name in sorted(files):
            rel = os.path.normpath(os.path.join(rel_dir, name))
            if rel in MAY_CITE:
                continue
            try:
                with open(os.path.join(dirpath, name), encoding="utf-8") as f:
                    text = f.read()
            except (UnicodeDecodeError, OSError):
                continue  # binary
            for n, line in enumerate(text.splitlines(), 1):
                if OLD_PLACE.search(line):
                    out.append("%s:%d: cites the contract outside the repository; cite %s" %
                               (rel, n, DOC))
    return out


# ---------------------------------------------------------------- self-test


def mutate_nth_number(text, pattern, n=0):
    """text with the n-th match of `pattern` (one group, an integer) plus 1."""
    ms = list(re.finditer(pattern, text))
    if len(ms) <= n:
        raise Fail("self-test: pattern %r matched %d times" % (pattern, len(ms)))
    m = ms[n]
    return text[:m.start(1)] + str(int(m.group(1)) + 1) + text[m.end(1):]


def bump_doc(text, heading, index, row, col):
    """text with the first integer of cell (row, col) of table `index` after
    `heading` plus 1 (rows counted without the header and the rule)."""
    h = re.search(r"^#+ %s\s*$" % re.escape(heading), text, re.M)
    pos, table, seen, in_table = h.end(), -1, 0, False
    for line in text[h.end():].splitlines(keepends=True):
        if line.startswith("|"):
            if not in_table:
                table, seen, in_table = table + 1, -2, True
            if table == index and seen == row:
                cell = list(re.finditer(r"\|([^|]*)", line))[col]
                num = re.search(r"\d+", cell.group(1))
                s = pos + cell.start(1) + num.start()
                e = s + len(num.group(0))
                return text[:s] + str(int(text[s:e]) + 1) + text[e:]
            seen += 1
        else:
            in_table = False
        pos += len(line)
    raise Fail("self-test: no cell %d,%d in table %d after %s" % (row, col, index, heading))


# (file, description, how to change it, what the report must name)
PLANTS = [
    (DOC, "an anchor table number", lambda t: bump_doc(t, "More anchors", 1, 3, 3),
     "anchor B=12 nearest after 2"),
    (DOC, "an anchor entry", lambda t: bump_doc(t, "More anchors", 0, 2, 2), "anchor entry 3"),
    (DOC, "the worked example", lambda t: bump_doc(t, "Worked example", 0, 2, 4),
     "worked example sample 2"),
    (DOC, "a view basis", lambda t: bump_doc(t, "The basis", 0, 5, 3), "basis of 30,20"),
    (HEADER, "the last anchor number",
     lambda t: mutate_nth_number(t, r"(31778)\}", 0), "anchor B=16 nearest after 4"),
    (HEADER, "an anchor entry", lambda t: mutate_nth_number(t, r"\{(3), 200, 100, 50\}", 0),
     "anchor entry 2"),
    (BENCH, "an anchor number", lambda t: mutate_nth_number(t, r"want\[0\]\[0\]\[1\] = \{16'd(65)", 0),
     "anchor B=8 trunc after 2"),
    (BENCH, "an anchor entry", lambda t: mutate_nth_number(t, r"entries\[3\] = \{8'd(1)", 0),
     "anchor entry 4"),
    (DOC, "a direction index", lambda t: bump_doc(t, "The direction index (octahedral map, 128 x 128 + 1)", 0, 2, 1),
     "direction index anchor 3"),
    (DOC, "a magnitude index", lambda t: bump_doc(t, "The direction index (octahedral map, 128 x 128 + 1)", 0, 7, 3),
     "direction index anchor 8"),
    (DOC, "a reflectance factor", lambda t: bump_doc(t, "The reflectance map (filled by the host)", 0, 1, 4),
     "reflectance anchor 2"),
    (DOC, "a shaded entry", lambda t: bump_doc(t, "The shaded sample", 0, 1, 4), "shaded entry anchor 2"),
    (DOC, "a shaded accumulator", lambda t: bump_doc(t, "The shaded sample", 1, 4, 5),
     "shaded anchor B=16 trunc column 4"),
    (DOC, "an interpolated gradient", lambda t: t.replace("it is\n`(-14, 26, -1)`", "it is\n`(-14, 27, -1)`")
     .replace("it is `(-14, 26, -1)`", "it is `(-14, 27, -1)`"), "interpolated gradient anchor 2"),
    (DOC, "a voxel gradient", lambda t: t.replace("`G(1,1,0) = (28, 26, 29)`", "`G(1,1,0) = (28, 26, 30)`"),
     "voxel gradient anchor 2"),
    (DOC, "a MIP accumulator", lambda t: bump_doc(t, "MIP and MinIP", 0, 3, 3), "MIP anchor B=12 nearest column 2"),
    (DOC, "the direction map's worst angle", lambda t: t.replace("at most **1.88 degrees**", "at most **1.87 degrees**"),
     "worst and mean angle"),
    (HEADER, "a direction index", lambda t: mutate_nth_number(t, r"(15082), \{3", 0), "direction index anchor 3"),
    (HEADER, "a reflectance factor", lambda t: mutate_nth_number(t, r"8283, (97)", 0), "reflectance anchor 3"),
    (HEADER, "a shaded accumulator", lambda t: mutate_nth_number(t, r"(12859)\}\}\}", 0),
     "shaded anchor B=16 nearest column 4"),
    (HEADER, "a MIP accumulator", lambda t: mutate_nth_number(t, r"\{(48), 4, 8, 11\}", 0),
     "MIP anchor B=12 nearest column 2"),
    (HEADER, "an interpolated gradient", lambda t: mutate_nth_number(t, r"0x2000, (9), 16, -8", 0),
     "interpolated gradient anchor 1"),
    ("host/core/datapath.h", "a citation of the old place",
     lambda t: "// See ../" + "shared" + "/spec/DATAPATH.md.\n" + t, "host/core/datapath.h:1: cites"),
]


def self_test(root):
    scratch = tempfile.mkdtemp(prefix="check_contract.")
    try:
        for rel in sorted({p[0] for p in PLANTS} | {DOC, HEADER, BENCH}):
            os.makedirs(os.path.dirname(os.path.join(scratch, rel)), exist_ok=True)
            shutil.copy(os.path.join(root, rel), os.path.join(scratch, rel))
        before = check(scratch)
        if before:
            print("check_contract: the unchanged copy already fails:\n" + "\n".join(before))
            return 1
        failed = 0
        for rel, what, change, want in PLANTS:
            full = os.path.join(scratch, rel)
            with open(full) as f:
                text = f.read()
            changed = change(text)
            if changed == text:
                raise Fail("self-test: changing %s of %s changed nothing" % (what, rel))
            with open(full, "w") as f:
                f.write(changed)
            try:
                found = check(scratch)
            except Fail as e:
                found = [str(e)]
            if any(want in v for v in found):
                print("check_contract: caught %s changed in %s" % (what, rel))
            else:
                print("check_contract: NOT CAUGHT: %s changed in %s (%s)" % (what, rel, found))
                failed += 1
            with open(full, "w") as f:
                f.write(text)
        if failed:
            return 1
        print("check_contract: all %d changes caught" % len(PLANTS))
        return 0
    finally:
        shutil.rmtree(scratch)


def main(argv):
    try:
        if len(argv) >= 2 and argv[1] == "--self-test":
            return self_test(argv[2] if len(argv) > 2 else ".")
        root = argv[1] if len(argv) > 1 else "."
        found = check(root)
    except (Fail, OSError) as e:
        print("check_contract: %s" % e)
        return 1
    for v in found:
        print(v)
    if found:
        print("check_contract: %d disagreement(s) with %s" % (len(found), DOC))
        return 1
    print("check_contract: %s, %s and %s agree (4 entries, 24 anchors, the worked example, "
          "the view bases, the Shading tables as scripts/shade_ref.py recomputes them), and "
          "nothing cites the contract outside the repository" % (DOC, HEADER, BENCH))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
