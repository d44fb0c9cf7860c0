#!/usr/bin/env python3
"""Prints the cohesion peer's table from bench/cohesion_peer/run.sh's output folder.
Usage: table.py OUT KAPPA [KAPPA ...] [--gold FILE]
--gold writes LIGGGHTS' packing per kappa (and ours, for the record) to FILE, the figure that
tests/peer/cohesion_settle.py asserts our packing against.
Per kappa: bulk packing fraction of sinter and LIGGGHTS (bench/settling/packing.py, the same measure for
both), their difference against the 0.01 target, the kinetic energy at the end (translational +
rotational, J) and the wall time of each run."""
import json
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "settling"))
from packing import load, packing  # noqa: E402


def wall(path):
    t0, t1 = map(float, open(path).read().split())
    return t1 - t0


def liggghts_energy(log):
    """Last thermo row of the log: step atoms ke c_rke cpu."""
    rows = [l.split() for l in open(log) if re.match(r"^\s*\d+\s+\d+\s+\S+\s+\S+\s+\S+\s*$", l)]
    return float(rows[-1][2]) + float(rows[-1][3])


args = sys.argv[1:]
gold = None
if "--gold" in args:
    k = args.index("--gold")
    gold = args[k + 1]
    del args[k:k + 2]
out, kappas = args[0], args[1:]
record = {}
print(f"{'kappa [J/m^3]':>14} {'phi sinter':>11} {'phi LIGGGHTS':>13} {'diff':>8} {'|diff|<=0.01':>12} "
      f"{'KE sinter [J]':>14} {'KE LIGGGHTS [J]':>16} {'wall sinter [s]':>16} {'wall LIGGGHTS [s]':>18}")
worst = 0.0
for k in kappas:
    ours, _ = packing(*load(f"{out}/ours_{k}/particles_final.csv"))
    lig, _ = packing(*load(f"{out}/lig_{k}/final.dump"))
    s = json.load(open(f"{out}/ours_{k}/summary.json"))
    ke = s["kinetic_translational"] + s["kinetic_rotational"]
    ke_lig = liggghts_energy(f"{out}/lig_{k}/log.liggghts")
    worst = max(worst, abs(ours - lig))
    record[k] = {"liggghts": lig, "sinter": ours}
    print(f"{k:>14} {ours:11.4f} {lig:13.4f} {ours - lig:+8.4f} {'yes' if abs(ours - lig) <= 0.01 else 'NO':>12} "
          f"{ke:14.3e} {ke_lig:16.3e} {wall(f'{out}/ours_{k}.time'):16.1f} {wall(f'{out}/lig_{k}.time'):18.1f}")
print(f"largest |difference| {worst:.4f} (target 0.01)")
if gold:
    import datetime
    doc = {"what": "Bulk packing fraction (bench/settling/packing.py) of 5,000 spheres settled in a closed box, "
                   "hertz + history + epsd2 + sjkr at each code's defaults (bench/cohesion_peer/run.sh)",
           "scene": "bench/cohesion_peer/scene.toml", "recorded": datetime.date.today().isoformat(),
           "units": {"kappa": "J/m^3", "packing": "1"}, "tolerance": 0.01,
           "packing": {k: v for k, v in record.items()}}
    tmp = gold + ".tmp"
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    os.replace(tmp, gold)
    print(f"{gold}: written")
