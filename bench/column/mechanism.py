"""Report of bench/column/mechanism.sh: per variant, per layer the true density of the layer's band; the XCT's
true and imaged density with the 8 um slice mean and standard deviation along y (the paper's measure) and z;
the neck-size distribution (neck radius / a0 percentiles over necks > 0)."""
import json
import os
import sys

import h5py
import numpy as np

out = sys.argv[1]
for variant in ("textbook", "network"):
    s = json.load(open(os.path.join(out, variant, "summary.json")))
    x = json.load(open(os.path.join(out, f"{variant}_xct", "xct.json")))
    layers = s["column"]["layers"]
    rho = [l["density_sintered"] for l in layers]
    print(f"== {variant}: {len(layers)} layers, column {s['column']['width'] * 1e3:.2f} mm wide")
    print("   true density per layer (band):", " ".join(f"{v:.3f}" for v in rho))
    print(f"   layers: mean {np.mean(rho):.4f}, std {np.std(rho):.4f}; interior (2..n-1) mean {np.mean(rho[1:-1]):.4f}")
    sl = x["slices"]
    print(f"   XCT 8 um: true {x['true_solid_fraction']:.4f}, imaged {x['imaged_solid_fraction']:.4f}; "
          f"slices along y {sl['y']['mean']:.4f} +/- {sl['y']['std']:.4f}, along x {sl['x']['mean']:.4f} +/- "
          f"{sl['x']['std']:.4f}, along z {sl['z']['mean']:.4f} +/- {sl['z']['std']:.4f}")
    with h5py.File(os.path.join(out, variant, "column.h5")) as f:
        a = f["/neck_radius"][:] / 40e-6
    if a.size:
        q = np.percentile(a, [10, 50, 90])
        print(f"   necks: {a.size}, x/a0 p10 {q[0]:.3f}, median {q[1]:.3f}, p90 {q[2]:.3f}, max {a.max():.3f}")
