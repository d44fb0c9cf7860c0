#!/bin/sh
# The process window each surviving sintering hypothesis predicts (docs/calibration.md, "Process windows"):
# `sinter sweep` over lamp power 300-700 W x exposure 10-40 s for each shipped case of each class, then
# maps.py draws density, peak temperature and degraded mass with the over-heating boundary (573.15 K).
# usage: bench/process_window/run.sh [BUILD_DIR] [OUT]       (about 5 minutes on 2 cores)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$here/../..
build=${1:-$root/build}
out=${2:-/tmp/sinter_process_window}
mkdir -p "$out"
for case in paper_ss_ground paper_rs_ground paper_ss_linear_melt paper_rs_linear_melt; do
  rm -rf "$out/$case"
  "$build/sinter" sweep "$root/cases/$case.toml" --out "$out/$case" -q -j 2 \
    --vary thermal.lamp.power=300:700:9 --vary thermal.sintering_time=10:40:7 > /dev/null
done
/usr/bin/python3 "$here/maps.py" "$out" "$root/docs/figures/process_window"
