"""Table of bench/column/fidelity.sh: per variant the wall time and peak memory, the layers' true density
(band) mean and standard deviation, the cells' mean density (what the heat solver saw), and the differences
from the first variant."""
import json
import os
import re
import sys

out, names = sys.argv[1], sys.argv[2:]
rows = []
for n in names:
    s = json.load(open(os.path.join(out, n, "summary.json")))
    t = open(os.path.join(out, n + ".time")).read()
    wall = [float(p) for p in re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", t).group(1).split(":")]
    wall = sum(p * 60 ** (len(wall) - 1 - k) for k, p in enumerate(wall))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024.0
    rho = [l["density_sintered"] for l in s["column"]["layers"]]
    mean = sum(rho) / len(rho)
    std = (sum((r - mean) ** 2 for r in rho) / len(rho)) ** 0.5
    rows.append((n, wall, rss, mean, std, s["density_mean"], max(l["max_temperature"] for l in s["column"]["layers"])))
base = rows[0]
print("variant          wall s  peak MiB  layer density  (std)    d mean    cells' density  max T K")
for n, wall, rss, mean, std, cells, tmax in rows:
    print(f"{n:15s}  {wall:6.0f}  {rss:8.0f}  {mean:13.4f}  ({std:.4f})  {mean - base[3]:+.4f}  {cells:14.4f}  {tmax:7.1f}")
