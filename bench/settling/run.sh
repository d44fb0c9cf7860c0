#!/usr/bin/env bash
# Settling of 5,000 spheres in a closed box: sinter vs LIGGGHTS 3.8.0 from the
# same initial particles. Prints the bulk packing fraction of both, their
# difference (target: within 0.01), and the wall time and particle-steps/s of
# each run. Needs `scripts/install-deps.sh --peer` (the liggghts package).
#   bench/settling/run.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
py=${PYTHON:-/usr/bin/python3}   # Debian's, with python3-numpy
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out=${2:-$root/runs/bench_settling}
mkdir -p "$out/liggghts"
out=$(cd "$out" && pwd)
scene="$root/cases/dem_settling_box.toml"
steps=200000   # 0.6 s at dt = 3e-6 s, as in the scene

# The same initial particles for both: our seeded insertion, one step old (v ~ g dt).
"$build/sinter" dem "$scene" --out "$out/init" --set granular.time=3e-6 -q
"$py" "$here/make_liggghts_data.py" "$out/init/particles_final.csv" 1050 0 0.03 0 0.03 0 0.1 "$here/data.settling"

t0=$(date +%s.%N)
"$build/sinter" dem "$scene" --out "$out/sinter" -q
t1=$(date +%s.%N)
(cd "$here" && liggghts -in in.settling -var steps $steps -var out "$out/liggghts" -log "$out/liggghts/log.liggghts" > /dev/null)
t2=$(date +%s.%N)

"$py" "$here/packing.py" "$out/sinter/particles_final.csv" "$out/liggghts/final.dump" | tee "$out/packing.txt"
"$py" - "$out" "$t0" "$t1" "$t2" <<'PY'
import json, re, sys
out, t0, t1, t2 = sys.argv[1], *map(float, sys.argv[2:])
phi = [float(re.search(r"packing fraction ([0-9.]+)", l).group(1)) for l in open(f"{out}/packing.txt")]
s = json.load(open(f"{out}/sinter/summary.json"))
n, steps = s["particles"], s["steps"]
ours, lig = t1 - t0, t2 - t1
print(f"packing fraction: sinter {phi[0]:.4f}, LIGGGHTS {phi[1]:.4f}, difference {phi[0] - phi[1]:+.4f} (target |diff| <= 0.01)")
print(f"wall time: sinter {ours:.1f} s ({n * steps / ours:.3g} particle-steps/s), "
      f"LIGGGHTS {lig:.1f} s ({n * steps / lig:.3g} particle-steps/s), ratio {lig / ours:.2f}x")
PY
