#!/usr/bin/env bash
# How far apart two runs of ONE engine end when only round-off differs: the scale against which the
# LIGGGHTS-vs-ours differences of run.sh are read. After run.sh (it needs runs/peer_dep/bed and lig/).
#   bench/deposition_peer/scatter.sh [BUILD_DIR] [G] [REORDER] [SKIN]   (defaults 0 g, 7, 0.0012)
# SCENE, OUT, UNTIL, DIAMETER, GAP as for run.sh (another scene of the apparatus, after its run.sh).
# Ours: the branch with granular.reorder_interval REORDER (the scene's is 10: the particles' storage order,
# so the order of the force sums, changes; nothing else). LIGGGHTS: the same deck with a neighbour skin of
# SKIN m instead of 0.001 (list contents and order change; the forces do not). Printed as compare.py's
# tables (perturbed ours vs perturbed LIGGGHTS); compare them with run.sh's.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
g=${2:-0}
reorder=${3:-7}
skin=${4:-0.0012}
py=/usr/bin/python3
scene=$(realpath "${SCENE:-$root/cases/deposition_d6short.toml}")
out=$(realpath -m "${OUT:-$root/runs/peer_dep}")
until=${UNTIL:-$(sed -n 's/^time = \([0-9.eE+-]*\).*/\1/p' "$scene")}
cmp_args=(--diameter "${DIAMETER:-0.006}" --gap "${GAP:-0.0205}")
T=$(sed -n 's/^z_changes = \[\[\([0-9.eE+-]*\),.*/\1/p' "$scene")
ours="$out/ours_g${g}_reorder$reorder"
if [ ! -f "$ours/summary.json" ]; then
  rm -rf "$ours"
  nice -n 19 "$build/sinter" dem "$scene" -q --from "$out/bed" -o "$ours" --set granular.pairs.PS_PS.cohesion_energy_density=${KAPPA:-1e-4} \
    --set granular.threads=1 --set granular.snapshot_interval=0.001 --set granular.reorder_interval=$reorder --set "granular.time=$until" \
    --set "granular.gravity.z_changes=[[$T, $($py -c "print(repr(-9.81 * $g))")]]" > "$ours.log" 2>&1
fi
lg="$out/lig_g${g}_skin$skin"
if [ ! -f "$lg/post/end.txt" ]; then
  rm -rf "$lg"; mkdir -p "$lg/post"
  cp -r "$out/lig/walls" "$out/lig/bed.data" "$out/lig/schedule.json" "$lg/"
  sed "s/^neighbor        0.001 bin/neighbor        $skin bin/" "$out/lig/in.deposition" > "$lg/in.deposition"
  grep -q "^neighbor        $skin bin" "$lg/in.deposition"
  t0=$(date +%s.%N)
  (cd "$lg" && nice -n 19 liggghts -in in.deposition -var g "$($py -c "print(repr(9.81 * $g))")" -log log.liggghts > stdout.txt 2>&1)
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc > "$lg/wall_seconds.txt"
fi
echo "wall seconds: LIGGGHTS $(cat "$lg/wall_seconds.txt" 2>/dev/null || echo '?') s; sinter $($py -c "import json; print(round(json.load(open('$ours/summary.json'))['wall_seconds'] - json.load(open('$out/bed/summary.json'))['wall_seconds'], 1))") s"
$py "$here/compare.py" "$build/sinter" "$ours" "$lg" --label "$g g, perturbed (ours reorder_interval $reorder, LIGGGHTS skin $skin m): " "${cmp_args[@]}"
