#!/usr/bin/python3
"""The compaction law of a powder (granular/compaction_law.hpp) from two DEM compactions of one bed at two
Young's moduli (bench/compaction/powders.sh). Each run gives the volume strain C(P) = 1 - phi0/phi(P) from
first contact; the spheres' elastic part scales as Hertz's (P/Y)^(2/3), so with k = (Y2/Y1)^(-2/3)
    C(P, Y) = C_r(P) + E(P) Y^(-2/3)   ->   C_r = (C2 - k C1)/(1 - k),  E1 = (C1 - C_r)
and real PS (Y = 3.2 GPa) adds E1 (Y1/3.2e9)^(2/3). The law is fitted to the real-PS strain by least squares
on Kawakita's linear form P/C = P_half/a + P/a: the compressibility a and P_half = 1/b.
usage: fit_law.py SOFT/timeseries.csv Y1 STIFF/timeseries.csv Y2 [P_MAX_Pa] [--lid0=Z0]
(Z0: the lid's height at t = 0, 0.1 m in periodic_compaction.toml)"""
import sys

import numpy as np

LID0 = 0.1
for a in list(sys.argv):
    if a.startswith("--lid0="):
        LID0 = float(a.split("=", 1)[1])
        sys.argv.remove(a)

L, n, r = 0.016, 1500, 1e-3
solid = n * 4.0 / 3.0 * np.pi * r ** 3
Y_PS = 3.2e9


def curve(path):
    a = np.genfromtxt(path, delimiter=",", names=True)
    lid = LID0 - 0.05 * a["times"]
    P = a["lid_fzN"] / L ** 2
    phi = solid / (L * L * lid)
    touch = np.argmax(P > 10.0)
    P, phi = P[touch:], phi[touch:]
    # the load is noisy (collisions): keep the running maximum's points so that P rises monotonically
    keep = P >= np.maximum.accumulate(P) - 1e-12
    return P[keep], phi[keep], phi[0]


p_max = float(sys.argv[5]) if len(sys.argv) > 5 else 1.5e4
P1, f1, f01 = curve(sys.argv[1])
P2, f2, f02 = curve(sys.argv[3])
Y1, Y2 = float(sys.argv[2]), float(sys.argv[4])
grid = np.geomspace(100.0, min(p_max, P1.max(), P2.max()), 40)
C1 = 1.0 - f01 / np.interp(grid, P1, f1)
C2 = 1.0 - f02 / np.interp(grid, P2, f2)
k = (Y2 / Y1) ** (-2.0 / 3.0)
Cr = (C2 - k * C1) / (1.0 - k)
C = Cr + (C1 - Cr) * (Y1 / Y_PS) ** (2.0 / 3.0)
phi0 = 0.5 * (f01 + f02)
slope, icpt = np.polyfit(grid, grid / C, 1)
a, b = 1.0 / slope, slope / icpt
phi_j, P_half = phi0 / (1.0 - a), 1.0 / b
fit = a * b * grid / (1.0 + b * grid)
print(f"first contact: packing {f01:.4f} (Y = {Y1:.3g} Pa), {f02:.4f} (Y = {Y2:.3g} Pa)")
print("P[Pa],strain_soft[1],strain_stiff[1],strain_real_PS[1],fit[1]")
for i in range(0, len(grid), 6):
    print(f"{grid[i]:.0f},{C1[i]:.4f},{C2[i]:.4f},{C[i]:.4f},{fit[i]:.4f}")
print(f"elastic share of the soft run's strain at {grid[-1]:.0f} Pa: {(C1[-1] - Cr[-1]) / C1[-1]:.2f}")
print(f"law for real PS: compaction_compressibility a = {a:.4f}, compaction_half_pressure = {P_half:.0f} Pa "
      f"(packing at an unbounded load {phi_j:.4f} from {phi0:.4f}); largest misfit in strain "
      f"{np.max(np.abs(fit - C)):.4f} over {len(grid)} points")
