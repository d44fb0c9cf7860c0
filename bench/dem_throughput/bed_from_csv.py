#!/usr/bin/env python3
"""The LIGGGHTS data file (atom_style granular, with a Velocities section) of a
sinter particle CSV, in the throughput benchmark's box (the domain of
make_bed.py: 47.972 x 47.972 x 80 mm; the walls are fixes in in.throughput).
Usage: bed_from_csv.py PARTICLES.csv DENSITY OUT.data"""
import csv
import sys

src, rho, out = sys.argv[1:]
rows = list(csv.DictReader(open(src)))
L = 24 * 1.998e-3 + 0.02e-3
top = max(float(r["z"]) + float(r["radius"]) for r in rows)
if top > 0.08:
    sys.exit(f"bed_from_csv.py: {src}: a sphere reaches z = {top} m, above the box top 0.08 m")
with open(out, "w") as f:
    f.write(f"LIGGGHTS data file from {src}\n\n{len(rows)} atoms\n1 atom types\n\n")
    f.write(f"0 {L:.17g} xlo xhi\n0 {L:.17g} ylo yhi\n0 0.08 zlo zhi\n\nAtoms\n\n")
    for i, r in enumerate(rows, 1):
        f.write(f"{i} {r['type']} {2 * float(r['radius']):.17g} {rho} {r['x']} {r['y']} {r['z']}\n")
    f.write("\nVelocities\n\n")
    for i, r in enumerate(rows, 1):
        f.write(f"{i} {r['vx']} {r['vy']} {r['vz']} {r['wx']} {r['wy']} {r['wz']}\n")
print(f"{len(rows)} spheres from {src}, top {top * 1e3:.1f} mm")
