#!/usr/bin/env python3
"""A deposition scene with the paper's over-damped contacts at the scene's own stiffness.

  python3 bench/deposition/paper_damping.py SCENE OUT.toml [--paper-stiffness] [--print]

The paper's contact table (paper-data.toml [dem.ps_ps], [dem.ps_al], in LIGGGHTS' hertz/stiffness form,
docs/dem.md) is soft (E* ~ 1 MPa) and over-damped. Its softness cannot be kept on a coarse-grained scene
(the spheres interpenetrate, docs/deposition.md), but its damping can. In the stiffness form the damping
ratio of a contact is

    zeta = c / (2 sqrt(m* k)) = g sqrt(m*) (R* delta)^(1/4) / (2 sqrt(k_coef))

for k = k_coef sqrt(R* delta), c = g m* sqrt(R* delta). At equal overlap fraction delta / R the ratio of
zeta between two scenes does not depend on delta, so one g per pair gives the paper's zeta at every
overlap. This script rewrites every [granular.pairs.*] table of SCENE as hertz/stiffness with
  - k_coef from the scene's own materials (kn = 4/3 E*, kt = 8 G*: the same Hertz-Mindlin stiffness as the
    "hertz" model it replaces), and
  - g such that zeta equals the paper's for 2 mm spheres (normal and tangential; sphere-sphere pairs with
    m* = m/2, R* = R/2; sphere-wall pairs with m* = m, R* = R, as the engine uses for walls).
Friction, rolling and cohesion keys are kept. --print shows the damping ratios at delta = 0.01 R.

--paper-stiffness keeps the paper's kn and kt as well (E* ~ 1 MPa). In this form the overlap fraction of an
impact, delta/R ~ v^0.8 kn^-0.4, does not depend on the sphere's size, so a coarse-grained scene meets the
vanes and the screw as the paper's 2 mm spheres did; only g is rescaled, to keep the paper's damping ratio
(zeta ~ R^2 at fixed g). The overlap under weight does grow with size (delta/R ~ (rho g R / kn)^(2/3)).
"""
import math
import os
import re
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from probe_full import split_tables  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))
PAPER = tomllib.load(open(os.path.join(ROOT, "..", "shared", "reference", "paper-data.toml"), "rb")) \
    if os.path.exists(os.path.join(ROOT, "..", "shared", "reference", "paper-data.toml")) else None
# The paper's values (paper-data.toml [dem.ps_ps], [dem.ps_al]); repeated so the script runs without ../shared.
PAPER_PAIRS = {"particle": {"kn": 1.52e6, "kt": 2.04e5, "gn": 4.56e8, "gt": 4.10e8},
               "wall": {"kn": 4.10e6, "kt": 5.51e5, "gn": 8.92e8, "gt": 8.01e8}}
if PAPER:
    PAPER_PAIRS = {"particle": PAPER["dem"]["ps_ps"], "wall": PAPER["dem"]["ps_al"]}
PAPER_DIAMETER = 2e-3
PAPER_DENSITY = 1050.0
KEEP = ("a", "b", "friction", "rolling", "rolling_friction", "cohesion_energy_density",
        "tangential_reduce", "tangential")


def zeta(g, k, m_eff, r_eff, delta):
    return g * math.sqrt(m_eff) * (r_eff * delta) ** 0.25 / (2.0 * math.sqrt(k))


def effective(kind, radius, density):
    m = density * 4.0 / 3.0 * math.pi * radius ** 3
    return (m / 2.0, radius / 2.0) if kind == "particle" else (m, radius)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 2:
        sys.exit(__doc__)
    scene_path, out_path = args
    text = open(scene_path).read()
    scene = tomllib.loads(text)
    gran = scene["granular"]
    radius = gran["insert"]["radius"]
    types = gran["types"]
    particle_types = {gran["insert"]["type"]}
    pairs = {}
    for name, pair in gran["pairs"].items():
        a, b = types[pair["a"]], types[pair["b"]]
        kind = "particle" if pair["a"] in particle_types and pair["b"] in particle_types else "wall"
        sphere = types[pair["a"]] if pair["a"] in particle_types else types[pair["b"]]
        nu_a, nu_b = a.get("poisson", 0.3), b.get("poisson", 0.3)
        e_a, e_b = a.get("youngs_modulus", 5e6), b.get("youngs_modulus", 5e6)
        g_a, g_b = e_a / (2 * (1 + nu_a)), e_b / (2 * (1 + nu_b))
        e_star = 1.0 / ((1 - nu_a ** 2) / e_a + (1 - nu_b ** 2) / e_b)
        g_star = 1.0 / ((2 - nu_a) / g_a + (2 - nu_b) / g_b)
        kn, kt = 4.0 / 3.0 * e_star, 8.0 * g_star
        if "--paper-stiffness" in sys.argv:
            kn, kt = PAPER_PAIRS[kind]["kn"], PAPER_PAIRS[kind]["kt"]
        m_eff, r_eff = effective(kind, radius, sphere["density"])
        pm, pr = effective(kind, PAPER_DIAMETER / 2, PAPER_DENSITY)
        paper = PAPER_PAIRS[kind]
        f = 0.01  # overlap fraction: cancels in g, used only for the printout
        zn = zeta(paper["gn"], paper["kn"], pm, pr, f * PAPER_DIAMETER / 2)
        zt = zeta(paper["gt"], paper["kt"], pm, pr, f * PAPER_DIAMETER / 2)
        gn = zn * 2.0 * math.sqrt(kn) / (math.sqrt(m_eff) * (r_eff * f * radius) ** 0.25)
        gt = zt * 2.0 * math.sqrt(kt) / (math.sqrt(m_eff) * (r_eff * f * radius) ** 0.25)
        pairs[name] = dict(kn=kn, kt=kt, gn=gn, gt=gt, zn=zn, zt=zt,
                           keep={k: pair[k] for k in KEEP if k in pair})
        if "--print" in sys.argv:
            print(f"{name} ({kind}): kn {kn:.4g} N/m^2, kt {kt:.4g}, gn {gn:.4g} 1/(m s), gt {gt:.4g}; "
                  f"damping ratio at delta = 0.01 R: normal {zn:.2f}, tangential {zt:.2f} (the paper's)")
    out = []
    for header, lines in split_tables(text):
        if header and header.startswith("granular.pairs."):
            name = header[len("granular.pairs."):]
            p = pairs[name]
            what = "the paper's stiffness" if "--paper-stiffness" in sys.argv else "the scene's stiffness"
            out.append(f"[{header}]   # paper_damping.py: {what}, the paper's damping ratio")
            out.append('model = "hertz/stiffness"')
            for k, v in p["keep"].items():
                out.append(f"{k} = " + (f'"{v}"' if isinstance(v, str) else ("true" if v is True else "false" if v is False else repr(v))))
            out.append(f"kn = {p['kn']:.6g}")
            out.append(f"kt = {p['kt']:.6g}")
            out.append(f"gn = {p['gn']:.6g}   # normal damping ratio {p['zn']:.2f} at delta = 0.01 R")
            out.append(f"gt = {p['gt']:.6g}   # tangential damping ratio {p['zt']:.2f} at delta = 0.01 R")
            out.append("")
        else:
            out.extend(lines)
    body = "\n".join(out) + "\n"
    label = "paper contacts" if "--paper-stiffness" in sys.argv else "paper damping"
    body = re.sub(r'^name = "(.*)"', r'name = "\1, ' + label + '"', body, count=1, flags=re.M)
    open(out_path, "w").write(body)


if __name__ == "__main__":
    main()
