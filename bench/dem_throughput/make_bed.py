#!/usr/bin/env python3
"""A dense starting bed for the throughput benchmark: 24 x 24 x 36 = 20,736
spheres (d = 2 mm) on a slightly jittered cubic lattice of spacing 1.998 mm (0.1 %
overlap: six contacts per sphere from the start, a dense bed) in
a 48.5 x 48.5 x 80 mm box (seeded, so both codes start from the same state).
Writes the sinter particle CSV and the LIGGGHTS data file.
Usage: make_bed.py OUT.csv OUT.data"""
import random
import sys

csv_path, data_path = sys.argv[1:]
rng = random.Random(1)
n, nz, a, r = 24, 36, 1.998e-3, 1e-3
rows = []
for k in range(nz):
    for j in range(n):
        for i in range(n):
            jit = lambda: (rng.random() - 0.5) * 1e-6
            rows.append((r + 0.005e-3 + i * a + jit(), r + 0.005e-3 + j * a + jit(), r + 0.005e-3 + k * a + jit()))
L = n * a + 0.02e-3
with open(csv_path, "w") as f:
    f.write("x,y,z,vx,vy,vz,wx,wy,wz,radius,type\n")
    for x, y, z in rows:
        f.write(f"{x:.17g},{y:.17g},{z:.17g},0,0,0,0,0,0,{r},1\n")
with open(data_path, "w") as f:
    f.write(f"LIGGGHTS data file: dense bed\n\n{len(rows)} atoms\n1 atom types\n\n")
    f.write(f"0 {L:.17g} xlo xhi\n0 {L:.17g} ylo yhi\n0 0.08 zlo zhi\n\nAtoms\n\n")
    for i, (x, y, z) in enumerate(rows, 1):
        f.write(f"{i} 1 {2 * r} 1050 {x:.17g} {y:.17g} {z:.17g}\n")
print(f"{len(rows)} spheres, box {L * 1e3:.3f} mm")
