"""Bad scenes are refused with file, line and key, exit status 2, and nothing written."""
import os
import shutil
import subprocess

from common import *  # noqa: F401,F403

d = scene_dir()
good = '[build]\nlayers = 2\n\n[powder]\nkind = "SS"\n'
cases = {
    # name: (scene text, extra args, strings the message must contain)
    "unknown_key": (good + "\n[thermal.lamp]\npowr = 300\n", [], [":8:", "thermal.lamp.powr", "did you mean"]),
    "wrong_type": ('[build]\nlayers = "two"\n\n[powder]\nkind = "SS"\n', [], [":2:", "build.layers", "expected an integer"]),
    "negative_thickness": (good + "[deposition]\nthickness = -5e-4\n", [], [":7:", "deposition.thickness", "> 0"]),
    "missing_material": ('[build]\nlayers = 2\n\n[powder]\nkind = "PMMA"\n', [], [":5:", "powder.kind", "'PMMA' is not defined"]),
    "missing_required": ("[build]\nlayers = 2\n", [], ["powder.kind", "required key is missing"]),
    "unknown_model": (good + '[thermal]\nmodel = "fv9d"\n', [], [":7:", "unknown model 'fv9d'"]),
    "syntax": ("[build\nlayers = 2\n", [], [":1:", "TOML syntax error"]),
    "bad_set": (good, ["--set", "thermal.lamp.power=-1"], ["--set thermal.lamp.power=-1", "out of range"]),
    "descent_too_large": (good + "[compression]\ndescent = 2e-3\n", [], ["compression.descent"]),
    "pressure_at_fixed_height": (good + '[sintering]\nmodel = "pokluda"\n[sintering.pressure]\nvalue = 5e3\n', [],
                                 ["sintering.pressure.value", "fixed_height", 'mode = "load"']),
    "unknown_ksp": (good + '[thermal]\nmodel = "fv3d"\nksp_type = "cgg"\n', [],
                    ["thermal.ksp_type", "'cgg' is not a PETSc Krylov method"]),
    "unknown_pc": (good + '[thermal]\nmodel = "fv3d"\npc_type = "ilu0"\n', [],
                   ["thermal.pc_type", "'ilu0' is not a PETSc preconditioner"]),
    "missing_lamp_raster": (good + '[thermal]\nmodel = "fv3d"\nlamp.map = "csv"\nlamp.csv = "no_such_raster.csv"\n', [],
                            ["thermal.lamp.csv", "cannot open", "no_such_raster.csv"]),
    "negative_pressure": (good + '[sintering]\nmodel = "pokluda"\n[sintering.pressure]\nmode = "load"\n'
                          'value = [[0, 1e3], [5, -1]]\n', [], ["sintering.pressure.value", ">= 0"]),
    # What cannot run: a history that does not fit in memory (it grew at 400 MB/s until killed), a layer
    # thicker than the printing volume (it ran, with a 1e308 m layer).
    "endless_exposure": (good + "[thermal]\nsintering_time = 1e308\n", [],
                         ["thermal.history_interval", "temperature samples", "GB of memory"]),
    "huge_history": (good + "[thermal]\nsintering_time = 1e6\nhistory_interval = 1e-4\n", [],
                     ["thermal.history_interval", "1e+10 temperature samples", "GB of memory"]),
    # Nested deeper than any scene (toml++ recursed to a stack overflow: tests/fuzz found it).
    "nested_60000_deep": ("[" + ".".join(["a"] * 60000) + "]\n", [], [":1:", "nested more than 64 levels deep"]),
    "layer_thicker_than_printer": (good + "[deposition]\nthickness = 1e308\n", [], [":7:", "deposition.thickness",
                                                                                    "0.05"]),
}
checks = 0
for name, (text, extra, needles) in cases.items():
    path = os.path.join(d, f"{name}.toml")
    with open(path, "w") as f:
        f.write(text)
    out = os.path.join(d, f"out_{name}")
    for cmd in (["run", path, "--out", out, "-q", *extra], ["check", path, *extra]):
        checks += 1
        p = run(*cmd, mpi="fv3d" in text)
        expect(p.returncode == 2, f"{name}: sinter {cmd[0]} exit {p.returncode}, expected 2; stderr: {p.stderr}")
        for n in needles:
            expect(n in p.stderr, f"{name}: message lacks '{n}': {p.stderr.strip()}")
        if name not in ("missing_required", "bad_set", "descent_too_large", "pressure_at_fixed_height",
                        "negative_pressure"):
            expect(path in p.stderr, f"{name}: message does not name the file: {p.stderr.strip()}")
        expect(not os.path.exists(out), f"{name}: output directory was created for a bad scene")

# A material whose conductivity is not positive at some temperature is refused naming the materials file,
# the line and the key (it used to pass and stop the solver inside CVODE's right-hand side, exit 1).
mat = open(os.path.join(CASES, "materials.toml")).read()
bad_k = mat.replace("conductivity = [[298.15, 0.15], [373.15, 0.16], [573.15, 0.16]]",
                    "conductivity = [[298.15, 0.15], [373.15, 0.0], [573.15, 0.16]]")
expect(bad_k != mat, "cases/materials.toml's PS conductivity changed: update this check")
mdir = os.path.join(d, "bad_material")
os.makedirs(mdir)
with open(os.path.join(mdir, "materials.toml"), "w") as f:
    f.write(bad_k)
line = bad_k.splitlines().index("conductivity = [[298.15, 0.15], [373.15, 0.0], [573.15, 0.16]]") + 1
with open(os.path.join(mdir, "scene.toml"), "w") as f:
    f.write(good)
for cmd in (["run", os.path.join(mdir, "scene.toml"), "--out", os.path.join(mdir, "out"), "-q"],
            ["check", os.path.join(mdir, "scene.toml")]):
    checks += 1
    p = run(*cmd)
    expect(p.returncode == 2 and f"materials.toml:{line}:" in p.stderr and "solids.PS.conductivity" in p.stderr and
           "curve value 0 (at x = 373.15) is out of range, expected > 0 W/(m K)" in p.stderr and
           not os.path.exists(os.path.join(mdir, "out")), f"zero conductivity, sinter {cmd[0]}: rc {p.returncode}: {p.stderr}")

# The fv3d lamp raster is read relative to the scene file, from any working directory, and its bytes are
# part of the scene hash (a resume then refuses an edited raster, as for the deposition files).
rdir = os.path.join(d, "raster")
os.makedirs(rdir)
shutil.copy(os.path.join(CASES, "materials.toml"), rdir)
with open(os.path.join(rdir, "scene.toml"), "w") as f:
    f.write(good + '[thermal]\nmodel = "fv3d"\nlamp.map = "csv"\nlamp.csv = "lamp.csv"\n')
hashes = []
for raster in ("1 1\n1 1\n", "1 2\n1 1\n"):
    with open(os.path.join(rdir, "lamp.csv"), "w") as f:
        f.write(raster)
    p = subprocess.run([SINTER, "check", os.path.join(rdir, "scene.toml")], capture_output=True, text=True, cwd="/",
                       env=MPI_ENV)
    hashes.append(p.stdout.strip().rsplit(" ", 1)[-1] if p.returncode == 0 else None)
    checks += 1
    expect(p.returncode == 0 and "valid" in p.stdout, f"raster beside the scene, run from /: rc {p.returncode}: {p.stderr}")
checks += 1
expect(None not in hashes and hashes[0] != hashes[1], f"the raster's bytes must change the scene hash: {hashes}")

# A good scene checks clean and writes nothing.
path = os.path.join(d, "good.toml")
with open(path, "w") as f:
    f.write(good)
checks += 1
p = run("check", path, check=0)
expect("valid" in p.stdout, "check of a good scene does not say valid")

# What is not a scene file is refused before it is read: a directory, a device that never ends, a missing file.
for path, needle in ((d, "is a directory, not a scene file"), ("/dev/zero", "is not a regular file"),
                     (os.path.join(d, "nope.toml"), "no such file")):
    for cmd in (["run", path, "--out", os.path.join(d, "not_a_scene_out"), "-q"], ["check", path], ["dem", path, "--out",
                os.path.join(d, "not_a_scene_out")]):
        checks += 1
        p = subprocess.run([SINTER, *cmd], capture_output=True, text=True, timeout=20)
        expect(p.returncode == 2 and needle in p.stderr and not os.path.exists(os.path.join(d, "not_a_scene_out")),
               f"sinter {' '.join(cmd)}: rc {p.returncode}: {p.stderr}")

# Command-line values that cannot mean what they say: an unknown command, a --set whose value spans lines (the
# rest used to be dropped silently), a non-finite --vary bound, one key varied twice (one axis was never applied).
regression = os.path.join(SOURCE, "tests", "regression", "layers_01.toml")
sweep_out = os.path.join(d, "bad_sweep")
for args, needle in ((["tomography", "foo"], "unknown command 'tomography'"),
                     (["check", regression, "--set", "thermal.lamp.power=300\nbuild.layers=7"], "holds a line break"),
                     (["sweep", regression, "--vary", "thermal.lamp.power=300:inf:3", "--out", sweep_out, "-q"],
                      "'inf' is not a finite number"),
                     (["sweep", regression, "--vary", "thermal.lamp.power=300:400:2", "--vary",
                       "thermal.lamp.power=500,600", "--out", sweep_out, "-q"], "varied twice")):
    checks += 1
    p = run(*args)
    expect(p.returncode == 2 and needle in p.stderr and not os.path.exists(sweep_out),
           f"sinter {' '.join(args)}: rc {p.returncode}: {p.stderr}")

# Before it starts, a run states what it will need; above --warn-memory it warns. The estimate is the memory
# the run takes: the growth of the peak resident size between a 20 s and a 20,000 s exposure (a history 500
# times longer) is the growth of the estimate within 10 % (not under AddressSanitizer, whose shadow memory
# and allocator change the figure).
sizes = []
for exposure in ("20", "2e4"):
    out = os.path.join(d, f"estimate_{exposure}")
    child = subprocess.Popen([SINTER, "run", regression, "--out", out, "--set", "build.layers=1", "--set",
                              f"thermal.sintering_time={exposure}", "--warn-memory", "1e8"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    err = child.stderr.read()
    _, status, usage = os.wait4(child.pid, 0)  # this child's own peak resident size
    child.returncode = os.waitstatus_to_exitcode(status)
    est = load_summary(out)["estimate"]["memory_bytes"] if child.returncode == 0 else 0
    sizes.append((usage.ru_maxrss * 1024, est))  # KiB -> bytes
    checks += 1
    expect(child.returncode == 0 and "needs about" in err and (("warning: the run needs about" in err) == (est > 1e8)),
           f"estimate of a {exposure} s exposure: rc {child.returncode}, estimate {est}: {err}")
if b"asan" not in subprocess.run(["ldd", SINTER], capture_output=True).stdout:
    grown, estimated = sizes[1][0] - sizes[0][0], sizes[1][1] - sizes[0][1]
    checks += 1
    expect(abs(grown - estimated) <= 0.1 * estimated,
           f"memory estimate: grew by {grown / 1e6:.1f} MB, estimated {estimated / 1e6:.1f} MB")
    print(f"memory: grew by {grown / 1e6:.1f} MB, estimated {estimated / 1e6:.1f} MB")

# A megabyte-long unknown key (a corrupted or hostile file) is refused as any other, its message cut to the key's
# first 120 characters and its length; the nearest-key guess skips candidates whose length alone rules them out
# (before: 2 s in Release, over 20 s under ASan, and the whole key in the message).
big = os.path.join(tmpdir("bad_big_key"), "big_key.toml")
with open(big, "w") as f:
    f.write('[scene]\nname = "x"\n[build]\n' + "k" * (1 << 20) + " = 1\n")
try:
    r = subprocess.run([SINTER, "run", big, "--out", big + ".out"], capture_output=True, text=True, timeout=60)
    checks += 1
    expect(r.returncode == 2 and "unknown key" in r.stderr and "(1048582 characters)" in r.stderr and
           len(r.stderr) < 1000 and not os.path.exists(big + ".out"),
           f"a 1 MiB unknown key: rc {r.returncode}, {len(r.stderr)} characters of message")
except subprocess.TimeoutExpired:
    checks += 1
    expect(False, "a 1 MiB unknown key: no answer within 60 s")

# Usage errors are exit status 2 too.
checks += 1
expect(run("run").returncode == 2, "sinter run without arguments must exit 2")
finish("bad_scenes", checks)
