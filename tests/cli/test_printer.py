"""The printer's reduced deposition (cases/printer_reduced.toml): the four mesh parts and the schedule run
without blow-up, the closed-loop shake ends on its coverage condition before its cap, the move after it
starts then, every part's force and axial torque are in timeseries.csv, and the resting bed's weight is
carried by the bottom disc mesh."""
import csv
import os

from common import *  # noqa: F401,F403

d = tmpdir("printer")
out = os.path.join(d, "run")
checks = 0
p = run("dem", os.path.join(CASES, "printer_reduced.toml"), "--out", out, "-q",
        "--set", "granular.moves.6.threshold=0.12", check=0)
checks += 1
s = load_summary(out)
moves = {m["name"]: m for m in s["moves"]}
checks += 1
expect(set(moves) == {"1", "2a", "2b", "2c", "3", "4", "5", "6", "7", "8"}, f"moves: {list(moves)}")
m6, m7, m8 = moves["6"], moves["7"], moves["8"]
checks += 1
expect(m6["ended_by"].startswith("coverage") and m6["last_measured"] >= 0.12, f"move 6: {m6}")
checks += 1
expect(m6["end"] < m6["start"] + 0.05 - 1e-9, f"move 6 did not end before its cap: {m6}")
checks += 1
expect(abs(m7["start"] - m6["end"]) < 1e-12 and abs(m8["start"] - m7["end"]) < 1e-12 and
       m8["ended_by"] == "duration", f"moves 7, 8: {m7} {m8}")
checks += 1
expect(all(m["ended_by"] != "still running" for m in moves.values()), "a move did not finish")
checks += 1
expect(moves["2a"]["start"] == moves["2b"]["start"] == moves["2c"]["start"] == moves["1"]["end"],
       "2a, 2b and 2c run together after 1")
checks += 1
expect(s["max_overlap"] < 0.2e-3, f"max overlap {s['max_overlap']}")
with open(os.path.join(out, "timeseries.csv")) as f:
    rows = list(csv.DictReader(f))
checks += 1
for part in ("inner", "disc", "tube", "bottom"):
    expect(f"{part}_torque_axis[N m]" in rows[0] and f"{part}_fz[N]" in rows[0], f"no load columns for {part}")
# The powder ends spread over the bottom disc, which carries its weight (300 spheres of 2 mm PS:
# 300 x 4.40e-6 kg x 9.81 m/s^2 = 0.01294 N). The monolayer still bounces a little (kinetic energy ~1e-6 J), so
# the instantaneous load scatters; averaged over the last 0.06 s (30 samples) it is the weight within 10 %.
weight = 300 * 1050.0 * 4.0 / 3.0 * 3.141592653589793 * 1e-9 * 9.81
resting = [float(r["bottom_fz[N]"]) for r in rows if 0.14 < float(r["time[s]"]) <= 0.2]
checks += 1
expect(len(resting) > 20 and abs(-sum(resting) / len(resting) / weight - 1.0) < 0.10,
       f"bottom disc load before the shake: {sum(resting) / max(1, len(resting))} N, weight {weight} N")
# Ramps: a ramped compression (move 8: 0.05 m/s down for 0.01 s, 2 ms up and 3 ms down) travels
# v (D - (up + down)/2) = 0.05 (0.01 - 0.0025) = 0.375 mm instead of 0.5 mm: the platform ends 0.125 mm
# higher than without the ramps (the timeseries' part offsets; their other moves are the same).
# A ramp on a shake, or longer than its move, is refused naming the file, its line and the key.
base = open(os.path.join(CASES, "printer_reduced.toml")).read()
ramped = base.replace('velocity_z = -0.05\nafter = "7"\nduration = 0.01',
                      'velocity_z = -0.05\nafter = "7"\nduration = 0.01\nramp_up = 0.002\nramp_down = 0.003')
expect(ramped != base, "printer_reduced.toml's move 8 changed: update the ramp check")
ramped_path = os.path.join(d, "ramped.toml")
with open(ramped_path, "w") as f:
    f.write(ramped)
run("dem", ramped_path, "--out", os.path.join(d, "ramped"), "-q", "--set", "granular.moves.6.threshold=0.12", check=0)
with open(os.path.join(d, "ramped", "timeseries.csv")) as f:
    ramped_end = list(csv.DictReader(f))[-1]
checks += 1
rise = float(ramped_end["inner_offset_z[m]"]) - float(rows[-1]["inner_offset_z[m]"])
expect(abs(rise - 1.25e-4) < 1e-12 and float(ramped_end["inner_offset_z[m]"]) != 0.0,
       f"the ramped compression ends {rise} m higher, expected 1.25e-4 m")
bad = ramped.replace("ramp_down = 0.003", "ramp_down = 0.009")
line = bad.splitlines().index("ramp_up = 0.002") + 1
bad_path = os.path.join(d, "bad_ramp.toml")
with open(bad_path, "w") as f:
    f.write(bad)
checks += 1
r = run("dem", bad_path, "--out", os.path.join(d, "bad_ramp"), "-q")
expect(r.returncode == 2 and f"{bad_path}:{line}:" in r.stderr and "granular.moves.8.ramp_up" in r.stderr and
       "exceed the duration" in r.stderr and not os.path.exists(os.path.join(d, "bad_ramp")), f"long ramp: {r.stderr}")
checks += 1
r = run("dem", os.path.join(CASES, "printer_reduced.toml"), "--out", os.path.join(d, "shake_ramp"), "-q",
        "--set", "granular.moves.6.ramp_up=0.01")
expect(r.returncode == 2 and "--set granular.moves.6.ramp_up=0.01" in r.stderr and "only a translate or rotate" in r.stderr,
       f"ramped shake: {r.stderr}")

# An STL wall from a scene: the mesh-peer bench's floor (ASCII STL of 4,608 triangles) under its 3,456 spheres.
import shutil
import subprocess
import sys
bench = os.path.join(SOURCE, "bench", "mesh_peer")
work = os.path.join(d, "stl")
os.makedirs(work)
subprocess.run([sys.executable, os.path.join(bench, "make_inputs.py"), work], check=True, capture_output=True)
shutil.copy(os.path.join(bench, "scene.toml"), work)
out2 = os.path.join(d, "stl_run")
run("dem", os.path.join(work, "scene.toml"), "--out", out2, "-q", "--set", "granular.time=0.0006",
    "--set", "granular.output_interval=0.0003", check=0)
with open(os.path.join(out2, "timeseries.csv")) as f:
    last = list(csv.DictReader(f))[-1]
# A run with a relative STL file resumes: the resolved scene in the output directory names the file
# absolutely (it used to be looked for beside scene.resolved.toml). Killed after its first checkpoint and
# resumed, it ends as the uninterrupted run.
out4 = os.path.join(d, "stl_resumed")
stl_args = ["dem", os.path.join(work, "scene.toml"), "--out", out4, "-q", "--set", "granular.time=0.0006",
            "--set", "granular.output_interval=0.0003", "--set", "granular.checkpoint_interval=0.0003"]
kill_after_first_checkpoint(stl_args, out4, linger=0.0)
out5 = os.path.join(d, "stl_edited")
shutil.copytree(out4, out5)
r = run("dem", "--resume", out4, "-q")
checks += 1
resumed = list(csv.DictReader(open(os.path.join(out4, "timeseries.csv")))) if r.returncode == 0 else []
expect(r.returncode == 0 and resumed and resumed[-1]["floor_fz[N]"] == last["floor_fz[N]"],
       f"STL scene resumed: rc {r.returncode}, {r.stderr.strip()}; floor load "
       f"{resumed[-1]['floor_fz[N]'] if resumed else None} vs {last['floor_fz[N]']} N uninterrupted")
# The STL file's bytes are part of the scene hash: edited after the run started, the resume is refused.
with open(os.path.join(work, "plate.stl"), "a") as f:
    f.write("\n")
r = run("dem", "--resume", out5, "-q")
checks += 1
expect(r.returncode == 2 and "cannot resume" in r.stderr, f"resume after the STL file changed: rc {r.returncode}: {r.stderr}")
# The same bed on an analytic plane instead of the STL floor: a flat mesh is that plane, so the floor's
# load must be the plane's (to 1e-9 relative: only the summation order of the forces differs).
scene = open(os.path.join(work, "scene.toml")).read()
scene = scene.replace('model = "stl"\ntype = "PS"\nfile = "plate.stl"', 'model = "plane"\ntype = "PS"')
with open(os.path.join(work, "plane.toml"), "w") as f:
    f.write(scene)
out3 = os.path.join(d, "plane_run")
run("dem", os.path.join(work, "plane.toml"), "--out", out3, "-q", "--set", "granular.time=0.0006",
    "--set", "granular.output_interval=0.0003", check=0)
with open(os.path.join(out3, "timeseries.csv")) as f:
    ref = list(csv.DictReader(f))[-1]
checks += 1
fm, fp = float(last["floor_fz[N]"]), float(ref["floor_fz[N]"])
expect(fp < 0.0 and abs(fm / fp - 1.0) < 1e-9, f"STL floor load {fm} N vs analytic plane {fp} N")
finish("printer", checks)
