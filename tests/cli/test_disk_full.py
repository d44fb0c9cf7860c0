"""A full disk: a run into a small tmpfs stops with exit 1 and a message that names the intact checkpoint (no
crash, no stale temporary), and once space is freed `--resume` ends exactly where an uninterrupted run does.
For `sinter dem` (snapshots fill the disk mid-run) and `sinter run` (a 20-layer build whose second checkpoint
does not fit). Needs to mount a tmpfs (root); reports itself skipped (exit 77) where it cannot."""
import filecmp
import json
import os
import subprocess
import sys
import tempfile

from common import *  # noqa: F401,F403

mounts = []


def small_disk(size):
    d = tempfile.mkdtemp(prefix="sinter_diskfull_")
    if subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", d], capture_output=True).returncode != 0:
        print("cannot mount a tmpfs here (not root?): skipped")
        sys.exit(77)
    mounts.append(d)
    return d


checks = 0
try:
    mnt = small_disk("1600k")
    # sinter dem: a 0.68 MB checkpoint every 0.02 s and a snapshot every 0.002 s in 1.6 MB.
    scene = os.path.join(CASES, "printer_reduced.toml")
    dem_args = ["--set", "granular.checkpoint_interval=0.02", "--set", "granular.snapshot_interval=0.002"]
    out = os.path.join(mnt, "dem")
    r = run("dem", scene, "--out", out, "-q", *dem_args)
    checks += 1
    expect(r.returncode == 1 and "failed" in r.stderr and "checkpoint.h5 (t = " in r.stderr and "is intact" in r.stderr
           and f"sinter dem --resume {out}" in r.stderr, f"dem on a full disk: rc {r.returncode}: {r.stderr}")
    checks += 1
    expect(not [f for f in os.listdir(out) if ".tmp." in f], f"temporaries left: {os.listdir(out)}")
    subprocess.run(["mount", "-o", "remount,size=64M", mnt], check=True)
    run("dem", "--resume", out, "-q", check=0)
    ref = tmpdir("diskfull_dem_ref")
    run("dem", scene, "--out", ref, "-q", *dem_args, check=0)
    for f in ("particles_final.csv", "timeseries.csv"):
        checks += 1
        expect(filecmp.cmp(os.path.join(ref, f), os.path.join(out, f), shallow=False),
               f"dem resumed after the full disk: {f} differs from the uninterrupted run")

    # sinter run: the first checkpoint fits in 60 kB, the second does not.
    mnt = small_disk("60k")
    scene = os.path.join(SOURCE, "tests", "regression", "layers_20.toml")
    out = os.path.join(mnt, "run")
    r = run("run", scene, "--out", out, "-q")
    checks += 1
    expect(r.returncode == 1 and "(disk full or an I/O error)" in r.stderr and "(layers 1 to 1) is intact" in r.stderr
           and f"sinter run --resume {out}" in r.stderr, f"run on a full disk: rc {r.returncode}: {r.stderr}")
    checks += 1
    expect(not os.path.exists(os.path.join(out, "summary.json")), "a summary.json was written for an unfinished build")
    subprocess.run(["mount", "-o", "remount,size=64M", mnt], check=True)
    run("run", "--resume", out, "-q", check=0)
    ref = tmpdir("diskfull_run_ref")
    run("run", scene, "--out", ref, "-q", check=0)
    a, b = json.load(open(os.path.join(ref, "summary.json"))), json.load(open(os.path.join(out, "summary.json")))
    for k in ("density_mean", "density_std", "max_temperature", "part_height", "layers_done"):
        checks += 1
        expect(a[k] == b[k], f"run resumed after the full disk: {k} {b[k]} against {a[k]} uninterrupted")
finally:
    for d in mounts:
        subprocess.run(["umount", d])
finish("cli.disk_full", checks)
