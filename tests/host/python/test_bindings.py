#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The Python module `vrc` against the `vrc` command it wraps.

Run by CTest as python_bindings, with PYTHONPATH the module's folder
(build/host/python) and VRC_BIN the command. Each check compares what the
module returns with what the command writes for the same options: the raw
accumulators integer for integer, the --json statistics, the analysis rows,
the one-line error messages. Fails (never skips) without numpy.
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

try:
    import numpy as np
except ImportError:
    sys.exit("test_bindings: needs numpy (apt-get install python3-numpy, or "
             "scripts/install-deps.sh)")

import vrc

VRC_BIN = os.environ.get("VRC_BIN", "vrc")


def run_vrc(*args, check=True):
    p = subprocess.run([VRC_BIN, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("vrc %s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr))
    return p


def cli_error(*args):
    """The command's one-line message for a bad invocation, without 'vrc: '."""
    p = run_vrc(*args, check=False)
    assert p.returncode != 0, "vrc %s succeeded" % " ".join(args)
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("vrc: "), line
    return line[len("vrc: "):]


def sphere_expected(dims, inside=60000, outside=10000):
    """host/io/generate.h's sphere: inside where the distance from the centre
    ((N-1)/2 on each axis) is strictly below min(dims)/2; as (z, y, x)."""
    nx, ny, nz = dims
    z, y, x = np.indices((nz, ny, nx), dtype=np.float64)
    d2 = (x - (nx - 1) / 2) ** 2 + (y - (ny - 1) / 2) ** 2 + (z - (nz - 1) / 2) ** 2
    r = min(dims) / 2
    return np.where(d2 < r * r, inside, outside).astype(np.uint16)


class Bindings(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="vrc_py.")
        cls.dir = cls.tmp.name
        cls.sphere = os.path.join(cls.dir, "sphere.vdt")
        run_vrc("generate", "sphere", "--size", "32", "-o", cls.sphere)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def test_volume_array_is_a_view_of_the_volume(self):
        v = vrc.generate("sphere", dims=(20, 12, 8))
        a = v.array
        self.assertEqual(v.dims, (20, 12, 8))
        self.assertEqual(a.shape, (8, 12, 20))
        self.assertEqual(a.dtype, np.uint16)
        self.assertFalse(a.flags.owndata)
        self.assertIs(a.base.volume, v)  # its base holds the Volume
        b = v.array
        self.assertTrue(np.shares_memory(a, b))
        self.assertTrue(np.shares_memory(a, np.asarray(v)))
        # Every voxel as the generator defines it, x fastest (a wrong axis
        # order or a copy of other data would differ on this box).
        np.testing.assert_array_equal(a, sphere_expected((20, 12, 8)))
        self.assertEqual(int(a[4, 6, 10]), 60000)
        self.assertEqual(int(a[0, 0, 0]), 10000)
        # Writes go into the volume itself: the other view and the stats see them.
        a[0, 0, 0] = 12345
        self.assertEqual(int(b[0, 0, 0]), 12345)
        self.assertEqual(v.stats()["min"], 10000)
        a[0, 0, 0] = 1
        self.assertEqual(v.stats()["min"], 1)
        # The array keeps the volume alive after the last name of it goes.
        del v, b
        self.assertEqual(int(a[4, 6, 10]), 60000)

    def test_kept_blocks_follow_every_write(self):
        # A 48^3 sphere of radius 8, 60000 in 10000, whose automatic map makes 10000
        # transparent: the blocks away from the sphere are empty, skipped and
        # cut off the rays' ends. Each render with skipping must equal brute
        # force (skipping is exact); one on blocks (or cells) of the voxels as
        # they were before a write into an empty block would leave that
        # block's new voxels out.
        import ctypes
        v = vrc.generate("sphere", size=48, radius=8)
        m = vrc.auto_map(v)

        def check(label):
            skip = vrc.render(v, m, view=(35, 25))
            brute = vrc.render(v, m, view=(35, 25), skip=False)
            np.testing.assert_array_equal(skip.accum, brute.accum, label)
            return skip.accum

        first = check("first")
        self.assertEqual(v.blocks_built, 1)
        check("again")
        self.assertEqual(v.blocks_built, 1, "the blocks were not kept")
        # A write through a view made for it (gone at once).
        v.array[0:4, 0:4, 0:4] = 60000
        written = check("written")
        self.assertEqual(v.blocks_built, 2)
        self.assertFalse(np.array_equal(written, first), "the write does not show")
        # Through a view kept across renders, written after one, then gone.
        a = v.array
        check("a view alive")
        a[44:48, 44:48, 0:4] = 60000
        check("written through the live view")
        del a
        built = v.blocks_built
        self.assertFalse(np.array_equal(check("the view gone"), written))
        self.assertEqual(v.blocks_built, built + 1)
        check("kept again")
        self.assertEqual(v.blocks_built, built + 1)
        # Through the buffer protocol.
        b = np.asarray(v)
        check("a buffer alive")
        b[0:4, 44:48, 44:48] = 60000
        del b
        check("the buffer gone")
        with memoryview(v) as mv:
            self.assertEqual((mv.shape, mv.readonly), ((48, 48, 48), False))
        # By a pointer no view covers: modified() says so.
        addr = v.array.ctypes.data
        check("after the view")
        built = v.blocks_built
        for z in range(44, 48):
            for y in range(0, 4):
                for x in range(44, 48):
                    ctypes.c_uint16.from_address(addr + 2 * (x + 48 * (y + 48 * z))).value = 60000
        v.modified()
        check("modified")
        self.assertEqual(v.blocks_built, built + 1)
        # Without skipping no blocks are built.
        vrc.render(v, m, view=(35, 25), skip=False)
        self.assertEqual(v.blocks_built, built + 1)
        # Other maps on the same kept blocks: the skipping derived from them
        # and the map (the empty blocks' radii, the clear cells) is the
        # map's own. Over 0:12000, 10000 is visible and no block is empty.
        for other in (vrc.preset_map("gray", v, window=(0, 12000)),
                      vrc.preset_map("gray", v, window=(30000, 60000)), m):
            skip = vrc.render(v, other, view=(35, 25))
            brute = vrc.render(v, other, view=(35, 25), skip=False)
            np.testing.assert_array_equal(skip.accum, brute.accum, str(other.window))
        self.assertEqual(v.blocks_built, built + 1)

    def test_load_reads_what_the_command_wrote(self):
        v = vrc.load(self.sphere)
        self.assertEqual((v.dims, v.bits), ((32, 32, 32), 16))
        np.testing.assert_array_equal(v.array, sphere_expected((32, 32, 32)))
        out = self.path("saved.vdt")
        g = vrc.generate("blobs", dims=(9, 7, 5), voxel_bits=12, seed=3)
        g.save(out)
        info = run_vrc("info", out).stdout
        self.assertIn("9 x 7 x 5", info)
        np.testing.assert_array_equal(vrc.load(out).array, g.array)

    def test_save_never_replaces_a_pipe_or_a_device(self):
        # Issue 25: Volume.save and Map.save go through host/core/atomic_file.
        import stat
        fifo = self.path("pipe.vdt")
        os.mkfifo(fifo)
        g = vrc.generate("sphere", size=8, bits=8)
        m = vrc.preset_map("gray", bits=8)
        for save in (g.save, m.save):
            with self.assertRaises(RuntimeError) as e:
                save(fifo)
            self.assertIn("pipe.vdt: save: is a named pipe", str(e.exception))
            self.assertTrue(stat.S_ISFIFO(os.lstat(fifo).st_mode))
        self.assertEqual([n for n in os.listdir(self.dir) if ".vrctmp-" in n], [])
        # /dev/null (as root, only after a null device of the test's own
        # survived) is written into and stays the device it was.
        devices = []
        if os.geteuid() == 0:
            os.mknod(self.path("null"), stat.S_IFCHR | 0o666, os.makedev(1, 3))
            devices.append(self.path("null"))
        devices.append("/dev/null")
        for dev in devices:
            g.save(dev)
            m.save(dev)
            st = os.lstat(dev)
            self.assertTrue(stat.S_ISCHR(st.st_mode) and st.st_rdev == os.makedev(1, 3), dev)

    def accum_of_cli(self, name, *options):
        raw = self.path(name + ".raw")
        p = run_vrc("render", self.sphere, *options, "--accum-out", raw, "--json")
        stats = json.loads(p.stdout)
        acc = np.fromfile(raw, dtype="<u2").reshape(stats["height"], stats["width"], 4)
        return acc, stats

    def check_render(self, name, cli_options, **kwargs):
        v = vrc.load(self.sphere)
        r = vrc.render(v, **kwargs)
        acc, stats = self.accum_of_cli(name, *cli_options)
        self.assertEqual(r.accum.dtype, np.uint16)
        self.assertFalse(r.accum.flags.owndata)
        self.assertIs(r.accum.base, r)
        self.assertEqual(r.accum.shape, acc.shape)
        self.assertTrue(np.array_equal(r.accum, acc), "%s: accumulators differ" % name)
        self.assertGreater(int(acc[..., 3].max()), 0, "%s: an empty render" % name)
        for field in ("engine", "quality", "bits", "rounding", "dir", "width", "height",
                      "samples_total", "samples_visited", "map", "window", "version"):
            self.assertEqual(r.stats.get(field), stats.get(field), "%s: %s" % (name, field))
        return r, stats

    def test_software_render_equals_the_command(self):
        r, _ = self.check_render("software", [], engine="software")
        self.assertEqual(r.stats["engine"], "software")
        self.check_render("sw_custom", ["--bits", "10", "--rounding", "nearest", "--dir", "-y"],
                          bits=10, rounding="nearest", dir="-y")
        self.check_render("sw_view", ["--view", "30,20", "--no-skip"], view=(30, 20), skip=False)

    def test_statistics_are_the_commands_json(self):
        # Render.stats is built from the statistics' JSON directly (not
        # through json.loads): every field the command's --json prints, the
        # same values and the same types (an int stays an int, a float a
        # float, null None), at an angle and along an axis. The picture's
        # size and the timings are the command's alone.
        v = vrc.load(self.sphere)
        for name, options, kwargs in (("stats_view", ["--view", "30,20"], {"view": (30, 20)}),
                                      ("stats_dir", ["--dir", "-x"], {"dir": "-x"})):
            r = vrc.render(v, threads=1, **kwargs)
            p = run_vrc("render", self.sphere, "--threads", "1", *options, "--json",
                        "-o", self.path(name + ".png"))
            want = json.loads(p.stdout)
            for k in ("image", "seconds", "samples_per_second"):
                want.pop(k, None)
            got = {k: x for k, x in r.stats.items() if k not in ("image", "seconds",
                                                                 "samples_per_second")}
            self.assertEqual(sorted(got), sorted(want), name)
            self.assertEqual(list(r.stats), sorted(r.stats), name)  # json's key order
            self.assertEqual(json.dumps(got, sort_keys=True), json.dumps(want, sort_keys=True),
                             name)
            self.assertIsInstance(r.stats["seconds"], float)
            self.assertIsInstance(r.stats["samples_visited"], int)

    def test_shaded_render_equals_the_command(self):
        # docs/DATAPATH.md "Shading": shade= and gradient_opacity= are
        # --shade, --light, --material, --two-sided, --gradient-opacity.
        r, stats = self.check_render("shaded", ["--shade"], shade=True)
        self.assertEqual(r.stats["shade"], True)
        self.assertEqual(r.stats["light"], stats["light"])
        plain = vrc.render(vrc.load(self.sphere))
        self.assertFalse(np.array_equal(r.accum, plain.accum), "shading changed nothing")
        full = {"light": (-60, 25), "material": (0.05, 0.9, 0.6, 64), "two_sided": True,
                "gradient_opacity": "strong"}
        cli = ["--shade", "--light", "-60,25", "--material", "0.05,0.9,0.6,64", "--two-sided",
               "--gradient-opacity", "strong"]
        for view in (None, (35, -20)):
            extra = [] if view is None else ["--view", "35,-20"]
            r, stats = self.check_render("full%s" % (view is not None), cli + extra, shade=full,
                                         view=view)
            for field in ("mode", "shade", "light", "material", "two_sided", "gradient_opacity"):
                self.assertEqual(r.stats[field], stats[field], field)
        # An object with the attributes does as the dict; 'AZ,EL' as (AZ, EL).
        import types
        obj = types.SimpleNamespace(light="-60,25", material="0.05,0.9,0.6,64", two_sided=True,
                                    gradient_opacity="strong")
        v = vrc.load(self.sphere)
        self.assertTrue(np.array_equal(vrc.render(v, shade=obj).accum,
                                       vrc.render(v, shade=full).accum))
        # Gradient opacity alone, as a preset and as its 256 factors.
        r, _ = self.check_render("go", ["--gradient-opacity", "edges"], gradient_opacity="edges")
        self.assertEqual(r.stats["shade"], False)
        factors = np.minimum(1.0, np.arange(256) / 32.0)
        self.assertTrue(np.array_equal(vrc.render(v, gradient_opacity=factors).accum, r.accum))
        self.assertTrue(np.array_equal(vrc.render(v, gradient_opacity=list(factors)).accum, r.accum))

    def test_mip_values_are_each_rays_extreme(self):
        v = vrc.load(self.sphere)
        a = v.array  # (z, y, x)
        for mode, extreme in (("mip", a.max(axis=0)), ("minip", a.min(axis=0))):
            r = vrc.render(v, mode=mode, dir="+z")
            self.assertEqual(r.values.dtype, np.uint16)
            self.assertIs(r.values.base, r)
            # --dir +z: the image is (y, x), row 0 at the top.
            self.assertTrue(np.array_equal(r.values, extreme), mode)
            raw = self.path(mode + ".raw")
            p = run_vrc("render", self.sphere, "--mode", mode, "--values-out", raw,
                        "--accum-out", self.path(mode + "_acc.raw"), "--json")
            stats = json.loads(p.stdout)
            got = np.fromfile(raw, dtype="<u2").reshape(stats["height"], stats["width"])
            self.assertTrue(np.array_equal(r.values, got), mode)
            acc = np.fromfile(self.path(mode + "_acc.raw"), dtype="<u2").reshape(
                stats["height"], stats["width"], 4)
            self.assertTrue(np.array_equal(r.accum, acc), mode)
            self.assertEqual(r.stats["mode"], mode)
            self.assertTrue(os.path.exists(self.path(mode + ".nhdr")))
        # At a view and at quality maximum too; composite has none.
        rv = vrc.render(v, mode="mip", view=(30, 20))
        self.assertEqual(rv.values.shape, (rv.height, rv.width))
        self.assertEqual(int(rv.values.max()), int(a.max()))
        rm = vrc.render(v, mode="mip", dir="+z", quality="maximum")
        self.assertTrue(np.array_equal(rm.values, a.max(axis=0)))
        self.assertIsNone(vrc.render(v).values)

    def test_bad_shading_raises_the_command_line(self):
        v = vrc.load(self.sphere)
        cases = [
            (dict(shade={"light": (float("nan"), 0)}), ["--shade", "--light", "nan,0"]),
            (dict(shade={"material": (0.2, 0.7, 1.5, 20)}), ["--shade", "--material", "0.2,0.7,1.5,20"]),
            (dict(mode="max"), ["--mode", "max"]),
            (dict(shade=True, mode="mip"), ["--shade", "--mode", "mip"]),
            (dict(gradient_opacity="sharp"), ["--gradient-opacity", "sharp"]),
            (dict(gradient_opacity="edges", mode="minip"), ["--gradient-opacity", "edges", "--mode", "minip"]),
            (dict(mode="mip", ert_threshold=0.5), ["--mode", "mip", "--ert-threshold", "0.5"]),
        ]
        for kwargs, cli in cases:
            with self.assertRaises(ValueError) as c:
                vrc.render(v, **kwargs)
            self.assertEqual(str(c.exception), cli_error("render", self.sphere, *cli), kwargs)
        with self.assertRaisesRegex(ValueError, "unknown key 'lihgt'"):
            vrc.render(v, shade={"lihgt": (0, 0)})
        with self.assertRaisesRegex(ValueError, "256"):
            vrc.render(v, gradient_opacity=[1.0] * 255)
        with self.assertRaisesRegex(ValueError, "factor 1.5 of M 3"):
            vrc.render(v, gradient_opacity=[1.0] * 3 + [1.5] + [1.0] * 252)
        with self.assertRaises(ValueError) as c:
            vrc.render(v, shade=True, engine="rtl", core="interleaved", strict=True)
        self.assertEqual(str(c.exception), cli_error("render", self.sphere, "--shade", "--engine", "rtl",
                                                     "--core", "interleaved", "--strict"))
        self.assertIn("--core improved", str(c.exception))
        bad = self.path("bad_go.csv")
        with open(bad, "w") as f:
            f.write("".join("%d,%s\n" % (m, "2" if m == 5 else "1") for m in range(256)))
        with self.assertRaises(ValueError) as c:
            vrc.render(v, gradient_opacity=bad)
        self.assertIn("--gradient-opacity: " + bad + ":6: factor 2", str(c.exception))
        self.assertEqual(str(c.exception), cli_error("render", self.sphere, "--gradient-opacity", bad))

    def test_shaded_analysis_equals_the_command(self):
        v = vrc.load(self.sphere)
        got = vrc.analyze(v, shade={"light": (-60, 25)}, min_bits=12, max_bits=12)
        p = run_vrc("analyze", self.sphere, "--shade", "--light", "-60,25", "--min-bits", "12",
                    "--max-bits", "12", "--json")
        want = json.loads(p.stdout)
        self.assertEqual(len(got["rows"]), 2)
        for g, w in zip(got["rows"], want["rows"]):
            for field in ("bits", "rounding", "er_percent", "max_error", "pixels_off"):
                self.assertEqual(g[field], w[field], field)
        self.assertEqual(got["light"], want["light"])
        plain = vrc.analyze(v, min_bits=12, max_bits=12)
        self.assertNotEqual(got["rows"][0]["er_percent"], plain["rows"][0]["er_percent"])

    def test_views_honour_the_spacing(self):
        # docs/DATAPATH.md "World-space views": a volume of spacing 1,1,2 at view 0,90 has
        # rows along z every half voxel (2 (7 - 1) + 1 = 13), as vrc render's;
        # aspect=False is voxel space (7 rows).
        arr = np.random.default_rng(7).integers(0, 4000, size=(7, 10, 12))
        v = vrc.from_array(arr, bits=12, spacing=(1, 1, 2))
        path = self.path("s112.vdt")
        v.save(path)
        r = vrc.render(v, view=(0, 90))
        self.assertEqual((r.width, r.height), (12, 13))
        self.assertEqual(vrc.render(v, view=(0, 90), aspect=False).height, 7)
        raw = self.path("s112.raw")
        p = run_vrc("render", path, "--view", "30,20", "--up", "0,0,1", "--accum-out", raw, "--json")
        stats = json.loads(p.stdout)
        r = vrc.render(v, view=(30, 20), up=(0, 0, 1))
        self.assertEqual(r.stats["basis"], stats["basis"])
        self.assertEqual(r.stats["extent"], stats["extent"])
        acc = np.fromfile(raw, dtype="<u2").reshape(stats["height"], stats["width"], 4)
        self.assertTrue(np.array_equal(r.accum, acc))
        # picture() of a --dir render is stretched spacing-true: +y shows x
        # by z, z twice as tall (7 * 2 rows).
        pic = vrc.render(v, dir="+y").picture()
        self.assertEqual(pic.shape[:2], (14, 12))
        self.assertEqual(vrc.render(v, dir="+y", aspect=False).picture().shape[:2], (7, 12))
        with self.assertRaises(ValueError) as e:
            vrc.render(v, view=(30, 20), up=(0, 0, 0))
        self.assertIn("--up '0,0,0'", str(e.exception))

    def test_a_finer_step_is_the_commands(self):
        # docs/DATAPATH.md "A finer step": step=0.5 is vrc render --step 0.5
        # (the anchors' D, the map's opacity corrected), every accumulator.
        arr = np.random.default_rng(11).integers(0, 4000, size=(9, 11, 13))
        v = vrc.from_array(arr, voxel_bits=12)
        path = self.path("step.vdt")
        v.save(path)
        raw = self.path("step.raw")
        p = run_vrc("render", path, "--view", "30,20", "--step", "0.5", "--accum-out", raw, "--json")
        stats = json.loads(p.stdout)
        r = vrc.render(v, view=(30, 20), step=0.5)
        self.assertEqual(r.stats["basis"]["d"], [15396, -11207, 26667])
        self.assertEqual(r.stats["extent"], stats["extent"])
        acc = np.fromfile(raw, dtype="<u2").reshape(stats["height"], stats["width"], 4)
        self.assertTrue(np.array_equal(r.accum, acc))
        self.assertFalse(np.array_equal(r.accum, vrc.render(v, view=(30, 20)).accum))
        for bad in (0.0, 2.0, float("nan")):
            with self.assertRaises(ValueError) as e:
                vrc.render(v, view=(30, 20), step=bad)
            self.assertIn("--step", str(e.exception))
        with self.assertRaises(ValueError) as e:
            vrc.render(v, dir="+x", step=0.5)
        self.assertIn("--step 0.5: needs --view", str(e.exception))

    def test_rtl_render_equals_the_command(self):
        r, stats = self.check_render("rtl", ["--engine", "rtl", "--dir", "+x"],
                                     engine="rtl", dir="+x")
        self.assertEqual(r.stats["engine"], "rtl")
        for field in ("bus_writes", "bus_reads", "cycles", "core"):
            self.assertEqual(r.stats[field], stats[field], field)
        # The contract: the RTL's accumulators are the software engine's.
        sw = vrc.render(vrc.load(self.sphere), engine="software", dir="+x")
        self.assertTrue(np.array_equal(r.accum, sw.accum))

    def test_maximum_quality_has_a_real_image(self):
        r = vrc.render(vrc.load(self.sphere), quality="maximum")
        self.assertIsNone(r.accum)
        self.assertEqual(r.real.shape, (32, 32, 4))
        self.assertEqual(r.stats["engine"], "maximum")
        self.assertGreater(float(r.real[16, 16, 3]), 0.5)

    def test_maps(self):
        v = vrc.load(self.sphere)
        auto = vrc.auto_map(v)
        _, stats = self.accum_of_cli("auto", "--bits", "12")
        self.assertEqual(list(auto.window), stats["window"])
        self.assertIsInstance(auto.window, tuple)
        self.assertEqual(auto.window_method, stats["window_method"])
        vmt = self.path("gray.vmt")
        run_vrc("map", "preset", "gray", "--voxel-bits", "16", "-o", vmt)
        loaded = vrc.load_map(vmt)
        made = vrc.preset_map("gray", voxel_bits=16)
        self.assertEqual(loaded.entries.dtype, np.uint32)
        self.assertEqual(loaded.entries.shape, (65536,))
        self.assertTrue(np.array_equal(loaded.entries, made.entries))
        r = vrc.render(v, loaded, bits=12)
        acc, _ = self.accum_of_cli("gray", "--map", vmt, "--bits", "12")
        self.assertTrue(np.array_equal(r.accum, acc))
        self.assertEqual(r.stats["map"], vmt)
        fitted = vrc.preset_map("spectral", volume=v, window="9000:61000")
        self.assertEqual(fitted.window, (9000, 61000))
        self.assertIsNone(made.window)

    def test_preset_map_takes_windows_as_tuples(self):
        v = vrc.load(self.sphere)
        vmt = self.path("bone.vmt")
        run_vrc("map", "preset", "bone", "--from", self.sphere, "--window", "9000:61000", "-o", vmt)
        want = vrc.load_map(vmt).entries
        # The volume second, the window as a tuple, a list or 'LO:HI': the
        # command's table entry for entry, its window back as a tuple.
        for window in ((9000, 61000), [9000, 61000], "9000:61000"):
            m = vrc.preset_map("bone", v, window=window)
            np.testing.assert_array_equal(m.entries, want)
            self.assertEqual(m.window, (9000, 61000))
            self.assertIsInstance(m.window, tuple)
        # The window a map gives back is one it takes.
        again = vrc.preset_map("bone", v, window=vrc.preset_map("bone", v, window=(9000, 61000)).window)
        np.testing.assert_array_equal(again.entries, want)
        other = vrc.preset_map("bone", v, window=(20000, 61000))
        self.assertFalse(np.array_equal(other.entries, want))
        for bad, message in (((9000,), "expected two values"), ((9000, 61000.5), "whole numbers"),
                             ({9000, 61000}, "expected (LO, HI)")):
            with self.assertRaises(ValueError) as e:
                vrc.preset_map("bone", v, window=bad)
            self.assertIn(message, str(e.exception))
        # A whole number second is the voxel bits, as before the volume came second.
        np.testing.assert_array_equal(vrc.preset_map("tissue", 9).entries,
                                      vrc.preset_map("tissue", voxel_bits=9).entries)
        self.assertEqual(vrc.preset_map("tissue", 9).size, 512)
        with self.assertRaises(ValueError):
            vrc.preset_map("tissue", 9, voxel_bits=9)
        with self.assertRaises(ValueError) as e:
            vrc.preset_map("bone", v, window=(61000, 9000))
        self.assertEqual(str(e.exception),
                         cli_error("map", "preset", "bone", "--from", self.sphere,
                                   "--window", "61000:9000", "-o", self.path("x.vmt")))

    def test_render_save_writes_what_render_o_writes(self):
        import re
        v = vrc.load(self.sphere)
        m = vrc.preset_map("spectral", v)
        vmt = self.path("spectral_fit.vmt")
        m.save(vmt)
        r = vrc.render(v, m, bits=12, view=(30, -20))
        for ext in (".png", ".tif", ".exr"):
            got, want = self.path("py" + ext), self.path("cli" + ext)
            r.save(got, background=(0, 0, 40), scale=2)
            run_vrc("render", self.sphere, "--map", vmt, "--bits", "12", "--view", "30,-20",
                    "--background", "0,0,40", "--scale", "2", "-o", want)
            # Byte for byte, but for the time a TIFF's header records.
            stamp = re.compile(rb"\d{4}:\d\d:\d\d \d\d:\d\d:\d\d")
            with open(got, "rb") as a, open(want, "rb") as b:
                self.assertEqual(stamp.sub(b"T", a.read()), stamp.sub(b"T", b.read()), ext)
        # The picture saved is picture()'s: a PNG of another scale differs.
        r.save(self.path("py1.png"))
        with open(self.path("py1.png"), "rb") as a, open(self.path("py.png"), "rb") as b:
            self.assertNotEqual(a.read(), b.read())
        # Refused as -o refuses it, with the command's message, nothing written.
        for bad in ("pic.jpg", "-"):
            with self.assertRaises(ValueError) as e:
                r.save(self.path(bad) if bad != "-" else bad)
            self.assertEqual(str(e.exception),
                             cli_error("render", self.sphere, "-o",
                                       self.path(bad) if bad != "-" else bad))
        self.assertFalse(os.path.exists(self.path("pic.jpg")))
        os.mkdir(self.path("folder.png"))
        with self.assertRaises(RuntimeError) as e:
            r.save(self.path("folder.png"))
        self.assertEqual(str(e.exception), cli_error("render", self.sphere, "-o", self.path("folder.png")))
        self.assertEqual([n for n in os.listdir(self.dir) if ".vrctmp-" in n], [])

    def test_every_function_documents_its_arguments(self):
        # Every public function and method: a docstring whose signature line
        # names every argument (py::arg, no arg0) and whose text names each
        # one again; every property documented.
        import re
        checked = []

        def check(name, obj):
            doc = obj.__doc__ or ""
            lines = doc.strip().splitlines()
            self.assertTrue(lines, name + ": no docstring")
            # pybind11: "name(a: T, b: T = ...) -> R" then the text (a method's
            # first argument is self).
            m = re.match(r"^\w+\((.*)\)( -> .*)?$", lines[0])
            self.assertIsNotNone(m, name + ": no signature line: " + lines[0])
            # The parameters: split at the commas outside brackets.
            params, depth, cur = [], 0, ""
            for ch in m.group(1):
                depth += ch in "([{"
                depth -= ch in ")]}"
                if ch == "," and depth == 0:
                    params.append(cur)
                    cur = ""
                else:
                    cur += ch
            params.append(cur)
            args = [a.split(":")[0].split("=")[0].strip() for a in params if a.strip()]
            # (**kwargs: the kind's options, named in the text by keyword.)
            args = [a for a in args if a != "self" and not a.startswith("*")]
            self.assertFalse([a for a in args if re.fullmatch(r"arg\d+", a)],
                             name + ": unnamed arguments: " + lines[0])
            text = "\n".join(lines[1:])
            self.assertTrue(text.strip(), name + ": only a signature")
            for a in args:
                self.assertRegex(text, r"\b%s\b" % re.escape(a), "%s: the text does not name %r" % (name, a))
            checked.append(name)

        for name in dir(vrc):
            obj = getattr(vrc, name)
            if name.startswith("_"):
                continue
            if isinstance(obj, type):
                for mname, member in vars(obj).items():
                    if mname.startswith("_"):
                        continue
                    if isinstance(member, property):
                        self.assertTrue((member.__doc__ or "").strip(), "%s.%s: no docstring" % (name, mname))
                        checked.append(name + "." + mname)
                    elif callable(member):
                        check(name + "." + mname, member)
            elif callable(obj):
                check(name, obj)
        for must in ("preset_map", "render", "Render.save", "Map.window", "Map.edit"):
            self.assertIn(must, checked)
        print("documented: %d functions, methods and properties" % len(checked))

    def test_windows_are_the_files_values(self):
        # int16 -1024 .. 3071 (a CT's range): stored + 32768 inside vrc.
        raw = os.path.join(self.dir, "ct.raw")
        np.arange(-1024, 3072, dtype="<i2").tofile(raw)
        ct = os.path.join(self.dir, "ct.vdt")
        run_vrc("import", "raw", raw, "--dims", "16,16,16", "--type", "i16", "-o", ct)
        v = vrc.load(ct)
        m = vrc.preset_map("gray", volume=v, window="-1000:3000")
        self.assertEqual(m.window[:2], (-1000, 3000))
        self.assertEqual(m.stored_window, (31768, 35768))
        self.assertEqual(int(m.rgba()[35768][3]), 8)   # gray's top opacity at HI
        self.assertEqual(int(m.rgba()[31768][3]), 0)
        with self.assertRaises(ValueError) as e:
            vrc.preset_map("gray", volume=v, window="5000:8000")
        self.assertEqual(str(e.exception), cli_error("map", "preset", "gray", "--from", ct,
                                                     "--window", "5000:8000", "-o",
                                                     os.path.join(self.dir, "no.vmt")))
        self.assertIn("outside the data's values -1024..3071", str(e.exception))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "no.vmt")))

    def test_analysis_equals_the_command(self):
        rows = vrc.analyze(vrc.load(self.sphere), min_bits=10, max_bits=12)["rows"]
        p = run_vrc("analyze", self.sphere, "--min-bits", "10", "--max-bits", "12", "--json")
        want = json.loads(p.stdout)["rows"]
        self.assertEqual(len(rows), 6)
        for got, cli in zip(rows, want):
            for field in ("bits", "rounding", "er_percent", "max_error", "pixels_off"):
                self.assertEqual(got[field], cli[field], field)
        self.assertGreater(rows[0]["er_percent"], rows[-1]["er_percent"])

    def test_bad_input_raises_the_command_line(self):
        v = vrc.load(self.sphere)
        with self.assertRaises(ValueError) as e:
            vrc.render(v, engine="foo")
        self.assertIn("foo", str(e.exception))
        self.assertEqual(str(e.exception), cli_error("render", self.sphere, "--engine", "foo"))
        with self.assertRaises(ValueError) as e:
            vrc.render(v, bits=99)
        self.assertEqual(str(e.exception), cli_error("render", self.sphere, "--bits", "99"))
        with self.assertRaises(ValueError) as e:
            vrc.render(v, dir="+w")
        self.assertEqual(str(e.exception), cli_error("render", self.sphere, "--dir", "+w"))
        missing = self.path("missing.vdt")
        with self.assertRaises(RuntimeError) as e:
            vrc.load(missing)
        self.assertEqual(str(e.exception), cli_error("render", missing))
        bad = self.path("bad.vdt")
        with open(bad, "wb") as f:
            f.write(b"VRCVOL\x1a\n" + b"\xff" * 40)
        with self.assertRaises(RuntimeError) as e:
            vrc.load(bad)
        self.assertEqual(str(e.exception), cli_error("render", bad))
        with self.assertRaises(ValueError) as e:
            vrc.generate("cube", size=8)
        self.assertIn("cube", str(e.exception))
        # The voxel resolution is voxel_bits=; bits= still works there with
        # a DeprecationWarning, and both at once are refused.
        with self.assertWarns(DeprecationWarning):
            old = vrc.generate("sphere", size=6, bits=9)
        self.assertEqual(old.bits, 9)
        with self.assertRaises(ValueError):
            vrc.generate("sphere", size=6, bits=9, voxel_bits=9)
        with self.assertRaises(ValueError):
            vrc.map_from_csv(self.path("none.csv"))
        # A voxel written above the bits is refused, not rendered.
        g = vrc.generate("sphere", size=8, voxel_bits=8)
        g.array[1, 2, 3] = 300
        with self.assertRaises(RuntimeError) as e:
            vrc.render(g)
        self.assertIn("(3,2,1) value 300", str(e.exception))

    def test_from_array_checks_the_size_before_converting(self):
        import resource
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        for shape in ((1025, 1024, 1024), (2048, 2048, 2048)):
            big = np.broadcast_to(np.uint16(1), shape)  # 2 bytes of memory, 2 GiB+ of voxels
            with self.assertRaises(ValueError) as e:
                vrc.from_array(big, 16)
            n = shape[0] * shape[1] * shape[2]
            self.assertEqual(str(e.exception),
                             "array: dims %d,%d,%d: %d voxels, more than the limit of %d"
                             % (shape[2], shape[1], shape[0], n, 1 << 30))
        grown_mib = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
        self.assertLess(grown_mib, 64, "the array was converted before its size was checked")
        # What fits is copied voxel for voxel from any whole-number dtype, a
        # broadcast or strided array too; the first voxel out of range named.
        src = np.arange(4 * 5 * 6, dtype=np.int64).reshape(4, 5, 6) * 7
        v = vrc.from_array(src[:, ::-1, :], 12)
        np.testing.assert_array_equal(v.array, src[:, ::-1, :])
        v = vrc.from_array(np.broadcast_to(np.uint8(200), (3, 4, 5)), 8)
        self.assertEqual((v.dims, int(v.array.min()), int(v.array.max())), ((5, 4, 3), 200, 200))
        v = vrc.from_array(np.ones((2, 2, 2), dtype=bool), 8)
        self.assertEqual(int(v.array.sum()), 8)
        bad = np.zeros((4, 5, 6), dtype=np.int32)
        bad[2, 3, 1] = 4096
        bad[3, 0, 0] = -1
        with self.assertRaises(ValueError) as e:
            vrc.from_array(bad, 12)
        self.assertEqual(str(e.exception),
                         "array: voxel (x 1, y 3, z 2) value 4096: outside 0 .. 4095 of 12 bits")
        with self.assertRaises(ValueError) as e:
            vrc.from_array(np.full((2, 2, 2), 2**64 - 1, dtype=np.uint64), 16)
        self.assertIn("value 18446744073709551615: outside 0 .. 65535", str(e.exception))

    def test_spacing_refused_as_a_load_refuses_it(self):
        # The command's message for a .vdt whose spacing is x (header offset 32).
        for x in (float("nan"), 0.0, -1.0, float("inf")):
            path = self.path("spacing.vdt")
            run_vrc("generate", "sphere", "--size", "4", "-o", path)
            with open(path, "r+b") as f:
                f.seek(32)
                f.write(np.float32(x).tobytes())
            line = cli_error("info", path)
            self.assertTrue(line.startswith(path + ": spacing x "), line)
            why = line[len(path) + 2:]
            with self.assertRaises(ValueError) as e:
                vrc.from_array(np.zeros((2, 2, 2), np.uint16), 16, spacing=[x, 1, 1])
            self.assertEqual(str(e.exception), "array: " + why)
            v = vrc.generate("sphere", size=4)
            with self.assertRaises(ValueError) as e:
                v.spacing = (1, 1, x)
            self.assertEqual(str(e.exception), why.replace("spacing x", "spacing z"))
            self.assertEqual(v.spacing, (1.0, 1.0, 1.0))
            with self.assertRaises(RuntimeError) as e:
                vrc.load(path)
            self.assertEqual(str(e.exception), line)
        v = vrc.generate("sphere", size=4)
        v.spacing = (0.5, 2, 3)
        v.save(self.path("spaced.vdt"))
        self.assertEqual(vrc.load(self.path("spaced.vdt")).spacing, (0.5, 2.0, 3.0))

    def test_threads_and_max_pixels_refused_as_the_command_line_does(self):
        v = vrc.load(self.sphere)
        for value in (-1, 10**6, 1025, 10**30):
            with self.assertRaises(ValueError) as e:
                vrc.render(v, threads=value)
            self.assertEqual(str(e.exception),
                             cli_error("render", self.sphere, "--threads", str(value)))
            with self.assertRaises(ValueError) as e:
                vrc.analyze(v, threads=value)
            self.assertEqual(str(e.exception),
                             cli_error("analyze", self.sphere, "--threads", str(value)))
        for value in (0, -5, 2**32 + 1):
            with self.assertRaises(ValueError) as e:
                vrc.render(v, max_pixels=value)
            self.assertEqual(str(e.exception),
                             cli_error("render", self.sphere, "--max-pixels", str(value)))
        with self.assertRaises(ValueError) as e:
            vrc.render(v, threads=True)
        self.assertIn("expected a whole number", str(e.exception))
        # The ends of the ranges render.
        self.assertEqual(vrc.render(v, threads=1024).width, 32)
        self.assertEqual(vrc.render(v, threads=0, max_pixels=32 * 32).width, 32)


if __name__ == "__main__":
    unittest.main(verbosity=2)
