#!/bin/sh
# Speed against accuracy on the particle column (docs/column.md): the paper's SS print (network limit, as the
# case) on a 10 d column, LAYERS layers (20), as shipped and with one change each: one-way coupling, a 5x
# larger sintering step bound, a 10x stiffer DEM modulus, the column's temperature sampling 5x and 20x
# coarser than the heat solver's 0.05 s (and 5x with the 5x step bound), and one-way with the cells matched
# to the column (its packing and network limit: particle-scale against continuum sintering on one history).
# Prints per variant the wall time, the layers' mean density and spread, the cells' density, and the change
# against the first variant. VARIANTS (a space-separated list) runs a subset.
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
VARIANTS=${VARIANTS:-shipped one_way step_1e-2 modulus_50MPa interval_0.25 interval_1 interval_0.25_step_1e-2 one_way_matched}
for v in $VARIANTS; do
  case $v in
    shipped) run shipped ;;
    one_way) run one_way --set column.coupling=one_way ;;
    step_1e-2) run step_1e-2 --set column.max_approach_step=1e-2 ;;
    modulus_50MPa) run modulus_50MPa --set column.youngs_modulus=50e6 ;;
    interval_0.25) run interval_0.25 --set column.sinter_interval=0.25 ;;
    interval_1) run interval_1 --set column.sinter_interval=1 ;;
    interval_0.25_step_1e-2) run interval_0.25_step_1e-2 --set column.sinter_interval=0.25 --set column.max_approach_step=1e-2 ;;
    # Particle-scale against continuum sintering on one thermal history: one-way, the cells started at the
    # column's compressed packing (0.58) with the column's network limit, so the two differ by the model only.
    one_way_matched) run one_way_matched --set column.coupling=one_way --set compression.max_packing=0.58 \
      --set sintering.network_strain_limit=0.0314 ;;
    *) echo "unknown variant $v" >&2; exit 2 ;;
  esac
done
/usr/bin/python3 "$(dirname "$0")/fidelity.py" "$OUT" $VARIANTS
