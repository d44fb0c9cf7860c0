#!/bin/sh
# Uniaxial compaction of a settled periodic bed: pressure against packing, and its Kawakita fit, at the bench's
# softened Young's modulus (5 MPa), 10x and 100x stiffer (which part of the curve is the spheres' softness), and
# with SJKR cohesion (kappa = 1e4 J/m^3). The DEM source a compaction law can be fitted to (issue 28, item 1).
# usage: bench/compaction/run.sh [BUILD_DIR] [OUT]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
out=${2:-/tmp/sinter_compaction}
mkdir -p "$out"
run() {  # name, then --set overrides
  name=$1; shift
  rm -rf "$out/$name"
  "$build/sinter" dem "$here/periodic_compaction.toml" --out "$out/$name" -q "$@" > /dev/null
  echo "== $name"
  /usr/bin/python3 "$here/fit.py" "$out/$name/timeseries.csv"
}
run Y5e6
run Y5e7 --set granular.types.PS.youngs_modulus=5e7 --set granular.dt=1.2e-6
run Y5e8 --set granular.types.PS.youngs_modulus=5e8 --set granular.dt=4e-7  # 3.1 M steps, about 5 minutes
run Y5e6_kappa1e4 --set granular.pairs.PS_PS.cohesion_energy_density=1e4
