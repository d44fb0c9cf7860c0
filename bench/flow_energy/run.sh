#!/bin/sh
# The DEM flow-energy test (issue 28, item 1: RS against SS by their measured flowability): E* of SS's contacts
# (friction 0.5, smooth) and of RS's (the same, with EPSD2 rolling friction mu_r) on one settled bed, so that
# RS's rolling friction can be set where E*(RS) / E*(SS) = 1.15, the paper's FT4 ratio (paper-data.toml
# [powder] flow_energy_RS_over_SS). fit_ratio.py interpolates the ratio in mu_r. Each traverse is about 5
# minutes on 2 cores (4200 spheres, 1.4 million steps).
# usage: bench/flow_energy/run.sh [BUILD_DIR] [OUT] [SEEDS] [MU_R LIST]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
out=${2:-/tmp/sinter_flow_energy}
seeds=${3:-11}
mus=${4:-0 0.05 0.1 0.2}
mkdir -p "$out"
/usr/bin/python3 "$here/make_blade.py" "$here/blade.stl"
for seed in $seeds; do
  bed=$out/bed_$seed
  if [ ! -f "$bed/particles_final.csv" ]; then
    rm -rf "$bed"
    "$build/sinter" dem "$here/settle.toml" --out "$bed" -q --set granular.insert.seed="$seed" > /dev/null
  fi
  for mu in $mus; do
    run=$out/seed${seed}_mur$mu
    if [ ! -f "$run/timeseries.csv" ]; then
      rm -rf "$run"
      if [ "$mu" = 0 ]; then roll=""; else
        roll="--set granular.pairs.PS_PS.rolling=epsd2 --set granular.pairs.PS_PS.rolling_friction=$mu"; fi
      "$build/sinter" dem "$here/traverse.toml" --out "$run" -q \
        --set granular.particles_file="$bed/particles_final.csv" $roll ${FLOW_ENERGY_SET:-} > /dev/null
    fi
    printf "seed %s mu_r %s  " "$seed" "$mu"
    /usr/bin/python3 "$here/energy.py" "$run/timeseries.csv" "$bed/particles_final.csv"
  done
done
