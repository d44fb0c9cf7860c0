#!/usr/bin/python3
"""Calibrate the sintering model classes against the paper's three measured densities.

The data (paper-data.toml [experiment.density]): the printed SS part 0.70, the printed RS part 0.65
(500 W lamp, 20 s per layer, 20 layers), and the oven "known good" part 0.70 (SS, 200 C for 1 h
under a 3 kg weight). With the textbook linear-PS melt the oven part densifies fully
(physics.md sec. 0). Each model class below is one hypothesis that could explain it; for each,
the script

  1. fits, jointly by least squares, the class's material parameter and the lamp's coupling
     thermal.lamp.irradiated_area (not measured: the one free thermal parameter) to the oven case
     (cases/oven_known_good.toml) and the printed SS case (cases/paper_ss_ground.toml), with a
     penalty of 0.01 per kelvin that the printed part's peak exceeds the degradation limit (the
     printed SS parts were not degraded: only the "known bad" sample was over-heated);
  2. predicts the printed RS case (cases/paper_rs_ground.toml) with both fixed: its residual is the
     test of the class that was not used to fit it.

All runs use sintering.model = "pokluda" (the densification law that carries pressure and the
network limit). Usage:

  scripts/calibrate_sintering.py [--sinter build/sinter] [--out runs/calibration] [--classes a,b]

It prints a markdown table (docs/calibration.md holds the recorded one) and writes
OUT/calibration.json. Deterministic: rerunning gives the same numbers.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import brentq, least_squares

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = {"SS": 0.70, "RS": 0.65, "oven": 0.70}
SCENES = {"SS": "cases/paper_ss_ground.toml", "RS": "cases/paper_rs_ground.toml",
          "oven": "cases/oven_known_good.toml"}
OVEN_PRESSURE = 3 * 9.81 / (math.pi * 0.0325 ** 2)  # Pa, 3 kg on the 65 mm part
AREA_BOUNDS = (5e-4, 0.05)                           # m^2, lamp.irradiated_area search range
HEAT_PENALTY = 0.01                                  # residual per K of print peak above degradation

# Each class: the parameter it fits on the oven (None: nothing to fit), its bounds and whether the
# search is logarithmic, and what the parameter sets in the scenes ("all" or "oven") or in the
# materials file.
CLASSES = {
    "textbook": dict(
        doc="linear PS melt of materials.toml (WLF, 1.1e4 Pa s at 200 C), nothing fitted on the oven",
        param=None),
    "high_viscosity": dict(
        doc="a higher effective viscosity: WLF eta_ref at 200 C fitted, same temperature dependence",
        param="eta_ref", unit="Pa s", bounds=(1.1e4, 1e13), log=True, where="materials"),
    "viscosity_plateau": dict(
        doc="WLF melt whose effective viscosity stops falling at a plateau eta_plateau (fitted)",
        param="eta_plateau", unit="Pa s", bounds=(1e4, 1e13), log=True, where="materials"),
    "crosslinked_network": dict(
        doc="linear melt, but a crosslinked network arrests shrinkage at a strain limit e_max (fitted)",
        param="sintering.network_strain_limit", unit="1", bounds=(1e-3, 0.3), log=True, where="all"),
    "oven_lag": dict(
        doc="linear melt; the oven part lags the oven with a first-order time constant (fitted)",
        param="thermal.lag", unit="s", bounds=(1.0, 1e6), log=True, where="oven"),
    "load_not_carried": dict(
        doc="linear melt; only a fraction f of the 3 kg reaches the powder (fitted, 0..1)",
        param="load_fraction", unit="1", bounds=(0.0, 1.0), log=False, where="oven"),
    "high_viscosity_no_load": dict(
        doc="higher effective viscosity (eta_ref fitted) and none of the load carried by the powder",
        param="eta_ref", unit="Pa s", bounds=(1.1e4, 1e13), log=True, where="materials",
        fixed={"oven": {"sintering.pressure.value": "0", "sintering.pressure.mode": "fixed_height"}}),
}


class Runner:
    def __init__(self, sinter, work):
        self.sinter, self.work, self.count = sinter, work, 0
        with open(os.path.join(ROOT, "cases", "materials.toml")) as f:
            self.materials = f.read()

    def materials_file(self, key, value):
        """A copy of cases/materials.toml with one key of PS's viscosity table changed."""
        text = self.materials
        head = "[solids.PS.sintering.viscosity]"
        start = text.index(head)
        end = text.find("\n[", start + len(head))
        end = len(text) if end < 0 else end
        table = text[start:end]
        line = f"{key} = {value!r}"
        if re.search(rf"^{key}\s*=", table, flags=re.M):
            table = re.sub(rf"^{key}\s*=.*$", line, table, flags=re.M)
        else:
            table = table.rstrip("\n") + "\n" + line + "\n"
        path = os.path.join(self.work, f"materials_{self.count}.toml")
        with open(path, "w") as f:
            f.write(text[:start] + table + text[end:])
        return path

    def run(self, case, sets):
        self.count += 1
        out = os.path.join(self.work, f"run_{self.count}")
        cmd = [self.sinter, "run", os.path.join(ROOT, SCENES[case]), "--out", out, "-q"]
        for k, v in sets.items():
            cmd += ["--set", f"{k}={v}"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"calibration run failed ({' '.join(cmd)}):\n{p.stderr}")
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        return {"density": s["density_mean"], "density_std": s["density_std"], "max_temperature": s["max_temperature"],
                "overheated_thickness": s["overheating"]["overheated_thickness"],
                "degradation_temperature": s["overheating"]["degradation_temperature"]}


def case_sets(cls, case, value, area, runner):
    # Start every class from the linear melt, whatever the shipped cases carry (they hold the adopted fit).
    sets = {"sintering.model": "pokluda", "sintering.network_strain_limit": "0"}
    if case == "oven":
        sets["thermal.lag"] = "0"
    if case != "oven":
        sets["thermal.lamp.irradiated_area"] = repr(area)
    p = cls.get("param")
    if p is not None:
        where = cls["where"]
        if where == "materials":
            sets["scene.materials"] = runner.materials_file(p, value)
        elif p == "load_fraction":
            if case == "oven":
                sets["sintering.pressure.value"] = repr(value * OVEN_PRESSURE)
        elif where == "all" or where == case:
            sets[p] = repr(value)
    sets.update(cls.get("fixed", {}).get(case, {}))
    return sets


def calibrate(name, cls, runner):
    has_param = cls.get("param") is not None
    log = cls.get("log", True)
    to_value = (lambda u: math.exp(u)) if log else (lambda u: u)
    lo, hi = cls.get("bounds", (1.0, 1.0))

    def residuals(x):
        value = to_value(x[0]) if has_param else None
        area = math.exp(x[-1])
        ss = runner.run("SS", case_sets(cls, "SS", value, area, runner))
        oven = runner.run("oven", case_sets(cls, "oven", value, None, runner))["density"] - TARGET["oven"]
        # The printed parts were not degraded: a peak above the limit costs 0.01 (in density) per kelvin.
        hot = max(0.0, ss["max_temperature"] - ss["degradation_temperature"]) * HEAT_PENALTY
        return np.array([ss["density"] - TARGET["SS"], oven, hot])

    area_lo, area_hi = math.log(AREA_BOUNDS[0]), math.log(AREA_BOUNDS[1])
    x0, xl, xu = [math.log(0.006)], [area_lo], [area_hi]
    x0[0] = min(max(x0[0], area_lo), area_hi)
    if has_param:
        plo, phi = (math.log(lo), math.log(hi)) if log else (lo, hi)
        # start from the oven-only root when there is one (cheap: the oven case runs in 0.1 s)
        f = lambda u: runner.run("oven", case_sets(cls, "oven", to_value(u), None, runner))["density"] - TARGET["oven"]
        fa, fb = f(plo), f(phi)
        p0 = brentq(f, plo, phi, xtol=1e-3) if fa * fb < 0 else (plo if abs(fa) < abs(fb) else phi)
        p0 = min(max(p0, plo + 1e-9 * abs(plo) + 1e-12), phi - 1e-9 * abs(phi) - 1e-12)
        x0, xl, xu = [p0] + x0, [plo] + xl, [phi] + xu
    fit = least_squares(residuals, x0, bounds=(xl, xu), diff_step=1e-3, xtol=1e-4, ftol=1e-6, gtol=1e-8,
                        max_nfev=40)
    value = to_value(fit.x[0]) if has_param else None
    area = math.exp(fit.x[-1])
    oven = runner.run("oven", case_sets(cls, "oven", value, None, runner))
    ss = runner.run("SS", case_sets(cls, "SS", value, area, runner))
    rs = runner.run("RS", case_sets(cls, "RS", value, area, runner))
    t_bad = ss["degradation_temperature"]
    at_bound = has_param and (abs(fit.x[0] - xl[0]) < 1e-6 or abs(fit.x[0] - xu[0]) < 1e-6)
    return {"class": name, "doc": cls["doc"], "param": cls.get("param"), "unit": cls.get("unit"),
            "value": value, "param_at_bound": bool(at_bound), "irradiated_area": area,
            "heat_limited": bool(ss["max_temperature"] > ss["degradation_temperature"] - 2.0),
            "density": {"SS": ss["density"], "RS": rs["density"], "oven": oven["density"]},
            "density_std": {"SS": ss["density_std"], "RS": rs["density_std"]},
            "residual": {"SS": ss["density"] - TARGET["SS"], "RS": rs["density"] - TARGET["RS"],
                         "oven": oven["density"] - TARGET["oven"]},
            "max_temperature": {"SS": ss["max_temperature"], "RS": rs["max_temperature"],
                                "oven": oven["max_temperature"]},
            "overheated": ss["max_temperature"] > t_bad or rs["max_temperature"] > t_bad,
            "degradation_temperature": t_bad, "evaluations": int(fit.nfev)}


def fmt(v):
    return "-" if v is None else (f"{v:.3g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.2e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sinter", default=os.path.join(ROOT, "build", "sinter"))
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "calibration"))
    ap.add_argument("--classes", default=",".join(CLASSES))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    results = []
    with tempfile.TemporaryDirectory(prefix="sinter-calibration-") as work:
        runner = Runner(os.path.abspath(args.sinter), work)
        for name in args.classes.split(","):
            r = calibrate(name, CLASSES[name], runner)
            results.append(r)
            print(f"{name}: {r['param']} = {fmt(r['value'])}, area = {r['irradiated_area']:.4g} m^2, "
                  f"SS {r['density']['SS']:.3f} RS {r['density']['RS']:.3f} oven {r['density']['oven']:.3f}",
                  file=sys.stderr)
        runs = runner.count
    rms = lambda r: math.sqrt(sum(v * v for v in r["residual"].values()) / 3)
    print("| class | fitted parameter | lamp.irradiated_area [m^2] | SS (0.70) | RS (0.65) | oven (0.70) | "
          "rms residual | SS std (<= 0.01) | print peak T [K] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in results:
        par = "-" if r["param"] is None else f"`{r['param']}` = {fmt(r['value'])} {r['unit']}" + \
            (" (at its bound)" if r["param_at_bound"] else "")
        peak = max(r["max_temperature"]["SS"], r["max_temperature"]["RS"])
        flag = "over-heated" if r["overheated"] else ("(at the limit)" if r["heat_limited"] else "")
        print(f"| {r['class']} | {par} | {r['irradiated_area']:.4g} | {r['density']['SS']:.3f} | "
              f"{r['density']['RS']:.3f} | {r['density']['oven']:.3f} | {rms(r):.3f} | {r['density_std']['SS']:.3f} | "
              f"{peak:.0f} {flag} |")
    with open(os.path.join(args.out, "calibration.json"), "w") as f:
        json.dump({"targets": TARGET, "oven_pressure": OVEN_PRESSURE, "heat_penalty_per_K": HEAT_PENALTY, "runs": runs,
                   "results": results}, f, indent=1)
    print(f"\n{runs} sinter runs; results in {os.path.join(args.out, 'calibration.json')}", file=sys.stderr)


if __name__ == "__main__":
    main()
