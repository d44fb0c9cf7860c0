#!/usr/bin/env bash
# Is the 0 g layer lost in LIGGGHTS 3.8.0 too? The CI deposition scene (cases/deposition_d6short.toml) run by
# LIGGGHTS from our settled +1 g bed, against our own branch from the same bed, move by move (README.md).
#   bench/deposition_peer/run.sh [BUILD_DIR] [G_LEVELS]      G_LEVELS: "0" (default), "0 1" (+1 g control), "-1"
# KAPPA (default 1e-4 J/m^3, the scene's) sets the PS-PS cohesion of the bed, the branches and the deck:
#   KAPPA=1e5 OUT=runs/peer_dep_k1e5 run.sh build "1 0 -1"
# Another scene of the same apparatus: SCENE=cases/deposition_d4rcp.toml OUT=runs/peer_d4rcp UNTIL=0.402
#   DIAMETER=0.004 GAP=0.020 run.sh build "-1 0 1"   (UNTIL: both engines stop there; default the scene's time)
# Steps (each skipped when its output exists; delete runs/peer_dep to redo all): the bed (bench/deposition/
# g_levels.py's: +1 g to 10 steps before T), the walls exported at the bed's time, the LIGGGHTS inputs, per
# g-level LIGGGHTS and our branch (1 core each, nice 19, one at a time), then the comparison tables.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
levels=${2:-0}
sinter="$build/sinter"
py=/usr/bin/python3   # h5py
scene=$(realpath "${SCENE:-$root/cases/deposition_d6short.toml}")
out=$(realpath -m "${OUT:-$root/runs/peer_dep}")
mkdir -p "$out"
until=${UNTIL:-$(sed -n 's/^time = \([0-9.eE+-]*\).*/\1/p' "$scene")}
cmp_args=(--diameter "${DIAMETER:-0.006}" --gap "${GAP:-0.0205}")
T=$(sed -n 's/^z_changes = \[\[\([0-9.eE+-]*\),.*/\1/p' "$scene")
dt=$(sed -n 's/^dt = \([0-9.eE+-]*\).*/\1/p' "$scene")
common=(--set granular.pairs.PS_PS.cohesion_energy_density=${KAPPA:-1e-4} --set granular.threads=1)

if [ ! -f "$out/bed/summary.json" ]; then
  echo "bed: $scene under +1 g to T - 10 dt"
  nice -n 19 "$sinter" dem "$scene" -q "${common[@]}" --set "granular.time=$($py -c "print(repr($T - 10 * $dt))")" \
    -o "$out/bed" > "$out/bed.log" 2>&1
fi
lig="$out/lig"
mkdir -p "$lig"
"$sinter" dem "$scene" "${common[@]}" --export-walls "$lig/walls" --from "$out/bed"
$py "$here/make_inputs.py" "$scene" "$out/bed" "$lig" "$until"
if [ -z "${SCENE:-}" ] && [ "${KAPPA:-1e-4}" = 1e-4 ]; then  # the CI scene's deck as generated, kept for reading (it reads bed.data and walls/)
  cp "$lig/in.deposition" "$here/in.deposition"
fi

for g in $levels; do
  G=$($py -c "print(repr(9.81 * $g))")
  lg="$out/lig_g$g"
  if [ ! -f "$lg/post/end.txt" ]; then
    rm -rf "$lg"; mkdir -p "$lg/post"
    cp -r "$lig/walls" "$lig/bed.data" "$lig/in.deposition" "$lig/schedule.json" "$lg/"
    echo "LIGGGHTS at $g g"
    t0=$(date +%s.%N)
    (cd "$lg" && nice -n 19 liggghts -in in.deposition -var g "$G" -log log.liggghts > stdout.txt 2>&1)
    t1=$(date +%s.%N)
    echo "$t1 - $t0" | bc > "$lg/wall_seconds.txt"
  fi
  ours="$out/ours_g$g"
  if [ ! -f "$ours/summary.json" ]; then
    echo "sinter at $g g (branch from the bed)"
    rm -rf "$ours"
    nice -n 19 "$sinter" dem "$scene" -q --from "$out/bed" -o "$ours" "${common[@]}" --set granular.snapshot_interval=0.001 \
      --set "granular.time=$until" --set "granular.gravity.z_changes=[[$T, $($py -c "print(repr(-9.81 * $g))")]]" > "$out/ours_g$g.log" 2>&1
  fi
  echo
  echo "== $g g =="
  echo "wall seconds: LIGGGHTS $(cat "$lg/wall_seconds.txt") s (from T: $(grep -h 'Loop time' "$lg/log.liggghts" | awk '{s += $4} END {printf "%.1f", s}') s of loops);" \
       "sinter $($py -c "import json; s = json.load(open('$ours/summary.json')); print(round(s['wall_seconds'] - json.load(open('$out/bed/summary.json'))['wall_seconds'], 1))") s (the branch alone)"
  $py "$here/compare.py" "$sinter" "$ours" "$lg" --label "$g g: " "${cmp_args[@]}"
done
