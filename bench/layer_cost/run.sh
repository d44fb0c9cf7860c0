#!/usr/bin/env bash
# How a build's cost grows with its layer count, and what deep-part coarsening (thermal.coarsen_depth) and the
# checkpoint cadence (--checkpoint-share) change. Runs its scene (bench/layer_cost/scene.toml:
# column1d, 6 cells per layer) at 20, 100, 200 and 1000 layers: coarsening off with a checkpoint after every
# layer (the full column, the reference run in the same command), coarsening at 0.02 and 0.005 m with every
# layer's checkpoint, and at 0.01 and 0.005 m (the default) with the default cadence (checkpoints at most 10 %
# of the wall time); prints the median wall time of REPEATS runs, its ratio to the same configuration's 20
# layers, the peak resident size, and each coarsened run's largest per-layer differences from the full column.
#   bench/layer_cost/run.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=${1:-$src/build}
repeats=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for n in 20 100 200 1000; do
  for config in 0:1e-3:1 0.02:1e-3:1 0.005:1e-3:1 0.01:1e-3:0.1 0.005:1e-3:0.1; do
    IFS=: read -r depth tol share <<< "$config"
    for r in $(seq "$repeats"); do
      d="$out/n${n}_d${depth}_t${tol}_s${share}_r${r}"
      /usr/bin/time -f "%e %M" -o "$d.time" "$build/sinter" run "$here/scene.toml" --out "$d" -q \
        --set build.layers=$n --set thermal.coarsen_depth=$depth --set thermal.coarsen_packing_tolerance=$tol \
        --checkpoint-share "$share" > /dev/null
    done
  done
done
/usr/bin/python3 - "$out" "$repeats" <<'PY'
import json, statistics, sys
out, repeats = sys.argv[1], int(sys.argv[2])
def load(n, d, r):
    t, m = open(f"{out}/n{n}_d{d}_r{r}.time").read().split()
    return float(t), int(m), json.load(open(f"{out}/n{n}_d{d}_r{r}/summary.json"))
CONFIGS = (("0", "1e-3", "1"), ("0.02", "1e-3", "1"), ("0.005", "1e-3", "1"), ("0.01", "1e-3", "0.1"),
           ("0.005", "1e-3", "0.1"))
base = {}
print(f"{'layers':>6} {'coarsen_depth[m]':>16} {'tolerance':>9} {'ckpt share':>10} {'wall[s]':>8} {'x 20 layers':>11} {'ms/layer':>9} {'peak RSS[MB]':>12} "
      f"{'max|d rho|':>10} {'max|d Tmax|[K]':>14} {'part rho':>9}")
for n in (20, 100, 200, 1000):
    ref = load(n, "0_t1e-3_s1", 1)[2]
    for depth, tol, share in CONFIGS:
        d = f"{depth}_t{tol}_s{share}"
        runs = [load(n, d, r) for r in range(1, repeats + 1)]
        wall = statistics.median(t for t, _, _ in runs)
        rss = max(m for _, m, _ in runs) / 1024
        s = runs[0][2]
        if n == 20:
            base[d] = wall
        drho = max(abs(a["density_mean"] - b["density_mean"]) for a, b in zip(ref["layers"], s["layers"]))
        dT = max(abs(a["max_temperature"] - b["max_temperature"]) for a, b in zip(ref["layers"], s["layers"]))
        print(f"{n:>6} {depth:>16} {tol:>9} {share:>10} {wall:>8.2f} {wall / base[d]:>11.1f} {1000 * wall / n:>9.2f} {rss:>12.1f} "
              f"{drho:>10.2e} {dT:>14.3f} {s['density_mean']:>9.6f}")
PY
