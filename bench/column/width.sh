#!/bin/sh
# Column width against cost and accuracy (docs/column.md): the shipped SS column (cases/paper_ss_column.toml)
# at 10, 20 and 40 diameters wide over LAYERS layers, each imaged by sinter xct at the paper's 8 um voxels.
# Prints per width the wall time and peak memory, the cost per layer of the DEM and of the sintering, the
# layers' true density, and the 8 um slice spread along y (the paper's xz-slices) and z.
#   bench/column/width.sh [OUT] [LAYERS] [extra --set arguments...]     (defaults: runs/bench_column_width, 4)
set -e
OUT=${1:-runs/bench_column_width}
LAYERS=${2:-4}
[ $# -gt 0 ] && shift
[ $# -gt 0 ] && shift
mkdir -p "$OUT"
here=$(dirname "$0")
for d in 10 20 40; do
  name=w${d}d
  if [ ! -f "$OUT/$name/summary.json" ]; then
    rm -rf "$OUT/$name"
    /usr/bin/time -f "%e s %M KiB" -o "$OUT/$name.time" build/sinter run cases/paper_ss_column.toml --out "$OUT/$name" -q \
      --set build.layers=$LAYERS --set column.width=$(/usr/bin/python3 -c "print($d * 80e-6)") "$@"
  fi
  if [ ! -f "$OUT/${name}_xct/xct.json" ]; then
    rm -rf "$OUT/${name}_xct"
    build/sinter xct "$OUT/$name/column.h5" --out "$OUT/${name}_xct" --box "$(/usr/bin/python3 "$here/part_box.py" "$OUT/$name/column.h5")" > /dev/null
  fi
done
/usr/bin/python3 "$here/width.py" "$OUT" w10d w20d w40d
