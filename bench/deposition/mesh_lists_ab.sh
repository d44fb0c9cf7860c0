#!/bin/bash
# The cost of a turning part's rebuilds: one deposition scene run alternately with granular.mesh_lists_alone
# = true (a drifting mesh rebuilds its own list) and false (every drift forces a full neighbour build, the
# rule before 2026-12-16), REPEATS times each; prints each run's wall time, full builds and mesh-list builds,
# the medians and their ratio.
#   bench/deposition/mesh_lists_ab.sh [SCENE] [REPEATS] [BUILD] [extra sinter dem options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
scene=${1:-$root/cases/deposition_d6short.toml}
repeats=${2:-3}
build=${3:-$root/build}
shift $(( $# < 3 ? $# : 3 ))
out=$root/runs/mesh_lists_ab
mkdir -p "$out"
for k in $(seq 1 "$repeats"); do
  for alone in true false; do
    d=$out/${alone}_$k
    rm -rf "$d"
    "$build/sinter" dem "$scene" -o "$d" -q --set granular.mesh_lists_alone=$alone "$@" > /dev/null
    python3 -c "
import json,sys; s=json.load(open('$d/summary.json'))
print(f\"mesh_lists_alone={'$alone':5s} run $k: {s['wall_seconds']:.1f} s, {s['neighbour_builds']} full builds, {s.get('mesh_list_builds',0)} mesh-list builds, {s['steps']} steps\")"
  done
done
python3 - "$out" "$repeats" <<'PY'
import json, statistics, sys
out, n = sys.argv[1], int(sys.argv[2])
w = {a: [json.load(open(f"{out}/{a}_{k}/summary.json"))["wall_seconds"] for k in range(1, n + 1)] for a in ("true", "false")}
ratios = [f / t for t, f in zip(w["true"], w["false"])]
print(f"median wall: alone {statistics.median(w['true']):.1f} s, full {statistics.median(w['false']):.1f} s; "
      f"full/alone {statistics.median(w['false']) / statistics.median(w['true']):.2f}x (median of paired ratios "
      f"{statistics.median(ratios):.2f}x)")
PY
