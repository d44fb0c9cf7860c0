#!/usr/bin/env bash
# Oblique impacts in LIGGGHTS 3.8.0, the peer of tests/unit/test_contact_oblique.cpp (ObliquePeer.*): a 2 mm
# sphere on a plane and two equal spheres, approach speed vn = 0.1 m/s (relative for the pair), tangential
# speed vt = tan(theta) vn of the centre, mu = 0.3, restitution 1 (undamped) and 0.5, no gravity,
# dt = tc / 2000 (tc = Hertz contact time at vn, sinter's hertz_contact_time: 2.9432 (5 m* / (4 K))^0.4 vn^-0.2,
# K = 4/3 Y* sqrt(R*)), 2,500 steps from touching (the contact lasts ~2,000). Prints, per case, the velocity and
# angular velocity after the impact with 15 digits (LIGGGHTS' print), the rows the test's table holds.
#   bench/impact_peer/oblique.sh [OUT_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$here/../../runs/bench_oblique}
mkdir -p "$out"
steps=2500
dt_of() {  # wall (1|0), vn: tc / 2000 with sinter's Hertz contact time, printed to 17 digits
  /usr/bin/python3 - "$1" "$2" <<'PY'
import math, sys
wall, vn = int(sys.argv[1]), float(sys.argv[2])
R, rho, E, nu = 1e-3, 1050.0, 5e7, 0.3
m = rho * 4.0 / 3.0 * math.pi * R ** 3
y = 1.0 / (2.0 * (1.0 - nu * nu) / E)
meff, reff = (m, R) if wall else (0.5 * m, 0.5 * R)
K = 4.0 / 3.0 * y * math.sqrt(reff)
tc = 2.9432 * (5.0 * meff / (4.0 * K)) ** 0.4 * vn ** -0.2
print(repr(tc / 2000.0))
PY
}
vn=0.1
for wall in 1 0; do
  dt=$(dt_of $wall $vn)
  for case in "0.2 1.0" "1.0 1.0" "3.0 1.0" "1.0 0.5" "3.0 0.5"; do
    set -- $case
    tn=$1 e=$2
    vt=$(/usr/bin/python3 -c "print(repr($tn * $vn))")
    log="$out/log.oblique.w$wall.t$tn.e$e"
    res=$(cd "$here" && liggghts -in in.oblique -var wall $wall -var vn $vn -var vt "$vt" -var dt "$dt" \
          -var steps $steps -var e $e -var mu 0.3 -log "$log" | grep '^RESULT')
    echo "wall $wall tan $tn e $e dt $dt steps $steps: ${res#RESULT }"
  done
done
