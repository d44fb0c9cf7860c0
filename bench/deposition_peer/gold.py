#!/usr/bin/env python3
"""Writes tests/gold/deposition_liggghts.json from the peer runs in runs/peer_dep (run.sh, scatter.sh).

  gold.py [PEER_DIR] [--out FILE]     (/usr/bin/python3: compare.py needs h5py)

Per g-level (0, +1 and -1, each where its runs exist): the centres in the printing region (r < 30 mm,
z < 10 mm) after every move, for LIGGGHTS at skins 1.0, 0.8 and 1.2 mm (lig_g{G}, lig_g{G}_skin*) and for our
branch at reorder_interval 10, 7 and 13 (ours_g{G}, ours_g{G}_reorder*). These six runs differ only in the
order of their sums; check_validation.py's `peer` claim compares the CI run with LIGGGHTS' mean within 3x
their sample deviation. A g-level with none of its runs in PEER_DIR is kept from the existing FILE; one with
only some of them is refused (exit 2).
"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from compare import counts, read_lig  # noqa: E402

LEVELS = {"0": ("0", "g0_k1e-4"), "+1": ("1", "g+1_k1e-4"), "-1": ("-1", "g-1_k1e-4")}  # gold key: (run.sh's G, the CI run it checks)
LIG = {"skin 1.0 mm (reference)": "", "skin 0.8 mm": "_skin0.0008", "skin 1.2 mm": "_skin0.0012"}
OURS = {"reorder_interval 10 (the scene's)": "", "reorder_interval 7": "_reorder7", "reorder_interval 13": "_reorder13"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("peer", nargs="?", default=os.path.join(ROOT, "runs", "peer_dep"))
    ap.add_argument("--out", default=os.path.join(ROOT, "tests", "gold", "deposition_liggghts.json"))
    a = ap.parse_args()
    schedule = os.path.join(a.peer, "lig", "schedule.json")
    if not os.path.exists(schedule):
        print(f"gold.py: {schedule} missing: no peer runs in {a.peer} (run run.sh first)", file=sys.stderr)
        sys.exit(2)
    moves = json.load(open(schedule))["analysis_steps"]
    old = json.load(open(a.out)) if os.path.exists(a.out) else {}
    if old and "g_levels" not in old:
        print(f"gold.py: {a.out} is not in the per-g-level form", file=sys.stderr)
        sys.exit(2)
    old = old.get("g_levels", {})
    levels, kept = {}, []
    for key, (g, ci_run) in LEVELS.items():
        lig_dirs = {label: os.path.join(a.peer, f"lig_g{g}{suffix}") for label, suffix in LIG.items()}
        our_dirs = {label: os.path.join(a.peer, f"ours_g{g}{suffix}") for label, suffix in OURS.items()}
        present = [os.path.exists(os.path.join(d, "post", "end.txt")) for d in lig_dirs.values()] + \
                  [os.path.exists(os.path.join(d, "summary.json")) for d in our_dirs.values()]
        if not any(present):
            if key in old:
                levels[key] = old[key]
                kept.append(key)
            continue
        if not all(present):
            print(f"gold.py: {key} g has only {sum(present)} of its 6 runs in {a.peer}", file=sys.stderr)
            sys.exit(2)
        lig = {label: [counts(read_lig(os.path.join(d, "post", f"after_{m}.txt")))[0] for m in moves]
               for label, d in lig_dirs.items()}
        ours = {}
        for label, d in our_dirs.items():
            after = {m["name"]: m["packing"]["particles"] for m in json.load(open(os.path.join(d, "summary.json")))["moves"]
                     if m.get("packing")}
            ours[label] = [after[m] for m in moves]
        levels[key] = {"run": ci_run, "liggghts": lig, "sinter_scatter": ours}
    if len(kept) == len(levels):
        print(f"gold.py: no peer runs in {a.peer}", file=sys.stderr)
        sys.exit(2)
    gold = {
        "what": "Centres of the printing region (r < 30 mm, z < 10 mm) after each move of the CI deposition scene "
                "(cases/deposition_d6short.toml), run by LIGGGHTS 3.8.0 from our settled +1 g bed "
                "(bench/deposition_peer/run.sh and scatter.sh; gold.py writes this file), and each engine's round-off scatter",
        "scene": "cases/deposition_d6short.toml",
        "units": {"centres": "1"},
        "moves": list(moves),
        "g_levels": levels,
        "tolerance": "per g-level and move, 3 x the sample standard deviation of the six runs (both engines, three "
                     "orders of summation each: the engines' round-off scatter), at least 3 centres",
    }
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(gold, f, indent=1)
        f.write("\n")
    os.replace(tmp, a.out)
    print(f"{a.out}: g-levels {', '.join(k for k in levels if k not in kept)} from {a.peer}"
          + (f"; {', '.join(kept)} kept" if kept else ""))


if __name__ == "__main__":
    main()
