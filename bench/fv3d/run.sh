#!/usr/bin/env bash
# fv3d benchmark and speed/accuracy table (docs/thermal.md).
#   bench/fv3d/run.sh [BUILD_DIR] [--quick]
# 1. One build layer of NX x NY x 42 cells (default 155 x 155 x 42 = 1.009e6) heated for
#    HEAT seconds (default 20) on 1 and 2 MPI ranks, REPEAT times each (default 3; the
#    median is reported), for the default CG + block-Jacobi ILU and for CG + BoomerAMG.
#    Override with NX=.. NY=.. HEAT=.. REPEAT=.. in the environment.
# 2. A 3-layer paper_ss_fv3d run per grid resolution / tolerance / model, with the peak
#    temperature and sintered depth against the finest run (table.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out="$root/runs/fv3d"
py=${PYTHON:-/usr/bin/python3}
mkdir -p "$out"
NX=${NX:-155}; NY=${NY:-155}; HEAT=${HEAT:-20}; REPEAT=${REPEAT:-3}
mpirun=(mpirun --allow-run-as-root --oversubscribe)

: > "$out/bench.txt"
for pc in "-pc_type bjacobi" "-pc_type hypre"; do
  for np in 1 2; do
    for r in $(seq "$REPEAT"); do
      line=$("${mpirun[@]}" -np "$np" "$build/bench_fv3d" "$NX" "$NY" "$HEAT" $pc)
      echo "pc ${pc#-pc_type } $line" | tee -a "$out/bench.txt"
    done
  done
done
"$py" - "$out/bench.txt" <<'PY'
import sys, statistics, collections
rows = collections.defaultdict(list)
for line in open(sys.argv[1]):
    t = line.split()
    d = dict(zip(t[0::2], t[1::2]))
    rows[(d["pc"], int(d["ranks"]))].append(d)
print("| preconditioner | ranks | cells | heated | wall (median) | steps | Newton | linear/Newton | unknowns x steps / s |")
print("|---|---|---|---|---|---|---|---|---|")
for (pc, np), ds in sorted(rows.items()):
    w = statistics.median(float(d["wall"]) for d in ds)
    d = ds[0]
    print(f"| {pc} | {np} | {float(d['cells']):.3g} | {d['heat']} s | {w:.1f} s ({len(ds)} runs) | {d['steps']} | "
          f"{d['newton']} | {float(d['linear_per_newton']):.1f} | {float(d['cells'])*int(d['steps'])/w:.3g} |")
PY

if [[ "${2:-}" != "--bench-only" ]]; then
  "$py" "$here/table.py" "$build/sinter" "$root/cases/paper_ss_fv3d.toml" "$out/table"
fi
