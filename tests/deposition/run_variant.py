#!/usr/bin/env python3
"""Runs one variant of the CI deposition scene (cases/deposition_d6short.toml) for the validation checks:

  run_variant.py SINTER SCENE OUT G_LEVEL KAPPA [--bed | --from BED] [sinter dem options...]

G_LEVEL is +1, 0 or -1 (the g-level set after the bed settled under +1 g), KAPPA the PS-PS cohesion energy
density in J/m^3. --bed runs only the bed the g-levels share: the scene to 10 steps before the g-level is set
(every branch then makes the change itself, as straight through). --from BED continues that bed
(sinter dem --from): bitwise the run straight through, as the paper runs its g-levels from one bed, at the cost
of one bed for the three g-levels instead of three."""
import re
import subprocess
import sys

sinter, scene, out, g_level, kappa = sys.argv[1:6]
rest = sys.argv[6:]
text = open(scene).read()
t_g = float(re.search(r"z_changes = \[\[([0-9.eE+-]+),", text).group(1))
dt = float(re.search(r"^dt = ([0-9.eE+-]+)", text, re.M).group(1))
gz = -9.81 * float(g_level)
cmd = [sinter, "dem", scene, "-o", out, "-q", "--set", f"granular.pairs.PS_PS.cohesion_energy_density={kappa}"]
if rest[:1] == ["--bed"]:
    cmd += ["--set", f"granular.time={t_g - 10 * dt!r}"]
    rest = rest[1:]
else:
    if rest[:1] == ["--from"]:
        cmd += ["--from", rest[1]]
        rest = rest[2:]
    cmd += ["--set", f"granular.gravity.z_changes=[[{t_g}, {gz}]]"]
p = subprocess.run(cmd + rest, capture_output=True, text=True)
print(" ".join(cmd + rest))
print(p.stdout, p.stderr)
sys.exit(p.returncode)
