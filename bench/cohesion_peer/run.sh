#!/usr/bin/env bash
# Cohesion peer: 5,000 spheres settling in a closed box at SJKR kappa = 0, 1e4 and 1e5 J/m^3 (hertz +
# history + epsd2 + sjkr), sinter against LIGGGHTS 3.8.0 from the same initial particles, each code at its
# defaults (no tangential_reduce in either). Prints the bulk packing fraction of both per kappa, their
# difference (target: within 0.01), the bed's kinetic energy at the end (at rest?) and each run's wall time.
# Needs `scripts/install-deps.sh --peer`. The two codes run side by side, one core each.
#   bench/cohesion_peer/run.sh [BUILD_DIR] [OUT_DIR] ["KAPPAS"]
# REDUCE=on runs both with the cohesive pull in the friction caps instead (ours tangential_reduce = true,
# LIGGGHTS `tangential_reduce on`): the option checked against the peer too.
set -euo pipefail
py=${PYTHON:-/usr/bin/python3}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out=${2:-$root/runs/bench_cohesion_peer}
kappas=${3:-"0 1e4 1e5"}
reduce=${REDUCE:-off}
ours_reduce=$([ "$reduce" = on ] && echo true || echo false)
mkdir -p "$out"
out=$(cd "$out" && pwd)
scene="$here/scene.toml"
steps=200000   # 0.6 s at dt = 3e-6 s, as in the scene

# The same initial particles for both: our seeded insertion, one step old.
"$build/sinter" dem "$scene" --out "$out/init" --set granular.time=3e-6 -q
"$py" "$root/bench/settling/make_liggghts_data.py" --types 2 "$out/init/particles_final.csv" 1050 0 0.03 0 0.03 0 0.1 \
  "$out/data.cohesion"

timed() {  # timed FILE CMD...: runs CMD, writes its start and end time (s) to FILE
  local f=$1; shift
  local t0; t0=$(date +%s.%N)
  "$@"
  echo "$t0 $(date +%s.%N)" > "$f"
}
for k in $kappas; do
  mkdir -p "$out/lig_$k"
  timed "$out/ours_$k.time" "$build/sinter" dem "$scene" --out "$out/ours_$k" -q \
    --set "granular.pairs.PS_PS.cohesion_energy_density=$k" --set "granular.pairs.PS_PS.tangential_reduce=$ours_reduce" &
  ours=$!
  (cd "$out/lig_$k" && timed "$out/lig_$k.time" liggghts -in "$here/in.cohesion" -var steps $steps -var kappa "$k" -var reduce "$reduce" \
     -var out "$out/lig_$k" -var data "$out/data.cohesion" -log "$out/lig_$k/log.liggghts" > /dev/null) &
  lig=$!
  wait $ours
  wait $lig
done

"$py" "$here/table.py" "$out" $kappas | tee "$out/result.txt"
