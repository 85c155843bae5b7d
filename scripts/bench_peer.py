#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""make bench-peer: vrc beside VTK's fixed-point ray caster, on the walnut CT.

Renders the walnut (make data's BUILD/data/walnut/walnut.vvd) with VTK 9.1's
vtkFixedPointVolumeRayCastMapper (trilinear, composite, no shading) and with
vrc through its Python module, warm, at each view on 1 and 2 threads, and
prints the median times and their ratios (issue 30's table). Both do the
same work:

- the same transfer function: vrc's map of the walnut (the automatic one,
  gray over the Otsu window, or `--map bone`, the README's), given to VTK as
  the control points vrc's map is made of, each level read from vrc's own
  table (the script checks that those points rebuild vrc's table exactly);
  vrc's opacity a / 128 a sample is VTK's opacity at a unit distance of one
  voxel (ScalarOpacityUnitDistance 1, the volume's spacing 1);
- the same rays: VTK's camera is vrc's orthographic view (parallel
  projection, direction D, up -V, one pixel a voxel: the parallel scale
  half the image's height, the focal point the image's centre), the render
  window vrc's image size, ImageSampleDistance 1 and SampleDistance 1 (vrc
  samples one voxel apart), AutoAdjustSampleDistances off;
- and the picture is compared: VTK's ray-cast image (the mapper's own,
  over black; the frame its render window shows resamples it, and is
  compared too) against vrc's maximum-quality picture of the same view
  (`over` black), as the mean absolute difference a channel (0..255), the
  largest and the PSNR.

Both keep what they derive from the volume between renders: VTK its
min-max volume until the image's Modified() (the script touches only the
mapper), vrc.Volume its min-max blocks (docs/PYTHON.md, "Renders of one
volume"); the script prints how often vrc built them.

Times: vrc, the wall time of vrc.render() in Python (the module's work,
its statistics included; the engine's own seconds are printed too); VTK,
the mapper's own GetTimeToDraw() (its whole frame beside it). The median
of --renders renders after --warm unmeasured ones, VTK's and vrc's in
turns, so that a load from elsewhere hits both alike.

Needs VTK's Python module (python3-vtk9; scripts/install-deps.sh peer) and a
display: without DISPLAY the script runs itself again under xvfb-run.

  scripts/bench_peer.py [--build BUILD] [--data DIR] [--views 35,25/60,40/0,0]
                        [--threads 1,2] [--renders 15] [--map auto|bone] [--json FILE]
"""
import argparse
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time


def fail(msg, code=1):
    print("bench-peer: " + msg, file=sys.stderr)
    sys.exit(code)


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build", help="vrc's build folder (default build)")
    ap.add_argument("--data", default="", help="the real volumes (default BUILD/data)")
    ap.add_argument("--views", default="35,25/60,40/0,0",
                    help="AZ,EL views separated by / (default 35,25/60,40/0,0)")
    ap.add_argument("--threads", default="1,2", help="thread counts (default 1,2)")
    ap.add_argument("--renders", type=int, default=15, help="timed renders a figure (median)")
    ap.add_argument("--warm", type=int, default=3, help="unmeasured renders first")
    ap.add_argument("--map", default="auto", choices=["auto", "bone"],
                    help="vrc's walnut map: auto (vrc's own, no --map) or bone")
    ap.add_argument("--json", default="", help="also write the figures to this file")
    a = ap.parse_args()
    try:
        a.view_list = [tuple(float(x) for x in v.split(",")) for v in a.views.split("/")]
        if any(len(v) != 2 or not all(math.isfinite(x) for x in v) for v in a.view_list):
            raise ValueError
    except ValueError:
        fail("--views '%s': expected AZ,EL[/AZ,EL...]" % a.views, 2)
    try:
        a.thread_list = [int(t) for t in a.threads.split(",")]
        if any(t < 1 or t > 256 for t in a.thread_list):
            raise ValueError
    except ValueError:
        fail("--threads '%s': expected counts 1..256 separated by commas" % a.threads, 2)
    if not 1 <= a.renders <= 1000:
        fail("--renders %d: must be 1 .. 1000" % a.renders, 2)
    if not 0 <= a.warm <= 100:
        fail("--warm %d: must be 0 .. 100" % a.warm, 2)
    return a


def ensure_display():
    """Runs the script again under xvfb-run when there is no display."""
    if os.environ.get("DISPLAY") or os.environ.get("VRC_BENCH_PEER_XVFB"):
        return
    if not shutil.which("xvfb-run"):
        fail("no DISPLAY and no xvfb-run: scripts/install-deps.sh peer installs xvfb")
    env = dict(os.environ, VRC_BENCH_PEER_XVFB="1")
    cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", sys.executable,
           os.path.abspath(__file__)] + sys.argv[1:]
    sys.exit(subprocess.call(cmd, env=env))


def ensure_python(build):
    """Runs the script again under the Python vrc's module was built for
    (BUILD/CMakeCache.txt's Python_EXECUTABLE) when this is another one."""
    want = ""
    try:
        with open(os.path.join(build, "CMakeCache.txt")) as f:
            for line in f:
                if line.startswith("Python_EXECUTABLE:"):
                    want = line.split("=", 1)[1].strip()
                    break
    except OSError:
        fail("%s is not a configured build folder (make configure)" % build)
    if want and os.path.realpath(want) != os.path.realpath(sys.executable) and \
            not os.environ.get("VRC_BENCH_PEER_PYTHON"):
        env = dict(os.environ, VRC_BENCH_PEER_PYTHON="1")
        sys.exit(subprocess.call([want, os.path.abspath(__file__)] + sys.argv[1:], env=env))


def import_modules(build):
    try:
        import numpy  # noqa: F401
        import vtk  # noqa: F401
    except ImportError as e:
        fail("%s (%s): scripts/install-deps.sh peer installs python3-vtk9 and numpy"
             % (e, sys.executable))
    sys.path.insert(0, os.path.join(os.path.abspath(build), "host", "python"))
    try:
        import vrc  # noqa: F401
    except ImportError as e:
        fail("%s: build vrc's Python module first (cmake --build %s --target vrc_python)"
             % (e, build))


def machine():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    flags = set()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    flags = set(line.split(":", 1)[1].split())
                    break
    except OSError:
        pass
    simd = ("avx512" if {"avx512f", "avx512bw"} <= flags else "avx2" if "avx2" in flags
            else "no avx2")
    return {"cpu": cpu, "nproc": os.cpu_count(), "simd": simd, "system": platform.platform()}


# ---- the transfer function: vrc's map as control points --------------------------------


def preset_knots(name, size, lo, hi):
    """The values of vrc's windowed preset's control points (host/core/map_table.cc
    PresetCurve, host/core/auto_map.cc WindowedPreset): colour, then opacity."""
    fractions = {"gray": [(0, 1), (1, 1)], "bone": [(0, 2), (1, 2), (2, 2)]}[name]
    span = hi - lo
    colour = []
    for num, den in fractions:
        v = (size - 1) * num // den
        k = lo + (v * span + (size - 1) // 2) // (size - 1)
        if not colour or k > colour[-1]:
            colour.append(k)
    return colour, [lo, hi]


def interpolate(points, size):
    """vrc's InterpolateCurve: linear between the points, rounded half up,
    constant outside them."""
    import numpy as np
    vals = np.array([p[0] for p in points], dtype=np.int64)
    levels = np.array([p[1] for p in points], dtype=np.int64)
    v = np.arange(size, dtype=np.int64)
    out = np.empty(size, dtype=np.int64)
    out[v <= vals[0]] = levels[0]
    out[v >= vals[-1]] = levels[-1]
    for (v0, l0), (v1, l1) in zip(points, points[1:]):
        s = (v > v0) & (v <= v1)
        d = v1 - v0
        n = l0 * (v1 - v[s]) + l1 * (v[s] - v0)
        out[s] = (2 * n + d) // (2 * d)
    return out


def map_points(m, preset):
    """Per component (r, g, b, a) the control points (value, level) of vrc's map
    `m`, levels read from its table; checked to rebuild the table exactly."""
    rgba = m.rgba().astype("int64")
    lo, hi = m.stored_window
    colour, alpha = preset_knots(preset, m.size, lo, hi)
    pts = []
    for c in range(4):
        knots = alpha if c == 3 else colour
        p = [(k, int(rgba[k, c])) for k in knots]
        if not (interpolate(p, m.size) == rgba[:, c]).all():
            fail("the control points %s do not rebuild vrc's map (component %d)" % (p, c))
        pts.append(p)
    return pts


# ---- VTK ------------------------------------------------------------------------------


class VtkScene:
    """The walnut in VTK: the volume, its transfer functions, a render window."""

    def __init__(self, vol, points):
        import vtk
        from vtk.util import numpy_support
        arr = vol.array  # (nz, ny, nx), x fastest in memory
        nx, ny, nz = vol.dims
        img = vtk.vtkImageData()
        img.SetDimensions(nx, ny, nz)
        img.SetSpacing(1, 1, 1)  # voxel units: a sample step of 1 is one voxel
        img.SetOrigin(0, 0, 0)
        scalars = numpy_support.numpy_to_vtk(arr.ravel(), deep=True,
                                             array_type=vtk.VTK_UNSIGNED_SHORT)
        img.GetPointData().SetScalars(scalars)
        ctf = vtk.vtkColorTransferFunction()
        # The colour components share their knots (a preset's colour stops).
        for i, (value, _) in enumerate(points[0]):
            ctf.AddRGBPoint(value, points[0][i][1] / 255.0, points[1][i][1] / 255.0,
                            points[2][i][1] / 255.0)
        otf = vtk.vtkPiecewiseFunction()
        for value, level in points[3]:
            otf.AddPoint(value, level / 128.0)
        prop = vtk.vtkVolumeProperty()
        prop.SetColor(ctf)
        prop.SetScalarOpacity(otf)
        prop.SetScalarOpacityUnitDistance(1.0)
        prop.SetInterpolationTypeToLinear()
        prop.ShadeOff()
        mapper = vtk.vtkFixedPointVolumeRayCastMapper()
        mapper.SetInputData(img)
        mapper.SetBlendModeToComposite()
        mapper.AutoAdjustSampleDistancesOff()
        mapper.LockSampleDistanceToInputSpacingOff()
        mapper.SetSampleDistance(1.0)
        mapper.SetInteractiveSampleDistance(1.0)
        mapper.SetImageSampleDistance(1.0)
        mapper.SetMinimumImageSampleDistance(1.0)
        mapper.SetMaximumImageSampleDistance(1.0)
        mapper.IntermixIntersectingGeometryOff()
        volume = vtk.vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(prop)
        ren = vtk.vtkRenderer()
        ren.SetBackground(0, 0, 0)
        ren.AddVolume(volume)
        win = vtk.vtkRenderWindow()
        win.SetOffScreenRendering(1)
        win.SetMultiSamples(0)
        win.AddRenderer(ren)
        self.vtk, self.mapper, self.ren, self.win = vtk, mapper, ren, win

    def set_view(self, stats):
        """vrc's orthographic view (its render's basis, u_lo, v_lo, size)."""
        b = stats["basis"]
        u, v, d = ([c / 65536.0 for c in b[k]] for k in ("u", "v", "d"))
        w, h = stats["width"], stats["height"]
        ci = stats["u_lo"] + (w - 1) / 2.0
        cj = stats["v_lo"] + (h - 1) / 2.0
        focal = [ci * u[a] + cj * v[a] for a in range(3)]
        # Along D to the middle of the walnut's depth (any depth would do).
        centre = [(n - 1) / 2.0 for n in self.mapper.GetInput().GetDimensions()]
        depth = sum((centre[a] - focal[a]) * d[a] for a in range(3)) / sum(x * x for x in d)
        focal = [focal[a] + depth * d[a] for a in range(3)]
        cam = self.ren.GetActiveCamera()
        cam.ParallelProjectionOn()
        cam.SetFocalPoint(*focal)
        cam.SetPosition(*[focal[a] - 1000.0 * d[a] for a in range(3)])
        cam.SetViewUp(*[-x for x in v])
        cam.SetParallelScale(h / 2.0)
        self.win.SetSize(w, h)
        self.ren.ResetCameraClippingRange()

    def set_threads(self, n):
        self.mapper.SetNumberOfThreads(n)
        self.vtk.vtkSMPTools.Initialize(n)

    def render(self):
        """One frame: (the mapper's seconds, the frame's wall seconds)."""
        self.mapper.Modified()
        t0 = time.perf_counter()
        self.win.Render()
        wall = time.perf_counter() - t0
        return self.mapper.GetTimeToDraw(), wall

    def ray_cast_image(self):
        """The mapper's own image of the last render, before the render window
        draws it (as a texture, which resamples it by up to half a pixel
        towards the edges): (h, w, 3) float, premultiplied colour over black in
        0..255, row 0 at the top. VTK keeps it as four 15-bit fixed-point
        numbers a pixel (32767 = 1.0), covering the volume's projection from
        ImageOrigin; read through the pointer VTK's Python wrapping gives."""
        import ctypes
        import numpy as np
        ri = self.mapper.GetRayCastImage()
        mw, mh = ri.GetImageMemorySize()
        uw, uh = ri.GetImageInUseSize()
        ox, oy = ri.GetImageOrigin()
        vw, vh = ri.GetImageViewportSize()
        pointer = ri.GetImage()  # '_<hex address>_p_void'
        addr = int(pointer.split("_")[1], 16)
        raw = np.frombuffer((ctypes.c_uint16 * (mw * mh * 4)).from_address(addr),
                            dtype=np.uint16).reshape(mh, mw, 4)
        full = np.zeros((vh, vw, 3))
        w, h = min(uw, vw - ox), min(uh, vh - oy)
        full[oy:oy + h, ox:ox + w] = raw[:h, :w, :3] * (255.0 / 32767.0)
        return np.flipud(full)

    def picture(self):
        """The frame read back: (h, w, 3) uint8, row 0 at the top."""
        import numpy as np
        from vtk.util import numpy_support
        grab = self.vtk.vtkWindowToImageFilter()
        grab.SetInput(self.win)
        grab.SetInputBufferTypeToRGB()
        grab.ReadFrontBufferOff()
        grab.Update()
        out = grab.GetOutput()
        w, h, _ = out.GetDimensions()
        a = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars())
        return np.flipud(a.reshape(h, w, 3))


# ---- the measurements -----------------------------------------------------------------


def compare(vtk_rgb, vrc_rgb):
    """Mean absolute difference a channel (0..255), the largest, and the PSNR
    (peak 255) of VTK's picture (0..255) against vrc's (0..1)."""
    import numpy as np
    a = vtk_rgb.astype(np.float64)
    b = np.clip(vrc_rgb.astype(np.float64) * 255.0, 0, 255)
    diff = np.abs(a - b)
    mse = float((diff ** 2).mean())
    return {"mean_abs": [float(diff[:, :, c].mean()) for c in range(3)],
            "max_abs": float(diff.max()),
            "psnr_db": math.inf if mse == 0 else 10 * math.log10(255.0 ** 2 / mse)}


def main():
    a = parse_args()
    ensure_python(a.build)
    ensure_display()
    import_modules(a.build)
    import vrc
    data = a.data or os.path.join(a.build, "data")
    path = os.path.join(data, "walnut", "walnut.vvd")
    if not os.path.isfile(path):
        fail("%s is missing: make data fetches the real volumes" % path)
    vol = vrc.load(path)
    m = vrc.auto_map(vol) if a.map == "auto" else vrc.preset_map("bone", vol)
    preset = "gray" if a.map == "auto" else "bone"
    points = map_points(m, preset)
    scene = VtkScene(vol, points)
    info = machine()
    print("bench-peer: %s on %s (nproc %s, %s); VTK %s, vtkFixedPointVolumeRayCastMapper; "
          "vrc %s, engine software" % (path, info["cpu"], info["nproc"], info["simd"],
                                       scene.vtk.vtkVersion.GetVTKVersion(), vrc.__version__))
    print("map: %s, window %d:%d (%s); points (value: R,G,B / A): %s / %s" % (
        m.source, m.stored_window[0], m.stored_window[1], m.window_method, ", ".join("%d:%d,%d,%d" % (p[0], p[1], points[1][i][1],
                                                             points[2][i][1])
                                             for i, p in enumerate(points[0])),
        ", ".join("%d:%d" % p for p in points[3])))
    print("median of %d warm renders (after %d), VTK's and vrc's in turns; vrc: wall time of "
          "vrc.render(); VTK: the mapper's GetTimeToDraw (its whole frame in brackets); "
          "--dir +z: between the same renders" % (a.renders, a.warm))
    rows = []
    dir_times = {t: [] for t in a.thread_list}
    for az, el in a.view_list:
        ref = vrc.render(vol, m, view=(az, el), quality="maximum")
        st = ref.stats
        scene.set_view(st)
        row = {"view": [az, el], "width": st["width"], "height": st["height"],
               "samples_inside": st["samples_inside"], "threads": {}}
        for t in a.thread_list:
            scene.set_threads(t)

            def vrc_render(skip):
                t0 = time.perf_counter()
                r = vrc.render(vol, m, view=(az, el), threads=t, skip=skip)
                return time.perf_counter() - t0, r.stats["seconds"]
            # Taking turns, render by render, so that a load from elsewhere
            # hits all three alike.
            def dir_render():
                t0 = time.perf_counter()
                vrc.render(vol, m, dir="+z", threads=t)
                return time.perf_counter() - t0
            times = {k: [] for k in ("vtk", "frame", "skip", "noskip", "skip_engine",
                                     "noskip_engine")}
            for r in range(a.warm + a.renders):
                mapper_s, frame_s = scene.render()
                # vrc's three renders (the --dir +z row's among them) in a
                # rotating order, so that each follows VTK's as often.
                got = {}
                jobs = [("skip", lambda: vrc_render(True)), ("noskip", lambda: vrc_render(False)),
                        ("dir", lambda: (dir_render(), 0))]
                for name, job in jobs[r % 3:] + jobs[:r % 3]:
                    got[name] = job()
                (skip_s, skip_e), (noskip_s, noskip_e), (dir_s, _) = (got["skip"], got["noskip"],
                                                                      got["dir"])
                if r >= a.warm:
                    for k, x in (("vtk", mapper_s), ("frame", frame_s), ("skip", skip_s),
                                 ("noskip", noskip_s), ("skip_engine", skip_e),
                                 ("noskip_engine", noskip_e)):
                        times[k].append(x)
                    dir_times[t].append(dir_s)
            med = {k: 1e3 * statistics.median(v) for k, v in times.items()}
            fig = {"vtk_ms": med["vtk"], "vtk_frame_ms": med["frame"],
                   "vrc_skip_ms": med["skip"], "vrc_noskip_ms": med["noskip"],
                   "vrc_skip_engine_ms": med["skip_engine"],
                   "vrc_noskip_engine_ms": med["noskip_engine"],
                   "ratio": med["vtk"] / med["skip"], "ratio_noskip": med["vtk"] / med["noskip"]}
            row["threads"][t] = fig
        scene.set_threads(1)
        scene.render()
        picture = ref.picture()
        row["difference"] = compare(scene.ray_cast_image(), picture)
        row["difference_frame"] = compare(scene.picture(), picture)
        rows.append(row)
    axis = {t: 1e3 * statistics.median(v) for t, v in dir_times.items()}
    blocks_built = getattr(vol, "blocks_built", None)  # None: a module before 0.5's kept blocks

    head = "| view | image |"
    rule = "| --- | --- |"
    for t in a.thread_list:
        head += " VTK %d thread%s | vrc %d thread%s (skip / no skip) | VTK / vrc |" % (
            t, "" if t == 1 else "s", t, "" if t == 1 else "s")
        rule += " --- | --- | --- |"
    print()
    print(head)
    print(rule)
    for r in rows:
        line = "| %g,%g | %d x %d |" % (r["view"][0], r["view"][1], r["width"], r["height"])
        for t in a.thread_list:
            f = r["threads"][t]
            line += " %.2f ms (%.2f) | %.2f / %.2f ms | %.1fx / %.1fx |" % (
                f["vtk_ms"], f["vtk_frame_ms"], f["vrc_skip_ms"], f["vrc_noskip_ms"],
                f["ratio"], f["ratio_noskip"])
        print(line)
    line = "| `--dir +z` | |"
    for t in a.thread_list:
        line += " | %.2f ms | |" % axis[t]
    print(line)
    print()
    print("vrc's own render seconds (its statistics: the engine alone, without the module's "
          "checks, map and statistics around it), skip / no skip:")
    for r in rows:
        print("  %g,%g: %s" % (r["view"][0], r["view"][1], "; ".join(
            "%d thread%s %.2f / %.2f ms" % (t, "" if t == 1 else "s",
                                            r["threads"][t]["vrc_skip_engine_ms"],
                                            r["threads"][t]["vrc_noskip_engine_ms"])
            for t in a.thread_list)))
    if blocks_built is None:
        print("vrc.Volume's min-max blocks: built in every render (this module keeps none)")
    else:
        print("vrc.Volume's min-max blocks: built %d time%s over the run, kept between renders "
              "(as VTK keeps its min-max volume until the image's Modified())"
              % (blocks_built, "" if blocks_built == 1 else "s"))
    print()
    print("VTK's image against vrc's maximum quality, one thread, over black, 0..255: mean "
          "|difference| R, G, B; the largest; PSNR. The mapper's ray-cast image, and [the "
          "frame the render window shows]")
    for r in rows:
        d, f = r["difference"], r["difference_frame"]
        print("  %g,%g: %.2f, %.2f, %.2f; %.1f; %.1f dB   [%.2f, %.2f, %.2f; %.0f; %.1f dB]" % (
            r["view"][0], r["view"][1], d["mean_abs"][0], d["mean_abs"][1], d["mean_abs"][2],
            d["max_abs"], d["psnr_db"], f["mean_abs"][0], f["mean_abs"][1], f["mean_abs"][2],
            f["max_abs"], f["psnr_db"]))
    if a.json:
        out = {"machine": info, "vtk": scene.vtk.vtkVersion.GetVTKVersion(),
               "map": m.source, "points": points, "renders": a.renders, "rows": rows,
               "dir_plus_z_ms": axis, "vrc_blocks_built": blocks_built}
        tmp = a.json + ".tmp"
        with open(tmp, "w") as f:
            json.dump(out, f, indent=2)
            f.write("\n")
        os.replace(tmp, a.json)
        print("wrote " + a.json)


if __name__ == "__main__":
    main()
