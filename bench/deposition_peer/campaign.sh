#!/usr/bin/env bash
# Every peer run the validation's gold file needs for one kappa: run.sh at +1, 0 and -1 g, then scatter.sh
# twice per g-level (ours reorder_interval 7 and 13, LIGGGHTS skin 0.8 and 1.2 mm). About 1 h on one core
# (nine LIGGGHTS runs of ~5.5 min, nine of ours of ~1 min). Then bench/deposition_peer/gold.py.
#   KAPPA=1e-4 OUT=runs/peer_dep       bench/deposition_peer/campaign.sh [BUILD_DIR]
#   KAPPA=1e5  OUT=runs/peer_dep_k1e5  bench/deposition_peer/campaign.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
"$here/run.sh" "$build" "1 0 -1"
for g in 1 0 -1; do
  "$here/scatter.sh" "$build" "$g" 7 0.0008
  "$here/scatter.sh" "$build" "$g" 13 0.0012
done
