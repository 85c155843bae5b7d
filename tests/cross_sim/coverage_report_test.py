#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The threshold check of `make coverage` bites: scripts/coverage_report.py
run on small synthetic Verilator coverage files, above and below the bars
(CTest verif_coverage_threshold, in `make test`; `make coverage` itself is
too slow for it). Each case asserts the exit status and the file the
failure names.

Usage: coverage_report_test.py scripts/coverage_report.py
"""
import json
import os
import subprocess
import sys
import tempfile

REPORT = sys.argv[1] if len(sys.argv) > 1 else "scripts/coverage_report.py"
failures = []


def point(path, kind, line, obj, count, col=3):
    return "C '\x01f\x02%s\x01l\x02%d\x01n\x02%d\x01page\x02v_%s/m\x01o\x02%s\x01h\x02top.u' %d\n" % (
        path, line, col, kind, obj, count)


def dat(tmp, name, pts):
    path = os.path.join(tmp, name)
    with open(path, "w", encoding="latin-1") as f:
        f.write("# SystemC::Coverage-3\n")
        f.writelines(pts)
    return path


def file_points(path, line=(20, 20), branch=(10, 10), toggle=(100, 100)):
    """`covered` of `total` points of each kind for one source file."""
    pts = []
    for kind, (covered, total) in (("line", line), ("branch", branch), ("toggle", toggle)):
        for i in range(total):
            obj = "sig[%d]" % i if kind == "toggle" else "block"
            pts.append(point(path, kind, 100 + i if kind != "toggle" else 5, obj, 1 if i < covered else 0))
    return pts


def run(tmp, dats, waivers=None, points=()):
    out = os.path.join(tmp, "out")
    cmd = [sys.executable, REPORT, "--rtl", os.path.join(tmp, "rtl"), "--out", out]
    if waivers is not None:
        wpath = os.path.join(tmp, "waivers.txt")
        with open(wpath, "w") as f:
            f.write(waivers)
        cmd += ["--waivers", wpath]
    for p in points:
        cmd += ["--points", p]
    r = subprocess.run(cmd + dats, capture_output=True, text=True)
    report = None
    if os.path.exists(os.path.join(out, "coverage.json")):
        with open(os.path.join(out, "coverage.json")) as f:
            report = json.load(f)
        os.remove(os.path.join(out, "coverage.json"))
    return r.returncode, r.stderr, report


def expect(name, got, want, stderr, needle=None):
    if got != want or (needle and needle not in stderr):
        failures.append("%s: exit %d (want %d), stderr: %s" % (name, got, want, stderr.strip()))
    else:
        print("ok   %s" % name)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        rtl = os.path.join(tmp, "rtl")
        os.makedirs(os.path.join(rtl, "sub"))
        a, b = os.path.join(rtl, "a.sv"), os.path.join(rtl, "sub", "b.sv")
        for path, text in ((a, "module a;\nendmodule\n"), (b, "module b;\nendmodule\n"),
                           (os.path.join(rtl, "pkg.sv"), "package p;\nendpackage\n")):
            with open(path, "w") as f:
                f.write(text)
        other = os.path.join(tmp, "harness.sv")  # outside rtl/: ignored

        good = file_points(a) + file_points(b) + [point(other, "line", 1, "block", 0)]
        rc, err, rep = run(tmp, [dat(tmp, "good.dat", good)])
        expect("every file at 100 %: passes", rc, 0, err)
        if rep and (rep["scope"] != ["rtl/a.sv", "rtl/sub/b.sv"] or
                    rep["per_file"]["rtl/a.sv"]["toggle"]["points"] != [100, 100]):
            failures.append("scope or per-file points wrong: %s" % json.dumps(rep["per_file"]))

        edge = file_points(a, line=(19, 20), toggle=(90, 100)) + file_points(b)
        rc, err, _ = run(tmp, [dat(tmp, "edge.dat", edge)])
        expect("line 95 %, toggle 90 % exactly: passes", rc, 0, err)

        low_line = file_points(a, line=(18, 20)) + file_points(b)
        rc, err, _ = run(tmp, [dat(tmp, "low_line.dat", low_line)])
        expect("line 90 % in one file: fails", rc, 1, err, "rtl/a.sv: line 90.00 % (18/20) below 95 %")

        low_branch = file_points(a) + file_points(b, branch=(9, 10))
        rc, err, _ = run(tmp, [dat(tmp, "low_branch.dat", low_branch)])
        expect("branch 90 % in one file: fails", rc, 1, err, "rtl/sub/b.sv: branch 90.00 %")

        # Overall 98.6 % toggle, but one file at 85 %: per file, it fails.
        low_tog = file_points(a, toggle=(85, 100)) + file_points(b, toggle=(1000, 1000))
        low_tog_dat = dat(tmp, "low_tog.dat", low_tog)
        rc, err, rep = run(tmp, [low_tog_dat])
        expect("toggle 85 % in one file, 98.6 % overall: fails", rc, 1, err,
               "rtl/a.sv: toggle 85.00 % (85/100) below 90 %")
        if rep and rep["overall"]["toggle"]["points"] != [1085, 1100]:
            failures.append("overall toggle points %s" % rep["overall"]["toggle"])

        waivers = "toggle rtl/a.sv sig[90:85] | bits a counter never reaches in a test\n"
        rc, err, rep = run(tmp, [low_tog_dat], waivers)
        expect("the same with 6 bits waived (85/94): passes", rc, 0, err)
        if rep and (len(rep["waived"]) != 6 or rep["waived"][0]["reason"] !=
                    "bits a counter never reaches in a test"):
            failures.append("waived points not reported with their reason: %s" % rep["waived"])

        rc, err, _ = run(tmp, [low_tog_dat], "toggle rtl/a.sv sig[90:85] |  \n")
        expect("a waiver without its reason: bad input", rc, 2, err, "the reason written out")

        rc, err, _ = run(tmp, [dat(tmp, "only_a.dat", file_points(a))])
        expect("a module no harness instruments: fails", rc, 1, err,
               "rtl/sub/b.sv: no coverage points")

        # Two harnesses: a point one misses and the other hits is covered.
        half1 = file_points(a, line=(10, 20)) + file_points(b)
        half2 = [point(a, "line", 100 + i, "block", 1) for i in range(10, 20)]
        rc, err, _ = run(tmp, [dat(tmp, "h1.dat", half1), dat(tmp, "h2.dat", half2)])
        expect("points merged over harnesses: passes", rc, 0, err)

        pts = os.path.join(tmp, "points.json")
        with open(pts, "w") as f:
            json.dump({"harness": "x", "bits": 8, "cover": {"hit": 3, "never": 0}}, f)
        rc, err, _ = run(tmp, [dat(tmp, "good2.dat", good)], points=[pts])
        expect("a cover point never hit: fails", rc, 1, err, "harness x: cover point never never hit")

        # A harness whose model counts its cover points in the coverage file
        # (the ray-casting core's, vrc regress --coverage): --user-points
        # makes its points JSON, a cover never hit then fails the run.
        def user(h, count):
            return ("C '\x01f\x02%s\x01l\x0290\x01n\x021\x01page\x02v_user/m\x01o\x02cov"
                    "\x01h\x02%s' %d\n" % (a, h, count))
        udat = dat(tmp, "user.dat", good + [user("top.u.cov_hit", 4), user("top.u.cov_never", 0)])
        r = subprocess.run([sys.executable, REPORT, "--user-points", udat, "--harness", "rc",
                            "--bits", "12"], capture_output=True, text=True)
        upts = None
        try:
            upts = json.loads(r.stdout)
        except ValueError:
            pass
        if r.returncode != 0 or upts != {"harness": "rc", "bits": 12,
                                         "cover": {"top.u.cov_hit": 4, "top.u.cov_never": 0}}:
            failures.append("--user-points: exit %d, %r %s" % (r.returncode, r.stdout, r.stderr))
        else:
            print("ok   --user-points: the cover points of a coverage file, by hierarchy")
            upath = os.path.join(tmp, "user_points.json")
            with open(upath, "w") as f:
                f.write(r.stdout)
            rc, err, _ = run(tmp, [udat], points=[upath])
            expect("a user cover point never hit: fails", rc, 1, err,
                   "harness rc: cover point top.u.cov_never never hit")
        r = subprocess.run([sys.executable, REPORT, "--user-points", dat(tmp, "g3.dat", good),
                            "--harness", "rc", "--bits", "12"], capture_output=True, text=True)
        expect("--user-points of a file without any: bad input", r.returncode, 2, r.stderr,
               "no functional cover points")

        rc, err, _ = run(tmp, [os.path.join(tmp, "missing.dat")])
        expect("a missing coverage file: bad input", rc, 2, err, "missing.dat: cannot open")
    if failures:
        for f in failures:
            print("FAIL %s" % f)
        return 1
    print("coverage threshold check: all cases as expected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
