"""sinter dem SCENE --from RUN: a run started from another run's last checkpoint (a branch), as the paper's
study starts every g-level from one bed settled at +1 g.

The printer's reduced scene (cases/printer_reduced.toml) is run three ways: straight through with 0 g from
t = 0.09 s and a slower compression (move 8, not started by then), the reference; to t = 0.08 s at +1 g as
it stands (the parent); and from the parent's end with the reference's settings (the branch). The branch's
past is the parent's, which is the reference's own past, so the branch must end where the reference does,
bit for bit: final particles, the whole timeseries and every move's window. A branch that would change its
past (a started move, dt), start a move before its start time, end before it, or write into its parent is
refused with exit 2 and writes nothing; a killed branch resumes from its own start, not from t = 0."""
import json
import os

from common import *  # noqa: F401,F403

scene = os.path.join(CASES, "printer_reduced.toml")
# Every run also takes the packing analysis at the end of each move and every 0.02 s.
common = ["--set", "granular.moves.6.threshold=0.12", "--set", "granular.analysis.interval=0.02"]
later = ["--set", "granular.gravity.z_changes=[[0.09, 0.0]]", "--set", "granular.moves.8.velocity_z=-0.04", *common]
# The branch's own gravity before t0 (2 g, then 1 g from 0.05 s) is not its past: RUN's is. Were the branch
# run from t = 0 instead of from RUN, it would not end where the reference does.
own_past = ["--set", "granular.gravity.z=-19.62", "--set", "granular.gravity.z_changes=[[0.05, -9.81], [0.09, 0.0]]",
            "--set", "granular.moves.8.velocity_z=-0.04", *common]
d = tmpdir("branch")
ref, parent, branch = (os.path.join(d, n) for n in ("ref", "parent", "branch"))
run("dem", scene, "--out", ref, "-q", *later, check=0)
# The parent ends at step 22,886 (t0 = 0.0801 s), between two outputs (every 571 steps) and just after the
# analysis interval's 0.08 s: what it records there only because it ends there is not the branch's past.
run("dem", scene, "--out", parent, "-q", "--set", "granular.time=0.081", *common, check=0)
run("dem", scene, "--out", branch, "-q", "--from", parent, *own_past, check=0)
checks = 0


def text(path):
    with open(path) as f:
        return f.read()


for name in ("particles_final.csv", "timeseries.csv", "packing.csv", "rings.csv"):
    checks += 1
    expect(text(os.path.join(ref, name)) == text(os.path.join(branch, name)), f"{name}: the branch differs from the reference")
a, b, p = load_summary(ref), load_summary(branch), load_summary(parent)
checks += 1

def without_wall_time(moves):
    return [{k: v for k, v in m.items() if k != "wall_seconds_at_end"} for m in moves]


expect(without_wall_time(a["moves"]) == without_wall_time(b["moves"]) and a["steps"] == b["steps"],
       f"moves or steps differ: {a['moves']} vs {b['moves']}")
origin = b.get("branched_from", {})
checks += 1
expect(origin.get("run") == os.path.abspath(parent) and origin.get("steps") == p["steps"]
       and abs(origin.get("time", -1) - p["time"]) < 1e-15 and origin.get("scene_hash") == p["scene_hash"],
       f"summary.json's branched_from: {origin} (parent at step {p['steps']}, t = {p['time']})")
# What the branch changed acts: the same scene at +1 g with the scene's own compression ends elsewhere.
plain = os.path.join(d, "plain")
run("dem", scene, "--out", plain, "-q", *common, check=0)
checks += 1
expect(text(os.path.join(plain, "particles_final.csv")) != text(os.path.join(branch, "particles_final.csv")),
       "the branch ends where the unchanged scene does")

def refused(out, *args, needles=()):
    """A branch that must be refused: exit 2, every needle in its message, nothing written in OUT."""
    global checks
    r = run("dem", scene, "--out", out, "-q", *args)
    checks += 1
    expect(r.returncode == 2 and all(n in r.stderr for n in needles),
           f"{' '.join(args)}: exit {r.returncode}, stderr {r.stderr!r}, expected exit 2 naming {needles}")
    checks += 1
    expect(not os.path.exists(out), f"{' '.join(args)}: wrote {out}")


# A move the parent had started (move 1 ran at 0.01-0.02 s) cannot change: file, line and key are named.
t0 = f"t = {p['time']:.9g} s"
refused(os.path.join(d, "r1"), "--from", parent, *common, "--set", "granular.moves.1.duration=0.011",
        needles=("granular.moves.1.duration", "differs from the run it starts from", t0))
refused(os.path.join(d, "r2"), "--from", parent, *common, "--set", "granular.dt=3e-6", needles=("granular.dt",))
# The analysis region is RUN's (its records before t0 are of it); its interval is free.
refused(os.path.join(d, "r6"), "--from", parent, *common, "--set", "granular.analysis.region_radius=0.02",
        needles=("granular.analysis.region_radius",))
# Move 6 had not started; started at 0.075 s, before the branch's start, it would have no past.
refused(os.path.join(d, "r3"), "--from", parent, *common, "--set", "granular.moves.6.after=", "--set",
        "granular.moves.6.start=0.075", needles=("granular.moves.6", "before the time it starts from"))
refused(os.path.join(d, "r4"), "--from", parent, *common, "--set", "granular.time=0.05", needles=("granular.time",))
refused(os.path.join(d, "r5"), "--from", d, *common, needles=("not a DEM run with a checkpoint",))
refused(os.path.join(d, "r7"), "--from", os.path.join(d, "nope"), *common, needles=("no such directory",))
r = run("dem", scene, "--out", parent, "-q", "--from", parent)
checks += 1
expect(r.returncode == 2 and "its own --out" in r.stderr and os.path.exists(os.path.join(parent, "summary.json")),
       f"branching into the parent's directory: exit {r.returncode}, {r.stderr!r}")
r = run("dem", "--resume", parent, "--from", ref)
checks += 1
expect(r.returncode == 2, f"--resume with --from: exit {r.returncode}")

# Killed after the checkpoint it writes at its start, a branch resumes from t = 0.08 s and ends as above.
killed = os.path.join(d, "killed")
kill_after_first_checkpoint(["dem", scene, "--out", killed, "-q", "--from", parent, *own_past], killed, linger=0.0)
checks += 1
expect(not os.path.exists(os.path.join(killed, "summary.json")), "the branch finished before it was killed")
import h5py  # noqa: E402
with h5py.File(os.path.join(killed, "checkpoint.h5"), "r") as f:
    at = int(f.attrs["steps"])
checks += 1
expect(p["steps"] <= at < a["steps"], f"the killed branch's checkpoint is at step {at}, not between its start ({p['steps']}) and end")
run("dem", "--resume", killed, "-q", check=0)
checks += 1
expect(text(os.path.join(ref, "particles_final.csv")) == text(os.path.join(killed, "particles_final.csv")),
       "a resumed branch does not end where the reference does")
checks += 1
expect(load_summary(killed).get("branched_from", {}).get("run") == os.path.abspath(parent),
       "a resumed branch forgets what it started from")
# Resuming a finished run leaves it as it is.
before = {n: text(os.path.join(branch, n)) for n in ("particles.xdmf", "summary.json", "timeseries.csv")}
r = run("dem", "--resume", branch, check=0)
checks += 1
expect("already complete" in r.stdout and all(text(os.path.join(branch, n)) == v for n, v in before.items()),
       f"resuming a finished run changed it: {r.stdout!r}")
finish("cli.branch", checks)
