#!/usr/bin/env bash
# Compression during sintering, explored (issue 7): the paper's SS print at its
# lamp setting (500 W, 20 s) with the pokluda model and a constant pressure held
# during sintering, 0 to 50 kPa. Writes sweep.csv, a table and a PNG plot.
#   bench/pressure_sweep/run.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out=${2:-$root/runs/pressure_sweep}
py=${PYTHON:-/usr/bin/python3}
"$build/sinter" sweep "$root/cases/paper_ss_ground.toml" --set sintering.model=pokluda \
  --set sintering.pressure.mode=load --vary sintering.pressure.value=0,1000,2000,5000,8870,10000,20000,30000,40000,50000 --out "$out" -q
"$py" "$here/plot.py" "$out/sweep.csv" "$root/docs/figures/density_vs_pressure.png"
