#!/usr/bin/env bash
# Mesh-wall contacts, sinter vs LIGGGHTS 3.8.0 (fix mesh/surface + fix wall/gran) on the same STL floor
# (4,608 triangles) under the same 3,456 spheres (576 of them resting on it), Hertz + history, 5,000
# steps, 1 core each; runs alternated, medians of REPEATS (default 3). Prints seconds, particle-steps per
# second and the ratio.
#   bench/mesh_peer/run.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
repeats=${2:-3}
py=${PYTHON:-/usr/bin/python3}
out="$root/runs/bench_mesh"
mkdir -p "$out"
"$py" "$here/make_inputs.py" "$here"
results="$out/times.txt"
: > "$results"
for rep in $(seq "$repeats"); do
  t0=$(date +%s.%N)
  "$build/sinter" dem "$here/scene.toml" --out "$out/sinter" -q > /dev/null
  t1=$(date +%s.%N)
  echo "sinter $(echo "$t1 - $t0" | bc)" >> "$results"
  t0=$(date +%s.%N)
  (cd "$here" && liggghts -in in.mesh -log "$out/log.liggghts" > /dev/null)
  t1=$(date +%s.%N)
  echo "liggghts $(echo "$t1 - $t0" | bc)" >> "$results"
done
"$py" - "$results" <<'PY'
import statistics, sys
t = {}
for line in open(sys.argv[1]):
    code, sec = line.split()
    t.setdefault(code, []).append(float(sec))
n, steps = 3456, 5000
s, l = statistics.median(t["sinter"]), statistics.median(t["liggghts"])
print(f"{n} spheres x {steps} steps on a 4,608-triangle STL floor, 1 core, medians of {len(t['sinter'])} "
      f"(all: sinter {t['sinter']}, LIGGGHTS {t['liggghts']})")
print(f"sinter {s:.1f} s = {n * steps / s:.3g} particle-steps/s; LIGGGHTS {l:.1f} s = {n * steps / l:.3g} "
      f"particle-steps/s; ratio {l / s:.2f}x")
PY
