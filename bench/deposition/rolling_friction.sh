#!/bin/sh
# Does the printer's own deposition make a rougher powder's layer looser? The CI deposition scene
# (cases/deposition_d6short.toml: the paper's wall schedule, 1,272 spheres of 6 mm, +1 g, kappa 1e-4 J/m^3), run
# as the deposition tests run it (tests/deposition/run_variant.py: a bed, then the moves), with the rolling
# friction of both pairs (PS-PS, PS-Al) at 0 (SS, smooth), 0.03 (RS, from the flow-energy test) and 0.1 (the
# scene's, the paper's DEM) for each fill seed. Prints the printing region's state after the last move: its
# particles, the mean Voronoi packing and the solid fraction (packing.csv's last row).
#   bench/deposition/rolling_friction.sh [BUILD_DIR] [OUT] [SEEDS] [MU_R LIST]      (about 55 s per run)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=${1:-$src/build}
out=${2:-/tmp/sinter_deposition_rolling}
seeds=${3:-7 8 9}
mus=${4:-0 0.03 0.1}
mkdir -p "$out"
printf "%5s %6s %17s %10s %15s\n" seed mu_r region_particles phi_mean solid_fraction
for seed in $seeds; do
  for mu in $mus; do
    if [ "$mu" = 0 ]; then r="--set granular.pairs.PS_PS.rolling=none --set granular.pairs.PS_Al.rolling=none"
    else r="--set granular.pairs.PS_PS.rolling_friction=$mu --set granular.pairs.PS_Al.rolling_friction=$mu"; fi
    s="--set granular.insert.seed=$seed"
    d=$out/s${seed}_mur$mu
    if [ ! -f "$d/run/packing.csv" ]; then
      rm -rf "$d"
      /usr/bin/python3 "$src/tests/deposition/run_variant.py" "$build/sinter" "$src/cases/deposition_d6short.toml" \
        "$d/bed" +1 1e-4 --bed $r $s > /dev/null
      /usr/bin/python3 "$src/tests/deposition/run_variant.py" "$build/sinter" "$src/cases/deposition_d6short.toml" \
        "$d/run" +1 1e-4 --from "$d/bed" $r $s > /dev/null
    fi
    tail -1 "$d/run/packing.csv" | awk -F, -v s="$seed" -v m="$mu" '{printf "%5s %6s %17s %10.4f %15.4f\n", s, m, $4, $6, $8}'
  done
done
/usr/bin/python3 - "$out" "$seeds" "$mus" <<'PY'
import csv, statistics as st, sys
out, seeds, mus = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
phi = {m: [float(list(csv.DictReader(open(f"{out}/s{s}_mur{m}/run/packing.csv")))[-1]["phi_mean[1]"]) for s in seeds]
       for m in mus}
for m in mus:
    sd = st.stdev(phi[m]) if len(phi[m]) > 1 else float("nan")
    print(f"mu_r {m}: phi_mean over the seeds {st.mean(phi[m]):.4f} (sd {sd:.4f}), "
          f"{st.mean(phi[m]) / st.mean(phi[mus[0]]):.3f} x mu_r {mus[0]}'s")
PY
