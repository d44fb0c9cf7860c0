#!/usr/bin/env python3
"""Write a LIGGGHTS data file (atom_style granular) from a sinter particle CSV.
Usage: make_liggghts_data.py PARTICLES.csv DENSITY XLO XHI YLO YHI ZLO ZHI OUT"""
import csv
import sys

src, rho, *box, out = sys.argv[1:]
with open(src) as f:
    rows = list(csv.DictReader(f))
with open(out, "w") as f:
    f.write(f"LIGGGHTS data file from {src}\n\n{len(rows)} atoms\n1 atom types\n\n")
    f.write(f"{box[0]} {box[1]} xlo xhi\n{box[2]} {box[3]} ylo yhi\n{box[4]} {box[5]} zlo zhi\n\nAtoms\n\n")
    for i, r in enumerate(rows, 1):
        f.write(f"{i} {r['type']} {2 * float(r['radius']):.17g} {rho} {r['x']} {r['y']} {r['z']}\n")
