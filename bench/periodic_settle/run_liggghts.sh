#!/usr/bin/env bash
# LIGGGHTS 3.8.0 side of the periodic-settle peer comparison: 1500 spheres
# (d = 2 mm) settle for 0.5 s in a 16 x 16 mm box periodic in x and y
# (liggghts_settle.in), then packing.py gives the bulk solid fraction.
# 1 MPI rank, 1 thread. Needs the Debian package liggghts and python3-numpy.
#   bench/periodic_settle/run_liggghts.sh [OUT_DIR]      (default: a new temp dir)
#   STEPS=N to shorten the run (default 250000 = 0.5 s at dt = 2e-6 s)
set -euo pipefail
py=/usr/bin/python3
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-$(mktemp -d /tmp/periodic_settle.XXXXXX)}
mkdir -p "$out" && cd "$out"
steps=${STEPS:-250000}
L=0.016

OMP_NUM_THREADS=1 /usr/bin/time -f "%e s %M KB" -o time.txt \
    liggghts -in "$here/liggghts_settle.in" -var steps "$steps" -log log.liggghts > screen.txt

# Insertion check: smallest centre distance over 2r, periodic images included.
"$py" - init.dump $L <<'PY'
import sys, numpy as np
a = np.loadtxt(sys.argv[1], skiprows=9); L = float(sys.argv[2])
d = a[:, None, 1:4] - a[None, :, 1:4]; d[..., :2] -= L * np.round(d[..., :2] / L)
D = np.sqrt((d ** 2).sum(-1)) / (a[:, None, 4] + a[None, :, 4]); np.fill_diagonal(D, np.inf)
print(f"inserted: {len(a)} spheres, min centre distance / (ri + rj) = {D.min():.4f} (periodic)")
PY
echo "LIGGGHTS warnings: $(grep -c WARNING screen.txt || true)"; grep WARNING screen.txt | sort | uniq -c || true
# thermo lines: step atoms ke erot rayleigh-fraction hertz-fraction cpu
awk '$1 ~ /^[0-9]+$/ && $2 ~ /^[0-9]+$/ && NF == 7' screen.txt > thermo.txt
echo "kinetic energy (step, translational, rotational [J]):"
awk '$1 > 0 && $1 % 50000 == 0 {print "  " $1, $3, $4}' thermo.txt
awk -v s=$steps '$1 > s - 10000 && $3 > m {m = $3} END {print "max translational ke over the last 10000 steps: " m " J"}' thermo.txt
awk 'END {print "dt / Rayleigh time: " $5 ", dt / Hertz time (last check): " $6}' thermo.txt
echo "wall time: $(cat time.txt)"
grep '^FINAL' screen.txt | awk '{print "steps: " $3 "\nfinal kinetic energy: " $5 " J (translational), " $7 " J (rotational)"}'
"$py" "$here/packing.py" final.dump $L $L
echo "output: $out"
