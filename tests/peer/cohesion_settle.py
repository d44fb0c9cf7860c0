#!/usr/bin/env python3
"""Our 5,000-sphere cohesive settle against LIGGGHTS 3.8.0's recorded figure (tests/gold/cohesion_liggghts.json,
written by bench/cohesion_peer/run.sh): the bulk packing at kappa KAPPA (J/m^3) must be LIGGGHTS' within the
file's tolerance (0.01, the target of the peer comparison). Both codes run hertz + history + epsd2 + sjkr at their
defaults: the friction caps leave the cohesive pull out (LIGGGHTS' tangential_reduce off).

  cohesion_settle.py SINTER SOURCE OUT [KAPPA]      (KAPPA default 1e5)"""
import json
import os
import subprocess
import sys

sinter, source, out = sys.argv[1:4]
kappa = sys.argv[4] if len(sys.argv) > 4 else "1e5"
sys.path.insert(0, os.path.join(source, "bench", "settling"))
from packing import load, packing  # noqa: E402

gold = json.load(open(os.path.join(source, "tests", "gold", "cohesion_liggghts.json")))
ref = gold["packing"][kappa]["liggghts"]
tol = gold["tolerance"]
p = subprocess.run([sinter, "dem", os.path.join(source, "bench", "cohesion_peer", "scene.toml"), "--out", out, "-q",
                    "--set", f"granular.pairs.PS_PS.cohesion_energy_density={kappa}"], capture_output=True, text=True)
if p.returncode != 0:
    print(f"FAIL: sinter dem exited {p.returncode}: {p.stderr}")
    sys.exit(1)
phi, top = packing(*load(os.path.join(out, "particles_final.csv")))
ok = abs(phi - ref) <= tol
print(f"{'ok  ' if ok else 'FAIL'} kappa {kappa} J/m^3: bulk packing {phi:.4f} (bed top {top * 1e3:.2f} mm), "
      f"LIGGGHTS 3.8.0 {ref:.4f} (recorded {gold['recorded']}), |difference| {abs(phi - ref):.4f} <= {tol}")
sys.exit(0 if ok else 1)
