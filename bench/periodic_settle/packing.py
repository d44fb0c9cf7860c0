#!/usr/bin/python3
"""Bulk solid fraction of a bed settled in a box periodic in x and y.

Usage: packing.py FILE LX LY      (FILE: LIGGGHTS custom dump with x y z radius
                                   columns, or sinter's particles_final.csv)
       packing.py FILE --region X0 X1 Y0 Y1   (a walled box: its central column)
       packing.py --self-test

Slab: z_lo = 5 d, z_hi = H - 5 d, where d = 2 * mean radius and the packing
height H = mean centre z of the highest 10 % of spheres (ceil(N/10) of them)
plus their mean radius. The solid volume in the slab is exact: each sphere's
part between the two planes (difference of the sphere's z-integral at the
clipped plane heights), summed, over Lx * Ly * (z_hi - z_lo). Periodic x and y
need no lateral correction: a sphere astride a periodic face is whole in the
cell's volume. With --region (the central column of a walled box) the spheres
counted are those whose centres lie in the column, each with its exact part in
the slab: unbiased for a laterally homogeneous bed, with a scatter of a few
spheres' volume at the column's sides.
"""
import sys

import numpy as np


def load(path):
    """Return (N x 3 centres, N radii) from a LIGGGHTS dump or a sinter CSV."""
    with open(path) as f:
        first = f.readline()
    if first.startswith("ITEM:"):  # LIGGGHTS dump / write_dump custom
        lines = open(path).read().splitlines()
        i = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
        names = lines[i].split()[2:]
        data = np.array([l.split() for l in lines[i + 1:] if l.strip()], dtype=float)
    else:  # CSV with header x[m],y[m],z[m],...,radius[m],... (units optional)
        names = [k.strip().split("[")[0] for k in first.strip().split(",")]
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    col = {k: data[:, names.index(k)] for k in ("x", "y", "z", "radius")}
    return np.column_stack([col["x"], col["y"], col["z"]]), col["radius"]


def volume_between(zc, r, a, b):
    """Volume of each sphere (centre height zc, radius r) between planes z=a<b.

    The area of the sphere's section at u = z - zc is pi (r^2 - u^2), whose
    integral is F(u) = pi (r^2 u - u^3 / 3); the volume is F(u1) - F(u0) with
    u0, u1 the planes' offsets clipped to [-r, r].
    """
    u0 = np.clip(a - zc, -r, r)
    u1 = np.clip(b - zc, -r, r)
    F = lambda u: np.pi * (r * r * u - u ** 3 / 3.0)
    return F(u1) - F(u0)


def slab_fraction(z, r, lx, ly, zlo, zhi):
    return volume_between(z, r, zlo, zhi).sum() / (lx * ly * (zhi - zlo))


def bulk_packing(pos, rad, lx, ly, region=None):
    z = pos[:, 2]
    d = 2.0 * rad.mean()
    top = np.argsort(z)[-int(np.ceil(0.1 * len(z))):]  # highest 10 % of spheres
    height = z[top].mean() + rad[top].mean()
    zlo, zhi = 5.0 * d, height - 5.0 * d
    if region is not None:
        x0, x1, y0, y1 = region
        sel = (pos[:, 0] >= x0) & (pos[:, 0] < x1) & (pos[:, 1] >= y0) & (pos[:, 1] < y1)
        return slab_fraction(z[sel], rad[sel], x1 - x0, y1 - y0, zlo, zhi), zlo, zhi, height
    return slab_fraction(z, rad, lx, ly, zlo, zhi), zlo, zhi, height


def self_test():
    r, V = 1e-3, 4.0 / 3.0 * np.pi * 1e-9
    ok = True

    def check(name, got, want, tol, scale=V):  # |error| <= tol * scale
        nonlocal ok
        good = abs(got - want) <= tol * scale
        ok &= good
        print(f"{'ok  ' if good else 'FAIL'} {name}: {got:.6e} vs {want:.6e}")

    check("full sphere in slab", volume_between(0.0, r, -2e-3, 5e-3), V, 1e-12)
    check("half sphere", volume_between(0.0, r, 0.0, 5e-3), V / 2, 1e-12)
    check("sphere above slab", volume_between(5e-3, r, 0.0, 1e-3), 0.0, 1e-12)
    h = 0.3e-3  # cap of height h: pi h^2 (3 r - h) / 3
    check("cap h=0.3r", volume_between(0.0, r, r - h, 1.0), np.pi * h * h * (3 * r - h) / 3, 1e-12)
    # Monte Carlo: a slice through the sphere, both planes inside it
    rng = np.random.default_rng(12345)
    p = rng.uniform(-r, r, size=(2_000_000, 3))
    inside = (p ** 2).sum(1) <= r * r
    a, b = -0.4e-3, 0.7e-3
    mc = 8 * r ** 3 * np.mean(inside & (p[:, 2] >= a) & (p[:, 2] <= b))
    check("slice [-0.4r, 0.7r] vs Monte Carlo", volume_between(0.0, r, a, b), mc, 5e-3)
    # simple cubic lattice, spacing 2r, slab over whole layers: pi / 6
    n = 4
    g = (np.arange(n) + 0.5) * 2 * r
    zz = np.repeat(g[None, :], n * n, axis=0).ravel()  # n*n columns of n spheres
    check("simple cubic slab", slab_fraction(zz, np.full(zz.size, r), n * 2 * r, n * 2 * r, 2 * r, 6 * r),
          np.pi / 6, 1e-12, 1.0)
    print("self-test", "passed" if ok else "FAILED")
    return ok


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(0 if self_test() else 1)
    region = None
    if len(sys.argv) == 7 and sys.argv[2] == "--region":
        region = [float(v) for v in sys.argv[3:7]]
        lx, ly = region[1] - region[0], region[3] - region[2]
    elif len(sys.argv) == 4:
        lx, ly = float(sys.argv[2]), float(sys.argv[3])
    else:
        sys.exit(__doc__)
    pos, rad = load(sys.argv[1])
    phi, zlo, zhi, height = bulk_packing(pos, rad, lx, ly, region)
    print(f"spheres: {len(rad)}")
    print(f"packing height: {height * 1e3:.3f} mm (mean z of top 10 % + r)")
    print(f"slab: z in [{zlo * 1e3:.3f}, {zhi * 1e3:.3f}] mm")
    print(f"bulk packing fraction: {phi:.4f}")
