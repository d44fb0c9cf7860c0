#!/usr/bin/env python3
"""Runs one variant of the CI deposition scene (cases/deposition_d6short.toml) for the validation
checks: run_variant.py SINTER SCENE OUT G_LEVEL KAPPA [sinter dem options...]. G_LEVEL is +1, 0 or -1 (the g-level set
after the bed settled under +1 g), KAPPA the PS-PS cohesion energy density in J/m^3."""
import re
import subprocess
import sys

sinter, scene, out, g_level, kappa = sys.argv[1:6]
text = open(scene).read()
t_g = float(re.search(r"z_changes = \[\[([0-9.eE+-]+),", text).group(1))
gz = -9.81 * float(g_level)
cmd = [sinter, "dem", scene, "-o", out, "-q", "--set", f"granular.gravity.z_changes=[[{t_g}, {gz}]]",
       "--set", f"granular.pairs.PS_PS.cohesion_energy_density={kappa}", *sys.argv[6:]]
p = subprocess.run(cmd, capture_output=True, text=True)
print(p.stdout, p.stderr)
sys.exit(p.returncode)
