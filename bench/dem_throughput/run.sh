#!/usr/bin/env bash
# DEM throughput: sinter (1 and 2 threads) vs LIGGGHTS 3.8.0 (1 and 2 MPI ranks)
# on the same 20,736-sphere dense bed, 10,000 steps each, runs alternated,
# medians of REPEATS (default 5). Prints particle-steps per second and ratios:
# the ratio of the medians, and the median of the ratios of each sinter run to
# the LIGGGHTS run right after it (the two saw about the same machine; on a
# shared VM the speed of both moves by 20-30 % from minute to minute).
# The Debian LIGGGHTS binary runs its unoptimised path for this model
# combination (hertz + history + sjkr + epsd2 is outside its whitelist).
#   bench/dem_throughput/run.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
repeats=${2:-5}
py=${PYTHON:-/usr/bin/python3}
out="$root/runs/bench_throughput"
mkdir -p "$out"
"$py" "$here/make_bed.py" "$here/bed.csv" "$here/bed.data"
n=20736
steps=10000
results="$out/times.txt"
: > "$results"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for rep in $(seq "$repeats"); do
  for threads in 1 2; do
    t0=$(date +%s.%N)
    "$build/sinter" dem "$here/scene.toml" --out "$out/sinter_$threads" --set granular.threads=$threads -q > /dev/null
    t1=$(date +%s.%N)
    echo "sinter $threads $(echo "$t1 - $t0" | bc)" >> "$results"
    t0=$(date +%s.%N)
    if [[ $threads == 1 ]]; then
      (cd "$here" && liggghts -in in.throughput -var px 1 -log "$out/log.liggghts.1" > /dev/null)
    else
      (cd "$here" && mpirun --allow-run-as-root -np 2 liggghts -in in.throughput -var px 2 -log "$out/log.liggghts.2" > /dev/null)
    fi
    t1=$(date +%s.%N)
    echo "liggghts $threads $(echo "$t1 - $t0" | bc)" >> "$results"
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
"$py" - "$results" $n $steps <<'PY'
import statistics, sys
path, n, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
t = {}
for line in open(path):
    code, cores, sec = line.split()
    t.setdefault((code, int(cores)), []).append(float(sec))
print(f"{n} spheres x {steps} steps, wall seconds including start-up; medians of {len(t[('sinter', 1)])} runs")
for cores in (1, 2):
    ts, tl = t[("sinter", cores)], t[("liggghts", cores)]
    s, l = statistics.median(ts), statistics.median(tl)
    paired = statistics.median(b / a for a, b in zip(ts, tl))
    print(f"{cores} core(s): sinter {s:.1f} s = {n * steps / s:.3g} particle-steps/s; "
          f"LIGGGHTS {l:.1f} s = {n * steps / l:.3g} particle-steps/s; ratio {l / s:.2f}x "
          f"(median of paired ratios {paired:.2f}x; sinter {min(ts):.1f}-{max(ts):.1f} s, LIGGGHTS {min(tl):.1f}-{max(tl):.1f} s)")
PY
