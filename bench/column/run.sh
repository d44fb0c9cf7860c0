#!/bin/sh
# Cost of the particle column (docs/column.md) beside the continuum build of the same scene, in one command:
# the paper's SS print, 20 layers, a column 20 d wide, then the same scene with column.fidelity = continuum.
# Prints wall time and peak memory per layer, how they grow with the layer count, and the two densities.
#   bench/column/run.sh [OUT] [extra --set arguments...]
set -e
OUT=${1:-runs/bench_column}
[ $# -gt 0 ] && shift
mkdir -p "$OUT"
rm -rf "$OUT/column" "$OUT/continuum"
/usr/bin/time -v build/sinter run cases/paper_ss_column.toml --out "$OUT/column" -q "$@" 2> "$OUT/column.time"
/usr/bin/time -v build/sinter run cases/paper_ss_column.toml --out "$OUT/continuum" -q \
  --set column.fidelity=continuum "$@" 2> "$OUT/continuum.time"
/usr/bin/python3 "$(dirname "$0")/report.py" "$OUT"
