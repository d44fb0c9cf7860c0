#!/usr/bin/env bash
# Compression during sintering, explored (issue 7): the paper's SS print at its
# lamp setting (500 W, 20 s) with a constant platform pressure held during
# sintering, 0 to 50 kPa, for the two calibrated explanations of the paper's
# densities (docs/calibration.md): the shipped case (crosslinked network) and the
# linear melt with the oven lag (cases/paper_ss_linear_melt.toml).
# Writes the sweeps' CSVs, Markdown tables and one PNG plot.
#   bench/pressure_sweep/run.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out=${2:-$root/runs/pressure_sweep}
py=${PYTHON:-/usr/bin/python3}
pressures=0,1000,2000,5000,8870,10000,20000,30000,40000,50000
"$build/sinter" sweep "$root/cases/paper_ss_ground.toml" --set sintering.pressure.mode=load \
  --vary sintering.pressure.value=$pressures --out "$out/network" -q
"$build/sinter" sweep "$root/cases/paper_ss_linear_melt.toml" --set sintering.pressure.mode=load \
  --vary sintering.pressure.value=$pressures --out "$out/linear" -q
"$py" "$here/plot.py" "$root/docs/figures/density_vs_pressure.png" \
  "crosslinked network (shipped case)=$out/network/sweep.csv" \
  "linear melt (oven-lag explanation)=$out/linear/sweep.csv"
