"""Every scene users are given in cases/ is valid: `sinter check` accepts it (exit 0, naming the file), and the
deposition scenes are exactly what their generator, bench/deposition/make_cases.py, writes, so that a scene
edited by hand or a generator changed without regenerating is caught, naming the file and its first
differing line."""
import glob
import os
import subprocess
import sys
import tempfile

from common import CASES, SOURCE, expect, finish, run

checks = 0

scenes = sorted(f for f in glob.glob(os.path.join(CASES, "*.toml")) if os.path.basename(f) != "materials.toml")
expect(len(scenes) >= 10, f"cases/ holds {len(scenes)} scenes, expected at least 10")
for scene in scenes:
    # A scene whose thermal model starts MPI runs with LeakSanitizer off (common.MPI_ENV says why).
    p = run("check", scene, mpi='"fv3d"' in open(scene).read())
    checks += 2
    expect(p.returncode == 0, f"sinter check {os.path.basename(scene)}: exit {p.returncode}\n{p.stdout}{p.stderr}")
    expect(os.path.basename(scene) in p.stdout, f"sinter check {os.path.basename(scene)}: the report does not name it: {p.stdout!r}")

with tempfile.TemporaryDirectory(prefix="sinter_cases_") as tmp:
    g = subprocess.run([sys.executable, os.path.join(SOURCE, "bench", "deposition", "make_cases.py"), tmp],
                       capture_output=True, text=True)
    expect(g.returncode == 0, f"make_cases.py: exit {g.returncode}: {g.stderr}")
    written = sorted(glob.glob(os.path.join(tmp, "*.toml")))
    expect(len(written) >= 8, f"make_cases.py wrote {len(written)} scenes, expected 8")
    for new in written:
        name = os.path.basename(new)
        committed = os.path.join(CASES, name)
        if not os.path.exists(committed):
            expect(False, f"cases/{name}: written by make_cases.py but not in cases/")
            continue
        checks += 1
        a, b = open(committed).read().splitlines(), open(new).read().splitlines()
        diff = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), None if len(a) == len(b) else min(len(a), len(b)))
        expect(diff is None, f"cases/{name} differs from make_cases.py's at line {(diff or 0) + 1}: "
               f"{a[diff] if diff is not None and diff < len(a) else '<end>'!r} against "
               f"{b[diff] if diff is not None and diff < len(b) else '<end>'!r}")
finish("cli.cases", checks)
