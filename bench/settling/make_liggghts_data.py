#!/usr/bin/env python3
"""Write a LIGGGHTS data file (atom_style granular) from a sinter particle CSV.
Usage: make_liggghts_data.py [--velocities] [--types N] PARTICLES.csv DENSITY XLO XHI YLO YHI ZLO ZHI OUT
--velocities also writes the Velocities section (v and omega of every sphere), so that
LIGGGHTS starts from a moving bed as sinter does; without it the spheres start at rest.
--types N declares N atom types (default 1), for decks whose walls are a type of their own.
Stops (exit 2) if a sphere's centre lies outside the box: LIGGGHTS would drop it."""
import csv
import sys

args = sys.argv[1:]
velocities = "--velocities" in args
args = [a for a in args if a != "--velocities"]
types = 1
if "--types" in args:
    k = args.index("--types")
    types = int(args[k + 1])
    del args[k:k + 2]
if len(args) != 9:
    print(__doc__, file=sys.stderr)
    sys.exit(2)
src, rho, *box, out = args
lo, hi = [float(b) for b in box[0::2]], [float(b) for b in box[1::2]]
with open(src) as f:
    rows = [{k.split("[")[0]: v for k, v in r.items()} for r in csv.DictReader(f)]  # x[m] or x
for r in rows:
    c = [float(r[k]) for k in ("x", "y", "z")]
    if any(not (l <= v <= h) for v, l, h in zip(c, lo, hi)):
        sys.exit(f"make_liggghts_data.py: {src}: a sphere at {c} m lies outside the box {lo}-{hi} m")
with open(out, "w") as f:
    f.write(f"LIGGGHTS data file from {src}\n\n{len(rows)} atoms\n{types} atom types\n\n")
    f.write(f"{box[0]} {box[1]} xlo xhi\n{box[2]} {box[3]} ylo yhi\n{box[4]} {box[5]} zlo zhi\n\nAtoms\n\n")
    for i, r in enumerate(rows, 1):
        f.write(f"{i} {r['type']} {2 * float(r['radius']):.17g} {rho} {r['x']} {r['y']} {r['z']}\n")
    if velocities:
        f.write("\nVelocities\n\n")
        for i, r in enumerate(rows, 1):
            f.write(f"{i} {r['vx']} {r['vy']} {r['vz']} {r['wx']} {r['wy']} {r['wz']}\n")
