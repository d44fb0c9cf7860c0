#!/usr/bin/env bash
# Which reading of the paper's stiffness table reproduces LIGGGHTS? A head-on
# impact of two 2 mm spheres at +-V m/s, 20,000 steps of 5e-7 s, in LIGGGHTS'
# hertz/stiffness and in sinter's hertz/stiffness; sinter's hertz/paper is
# refused at this dt (its damping limit is ~1e-13 s).
#   bench/impact_peer/run.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out="$root/runs/bench_impact"
mkdir -p "$out"
for v in 0.05 0.5; do
  printf 'x,y,z,vx,vy,vz,wx,wy,wz,radius,type\n-0.00101,0,0,%s,0,0,0,0,0,0.001,1\n0.00101,0,0,-%s,0,0,0,0,0,0.001,1\n' "$v" "$v" > "$here/pair.csv"
  "$build/sinter" dem "$here/scene.toml" --out "$out/sinter_$v" -q > /dev/null
  (cd "$here" && liggghts -in in.impact -var v "$v" -log "$out/log.liggghts.$v" > "$out/liggghts_$v.txt")
  lig=$(grep '^RESULT' "$out/liggghts_$v.txt")
  ours=$(sed -n 3p "$out/sinter_$v/particles_final.csv")
  echo "V = $v m/s: LIGGGHTS ${lig#RESULT }"
  echo "V = $v m/s: sinter   x1 $(echo "$ours" | cut -d, -f1) vx1 $(echo "$ours" | cut -d, -f4) (second sphere, line 3 of particles_final.csv)"
done
"$build/sinter" dem "$here/scene.toml" --out "$out/sinter_paper" --set 'granular.pairs.PS_PS.model="hertz/paper"' -q 2>&1 | head -1 || true
