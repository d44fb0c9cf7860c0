#!/bin/sh
# The mechanism question on the particle column (docs/column.md): the paper's SS print with the textbook melt
# and with the network limit of the continuum cases (0.0314), each imaged by sinter xct at the paper's 8 um
# voxels over the part's box. Prints per layer the true density, the 8 um slice statistics along y (the paper's
# xz-slices, each through every layer) and along z, and the neck-size distribution.
#   bench/column/mechanism.sh [OUT] [extra --set arguments...]
set -e
OUT=${1:-runs/bench_column_mechanism}
[ $# -gt 0 ] && shift
mkdir -p "$OUT"
for variant in textbook network; do
  limit=0
  [ "$variant" = network ] && limit=0.0314
  if [ ! -f "$OUT/$variant/summary.json" ]; then
    rm -rf "$OUT/$variant"
    build/sinter run cases/paper_ss_column.toml --out "$OUT/$variant" -q --set column.network_strain_limit=$limit "$@"
  fi
  box=$(/usr/bin/python3 "$(dirname "$0")/part_box.py" "$OUT/$variant/column.h5")
  rm -rf "$OUT/${variant}_xct"
  build/sinter xct "$OUT/$variant/column.h5" --out "$OUT/${variant}_xct" --box "$box"
done
/usr/bin/python3 "$(dirname "$0")/mechanism.py" "$OUT"
