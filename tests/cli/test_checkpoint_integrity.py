"""Damaged checkpoints are refused (exit 2) naming what is wrong and the earlier checkpoint that can be used;
--previous-checkpoint resumes from it and finishes as the uninterrupted run. Build and DEM checkpoints alike.

A checkpoint is an HDF5 file whose 512-byte user block holds an integrity header (format, schema, size, CRC-32
of the bytes after it: coupling/checkpoint_file.hpp). Edits that keep the header valid (reseal below) check the
contents' own consistency."""
import os
import shutil

import h5py
import numpy as np

from common import *  # noqa: F401,F403

checks = 0


def crc32(data):
    """The checkpoints' checksum: zlib's CRC-32 (coupling/checkpoint_file.hpp)."""
    import zlib
    return zlib.crc32(data)


def header(path):
    with open(path, "rb") as f:
        return f.read(512).rstrip(b"\0").decode()


def reseal(path, schema=None):
    """Rewrites the integrity header over the file's current bytes (an edit a checksum cannot catch)."""
    data = open(path, "rb").read()
    lines = header(path).splitlines()
    fields = dict(line.split(" ", 1) for line in lines[1:])
    if schema is not None:
        fields["schema"] = str(schema)
    text = (f"{lines[0]}\nformat {fields['format']}\nschema {fields['schema']}\nbytes {len(data)}\n"
            f"crc32 {crc32(data[512:]):08x}\n").encode()
    with open(path, "r+b") as f:
        f.write(text.ljust(512, b"\0"))


def damaged_copy(src, name):
    d = tmpdir(name)
    shutil.rmtree(d)
    shutil.copytree(src, d)
    os.remove(os.path.join(d, "summary.json"))
    return d


def refused(d, cmd, needles, what):
    global checks
    def files():
        return {f: open(os.path.join(d, f), "rb").read() for f in sorted(os.listdir(d))
                if f.startswith("checkpoint") and os.path.isfile(os.path.join(d, f))}
    before = files()
    r = run(cmd, "--resume", d, "-q")
    after = files()
    checks += 1
    expect(r.returncode == 2 and all(n in r.stderr for n in needles),
           f"{what}: exit {r.returncode}, expected 2 and {needles} in: {r.stderr}")
    checks += 1
    expect(before == after and not os.path.exists(os.path.join(d, "summary.json")),
           f"{what}: the refused resume changed the directory")
    return r


# ---- A build: 3 layers, run through. Its checkpoint.previous.h5 is the state after layer 2.
scene = os.path.join(CASES, "paper_ss_ground.toml")
args = ["--set", "build.layers=3", *FAST]
# Every layer's checkpoint (the default writes one only once the layers since the last took 9 times its write).
args_every = [*args, "--checkpoint-share", "1"]
ref = tmpdir("integrity_ref")
run("run", scene, "--out", ref, "-q", *args_every, check=0)
cp, prev = os.path.join(ref, "checkpoint.h5"), os.path.join(ref, "checkpoint.previous.h5")
checks += 1
expect(os.path.exists(prev), "a finished build keeps no previous checkpoint")
with h5py.File(cp, "r") as f, h5py.File(prev, "r") as g:  # the user block does not hide the file from HDF5 readers
    checks += 1
    expect(int(f.attrs["layers_done"]) == 3 and int(g.attrs["layers_done"]) == 2 and int(f.attrs["schema_version"]) == 3,
           f"layers_done {f.attrs['layers_done']} / previous {g.attrs['layers_done']}")
checks += 1
h = header(cp)
expect(h.startswith("sinter checkpoint\nformat sinter-checkpoint-1\nschema 3\n") and
       f"crc32 {crc32(open(cp, 'rb').read()[512:]):08x}" in h, f"integrity header: {h!r}")

# The cadence (--checkpoint-share): at a vanishing share only the first and the last layer are checkpointed, and
# the outputs are those of the run checkpointed after every layer, bitwise.
sparse = tmpdir("integrity_sparse")
run("run", scene, "--out", sparse, "-q", *args, "--checkpoint-share", "1e-6", check=0)
with h5py.File(os.path.join(sparse, "checkpoint.h5"), "r") as f, \
        h5py.File(os.path.join(sparse, "checkpoint.previous.h5"), "r") as g:
    checks += 1
    expect(int(f.attrs["layers_done"]) == 3 and int(g.attrs["layers_done"]) == 1,
           f"--checkpoint-share 1e-6: layers_done {f.attrs['layers_done']} / previous {g.attrs['layers_done']}")
checks += 1
expect(open(os.path.join(sparse, "layers.csv")).read() == open(os.path.join(ref, "layers.csv")).read(),
       "--checkpoint-share changed layers.csv")

# Flipped bytes in the middle: the checksum catches it; the previous checkpoint is named.
d = damaged_copy(ref, "integrity_flip")
size = os.path.getsize(os.path.join(d, "checkpoint.h5"))
with open(os.path.join(d, "checkpoint.h5"), "r+b") as f:
    f.seek(size // 2)
    b = f.read(4)
    f.seek(size // 2)
    f.write(bytes(x ^ 0xFF for x in b))
refused(d, "run", ["changed after it was written", "checkpoint.previous.h5 (layers 1 to 2) is intact",
                   "--previous-checkpoint"], "flipped bytes")
# ... and --previous-checkpoint finishes the build as the uninterrupted one did.
r = run("run", "--resume", d, "--previous-checkpoint", "-q")
a, b = load_summary(ref), load_summary(d) if r.returncode == 0 else {}
checks += 1
expect(r.returncode == 0 and "resuming from" in r.stderr, f"--previous-checkpoint: exit {r.returncode}: {r.stderr}")
for key in ("density_mean", "density_std", "max_temperature", "part_height", "layers_done", "layers"):
    checks += 1
    expect(a.get(key) == b.get(key), f"--previous-checkpoint: {key} differs from the uninterrupted run")
checks += 1
expect(os.path.exists(os.path.join(d, "checkpoint.damaged.h5")) and
       int(h5py.File(os.path.join(d, "checkpoint.h5"), "r").attrs["layers_done"]) == 3,
       "the damaged checkpoint is not kept aside, or the final checkpoint is not the last layer's")

# Truncated (a copy cut short).
d = damaged_copy(ref, "integrity_trunc")
with open(os.path.join(d, "checkpoint.h5"), "r+b") as f:
    f.truncate(size - 1000)
refused(d, "run", ["is truncated", f"{size - 1000} of its {size} bytes", "previous"], "truncated")

# A schema this sinter does not read.
d = damaged_copy(ref, "integrity_schema")
reseal(os.path.join(d, "checkpoint.h5"), schema=99)
refused(d, "run", ["checkpoint schema 99", "reads schemas 1 and 2 to 3"], "wrong schema")

# Schema 2 (every timeseries row inside the checkpoint, no /timeseries_segments) is still read.
d = damaged_copy(ref, "integrity_schema2")
with h5py.File(os.path.join(d, "checkpoint.previous.h5"), "r+") as f:
    del f["timeseries_segments"]
    f.attrs.modify("schema_version", np.int64(2))
os.remove(os.path.join(d, "checkpoint.h5"))  # resumed from the previous one: a stop between its two renames
reseal(os.path.join(d, "checkpoint.previous.h5"), schema=2)
r = run("run", "--resume", d, "-q")
checks += 1
expect(r.returncode == 0 and load_summary(d)["layers"] == load_summary(ref)["layers"],
       f"a schema-2 checkpoint: exit {r.returncode}: {r.stderr[-300:]}")

# Both damaged: the run must start again, and the message says so.
d = damaged_copy(ref, "integrity_both")
for n in ("checkpoint.h5", "checkpoint.previous.h5"):
    with open(os.path.join(d, n), "r+b") as f:
        f.truncate(4096)
refused(d, "run", ["truncated", "checkpoint.previous.h5 is damaged too"], "both damaged")

# Contents edited and resealed: layers_done negative, huge, or an array shortened.
for what, edit, needle in (
        ("negative layers_done", lambda f: f.attrs.modify("layers_done", np.int64(-1)), "layers_done = -1"),
        ("huge layers_done", lambda f: f.attrs.modify("layers_done", np.int64(10**9)), "layers_done = 1000000000"),
        ("shortened /cells/packing", lambda f: (lambda v: (f.__delitem__("cells/packing"),
                                                           f.create_dataset("cells/packing", data=v[:-3])))(
                                                               f["cells/packing"][:]), "differ in length"),
        ("stage code out of range", lambda f: f["timeseries/stage"].__setitem__(0, 77), "stage code 77")):
    d = damaged_copy(ref, "integrity_edit")
    c = os.path.join(d, "checkpoint.h5")
    with h5py.File(c, "r+") as f:
        edit(f)
    reseal(c)
    refused(d, "run", ["its contents are inconsistent", needle], what)

# A checkpoint of schema 1 (before the integrity header: no user block) still resumes.
d = damaged_copy(ref, "integrity_legacy")
c = os.path.join(d, "checkpoint.h5")
with h5py.File(os.path.join(d, "checkpoint.previous.h5"), "r") as src, h5py.File(c + ".v1", "w") as dst:
    for k, v in src.attrs.items():
        dst.attrs[k] = v
    for k in src:
        src.copy(k, dst)
os.replace(c + ".v1", c)
os.remove(os.path.join(d, "checkpoint.previous.h5"))
r = run("run", "--resume", d, "-q")
b = load_summary(d) if r.returncode == 0 else {}
checks += 1
expect(r.returncode == 0 and b.get("layers") == a["layers"], f"schema-1 checkpoint: exit {r.returncode}: {r.stderr}")

# ---- A DEM run: its checkpoints every 6 ms of 60 ms; the last one damaged, the one before resumes it.
dem_scene = os.path.join(SOURCE, "tests", "regression", "dem_small_box.toml")
dref = tmpdir("integrity_dem_ref")
run("dem", dem_scene, "--out", dref, "-q", check=0)
checks += 1
expect(os.path.exists(os.path.join(dref, "checkpoint.previous.h5")), "a DEM run keeps no previous checkpoint")
d = damaged_copy(dref, "integrity_dem_flip")
with open(os.path.join(d, "checkpoint.h5"), "r+b") as f:
    f.seek(4096)
    f.write(b"\x00\x01\x02\x03")
refused(d, "dem", ["changed after it was written", "checkpoint.previous.h5 (t = 0.054 s) is intact",
                   "--previous-checkpoint"], "DEM flipped bytes")
r = run("dem", "--resume", d, "--previous-checkpoint", "-q")
checks += 1
expect(r.returncode == 0, f"DEM --previous-checkpoint: exit {r.returncode}: {r.stderr}")
for f in ("particles_final.csv", "timeseries.csv"):
    checks += 1
    expect(r.returncode == 0 and open(os.path.join(dref, f)).read() == open(os.path.join(d, f)).read(),
           f"DEM --previous-checkpoint: {f} differs from the uninterrupted run")
# A DEM checkpoint whose neighbour list points outside the particles (resealed): refused, not a crash.
d = damaged_copy(dref, "integrity_dem_nbr")
c = os.path.join(d, "checkpoint.h5")
with h5py.File(c, "r+") as f:
    f["nbr"][0] = 1 << 30
reseal(c)
refused(d, "dem", ["its contents are inconsistent", "neighbour index is out of range"], "DEM neighbour index")
# --previous-checkpoint without --resume is bad usage.
r = run("dem", dem_scene, "--out", tmpdir("integrity_usage"), "--previous-checkpoint")
checks += 1
expect(r.returncode == 2 and "applies to --resume only" in r.stderr, f"--previous-checkpoint alone: {r.returncode} {r.stderr}")

finish("checkpoint integrity", checks)
