#!/usr/bin/env python3
"""Markdown tables of the deposition peer from tests/gold/deposition_liggghts.json (docs/deposition.md).

  tables.py [GOLD]

Per case (g-level, kappa), after every move: the centres in the printing region and <phi> of our three runs and
LIGGGHTS' three (the reference first, then the range over the three orders of summation)."""
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
gold = json.load(open(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "tests", "gold",
                                                                          "deposition_liggghts.json")))


def cell(runs, q, k, digits):
    vals = [r[q][k] for r in runs]
    f = (lambda v: "–" if v is None else f"{v:.{digits}f}") if digits else (lambda v: str(v))
    ref = f(vals[0])
    rest = [v for v in vals if v is not None]
    if not rest or (len(set(vals)) == 1):
        return ref
    return f"{ref} ({f(min(rest))}–{f(max(rest))})"


def label(case):
    return f"{gold['cases'][case]['g']} g, κ = {case.split('_k')[1]} J/m³"


order = sorted(gold["cases"], key=lambda n: (gold["cases"][n]["kappa"], -float(gold["cases"][n]["g"])))
print("Centres in the region (r < 30 mm, z < 10 mm) after each move, reference run (range of the three):\n")
print("| case | engine | " + " | ".join(gold["moves"]) + " |")
print("|---|---|" + "---|" * len(gold["moves"]))
for case in order:
    c = gold["cases"][case]
    for name, runs in (("sinter", list(c["sinter_scatter"].values())), ("LIGGGHTS", list(c["liggghts"].values()))):
        print(f"| {label(case)} | {name} | " + " | ".join(cell(runs, "centres", k, 0) for k in range(len(gold["moves"]))) + " |")
print("\n⟨φ⟩ over the region's kept cells after moves 3–8 (– no kept cell):\n")
moves = [m for m in gold["moves"] if m not in ("1", "2a", "2b")]
print("| case | engine | " + " | ".join(moves) + " |")
print("|---|---|" + "---|" * len(moves))
for case in order:
    c = gold["cases"][case]
    for name, runs in (("sinter", list(c["sinter_scatter"].values())), ("LIGGGHTS", list(c["liggghts"].values()))):
        print(f"| {label(case)} | {name} | " + " | ".join(cell(runs, "phi", gold["moves"].index(m), 3) for m in moves) + " |")
