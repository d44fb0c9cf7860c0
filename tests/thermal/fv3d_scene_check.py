"""End-to-end check of thermal.model = "fv3d" in the build pipeline.

1. cases/paper_ss_fv3d.toml (hot-zone lamp), 3 layers: the energy balance of every
   layer closes to 1e-5 relative (CVODE rtol = atol = 1e-6 on the scene).
2. The same scene with a uniform lamp map of exactly column1d's irradiated area
   (cases/paper_ss_ground.toml: 0.003319 m^2) and adiabatic sides is column1d's problem on every column: the
   peak temperature and every layer's density agree with paper_ss_ground.toml
   (column1d) to 0.01 K / 1e-6 (both integrate to rtol 1e-6 on ~400 K).
3. max_cell_temperature, the 3-D peak: the row mean's under a uniform lamp (1e-6 K); under the hot zones
   above the row mean by more than 1 K and below a column1d column at the zone's site.
4. The shipped fv3d case and the column1d cases of its hypothesis print SS and RS (20 layers) within 0.01.
Usage: fv3d_scene_check.py SINTER SOURCE_DIR WORK_DIR
"""
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

sinter, src, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)


def run(scene, name, *sets, env=None):
    out = work / name
    args = [sinter, "run", str(src / "cases" / scene), "--out", str(out), "-q", "--set", "build.layers=3"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, env=env)
    return json.loads((out / "summary.json").read_text())


ok = True
hot = run("paper_ss_fv3d.toml", "hot")
res = max(abs(l["energy_residual"]) for l in hot["layers"])
print(f"fv3d hot zones: max layer energy residual {res:.3e}, max temperature {hot['max_temperature']:.3f} K")
if not (hot["layers_done"] == 3 and res < 1e-5):
    ok = False
    print("FAIL: energy residual or layer count")

# Every fraction of the lamp's radiation is reported, and they account for all of it: the absorbed
# parts are integrated by the solver, reflection and transmission come from the lamp budget.
lamp = hot["lamp"]
total = sum(lamp[k] for k in ("reflected_fraction", "absorbed_window_fraction", "absorbed_powder_fraction",
                              "transmitted_fraction"))
print(f"fv3d lamp fractions: {lamp}, sum {total:.9f}; linear iterations per Newton "
      f"{hot['solver']['linear_iters_per_newton']:.2f}")
if not (abs(total - 1.0) < 1e-6 and hot["solver"]["linear_iters"] > 0 and min(lamp.values()) >= 0.0):
    ok = False
    print("FAIL: lamp fractions or solver statistics")
# The KSP path reports its Jacobian assemblies and preconditioner setups: every assembly makes a new
# preconditioner, and the solver assembles at most once per Newton iteration (fv3d_solver.cpp, solve()).
sv = hot["solver"]
if not 0 < sv["jacobian_evals"] <= sv["linear_setups"] <= sv["newton_iters"]:
    ok = False
    print(f"FAIL: Jacobian evaluations and preconditioner setups: {sv}")

# The linear solver in use is reported as PETSc has it: the scene's (cg + bjacobi) unless PETSC_OPTIONS
# overrides it.
import os
gm = run("paper_ss_fv3d.toml", "gmres", "build.layers=1", env={**os.environ, "PETSC_OPTIONS": "-ksp_type gmres"})
print(f"fv3d linear solver: {hot['solver']['linear_solver']}; with -ksp_type gmres: {gm['solver']['linear_solver']}")
if not (hot["solver"]["linear_solver"] == "PETSc KSP cg + PC bjacobi" and
        gm["solver"]["linear_solver"] == "PETSc KSP gmres + PC bjacobi"):
    ok = False
    print("FAIL: reported linear solver")

side = math.sqrt(0.003319)  # column1d's calibrated thermal.lamp.irradiated_area (cases/paper_ss_ground.toml)
# The lit square must cover the whole (adiabatic) grid for every column to be column1d's column.
uni = run("paper_ss_fv3d.toml", "uniform", "thermal.lamp.map=uniform", f"thermal.lamp.map_width={side!r}",
          f"thermal.lamp.map_height={side!r}", f"thermal.grid.width={side!r}", f"thermal.grid.depth={side!r}")
col = run("paper_ss_ground.toml", "column1d")
dT = abs(uni["max_temperature"] - col["max_temperature"])
dphi = max(abs(a["density_mean"] - b["density_mean"]) for a, b in zip(uni["layers"], col["layers"]))
print(f"fv3d uniform vs column1d: |dT_max| {dT:.3e} K, max |d density| {dphi:.3e}")
if not (dT < 0.01 and dphi < 1e-6):
    ok = False
    print("FAIL: fv3d under a uniform lamp does not reproduce column1d")

# max_cell_temperature is the hottest powder cell the solver resolved. Under a uniform lamp with adiabatic sides
# the field stays laterally uniform, so it is the row mean (to the solver's rounding). Under the hot zones it lies
# between the row mean and a column1d column at the zone's site under the same map (both maps are the 57.6 mm
# square): the zone's cells lose heat sideways, that column does not. At the default ratio 1.06 the zone adds
# about 3.8 K over the disc mean in layer 1, so 1 K above the row mean is well inside what a zone must show.
zone = run("paper_ss_ground.toml", "zone_site", "thermal.lamp.column_site=hot_zones")
du = max(abs(l["max_cell_temperature"] - l["max_temperature"]) for l in uni["layers"])
gap = min(l["max_cell_temperature"] - l["max_temperature"] for l in hot["layers"])
over = max(l["max_cell_temperature"] - z["max_temperature"] for l, z in zip(hot["layers"], zone["layers"]))
print(f"3-D peak: uniform lamp {du:.2e} K from the row mean; hot zones at least {gap:.2f} K above the row mean, "
      f"at least {-over:.2f} K below the zone's 1-D column")
if not (du < 1e-6 and gap > 1.0 and over < 0.0):
    ok = False
    print("FAIL: max_cell_temperature")

# The shipped fv3d case (hot zones, fitted with fv3d) and the column1d cases of its hypothesis predict the
# paper's SS and RS prints alike: within 0.01 (issue 28's criterion; docs/calibration.md records 2.6e-5).
import tomllib
for kind, column in (("SS", "paper_ss_ground.toml"), ("RS", "paper_rs_ground.toml")):
    deposit = tomllib.loads((src / "cases" / column).read_text())["deposition"]["packing_fraction"]
    f = run("paper_ss_fv3d.toml", f"fv3d_{kind}", "build.layers=20", f"powder.kind=\"{kind}\"",
            f"deposition.packing_fraction={deposit!r}")
    c = run(column, f"column1d_{kind}", "build.layers=20")
    diff = abs(f["density_mean"] - c["density_mean"])
    print(f"{kind}, 20 layers: fv3d {f['density_mean']:.4f}, column1d {c['density_mean']:.4f} (|d| {diff:.1e}); "
          f"hypothesis {f.get('hypothesis', {}).get('class')} / {c.get('hypothesis', {}).get('class')}")
    if not (diff < 0.01 and f["hypothesis"]["class"] == c["hypothesis"]["class"] == "crosslinked_network"):
        ok = False
        print(f"FAIL: the fv3d and column1d cases of one hypothesis differ for {kind}")
sys.exit(0 if ok else 1)
