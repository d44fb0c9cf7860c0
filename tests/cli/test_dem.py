"""sinter dem: outputs, units, bad input, blow-up diagnosis, kill and bitwise resume."""
import csv
import json
import math
import os
import re

from common import *  # noqa: F401,F403

scene = os.path.join(SOURCE, "tests", "regression", "dem_small_box.toml")
# Zero gravity and one PS type, as the small listed-particle scenes below use.
PS_AT_ZERO_G = """[granular.gravity]
z = 0.0

[granular.types.PS]
id = 1
density = 1050.0

[granular.pairs.PS_PS]
a = "PS"
b = "PS"
"""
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
    expect(f.readline().strip() == "x[m],y[m],z[m],vx[m/s],vy[m/s],vz[m/s],wx[rad/s],wy[rad/s],wz[rad/s],radius[m],type[-]",
           "particles_final.csv header")

# Kill mid-run, resume, compare bitwise.
out = tmpdir("dem_killed")
kill_after_first_checkpoint(["dem", scene, "--out", out, "-q"], out)
checks += 1
expect(not os.path.exists(os.path.join(out, "summary.json")), "killed run left summary.json (or finished too fast)")
run("dem", "--resume", out, "-q", check=0)
for f in ("particles_final.csv", "timeseries.csv"):
    checks += 1
    expect(open(os.path.join(ref, f)).read() == open(os.path.join(out, f)).read(), f"{f} differs after resume")

# A checkpoint whose scene is not the resolved scene beside it is bad input (exit 2, both hashes named), not
# a run failure: here the resolved scene was edited after the run.
import shutil
edited = tmpdir("dem_edited")
shutil.rmtree(edited)
shutil.copytree(out, edited)
res = os.path.join(edited, "scene.resolved.toml")
text = open(res).read()
with open(res, "w") as f:
    f.write(re.sub(r"(?m)^max_impact_speed = .*$", "max_impact_speed = 2.5", text))
checks += 1
r = run("dem", "--resume", edited, "-q")
expect("max_impact_speed = 2.5" in open(res).read() and r.returncode == 2 and "cannot resume: the checkpoint is of scene" in r.stderr,
       f"resume after the scene changed: rc {r.returncode}: {r.stderr}")
# A scene given beside --resume is refused, not silently dropped: the run resumes with its own scene.
checks += 1
r = run("dem", scene, "--resume", out, "-q")
expect(r.returncode == 2 and "give no SCENE or --out" in r.stderr, f"dem SCENE --resume: rc {r.returncode}: {r.stderr}")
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
# Absurd step counts are refused where they are derived, not rounded into 0 steps or an overflow; an interval
# longer than the run means "at the end only".
for kv, needles in (("granular.time=1e308", ["granular.time", "steps, more than the 1e+11"]),
                    ("granular.dt=5e-324", ["granular.dt = 4.94066e-324", "steps, more than"]),
                    ("granular.time=1e-9", ["granular.time", "shorter than half a step"]),
                    ("granular.types.PS.poisson=-1", ["granular.types.PS.poisson", "expected > -1"])):
    absurd = tmpdir("dem_absurd")
    r = run("dem", scene, "--out", absurd, "-q", "--set", kv)
    checks += 1
    expect(r.returncode == 2 and all(n in r.stderr for n in needles) and not os.listdir(absurd),
           f"--set {kv}: rc {r.returncode}: {r.stderr}")
once = tmpdir("dem_snap_once")
r = run("dem", scene, "--out", once, "-q", "--set", "granular.snapshot_interval=1e308",
        "--set", "granular.checkpoint_interval=1e308", "--set", "granular.output_interval=1e308")
checks += 1
expect(r.returncode == 0 and len(os.listdir(os.path.join(once, "snapshots"))) == 1
       and len(open(os.path.join(once, "timeseries.csv")).read().splitlines()) == 3,
       f"intervals of 1e308 s: rc {r.returncode}, snapshots {os.listdir(os.path.join(once, 'snapshots')) if r.returncode == 0 else '-'}")
checks += 1
# The friction cap's switch was renamed when its default became LIGGGHTS 3.8.0's: the old key says so.
ren = tmpdir("dem_renamed")
r = run("dem", scene, "--out", ren, "--set", "granular.pairs.PS_PS.cohesion_reduces_friction=true")
expect(r.returncode == 2 and "granular.pairs.PS_PS.cohesion_reduces_friction" in r.stderr
       and "renamed 'tangential_reduce'" in r.stderr and not os.listdir(ren), f"rc {r.returncode}: {r.stderr}")
# sinter check takes a DEM scene too: built as sinter dem builds it, nothing run, nothing written.
checks += 1
r = run("check", scene)
expect(r.returncode == 0 and "valid DEM scene, 300 particles" in r.stdout and "safe dt" in r.stdout,
       f"check DEM scene: rc {r.returncode}: {r.stdout} {r.stderr}")
checks += 1
r = run("check", scene, "--set", "granular.dt=1e-4")
expect(r.returncode == 2 and "unstable" in r.stderr and "use dt <=" in r.stderr, f"check unstable dt: {r.stderr}")
checks += 1
r = run("check", scene, "--set", "granular.frictionless_until=-1")
expect(r.returncode == 2 and "granular.frictionless_until" in r.stderr, f"check negative frictionless_until: {r.stderr}")
# A particle file with a non-finite value is bad input naming its line (it used to start the run and stop
# at step 0 with a "non-finite position; reduce dt" blow-up, exit 1).
nd = scene_dir()
with open(os.path.join(nd, "bed.csv"), "w") as f:
    f.write("x,y,z,vx,vy,vz,wx,wy,wz,radius,type\n0,0,0.002,0,0,0,0,0,0,0.001,1\n0,0.003,nan,0,0,0,0,0,0,0.001,1\n")
with open(os.path.join(nd, "nan.toml"), "w") as f:
    f.write('[granular]\ndt = 1e-6\ntime = 1e-4\nparticles_file = "bed.csv"\n[granular.types.PS]\nid = 1\n'
            'density = 1050.0\n[granular.pairs.PS_PS]\na = "PS"\nb = "PS"\n')
checks += 1
r = run("dem", os.path.join(nd, "nan.toml"), "--out", os.path.join(nd, "out"), "-q")
expect(r.returncode == 2 and "bed.csv:3: column 3 ('nan') is not finite" in r.stderr and
       not os.path.exists(os.path.join(nd, "out")), f"nan in particles_file: rc {r.returncode}: {r.stderr}")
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
# A runaway between two checks never becomes the last good state. One sphere (r = 1 mm) falls at 0.5 m/s
# onto a plane whose dashpot is far past its explicit limit: in step 125, its first in contact, the overlap
# is 2.5e-7 m and c dt / m = gn sqrt(r d) dt = 158, so the step flings it off at ~80 m/s (0.5 m/s x 157),
# between the outputs of steps 100 and 150.
# The in-step checks come every 100 steps, so the output of step 150 is the first kept state after the
# runaway: it must be refused there, leaving step 100's state (z = r + 1.225e-5 m, vz = -0.5 m/s exactly).
d = scene_dir()
runaway = os.path.join(d, "runaway.toml")
with open(runaway, "w") as f:
    f.write("""[granular]
dt = 1e-6
time = 1e-3
output_interval = 5e-5
check_time_step = false
particles = [[0, 0, 0.00106225, 0, 0, -0.5, 0, 0, 0, 0.001, 1]]

""" + PS_AT_ZERO_G + """model = "hertz/stiffness"
kn = 1e8
kt = 1e8
gn = 1e13
gt = 0.0

[granular.walls.floor]
model = "plane"
type = "PS"
""")
ro = tmpdir("dem_runaway")
r = run("dem", runaway, "--out", ro, "-q")
checks += 1
expect(r.returncode == 1 and "DEM blow-up at step 150 " in r.stderr and "moves at" in r.stderr,
       f"runaway between checks: rc {r.returncode}: {r.stderr}")
lg = read_particles(os.path.join(ro, "particles_last_good.csv"))
checks += 1
expect(len(lg) == 1 and abs(float(lg[0]["z"]) - (0.001 + 1.225e-5)) < 1e-12 and float(lg[0]["vz"]) == -0.5,
       f"last good state must be step 100's (z = 1.01225e-3 m, vz = -0.5 m/s): {lg}")
ts = list(csv.DictReader(open(os.path.join(ro, "timeseries.csv")))) if os.path.exists(os.path.join(ro, "timeseries.csv")) else []
checks += 1
expect(len(ts) == 3 and abs(float(ts[-1]["time[s]"]) - 1e-4) < 1e-12,
       f"the timeseries must end at the last good output (t = 1e-4 s): {[row.get('time[s]') for row in ts]}")
# The control: step 150's state is the runaway that used to be kept as the last good one. Run to step 150
# with no checks, the sphere leaves its wall faster than the guard's 10 m/s (10 x max_impact_speed); a
# last good state is never one the checks refuse.
rc = tmpdir("dem_runaway_off")
r = run("dem", runaway, "--out", rc, "-q", "--set", "granular.time=1.5e-4", "--set", "granular.runaway_speed_factor=0",
        "--set", "granular.check_interval=0")
fin = read_particles(os.path.join(rc, "particles_final.csv")) if r.returncode == 0 else []
checks += 1
expect(r.returncode == 0 and len(fin) == 1 and float(fin[0]["vz"]) > 10.0,
       f"unguarded runaway: rc {r.returncode}, final {fin}: {r.stderr}")
# With check_interval = 0 only the kept states are checked: the same stop at step 150.
r = run("dem", runaway, "--out", tmpdir("dem_runaway_kept"), "-q", "--set", "granular.check_interval=0")
checks += 1
expect(r.returncode == 1 and "DEM blow-up at step 150 " in r.stderr, f"check_interval = 0: rc {r.returncode}: {r.stderr}")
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

""" + PS_AT_ZERO_G + """restitution = 1.0
friction = 0.0
""")
lo = tmpdir("dem_listed")
run("dem", listed, "--out", lo, "-q", check=0)
rows = read_particles(os.path.join(lo, "particles_final.csv"))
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
# --export-walls: every mesh wall as DIR/<wall>.stl in the world frame at the scene's start, or with --from RUN
# at RUN's checkpoint time, and nothing run. A 2-triangle plate 1 mm up, raised at 0.1 m/s for 1 ms of a 2 ms
# run: exported from that run it is 0.1 mm higher; read back as a static STL wall and exported again it is
# the same triangles, bit for bit (binary STL: float32 vertices, which double holds exactly).
import struct


def stl_triangles(path):
    data = open(path, "rb").read()
    n = struct.unpack_from("<I", data, 80)[0]
    tris = [struct.unpack_from("<12f", data, 84 + 50 * k) for k in range(n)]
    zs = [t[3 * c + 2] for t in tris for c in (1, 2, 3)]
    return n, data[84:], (min(zs), max(zs))


d = scene_dir()
with open(os.path.join(d, "plate.stl"), "w") as f:
    f.write("solid plate\n")
    for tri in (((0, 0, 0), (0.01, 0, 0), (0.01, 0.01, 0)), ((0, 0, 0), (0.01, 0.01, 0), (0, 0.01, 0))):
        f.write(" facet normal 0 0 1\n  outer loop\n" + "".join(f"   vertex {x} {y} {z}\n" for x, y, z in tri) +
                "  endloop\n endfacet\n")
    f.write("endsolid plate\n")
plate = os.path.join(d, "plate.toml")
with open(plate, "w") as f:
    f.write("""[granular]
dt = 1e-6
time = 2e-3
checkpoint_interval = 1e-3
particles = [[0.005, 0.005, 0.005, 0, 0, 0, 0, 0, 0, 0.001, 1]]

""" + PS_AT_ZERO_G + """
[granular.walls.plate]
model = "stl"
type = "PS"
file = "plate.stl"
offset_z = 0.001

[granular.moves.up]
part = "plate"
motion = "translate"
velocity_z = 0.1
start = 0.0
duration = 1e-3
""")
walls0 = os.path.join(d, "walls0")
r = run("dem", plate, "--export-walls", walls0)
n0, _, z0 = stl_triangles(os.path.join(walls0, "plate.stl")) if r.returncode == 0 else (0, b"", (0, 0))
checks += 1
expect(r.returncode == 0 and n0 == 2 and abs(z0[0] - 0.001) < 1e-9 and abs(z0[1] - 0.001) < 1e-9 and
       os.listdir(walls0) == ["plate.stl"], f"--export-walls at t = 0: rc {r.returncode}, {n0} triangles at z {z0}: {r.stderr}")
prun = os.path.join(d, "plate_run")
run("dem", plate, "--out", prun, "-q", check=0)
walls1 = os.path.join(d, "walls1")
r = run("dem", plate, "--export-walls", walls1, "--from", prun)
n1, body1, z1 = stl_triangles(os.path.join(walls1, "plate.stl")) if r.returncode == 0 else (0, b"", (0, 0))
checks += 1
expect(r.returncode == 0 and n1 == 2 and abs(z1[0] - 0.0011) < 1e-9 and abs(z1[1] - 0.0011) < 1e-9 and "t = 0.002 s" in r.stdout,
       f"--export-walls --from RUN: rc {r.returncode}, {n1} triangles at z {z1}: {r.stdout} {r.stderr}")
with open(os.path.join(d, "again.toml"), "w") as f:
    f.write(open(plate).read().replace('file = "plate.stl"\noffset_z = 0.001', f'file = "{os.path.join(walls1, "plate.stl")}"')
            .split("[granular.moves.up]")[0])
walls2 = os.path.join(d, "walls2")
r = run("dem", os.path.join(d, "again.toml"), "--export-walls", walls2)
n2, body2, z2 = stl_triangles(os.path.join(walls2, "plate.stl")) if r.returncode == 0 else (0, b"", (0, 0))
checks += 1
expect(r.returncode == 0 and n2 == n1 and body2 == body1, f"exported STL re-read as a wall: rc {r.returncode}, {n2} "
       f"triangles at z {z2} vs {n1} at {z1}: {r.stderr}")
# The printer's parts: one file per apparatus part, the outer tube's triangles as the run's mesh has them.
walls3 = os.path.join(d, "walls3")
r = run("dem", os.path.join(CASES, "deposition_d6short.toml"), "--export-walls", walls3)
counts = {m.group(1): int(m.group(2)) for m in re.finditer(r"/(\w+)\.stl: (\d+) triangles", r.stdout)}
checks += 1
expect(r.returncode == 0 and sorted(counts) == ["bottom", "disc", "inner", "tube"] and
       all(stl_triangles(os.path.join(walls3, k + ".stl"))[0] == v > 0 for k, v in counts.items()) and
       stl_triangles(os.path.join(walls3, "bottom.stl"))[2] == (0.0, 0.0),
       f"apparatus export: rc {r.returncode}, {counts}: {r.stderr}")
# Bad input: exit 2 with the reason.
for args, msg in (([plate, "--export-walls", walls0, "--out", prun], "no --out"),
                  (["--resume", prun, "--export-walls", walls0], "not --resume"),
                  ([scene, "--export-walls", tmpdir("dem_nomesh")], "no mesh walls"),
                  ([plate, "--export-walls", walls0, "--from", os.path.join(d, "nothing")], "no such directory")):
    checks += 1
    r = run("dem", *args)
    expect(r.returncode == 2 and msg in r.stderr, f"dem {' '.join(args)}: rc {r.returncode}: {r.stderr}")
# Starting positions a run cannot start from are bad input, named before anything runs (they used to "blow
# up" at the first health check with the advice to reduce dt): a sphere outside the walls, two coincident
# spheres, a sphere 1e300 m away. The box scene's walls: bottom plane z = 0, top plane z = 0.03, a cylinder of
# radius 8.5 mm about (6, 6) mm.
box = open(scene).read()
box = box[:box.index("[granular.insert]")] + box[box.index("[granular.types.PS]"):]
box = box.replace("max_impact_speed = 1.5\n", "max_impact_speed = 1.5\nparticles_file = \"start.csv\"\n")
with open(os.path.join(d, "start.toml"), "w") as f:
    f.write(box)
row = "{},{},{},0,0,0,0,0,0,0.001,1\n".format
for rows, needles in (
        ([row(0.006, 0.006, 0.01), row(0.006, 0.006, -0.01)], ["start.csv row 2", "0.01 m behind wall 'bottom'"]),
        ([row(0.006, 0.006, 0.01), row(0.006, 0.006, 0.01)], ["overlaps particle 0 by 0.002 m (coincident centres)"]),
        ([row(0.006, 0.006, 0.01), row(1e300, 0.006, 0.01)], ["1e+300 m outside cylinder wall 'side'"]),
        ([row(0.006, 0.006, 0.01), row(0.0075, 0.006, 0.01)], ["overlaps particle 0 by 0.0005 m"])):
    with open(os.path.join(d, "start.csv"), "w") as f:
        f.write("x,y,z,vx,vy,vz,wx,wy,wz,radius,type\n" + "".join(rows))
    out = os.path.join(d, "start_out")
    r = run("dem", os.path.join(d, "start.toml"), "--out", out)
    checks += 1
    expect(r.returncode == 2 and "granular.particles_file: 1 starting position the run cannot start from" in r.stderr and
           all(n in r.stderr for n in needles) and not os.path.exists(out),
           f"starting positions {rows}: rc {r.returncode}: {r.stderr}")
# Touching spheres (overlap 0.1 of the radius, below max_overlap_fraction 0.2) start.
with open(os.path.join(d, "start.csv"), "w") as f:
    f.write("x,y,z,vx,vy,vz,wx,wy,wz,radius,type\n" + row(0.006, 0.006, 0.01) + row(0.0079, 0.006, 0.01))
r = run("dem", os.path.join(d, "start.toml"), "--out", os.path.join(d, "start_ok"), "-q", "--set", "granular.time=3e-4")
checks += 1
expect(r.returncode == 0, f"touching spheres refused: rc {r.returncode}: {r.stderr}")
# Before it starts, a DEM run states what it will need; its disk estimate is within a factor of 2 of what it
# writes (the sizes per particle it uses are measured, docs/robustness.md).
est_out = tmpdir("dem_estimate")
r = run("dem", scene, "--out", est_out, "--warn-disk", "1e3")
m = re.search(r"needs about ([0-9.e+]+) MB of memory and ([0-9.e+]+) MB of disk: 300 particles x 20000 steps", r.stderr)
written = sum(os.path.getsize(os.path.join(dp, f)) for dp, _, fs in os.walk(est_out) for f in fs)
checks += 1
expect(r.returncode == 0 and m is not None and 0.5 < float(m.group(2)) * 1e6 / written < 2.0 and
       "warning: the run writes about" in r.stderr,
       f"DEM estimate: rc {r.returncode}, {m.group(0) if m else None}, written {written} B: {r.stderr[:500]}")
# Periodic boundaries: the shipped periodic settle runs (shortened) and keeps its spheres in the box; a box too
# narrow for its spheres, a side plane, a cylinder, an insertion box other than the periodic one and a
# starting overlap through a face are refused (exit 2) naming the key, and nothing is written.
per_scene = os.path.join(SOURCE, "bench", "periodic_settle", "sinter_settle.toml")
per_out = tmpdir("dem_periodic")
r = run("dem", per_scene, "--out", per_out, "-q", "--set", "granular.time=0.02", "--set", "granular.insert.count=300")
ps = read_particles(os.path.join(per_out, "particles_final.csv"))
checks += 1
expect(r.returncode == 0 and len(ps) == 300 and all(-1e-4 < float(p["x"]) < 0.016 + 1e-4 and -1e-4 < float(p["y"]) < 0.016 + 1e-4
                                                   for p in ps),
       f"periodic settle: rc {r.returncode}, {len(ps)} spheres: {r.stderr[-300:]}")
with open(os.path.join(d, "periodic_start.csv"), "w") as f:
    f.write("x,y,z,vx,vy,vz,wx,wy,wz,radius,type\n" + row(0.0005, 0.006, 0.01) + row(0.0155, 0.006, 0.01))
base = open(per_scene).read()
no_insert = base[:base.index("[granular.insert]")] + base[base.index("[granular.types.PS]"):]
with open(os.path.join(d, "periodic_start.toml"), "w") as f:
    f.write(no_insert.replace("threads = 2", "threads = 2\nparticles_file = \"periodic_start.csv\""))
bad = {
    # 6.3 mm: room for insertion (3 diameters), not for the lists (3 (2 r + skin) = 6.6 mm)
    "periodic_narrow": ([per_scene, "--set", "granular.periodic.y_max=0.0063", "--set", "granular.insert.y_max=0.0063",
                         "--set", "granular.insert.count=10"],
                        "granular.periodic: DEM: the periodic box is 0.0063 m long along y, less than its minimum 0.0066"),
    "periodic_reversed": ([per_scene, "--set", "granular.periodic.x_max=-0.01"], "granular.periodic.x_max: must exceed"),
    "periodic_insert_box": ([per_scene, "--set", "granular.insert.x_max=0.012"],
                            "with periodic x the insertion box along x is the periodic box"),
    "periodic_side_plane": ([per_scene, "--set", "granular.walls.floor.normal_x=1", "--set",
                             "granular.walls.floor.normal_z=0"], "granular.walls.floor: DEM: a plane wall whose normal"),
    "periodic_disc": ([per_scene, "--set", "granular.walls.floor.extent=0.005"], "granular.walls.floor: DEM: a finite disc"),
    "periodic_analysis": ([per_scene, "--set", "granular.analysis.enabled=true"],
                          "granular.analysis: the Voronoi packing analysis does not see periodic images"),
    # two spheres 1 mm apart through the x face (centres 0.5 mm and 15.5 mm in a 16 mm box), radius 1 mm
    "periodic_start_overlap": ([os.path.join(d, "periodic_start.toml")], "overlaps particle 0 by 0.001 m"),
}
checks += expect_refused("dem", bad, d)
# The compaction bench's scene (a periodic bed under a descending lid) stays valid: its first 2 ms are a free
# fall of spheres inserted apart (no contact, the lid far above), so the kinetic energy is N m (g t)^2 / 2,
# which velocity Verlet integrates exactly under a constant force (to the CSV's 10 digits: measured 1.7e-10).
comp_out = tmpdir("dem_compaction")
r = run("dem", os.path.join(SOURCE, "bench", "compaction", "periodic_compaction.toml"), "--out", comp_out, "-q",
        "--set", "granular.time=0.002", "--set", "granular.insert.count=200")
rows = list(csv.DictReader(open(os.path.join(comp_out, "timeseries.csv")))) if r.returncode == 0 else []
checks += 1
if rows:
    last = rows[-1]
    t, ke = float(last["time[s]"]), float(last["kinetic_translational[J]"])
    m = 1050.0 * 4.0 / 3.0 * math.pi * 1e-9
    want = 200 * 0.5 * m * (9.81 * t) ** 2
    expect(abs(ke - want) <= 1e-9 * want and all(float(x["lid_fz[N]"]) == 0.0 for x in rows),
           f"compaction scene's free fall: kinetic energy {ke} J at {t} s, expected {want} J; lid load "
           f"{max(abs(float(x['lid_fz[N]'])) for x in rows)} N")
else:
    expect(False, f"bench/compaction/periodic_compaction.toml: rc {r.returncode}: {r.stderr[-300:]}")
finish("dem", checks)
