#!/usr/bin/env python3
"""Cost of the full-scale deposition (cases/deposition_full.toml, 76,000 spheres, dt = 5e-7 s), projected
from measured runs, since one full run takes days on this machine.

  python3 bench/deposition/project_full.py RUN [RUN ...] [--probe FULL_PROBE_DIR]

Each RUN is a finished `sinter dem` output of a reduced deposition scene (cases/deposition_d4.toml,
deposition_d6short.toml). From its move-end records (summary.json: steps_at_end, wall_seconds_at_end) it
measures the wall time per particle-step of every phase, c = dt_wall / (steps x particles), and projects
the full case's phase as c x its steps x 76,000. Two reduced runs that project the same give confidence
that the cost per particle-step does not depend on the resolution; --probe adds the measured throughput
of the full case itself over its first steps (a short `sinter dem cases/deposition_full.toml
--set granular.time=...` run) against the same phase of the reduced runs.
"""
import argparse
import json
import os

FULL_PARTICLES = 76000
FULL_DT = 5e-7
# The full case's phases, in simulated seconds (the paper's schedule; fill = free fall + closing cap + settle).
PAPER_PHASE = {"1": 0.1, "2a+2b": 0.1, "3": 0.1, "4": 0.1, "5": 0.1, "6": 0.2, "7": 0.2, "8": 0.1}


def segments(run):
    s = json.load(open(os.path.join(run, "summary.json")))
    recs = [r for r in s["packing_analysis"]["records"] if r["after"] and r["after"] != "end"]
    out, prev = [], {"step": 0, "wall_seconds": 0.0, "time": 0.0}
    for r in recs:
        out.append((r["after"], r["time"] - prev["time"], r["step"] - prev["step"], r["wall_seconds"] - prev["wall_seconds"]))
        prev = r
    return s, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--probe")
    a = ap.parse_args()
    table = {}
    for run in a.runs:
        s, segs = segments(run)
        n = s["particles"]
        print(f"{run}: {n} spheres, dt {s['dt']:g} s, {s['steps']} steps, {s['wall_seconds']:.1f} s wall")
        print(f"  {'phase':>8} {'sim s':>7} {'steps':>8} {'wall s':>8} {'us/particle-step':>17} {'full case, projected':>22}")
        for name, sim, steps, wall in segs:
            c = wall / (steps * n) if steps else float("nan")
            phase = "fill+0" if name == "0" else name
            full_steps = PAPER_PHASE.get(name, sim) / FULL_DT
            proj = c * full_steps * FULL_PARTICLES
            table.setdefault(phase, []).append(proj)
            print(f"  {phase:>8} {sim:7.3f} {steps:8d} {wall:8.1f} {c * 1e6:17.3f} {proj / 3600:19.1f} h")
    total = {k: sorted(v)[len(v) // 2] for k, v in table.items() if k != "fill+0"}
    print(f"full case, moves 1-8 (1.0 s simulated = {1.0 / FULL_DT:.0f} steps x {FULL_PARTICLES}): "
          f"{sum(total.values()) / 3600:.1f} h projected (median over runs per phase)")
    if a.probe:
        s = json.load(open(os.path.join(a.probe, "summary.json")))
        print(f"probe of the full case: {s['particles']} spheres, {s['steps']} steps, "
              f"{s['particle_steps_per_second']:.3g} particle-steps/s = {1e6 / s['particle_steps_per_second']:.3f} "
              f"us/particle-step (fill phase, free fall)")


if __name__ == "__main__":
    main()
