#!/usr/bin/env bash
# How much the 3-D solver's lateral losses matter (issue: "use the 3-D solver's lateral losses where they
# matter"): the shipped fv3d case (cases/paper_ss_fv3d.toml, 20 layers, adiabatic sides) with a conductance
# thermal.lateral.h on the grid's four side faces (window, part and substrate rows alike, to 298.15 K), and
# with the powder absorbing more (thermal.lamp.powder_absorptivity, unmeasured for PS: 0.2 is PA2200's).
# Prints the part's density, the highest row-mean temperature, the heated depth of layers 4, 10 and 20, and
# the largest degraded mass fraction of a layer.
#   bench/lateral_losses/run.sh [BUILD_DIR]
. "$(dirname "$0")/../prelude.sh" "$@"
configs="0:0.2 30:0.2 100:0.2 1000:0.2 100:0.25 100:0.3"
for c in $configs; do
  IFS=: read -r h a <<< "$c"
  "$build/sinter" run "$src/cases/paper_ss_fv3d.toml" --out "$out/h${h}_a$a" -q \
    --set thermal.lateral.h="$h" --set thermal.lamp.powder_absorptivity="$a" > /dev/null 2>&1
done
/usr/bin/python3 - "$out" "$configs" <<'PY'
import csv, json, sys
out, configs = sys.argv[1], sys.argv[2].split()
print(f"{'lateral.h[W/(m^2 K)]':>20} {'absorptivity':>12} {'density':>8} {'peak T[K]':>9} "
      f"{'heated depth, layers 4/10/20 [um]':>34} {'max degraded':>12}")
for c in configs:
    h, a = c.split(":")
    d = f"{out}/h{h}_a{a}"
    s = json.load(open(f"{d}/summary.json"))
    rows = list(csv.DictReader(open(f"{d}/layers.csv")))
    hd = "/".join(f"{1e6 * float(rows[i - 1]['heated_depth[m]']):.0f}" for i in (4, 10, 20))
    print(f"{h:>20} {a:>12} {s['density_mean']:8.4f} {s['max_temperature']:9.1f} {hd:>34} "
          f"{s['overheating']['max_degraded_mass_fraction']:12.2e}")
PY
