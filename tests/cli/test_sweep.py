"""sinter sweep: one row per grid point, density rising with lamp power, same result for any job count."""
import csv
import io
import os

from common import *  # noqa: F401,F403

scene = os.path.join(CASES, "paper_ss_ground.toml")
base = ["--set", "build.layers=2", "--set", "build.initial_temperature=400", *FAST]
o1, o2 = tmpdir("sweep1"), tmpdir("sweep2")
run("sweep", scene, "--vary", "thermal.lamp.power=300:700:5", "--out", o1, "--jobs", "1", "-q", *base, check=0)
run("sweep", scene, "--vary", "thermal.lamp.power=300:700:5", "--out", o2, "--jobs", "2", "-q", *base, check=0)


def rows(d):
    with open(os.path.join(d, "sweep.csv")) as f:
        return list(csv.DictReader(f))


r1, r2 = rows(o1), rows(o2)
checks = 1
expect(len(r1) == 5, f"expected 5 rows, got {len(r1)}")
checks += 1
expect([float(r["thermal.lamp.power[W]"]) for r in r1] == [300, 400, 500, 600, 700], "grid values wrong")
dens = [float(r["density_mean[-]"]) for r in r1]
checks += 1
expect(all(b > a for a, b in zip(dens, dens[1:])), f"density does not rise with lamp power: {dens}")
checks += 1
drop = lambda rs: [{k: v for k, v in r.items() if k != "wall_seconds[s]"} for r in rs]
expect(drop(r1) == drop(r2), "sweep results depend on the job count")

# A 2-D grid: 2 x 3 points, last axis fastest.
o3 = tmpdir("sweep3")
run("sweep", scene, "--vary", "thermal.lamp.power=400,600", "--vary", "thermal.sintering_time=10:20:3",
    "--out", o3, "-q", *base, check=0)
r3 = rows(o3)
checks += 1
expect(len(r3) == 6, f"2x3 grid gave {len(r3)} rows")
checks += 1
expect([r["thermal.sintering_time[s]"] for r in r3[:3]] == ["10", "15", "20"], "grid order wrong")
checks += 1
expect(run("sweep", scene, "--vary", "thermal.lamp.power=1:2:x", "--out", o3).returncode == 2, "bad --vary must exit 2")
for bad in ("1:2:inf", "1:2:1e12", "1:2:0", "1:2:2.5"):  # a count that is no grid (inf used to give an empty sweep, exit 0)
    checks += 1
    p = run("sweep", scene, "--vary", f"thermal.lamp.power={bad}", "--out", tmpdir("sweep_bad"))
    expect(p.returncode == 2 and ("count must be a whole number" in p.stderr or "is not a finite number" in p.stderr),
           f"--vary count {bad}: rc {p.returncode}: {p.stderr}")
# fv3d points call PETSc, which is not thread-safe: the sweep runs them one at a time and says so, with
# the results of --jobs 1.
fv = os.path.join(CASES, "paper_ss_fv3d.toml")
tiny = ["--set", "build.layers=1", *FAST, "--set", "thermal.grid.nx=3", "--set", "thermal.grid.ny=3"]
o4, o5 = tmpdir("sweep_fv3d2"), tmpdir("sweep_fv3d1")
p2 = run("sweep", fv, "--vary", "thermal.lamp.power=400,500", "--out", o4, "--jobs", "2", "-q", *tiny, mpi=True)
run("sweep", fv, "--vary", "thermal.lamp.power=400,500", "--out", o5, "--jobs", "1", "-q", *tiny, check=0, mpi=True)
checks += 1
expect(p2.returncode == 0 and "runs its points one at a time" in p2.stderr and len(rows(o4)) == 2 and drop(rows(o4)) == drop(rows(o5)),
       f"fv3d sweep with --jobs 2: rc {p2.returncode}: {p2.stderr}")
finish("sweep", checks)
