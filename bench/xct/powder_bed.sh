#!/bin/sh
# The virtual XCT of a deposited powder bed at the paper's scale, three seeds: the periodic settle of
# bench/periodic_settle (1,500 spheres, 8 x 8 diameters periodic, settled under gravity onto a floor) rescaled to
# the paper's 80 um PS spheres (powder_bed.py), imaged at the paper's 8 um voxels with the default instrument
# (PSF 0.8 voxel, noise 15 grey levels) and the paper's intermodes threshold. Prints, per seed and as mean and
# scatter: the true solid fraction of the imaged slab, the imaged one and the instrument's bias, the slice spread
# along z and x, the largest pore, the chord fits along x and z, sigma_z/sigma_x.
# This is loose powder, not a printed part: the paper's table is for the sintered parts (docs/xct.md).
# usage: bench/xct/powder_bed.sh [BUILD_DIR] [OUT]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
out=${2:-/tmp/sinter_xct_powder_bed}
mkdir -p "$out"
for seed in 1 2 3; do
  d="$out/seed_$seed"
  rm -rf "$d" "$d.xct"
  "$build/sinter" dem "$here/../periodic_settle/sinter_settle.toml" --out "$d" -q --set granular.insert.seed=$seed > /dev/null
  box=$(/usr/bin/python3 "$here/powder_bed.py" "$d/particles_final.csv" 0.016 "$d/bed_80um.h5")
  "$build/sinter" xct "$d/bed_80um.h5" --out "$d.xct" --voxel 8e-6 --box "$box" --threads 2 > /dev/null
done
/usr/bin/python3 - "$out" <<'PY'
import json, statistics, sys
rows = []
for s in (1, 2, 3):
    j = json.load(open(f"{sys.argv[1]}/seed_{s}.xct/xct.json"))
    c = j["chords"]
    rows.append({"true": j["true_solid_fraction"], "imaged": j["imaged_solid_fraction"], "bias": j["imaging_bias"],
                 "std_z": j["slices"]["z"]["std"], "std_x": j["slices"]["x"]["std"],
                 "largest_pore_um": j["pores"]["largest_diameter"] * 1e6,
                 "mu_x": c["x"]["mu"], "sigma_x": c["x"]["sigma"], "mean_x_um": c["x"]["fit_mean"] * 1e6,
                 "mu_z": c["z"]["mu"], "sigma_z": c["z"]["sigma"], "mean_z_um": c["z"]["fit_mean"] * 1e6,
                 "sz_over_sx": c["sigma_z_over_sigma_x"], "voxels": j["grid"]["voxels"], "wall_s": j["wall_seconds"]})
keys = list(rows[0])
print("quantity," + ",".join(f"seed {s}" for s in (1, 2, 3)) + ",mean,std")
for k in keys:
    v = [r[k] for r in rows]
    print(f"{k}," + ",".join(f"{x:.4g}" for x in v) + f",{statistics.mean(v):.4g},{statistics.stdev(v):.2g}")
PY
