#!/usr/bin/env python3
"""Density against sintering pressure from sinter sweep CSVs: prints a Markdown table per sweep and
writes one PNG with all of them. Usage: plot.py out.png LABEL=sweep.csv [LABEL=sweep.csv ...]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(6.0, 4.0), dpi=120)
for arg in sys.argv[2:]:
    label, path = arg.split("=", 1)
    rows = list(csv.DictReader(open(path)))
    # The axis column is key[unit] (older sweep.csv files: the key alone).
    col = next(k for k in rows[0] if k == "sintering.pressure.value" or k.startswith("sintering.pressure.value["))
    p = [float(r[col]) for r in rows]
    rho = [float(r["density_mean[-]"]) for r in rows]
    sd = [float(r["density_std[-]"]) for r in rows]
    print(f"\n{label}\n\n| pressure [kPa] | part density mean | std |\n|---|---|---|")
    for a, b, c in zip(p, rho, sd):
        print(f"| {a / 1000:g} | {b:.4f} | {c:.4f} |")
    hit = next((a for a, b in zip(p, rho) if b >= 0.9), None)
    print("\npressure at which the part reaches 0.9: " +
          ("not reached up to %g kPa" % (p[-1] / 1000) if hit is None else "%g kPa (first grid point)" % (hit / 1000)))
    ax.errorbar([x / 1000 for x in p], rho, yerr=sd, marker="o", capsize=3, label=label)
ax.axhline(0.70, color="gray", ls="--", lw=0.8, label="paper, SS printed (0.70)")
ax.axvline(8.87, color="gray", ls=":", lw=0.8, label="oven part's 3 kg on 65 mm (8.87 kPa)")
ax.set_xlabel("platform pressure held during sintering [kPa] (die loading)")
ax.set_ylabel("part density (solid fraction)")
ax.set_title("SS, 20 layers, 500 W x 20 s, pokluda + MS")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[1])
