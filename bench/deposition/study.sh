#!/usr/bin/env bash
# The deposition study in one command: runs a deposition scene at g = +1, 0, -1 (kappa = 1e-4 J/m^3)
# and for kappa = 1e-4 ... 1e5 J/m^3 at +1 g, then redraws the figures.
#   bench/deposition/study.sh [SCENE] [OUT]   (default: cases/deposition_d6short.toml, out/deposition_study)
# Runs go two at a time (one per core). Existing complete runs are kept: delete OUT to start over.
set -euo pipefail
cd "$(dirname "$0")/../.."
scene=${1:-cases/deposition_d6short.toml}
out=${2:-out/deposition_study}
sinter=${SINTER:-build/sinter}
mkdir -p "$out"
variants=("+1 1e-4" "0 1e-4" "-1 1e-4" "+1 1e-2" "+1 1" "+1 1e2" "+1 1e4" "+1 1e5")
pids=()
for v in "${variants[@]}"; do
  set -- $v
  dir="$out/g$1_k$2"
  [[ -f "$dir/summary.json" ]] && continue
  /usr/bin/python3 tests/deposition/run_variant.py "$sinter" "$scene" "$dir" "$1" "$2" > "$dir.log" 2>&1 &
  pids+=($!)
  if (( ${#pids[@]} >= 2 )); then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
for p in "${pids[@]}"; do wait "$p"; done
/usr/bin/python3 scripts/plot_deposition.py "$out"
