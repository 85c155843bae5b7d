#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The tables of scripts/fpga_raycast.sh (docs/FPGA.md "The ray-casting pipeline").

  fits PACK_LOG                         yes / no: every resource within the part
  entry DESIGN PART B TOP MHZ STAT PACK_LOG [SEED=REPORT.json ...]
                                        one build as a JSON line
  gradient STAT                         vrc_rc_gradient alone, Yosys counts only
  summary OUT SEEDS MHZ ENTRY...        writes OUT/report.json and OUT/summary.md
"""
import json
import os
import re
import sys

PARTS = {"up5k": "iCE40UP5K-SG48", "hx8k": "iCE40HX8K-CT256"}
# The resources the tables show, as nextpnr's utilisation names them.
RESOURCES = ["ICESTORM_LC", "ICESTORM_DSP", "ICESTORM_RAM", "ICESTORM_SPRAM", "SB_IO", "SB_GB"]


def utilisation(pack_log):
    """{resource: (used, available)} from nextpnr's "Device utilisation"."""
    util = {}
    for m in re.finditer(r"^Info:\s+(\w+):\s+(\d+)/\s*(\d+)\s+\d+%", open(pack_log).read(), re.M):
        util[m.group(1)] = (int(m.group(2)), int(m.group(3)))
    if "ICESTORM_LC" not in util:
        sys.exit(f"fpga_raycast_report: {pack_log}: no device utilisation found")
    return util


def over(util):
    return {k: [u, a] for k, (u, a) in util.items() if u > a}


def yosys_counts(stat_path):
    stat = open(stat_path).read()

    def count(pattern):
        return sum(int(n) for n in re.findall(r"^\s+" + pattern + r"\s+(\d+)\s*$", stat, re.M))
    cells = re.findall(r"Number of cells:\s+(\d+)", stat)
    if not cells:
        sys.exit(f"fpga_raycast_report: {stat_path}: no cell count")
    return {"cells": int(cells[-1]), "luts": count(r"SB_LUT4"), "ffs": count(r"SB_DFF\w*"),
            "carries": count(r"SB_CARRY"), "mac16": count(r"SB_MAC16"),
            "brams": count(r"SB_RAM40_4K\w*"), "sprams": count(r"SB_SPRAM256KA"),
            "latches": count(r"\$_DLATCH\w*") + count(r"SB_LATCH\w*")}


DESIGNS = {"whole": "whole pipeline", "back": "back end", "front": "front end"}


def entry(design, part, bits, top, mhz, stat_path, pack_log, results):
    util = utilisation(pack_log)
    e = {"design": design, "part": part, "device": PARTS[part], "bits": int(bits), "top": top,
         "target_mhz": float(mhz)}
    e["vox_bits"] = int(os.environ.get("FPGA_RC_VOXBITS", "16"))
    e.update(yosys_counts(stat_path))
    e["utilisation"] = {k: list(util[k]) for k in RESOURCES if k in util}
    e["over"] = over(util)
    e["fits"] = not e["over"]
    seeds = []
    for r in results:
        seed, path = r.split("=", 1)
        rep = json.load(open(path))
        achieved, net = min((v["achieved"], k) for k, v in rep["fmax"].items())
        seeds.append({"seed": int(seed), "fmax_mhz": round(achieved, 2), "clock_net": net,
                      "logic_cells": rep["utilization"]["ICESTORM_LC"]["used"]})
    e["seeds"] = seeds
    if seeds:
        e["timing_met"] = any(s["fmax_mhz"] >= float(mhz) for s in seeds)
    return e


def pct(used, avail):
    return f"{100.0 * used / avail:.0f} %" if avail else "-"


def summary(out, seeds, mhz, entries):
    def atomic(path, text):
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    builds = [e for e in entries if "part" in e]
    grads = [e for e in entries if e.get("block") == "vrc_rc_gradient"]
    atomic(f"{out}/report.json", json.dumps(
        {"seeds": [int(s) for s in seeds.split()], "target_mhz": float(mhz),
         "builds": builds, "gradient": grads[0] if grads else None}, indent=2) + "\n")
    lines = ["# The ray-casting pipeline on the iCE40", "",
             f"`make fpga-raycast` (scripts/fpga_raycast.sh): rtl/fpga/vrc_rc_fpga_pipe.sv, Yosys "
             f"synth_ice40, nextpnr-ice40 at {mhz} MHz, seeds {seeds}. Counts are Yosys's; "
             "the utilisation is nextpnr's after packing (used / available).", "",
             "| design | part | B | voxel bits | LUT4 | flip-flops | SB_CARRY | SB_MAC16 | SB_RAM40_4K | SPRAM | "
             "logic cells | DSP | block RAM | fits | Fmax (MHz) by seed |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for e in builds:
        u = e["utilisation"]

        def cell(k):
            if k not in u:
                return "-"
            used, avail = u[k]
            return f"{used} / {avail} ({pct(used, avail)})"
        fm = ", ".join(f"{s['seed']}: {s['fmax_mhz']:.2f}" for s in e["seeds"]) or "not placed"
        lines.append(f"| {DESIGNS[e['design']]} | {e['device']} | {e['bits']} | {e.get('vox_bits', 16)} | {e['luts']} | {e['ffs']} | {e['carries']} | "
                     f"{e['mac16']} | {e['brams']} | {e['sprams']} | {cell('ICESTORM_LC')} | "
                     f"{cell('ICESTORM_DSP')} | {cell('ICESTORM_RAM')} | "
                     f"{'yes' if e['fits'] else '**no**'} | {fm} |")
    for e in builds:
        if not e["fits"]:
            parts = ", ".join(f"{k} {u} of {a} (+{u - a}, {pct(u, a)})" for k, (u, a) in e["over"].items())
            lines.append(f"\n{DESIGNS[e['design']]}, {e['device']}, B = {e['bits']}: does not fit: {parts}.")
    if grads:
        g = grads[0]
        lines.append(f"\nvrc_rc_gradient alone (16-bit, synth_ice40 -dsp, not in the pipeline): "
                     f"{g['luts']} LUT4, {g['ffs']} flip-flops, {g['carries']} SB_CARRY, "
                     f"{g['mac16']} SB_MAC16.")
    atomic(f"{out}/summary.md", "\n".join(lines) + "\n")
    print("\n".join(lines))


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    cmd = argv[1]
    if cmd == "fits" and len(argv) == 3:
        print("yes" if not over(utilisation(argv[2])) else "no")
    elif cmd == "entry" and len(argv) >= 9:
        print(json.dumps(entry(*argv[2:9], argv[9:])))
    elif cmd == "gradient" and len(argv) == 3:
        g = {"block": "vrc_rc_gradient"}
        g.update(yosys_counts(argv[2]))
        print(json.dumps(g))
    elif cmd == "summary" and len(argv) >= 5:
        summary(argv[2], argv[3], argv[4], [json.loads(e) for e in argv[5:]])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
