"""sinter dem: outputs, units, bad input, blow-up diagnosis, kill and bitwise resume."""
import csv
import json
import os

from common import *  # noqa: F401,F403

scene = os.path.join(SOURCE, "tests", "regression", "dem_small_box.toml")
ref = tmpdir("dem_ref")
run("dem", scene, "--out", ref, "-q", check=0)
checks = 0
for f in ("summary.json", "timeseries.csv", "particles_final.csv", "particles.xdmf", "checkpoint.h5",
          "scene.resolved.toml"):
    checks += 1
    expect(os.path.exists(os.path.join(ref, f)), f"missing {f}")
s = json.load(open(os.path.join(ref, "summary.json")))
for k in ("particles", "steps", "dt", "wall_seconds", "particle_steps_per_second"):
    checks += 1
    expect(k in s, f"summary lacks {k}")
checks += 1
expect(s["particles"] == 300 and s["steps"] == 20000, f"particles/steps: {s['particles']} {s['steps']}")
with open(os.path.join(ref, "timeseries.csv")) as f:
    header = next(csv.reader(f))
checks += 1
expect("kinetic_translational[J]" in header and "side_tz[N m]" in header and "bottom_fz[N]" in header,
       f"timeseries header: {header}")
with open(os.path.join(ref, "particles_final.csv")) as f:
    checks += 1
    expect(f.readline().strip() == "x,y,z,vx,vy,vz,wx,wy,wz,radius,type", "particles_final.csv header")

# Kill mid-run, resume, compare bitwise.
out = tmpdir("dem_killed")
kill_after_first_checkpoint(["dem", scene, "--out", out, "-q"], out)
checks += 1
expect(not os.path.exists(os.path.join(out, "summary.json")), "killed run left summary.json (or finished too fast)")
run("dem", "--resume", out, "-q", check=0)
for f in ("particles_final.csv", "timeseries.csv"):
    checks += 1
    expect(open(os.path.join(ref, f)).read() == open(os.path.join(out, f)).read(), f"{f} differs after resume")

# Bad input: exit 2 with the key; unstable dt refused naming the limit.
checks += 1
r = run("dem", scene, "--out", tmpdir("dem_bad"), "--set", "granular.pairs.PS_PS.friction=-1")
expect(r.returncode == 2 and "granular.pairs.PS_PS.friction" in r.stderr, r.stderr)
checks += 1
r = run("dem", scene, "--out", tmpdir("dem_dt"), "--set", "granular.dt=1e-4")
expect(r.returncode == 2 and "unstable" in r.stderr and "use dt <=" in r.stderr, r.stderr)
checks += 1
r = run("dem", scene, "--out", tmpdir("dem_pair"), "--set", "granular.pairs.PS_PS.a=XX")
expect(r.returncode == 2 and "'XX' is not a [granular.types.*] entry" in r.stderr, r.stderr)
# Forced past the stability check, the run stops with a diagnosis and the last good state.
bad = tmpdir("dem_blowup")
r = run("dem", scene, "--out", bad, "--set", "granular.dt=2e-4", "--set", "granular.check_time_step=false")
checks += 1
expect(r.returncode == 1 and "blow-up" in r.stderr, f"rc {r.returncode}: {r.stderr}")
checks += 1
expect(os.path.exists(os.path.join(bad, "particles_last_good.csv")) and not os.path.exists(os.path.join(bad, "summary.json")),
       "blow-up must leave the last good state and no summary")
checks += 1
ts = list(csv.DictReader(open(os.path.join(bad, "timeseries.csv")))) if os.path.exists(os.path.join(bad, "timeseries.csv")) else []
expect(len(ts) >= 1 and os.path.exists(os.path.join(bad, "particles_failed.csv")),
       "blow-up must keep the timeseries up to the last good output and the failed state")
# Particles listed in the scene: two spheres meeting head-on (e = 1 by exact restitution -> they swap speeds).
d = scene_dir()
listed = os.path.join(d, "listed.toml")
with open(listed, "w") as f:
    f.write("""[granular]
dt = 1e-7
time = 0.002
particles = [
  [-0.0011, 0, 0, 0.5, 0, 0, 0, 0, 0, 0.001, 1],
  [0.0011, 0, 0, -0.5, 0, 0, 0, 0, 0, 0.001, 1],
]

[granular.gravity]
z = 0.0

[granular.types.PS]
id = 1
density = 1050.0

[granular.pairs.PS_PS]
a = "PS"
b = "PS"
restitution = 1.0
friction = 0.0
""")
lo = tmpdir("dem_listed")
run("dem", listed, "--out", lo, "-q", check=0)
with open(os.path.join(lo, "particles_final.csv")) as f:
    rows = list(csv.DictReader(f))
checks += 1
expect(len(rows) == 2 and abs(float(rows[0]["vx"]) + 0.5) < 5e-3 and abs(float(rows[1]["vx"]) - 0.5) < 5e-3,
       f"listed particles: elastic head-on impact should reverse both velocities: {rows}")
with open(listed) as f:
    text = f.read().replace("0.001, 1],\n]", "0.001],\n]")
bad = os.path.join(d, "listed_bad.toml")
with open(bad, "w") as f:
    f.write(text)
r = run("dem", bad, "--out", tmpdir("dem_listed_bad"))
checks += 1
expect(r.returncode == 2 and ":6:" in r.stderr and "11 numbers" in r.stderr, f"bad particle row: {r.stderr}")
finish("dem", checks)
