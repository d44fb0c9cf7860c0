#!/bin/sh
# RS's flow energy from cohesion instead of roughness. The flow-energy test cannot tell the sub-micron dust
# coating's cohesion from its roughness: both raise E*. Here SS's contacts gain SJKR cohesion kappa, and the
# script measures two things at each kappa:
#   - the traverse of run.sh on the SS-settled bed (seed 11), with kappa on the traverse only, so the two
#     powders differ by their contacts alone, as in the rolling-friction runs;
#   - a bed settled with kappa itself, whose packing (solid volume over the vessel up to the bed top) is what
#     the cohesion would do to a deposit.
# It prints E*, E*/E*(SS), the settled packing and its ratio to SS's. A kappa that reaches the paper's E* ratio
# of 1.15 and loosens the bed by the paper's 7 % would explain RS's density; the rolling friction does not
# (docs/calibration.md, "RS's roughness").
# usage: bench/flow_energy/cohesion.sh [BUILD_DIR] [OUT] [KAPPA LIST]      (each traverse about 5 min on 2 cores)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
out=${2:-/tmp/sinter_flow_energy_cohesion}
kappas=${3:-1e3 1e4}
case " $kappas " in *" 0 "*) ;; *) kappas="0 $kappas" ;; esac   # SS itself, the ratios' reference
mkdir -p "$out"
/usr/bin/python3 "$here/make_blade.py" "$here/blade.stl"
settle() {  # dir kappa
  if [ ! -f "$1/particles_final.csv" ]; then
    rm -rf "$1"
    "$build/sinter" dem "$here/settle.toml" --out "$1" -q --set granular.insert.seed=11 \
      --set granular.pairs.PS_PS.cohesion_energy_density="$2" > /dev/null
  fi
}
settle "$out/bed_0" 0
for k in $kappas; do
  run=$out/traverse_kappa$k
  if [ ! -f "$run/timeseries.csv" ]; then
    rm -rf "$run"
    "$build/sinter" dem "$here/traverse.toml" --out "$run" -q \
      --set granular.particles_file="$out/bed_0/particles_final.csv" \
      --set granular.pairs.PS_PS.cohesion_energy_density="$k" > /dev/null
  fi
  settle "$out/bed_$k" "$k"
done
/usr/bin/python3 - "$out" "$here/energy.py" $kappas <<'PY'
import math, subprocess, sys
import numpy as np
out, energy, kappas = sys.argv[1], sys.argv[2], sys.argv[3:]
def column(p, name):  # by the header's name (units stripped by genfromtxt: "z[m]" -> "zm")
    return p[next(n for n in p.dtype.names if n.rstrip("m") == name)]
def packing(bed):
    p = np.genfromtxt(f"{bed}/particles_final.csv", delimiter=",", names=True)
    r, z = column(p, "radius"), column(p, "z")
    h = float(np.mean(np.sort(z)[-100:]) + np.mean(r))
    return float(np.sum(4.0 / 3.0 * np.pi * r ** 3)) / (math.pi * 0.02 ** 2 * h)
print(f"{'kappa[J/m^3]':>12} {'E*':>7} {'E*/E*(SS)':>9} {'settled packing':>15} {'/ SS':>6}")
def flow_energy(k):
    line = subprocess.run([sys.executable, energy, f"{out}/traverse_kappa{k}/timeseries.csv",
                           f"{out}/bed_0/particles_final.csv"], capture_output=True, text=True, check=True).stdout
    return float(line.split("E*=")[1])
e0, p0 = flow_energy("0"), packing(f"{out}/bed_0")
for k in kappas:
    e, p = flow_energy(k), packing(f"{out}/bed_{k}")
    print(f"{k:>12} {e:7.4f} {e / e0:9.4f} {p:15.4f} {p / p0:6.4f}")
PY
