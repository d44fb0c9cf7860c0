#!/usr/bin/env python3
"""The deposition peer's comparison: our `sinter dem` branch and the LIGGGHTS run, after every move.

  compare.py SINTER OURS LIG [--label TEXT] [--diameter D] [--gap H] [--final]     (/usr/bin/python3: needs h5py)

OURS is our branch's run directory (run with --set granular.snapshot_interval=0.001, so that every output
step has a snapshot); LIG the LIGGGHTS working directory (post/after_<move>.txt and post/snap_*.txt,
schedule.json from make_inputs.py). Both are read at the same steps: the analysis step of every move (the
first output step after its end, where `sinter dem` analyses). Per move and engine: the sphere centres in the
printing region (r < 30 mm, z < 10 mm), under the platform (r < 32.5 mm, z < 20.5 mm), and <phi> over the
kept cells from `sinter analyze` on a CSV of that state, with the container, region, rings, platform and
cell rules of the scene's [granular.analysis] (checked first against OURS' own summary.json records). Then the
mean radial and tangential velocity under the platform from the end of the screw's turn (move 5) on, as
bench/deposition/spin_out.py prints them (when the runs reach the end of move 6). D (default 0.006 m, the
CI scene's) sets the analysis' region in diameters; H (default 0.0205 m, the CI scene's rise) the height of
"under the platform". --final compares the runs' last states instead (OURS' checkpoint.h5 and its last
packing record, LIG's post/end.txt), for a branch run without per-step snapshots; their steps may differ by one.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

D = 0.006
R_CONT, R_PLAT, R_REG, H_REG, GAP = 0.06, 0.0325, 0.030, 0.010, 0.0205


def ours_snapshots(run):
    """step -> snapshot path, from the snapshots' times."""
    dt = json.load(open(os.path.join(run, "summary.json")))["dt"]
    out = {}
    for f in glob.glob(os.path.join(run, "snapshots", "particles_*.h5")):
        with h5py.File(f, "r") as h:
            out[round(float(h.attrs["time"]) / dt)] = f
    return out


def read_ours(path, group="/"):
    with h5py.File(path, "r") as h:
        return {k: h[group][k][:] for k in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius", "type")}


def read_lig(path):
    with open(path) as f:
        lines = f.readlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    a = np.loadtxt(lines[k + 1:], ndmin=2)
    c = {name: a[:, i] for i, name in enumerate(cols)}
    return {"x": c["x"], "y": c["y"], "z": c["z"], "vx": c["vx"], "vy": c["vy"], "vz": c["vz"], "wx": c["omegax"],
            "wy": c["omegay"], "wz": c["omegaz"], "radius": c["radius"], "type": c["type"].astype(int)}


def counts(p):
    r = np.hypot(p["x"], p["y"])
    region = (r < R_REG) & (p["z"] < H_REG)
    under = (r < R_PLAT) & (p["z"] < GAP)
    rs = np.where(r > 0, r, 1.0)
    vr = (p["x"] * p["vx"] + p["y"] * p["vy"]) / rs
    vt = (p["x"] * p["vy"] - p["y"] * p["vx"]) / rs
    m = lambda q: float(q[under].mean()) if under.any() else float("nan")  # noqa: E731
    return int(region.sum()), int(under.sum()), m(vr), m(vt)


def analyze(sinter, p, platform_z, tmp):
    """<phi>, kept cells, centres in the region (sinter analyze, as sinter dem's analysis)."""
    csv = os.path.join(tmp, "p.csv")
    with open(csv, "w") as f:
        f.write("x[m],y[m],z[m],vx[m/s],vy[m/s],vz[m/s],wx[rad/s],wy[rad/s],wz[rad/s],radius[m],type[-]\n")
        for i in range(len(p["x"])):
            f.write(",".join(repr(float(p[k][i])) for k in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius"))
                    + f",{int(p['type'][i])}\n")
    top = float(np.max(p["z"] + p["radius"])) + 1e-9  # as sinter dem: the box's top from the particles
    out = os.path.join(tmp, "an")
    cmd = [sinter, "analyze", csv, "--out", out, "--diameter", repr(D), "--box", f"{-R_CONT!r},{R_CONT!r},{-R_CONT!r},{R_CONT!r},0.0,{top!r}",
           "--center", "0,0", "--cylinder", repr(R_CONT), "--bottom", "0", "--region-radius", repr(R_REG / D),
           "--region-height", repr(H_REG / D), "--ring-width", repr(0.004 / D), "--ring-max", repr(0.040 / D),
           "--keep-layer-cells", "--max-reach", "3", "--platform", f"{R_PLAT!r},{platform_z!r}"]
    subprocess.run(["nice", "-n", "19", *cmd], check=True, stdout=subprocess.DEVNULL)
    j = json.load(open(os.path.join(out, "analysis.json")))["region"]
    return j["phi_mean"], j["used"], j["particles"], j["solid_fraction"]


def compare_final(a):
    sched = json.load(open(os.path.join(a.lig, "schedule.json")))
    rec = json.load(open(os.path.join(a.ours, "summary.json")))["packing_analysis"]["records"][-1]
    ck = os.path.join(a.ours, "checkpoint.h5")
    with h5py.File(ck, "r") as h:
        step = int(h.attrs["steps"])
    if abs(step - sched["end_step"]) > 1 or abs(rec["step"] - step) > 1:
        sys.exit(f"ours ends at step {step} (last record {rec['step']}), the deck at {sched['end_step']}: not one state")
    po, pl = read_ours(ck, "particles"), read_lig(os.path.join(a.lig, "post", "end.txt"))
    with tempfile.TemporaryDirectory() as tmp:
        o, l = analyze(a.sinter, po, rec["platform_z"], tmp), analyze(a.sinter, pl, rec["platform_z"], tmp)
    co, cl = counts(po), counts(pl)
    t = lambda phi: "-" if phi[1] == 0 else f"{phi[0]:.3f}"  # noqa: E731
    print(f"{a.label}last state (ours step {step}, LIGGGHTS step {sched['end_step']}; region r < {R_REG * 1e3:g} mm, "
          f"z < {H_REG * 1e3:g} mm; under the platform r < {R_PLAT * 1e3:g} mm, z < {GAP * 1e3:g} mm)")
    print("| engine | region | under | <phi> | cells | sf |")
    print("|---|---|---|---|---|---|")
    for name, c, phi in (("ours", co, o), ("LIGGGHTS", cl, l)):
        print(f"| {name} | {c[0]} | {c[1]} | {t(phi)} | {phi[1]} | {phi[3]:.3f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sinter")
    ap.add_argument("ours")
    ap.add_argument("lig")
    ap.add_argument("--label", default="")
    ap.add_argument("--diameter", type=float, default=D)
    ap.add_argument("--gap", type=float, default=GAP)
    ap.add_argument("--final", action="store_true")
    a = ap.parse_args()
    globals().update(D=a.diameter, GAP=a.gap)
    if a.final:
        return compare_final(a)
    sched = json.load(open(os.path.join(a.lig, "schedule.json")))
    summ = json.load(open(os.path.join(a.ours, "summary.json")))
    records = {r["step"]: r for r in summ["packing_analysis"]["records"]}
    moves = {m["name"]: m for m in summ["moves"]}
    snaps = ours_snapshots(a.ours)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, step in sched["analysis_steps"].items():
            if moves[name].get("steps_at_end") != step:
                sys.exit(f"move {name}: ours analysed at step {moves[name].get('steps_at_end')}, the deck dumps at {step}")
            rec = records[step]
            pz = rec["platform_z"]
            po = read_ours(snaps[step])
            o_phi = analyze(a.sinter, po, pz, tmp)
            g = rec["region"]
            if abs(o_phi[0] - g["phi_mean"]) > 1e-9 or o_phi[1] != g["used"] or o_phi[2] != g["particles"]:
                sys.exit(f"move {name}: sinter analyze gives {o_phi} on our snapshot, summary.json {g}: not the same analysis")
            pl = read_lig(os.path.join(a.lig, "post", f"after_{name}.txt"))
            rows.append((name, step, pz, counts(po), o_phi, counts(pl), analyze(a.sinter, pl, pz, tmp)))
    t = lambda phi: "-" if phi[1] == 0 else f"{phi[0]:.3f}"  # noqa: E731
    print(f"{a.label}after each move (both at the step where sinter dem analyses it; region r < 30 mm, z < 10 mm; "
          f"under the platform r < 32.5 mm, z < {GAP * 1e3:g} mm; <phi> over the kept Voronoi cells, sinter analyze)")
    print("| move | step | ours: region | under | <phi> | cells | sf | LIGGGHTS: region | under | <phi> | cells | sf |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, step, pz, co, po, cl, pl in rows:
        print(f"| {name} | {step} | {co[0]} | {co[1]} | {t(po)} | {po[1]} | {po[3]:.3f} | {cl[0]} | {cl[1]} | {t(pl)} | {pl[1]} | {pl[3]:.3f} |")
    # the spin-out after the screw: every LIGGGHTS snapshot from the end of move 5 to the end of move 6
    if not {"5", "6"} <= set(sched["analysis_steps"]):
        return
    s5, s6 = sched["analysis_steps"]["5"], sched["analysis_steps"]["6"]
    lig = {int(os.path.basename(f)[5:-4]): f for f in glob.glob(os.path.join(a.lig, "post", "snap_*.txt"))}
    steps = [s5] + sorted(s for s in lig if s5 < s <= s6)[1::2]  # every 10 ms
    print()
    print(f"{a.label}spheres under the platform after the screw stops (move 5 ends at t = {sched['windows']['5'][1]:.6f} s): "
          "count, mean radial v_r and tangential v_t (m/s)")
    print("| t (s) | ours: region | under | v_r | v_t | LIGGGHTS: region | under | v_r | v_t |")
    print("|---|---|---|---|---|---|---|---|---|")
    for s in steps:
        pl = read_lig(os.path.join(a.lig, "post", "after_5.txt")) if s == s5 else read_lig(lig[s])
        po = read_ours(snaps[s])
        co, cl = counts(po), counts(pl)
        print(f"| {s * sched['dt']:.4f} | {co[0]} | {co[1]} | {co[2]:+.3f} | {co[3]:+.3f} | {cl[0]} | {cl[1]} | {cl[2]:+.3f} | {cl[3]:+.3f} |")


if __name__ == "__main__":
    main()
