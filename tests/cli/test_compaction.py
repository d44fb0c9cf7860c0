"""The compaction law in the build (compression.model = "kawakita", the default): a deposit's cohesion (kappa) and
g-level reach the compressed layer. A deposition library of the small DEM layer at kappa 0 and 1e3 J/m^3 and
g = +1 and 0 (four DEM runs) feeds one-layer builds; each compressed profile must be the law's, computed here
independently from the stored deposit (every slice at the escape pressure, the solid that does not fit gone,
restacked into equal cells; below it, the pressure that packs the deposit into the gap), to 1e-9. Cohesion
loosens the 1 g deposit and the law's layer with it, by the law's derivative 1/(1 - a s), where the packing cap it replaces
(compression.model = "platform", max_packing 0.64) printed both at 0.64; the near-empty 0 g deposit keeps its
solid. Uniform deposits at 0.35, 0.45, 0.52
and 0.55 give the law's closed form."""
import os
import shutil

from common import *  # noqa: F401,F403

import h5py
import numpy as np

d = scene_dir()
shutil.copy(os.path.join(CASES, "dem_layer_small.toml"), d)
checks = 0
A, P_HALF, LOOSE, P_E = 0.0284, 437.0, 0.50, 8870.0  # materials.toml [powders.SS], the cases' escape pressure
H_D, H_C = 1000e-6, 500e-6


def law(phi_d, P):
    return np.maximum(phi_d, LOOSE) / (1.0 - A * P / (P + P_HALF))


def compressed(profile):
    """The law's layer: the pressure that packs the deposit into the gap, or (past the escape pressure) every slice
    at the escape pressure with the solid that does not fit gone; slices restacked into equal cells of the gap
    (solid conserved). Returns the cells' packing, the escaped fraction and the pressure."""
    profile = np.asarray(profile, dtype=float)
    n = len(profile)
    solid = profile * H_D / n
    used = solid > 0
    height = lambda P: (solid[used] / law(profile[used], P)).sum()
    if height(P_E) > H_C:
        P, keep = P_E, H_C / height(P_E)
        P_law = P
    elif height(1e-12 * P_E) <= H_C:  # looser than the loose bed: it packs without a load
        P, P_law, keep = 0.0, 1e-12 * P_E, 1.0
    else:  # bisection on log P, independent of the program's
        lo, hi = 1e-12 * P_E, P_E
        for _ in range(300):
            mid = np.sqrt(lo * hi)
            lo, hi = (mid, hi) if height(mid) > H_C else (lo, mid)
        P, P_law, keep = hi, hi, 1.0
    phi = np.where(used, law(np.where(used, profile, 1.0), P_law), 0.0)
    heights = np.where(used, solid / np.where(used, phi, 1.0), 0.0) * keep
    phi = phi * heights.sum() / H_C  # the slices fill the gap: solid conserved (kept)
    heights *= H_C / heights.sum()
    tops = np.concatenate([[0.0], np.cumsum(heights)])
    out = np.zeros(n)
    dz = H_C / n
    for i in range(n):
        for k in range(n):
            lo_, hi_ = max(tops[i], k * dz), min(tops[i + 1], (k + 1) * dz)
            if hi_ > lo_:
                out[k] += phi[i] * (hi_ - lo_) / dz
    return out, 1.0 - keep, P


lib = os.path.join(d, "lib.h5")
with open(os.path.join(d, "library.toml"), "w") as f:
    f.write('[library]\ndem_scene = "dem_layer_small.toml"\npowder_kind = "SS"\nkappa = [0.0, 1e3]\n'
            'g_levels = [1.0, 0.0]\nbins = 10\nregion_radius = 0.0085\nregion_height = 0.006\n'
            'container_radius = 0.0085\n')
run("deposition-library", os.path.join(d, "library.toml"), "--out", lib, "-q", check=0)

BUILD = ('[scene]\nmaterials = "materials.toml"\n[build]\nlayers = 1\ncells_per_layer = 10\n[powder]\nkind = "SS"\n'
         '[deposition]\n{dep}\n[compression]\n{comp}\n[thermal]\nsintering_time = 1.0\ncooling_time = 1.0\n'
         '[thermal.lamp]\npower = 0.0\n')
KAW = 'model = "kawakita"\ndescent = 500e-6\nescape_pressure = 8870.0\n'
CAP = 'model = "platform"\ndescent = 500e-6\nmax_packing = 0.64\n'


def build(name, dep, comp):
    path = os.path.join(d, name + ".toml")
    with open(path, "w") as f:
        f.write(BUILD.format(dep=dep, comp=comp))
    out = os.path.join(d, "out_" + name)
    run("run", path, "--out", out, "-q", check=0)
    return load_summary(out)["layers"][0]


layers = {}
for kappa in (0.0, 1e3):
    for g in (1.0, 0.0):
        dep = f'model = "library"\nfile = "lib.h5"\nkappa = {kappa}\ng_level = {g}\n'
        law_layer, cap_layer = build(f"k{kappa:g}_g{g:g}", dep, KAW), build(f"cap_k{kappa:g}_g{g:g}", dep, CAP)
        deposited = law_layer["deposited"]["packing"]
        expected, escaped, P = compressed(deposited)
        checks += 1
        expect(abs(law_layer["packing_compressed"] - expected.mean()) < 1e-9 and
               abs(law_layer["escaped_solid_fraction"] - escaped) < 1e-12 and
               abs(law_layer["compaction_pressure"] - P) <= 1e-9 * P,
               f"kappa {kappa:g} g {g:g}: compressed {law_layer['packing_compressed']!r}, escaped "
               f"{law_layer['escaped_solid_fraction']!r}, pressure {law_layer['compaction_pressure']!r}; the law gives "
               f"{expected.mean()!r}, {escaped!r}, {P!r}")
        layers[(kappa, g)] = (law_layer["packing_compressed"], cap_layer["packing_compressed"], np.mean(deposited))
        if (kappa, g) == (0.0, 0.0):
            layers_p0 = law_layer["compaction_pressure"]
for key, (phi, cap, dep) in sorted(layers.items()):
    print(f"kappa {key[0]:g} J/m^3, g {key[1]:+g}: deposited {dep:.4f} -> law {phi:.4f}, cap {cap:.4f}")
# kappa moves the 1 g layer through the deposit the DEM made (0.541 -> 0.530 at 1e3 J/m^3), which the packing cap
# printed alike at 0.64; the law's response is its derivative at the escape pressure, d phi/d phi_d =
# 1/(1 - a s) with s = P_e/(P_e + P_half), within 50 % (the profiles are not uniform). At 0 g the small
# layer's region is nearly empty (0.106, as the paper's DEM finds at 0 g after move 1): looser than the powder's
# loose bed (0.50), it packs into the gap without a load and without escaping in either model, so g moves the
# layer by its mass.
k0, k3 = layers[(0.0, 1.0)], layers[(1e3, 1.0)]
checks += 1
expect(k0[1] == k3[1], f"the packing cap no longer prints the 1 g deposits alike: {k0[1]} / {k3[1]}")
s_e = P_E / (P_E + P_HALF)
slope = 1.0 / (1.0 - A * s_e)
ratio = (k0[0] - k3[0]) / (slope * (k0[2] - k3[2]))
checks += 1
expect(k0[2] != k3[2] and 0.5 < ratio < 1.5,
       f"kappa: deposits {k0[2]:.4f} / {k3[2]:.4f} -> {k0[0]:.5f} / {k3[0]:.5f}: {ratio:.2f} of the law's derivative")
g0 = layers[(0.0, 0.0)]
checks += 1
expect(abs(g0[0] - g0[2] * H_D / H_C) < 1e-12 and abs(g0[1] - g0[0]) < 1e-12 and g0[0] < k0[0] - 0.1 and
       layers_p0 == 0.0,
       f"0 g: deposited {g0[2]:.4f} -> law {g0[0]:.4f}, cap {g0[1]:.4f}: solid conserved, no escape")

# Uniform deposits: the closed form. 0.35 and 0.45 are looser than the loose bed and print alike (at 0.50's
# layer); 0.52 and 0.55 are beds and print apart, by the law's derivative.
for phi_d in (0.35, 0.45, 0.52, 0.55):
    l = build(f"uniform_{phi_d}", f'model = "uniform"\nthickness = 1000e-6\npacking_fraction = {phi_d}\n', KAW)
    checks += 1
    expect(abs(l["packing_compressed"] - float(law(phi_d, P_E))) < 1e-14,
           f"uniform {phi_d}: compressed {l['packing_compressed']!r}, the law's {float(law(phi_d, P_E))!r}")
    print(f"uniform deposit {phi_d}: compressed {l['packing_compressed']:.4f}, escaped {l['escaped_solid_fraction']:.3f}")

finish("compaction", checks)
