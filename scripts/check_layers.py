#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The layering of host/ and sim/, checked on every project include.

Usage: check_layers.py [ROOT]          every violation on a line, exit 1 if any
       check_layers.py --self-test ROOT   plants one forbidden include a rule
                                          in a scratch copy and checks each is
                                          caught (and the copy passes before)

The rules (docs/ARCHITECTURE.md): core uses nothing else of host/; io and
core never use engines; the software engines never use the driver or sim/;
only engines/rtl and engines/systemc include sim/ (the loop they share,
engines/hardware, only the driver); sim/ never includes host/;
nothing includes cli/ or serve/ but themselves (and cli, at the top, serve);
python/ (the Python module, beside cli) uses core, io, engines and analysis.
tests/host/<layer>/ may include what <layer> may, plus tests/, and as
fixtures io's volumes and the software engine (the reference renders).
Every header's include guard is its path: host/engines/registry.h is
VRC_HOST_ENGINES_REGISTRY_H_ (so a moved header cannot keep an old guard).
"""

import os
import re
import shutil
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s+"((?:host|sim|rtl|tests)/[^"]+)"')
ENGINE_API = r"host/engines/[^/]+$"  # the interface (and registry) beside the engines
CORE = [r"host/core/"]
# (folder, the include paths it may use), the first matching folder applies.
RULES = [
    ("host/core/", CORE),
    ("host/io/", CORE + [r"host/io/"]),
    ("host/driver/", CORE + [r"host/driver/", r"rtl/vrc_(rc_)?pkg\.h$"]),
    ("host/engines/software/", CORE + [ENGINE_API, r"host/engines/software/"]),
    # The loop every hardware engine shares: the driver, never sim/.
    ("host/engines/hardware/", CORE + [ENGINE_API, r"host/engines/hardware/", r"host/driver/",
                                       r"rtl/vrc_(rc_)?pkg\.h$"]),
    ("host/engines/rtl/", CORE + [ENGINE_API, r"host/engines/rtl/", r"host/engines/hardware/",
                                  r"host/driver/", r"sim/(?!systemc/)", r"rtl/vrc_(rc_)?pkg\.h$"]),
    ("host/engines/systemc/", CORE + [ENGINE_API, r"host/engines/systemc/",
                                      r"host/engines/hardware/", r"host/driver/", r"sim/",
                                      r"rtl/vrc_(rc_)?pkg\.h$"]),
    ("host/engines/", CORE + [r"host/engines/"]),
    ("host/analysis/", CORE + [r"host/io/", r"host/engines/", r"host/analysis/"]),
    ("host/parallel/", CORE + [r"host/io/", r"host/engines/", r"host/parallel/"]),
    ("host/serve/", CORE + [r"host/io/", r"host/engines/", r"host/analysis/", r"host/serve/"]),
    ("host/cli/", [r"host/"]),
    # The Python module, beside cli at the top: every library, not cli or serve.
    ("host/python/", [r"host/(core|io|engines|analysis|python)/"]),
    ("sim/", [r"sim/", r"rtl/vrc_(rc_)?pkg\.h$"]),
]


def allowed_for(path):
    """The allowed include patterns of a file, or None when it is not checked."""
    extra = []
    if path.startswith("tests/host/"):
        layer = path[len("tests/"):]
        # Fixtures: io's generated and imported volumes, and the software
        # engine as the reference a render is checked against.
        extra = [r"tests/", r"host/io/", ENGINE_API, r"host/engines/software/"]
        if layer.count("/") < 2:  # tests/host/x_util.h: helpers of every test
            return [r"host/", r"tests/"]
        path = layer
    for folder, allowed in RULES:
        if path.startswith(folder):
            return allowed + extra
    return None


def violations(root):
    out = []
    for top in ("host", "sim", "tests/host"):
        for dirpath, dirnames, files in os.walk(os.path.join(root, top)):
            dirnames[:] = [d for d in dirnames if d != "node_modules"]
            for name in sorted(files):
                if not name.endswith((".h", ".cc", ".in", ".cpp")):
                    continue
                full = os.path.join(dirpath, name)
                rel = os.path.relpath(full, root)
                allowed = allowed_for(rel)
                if allowed is None:
                    continue
                with open(full, errors="replace") as f:
                    for n, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if m and not any(re.match(a, m.group(1)) for a in allowed):
                            out.append("%s:%d: includes %s across a layer" % (rel, n, m.group(1)))
    return out


GUARD = re.compile(r"^#ifndef\s+(\w+)\s*\n#define\s+(\w+)", re.M)


def guard_for(rel):
    return "VRC_" + re.sub(r"[^A-Za-z0-9]", "_", rel).upper() + "_"


def guard_violations(root):
    out = []
    for top in ("host", "sim", "tests"):
        for dirpath, dirnames, files in os.walk(os.path.join(root, top)):
            dirnames[:] = [d for d in dirnames if d != "node_modules" and not d.startswith("build")]
            for name in sorted(files):
                if not name.endswith(".h"):
                    continue
                full = os.path.join(dirpath, name)
                rel = os.path.relpath(full, root)
                with open(full, errors="replace") as f:
                    m = GUARD.search(f.read())
                want = guard_for(rel)
                if not m or m.group(1) != m.group(2):
                    out.append("%s: no include guard (want %s)" % (rel, want))
                elif m.group(1) != want:
                    out.append("%s: include guard %s, want %s" % (rel, m.group(1), want))
    return out


# One forbidden include a rule: (file to plant it in, the include).
PLANTS = [
    ("host/core/volume.cc", "host/io/importers.h"),             # core uses nothing else
    ("host/core/datapath.h", "host/engines/renderer.h"),        # core never uses engines
    ("host/io/image.h", "host/engines/renderer.h"),             # io never uses engines
    ("host/engines/software/software_renderer.cc", "host/driver/pci_driver.h"),
    ("host/engines/software/software_renderer.cc", "sim/board.h"),
    ("host/driver/pci_driver.cc", "sim/board.h"),               # the driver never sim/
    ("host/engines/hardware/render_loop.cc", "sim/board.h"),    # the shared loop never sim/
    ("host/engines/hardware/render_loop.cc", "host/engines/rtl/rtl_engine.h"),
    ("host/analysis/bench.cc", "sim/board.h"),                  # only hardware engines
    ("sim/board_impl.h", "host/core/datapath.h"),               # sim/ never host/
    ("host/analysis/analysis.cc", "host/serve/server.h"),       # nothing uses serve
    ("host/serve/server.cc", "host/cli/commands.h"),            # nothing uses cli
    ("host/python/module.cc", "host/cli/volume_args.h"),        # python beside cli
    ("host/parallel/split_render.cc", "host/analysis/bench.h"),     # parallel beside analysis
    ("tests/host/io/import_test.cc", "host/engines/rtl/rtl_engine.h"),  # tests as their layer
    ("tests/host/core/volume_test.cc", "host/analysis/bench.h"),
]


def self_test(root):
    scratch = tempfile.mkdtemp(prefix="check_layers.")
    try:
        for top in ("host", "sim", "tests"):
            shutil.copytree(os.path.join(root, top), os.path.join(scratch, top),
                            ignore=shutil.ignore_patterns("node_modules", "build*"))
        before = violations(scratch)
        if before:
            print("check_layers: the unplanted copy already fails:\n" + "\n".join(before))
            return 1
        failed = 0
        for path, include in PLANTS:
            full = os.path.join(scratch, path)
            with open(full) as f:
                text = f.read()
            with open(full, "w") as f:
                f.write('#include "%s"\n' % include + text)
            found = violations(scratch)
            want = "%s:1: includes %s" % (path, include)
            if not any(v.startswith(want) for v in found):
                print("check_layers: NOT CAUGHT: %s including %s" % (path, include))
                failed += 1
            else:
                print("check_layers: caught %s including %s" % (path, include))
            with open(full, "w") as f:
                f.write(text)
        # A header whose guard is not its path.
        guarded = os.path.join(scratch, "host", "engines", "registry.h")
        with open(guarded) as f:
            text = f.read()
        with open(guarded, "w") as f:
            f.write(text.replace("VRC_HOST_ENGINES_REGISTRY_H_", "VRC_HOST_REGISTRY_H_"))
        if any(v.startswith("host/engines/registry.h: include guard") for v in guard_violations(scratch)):
            print("check_layers: caught host/engines/registry.h with a guard not its path")
        else:
            print("check_layers: NOT CAUGHT: host/engines/registry.h with a guard not its path")
            failed += 1
        if failed:
            return 1
        print("check_layers: all %d planted includes and the guard caught" % len(PLANTS))
        return 0
    finally:
        shutil.rmtree(scratch)


def main(argv):
    if len(argv) >= 2 and argv[1] == "--self-test":
        return self_test(argv[2] if len(argv) > 2 else ".")
    root = argv[1] if len(argv) > 1 else "."
    if not os.path.isdir(os.path.join(root, "host")):
        print("check_layers: %s: no host/ folder" % root, file=sys.stderr)
        return 2
    found = violations(root)
    for v in found:
        print(v)
    guards = guard_violations(root)
    for v in guards:
        print(v)
    if found or guards:
        print("check_layers: %d include(s) across a layer (docs/ARCHITECTURE.md), "
              "%d include guard(s) not their path" % (len(found), len(guards)))
        return 1
    print("check_layers: every include of host/, sim/ and tests/host/ follows the layers; "
          "every header's guard is its path")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
