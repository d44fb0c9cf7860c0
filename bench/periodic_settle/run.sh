#!/usr/bin/env bash
# The bulk packing of a periodic settle (issue 29): sinter's periodic box (sinter_settle.toml, 1500 spheres,
# 16 x 16 mm periodic in x and y) against
#   - LIGGGHTS 3.8.0 on the same scene (liggghts_settle.in, boundary p p f), and
#   - sinter's closed 32 x 32 mm box (sinter_walled.toml, 6000 spheres), its central 16 x 16 mm column.
# The periodic settle runs with SEEDS insertion seeds (default 3) to show the seed-to-seed scatter; packing.py
# measures every bed the same way (slab 5 d above the floor to 5 d below the surface, exact sphere parts).
#   bench/periodic_settle/run.sh [BUILD_DIR] [SEEDS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
seeds=${2:-3}
py=/usr/bin/python3
out=$(mktemp -d /tmp/periodic_settle_bench.XXXXXX)
"$py" "$here/packing.py" --self-test > /dev/null
packing() { "$py" "$here/packing.py" "$@" | awk -F': ' '/bulk packing/ {print $2}'; }
echo "periodic settle, 1500 spheres, 0.5 s (250,000 steps); outputs in $out"
for s in $(seq "$seeds"); do
  d="$out/sinter_periodic_$s"
  /usr/bin/time -f "%e %M" -o "$d.time" "$build/sinter" dem "$here/sinter_settle.toml" --out "$d" -q \
    --set granular.insert.seed=$s > /dev/null
  read -r wall rss < "$d.time"
  echo "sinter periodic, seed $s: bulk packing $(packing "$d/particles_final.csv" 0.016 0.016)  (${wall} s, 2 threads, $((rss / 1024)) MB)"
done
d="$out/sinter_walled"
/usr/bin/time -f "%e %M" -o "$d.time" "$build/sinter" dem "$here/sinter_walled.toml" --out "$d" -q > /dev/null
read -r wall rss < "$d.time"
echo "sinter walled 32 x 32 mm, central 16 x 16 mm: bulk packing $(packing "$d/particles_final.csv" --region 0.008 0.024 0.008 0.024)  (${wall} s, 2 threads)"
if command -v liggghts > /dev/null; then
  "$here/run_liggghts.sh" "$out/liggghts" > "$out/liggghts.txt"
  echo "LIGGGHTS periodic: bulk packing $(awk -F': ' '/bulk packing/ {print $2}' "$out/liggghts.txt")  ($(awk -F': ' '/wall time/ {print $2}' "$out/liggghts.txt"), 1 rank)"
else
  echo "LIGGGHTS: not installed (scripts/install-deps.sh --peer)"
fi
