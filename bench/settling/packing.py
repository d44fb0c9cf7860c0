#!/usr/bin/env python3
"""Bulk packing fraction of a settled bed, measured the same way for both codes.

Usage: packing.py FILE [FILE ...]   (sinter particle CSV or LIGGGHTS custom dump)
The measuring box stays 3 diameters from the side walls and the floor and
3 diameters below the bed's surface (the height below which 99 % of the
particle centres lie); the solid fraction is sampled on a 0.1 mm point grid.
"""
import sys

import numpy as np


def load(path):
    with open(path) as f:
        first = f.readline()
    if first.startswith("ITEM"):
        lines = open(path).read().splitlines()
        i = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS")))
        cols = lines[i].split()[2:]
        data = np.array([l.split() for l in lines[i + 1:]], dtype=float)
        c = {k: data[:, cols.index(k)] for k in ("x", "y", "z", "radius")}
    else:
        # sinter's particle CSV: x[m],...,radius[m],type[-] (or the header without units)
        names = [k.split("[")[0] for k in first.strip().split(",")]
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        c = {k: data[:, names.index(k)] for k in ("x", "y", "z", "radius")}
    return np.column_stack([c["x"], c["y"], c["z"]]), c["radius"]


def packing(pos, rad, L=0.03, h=1e-4, margin=None):
    m = 3 * 2 * rad.max() if margin is None else margin
    top = np.quantile(pos[:, 2], 0.99)
    lo = np.array([m, m, m])
    hi = np.array([L - m, L - m, top - m])
    n = np.maximum(((hi - lo) / h).astype(int), 1)
    axes = [lo[a] + (np.arange(n[a]) + 0.5) * h for a in range(3)]
    inside = np.zeros(n, dtype=bool)
    for p, r in zip(pos, rad):
        sl = []
        for a in range(3):
            i0 = max(0, int((p[a] - r - lo[a]) / h))
            i1 = min(n[a], int((p[a] + r - lo[a]) / h) + 2)
            sl.append(slice(i0, i1))
        if any(s.start >= s.stop for s in sl):
            continue
        gx, gy, gz = np.meshgrid(axes[0][sl[0]], axes[1][sl[1]], axes[2][sl[2]], indexing="ij")
        inside[sl[0], sl[1], sl[2]] |= (gx - p[0]) ** 2 + (gy - p[1]) ** 2 + (gz - p[2]) ** 2 <= r * r
    return inside.mean(), top


if __name__ == "__main__":
    for path in sys.argv[1:]:
        pos, rad = load(path)
        phi, top = packing(pos, rad)
        print(f"{path}: packing fraction {phi:.4f} (bed top {top * 1000:.2f} mm, {len(rad)} spheres)")
