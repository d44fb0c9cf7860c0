#!/bin/sh
# Speed against accuracy on the particle column (docs/column.md): the paper's SS print (network limit, as the
# case) at 20 layers on a 10 d column, as shipped and with one change each: one-way coupling, a 5x larger
# sintering step, a 10x stiffer DEM modulus. Prints per variant the wall time, the layers' mean density and
# spread, and the change against the shipped settings.
#   bench/column/fidelity.sh [OUT] [LAYERS]
set -e
OUT=${1:-runs/bench_column_fidelity}
LAYERS=${2:-20}
mkdir -p "$OUT"
run() {
  name=$1; shift
  if [ ! -f "$OUT/$name/summary.json" ]; then
    rm -rf "$OUT/$name"
    /usr/bin/time -v build/sinter run cases/paper_ss_column.toml --out "$OUT/$name" -q --set build.layers=$LAYERS \
      --set column.width=0.8e-3 "$@" 2> "$OUT/$name.time"
  fi
}
run shipped
run one_way --set column.coupling=one_way
run step_1e-2 --set column.max_approach_step=1e-2
run modulus_50MPa --set column.youngs_modulus=50e6
/usr/bin/python3 "$(dirname "$0")/fidelity.py" "$OUT" shipped one_way step_1e-2 modulus_50MPa
