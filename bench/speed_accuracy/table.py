#!/usr/bin/env python3
"""Table of the speed/accuracy study: packing fraction (settling/packing.py's
measure), bottom-wall load / bed weight, maximum overlap, steps and wall time,
and the packing difference from the stiffest (reference) run."""
import csv
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "settling"))
import numpy as np  # noqa: E402
from packing import load, packing  # noqa: E402

out = sys.argv[1]
times = dict(l.split() for l in open(os.path.join(out, "times.txt")))
order = ["dt_0.86", "dt_0.43", "dt_0.21", "Y_5e9_ref", "Y_5e8_soft10", "Y_5e7_soft100", "coarse_2x"]
res = {}
for name in order:
    d = os.path.join(out, name)
    pos, rad = load(os.path.join(d, "particles_final.csv"))
    phi, _ = packing(pos, rad, L=0.02, margin=6e-3)  # same region for all, 3 fine diameters
    s = json.load(open(os.path.join(d, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(d, "timeseries.csv"))))
    weight = 1050 * 4 / 3 * np.pi * np.sum(rad ** 3) * 9.81
    load_ratio = -float(rows[-1]["bottom_fz[N]"]) / weight
    cf = s.get("contact_forces", {})
    res[name] = (phi, load_ratio, s["max_overlap"] / rad.min(), s["steps"], float(times[name]),
                 cf.get("std", 0) / cf["mean"] if cf.get("mean") else float("nan"),
                 cf.get("fraction_above_twice_mean", float("nan")))
ref = res["Y_5e9_ref"][0]
print("| run | packing | minus the Y = 5 GPa run | bottom load / weight | max overlap / R | force std / mean | "
      "forces > 2 x mean | steps | wall s |")
print("|---|---|---|---|---|---|---|---|---|")
for name in order:
    phi, lr, ov, st, w, cv, f2 = res[name]
    print(f"| {name} | {phi:.4f} | {phi - ref:+.4f} | {lr:.3f} | {ov:.4f} | {cv:.3f} | {f2:.3f} | {st} | {w:.1f} |")
