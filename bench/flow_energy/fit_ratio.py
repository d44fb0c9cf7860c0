#!/usr/bin/env python3
"""Reads run.sh's output and sets RS's rolling friction where E*(mu_r) / E*(0) = the paper's 1.15.

Per seed (one bed each) the ratio to that bed's smooth run; the ratio is interpolated piecewise-linearly in
mu_r between the measured points that bracket the target. The spread of mu_r over the seeds is the figure's
uncertainty. usage: run.sh ... | fit_ratio.py [TARGET]
"""
import re
import statistics
import sys

target = float(sys.argv[1]) if len(sys.argv) > 1 else 1.15
runs = {}
for line in sys.stdin:
    m = re.match(r"seed (\S+) mu_r (\S+) .*E\*=(\S+)", line)
    if m:
        runs.setdefault(m.group(1), {})[float(m.group(2))] = float(m.group(3))
found = []
for seed, es in sorted(runs.items()):
    if 0.0 not in es:
        continue
    mus = sorted(es)
    ratio = [es[m] / es[0.0] for m in mus]
    print(f"seed {seed}: " + "  ".join(f"mu_r {m:g}: E* {es[m]:.4f} ratio {r:.4f}" for m, r in zip(mus, ratio)))
    for (m0, r0), (m1, r1) in zip(zip(mus, ratio), zip(mus[1:], ratio[1:])):
        if (r0 - target) * (r1 - target) <= 0.0 and r1 != r0:
            mu = m0 + (target - r0) * (m1 - m0) / (r1 - r0)
            found.append(mu)
            print(f"  ratio {target} at mu_r = {mu:.4f} (between {m0:g} and {m1:g})")
            break
    else:
        print(f"  ratio {target} not bracketed")
if found:
    mean = statistics.mean(found)
    sd = statistics.stdev(found) if len(found) > 1 else float("nan")
    print(f"RS rolling friction for E*(RS)/E*(SS) = {target}: {mean:.4f} (sd over {len(found)} beds {sd:.4f})")
