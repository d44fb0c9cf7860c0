"""Report of bench/column/width.sh: per column width the wall time and peak memory, the DEM and sintering wall
time per layer, the layers' true density (mean, std over layers) and the XCT's 8 um slices (y: the paper's
xz-slices; z: xy-slices), with the differences from the widest column."""
import json
import os
import sys

import numpy as np

out, names = sys.argv[1], sys.argv[2:]
rows = []
for n in names:
    s = json.load(open(os.path.join(out, n, "summary.json")))
    x = json.load(open(os.path.join(out, f"{n}_xct", "xct.json")))
    wall, _, kib, _ = open(os.path.join(out, f"{n}.time")).read().split()
    L = s["column"]["layers"]
    rho = np.array([l["density_sintered"] for l in L])
    rows.append(dict(name=n, width=s["column"]["width"], spheres=s["column"]["particles"], wall=float(wall),
                     mib=float(kib) / 1024.0, dem=[l["dem_seconds"] for l in L], sinter=[l["sinter_seconds"] for l in L],
                     rho=rho, true=x["true_solid_fraction"], imaged=x["imaged_solid_fraction"],
                     ystd=x["slices"]["y"]["std"], zstd=x["slices"]["z"]["std"]))
ref = rows[-1]
print("width  spheres  wall s  peak MiB  DEM s/layer  sinter s/layer  layers' density (std)  d vs widest  XCT true  imaged  y-slice std  z-slice std")
for r in rows:
    print(f"{r['width'] * 1e3:.2f}mm {r['spheres']:8d} {r['wall']:7.0f} {r['mib']:9.0f} {np.mean(r['dem']):12.1f} {np.mean(r['sinter']):15.1f}"
          f"  {r['rho'].mean():.4f} ({r['rho'].std():.4f})      {r['rho'].mean() - ref['rho'].mean():+.4f}    {r['true']:.4f}  {r['imaged']:.4f}"
          f"  {r['ystd']:11.4f}  {r['zstd']:11.4f}")
for r in rows:
    print(f"  {r['name']}: density per layer " + " ".join(f"{v:.4f}" for v in r["rho"]) +
          "; DEM s " + " ".join(f"{v:.0f}" for v in r["dem"]) + "; sinter s " + " ".join(f"{v:.0f}" for v in r["sinter"]))
