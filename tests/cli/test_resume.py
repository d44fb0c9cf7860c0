"""Kill a build mid-way (SIGKILL), resume it, and get the uninterrupted results."""
import os
import signal
import subprocess

import h5py
import numpy as np

from common import *  # noqa: F401,F403

scene = os.path.join(CASES, "paper_ss_ground.toml")
# output.interval = 0.04 s: about 1,000 timeseries rows a layer, so the checkpoint keeps its first rows in sealed
# segments of 4,096 (checkpoint.segments/) and the resume reads them back.
args = ["--set", "build.layers=12", "--set", "thermal.history_interval=0.01", "--set", "output.interval=0.04", *FAST]
ref = tmpdir("resume_ref")
run("run", scene, "--out", ref, "-q", *args, check=0)

out = tmpdir("resume_killed")
# Checkpointed after every layer (the reference ran with the default cadence: the outputs must not differ).
p = subprocess.Popen([SINTER, "run", scene, "--out", out, *args, "--checkpoint-share", "1"], stderr=subprocess.PIPE,
                     text=True)
killed_after = None
for line in p.stderr:
    if " done " in line and line.startswith("layer 6/"):
        p.send_signal(signal.SIGKILL)
        killed_after = 6
        break
p.wait()
checks = 1
expect(killed_after is not None and p.returncode == -signal.SIGKILL, f"run was not killed mid-build (rc {p.returncode})")
checks += 1
expect(not os.path.exists(os.path.join(out, "summary.json")), "a killed run left summary.json (looks complete)")
checks += 1
with h5py.File(os.path.join(out, "checkpoint.h5"), "r") as f:
    done = int(f.attrs["layers_done"])
    segments = len(f["timeseries_segments"])
expect(6 <= done < 12, f"checkpoint has {done} layers, expected between 6 and 11")
checks += 1
expect(segments >= 1, f"the checkpoint of {done} layers references {segments} timeseries segments, expected >= 1")

# Sealed segments carry no modification times: the killed run wrote its first segment byte for byte as the
# uninterrupted one did (so a segment written again keeps the checksum every checkpoint recorded).
seg_name = os.path.join("checkpoint.segments", "timeseries_000000.h5")
checks += 1
expect(open(os.path.join(out, seg_name), "rb").read() == open(os.path.join(ref, seg_name), "rb").read(),
       "the first timeseries segment differs in bytes between two runs of the same scene")

# A segment that is damaged, or that is another segment of the run, is refused (exit 2) naming it.
import shutil  # noqa: E402

for case in ("flipped", "swapped"):
    bad = tmpdir(f"resume_segment_{case}")
    shutil.rmtree(bad)
    shutil.copytree(out, bad)
    seg0 = os.path.join(bad, "checkpoint.segments", "timeseries_000000.h5")
    if case == "flipped":
        with open(seg0, "r+b") as f:
            f.seek(2000)
            b = f.read(1)
            f.seek(2000)
            f.write(bytes([b[0] ^ 0xFF]))
        want = "its contents changed after it was written"
    else:
        # the ref run's segment 1 (same run, other rows) in place of segment 0
        shutil.copy(os.path.join(ref, "checkpoint.segments", "timeseries_000001.h5"), seg0)
        want = "is not the segment"
    r = run("run", "--resume", bad, "-q")
    checks += 1
    expect(r.returncode == 2 and "timeseries_000000.h5" in r.stderr and want in r.stderr,
           f"a {case} segment: rc {r.returncode}, {r.stderr.strip()[-300:]}")
    checks += 1
    expect(not os.path.exists(os.path.join(bad, "summary.json")), f"a {case} segment: summary.json written")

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

# A DEM-deposited build (deposition.model = "dem") resumes bit for bit, deposited profiles included; once its
# DEM scene is edited, --resume refuses (exit 2) naming the file, and writes nothing.
import shutil  # noqa: E402

dem_dir = scene_dir()
for name in ("dem_layer_small.toml", "paper_ss_dem_layer.toml"):
    shutil.copy(os.path.join(CASES, name), dem_dir)
dem_build = os.path.join(dem_dir, "paper_ss_dem_layer.toml")
dem_scene = os.path.join(dem_dir, "dem_layer_small.toml")
dem_args = ["--set", "build.layers=5"]
dem_ref = tmpdir("resume_dem_ref")
run("run", dem_build, "--out", dem_ref, "-q", *dem_args, check=0)
dem_out = tmpdir("resume_dem_killed")
p = subprocess.Popen([SINTER, "run", dem_build, "--out", dem_out, *dem_args], stderr=subprocess.PIPE, text=True)
for line in p.stderr:
    if " done " in line and line.startswith("layer 1/"):
        p.send_signal(signal.SIGKILL)
        break
p.wait()
checks += 1
expect(p.returncode == -signal.SIGKILL, f"DEM build was not killed after layer 1 (rc {p.returncode})")
with h5py.File(os.path.join(dem_out, "checkpoint.h5"), "r") as f:
    done = int(f.attrs["layers_done"])
    checks += 1
    expect(1 <= done < 5, f"DEM build checkpoint has {done} layers")
    checks += 1
    expect(f["input_files"].attrs["key_0"] in (b"deposition.scene", "deposition.scene")
           and f["input_files"].attrs["path_0"] in (dem_scene.encode(), dem_scene),
           f"checkpoint does not record the DEM scene: {dict(f['input_files'].attrs)}")
edited = tmpdir("resume_dem_edited")
shutil.rmtree(edited)
shutil.copytree(dem_out, edited)

# The DEM layer the killed run computed is in its dem_layers.h5 (units as attributes).
with h5py.File(os.path.join(dem_out, "dem_layers.h5"), "r") as f:
    checks += 1
    expect(int(f.attrs["layers"]) == 1 and "dem_layer_small.toml" in str(f["layers/0000"].attrs["key"]) and
           f["layers/0000/packing"].attrs["units"] in (b"1", "1") and
           f["layers/0000"].attrs["region_height_units"] in (b"m", "m"),
           f"dem_layers.h5 of the killed run: {dict(f.attrs)}")
# A damaged store is refused before anything runs: exit 2 naming the file; the run is left as it was.
damaged = tmpdir("resume_dem_damaged")
shutil.rmtree(damaged)
shutil.copytree(dem_out, damaged)
with open(os.path.join(damaged, "dem_layers.h5"), "wb") as f:
    f.write(b"not hdf5")
r = run("run", "--resume", damaged, "-q")
checks += 1
expect(r.returncode == 2 and os.path.join(damaged, "dem_layers.h5") in r.stderr and "remove the file" in r.stderr
       and not os.path.exists(os.path.join(damaged, "summary.json")),
       f"resume with a damaged dem_layers.h5: exit {r.returncode}, expected 2 naming the file; {r.stderr}")

run("run", "--resume", dem_out, "-q", check=0)
a, b = load_summary(dem_ref), load_summary(dem_out)
checks += 1
expect(a["layers"] == b["layers"], "DEM build: per-layer results (deposited profiles included) differ after resume")
# The resume took the DEM layer from dem_layers.h5 instead of rerunning the DEM.
checks += 1
expect(a["dem_layers"]["computed"] == 1 and a["dem_layers"]["reused"] == 0 and
       b["dem_layers"]["computed"] == 0 and b["dem_layers"]["reused"] == 1,
       f"DEM layers computed/reused: straight run {a['dem_layers']}, resumed {b['dem_layers']}")
checks += 1
expect(all(l["deposited"]["stats"] is not None for l in b["layers"]), "DEM build: resumed layers lost their statistics")
with h5py.File(os.path.join(dem_ref, "fields.h5"), "r") as f1, h5py.File(os.path.join(dem_out, "fields.h5"), "r") as f2:
    for name in ("packing", "particles", "used", "local_mean", "local_std", "coverage"):
        checks += 1
        expect(np.array_equal(f1["deposition"][name][:], f2["deposition"][name][:]),
               f"DEM build: deposition/{name} differs after resume")

# Edit the DEM scene (a friction coefficient) and resume the copy taken at the kill.
with open(dem_scene) as f:
    text = f.read()
with open(dem_scene, "w") as f:
    f.write(text.replace("friction = 0.3", "friction = 0.35", 1))
with open(os.path.join(edited, "checkpoint.h5"), "rb") as f:
    cp_before = f.read()
r = run("run", "--resume", edited, "-q")
checks += 1
expect(r.returncode == 2, f"resume after editing the DEM scene: exit {r.returncode}, expected 2; stderr: {r.stderr}")
for needle in (dem_scene, "deposition.scene", "changed"):
    checks += 1
    expect(needle in r.stderr, f"resume after editing the DEM scene: message lacks '{needle}': {r.stderr.strip()}")
checks += 1
expect(not os.path.exists(os.path.join(edited, "summary.json")), "a refused resume wrote summary.json")
with open(os.path.join(edited, "checkpoint.h5"), "rb") as f:
    checks += 1
    expect(f.read() == cp_before, "a refused resume rewrote the checkpoint")
# The same file back: the run resumes and ends as the uninterrupted one.
with open(dem_scene, "w") as f:
    f.write(text)
run("run", "--resume", edited, "-q", check=0)
checks += 1
expect(load_summary(edited)["layers"] == a["layers"], "DEM build resumed after restoring the scene differs")
finish("resume", checks)
