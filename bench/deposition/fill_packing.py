#!/usr/bin/env python3
"""How densely a frictionless fill packs the paper's annulus, per sphere size: is the paper's 0.6 below it?

The paper counts its spheres to fill the container at 0.6, "slightly lower than RCP of frictionless
monodispersed material", and seals it. Whether that seal squeezes the bed depends on what the fill packs
to in the annulus between the inner cylinder (r = 32.5 mm) and the outer tube (60 mm), whose walls loosen
the spheres next to them: a larger share of the gap for larger spheres. For each diameter, this pours
frictionless PS spheres (E = 5e7 Pa, e = 0.5) into that annulus on a flat bottom, with plain cylinder and
plane walls (no apparatus, no moves), lets them settle, and prints the solid fraction of 2 d thick slabs,
the bed's mean from the bottom to 2 d below its surface, and the kinetic energy left at the end (the bed is
at rest when it is a small fraction of the spheres' potential energy, m g h ~ 0.02 J for every bed). E = 5e7 Pa
(the scenes use 1e8-2e8): frictionless packing is set by geometry, the stiffness only sets the overlaps.

  python3 bench/deposition/fill_packing.py [--d 0.006,0.004,0.002] [--height 0.030] [--out DIR] [--sinter BIN]

Runs that finished are kept. With the default 30 mm bed (the scenes'), d = 2 mm is 34,341 spheres and took 42 min on 1 thread.
"""
import argparse
import json
import math
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
R_IN, R_OUT = 0.0325, 0.060


def scene(d, height):
    annulus = math.pi * (R_OUT ** 2 - R_IN ** 2)
    count = int(round(0.6 * annulus * height / (math.pi / 6 * d ** 3)))
    top = 2.0 * height + 2 * d                  # sequential generation near 0.3 over twice the bed
    dt = 1.5e-6 * (d / 0.006)                   # well inside the Hertz limit at 2 m/s (checked by sinter)
    t_end = math.sqrt(2 * top / 9.81) + 0.08    # the highest sphere's fall, then settling
    return count, f"""[scene]
name = "frictionless fill of the paper's annulus, d = {d * 1e3:g} mm"

[granular]
dt = {dt:g}
time = {t_end:.4f}
max_impact_speed = 2.0
output_interval = 0.01
threads = 1

[granular.insert]
x_min = {-R_OUT}
x_max = {R_OUT}
y_min = {-R_OUT}
y_max = {R_OUT}
z_min = 0.0
z_max = {top:.4f}
r_min = {R_IN}
r_max = {R_OUT}
radius = {d / 2}
count = {count}
seed = 1
type = "PS"

[granular.types.PS]
id = 1
density = 1050.0
youngs_modulus = 5e7
poisson = 0.3

[granular.pairs.PS_PS]
model = "hertz"
a = "PS"
b = "PS"
restitution = 0.5
friction = 0.0

[granular.walls.bottom]
model = "plane"
type = "PS"
normal_z = 1.0

[granular.walls.inner]
model = "cylinder"
type = "PS"
radius = {R_IN}
inside = false

[granular.walls.outer]
model = "cylinder"
type = "PS"
radius = {R_OUT}
inside = true
"""


def profile(run, d):
    snaps = os.path.join(run, "snapshots")
    f = h5py.File(os.path.join(snaps, sorted(os.listdir(snaps))[-1]), "r")
    z, r = f["z"][:], f["radius"][:]
    v = 4.0 / 3.0 * math.pi * r ** 3
    area = math.pi * (R_OUT ** 2 - R_IN ** 2)
    surface = np.sort(z + r)[-max(10, len(z) // 50):].mean()  # the top 2 % of the spheres' tops
    edges = np.arange(0.0, surface, 2 * d)
    slabs = [v[(z >= a) & (z < b)].sum() / (area * (b - a)) for a, b in zip(edges[:-1], edges[1:])]
    body = surface - 2 * d
    mean = v[z < body].sum() / (area * body)
    with open(os.path.join(run, "summary.json")) as sf:
        ke = json.load(sf)["kinetic_translational"]
    return len(z), surface, mean, slabs, ke


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--d", default="0.006,0.004,0.002")
    ap.add_argument("--height", type=float, default=0.030)
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "fill_packing"))
    ap.add_argument("--sinter", default=os.path.join(ROOT, "build", "sinter"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    print("| d (mm) | gap / d | spheres | surface (mm) | mean sf, bottom to 2 d below the surface | 2 d slabs from the bottom | kinetic energy at the end (J) |")
    print("|---|---|---|---|---|---|---|")
    for d in (float(x) for x in a.d.split(",")):
        name = f"d{d * 1e3:g}mm"
        path = os.path.join(a.out, name + ".toml")
        run = os.path.join(a.out, name)
        _, text = scene(d, a.height)
        with open(path, "w") as f:
            f.write(text)
        if not os.path.exists(os.path.join(run, "summary.json")):
            p = subprocess.run([a.sinter, "dem", path, "-q", "-o", run], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if p.returncode != 0:
                sys.exit(f"{path}: sinter exited {p.returncode}:\n{p.stdout[-2000:]}")
        n, surface, mean, slabs, ke = profile(run, d)
        print(f"| {d * 1e3:g} | {(R_OUT - R_IN) / d:.1f} | {n} | {surface * 1e3:.1f} | {mean:.3f} | "
              + " ".join(f"{s:.2f}" for s in slabs) + f" | {ke:.2g} |", flush=True)


if __name__ == "__main__":
    main()
