#!/usr/bin/env bash
# The paper's two observations of the printed layers under the lamp's hot zones, against the shipped default
# case (cases/paper_ss_ground.toml, 20 layers) with its column placed at a site of the hot-zone map
# (thermal.lamp.column_site = hot_zones): at the part's centre under hot zone 1, and on the background at
# x = -20 mm. For each assumed zone/background ratio (thermal.lamp.peak_ratio; the paper gives none):
#   - layer 3 "partially sintered", only where "the lamp heating is strongest" (paper.tex, the in-situ
#     monitoring figure): does layer 3 densify (sintered_depth > 0) under the zone and not on the background?
#   - the sample, cut from under the zone, was not degraded: does the zone column stay below PS's
#     degradation onset (573.15 K) over 20 layers?
# Prints, per ratio and site: the first layer that densifies, layer 3's sintered depth, layer 1's and the
# 20-layer peak,
# the largest degraded mass fraction of a layer and the part's density.
# The 1-D column at a site neglects lateral conduction, so its zone is an upper bound. fv3d resolves it within
# each cycle but restarts every layer from the row means (docs/thermal.md), discarding the zone's stored excess:
# its 3-D peak (max_cell_temperature) is a lower bound. The second table runs the shipped fv3d case on a 15 x 15
# grid (3.8 mm cells) for FV3D_RATIOS and prints the 3-D peak of layers 1, 3 and 20 beside the row-mean peak.
#   bench/first_layers/run.sh [BUILD_DIR]
. "$(dirname "$0")/../prelude.sh" "$@"
ratios="${RATIOS:-1.0 1.02 1.04 1.06 1.08 1.1 1.2 1.5}"
for r in $ratios; do
  for site in zone:0 background:-0.02; do
    IFS=: read -r name x <<< "$site"
    "$build/sinter" run "$src/cases/paper_ss_ground.toml" --out "$out/${name}_$r" -q \
      --set thermal.lamp.column_site=hot_zones --set thermal.lamp.peak_ratio="$r" --set thermal.lamp.site_x="$x" \
      > /dev/null 2>&1
  done
done
/usr/bin/python3 - "$out" "$ratios" <<'PY'
import csv, json, sys
out, ratios = sys.argv[1], sys.argv[2].split()
print(f"{'peak_ratio':>10} {'site':>10} {'irradiance[W/m^2]':>17} {'first densified':>15} {'layer 3 sintered[um]':>20} "
      f"{'layer 1 peak[K]':>15} {'peak T[K]':>9} {'max degraded':>12} {'density':>8}  "
      f"paper: zone sinters at 3, background not; zone < 573.15 K")
for r in ratios:
    res = {}
    for name in ("zone", "background"):
        d = f"{out}/{name}_{r}"
        rows = list(csv.DictReader(open(f"{d}/layers.csv")))
        s = json.load(open(f"{d}/summary.json"))
        sint = [float(x["sintered_depth[m]"]) for x in rows]
        first = next((i + 1 for i, v in enumerate(sint) if v > 0), 0)
        E = float(rows[0]["lamp_incident[J/m^2]"]) / 20.0
        res[name] = (sint[2], s["max_temperature"])
        print(f"{r:>10} {name:>10} {E:17.0f} {first:15d} {1e6 * sint[2]:20.0f} "
              f"{float(rows[0]['max_temperature[K]']):15.1f} {s['max_temperature']:9.1f} "
              f"{s['overheating']['max_degraded_mass_fraction']:12.2e} {s['density_mean']:8.4f}")
    ok = res["zone"][0] > 0 and res["background"][0] == 0 and res["zone"][1] < 573.15
    print(f"{'':>10} {'':>10} both observations {'hold' if ok else 'fail'}")
PY
fv3d_ratios="${FV3D_RATIOS:-1.06 1.2 1.5}"
for r in $fv3d_ratios; do
  "$build/sinter" run "$src/cases/paper_ss_fv3d.toml" --out "$out/fv3d_$r" -q --set thermal.grid.nx=15 \
    --set thermal.grid.ny=15 --set thermal.lamp.peak_ratio="$r" > /dev/null 2>&1
done
/usr/bin/python3 - "$out" "$fv3d_ratios" <<'PY'
import json, sys
out, ratios = sys.argv[1], sys.argv[2].split()
print(f"\nfv3d, 15 x 15: {'peak_ratio':>10} {'3-D peak, layers 1 / 3 / 20 [K]':>32} {'row-mean peak, layer 20 [K]':>27}")
for r in ratios:
    L = json.load(open(f"{out}/fv3d_{r}/summary.json"))["layers"]
    peaks = " / ".join(f"{L[i - 1]['max_cell_temperature']:.1f}" for i in (1, 3, 20))
    print(f"{'':>14} {r:>10} {peaks:>32} {L[19]['max_temperature']:27.1f}")
PY
