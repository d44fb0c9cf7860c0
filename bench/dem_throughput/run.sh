#!/usr/bin/env bash
# DEM throughput: sinter (1 and 2 threads) vs LIGGGHTS 3.8.0 (1 and 2 MPI ranks)
# on two beds of 20,736 spheres, 10,000 steps each, runs alternated, medians of
# REPEATS (default 5). The beds:
#   lattice   a jittered simple-cubic lattice touching its neighbours
#             (make_bed.py): it stays a lattice under gravity, ~1.1 contacts
#             per sphere, 9 neighbour rebuilds; the scene of 2026-12-13 to 14;
#   settling  a random bed just landed after pouring (settling_gen.toml, made
#             once by sinter and kept in the output directory): dense, still
#             settling, ~2.3 contacts per sphere, ~125 rebuilds.
# Prints particle-steps per second and ratios per bed: the ratio of the
# medians, and the median of the ratios of each sinter run to the LIGGGHTS run
# right after it (the two saw about the same machine; on a shared VM the speed
# of both moves by 20-30 % from minute to minute).
# The Debian LIGGGHTS binary runs its unoptimised path for this model
# combination (hertz + history + sjkr + epsd2 is outside its whitelist).
#   bench/dem_throughput/run.sh [BUILD_DIR] [REPEATS] [BEDS]   (BEDS: "lattice settling")
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
repeats=${2:-5}
beds=${3:-lattice settling}
py=${PYTHON:-/usr/bin/python3}
if ! command -v liggghts > /dev/null; then
  echo "run.sh: the peer is missing: install it with scripts/install-deps.sh --peer (Debian package liggghts)" >&2
  exit 2
fi
out="$root/runs/bench_throughput"
mkdir -p "$out"
n=20736
steps=10000
"$py" "$here/make_bed.py" "$here/bed.csv" "$here/bed.data"
if [[ " $beds " == *" settling "* && ! -s "$out/settling_bed.csv" ]]; then
  echo "making the settling bed (42,000 steps of sinter on 2 threads)"
  "$build/sinter" dem "$here/settling_gen.toml" --out "$out/settling_gen" --set granular.threads=2 -q > /dev/null
  cp "$out/settling_gen/particles_final.csv" "$out/settling_bed.csv.tmp"
  mv "$out/settling_bed.csv.tmp" "$out/settling_bed.csv"
fi
if [[ " $beds " == *" settling "* ]]; then
  # The box of make_bed.py's data file (24 x 1.998 mm + 0.02 mm square, 80 mm high); the walls are fixes in in.throughput.
  "$py" "$root/bench/settling/make_liggghts_data.py" --velocities "$out/settling_bed.csv" 1050 \
    0 0.047972 0 0.047972 0 0.08 "$out/settling_bed.data"
  echo "settling bed: sha256 $(sha256sum "$out/settling_bed.csv" | cut -c1-16)"
fi
results="$out/times.txt"
: > "$results"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for rep in $(seq "$repeats"); do
  for bed in $beds; do
    if [[ $bed == lattice ]]; then csv="$here/bed.csv"; data="bed.data"; else csv="$out/settling_bed.csv"; data="$out/settling_bed.data"; fi
    for threads in 1 2; do
      t0=$(date +%s.%N)
      "$build/sinter" dem "$here/scene.toml" --out "$out/sinter_${bed}_$threads" --set granular.threads=$threads \
        --set "granular.particles_file=$csv" -q > /dev/null
      t1=$(date +%s.%N)
      echo "$bed sinter $threads $(echo "$t1 - $t0" | bc)" >> "$results"
      t0=$(date +%s.%N)
      if [[ $threads == 1 ]]; then
        (cd "$here" && liggghts -in in.throughput -var px 1 -var data "$data" -log "$out/log.liggghts.${bed}.1" > /dev/null)
      else
        (cd "$here" && mpirun --allow-run-as-root -np 2 liggghts -in in.throughput -var px 2 -var data "$data" \
          -log "$out/log.liggghts.${bed}.2" > /dev/null)
      fi
      t1=$(date +%s.%N)
      echo "$bed liggghts $threads $(echo "$t1 - $t0" | bc)" >> "$results"
    done
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
"$py" - "$results" $n $steps "$out" <<'PY'
import json, statistics, sys
path, n, steps, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
t = {}
for line in open(path):
    bed, code, cores, sec = line.split()
    t.setdefault((bed, code, int(cores)), []).append(float(sec))
for bed in dict.fromkeys(k[0] for k in t):
    s = json.load(open(f"{out}/sinter_{bed}_1/summary.json"))
    print(f"{bed} bed: {n} spheres x {steps} steps, {s['neighbour_builds']} neighbour builds, {s['contacts']} contacts at the end; "
          f"wall seconds including start-up, medians of {len(t[(bed, 'sinter', 1)])} runs")
    for cores in (1, 2):
        ts, tl = t[(bed, "sinter", cores)], t[(bed, "liggghts", cores)]
        s, l = statistics.median(ts), statistics.median(tl)
        paired = statistics.median(b / a for a, b in zip(ts, tl))
        # The same input for both: their kinetic energy after the run (a chaotic bed: a few % apart).
        ke_s = float(open(f"{out}/sinter_{bed}_{cores}/timeseries.csv").read().split()[-1].split(",")[2])
        log = open(f"{out}/log.liggghts.{bed}.{cores}").read().split("Loop time")[0].split("\n")
        ke_l = float([line for line in log if line.split()[:1] == [str(steps)]][-1].split()[2])
        print(f"  {cores} core(s): kinetic energy after the run: sinter {ke_s:.4g} J, LIGGGHTS {ke_l:.4g} J")
        print(f"  {cores} core(s): sinter {s:.1f} s = {n * steps / s:.3g} particle-steps/s; "
              f"LIGGGHTS {l:.1f} s = {n * steps / l:.3g} particle-steps/s; ratio {l / s:.2f}x "
              f"(median of paired ratios {paired:.2f}x; sinter {min(ts):.1f}-{max(ts):.1f} s, LIGGGHTS {min(tl):.1f}-{max(tl):.1f} s)")
PY
