#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The shading and MIP arithmetic of docs/DATAPATH.md ("Shading"), written
from the page alone, in Python integers. scripts/check_contract.py uses it to
recompute the page's shading anchors; `python3 scripts/shade_ref.py` prints
them (and the octahedral map's angular error)."""

import math

DIR_CELLS = 128            # cells of the octahedral map on a side
DIR_ZERO = DIR_CELLS * DIR_CELLS   # the index of a zero gradient: 16384
DIR_ENTRIES = DIR_ZERO + 1
MAG_ENTRIES = 256


def sgn(x):
    return -1 if x < 0 else 1


def voxel_gradient(vol, dims, x, y, z):
    """Central difference on the grid, the index clamped at the border."""
    nx, ny, nz = dims

    def at(i, j, k):
        return vol[(k * ny + j) * nx + i]
    return (at(min(x + 1, nx - 1), y, z) - at(max(x - 1, 0), y, z),
            at(x, min(y + 1, ny - 1), z) - at(x, max(y - 1, 0), z),
            at(x, y, min(z + 1, nz - 1)) - at(x, y, max(z - 1, 0)))


def trilinear_gradient(vol, dims, p):
    """The gradient at Q16 point p: the eight voxels' gradients with the
    value's 8-bit weights, rounded half up (>> is a floor)."""
    corners = []
    for a in range(3):
        n = dims[a]
        i0 = p[a] >> 16
        f = (p[a] >> 8) & 255
        corners.append(((i0, 256 - f), (min(i0 + 1, n - 1), f)))
    g = [0, 0, 0]
    for (x, wx) in corners[0]:
        for (y, wy) in corners[1]:
            for (z, wz) in corners[2]:
                gv = voxel_gradient(vol, dims, x, y, z)
                for a in range(3):
                    g[a] += wx * wy * wz * gv[a]
    return tuple((s + (1 << 23)) >> 24 for s in g)


def direction_index(g):
    gx, gy, gz = g
    l1 = abs(gx) + abs(gy) + abs(gz)
    if l1 == 0:
        return DIR_ZERO
    if gz >= 0:
        X, Y = gx, gy
    else:
        X, Y = sgn(gx) * (l1 - abs(gy)), sgn(gy) * (l1 - abs(gx))
    half = DIR_CELLS // 2
    i = min((X + l1) * half // l1, DIR_CELLS - 1)
    j = min((Y + l1) * half // l1, DIR_CELLS - 1)
    return j * DIR_CELLS + i


def cell_direction(index):
    """The unit direction an index stands for (the cell's centre)."""
    if index == DIR_ZERO:
        return None
    i, j = index % DIR_CELLS, index // DIR_CELLS
    half = DIR_CELLS // 2
    px, py = (i + 0.5) / half - 1, (j + 0.5) / half - 1
    pz = 1 - abs(px) - abs(py)
    if pz < 0:
        px, py = sgn(px) * (1 - abs(py)), sgn(py) * (1 - abs(px))
    n = math.sqrt(px * px + py * py + pz * pz)
    return (px / n, py / n, pz / n)


def isqrt(n):
    return math.isqrt(n)


def magnitude_index(g, r):
    m = isqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])
    return min(m >> (r - 8), MAG_ENTRIES - 1)


def q8(x):
    """A factor in 1/128 units, rounded half away from zero, at most 255."""
    return min(255, int(math.floor(x * 128 + 0.5)))


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def reflectance(index, light, view, material, two_sided=False,
                spacing=(1.0, 1.0, 1.0)):
    """(Fd, Fs) of one entry: light and view are unit world vectors towards
    the light and towards the viewer; material (ka, kd, ks, n)."""
    ka, kd, ks, e = material
    g = cell_direction(index)
    if g is None:
        return q8(ka + kd), 0
    n = normalize(tuple(-g[a] / spacing[a] for a in range(3)))
    if two_sided and dot(n, view) < 0:
        n = tuple(-c for c in n)
    nl = dot(n, light)
    hsum = tuple(light[a] + view[a] for a in range(3))
    if nl <= 0:
        return q8(ka), 0
    cs = 0.0
    if any(abs(c) > 0 for c in hsum):
        nh = dot(n, normalize(hsum))
        cs = max(0.0, nh) ** e
    return q8(ka + kd * nl), q8(ks * cs)


def shade_entry(entry, fd, fs, fg, nearest):
    """(a, R, G, B) -> the shaded entry."""
    h = 64 if nearest else 0
    a, r, g, b = entry
    a2 = (a * fg + h) >> 7

    def c(x):
        return min((x * fd + 255 * fs + h) >> 7, 255)
    return (a2, c(r), c(g), c(b))


def sample(acc, entry, bits, nearest):
    """One sample of the compositing contract; acc = [A, Cr, Cg, Cb]."""
    one = 1 << (bits - 1)
    top = (1 << bits) - 1
    h = 64 if nearest else 0
    a, r, g, b = entry
    A, cr, cg, cb = acc
    t = one - A
    w = (t * a + h) >> 7
    return [A + w, min(cr + ((w * r + h) >> 7), top),
            min(cg + ((w * g + h) >> 7), top), min(cb + ((w * b + h) >> 7), top)]


# The shading anchors of docs/DATAPATH.md: four samples, each an entry and
# (Fd, Fs, Fg).
SHADE_SAMPLES = [
    ((64, 255, 128, 0), (102, 0, 128)),
    ((100, 200, 100, 50), (141, 40, 96)),
    ((127, 255, 255, 255), (26, 0, 128)),
    ((3, 10, 20, 30), (128, 0, 128)),
]


def shade_rows():
    rows = []
    for bits in (8, 12, 16):
        for nearest in (False, True):
            acc = [0, 0, 0, 0]
            after = []
            for entry, (fd, fs, fg) in SHADE_SAMPLES:
                acc = sample(acc, shade_entry(entry, fd, fs, fg, nearest), bits, nearest)
                after.append(tuple(acc))
            rows.append((bits, nearest, after))
    return rows


def mip_accumulators(entry, bits, nearest):
    return tuple(sample([0, 0, 0, 0], entry, bits, nearest))


def angular_error(samples=200000, seed=1):
    import random
    rnd = random.Random(seed)
    worst = 0.0
    total = 0.0
    for _ in range(samples):
        v = normalize((rnd.gauss(0, 1), rnd.gauss(0, 1), rnd.gauss(0, 1)))
        g = tuple(int(round(c * 30000)) for c in v)
        c = cell_direction(direction_index(g))
        ang = math.degrees(math.acos(max(-1.0, min(1.0, dot(v, c)))))
        worst = max(worst, ang)
        total += ang
    return worst, total / samples


if __name__ == "__main__":
    for bits, nearest, after in shade_rows():
        print(bits, "nearest" if nearest else "trunc",
              " | ".join(", ".join(str(x) for x in a) for a in after))
    print("worst/mean angle", angular_error())
