"""The particle-scale build (docs/column.md) end to end: a two-layer column runs, writes column.h5 (which sinter
xct reads as it is), column.xdmf, column_layers.csv (units in the header) and summary.json's "column", ends
with the platform exactly where its programme puts it, gives bitwise the same spheres twice (the second run
also writing a snapshot after each layer, column_snapshots/ with a temporal XDMF), and killed after a layer and
resumed gives them again. With fv3d the column takes the temperatures of the lateral cell at its
position (hotter under the lamp's hot zone than in a corner). A column whose necks run past the pairwise
law's early stage warns, on the console and in summary.json. Bad input stops with exit 2, naming the key, writing nothing: a column narrower than
the periodic minimum, a layer thinner than a diameter, a fill above 0.35, a sintering interval sampling the
cycle more than 1e7 times; a lamp whose heat takes more than column.max_degraded_fraction of a sphere's solid
(thermal degradation) stops the build with exit 2 naming thermal.lamp.power."""
import os
import subprocess
import time

import h5py
import numpy as np

from common import *  # noqa: F401,F403

checks = 0
scene = os.path.join(CASES, "paper_ss_column.toml")
SMALL = FAST + ["--set", "build.layers=2", "--set", "column.width=0.8e-3"]

outs = []
for k in range(2):
    d = tmpdir(f"column_{k}")
    # The second run also writes a snapshot after each layer, which must not change what it computes.
    r = run("run", scene, "--out", d, "-q", *SMALL, *(["--set", "column.snapshot_every=1"] if k else []))
    checks += 1
    expect(r.returncode == 0, f"column run: rc {r.returncode}: {r.stderr[-800:]}")
    outs.append(d)
d = outs[0]
for f in ("column.h5", "column.xdmf", "column_layers.csv", "summary.json"):
    checks += 1
    expect(os.path.exists(os.path.join(d, f)), f"column run: {f} missing")
s = load_summary(d)
col = s.get("column", {})
checks += 1
expect(len(col.get("layers", [])) == 2 and col["units"]["density_sintered"] == "1", f"summary column: {col}")
checks += 1
expect(abs(col["platform_height"] - 1000e-6) < 1e-12, f"platform at {col.get('platform_height')} m, expected 1000e-6")
header = open(os.path.join(d, "column_layers.csv")).readline()
checks += 1
expect("density_sintered[1]" in header and "compaction_pressure[Pa]" in header, f"column_layers.csv header: {header}")
# Killed after its first layer's checkpoint and resumed: the same spheres, necks and layer records as the
# uninterrupted run (the column is in checkpoint.h5).
k = tmpdir("column_killed")
p = subprocess.Popen([SINTER, "run", scene, "--out", k, "-q", *SMALL], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
ck = os.path.join(k, "checkpoint.h5")
while p.poll() is None:
    try:
        with h5py.File(ck) as f:
            if f.attrs["layers_done"] >= 1:
                break
    except (OSError, KeyError):
        pass
    time.sleep(0.2)
p.kill()
p.wait()
r = run("run", "--resume", k, "-q")
checks += 1
expect(r.returncode == 0, f"resume of a killed column run: rc {r.returncode}: {r.stderr[-600:]}")
outs.append(k)
checks += 1
expect(load_summary(k)["column"]["layers"][-1]["density_sintered"] == col["layers"][-1]["density_sintered"],
       "the resumed column's last layer differs from the uninterrupted run's")
with h5py.File(os.path.join(outs[0], "column.h5")) as a, h5py.File(os.path.join(outs[2], "column.h5")) as b:
    checks += 1
    expect(all(np.array_equal(a[q][:], b[q][:]) for q in ("/x", "/y", "/z", "/neck_radius")),
           "a killed and resumed column run gave other spheres than an uninterrupted one")
with h5py.File(os.path.join(outs[0], "column.h5")) as a, h5py.File(os.path.join(outs[1], "column.h5")) as b:
    checks += 1
    expect(a.attrs["spheres"] == col["particles"] and a["/x"].shape[0] >= col["particles"] and a["/radius"].attrs["units"] in ("m", b"m"),
           f"column.h5: {a['/x'].shape} spheres, summary {col['particles']}")
    checks += 1
    expect(all(np.array_equal(a[k][:], b[k][:]) for k in ("/x", "/y", "/z", "/neck_radius")),
           "two runs of one scene and seed gave different spheres")
snaps = os.path.join(outs[1], "column_snapshots")
checks += 1
expect(sorted(os.listdir(snaps)) == ["layer_0001.h5", "layer_0002.h5"], f"snapshots: {os.listdir(snaps)}")
with h5py.File(os.path.join(snaps, "layer_0002.h5")) as a, h5py.File(os.path.join(outs[1], "column.h5")) as b, \
        h5py.File(os.path.join(snaps, "layer_0001.h5")) as c:
    checks += 1
    expect(all(np.array_equal(a[q][:], b[q][:]) for q in ("/x", "/z", "/radius", "/neck_radius")) and a.attrs["layers"] == 2
           and c.attrs["layers"] == 1 and c.attrs["spheres"] < a.attrs["spheres"],
           "the last layer's snapshot is not the final column, or the first is not the first layer's")
xdmf = open(os.path.join(outs[1], "column_snapshots.xdmf")).read()
checks += 1
expect(xdmf.count("<Time Value=") == 2 and "column_snapshots/layer_0002.h5:/x" in xdmf, "column_snapshots.xdmf")
x = tmpdir("column_xct")
r = run("xct", os.path.join(d, "column.h5"), "--out", x)
checks += 1
expect(r.returncode == 0 and os.path.exists(os.path.join(x, "xct.json")), f"sinter xct column.h5: {r.stderr[-500:]}")

# Bad input: exit 2, the key named, nothing written.
for args, key in ((["--set", "column.width=0.2e-3"], "column.width"),
                  (["--set", "compression.descent=950e-6"], "compression.descent"),
                  (["--set", "column.fill_packing=0.4"], "column.fill_packing"),
                  (["--set", "column.sinter_interval=1e-300"], "column.sinter_interval")):
    o = os.path.join(tmpdir("column_bad"), "out")
    r = run("run", scene, "--out", o, "-q", *SMALL, *args)
    checks += 1
    expect(r.returncode == 2 and key in r.stderr and not os.path.exists(o),
           f"{args}: rc {r.returncode}, wrote {os.path.exists(o)}: {r.stderr[-400:]}")

# fv3d: the column samples the lateral cell at its position. Under the hot_zones lamp (zone 1 at the centre,
# set to 1.5x the background, a strong zone for a clear contrast) a column at the centre runs hotter than one in the corner cell, where a column that
# took the lateral mean (or ignored its position) would see the same temperatures in both.
# The case's lamp coupling (irradiated_area) is column1d's; fv3d takes the lamp's map instead.
fv3d_scene = os.path.join(tmpdir("column_fv3d_scene"), "column_fv3d.toml")
with open(fv3d_scene, "w") as f:
    f.write("".join(l for l in open(scene) if not l.startswith("irradiated_area")).replace(
        'materials = "materials.toml"', f'materials = "{os.path.join(CASES, "materials.toml")}"'))
FV3D = ["--set", "thermal.model=fv3d", "--set", "thermal.grid.nx=5", "--set", "thermal.grid.ny=5",
        "--set", "thermal.lamp.map=hot_zones", "--set", "thermal.lamp.peak_ratio=1.5", "--set", "build.layers=1", "--set", "column.width=0.8e-3",
        "--set", "column.settle_time=0.005", "--set", "column.relax_time=0.001", *FAST]
hottest = {}
for name, (px, py) in (("centre", (0.0, 0.0)), ("corner", (-0.028, -0.028))):
    o = tmpdir(f"column_fv3d_{name}")
    r = run("run", fv3d_scene, "--out", o, "-q", *FV3D, "--set", f"column.position_x={px}", "--set",
            f"column.position_y={py}", mpi=True)
    checks += 1
    expect(r.returncode == 0, f"fv3d column at the {name}: rc {r.returncode}: {r.stderr[-600:]}")
    if r.returncode == 0:
        hottest[name] = load_summary(o)["column"]["layers"][0]["max_temperature"]
checks += 1
expect(len(hottest) == 2 and hottest["centre"] > hottest["corner"] + 1.0,
       f"fv3d: the column's hottest sphere at the centre and in the corner: {hottest} K")
o = os.path.join(tmpdir("column_fv3d_outside"), "out")
r = run("run", fv3d_scene, "--out", o, "-q", *FV3D, "--set", "column.position_x=0.05", mpi=True)
checks += 1
expect(r.returncode == 2 and "column.position_x" in r.stderr and not os.path.exists(o),
       f"a column outside the fv3d grid: rc {r.returncode}: {r.stderr[-400:]}")

# Past the pairwise law's early stage the column says so: the textbook melt held a minute at 200 C (tau ~ 4)
# coalesces the oven's layer (its band's density passes 1); the network-limit runs above stay in range.
o = tmpdir("column_late")
r = run("run", os.path.join(CASES, "oven_column.toml"), "--out", o, "-q", "--set", "column.network_strain_limit=0",
        "--set", "column.width=0.4e-3", "--set", "thermal.hold_time=60", "--set", "thermal.cooling_time=1",
        "--set", "column.settle_time=0.01", "--set", "column.relax_time=0.001")
checks += 1
late = load_summary(o)["column"] if r.returncode == 0 else {}
expect(r.returncode == 0 and "past the pairwise law's early stage" in r.stderr and "warning" in late
       and late["layers"][0]["late_neck_fraction"] > 0.5, f"textbook oven: rc {r.returncode}: {r.stderr[-600:]}")
checks += 1
expect("warning" not in col, f"a network-limit column warned: {col.get('warning')}")

o = tmpdir("column_hot")
r = run("run", scene, "--out", o, "-q", *SMALL, "--set", "thermal.lamp.power=1e5")
checks += 1
expect(r.returncode == 2 and "thermal.lamp.power" in r.stderr and "thermal degradation" in r.stderr
       and not os.path.exists(os.path.join(o, "summary.json")), f"lamp 1e5 W: rc {r.returncode}: {r.stderr[-600:]}")
finish("cli.column", checks)
