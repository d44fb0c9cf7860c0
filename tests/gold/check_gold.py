#!/usr/bin/env python3
"""Compare a run's summary.json with a gold file, every value of it.

Usage: check_gold.py GOLD.json NEW.json
Every number in either file needs a tolerance in tolerances.toml beside this file (by the last component of its
key; list entries share their list's key): a value passes if |new - gold| <= abs + rel * |gold|. A number with
no tolerance fails the check until it is given one, so a new output can never go unchecked; [ignore] lists
the keys that are not the model's (wall time, the program's version), each with why. Strings and booleans must be
equal. A key in one file and not the other fails. A failure names the quantity, the gold value and the new value.
"""
import json
import os
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))


def load_tolerances():
    with open(os.path.join(HERE, "tolerances.toml"), "rb") as f:
        t = tomllib.load(f)
    return t["quantity"], t.get("ignore", {})


def compare(gold, new, tol, ignore):
    problems = []

    def walk(name, g, n):
        key = name.split(".")[-1].split("[")[0]
        if key in ignore:
            return
        if isinstance(g, dict) or isinstance(n, dict):
            if not (isinstance(g, dict) and isinstance(n, dict)):
                problems.append(f"{name}: gold {type(g).__name__}, new {type(n).__name__}")
                return
            for k in sorted(set(g) | set(n)):
                if k not in g:
                    problems.append(f"{name + '.' if name else ''}{k}: in the new summary, not in the gold file "
                                    "(regenerate it on purpose: tests/gold/regenerate.sh)")
                elif k not in n:
                    problems.append(f"{name + '.' if name else ''}{k}: in the gold file, missing from the new summary")
                else:
                    walk(f"{name}.{k}" if name else k, g[k], n[k])
            return
        if isinstance(g, list) or isinstance(n, list):
            if not (isinstance(g, list) and isinstance(n, list)) or len(g) != len(n):
                problems.append(f"{name}: gold has {len(g) if isinstance(g, list) else g!r} entries, new has "
                                f"{len(n) if isinstance(n, list) else n!r}")
                return
            for i, (a, b) in enumerate(zip(g, n)):
                walk(f"{name}[{i}]", a, b)
            return
        if isinstance(g, bool) or isinstance(n, bool) or isinstance(g, str) or isinstance(n, str) or g is None or n is None:
            if g != n:
                problems.append(f"{name}: gold {g!r}, new {n!r}")
            return
        t = tol.get(key)
        if t is None:
            problems.append(f"{name}: a number without a tolerance (give '{key}' one in tests/gold/tolerances.toml, "
                            f"with why): gold {g!r}, new {n!r}")
            return
        if abs(n - g) > t["abs"] + t["rel"] * abs(g):
            problems.append(f"{name}: gold {g:.10g}, new {n:.10g} (|diff| {abs(n - g):.3g} > "
                            f"abs {t['abs']:g} + rel {t['rel']:g} * |gold|)")

    walk("", gold, new)
    return problems


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        gold = json.load(f)
    with open(sys.argv[2]) as f:
        new = json.load(f)
    tol, ignore = load_tolerances()
    problems = compare(gold, new, tol, ignore)
    for p in problems:
        print("DIFFERS:", p)
    print(f"{sys.argv[2]} vs {sys.argv[1]}: {'OK' if not problems else f'{len(problems)} quantities differ'}")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
