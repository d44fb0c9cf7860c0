"""Report of bench/column/mechanism.sh. Per variant: the layers' true densities (each layer's band), the XCT's
true and imaged density with the 8 um slice mean and standard deviation along y (the paper's xz-slices) and z,
the largest pore and the pore volume above 15 and 55 um, the pore chord fits, the neck sizes (radius / a0)
and the cost. Then one table per measure with the paper's row (paper-data.toml [experiment]) beside ours.
    mechanism.py OUT [PAPER_DATA_TOML]"""
import json
import os
import sys
import tomllib

import h5py
import numpy as np

out = sys.argv[1]
paper_path = sys.argv[2] if len(sys.argv) > 2 else "../shared/reference/paper-data.toml"
paper = tomllib.load(open(paper_path, "rb"))["experiment"] if os.path.exists(paper_path) else None

VARIANTS = [  # name, the paper's sample it stands for
    ("ss_network", "SS_1g"), ("ss_network_seed2", "SS_1g"), ("ss_network_seed3", "SS_1g"),
    ("ss_network_0g", "SS_ug"), ("ss_network_-1g", None), ("rs_network", "RS_1g"), ("rs_network_0g", "RS_ug"),
    ("oven_network", "known_good"), ("ss_textbook", "SS_1g"), ("rs_textbook", "RS_1g"),
    ("oven_textbook", "known_good")]

rows = {}
for name, sample in VARIANTS:
    if not os.path.exists(os.path.join(out, name, "summary.json")):
        continue
    s = json.load(open(os.path.join(out, name, "summary.json")))
    xp = os.path.join(out, f"{name}_xct", "xct.json")
    if not os.path.exists(xp):  # a collapsed part sinter xct could not image
        s = json.load(open(os.path.join(out, name, "summary.json")))
        L = s["column"]["layers"]
        print(f"== {name} ({sample}): {len(L)} layers, column {s['column']['width'] * 1e3:.2f} mm wide, not imaged; "
              "true density per layer " + " ".join(f"{l['density_sintered']:.3f}" for l in L) +
              "; coordination " + " ".join(f"{l['coordination']:.1f}" for l in L) +
              "; late necks " + " ".join(f"{l['late_neck_fraction']:.2f}" for l in L))
        continue
    x = json.load(open(xp))
    layers = s["column"]["layers"]
    rho = [l["density_sintered"] for l in layers]
    cost = open(os.path.join(out, f"{name}.time")).read().split() if os.path.exists(os.path.join(out, f"{name}.time")) else ["?", "s", "0", "KiB"]
    with h5py.File(os.path.join(out, name, "column.h5")) as f:
        a = f["/neck_radius"][:] / 40e-6
    a = a[a > 0]
    sl, ch, po = x["slices"], x["chords"], x["pores"]
    r = dict(sample=sample, layers=len(layers), rho=rho, true=x["true_solid_fraction"], imaged=x["imaged_solid_fraction"],
             y=(sl["y"]["mean"], sl["y"]["std"]), z=(sl["z"]["mean"], sl["z"]["std"]), largest=po["largest_diameter"],
             above15=po["fraction_above_15um"], above55=po["fraction_above_55um"],
             mu_x=ch["x"]["mu"], sigma_x=ch["x"]["sigma"], mean_x=ch["x"]["fit_mean"], mu_z=ch["z"]["mu"],
             sigma_z=ch["z"]["sigma"], mean_z=ch["z"]["fit_mean"], sz_sx=ch["sigma_z_over_sigma_x"],
             neck=np.percentile(a, [10, 50, 90]) if a.size else [0, 0, 0], necks=a.size,
             pressure=[l["compaction_pressure"] for l in layers], coordination=[l["coordination"] for l in layers],
             degraded=max(l.get("degraded_mass_fraction", 0.0) for l in layers),
             tmax=max(l["max_temperature"] for l in layers), wall=cost[0], mem=float(cost[2]) / 1024.0)
    rows[name] = r
    print(f"== {name} ({sample or 'no paper sample'}): {len(layers)} layers, column {s['column']['width'] * 1e3:.2f} mm wide, "
          f"{r['wall']} s, {r['mem']:.0f} MiB")
    print("   true density per layer (band):", " ".join(f"{v:.3f}" for v in rho))
    print(f"   layers: mean {np.mean(rho):.4f}, std {np.std(rho):.4f}; hottest sphere {r['tmax']:.1f} K; largest layer loss {r['degraded']:.2e}")
    print("   compaction pressure per layer [kPa]:", " ".join(f"{p / 1e3:.1f}" for p in r["pressure"]),
          "; coordination:", " ".join(f"{c:.2f}" for c in r["coordination"]))
    print(f"   XCT 8 um: true {r['true']:.4f}, imaged {r['imaged']:.4f} (bias {r['imaged'] - r['true']:+.4f}); slices along y "
          f"{r['y'][0]:.4f} +/- {r['y'][1]:.4f}, along z {r['z'][0]:.4f} +/- {r['z'][1]:.4f}")
    print(f"   pores: largest {r['largest'] * 1e6:.0f} um, pore volume above 15 um {r['above15']:.3f}, above 55 um {r['above55']:.3f}")
    print(f"   chords: x mu {r['mu_x']:.2f} sigma {r['sigma_x']:.2f} mean {r['mean_x'] * 1e6:.1f} um; z mu {r['mu_z']:.2f} "
          f"sigma {r['sigma_z']:.2f} mean {r['mean_z'] * 1e6:.1f} um; sigma_z/sigma_x {r['sz_sx']:.3f}")
    q = r["neck"]
    print(f"   necks: {r['necks']} (> 0), x/a0 p10 {q[0]:.3f}, median {q[1]:.3f}, p90 {q[2]:.3f}")

seeds = [rows[n] for n in ("ss_network", "ss_network_seed2", "ss_network_seed3") if n in rows]
if len(seeds) > 1:
    print(f"\n== SS 1 g, network limit, {len(seeds)} seeds: mean +/- std over seeds")
    for key in ("true", "imaged", "largest", "mu_x", "sigma_x", "mu_z", "sigma_z", "sz_sx"):
        v = np.array([r[key] for r in seeds])
        print(f"   {key:8s} " + ", ".join(f"{t:.4g}" for t in v) + f"  ->  {v.mean():.4g} +/- {v.std(ddof=1):.2g}")
    v = np.array([r["y"][1] for r in seeds])
    print("   y-slice std " + ", ".join(f"{t:.4f}" for t in v) + f"  ->  {v.mean():.4f} +/- {v.std(ddof=1):.4f}")

if paper:
    fits = {f["sample"]: f for f in paper["chord_fits"]["samples"]}
    dens = paper["density"]
    print("\n== beside the paper (paper-data.toml [experiment]): one table per measure; ours imaged at 8 um with "
          "the default instrument and the intermodes threshold")
    named = [(n, r) for n, r in rows.items() if r["sample"]]
    print("\ndensity: mean and std over 8 um xz-slices along y")
    print(f"  {'variant':18s} {'sample':10s} {'paper mean':>10s} {'paper std':>9s} {'ours imaged':>11s} {'ours std':>8s} {'ours true':>9s} {'bias':>7s}")
    for n, r in named:
        d = dens.get(r["sample"], {})
        pstd = f"<= {d['std_max']}" if "std_max" in d else (f"{d['std']}" if "std" in d else "-")
        print(f"  {n:18s} {r['sample']:10s} {d.get('mean', '-')!s:>10s} {pstd:>9s} {r['imaged']:11.4f} {r['y'][1]:8.4f} "
              f"{r['true']:9.4f} {r['imaged'] - r['true']:+7.4f}")
    print("\nlargest pore (local thickness) [um]; paper: SS none above 55 um (main range 15-25 um), known bad 700 um")
    for n, r in named:
        print(f"  {n:18s} {r['sample']:10s} {r['largest'] * 1e6:6.0f}   pore volume above 55 um {r['above55']:.3f}")
    for key, label, scale, fmt in (("mu_x", "mu_x [ln um]", 1, "{:.2f}"), ("sigma_x", "sigma_x", 1, "{:.2f}"),
                                   ("mean_x", "mean x chord [um]", 1e6, "{:.0f}"), ("mu_z", "mu_z [ln um]", 1, "{:.2f}"),
                                   ("sigma_z", "sigma_z", 1, "{:.2f}"), ("mean_z", "mean z chord [um]", 1e6, "{:.0f}"),
                                   ("sz_over_sx", "sigma_z / sigma_x", 1, "{:.3f}")):
        ours = "sz_sx" if key == "sz_over_sx" else key
        print(f"\n{label}: paper / ours")
        for n, r in named:
            pv = fits.get(r["sample"], {}).get(key, "-")
            print(f"  {n:18s} {r['sample']:10s} {pv!s:>6s} / {fmt.format(r[ours] * scale)}")
