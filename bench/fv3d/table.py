"""Speed/accuracy table of the heat solvers on 12 layers of cases/paper_ss_fv3d.toml.

Each case is a `sinter run` with --set overrides; the error in the peak (row-mean)
temperature and in the sintered depth of layers 10-12 (the first that sinter) is taken against the finest
fv3d run. Usage: table.py SINTER SCENE OUTDIR
"""
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

sinter, scene, outdir = sys.argv[1], sys.argv[2], Path(sys.argv[3])
outdir.mkdir(parents=True, exist_ok=True)
base = ["build.layers=12"]
shown = slice(9, 12)  # layers 10-12
cases = [
    # name, overrides
    ("fv3d 3x3, 10 cells/layer, window 24", ["thermal.grid.nx=3", "thermal.grid.ny=3"]),
    ("fv3d 5x5, 10 cells/layer, window 24 (scene)", []),
    ("fv3d 9x9, 10 cells/layer, window 24", ["thermal.grid.nx=9", "thermal.grid.ny=9"]),
    ("fv3d 5x5, 5 cells/layer, window 12", ["build.cells_per_layer=5", "apparatus.window.cells=12"]),
    ("fv3d 5x5, 20 cells/layer, window 48", ["build.cells_per_layer=20", "apparatus.window.cells=48",
                                              "apparatus.window.grading=1.1"]),
    ("fv3d 5x5, rtol 1e-4", ["thermal.rtol=1e-4", "thermal.atol=1e-4"]),
    ("fv3d 5x5, rtol 1e-8", ["thermal.rtol=1e-8", "thermal.atol=1e-8"]),
    ("fv3d 5x5, uniform lamp", ["thermal.lamp.map=uniform"]),
    ("column1d (paper_ss_ground.toml, uniform mean irradiance)", ["SCENE=paper_ss_ground.toml"]),
]
finest = ("fv3d 17x17, 20 cells/layer, window 48, rtol 1e-8",
          ["thermal.grid.nx=17", "thermal.grid.ny=17", "build.cells_per_layer=20", "apparatus.window.cells=48",
           "apparatus.window.grading=1.1", "thermal.rtol=1e-8", "thermal.atol=1e-8"])


def run(name, sets):
    d = outdir / name.replace(" ", "_").replace(",", "").replace("(", "").replace(")", "").replace("/", "_")
    shutil.rmtree(d, ignore_errors=True)
    path = scene
    args = []
    for s in base + sets:
        if s.startswith("SCENE="):  # another scene file beside the fv3d one (column1d has no grid/map keys)
            path = str(Path(scene).parent / s[len("SCENE="):])
            continue
        args += ["--set", s]
    args = [sinter, "run", path, "--out", str(d), "-q"] + args
    t0 = time.perf_counter()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    s = json.loads((d / "summary.json").read_text())
    return {"wall": wall, "steps": s["solver"]["steps"], "peak": s["max_temperature"],
            "depth": [l["sintered_depth"] for l in s["layers"]][shown], "density": s["density_mean"]}


ref = run(*finest)
print(f"reference: {finest[0]}: wall {ref['wall']:.1f} s, peak {ref['peak']:.2f} K, "
      f"sintered depth {', '.join(f'{x*1e6:.0f}' for x in ref['depth'])} um")
print()
print("| case | wall | CVODE steps | peak T (row mean) | error | sintered depth, layers 10-12 | max error |")
print("|---|---|---|---|---|---|---|")
for name, sets in cases:
    try:
        r = run(name, sets)
    except subprocess.CalledProcessError as e:
        print(f"| {name} | failed ({e.returncode}) | | | | | |")
        continue
    derr = max(abs(a - b) for a, b in zip(r["depth"], ref["depth"]))
    print(f"| {name} | {r['wall']:.2f} s | {r['steps']} | {r['peak']:.2f} K | {r['peak'] - ref['peak']:+.2f} K | "
          f"{', '.join(f'{x*1e6:.0f}' for x in r['depth'])} um | {derr*1e6:.0f} um |")
