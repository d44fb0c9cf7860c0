#!/usr/bin/env python3
"""Compare a run's summary.json with a gold file, quantity by quantity.

Usage: check_gold.py GOLD.json NEW.json
Each quantity has an absolute and a relative tolerance (tolerances.toml beside
this file); a value passes if |new - gold| <= abs + rel * |gold|. A failure
names the quantity, the gold value and the new value.
"""
import json
import os
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))


def load_tolerances():
    with open(os.path.join(HERE, "tolerances.toml"), "rb") as f:
        return tomllib.load(f)["quantity"]


def compare(gold, new, tol):
    problems = []

    def check(name, g, n):
        key = name.split(".")[-1]
        t = tol.get(key)
        if t is None:
            return
        if g is None or n is None:
            problems.append(f"{name}: gold {g}, new {n}")
            return
        if abs(n - g) > t["abs"] + t["rel"] * abs(g):
            problems.append(f"{name}: gold {g:.10g}, new {n:.10g} (|diff| {abs(n - g):.3g} > "
                            f"abs {t['abs']:g} + rel {t['rel']:g} * |gold|)")

    for key in ("layers_done", "density_mean", "density_std", "max_temperature", "part_height", "build_time"):
        check(key, gold.get(key), new.get(key))
    if len(gold["layers"]) != len(new["layers"]):
        problems.append(f"layers: gold has {len(gold['layers'])} entries, new has {len(new['layers'])}")
        return problems
    for i, (g, n) in enumerate(zip(gold["layers"], new["layers"])):
        for key in g:
            if isinstance(g[key], (int, float)) and key in tol:
                check(f"layers[{i}].{key}", g[key], n.get(key))
    return problems


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        gold = json.load(f)
    with open(sys.argv[2]) as f:
        new = json.load(f)
    problems = compare(gold, new, load_tolerances())
    for p in problems:
        print("DIFFERS:", p)
    print(f"{sys.argv[2]} vs {sys.argv[1]}: {'OK' if not problems else f'{len(problems)} quantities differ'}")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
