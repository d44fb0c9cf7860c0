"""Prints what bench/column/run.sh measured: per layer the spheres, DEM and sintering wall time, and the
densities; the totals and the peak memory of both runs (from /usr/bin/time -v)."""
import json
import os
import re
import sys

out = sys.argv[1]


def peak_and_wall(path):
    text = open(path).read()
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1))
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", text).group(1)
    parts = [float(p) for p in wall.split(":")]
    seconds = sum(p * 60 ** (len(parts) - 1 - k) for k, p in enumerate(parts))
    return rss / 1024.0, seconds


col = json.load(open(os.path.join(out, "column", "summary.json")))
cont = json.load(open(os.path.join(out, "continuum", "summary.json")))
rss_c, wall_c = peak_and_wall(os.path.join(out, "column.time"))
rss_0, wall_0 = peak_and_wall(os.path.join(out, "continuum.time"))
print(f"column {col['column']['width'] * 1e3:.2f} mm wide, {col['column']['particles']} spheres, "
      f"{col['column']['necks']} necks at the end")
print("layer  spheres(total)  DEM s  sinter s  sinter steps  compaction Pa  rho compressed  rho sintered  "
      "neck/a0  Tmax K   continuum rho  peak MiB")
total = 0
for lc, l0 in zip(col["column"]["layers"], cont["layers"]):
    total += int(lc["particles"])
    print(f"{int(lc['index']):5d}  {total:14d}  {lc['dem_seconds']:5.1f}  {lc['sinter_seconds']:8.1f}  "
          f"{int(lc['sinter_steps']):12d}  {lc['compaction_pressure']:13.0f}  {lc['density_compressed']:14.4f}  "
          f"{lc['density_sintered']:12.4f}  {lc['mean_neck_ratio']:7.4f}  {lc['max_temperature']:6.1f}   "
          f"{l0['density_mean']:.4f}  {lc.get('peak_memory', 0.0) / 2**20:8.0f}")
n = len(col["column"]["layers"])
dem = sum(l["dem_seconds"] for l in col["column"]["layers"])
sin = sum(l["sinter_seconds"] for l in col["column"]["layers"])
half = n // 2
first = sum(l["dem_seconds"] + l["sinter_seconds"] for l in col["column"]["layers"][:half])
last = sum(l["dem_seconds"] + l["sinter_seconds"] for l in col["column"]["layers"][half:])
print(f"column: {wall_c:.0f} s wall ({wall_c / n:.1f} s a layer: DEM {dem:.0f} s, sintering {sin:.0f} s), "
      f"peak memory {rss_c:.0f} MiB; the second half of the layers took {last / max(first, 1e-9):.2f}x the first")
print(f"continuum: {wall_0:.1f} s wall, peak memory {rss_0:.0f} MiB; the column costs {wall_c / wall_0:.0f}x")
print(f"part density: column {sum(l['density_sintered'] for l in col['column']['layers']) / n:.4f} "
      f"(mean of layer bands), continuum {cont['density_mean']:.4f}; the column's run, its cells: {col['density_mean']:.4f}")
