#!/usr/bin/python3
"""Process-window maps from bench/process_window/run.sh's sweeps: the SS case of each hypothesis, its density and
largest degraded mass fraction over lamp power x exposure, the over-heating boundary (peak = 573.15 K, the
degradation onset of materials.toml) drawn on each, and the paper's setting (500 W, 20 s) marked. Prints the
tables behind them for every case (SS and RS; peak temperature and layer spread too).
usage: maps.py SWEEP_DIR FIGURE_DIR"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

T_BAD = 573.15
src, dst = sys.argv[1], sys.argv[2]
os.makedirs(dst, exist_ok=True)
CASES = [("paper_ss_ground", "SS, crosslinked network"), ("paper_rs_ground", "RS, crosslinked network"),
         ("paper_ss_linear_melt", "SS, linear melt"), ("paper_rs_linear_melt", "RS, linear melt")]


def grid(case):
    with open(os.path.join(src, case, "sweep.csv")) as f:
        rows = [r for r in csv.DictReader(f)]
    P = sorted({float(r["thermal.lamp.power[W]"]) for r in rows})
    t = sorted({float(r["thermal.sintering_time[s]"]) for r in rows})
    out = {k: np.full((len(t), len(P)), np.nan) for k in ("density", "std", "peak", "degraded")}
    for r in rows:
        if r["status"] != "ok":
            continue
        i, j = t.index(float(r["thermal.sintering_time[s]"])), P.index(float(r["thermal.lamp.power[W]"]))
        out["density"][i, j] = float(r["density_mean[-]"])
        out["std"][i, j] = float(r["density_std[-]"])
        out["peak"][i, j] = float(r["max_temperature[K]"])
        out["degraded"][i, j] = float(r["max_degraded_mass_fraction[-]"])
    return np.array(P), np.array(t), out


MAPPED = ("paper_ss_ground", "paper_ss_linear_melt")
fig, axes = plt.subplots(len(MAPPED), 2, figsize=(9, 6.4), constrained_layout=True)
row = -1
for case, title in CASES:
    P, t, g = grid(case)
    print(f"== {case} ({title}): density / layer std / peak T [K] / degraded mass, rows exposure [s], columns power [W]")
    print("t\\P," + ",".join(f"{p:.0f}" for p in P))
    for i, ti in enumerate(t):
        print(f"{ti:.0f}," + ",".join(f"{g['density'][i, j]:.3f}/{g['std'][i, j]:.3f}/{g['peak'][i, j]:.0f}/"
                                      f"{g['degraded'][i, j]:.1e}" for j in range(len(P))))
    if case not in MAPPED:
        continue
    row += 1
    for col, (key, label, cmap, vmin, vmax) in enumerate([
            ("density", "part density [-]", "viridis", 0.55, 1.0),
            ("degraded", "largest degraded mass fraction [-]", "magma_r", 0.0, 1.0)]):
        ax = axes[row, col]
        m = ax.pcolormesh(P, t, g[key], shading="nearest", cmap=cmap, vmin=vmin, vmax=vmax)
        fig.colorbar(m, ax=ax, label=label)
        if np.nanmax(g["peak"]) > T_BAD > np.nanmin(g["peak"]):
            cs = ax.contour(P, t, g["peak"], levels=[T_BAD], colors="red", linewidths=2)
            ax.clabel(cs, fmt={T_BAD: "573 K"}, fontsize=8)
        ax.plot([500], [20], "w*", ms=14, mec="k")
        ax.set_xlabel("lamp power [W]")
        ax.set_ylabel("exposure [s]")
        ax.set_title(f"{title}: {label.split(' [')[0]}", fontsize=10)
fig.suptitle("SS process windows: red = over-heating boundary (peak 573.15 K), star = the paper's 500 W, 20 s",
             fontsize=10)
fig.savefig(os.path.join(dst, "process_windows.png"), dpi=72)
print(f"wrote {os.path.join(dst, 'process_windows.png')}")
