"""Kill a build mid-way (SIGKILL), resume it, and get the uninterrupted results."""
import os
import signal
import subprocess

import h5py
import numpy as np

from common import *  # noqa: F401,F403

scene = os.path.join(CASES, "paper_ss_ground.toml")
args = ["--set", "build.layers=12", "--set", "thermal.history_interval=0.01", *FAST]
ref = tmpdir("resume_ref")
run("run", scene, "--out", ref, "-q", *args, check=0)

out = tmpdir("resume_killed")
p = subprocess.Popen([SINTER, "run", scene, "--out", out, *args], stderr=subprocess.PIPE, text=True)
killed_after = None
for line in p.stderr:
    if " done " in line and line.startswith("layer 4/"):
        p.send_signal(signal.SIGKILL)
        killed_after = 4
        break
p.wait()
checks = 1
expect(killed_after is not None and p.returncode == -signal.SIGKILL, f"run was not killed mid-build (rc {p.returncode})")
checks += 1
expect(not os.path.exists(os.path.join(out, "summary.json")), "a killed run left summary.json (looks complete)")
checks += 1
with h5py.File(os.path.join(out, "checkpoint.h5"), "r") as f:
    done = int(f.attrs["layers_done"])
expect(4 <= done < 12, f"checkpoint has {done} layers, expected between 4 and 11")

run("run", "--resume", out, "-q", check=0)
a, b = load_summary(ref), load_summary(out)
checks += 1
expect(b["resumed"] is True, "resumed run does not say so")
for key in ("density_mean", "density_std", "max_temperature", "part_height", "build_time", "layers_done", "solver"):
    checks += 1
    expect(a[key] == b[key], f"{key}: uninterrupted {a[key]} vs resumed {b[key]}")
checks += 1
expect(a["layers"] == b["layers"], "per-layer results differ after resume")
with open(os.path.join(ref, "timeseries.csv")) as f1, open(os.path.join(out, "timeseries.csv")) as f2:
    checks += 1
    expect(f1.read() == f2.read(), "timeseries.csv differs after resume")
with h5py.File(os.path.join(ref, "fields.h5"), "r") as f1, h5py.File(os.path.join(out, "fields.h5"), "r") as f2:
    for name in ("density", "temperature", "neck_ratio", "peak_temperature"):
        checks += 1
        expect(np.array_equal(f1["fields"][name][:], f2["fields"][name][:]), f"fields/{name} differs after resume")
finish("resume", checks)
