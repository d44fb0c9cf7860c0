#!/usr/bin/python3
"""Calibrate the sintering model classes against the paper's three measured densities.

The data (paper-data.toml [experiment.density]): the printed SS part 0.70, the printed RS part 0.65
(500 W lamp, 20 s per layer, 20 layers), and the oven "known good" part 0.70 (SS, 200 C for 1 h
under a 3 kg weight), each the mean over 8 um xz-slices along y (every slice cuts through all
layers); and the paper's lamp setting, chosen so that 1000 um sinter per layer. With the textbook
linear-PS melt the oven part densifies fully (physics.md sec. 0). Each model class below is one
hypothesis that could explain it; for each, the script

  1. fits, jointly by least squares, the class's material parameter and the lamp's coupling
     (column1d: thermal.lamp.irradiated_area, at least the printing disc's area so that the disc
     never receives more than the lamp radiates; fv3d: the irradiance map's side) to the oven case
     (cases/oven_known_good.toml) and the printed SS case, with penalties of 0.01 per kelvin that
     the printed part's peak exceeds the degradation limit (the printed SS parts were not
     degraded) and 0.01 per 100 um that the print's median heated depth (powder past the sintering
     temperature, 473 K) falls short of 1000 um;
  2. reports the parameters' uncertainty (the fit's Jacobian, data scatter 0.01);
  3. predicts the printed RS case with both fixed (the test the fit did not see), and the SS print
     at lamp power 300-700 W, exposure 10-40 s and 0-50 kPa held while sintering.

Every case uses its own heat solver (--thermal column1d: cases/paper_{ss,rs}_ground.toml; fv3d:
cases/paper_ss_fv3d.toml, RS by powder.kind) and the cases' compaction law. All runs use
sintering.model = "pokluda" (the densification law that carries pressure and the network limit).
Usage:

  scripts/calibrate_sintering.py [--sinter build/sinter] [--out runs/calibration] [--classes a,b]
                                 [--thermal column1d|fv3d] [--no-predictions]

It prints a markdown table (docs/calibration.md holds the recorded one) and writes
OUT/calibration.json. Deterministic: rerunning gives the same numbers.
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import brentq, least_squares

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TARGET = {"SS": 0.70, "RS": 0.65, "oven": 0.70}
SCATTER = 0.01                                       # the XCT's slice-to-slice std, the data's scatter
SCENES = {"column1d": {"SS": ("cases/paper_ss_ground.toml", {}), "RS": ("cases/paper_rs_ground.toml", {})},
          "fv3d": {"SS": ("cases/paper_ss_fv3d.toml", {}), "RS": ("cases/paper_ss_fv3d.toml", {"powder.kind": "RS", "deposition.packing_fraction": "0.544"})}}
OVEN_SCENE = "cases/oven_known_good.toml"
OVEN_PRESSURE = 3 * 9.81 / (math.pi * 0.0325 ** 2)  # Pa, 3 kg on the 65 mm part
DISC_AREA = math.pi * 0.0325 ** 2                    # m^2: the lamp may put at most its radiated power on the disc
AREA_BOUNDS = (DISC_AREA * 1.0001, 0.05)             # m^2, column1d's lamp.irradiated_area (fv3d: the map's side^2)
HEAT_PENALTY = 0.01                                  # residual per K of print peak above degradation
DEPTH_TARGET, DEPTH_PENALTY = 1000e-6, 0.01 / 100e-6  # m; residual per m of median heated depth short of it
PREDICT = {"power": [300.0, 700.0], "exposure": [10.0, 40.0], "pressure": [5e4]}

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
    "rubbery_network": dict(
        doc="linear melt in a rubbery network of modulus G (fitted): the arrest strain is (sigma_s + rho P)/G",
        param="sintering.network_modulus", unit="Pa", bounds=(1e3, 1e9), log=True, where="all"),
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
    def __init__(self, sinter, work, thermal):
        self.sinter, self.work, self.count, self.thermal = sinter, work, 0, thermal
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
        scene, fixed = (OVEN_SCENE, {}) if case == "oven" else SCENES[self.thermal][case]
        cmd = [self.sinter, "run", os.path.join(ROOT, scene), "--out", out, "-q"]
        for k, v in {**fixed, **sets}.items():
            cmd += ["--set", f"{k}={v}"]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"calibration run failed ({' '.join(cmd)}):\n{p.stderr}")
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        shutil.rmtree(out, ignore_errors=True)
        depths = sorted(l.get("heated_depth", 0.0) for l in s["layers"])
        return {"density": s["density_mean"], "density_std": s["density_std"], "max_temperature": s["max_temperature"],
                "overheated_thickness": s["overheating"]["overheated_thickness"],
                "degraded": s["overheating"].get("max_degraded_mass_fraction", 0.0),
                "degradation_temperature": s["overheating"]["degradation_temperature"],
                "heated_depth_median": depths[len(depths) // 2],
                "sintered_depth_median": sorted(l["sintered_depth"] for l in s["layers"])[len(depths) // 2],
                "compressed": s["layers"][0]["packing_compressed"]}


def lamp_sets(thermal, area):
    if thermal == "fv3d":  # the map's side: its area carries the lamp's radiated power
        side = math.sqrt(area)
        return {"thermal.lamp.map_width": repr(side), "thermal.lamp.map_height": repr(side)}
    return {"thermal.lamp.irradiated_area": repr(area)}


def case_sets(cls, case, value, area, runner):
    # Start every class from the linear melt, whatever the shipped cases carry (they hold the adopted fit).
    sets = {"sintering.model": "pokluda", "sintering.network_strain_limit": "0"}
    if case == "oven":
        sets["thermal.lag"] = "0"
    else:
        sets.update(lamp_sets(runner.thermal, area))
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


def penalties(ss):
    # The printed parts were not degraded: a peak above the limit costs 0.01 (in density) per kelvin. The
    # paper's lamp heated 1000 um per layer: a median heated depth short of it costs 0.01 per 100 um.
    hot = max(0.0, ss["max_temperature"] - ss["degradation_temperature"]) * HEAT_PENALTY
    shallow = max(0.0, DEPTH_TARGET - ss["heated_depth_median"]) * DEPTH_PENALTY
    return hot, shallow


def calibrate(name, cls, runner, predictions):
    has_param = cls.get("param") is not None
    log = cls.get("log", True)
    to_value = (lambda u: math.exp(u)) if log else (lambda u: u)
    lo, hi = cls.get("bounds", (1.0, 1.0))

    def residuals(x):
        value = to_value(x[0]) if has_param else None
        area = math.exp(x[-1])
        ss = runner.run("SS", case_sets(cls, "SS", value, area, runner))
        oven = runner.run("oven", case_sets(cls, "oven", value, None, runner))["density"] - TARGET["oven"]
        return np.array([ss["density"] - TARGET["SS"], oven, *penalties(ss)])

    area_lo, area_hi = math.log(AREA_BOUNDS[0]), math.log(AREA_BOUNDS[1])
    x0, xl, xu = [math.log(0.006)], [area_lo], [area_hi]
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
    # Uncertainty: the covariance of the fitted (log) parameters for data of scatter SCATTER, from the
    # Jacobian of the two data residuals (a parameter they do not constrain is reported as unbounded).
    J = fit.jac[:2]
    try:
        cov = SCATTER ** 2 * np.linalg.inv(J.T @ J)
        sd = [float(math.sqrt(c)) if c >= 0 else float("inf") for c in np.diag(cov)]
    except np.linalg.LinAlgError:
        sd = [float("inf")] * len(fit.x)
    value = to_value(fit.x[0]) if has_param else None
    area = math.exp(fit.x[-1])
    oven = runner.run("oven", case_sets(cls, "oven", value, None, runner))
    ss = runner.run("SS", case_sets(cls, "SS", value, area, runner))
    rs = runner.run("RS", case_sets(cls, "RS", value, area, runner))
    t_bad = ss["degradation_temperature"]
    at_bound = has_param and (abs(fit.x[0] - xl[0]) < 1e-6 or abs(fit.x[0] - xu[0]) < 1e-6)
    area_at_bound = abs(fit.x[-1] - xl[-1]) < 1e-6
    spread = lambda i: (sd[i] if log or i == len(fit.x) - 1 else sd[i] / max(abs(value), 1e-300))
    result = {"class": name, "doc": cls["doc"], "param": cls.get("param"), "unit": cls.get("unit"),
              "value": value, "value_relative_sd": spread(0) if has_param else None,
              "param_at_bound": bool(at_bound), "lamp_coupling": area, "lamp_coupling_relative_sd": spread(len(fit.x) - 1),
              "lamp_at_energy_bound": bool(area_at_bound),
              "heat_limited": bool(ss["max_temperature"] > ss["degradation_temperature"] - 2.0),
              "density": {"SS": ss["density"], "RS": rs["density"], "oven": oven["density"]},
              "layer_std": {"SS": ss["density_std"], "RS": rs["density_std"]},
              "residual": {"SS": ss["density"] - TARGET["SS"], "RS": rs["density"] - TARGET["RS"],
                           "oven": oven["density"] - TARGET["oven"]},
              "max_temperature": {"SS": ss["max_temperature"], "RS": rs["max_temperature"],
                                  "oven": oven["max_temperature"]},
              "heated_depth_median": ss["heated_depth_median"], "sintered_depth_median": ss["sintered_depth_median"],
              "compressed": {"SS": ss["compressed"], "RS": rs["compressed"], "oven": oven["compressed"]},
              "overheated": ss["max_temperature"] > t_bad or rs["max_temperature"] > t_bad,
              "degradation_temperature": t_bad, "evaluations": int(fit.nfev)}
    if predictions:
        pred = {}
        base = case_sets(cls, "SS", value, area, runner)
        for P in PREDICT["power"]:
            pred[f"power {P:.0f} W"] = runner.run("SS", {**base, "thermal.lamp.power": repr(P)})
        for t in PREDICT["exposure"]:
            pred[f"exposure {t:.0f} s"] = runner.run("SS", {**base, "thermal.sintering_time": repr(t)})
        for P in PREDICT["pressure"]:
            pred[f"hold {P / 1e3:.0f} kPa"] = runner.run("SS", {**base, "sintering.pressure.mode": "load",
                                                                "sintering.pressure.value": repr(P),
                                                                "sintering.pressure.loading": "die"})
        result["predictions"] = {k: {"density": v["density"], "max_temperature": v["max_temperature"],
                                     "degraded": v["degraded"]} for k, v in pred.items()}
    return result


def fmt(v):
    return "-" if v is None else (f"{v:.3g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.2e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sinter", default=os.path.join(ROOT, "build", "sinter"))
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "calibration"))
    ap.add_argument("--classes", default="textbook,oven_lag,crosslinked_network,rubbery_network,high_viscosity")
    ap.add_argument("--thermal", default="column1d", choices=sorted(SCENES))
    ap.add_argument("--no-predictions", action="store_true")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    results = []
    with tempfile.TemporaryDirectory(prefix="sinter-calibration-") as work:
        runner = Runner(os.path.abspath(args.sinter), work, args.thermal)
        for name in args.classes.split(","):
            r = calibrate(name, CLASSES[name], runner, not args.no_predictions)
            results.append(r)
            print(f"{name}: {r['param']} = {fmt(r['value'])}, lamp = {r['lamp_coupling']:.4g} m^2, "
                  f"SS {r['density']['SS']:.3f} RS {r['density']['RS']:.3f} oven {r['density']['oven']:.3f}",
                  file=sys.stderr)
        runs = runner.count
    rms = lambda r: math.sqrt(sum(v * v for v in r["residual"].values()) / 3)
    lamp = "lamp.irradiated_area" if args.thermal == "column1d" else "lamp.map side^2"
    print(f"heat solver: {args.thermal}")
    print(f"| class | fitted parameter (1 sd) | {lamp} [m^2] (1 sd) | SS (0.70) | RS (0.65) | oven (0.70) | "
          "rms residual | layer std | print peak T [K] | median heated depth [um] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        sd = r["value_relative_sd"]
        par = "-" if r["param"] is None else f"`{r['param']}` = {fmt(r['value'])} {r['unit']}" + \
            (f" (x/÷ {math.exp(sd):.3g})" if sd is not None and math.isfinite(sd) and sd < 5 else " (unconstrained)") + \
            (" (at its bound)" if r["param_at_bound"] else "")
        peak = max(r["max_temperature"]["SS"], r["max_temperature"]["RS"])
        flag = "over-heated" if r["overheated"] else ("(at the limit)" if r["heat_limited"] else "")
        lsd = r["lamp_coupling_relative_sd"]
        lamp_txt = f"{r['lamp_coupling']:.4g}" + (" (energy bound)" if r["lamp_at_energy_bound"] else
                                                   (f" (x/÷ {math.exp(lsd):.3g})" if math.isfinite(lsd) and lsd < 5 else ""))
        print(f"| {r['class']} | {par} | {lamp_txt} | {r['density']['SS']:.3f} | "
              f"{r['density']['RS']:.3f} | {r['density']['oven']:.3f} | {rms(r):.3f} | {r['layer_std']['SS']:.3f} | "
              f"{peak:.0f} {flag} | {r['heated_depth_median'] * 1e6:.0f} |")
    if results and "predictions" in results[0]:
        keys = list(results[0]["predictions"])
        print("\nSS print predicted by each class (density / peak T [K] / largest degraded mass fraction):\n")
        print("| class | " + " | ".join(keys) + " |")
        print("|---|" + "---|" * len(keys))
        for r in results:
            cells = [f"{v['density']:.3f} / {v['max_temperature']:.0f} / {v['degraded']:.1e}" for v in r["predictions"].values()]
            print(f"| {r['class']} | " + " | ".join(cells) + " |")
    with open(os.path.join(args.out, f"calibration_{args.thermal}.json"), "w") as f:
        json.dump({"thermal": args.thermal, "targets": TARGET, "scatter": SCATTER, "oven_pressure": OVEN_PRESSURE,
                   "disc_area": DISC_AREA, "heat_penalty_per_K": HEAT_PENALTY, "depth_target": DEPTH_TARGET,
                   "runs": runs, "results": results}, f, indent=1)
    print(f"\n{runs} sinter runs; results in {os.path.join(args.out, f'calibration_{args.thermal}.json')}", file=sys.stderr)


if __name__ == "__main__":
    main()
