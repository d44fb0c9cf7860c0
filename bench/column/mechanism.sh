#!/bin/sh
# The mechanism question on the particle column (docs/column.md), and the virtual XCT beside the paper's table
# (docs/xct.md): the paper's SS and RS prints at 1 g and 0 g (SS also at -1 g and with two more fill seeds) and
# the oven reference, each with the network limit of the continuum cases (0.0314) and, for SS, RS and the
# oven, with the textbook melt; each column imaged by sinter xct at the paper's 8 um voxels over its part.
# Prints per variant the layers' true densities, the 8 um slice statistics along y (the paper's xz-slices, each
# through every layer) and along z, the pores, the chord fits and the neck sizes, then the paper's rows beside.
#   bench/column/mechanism.sh [OUT] [LAYERS] [WIDTH]      (defaults: runs/bench_column_mechanism, 6, 0.8e-3)
# A variant whose summary.json exists is not run again (delete its directory to redo it).
set -e
OUT=${1:-runs/bench_column_mechanism}
LAYERS=${2:-6}
WIDTH=${3:-0.8e-3}
mkdir -p "$OUT"
here=$(dirname "$0")
run_variant() {  # name scene [--set ...]
  name=$1 scene=$2
  shift 2
  if [ ! -f "$OUT/$name/summary.json" ]; then
    rm -rf "$OUT/$name"
    /usr/bin/time -f "%e s %M KiB" -o "$OUT/$name.time" build/sinter run "$scene" --out "$OUT/$name" -q "$@"
  fi
  if [ ! -f "$OUT/${name}_xct/xct.json" ]; then
    rm -rf "$OUT/${name}_xct"
    # A part the pairwise law has collapsed (the textbook oven) has no box to image: sinter xct says so.
    build/sinter xct "$OUT/$name/column.h5" --out "$OUT/${name}_xct" --box "$(/usr/bin/python3 "$here/part_box.py" "$OUT/$name/column.h5")" > /dev/null \
      || echo "$name: not imaged"
  fi
}
P="--set column.width=$WIDTH --set build.layers=$LAYERS"
run_variant ss_network cases/paper_ss_column.toml $P
run_variant ss_network_seed2 cases/paper_ss_column.toml $P --set column.seed=2
run_variant ss_network_seed3 cases/paper_ss_column.toml $P --set column.seed=3
run_variant ss_network_0g cases/paper_ss_column.toml $P --set column.g_level=0
run_variant ss_network_-1g cases/paper_ss_column.toml $P --set column.g_level=-1
run_variant rs_network cases/paper_rs_column.toml $P
run_variant rs_network_0g cases/paper_rs_column.toml $P --set column.g_level=0
run_variant oven_network cases/oven_column.toml
run_variant ss_textbook cases/paper_ss_column.toml $P --set column.network_strain_limit=0
run_variant rs_textbook cases/paper_rs_column.toml $P --set column.network_strain_limit=0
# 5 d: the textbook melt coalesces every neck of the oven's hour and its spheres collapse onto one another,
# which takes the 10 d column more than 15 min (the 5 d one 3 min) for a result that means nothing more.
run_variant oven_textbook cases/oven_column.toml --set column.network_strain_limit=0 --set column.width=0.4e-3
/usr/bin/python3 "$here/mechanism.py" "$OUT" ../shared/reference/paper-data.toml
