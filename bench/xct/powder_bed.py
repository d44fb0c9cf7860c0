#!/usr/bin/python3
"""Turns a settled periodic bed (sinter dem's particles_final.csv, spheres of diameter D in a box periodic in x
and y of side L) into an XCT input at the paper's powder scale: every length scaled by 80 um / D, the spheres
within a radius of a periodic face copied across it (so the imaged box [0, L) holds every sphere part, as the
periodic bed does), written as /x, /y, /z, /radius in HDF5. Prints the imaged box: x, y over the periodic box,
z from 5 d above the floor to 5 d below the surface (the slab bench/periodic_settle/packing.py measures).
A rigid rescale keeps the packing: the bed has no cohesion, and its contact overlaps (under 1e-3 d) are the
only length that does not scale.
usage: powder_bed.py CSV L OUT.h5"""
import sys

import h5py
import numpy as np

src, L, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
head = open(src).readline().strip().split(",")
names = [h.split("[")[0] for h in head]
a = np.loadtxt(src, delimiter=",", skiprows=1, ndmin=2)
x, y, z, r = (a[:, names.index(k)] for k in ("x", "y", "z", "radius"))
scale = 80e-6 / (2.0 * r.mean())
x, y, z, r, L = x * scale, y * scale, z * scale, r * scale, L * scale
x, y = np.mod(x, L), np.mod(y, L)
parts = [(x, y, z, r)]
for sx in (-1, 0, 1):
    for sy in (-1, 0, 1):
        if sx == 0 and sy == 0:
            continue
        near = np.ones_like(x, dtype=bool)
        if sx:
            near &= (x < r) if sx > 0 else (x > L - r)
        if sy:
            near &= (y < r) if sy > 0 else (y > L - r)
        parts.append((x[near] + sx * L, y[near] + sy * L, z[near], r[near]))
X, Y, Z, R = (np.concatenate([p[k] for p in parts]) for k in range(4))
with h5py.File(out, "w") as f:
    for name, v in (("x", X), ("y", Y), ("z", Z), ("radius", R)):
        f.create_dataset(name, data=v).attrs["units"] = "m"
d = 2.0 * r.mean()
top = np.sort(z)[-int(np.ceil(0.1 * len(z))):]
height = top.mean() + r.mean()
print(f"0,{L:.9g},0,{L:.9g},{5 * d:.9g},{height - 5 * d:.9g}")
