#!/bin/sh
# The compaction law's DEM source per powder (issue 28, item 1; docs/calibration.md "Compaction law"): the
# periodic bed of run.sh pressed at the particle column's contact parameters (friction 0.5; SS smooth, RS with
# rolling friction RS_MU EPSD2 from the flow-energy test, cases/paper_rs_column.toml), each at two stiffnesses (5e7 and 5e8 Pa) so that
# fit_law.py can separate the spheres' elastic compaction (Hertz: strain ~ (P/Y)^(2/3)) from rearrangement and
# extrapolate to real PS (3.2 GPa); and SS with SJKR cohesion 1e4 J/m^3 (the paper's kappa range), also at both.
# usage: bench/compaction/powders.sh [BUILD_DIR] [OUT]     (about 30 minutes on 2 cores)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
out=${2:-/tmp/sinter_compaction_powders}
mkdir -p "$out"
run() {  # name, then --set overrides
  name=$1; shift
  if [ ! -f "$out/$name/timeseries.csv" ]; then
    rm -rf "$out/$name"
    "$build/sinter" dem "$here/periodic_compaction.toml" --out "$out/$name" -q \
      --set granular.pairs.PS_PS.friction=0.5 "$@" > /dev/null
  fi
  echo "== $name"
  /usr/bin/python3 "$here/fit.py" "$out/$name/timeseries.csv"
}
Y7="--set granular.types.PS.youngs_modulus=5e7 --set granular.dt=1.2e-6"
Y8="--set granular.types.PS.youngs_modulus=5e8 --set granular.dt=4e-7"
# RS's rolling friction: where the flow-energy test's E*(RS)/E*(SS) is the paper's 1.15 (bench/flow_energy,
# result_2026-12-24.txt). RS jams looser and stiffer than SS: its bed is reached earlier (at rolling friction 0.1
# it passed 15 kPa by 1.15 s and blew up at 1.206 s), so its runs stop at 1.2 s.
RS_MU=${RS_MU:-0.030}
RS="--set granular.pairs.PS_PS.rolling=epsd2 --set granular.pairs.PS_PS.rolling_friction=$RS_MU --set granular.time=1.2"
run SS_Y5e7 $Y7
run SS_Y5e8 $Y8
run RS_Y5e7 $Y7 $RS
run RS_Y5e8 $Y8 $RS
run SS_Y5e7_kappa1e4 $Y7 --set granular.pairs.PS_PS.cohesion_energy_density=1e4
run SS_Y5e8_kappa1e4 $Y8 --set granular.pairs.PS_PS.cohesion_energy_density=1e4
# Does the law's strain depend on the deposit? A looser bed: settled with rolling friction 0.1 (1.0 s, the lid
# still above it), then pressed with SS's contacts from 1 mm above its top (compaction_from_bed.toml).
LOOSE="--set granular.pairs.PS_PS.rolling=epsd2 --set granular.pairs.PS_PS.rolling_friction=0.1"
if [ ! -f "$out/RS_bed_Y5e7/particles_final.csv" ]; then
  rm -rf "$out/RS_bed_Y5e7"
  "$build/sinter" dem "$here/periodic_compaction.toml" --out "$out/RS_bed_Y5e7" -q \
    --set granular.pairs.PS_PS.friction=0.5 $Y7 $LOOSE --set granular.time=1.0 > /dev/null
fi
for y in Y7 Y8; do
  eval "set_y=\$$y"
  name=SS_fromRSbed_$( [ $y = Y7 ] && echo Y5e7 || echo Y5e8 )
  if [ ! -f "$out/$name/timeseries.csv" ]; then
    rm -rf "$out/$name"
    "$build/sinter" dem "$here/compaction_from_bed.toml" --out "$out/$name" -q \
      --set granular.particles_file="$out/RS_bed_Y5e7/particles_final.csv" \
      --set granular.pairs.PS_PS.friction=0.5 $set_y > /dev/null
  fi
done
echo "== law for real PS, per powder (fit_law.py)"
for p in SS RS SS_kappa1e4; do
  case $p in SS_kappa1e4) a=SS_Y5e7_kappa1e4; b=SS_Y5e8_kappa1e4 ;; *) a=${p}_Y5e7; b=${p}_Y5e8 ;; esac
  echo "-- $p"
  /usr/bin/python3 "$here/fit_law.py" "$out/$a/timeseries.csv" 5e7 "$out/$b/timeseries.csv" 5e8
done
echo "-- SS contacts on the looser bed"
/usr/bin/python3 "$here/fit_law.py" "$out/SS_fromRSbed_Y5e7/timeseries.csv" 5e7 "$out/SS_fromRSbed_Y5e8/timeseries.csv" 5e8 \
  --lid0=0.0458
