#!/usr/bin/env python3
"""Where the printing region's powder goes after the screw's turn (move 5): reads the HDF5 snapshots of a
`sinter dem` run of a deposition scene (run it with --set granular.snapshot_interval=0.025) and prints, per
snapshot, the spheres under the platform (r < platform radius, z below the raised platform) and in the
printing region (r < region radius, z < region height), their mean radial and tangential velocity, and the
same tangential velocity in the bottom of the annulus outside the platform.

  spin_out.py RUN [--from T0] [--to T1] [--platform-radius R] [--gap H] [--region-radius R] [--region-height H]

Defaults are the CI scene's (cases/deposition_d6short.toml): platform radius 32.5 mm, gap under the raised
platform 20.5 mm, region 30 mm x 10 mm. docs/deposition.md (homogenisation) quotes its output. Needs numpy
and h5py (/usr/bin/python3 on the dev machine)."""
import argparse
import glob
import os

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("run")
ap.add_argument("--from", dest="t0", type=float, default=0.0)
ap.add_argument("--to", dest="t1", type=float, default=1e9)
ap.add_argument("--platform-radius", type=float, default=0.0325)
ap.add_argument("--gap", type=float, default=0.0205)
ap.add_argument("--region-radius", type=float, default=0.030)
ap.add_argument("--region-height", type=float, default=0.010)
a = ap.parse_args()

print("t [s]   under  region   vr [m/s]  vt [m/s]  |v| [m/s]   annulus: n   vt [m/s]")
for f in sorted(glob.glob(os.path.join(a.run, "snapshots", "particles_*.h5"))):
    with h5py.File(f, "r") as h:
        t = float(h.attrs["time"])
        if t < a.t0 or t > a.t1:
            continue
        x, y, z = h["x"][:], h["y"][:], h["z"][:]
        v = np.c_[h["vx"][:], h["vy"][:], h["vz"][:]]
    r = np.hypot(x, y)
    rs = np.where(r > 0, r, 1.0)
    vr = (x * v[:, 0] + y * v[:, 1]) / rs
    vt = (x * v[:, 1] - y * v[:, 0]) / rs
    under = (r < a.platform_radius) & (z < a.gap)
    region = (r < a.region_radius) & (z < a.region_height)
    ann = (~under) & (z < a.gap)

    def mean(q, m):
        return float(q[m].mean()) if m.any() else float("nan")

    print(f"{t:.3f}  {under.sum():5d}  {region.sum():6d}   {mean(vr, under):+8.3f}  {mean(vt, under):+8.3f}  "
          f"{mean(np.linalg.norm(v, axis=1), under):8.3f}   {ann.sum():10d}  {mean(vt, ann):+8.3f}")
