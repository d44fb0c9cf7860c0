#!/usr/bin/env python3
"""Redraws the deposition study's figures (docs/deposition.md) from `sinter dem` outputs.

  python3 scripts/plot_deposition.py STUDY_DIR [--out DIR]

STUDY_DIR holds one output directory per run, named g{G}_k{KAPPA} (G = +1, 0, -1; KAPPA in J/m^3),
as bench/deposition/study.sh writes them. Figures (PNG, in --out, default STUDY_DIR/figures):
  phi_by_move_g.png      <phi> in the printing region after each move for g = +1, 0, -1; inset: the
                         normalised difference (+1 g - 0 g) / 0 g
  rings_over_time.png    <phi> per concentric ring of the bottom layer at every analysis of the +1 g run
  phi_by_move_kappa.png  <phi> after each move for every cohesion energy density of the +1 g runs
Every number drawn is read from summary.json (moves[].packing) and rings.csv; nothing is computed here
but the normalised difference.
"""
import argparse
import csv
import json
import math
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MOVE_ORDER = ["0", "1", "2a", "2b", "2c", "3", "4", "5", "6", "7", "8"]


def runs_in(study):
    out = {}
    for name in sorted(os.listdir(study)):
        m = re.fullmatch(r"g([+-]?\d+)_k(.+)", name)
        if m and os.path.exists(os.path.join(study, name, "summary.json")):
            out[(int(m.group(1)), float(m.group(2)))] = os.path.join(study, name)
    return out


def by_move(run):
    with open(os.path.join(run, "summary.json")) as f:
        s = json.load(f)
    moves = [m for m in s["moves"] if m.get("packing") and m["name"] != "0"]
    moves.sort(key=lambda m: (m["analysed_at"], MOVE_ORDER.index(m["name"]) if m["name"] in MOVE_ORDER else 99))
    return [m["name"] for m in moves], [m["packing"]["phi_mean"] for m in moves]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study")
    ap.add_argument("--out")
    a = ap.parse_args()
    out = a.out or os.path.join(a.study, "figures")
    os.makedirs(out, exist_ok=True)
    runs = runs_in(a.study)
    if not runs:
        raise SystemExit(f"{a.study}: no g{{G}}_k{{KAPPA}} run directories with a summary.json")
    written = []

    # 1: g-levels at the lowest kappa.
    k0 = min(k for _, k in runs)
    glevels = sorted({g for g, k in runs if k == k0}, reverse=True)
    if glevels:
        fig, (ax, ins) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
        series = {}
        for g in glevels:
            names, phi = by_move(runs[(g, k0)])
            series[g] = dict(zip(names, phi))
            ax.plot(range(len(names)), phi, "o-", label=f"{g:+d} g" if g else "0 g")
            ax.set_xticks(range(len(names)), names)
        ax.set_ylabel(r"$\langle\phi\rangle$ in the printing region [1]")
        ax.set_title(f"kappa = {k0:g} J/m$^3$")
        ax.legend(loc="upper left")
        if 1 in series and 0 in series:
            common = [m for m in series[1] if m in series[0]]
            rel = [(series[1][m] - series[0][m]) / series[0][m] if series[0][m] > 0 else float("nan") for m in common]
            order = [names.index(m) for m in common] if all(m in names for m in common) else range(len(common))
            ins.plot(list(order), rel, "k.-")
            ins.axhline(0, color="0.6", lw=0.8)
            ins.set_ylabel(r"$(\phi_{+1g}-\phi_{0g})/\phi_{0g}$", fontsize=8)
            ins.set_xlabel("after move")
        fig.tight_layout()
        written.append(os.path.join(out, "phi_by_move_g.png"))
        fig.savefig(written[-1], dpi=130)
        plt.close(fig)

    # 2: rings over time, +1 g (or the first run).
    key = (1, k0) if (1, k0) in runs else next(iter(runs))
    rows = list(csv.DictReader(open(os.path.join(runs[key], "rings.csv"))))
    times = sorted({float(r["time[s]"]) for r in rows})
    fig, ax = plt.subplots(figsize=(7, 4.5))
    cmap = plt.get_cmap("viridis")
    for n, t in enumerate(times):
        rr = [r for r in rows if float(r["time[s]"]) == t and int(r["used[-]"]) > 0]
        if not rr:
            continue
        x = [0.5 * (float(r["r_inner[m]"]) + float(r["r_outer[m]"])) * 1e3 for r in rr]
        ax.plot(x, [float(r["phi_mean[1]"]) for r in rr], ".-", color=cmap(n / max(1, len(times) - 1)),
                label=f"{t:.3f} s {rr[0]['after']}" if n % max(1, len(times) // 8) == 0 or rr[0]["after"] else None)
    ax.set_xlabel("ring radius [mm]")
    ax.set_ylabel(r"$\langle\phi\rangle$ per ring of the bottom layer [1]")
    ax.set_title(f"g = {key[0]:+d}, kappa = {key[1]:g} J/m$^3$; colour: time")
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    written.append(os.path.join(out, "rings_over_time.png"))
    fig.savefig(written[-1], dpi=130)
    plt.close(fig)

    # 3: kappa at +1 g.
    kappas = sorted(k for g, k in runs if g == 1)
    if len(kappas) > 1:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for k in kappas:
            names, phi = by_move(runs[(1, k)])
            ax.plot(range(len(names)), phi, "o-", label=f"{k:g} J/m$^3$")
            ax.set_xticks(range(len(names)), names)
        ax.set_xlabel("after move")
        ax.set_ylabel(r"$\langle\phi\rangle$ in the printing region [1]")
        ax.set_title("+1 g, cohesion energy density kappa")
        ax.legend(fontsize=7)
        fig.tight_layout()
        written.append(os.path.join(out, "phi_by_move_kappa.png"))
        fig.savefig(written[-1], dpi=130)
        plt.close(fig)
    for w in written:
        print(w)


if __name__ == "__main__":
    main()
