#!/usr/bin/env bash
# DEM speed against accuracy: settled packing fraction, the bottom wall's load
# against the bed's weight, maximum overlap and wall time for
#   - dt at 0.86, 0.43 and 0.21 of the safe step (Y = 5 MPa),
#   - Young's modulus 5 GPa (reference, PS is ~3 GPa) softened 10x, 100x, 1000x, each at 0.86 of its safe step,
#   - coarse graining: 2x the diameter (250 spheres) in the same box.
# Two runs at a time, one thread each. Writes results.csv and a Markdown table.
#   bench/speed_accuracy/run.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out="$root/runs/speed_accuracy"
py=${PYTHON:-/usr/bin/python3}
mkdir -p "$out"
# name | --set overrides (safe dt scales as Y^(-2/5) and linearly with the radius)
cases=(
  "dt_0.86|granular.dt=3e-6"
  "dt_0.43|granular.dt=1.5e-6"
  "dt_0.21|granular.dt=7.5e-7"
  "Y_5e9_ref|granular.types.PS.youngs_modulus=5e9 granular.dt=1.9e-7"
  "Y_5e8_soft10|granular.types.PS.youngs_modulus=5e8 granular.dt=4.75e-7"
  "Y_5e7_soft100|granular.types.PS.youngs_modulus=5e7 granular.dt=1.2e-6"
  "coarse_2x|granular.insert.radius=2e-3 granular.insert.count=250 granular.dt=6e-6"
)
run_case() {
  local name=$1 sets=$2 args=()
  for s in $sets; do args+=(--set "$s"); done
  local t0 t1
  t0=$(date +%s.%N)
  "$build/sinter" dem "$here/scene.toml" --out "$out/$name" -q "${args[@]}" > /dev/null
  t1=$(date +%s.%N)
  echo "$name $(echo "$t1 - $t0" | bc)" >> "$out/times.txt"
}
: > "$out/times.txt"
i=0
for c in "${cases[@]}"; do
  run_case "${c%%|*}" "${c#*|}" &
  i=$((i + 1))
  if (( i % 2 == 0 )); then wait; fi
done
wait
"$py" "$here/table.py" "$out" | tee "$out/table.md"
