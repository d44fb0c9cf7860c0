#!/usr/bin/python3
"""Pressure against packing of a uniaxial compaction (periodic_compaction.toml): from a DEM run's
timeseries.csv, the lid's height (0.1 m - 0.05 m/s t) and load; packing = the spheres' volume over the box below
the lid (the whole bed, its floor and lid layers included, as a die measures it). Prints the curve from first
contact (P > 10 Pa) and a Kawakita fit, C = (V0 - V)/V0 = a b P / (1 + b P), over it, fitted by least squares
on P/C = 1/(a b) + P/a (Kawakita & Luedde 1971's linear form), V0 the volume at first contact.
usage: fit.py TIMESERIES.csv [P_MAX_Pa]"""
import sys

import numpy as np

a = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
p_max = float(sys.argv[2]) if len(sys.argv) > 2 else 2e4
L, n, r = 0.016, 1500, 1e-3
solid = n * 4.0 / 3.0 * np.pi * r ** 3
lid = 0.1 - 0.05 * a["times"]
P = a["lid_fzN"] / L ** 2
phi = solid / (L * L * lid)
touch = np.argmax(P > 10.0)
sel = np.arange(touch, len(P))
sel = sel[P[sel] <= p_max]
phi0 = phi[touch]
C = 1.0 - phi0 / phi[sel]
ok = C > 1e-4
slope, icpt = np.polyfit(P[sel][ok], P[sel][ok] / C[ok], 1)
ka, kb = 1.0 / slope, slope / icpt
print(f"first contact: packing {phi0:.4f} at P = {P[touch]:.0f} Pa (lid {lid[touch] * 1e3:.2f} mm)")
print("P[Pa],packing[1]")
for target in (100, 300, 1000, 3000, 8870, 15000):
    k = sel[np.argmin(abs(P[sel] - target))]
    if abs(P[k] - target) < 0.3 * target:
        print(f"{P[k]:.0f},{phi[k]:.4f}")
fit = phi0 / (1.0 - ka * kb * P[sel] / (1.0 + kb * P[sel]))
print(f"Kawakita: a = {ka:.4f}, b = {kb:.3g} 1/Pa (1/b = {1 / kb:.3g} Pa); packing at infinite pressure "
      f"{phi0 / (1 - ka):.4f}; largest misfit {np.max(np.abs(fit - phi[sel])):.4f} over {len(sel)} points")
