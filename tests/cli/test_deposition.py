"""The DEM hand-off from the command line: deposition.model = "dem" and "library", sinter deposition-library.
Bad input (a missing DEM scene or library file, a missing library entry, a bad library scene) exits 2 naming
the file and the key, and writes nothing."""
import json
import os
import shutil
import subprocess

from common import *  # noqa: F401,F403

import h5py
import numpy as np

d = scene_dir()
shutil.copy(os.path.join(CASES, "dem_layer_small.toml"), d)
checks = 0

BUILD = ('[build]\nlayers = 1\ncells_per_layer = 10\n[powder]\nkind = "{kind}"\n[deposition]\n{dep}\n'
         '[thermal]\nsintering_time = 2.0\ncooling_time = 2.0\n')
DEM = ('model = "dem"\nscene = "{scene}"\nregion_radius = 0.0085\nregion_height = 0.006\n'
       'container_radius = 0.0085\n{extra}')
LIB = 'model = "library"\nfile = "{file}"\nkappa = {kappa}\ng_level = {g}\n'


def scene(name, text):
    path = os.path.join(d, name + ".toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def refused(name, path, needles, commands=("run", "check")):
    global checks
    out = os.path.join(d, "out_" + name)
    for c in commands:
        checks += 1
        args = ["run", path, "--out", out, "-q"] if c == "run" else ["check", path]
        p = run(*args)
        expect(p.returncode == 2, f"{name}: sinter {c} exit {p.returncode}, expected 2; stderr: {p.stderr}")
        for n in needles:
            expect(n in p.stderr, f"{name}: sinter {c} message lacks '{n}': {p.stderr.strip()}")
        expect(not os.path.exists(out), f"{name}: output directory written for bad input")


# A DEM scene file that does not exist: the key and the file (resolved next to the build scene).
p = scene("no_dem", BUILD.format(kind="SS", dep=DEM.format(scene="nope.toml", extra="")))
refused("no_dem", p, ["deposition.scene", os.path.join(d, "nope.toml"), p])

# A DEM scene with a bad key: its file, line and key.
with open(os.path.join(d, "bad_dem.toml"), "w") as f:
    f.write(open(os.path.join(d, "dem_layer_small.toml")).read().replace("friction = 0.3", "fricton = 0.3"))
p = scene("bad_dem_build", BUILD.format(kind="SS", dep=DEM.format(scene="bad_dem.toml", extra="")))
refused("bad_dem", p, [os.path.join(d, "bad_dem.toml") + ":", "granular.pairs.PS_PS.fricton"], commands=("check",))

# A printing region above the bed: its bins are empty, refused naming the bin and the DEM scene. The bed is
# half the small layer's spheres inserted below 25 mm and stopped after 0.05 s, a fifth of its settling: none
# can reach the region at 30 mm, and the refusal needs a bed, not a settled one.
with open(os.path.join(d, "dem_short.toml"), "w") as f:
    f.write(open(os.path.join(d, "dem_layer_small.toml")).read().replace("time = 0.25", "time = 0.05")
            .replace("z_max = 0.05", "z_max = 0.025").replace("count = 300", "count = 150"))
p = scene("above", BUILD.format(kind="SS", dep=DEM.format(scene="dem_short.toml",
                                                          extra="region_bottom = 0.03\n")))
refused("above", p, ["holds no particle", "dem_short.toml", "region_bottom"], commands=("run",))
# The same with a DEM run per layer: layer 1's empty region is refused before anything is written, as with
# one run.
p = scene("above_every_layer", BUILD.format(kind="SS", dep=DEM.format(scene="dem_short.toml",
                                                                      extra='region_bottom = 0.03\nrerun = "every_layer"\n')))
refused("above_every_layer", p, ["holds no particle", "dem_short.toml", "region_bottom"], commands=("run",))

# sinter check builds the DEM scene (walls, insertion, time-step check) but does not run it: a scene whose dt
# the check would refuse is refused by both commands; one that only blows up when stepped (dt 100x the safe
# step, its check off) is valid to `check` and fails `run` with the DEM's diagnosis (exit 1).
with open(os.path.join(d, "dem_coarse_dt.toml"), "w") as f:
    f.write(open(os.path.join(d, "dem_layer_small.toml")).read().replace("dt = 3e-6", "dt = 3e-4"))
p = scene("coarse_dt", BUILD.format(kind="SS", dep=DEM.format(scene="dem_coarse_dt.toml", extra="")))
refused("coarse_dt", p, ["dem_coarse_dt.toml", "dt"])
with open(os.path.join(d, "dem_unchecked_dt.toml"), "w") as f:
    f.write(open(os.path.join(d, "dem_coarse_dt.toml")).read().replace("[granular]\n", "[granular]\ncheck_time_step = false\n"))
# A descent deeper than the deposited layer (1 mm) needs no DEM bed to be refused: check refuses it too.
p = scene("deep_descent", BUILD.format(kind="SS", dep=DEM.format(scene="dem_layer_small.toml", extra="")) +
          "[compression]\ndescent = 0.002\n")
refused("deep_descent", p, ["compression.descent", "deposited thickness"], commands=("check",))
p = scene("unchecked_dt", BUILD.format(kind="SS", dep=DEM.format(scene="dem_unchecked_dt.toml", extra="")))
r = run("check", p)
checks += 1
expect(r.returncode == 0 and "valid" in r.stdout and "built, not run" in r.stdout, f"check of a DEM build that only fails when run: exit {r.returncode}, {r.stderr}")
r = run("run", p, "--out", os.path.join(d, "out_unchecked_dt"), "-q")
checks += 1
expect(r.returncode == 1 and "DEM blow-up" in r.stderr, f"run of a DEM build whose dt is 100x too large: exit {r.returncode}, {r.stderr}")

# every_layer (and a library of several layers) offset the insertion's seed: a scene listing its particles has none.
listed = open(os.path.join(d, "dem_layer_small.toml")).read()
listed = listed[:listed.index("[granular.insert]")] + listed[listed.index("[granular.types.PS]"):]
listed = listed.replace("[granular]\n", "[granular]\nparticles = [[0.0, 0.0, 0.001, 0, 0, 0, 0, 0, 0, 0.001, 1]]\n")
with open(os.path.join(d, "listed.toml"), "w") as f:
    f.write(listed)
p = scene("every_layer", BUILD.format(kind="SS", dep=DEM.format(scene="listed.toml", extra='rerun = "every_layer"\n')))
refused("every_layer", p, ["deposition.rerun", "listed.toml", "[granular.insert]"], commands=("check",))

# The library: one (kappa, g) entry.
lib = os.path.join(d, "lib.h5")
lib_scene = os.path.join(d, "library.toml")
with open(lib_scene, "w") as f:
    f.write('[library]\ndem_scene = "dem_layer_small.toml"\npowder_kind = "SS"\nkappa = [0.0]\ng_levels = [1.0]\n'
            'bins = 10\nregion_radius = 0.0085\nregion_height = 0.006\ncontainer_radius = 0.0085\n')
checks += 1
p = run("deposition-library", lib_scene, "--out", lib, "-q", check=0)
with h5py.File(lib) as f:
    e = f["entries/0000"]
    checks += 1
    expect(e["packing"].attrs["units"] == b"1" or e["packing"].attrs["units"] == "1", "packing has no units")
    expect(e.attrs["kappa_units"] in (b"J/m^3", "J/m^3"), "kappa has no units")
    expect(e.attrs["region_radius_units"] in (b"m", "m"), "region radius has no units")
    stored = e["packing"][:]
    expect(len(stored) == 10 and np.all(stored > 0.4) and np.all(stored < 0.65), f"library profile {stored}")
    expect(int(e["particles"][:].sum()) == int(e.attrs["region_particles"]), "per-bin particle counts do not add up")

# A build from the library, run from another directory (paths are relative to the build scene), equals the
# direct dem deposition's deposited packing exactly.
p_lib = scene("from_lib", BUILD.format(kind="SS", dep=LIB.format(file="lib.h5", kappa=0.0, g=1.0)))
p_dem = scene("from_dem", BUILD.format(kind="SS", dep=DEM.format(scene="dem_layer_small.toml", extra="")))
outs = {}
for name, path in (("lib", p_lib), ("dem", p_dem)):
    checks += 1
    outs[name] = os.path.join(d, "run_" + name)
    r = subprocess.run([SINTER, "run", os.path.relpath(path, "/"), "--out", outs[name], "-q"], cwd="/",
                       capture_output=True, text=True)
    expect(r.returncode == 0, f"{name}: exit {r.returncode}: {r.stderr}")
s_lib, s_dem = load_summary(outs["lib"]), load_summary(outs["dem"])
checks += 1
expect(s_lib["layers"][0]["packing_deposited"] == s_dem["layers"][0]["packing_deposited"],
       f"library {s_lib['layers'][0]['packing_deposited']} != dem {s_dem['layers'][0]['packing_deposited']}")
expect(abs(s_lib["layers"][0]["packing_deposited"] - stored.mean()) < 1e-15, "deposited packing is not the profile mean")
# The deposited profile and its statistics, as the library stored them, in both runs' outputs.
checks += 1
expect(s_lib["layers"][0]["deposited"] == s_dem["layers"][0]["deposited"],
       "library and dem builds' deposited profiles or statistics differ")
dep0 = s_lib["layers"][0]["deposited"]
expect(dep0["packing"] == [float(x) for x in stored], f"library build's deposited profile {dep0['packing']} != stored {stored}")
with h5py.File(lib) as f:
    e = f["entries/0000"]
    for name in ("particles", "used", "local_mean", "local_std", "coverage"):
        checks += 1
        expect(dep0["stats"][name] == e[name][:].tolist(), f"library build's stats.{name} != the library entry's")
# The resolved scene names the DEM scene and the library by their absolute paths: a resumed run finds them.
checks += 1
with open(os.path.join(outs["dem"], "scene.resolved.toml")) as f:
    expect(os.path.join(d, "dem_layer_small.toml") in f.read(),
           "scene.resolved.toml does not name the DEM scene by its absolute path")
checks += 1
with open(os.path.join(outs["lib"], "scene.resolved.toml")) as f:
    expect(lib in f.read(), "scene.resolved.toml does not name the library by its absolute path")
r = run("run", "--resume", outs["lib"])
expect(r.returncode == 0, f"resume of a library build: exit {r.returncode}: {r.stderr}")

# Entries the file does not hold: the key, the file and what it holds.
holds = "SS kappa=0 J/m^3 g=1 (1 layer)"
p = scene("no_kappa", BUILD.format(kind="SS", dep=LIB.format(file="lib.h5", kappa=7.0, g=1.0)))
refused("no_kappa", p, ["deposition.file", lib, "kappa=7", "deposition.kappa", holds])
p = scene("no_g", BUILD.format(kind="SS", dep=LIB.format(file="lib.h5", kappa=0.0, g=-1.0)))
refused("no_g", p, ["g=-1", holds])
p = scene("no_kind", BUILD.format(kind="RS", dep=LIB.format(file="lib.h5", kappa=0.0, g=1.0)))
refused("no_kind", p, ["powder.kind RS", holds])
p = scene("no_file", BUILD.format(kind="SS", dep=LIB.format(file="absent.h5", kappa=0.0, g=1.0)))
refused("no_file", p, ["deposition.file", os.path.join(d, "absent.h5")])
p = scene("not_lib", BUILD.format(kind="SS", dep=LIB.format(file="library.toml", kappa=0.0, g=1.0)))
refused("not_lib", p, ["deposition.file", lib_scene])

# Bad library scenes: exit 2, file and key named, no library written.
bad = {
    "missing_dem": ('[library]\ndem_scene = "gone.toml"\npowder_kind = "SS"\n', ["library.dem_scene", "gone.toml"]),
    "unknown_key": ('[library]\ndem_scene = "dem_layer_small.toml"\npowder_kind = "SS"\nkapa = [1.0]\n',
                    [":4:", "library.kapa", "unknown key"]),
    "bad_pair": ('[library]\ndem_scene = "dem_layer_small.toml"\npowder_kind = "SS"\nkappa_pairs = ["PS_Al"]\n',
                 ["library.kappa_pairs", "PS_Al", "PS_PS"]),
    "no_kind": ('[library]\ndem_scene = "dem_layer_small.toml"\n', ["library.powder_kind", "required"]),
    "negative_kappa": ('[library]\ndem_scene = "dem_layer_small.toml"\npowder_kind = "SS"\nkappa = [0.0, -1.0]\n',
                       [":4:", "library.kappa", "out of range", ">= 0"]),
    "kappa_not_list": ('[library]\ndem_scene = "dem_layer_small.toml"\npowder_kind = "SS"\nkappa = 1e3\n',
                       ["library.kappa", "expected a list of numbers"]),
    "empty_g": ('[library]\ndem_scene = "dem_layer_small.toml"\npowder_kind = "SS"\ng_levels = []\n',
                ["library.g_levels", "at least 1"]),
    "layers_without_insert": ('[library]\ndem_scene = "listed.toml"\npowder_kind = "SS"\nlayers = 2\n',
                              ["library.layers", "[granular.insert]"]),
}
for name, (text, needles) in bad.items():
    checks += 1
    path = os.path.join(d, f"lib_{name}.toml")
    with open(path, "w") as f:
        f.write(text)
    out = os.path.join(d, f"lib_{name}.h5")
    r = run("deposition-library", path, "--out", out, "-q")
    expect(r.returncode == 2, f"library {name}: exit {r.returncode}, expected 2; stderr: {r.stderr}")
    for n in needles + [path]:
        expect(n in r.stderr, f"library {name}: message lacks '{n}': {r.stderr.strip()}")
    expect(not os.path.exists(out), f"library {name}: a library file was written for bad input")
    # sinter check plans the library as deposition-library does: the same refusal, before anything runs.
    checks += 1
    c = run("check", path)
    expect(c.returncode == 2 and all(n in c.stderr for n in needles + [path]),
           f"sinter check library {name}: exit {c.returncode}, expected 2 naming {needles}; stderr: {c.stderr}")

# sinter check on a good library scene: valid, every DEM run's scene built; --set is refused (the library
# command takes none).
checks += 2
c = run("check", lib_scene)
expect(c.returncode == 0 and "valid deposition library scene, DEM runs: 1 " in c.stdout,
       f"sinter check {lib_scene}: exit {c.returncode}: {c.stdout}{c.stderr}")
c = run("check", lib_scene, "--set", "library.layers=2")
expect(c.returncode == 2 and "--set" in c.stderr, f"sinter check library --set: exit {c.returncode}: {c.stderr}")

# An output directory that does not exist is refused before any DEM run.
checks += 1
r = run("deposition-library", lib_scene, "--out", os.path.join(d, "no_such_dir", "lib.h5"), "-q")
expect(r.returncode == 2 and "no_such_dir" in r.stderr, f"library into a missing directory: exit {r.returncode}: {r.stderr}")

# The shipped case runs (one DEM run, three layers): every layer deposits the same DEM profile, which the
# paper's 1/2 compression presses to the escape pressure (the compaction law: between the deposit and the
# deposit over 1 - a, a = 0.0284), the rest escaping; kept + escaped = deposited.
checks += 1
out = os.path.join(d, "case")
r = run("run", os.path.join(CASES, "paper_ss_dem_layer.toml"), "--out", out, "-q")
expect(r.returncode == 0, f"cases/paper_ss_dem_layer.toml: exit {r.returncode}: {r.stderr}")
if r.returncode == 0:
    layers = load_summary(out)["layers"]
    expect(len(layers) == 3, "the case did not print 3 layers")
    dep = [l["packing_deposited"] for l in layers]
    expect(dep[0] == dep[1] == dep[2] and 0.5 < dep[0] < 0.6, f"deposited packing per layer {dep}")
    expect(all(dep[0] < l["packing_compressed"] < dep[0] / (1 - 0.0284) and l["compaction_pressure"] == 8870.0
               for l in layers),
           f"compression did not press to the escape pressure: {[l['packing_compressed'] for l in layers]}")
    esc = [1.0 - l["packing_compressed"] * 0.5 / dep[0] for l in layers]
    expect(all(abs(l["escaped_solid_fraction"] - e) < 1e-12 for l, e in zip(layers, esc)),
           f"escaped fraction {[l['escaped_solid_fraction'] for l in layers]} != {esc}")
    # The deposited profile and its statistics, per layer, with units.
    summary = load_summary(out)
    checks += 1
    units = summary["units"]["deposited"]
    expect(units["cell_thickness"].startswith("m") and units["packing"].startswith("1")
           and all(k in units for k in ("cells", "particles", "used", "local_mean", "local_std", "coverage")),
           f"summary.json units of the deposited profile: {units}")
    for l in layers:
        checks += 1
        dl = l["deposited"]
        expect(dl["cells"] == 10 and len(dl["packing"]) == 10 and abs(dl["cell_thickness"] - 1e-4) < 1e-18
               and l["thickness_deposited"] == 1000e-6,
               f"layer {l['index']}: deposited profile shape {dl['cells']}, {dl['cell_thickness']}")
        expect(abs(sum(dl["packing"]) / 10 - l["packing_deposited"]) < 1e-15,
               f"layer {l['index']}: profile mean {sum(dl['packing']) / 10} != packing_deposited {l['packing_deposited']}")
        expect(min(dl["packing"]) < max(dl["packing"]), f"layer {l['index']}: the DEM profile is flat: {dl['packing']}")
        st = dl["stats"]
        expect(st is not None and all(len(st[k]) == 10 for k in st), f"layer {l['index']}: statistics {st}")
        if st is not None:
            expect(all(0 <= u <= n for u, n in zip(st["used"], st["particles"])) and sum(st["particles"]) > 0,
                   f"layer {l['index']}: used {st['used']} / particles {st['particles']}")
            # The region is the container's cross-section: every bin is tessellated but for the 256-gon's
            # approximation of the disc (measured 1 - 1.1e-6).
            expect(all(abs(c - 1.0) < 1e-5 for c in st["coverage"]), f"coverage {st['coverage']}")
    checks += 1
    expect(layers[0]["deposited"] == layers[1]["deposited"] == layers[2]["deposited"],
           "rerun = once: the layers' deposited profiles differ")
    with h5py.File(os.path.join(out, "fields.h5")) as f:
        g = f["deposition"]
        for name in ("layer", "cell", "thickness", "packing", "particles", "used", "local_mean", "local_std", "coverage"):
            checks += 1
            expect(name in g and len(g[name]) == 30 and "units" in g[name].attrs,
                   f"fields.h5 deposition/{name} missing, not 3 x 10 or without units")
        checks += 1
        expect(g["layer"][:].tolist() == [k for k in (1, 2, 3) for _ in range(10)]
               and g["cell"][:].tolist() == list(range(1, 11)) * 3, "fields.h5 deposition/layer, cell indices")
        expect(g["packing"][:].tolist() == [x for l in layers for x in l["deposited"]["packing"]]
               and g["particles"][:].tolist() == [x for l in layers for x in l["deposited"]["stats"]["particles"]],
               "fields.h5 deposition/ differs from summary.json")
        expect(g["thickness"].attrs["units"] in (b"m", "m"), "deposition/thickness is not in m")

# The library's bytes are in the scene hash: once the file changes, --resume refuses naming it.
with h5py.File(lib, "a") as f:
    f.attrs["edited"] = "yes"
checks += 1
r = run("run", "--resume", outs["lib"])
expect(r.returncode == 2 and lib in r.stderr and "deposition.file" in r.stderr,
       f"resume after the library changed: exit {r.returncode}: {r.stderr}")

finish("deposition", checks)
