#!/usr/bin/env python3
"""Writes tests/gold/deposition_liggghts.json from the peer runs (run.sh, scatter.sh).

  gold.py [--peer KAPPA=DIR ...] [--out FILE]     (/usr/bin/python3: compare.py needs h5py)

Default peers: 1e-4=runs/peer_dep and 1e5=runs/peer_dep_k1e5 (run.sh and scatter.sh with KAPPA=1e5
OUT=runs/peer_dep_k1e5). Per kappa and g-level (+1, 0, -1, each where its runs exist), after every move:
the centres in the printing region (r < 30 mm, z < 10 mm) and <phi> over the region's kept Voronoi cells
(sinter analyze with the scene's analysis, as compare.py; null where no cell is kept), for LIGGGHTS at skins
1.0, 0.8 and 1.2 mm (lig_g{G}, lig_g{G}_skin*) and for our branch at reorder_interval 10, 7 and 13 (ours_g{G},
ours_g{G}_reorder*). The six runs of a case differ only in the order of their sums; check_validation.py's
`peer` claim compares the CI run with LIGGGHTS' mean within 3x their sample deviation. A case with none of
its runs present is kept from the existing FILE; one with only some of them is refused (exit 2).
"""
import argparse
import json
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from compare import analyze, counts, read_lig  # noqa: E402

LEVELS = {"+1": "1", "0": "0", "-1": "-1"}  # gold key: run.sh's G
LIG = {"skin 1.0 mm (reference)": "", "skin 0.8 mm": "_skin0.0008", "skin 1.2 mm": "_skin0.0012"}
OURS = {"reorder_interval 10 (the scene's)": "", "reorder_interval 7": "_reorder7", "reorder_interval 13": "_reorder13"}


def ours_records(d, moves):
    """centres and <phi> (None without kept cells) after each move, and the platform's height there."""
    s = json.load(open(os.path.join(d, "summary.json")))
    after = {m["name"]: m["packing"] for m in s["moves"] if m.get("packing")}
    recs = {r["step"]: r for r in s["packing_analysis"]["records"]}
    centres = [after[m]["particles"] for m in moves]
    phi = [recs[step]["region"]["phi_mean"] if recs[step]["region"]["used"] > 0 else None for step in moves.values()]
    return centres, phi, [recs[step]["platform_z"] for step in moves.values()]


def lig_records(sinter, d, steps, platform):
    """centres and <phi> after each move of the LIGGGHTS run in d; the analyses are kept in d/post/gold_phi.json
    (keyed by move and platform height), so a rerun of gold.py, or one made while other runs go on, analyses
    each state once."""
    cache_path = os.path.join(d, "post", "gold_phi.json")
    cache = json.load(open(cache_path)) if os.path.exists(cache_path) else {}
    c, phi = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for m, pz in zip(steps, platform):
            p = read_lig(os.path.join(d, "post", f"after_{m}.txt"))
            c.append(counts(p)[0])
            key = f"{m}@{pz!r}"
            if key not in cache:
                mean, used = analyze(sinter, p, pz, tmp)[:2]
                cache[key] = mean if used > 0 else None
            phi.append(cache[key])
    with open(cache_path + ".tmp", "w") as f:
        json.dump(cache, f)
    os.replace(cache_path + ".tmp", cache_path)
    return {"centres": c, "phi": phi}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--peer", action="append", default=[], metavar="KAPPA=DIR")
    ap.add_argument("--out", default=os.path.join(ROOT, "tests", "gold", "deposition_liggghts.json"))
    ap.add_argument("--sinter", default=os.path.join(ROOT, "build", "sinter"))
    a = ap.parse_args()
    peers = dict(p.split("=", 1) for p in a.peer) or {"1e-4": os.path.join(ROOT, "runs", "peer_dep"),
                                                      "1e5": os.path.join(ROOT, "runs", "peer_dep_k1e5")}
    old = json.load(open(a.out)) if os.path.exists(a.out) else {}
    old_cases = old.get("cases", {})
    cases, kept, moves = {}, [], old.get("moves")
    for kappa, peer in peers.items():
        schedule = os.path.join(peer, "lig", "schedule.json")
        if not os.path.exists(schedule):
            continue
        steps = json.load(open(schedule))["analysis_steps"]
        if moves is not None and list(steps) != moves:
            print(f"gold.py: {peer}: moves {list(steps)}, the file's {moves}", file=sys.stderr)
            sys.exit(2)
        moves = list(steps)
        for key, g in LEVELS.items():
            name = f"g{key}_k{kappa}"
            lig_dirs = {label: os.path.join(peer, f"lig_g{g}{suffix}") for label, suffix in LIG.items()}
            our_dirs = {label: os.path.join(peer, f"ours_g{g}{suffix}") for label, suffix in OURS.items()}
            present = [os.path.exists(os.path.join(d, "post", "end.txt")) for d in lig_dirs.values()] + \
                      [os.path.exists(os.path.join(d, "summary.json")) for d in our_dirs.values()]
            if not any(present):
                continue
            if not all(present):
                print(f"gold.py: {name} has only {sum(present)} of its 6 runs in {peer}", file=sys.stderr)
                sys.exit(2)
            ours = {}
            for label, d in our_dirs.items():
                c, phi, pz = ours_records(d, steps)
                ours[label] = {"centres": c, "phi": phi}
                if label.endswith("(the scene's)"):
                    platform = pz
            lig = {label: lig_records(a.sinter, d, steps, platform) for label, d in lig_dirs.items()}
            cases[name] = {"g": key, "kappa": float(kappa), "run": name, "liggghts": lig, "sinter_scatter": ours}
    for name, c in old_cases.items():
        if name not in cases:
            cases[name] = c
            kept.append(name)
    if len(kept) == len(cases):
        print(f"gold.py: no peer runs in {', '.join(peers.values())}", file=sys.stderr)
        sys.exit(2)
    gold = {
        "what": "Centres of the printing region (r < 30 mm, z < 10 mm) and <phi> over its kept Voronoi cells after each "
                "move of the CI deposition scene (cases/deposition_d6short.toml), run by LIGGGHTS 3.8.0 from our settled "
                "+1 g bed of the same kappa (bench/deposition_peer/run.sh and scatter.sh; gold.py writes this file), and "
                "each engine's round-off scatter; phi is null where no cell is kept",
        "scene": "cases/deposition_d6short.toml",
        "units": {"centres": "1", "phi": "1", "kappa": "J/m^3"},
        "moves": moves,
        "cases": dict(sorted(cases.items())),
        "tolerance": "per case, move and quantity, 3 x the sample standard deviation of the six runs (both engines, "
                     "three orders of summation each: the engines' round-off scatter), at least 3 centres and 0.01 in "
                     "<phi>; where any of the six keeps no cell, <phi> is compared only when both sides keep cells",
    }
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(gold, f, indent=1)
        f.write("\n")
    os.replace(tmp, a.out)
    print(f"{a.out}: cases {', '.join(k for k in cases if k not in kept)}" + (f"; {', '.join(kept)} kept" if kept else ""))


if __name__ == "__main__":
    main()
