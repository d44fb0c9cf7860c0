#!/usr/bin/env python3
"""The paper's protocol for the g-levels: one bed settled under +1 g, then every g-level from it.

  python3 bench/deposition/g_levels.py SCENE OUT [--g +1,0,-1] [--kappa K] [--threads N] [--bed DIR]
                                       [--sinter BIN] [--set key=value ...]

SCENE is a deposition scene (cases/deposition_*.toml) whose gravity changes once, at T (its
`granular.gravity.z_changes`). The bed is SCENE run under +1 g to just before T (OUT/bed, or --bed DIR, an
existing run of SCENE that ended before T or has a checkpoint before it; OUT/bed_kKAPPA for a KAPPA other
than 1e-4); each g-level G is then
`sinter dem SCENE --from BED` with the change at T set to G (OUT/g{G}_k{K}, the names
scripts/plot_deposition.py reads). A branch that changes gravity after its start ends bitwise where SCENE
run straight through with that g-level does (cli.branch), so this costs one fill instead of one per
g-level: at full scale 1.96 h of 6.7 h per run on 2 threads (docs/deposition.md, "Cost").

Runs that finished are kept; a killed one is resumed: run the command again. KAPPA (J/m^3, PS-PS cohesion)
acts from t = 0 in the bed too, so each KAPPA has its own bed. Prints <phi> in the printing region after
each move per g-level and the paper's normalised difference R = (+1 g - 0 g) / 0 g.
"""
import argparse
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def gravity_change_time(scene):
    m = re.search(r"^z_changes = \[\[([0-9.eE+-]+),", open(scene).read(), re.M)
    if not m:
        sys.exit(f"{scene}: no granular.gravity.z_changes = [[T, G]]: the scene does not set its g-level at a time")
    return float(m.group(1))


def scene_dt(scene):
    m = re.search(r"^dt = ([0-9.eE+-]+)", open(scene).read(), re.M)
    if not m:
        sys.exit(f"{scene}: no granular dt")
    return float(m.group(1))


def run_or_resume(sinter, out, args, log):
    """sinter dem ARGS -o OUT, or --resume OUT when OUT holds a killed run; nothing when it is complete."""
    if os.path.exists(os.path.join(out, "summary.json")):
        print(f"{out}: complete, kept")
        return
    cmd = [sinter, "dem", "--resume", out] if os.path.exists(os.path.join(out, "checkpoint.h5")) else [sinter, "dem", *args, "-o", out]
    print(" ".join(cmd), flush=True)
    with open(log, "a") as f:
        p = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if p.returncode != 0:
        sys.exit(f"{out}: sinter exited {p.returncode}; see {log}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--g", default="+1,0,-1", help="g-levels, in units of the scene's gravity (default +1,0,-1)")
    ap.add_argument("--kappa", default="1e-4", help="PS-PS cohesion energy density, J/m^3 (default 1e-4)")
    ap.add_argument("--threads", type=int, default=0, help="granular.threads of every run (default: the scene's)")
    ap.add_argument("--bed", help="an existing run of SCENE to branch from (default OUT/bed, run here)")
    ap.add_argument("--sinter", default=os.path.join(ROOT, "build", "sinter"))
    ap.add_argument("--set", action="append", default=[], help="a scene override for the bed and every branch")
    a = ap.parse_args()
    t_g, dt = gravity_change_time(a.scene), scene_dt(a.scene)
    levels = [float(g) for g in a.g.split(",")]
    os.makedirs(a.out, exist_ok=True)
    common = [f"granular.pairs.PS_PS.cohesion_energy_density={a.kappa}", *a.set]
    if a.threads:
        common.append(f"granular.threads={a.threads}")
    sets = [x for kv in common for x in ("--set", kv)]
    # cohesion acts from t = 0, so a KAPPA other than the default has its own bed
    bed = a.bed or os.path.join(a.out, "bed" if a.kappa == "1e-4" else f"bed_k{a.kappa}")
    if not a.bed:  # ends 10 steps before T, so that every branch makes the change itself, as straight through
        run_or_resume(a.sinter, bed, [a.scene, "-q", *sets, "--set", f"granular.time={t_g - 10 * dt!r}"],
                      bed + ".log")
    runs = {}
    for g in levels:
        name = f"g{g:+g}_k{a.kappa}".replace("+0_", "0_").replace("-0_", "0_")
        out = os.path.join(a.out, name)
        run_or_resume(a.sinter, out, [a.scene, "-q", "--from", bed, *sets, "--set",
                                      f"granular.gravity.z_changes=[[{t_g!r}, {-9.81 * g!r}]]"],
                      os.path.join(a.out, name + ".log"))
        with open(os.path.join(out, "summary.json")) as f:
            runs[g] = {m["name"]: m.get("packing") for m in json.load(f)["moves"]}
    moves = [m for m in next(iter(runs.values())) if m != "0"]
    label = lambda g: "0" if g == 0 else f"{g:+g}"  # noqa: E731
    print("| after move | " + " | ".join(f"{label(g)} g: <phi> (kept cells)" for g in levels) +
          (" | R = (+1 g - 0 g) / 0 g |" if 1.0 in runs and 0.0 in runs else " |"))
    print("|---" * (len(levels) + 1 + (1.0 in runs and 0.0 in runs)) + "|")
    for m in moves:
        cells = []
        for g in levels:
            p = runs[g].get(m)
            cells.append("-" if not p else f"{p['phi_mean']:.3f} ({p['used']})")
        row = f"| {m} | " + " | ".join(cells)
        if 1.0 in runs and 0.0 in runs:
            p1, p0 = runs[1.0].get(m), runs[0.0].get(m)
            row += " | " + (f"{(p1['phi_mean'] - p0['phi_mean']) / p0['phi_mean']:+.3f}"
                            if p1 and p0 and p0["phi_mean"] > 0 else "-")
        print(row + " |")


if __name__ == "__main__":
    main()
