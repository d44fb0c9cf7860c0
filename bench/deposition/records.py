#!/usr/bin/env python3
"""The packing records of a DEM run so far, finished or still running.

  /usr/bin/python3 bench/deposition/records.py RUN [--rings]

A finished run's records are in RUN/summary.json; a running or killed one's are in its last checkpoint
(RUN/checkpoint.h5, written every granular.checkpoint_interval), so a multi-hour run can be followed
without stopping it. Prints one row per analysis: time, the moves it follows, centres in the printing
region, kept cells, <phi> and the region's solid fraction (sf); --rings adds the solid fraction per ring.
"""
import argparse
import json
import os
import sys


def records(run):
    summary = os.path.join(run, "summary.json")
    if os.path.exists(summary):
        with open(summary) as f:
            return "summary.json", json.load(f).get("packing_analysis", {}).get("records", [])
    checkpoint = os.path.join(run, "checkpoint.h5")
    if not os.path.exists(checkpoint):
        sys.exit(f"{run}: neither summary.json nor checkpoint.h5")
    import h5py
    with h5py.File(checkpoint, "r") as f:
        t = float(f.attrs["time"])
        return f"checkpoint.h5 at t = {t:.6g} s", json.loads(bytes(f["packing_analyses"][()]).decode())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--rings", action="store_true", help="also the solid fraction of every ring")
    a = ap.parse_args()
    source, recs = records(a.run)
    print(f"{a.run} ({source}): {len(recs)} records")
    print("| t (s) | after | centres | kept cells | <phi> | sf |" + (" rings sf |" if a.rings else ""))
    print("|---|---|---|---|---|---|" + ("---|" if a.rings else ""))
    for r in recs:
        g = r["region"]
        row = (f"| {r['time']:.4f} | {r['after'] or '-'} | {g['particles']} | {g['used']} | "
               f"{g['phi_mean']:.3f} | {g['solid_fraction']:.3f} |")
        if a.rings:
            row += " " + ", ".join(f"{q['solid_fraction']:.2f}" for q in r["rings"]) + " |"
        print(row)


if __name__ == "__main__":
    main()
