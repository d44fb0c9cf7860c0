#!/usr/bin/env python3
"""column1d at a site of the lamp's hot-zone map (thermal.lamp.column_site = "hot_zones").

The map spreads power x efficiency over the square of lamp.irradiated_area: a background B and two zones of
w x l at r B, so B = P eff / (A + 2 (r - 1) w l) in closed form. A column under zone 1 receives r B, one on the
background B, and the two together still carry the lamp's power over the area (the energy bound). Checked on
the shipped case at one layer: the incident energy per layer to 1e-9, a ratio of 1 reproducing the disc
mean, the peak temperature moving with the site, and a site off the map refused (exit 2, naming the keys).
Usage: test_lamp_site.py SINTER SOURCE
"""
import os

from common import CASES, FAST, expect, finish, load_summary, run, tmpdir

case = os.path.join(CASES, "paper_ss_ground.toml")
P, EFF, A, T_ON = 500.0, 0.85, 0.003319, 20.0   # the case's lamp.power, default efficiency, irradiated_area, exposure
W, L = 0.010, 0.030                            # default zone size (the paper's ~10 x 30 mm)
checks = 0


def one_layer(name, *sets):
    out = tmpdir(name)
    args = ["run", case, "--out", out, "-q", "--set", "build.layers=1", *FAST]
    for s in sets:
        args += ["--set", s]
    p = run(*args)
    return (load_summary(out) if p.returncode == 0 else None), p


mean, _ = one_layer("site_mean")
for r in (1.0, 1.5, 2.0):
    B = P * EFF / (A + 2.0 * (r - 1.0) * W * L)
    zone, _ = one_layer(f"site_zone_{r}", "thermal.lamp.column_site=hot_zones", f"thermal.lamp.peak_ratio={r}")
    back, _ = one_layer(f"site_back_{r}", "thermal.lamp.column_site=hot_zones", f"thermal.lamp.peak_ratio={r}",
                        "thermal.lamp.site_x=-0.02")
    ez, eb = zone["layers"][0]["lamp_incident"], back["layers"][0]["lamp_incident"]
    checks += 2
    expect(abs(ez - r * B * T_ON) <= 1e-9 * r * B * T_ON, f"ratio {r}: zone incident {ez} J/m^2, closed form {r * B * T_ON}")
    expect(abs(eb - B * T_ON) <= 1e-9 * B * T_ON, f"ratio {r}: background incident {eb} J/m^2, closed form {B * T_ON}")
    checks += 1
    if r == 1.0:
        # A uniform map is the disc mean: the same irradiance (to rounding), so the same layer.
        expect(abs(zone["max_temperature"] - mean["max_temperature"]) <= 1e-6 and
               abs(zone["density_mean"] - mean["density_mean"]) <= 1e-9,
               f"ratio 1: {zone['max_temperature']} K / {zone['density_mean']} against the disc mean's "
               f"{mean['max_temperature']} K / {mean['density_mean']}")
    else:
        # More light, a hotter layer: the zone above the disc mean above the background.
        expect(zone["max_temperature"] > mean["max_temperature"] + 1.0 > back["max_temperature"] + 1.0,
               f"ratio {r}: peak {zone['max_temperature']} (zone), {mean['max_temperature']} (mean), "
               f"{back['max_temperature']} K (background)")

# A site whose square leaves the map (57.6 mm across at the case's area) is input the scene got wrong, along
# either axis (0.026 + 0.005 > 0.0288).
for axis in ("x", "y"):
    _, p = one_layer(f"site_off_{axis}", "thermal.lamp.column_site=hot_zones", f"thermal.lamp.site_{axis}=-0.026")
    checks += 1
    expect(p.returncode == 2 and "lamp.site_x" in p.stderr and "inside the lamp map" in p.stderr,
           f"site off the map along {axis}: exit {p.returncode}: {p.stderr}")
finish("cli.lamp_site", checks)
