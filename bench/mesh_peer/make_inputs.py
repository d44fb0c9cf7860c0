#!/usr/bin/env python3
"""Inputs of the mesh-wall peer benchmark: a 48 x 48 mm floor as an ASCII STL of 48 x 48 squares split in
two (4,608 triangles), and a bed of 24 x 24 x 6 = 3,456 spheres (d = 2 mm) on a jittered cubic lattice whose
bottom layer rests on it, as a sinter particle CSV and a LIGGGHTS data file (the same particles).
Usage: make_inputs.py OUTDIR"""
import os
import random
import sys

out = sys.argv[1]
rng = random.Random(2)
n, nz, a, r = 24, 6, 1.998e-3, 1e-3
L = n * a + 0.02e-3
cells = 48
with open(os.path.join(out, "plate.stl"), "w") as f:
    f.write("solid plate\n")
    h = L / cells
    for j in range(cells):
        for i in range(cells):
            p = [(i * h, j * h), ((i + 1) * h, j * h), ((i + 1) * h, (j + 1) * h), (i * h, (j + 1) * h)]
            for tri in ((p[0], p[1], p[2]), (p[0], p[2], p[3])):
                f.write("  facet normal 0 0 1\n    outer loop\n")
                for x, y in tri:
                    f.write(f"      vertex {x:.17g} {y:.17g} 0\n")
                f.write("    endloop\n  endfacet\n")
    f.write("endsolid plate\n")
rows = []
for k in range(nz):
    for j in range(n):
        for i in range(n):
            jit = lambda: (rng.random() - 0.5) * 1e-6
            rows.append((r + 0.005e-3 + i * a + jit(), r + 0.005e-3 + j * a + jit(), r - 1e-6 + k * a + jit()))
with open(os.path.join(out, "bed.csv"), "w") as f:
    f.write("x,y,z,vx,vy,vz,wx,wy,wz,radius,type\n")
    for x, y, z in rows:
        f.write(f"{x:.17g},{y:.17g},{z:.17g},0,0,0,0,0,0,{r},1\n")
with open(os.path.join(out, "bed.data"), "w") as f:
    f.write(f"LIGGGHTS data file: bed on a mesh floor\n\n{len(rows)} atoms\n1 atom types\n\n")
    f.write(f"-0.001 {L + 0.001:.17g} xlo xhi\n-0.001 {L + 0.001:.17g} ylo yhi\n-0.001 0.03 zlo zhi\n\nAtoms\n\n")
    for i, (x, y, z) in enumerate(rows, 1):
        f.write(f"{i} 1 {2 * r} 1050 {x:.17g} {y:.17g} {z:.17g}\n")
print(f"{len(rows)} spheres on a {cells} x {cells} x 2 triangle floor, box {L * 1e3:.3f} mm")
