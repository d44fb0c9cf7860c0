#!/usr/bin/env bash
# Regenerates every gold file from the current build: run it only on purpose,
# after checking why the numbers moved, and say why in the commit message.
#   tests/gold/regenerate.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
for scene in "$here"/../regression/layers_*.toml; do
  name=$(basename "$scene" .toml)
  python3 "$here/run_gold.py" "$build/sinter" "$scene" "$here/$name.json" "$build/gold_regen/$name" --every-layer-sinters --regenerate
done
for case in paper_ss_ground paper_rs_ground paper_ss_linear_melt paper_rs_linear_melt; do
  for n in 1 5 20 40; do
    python3 "$here/run_gold.py" "$build/sinter" "$here/../../cases/$case.toml" "$here/${case}_$n.json" \
      "$build/gold_regen/${case}_$n" --set build.layers=$n --regenerate
  done
done
for case in oven_known_good oven_linear_melt; do
  python3 "$here/run_gold.py" "$build/sinter" "$here/../../cases/$case.toml" "$here/${case}_1.json" \
    "$build/gold_regen/${case}_1" --regenerate
done
