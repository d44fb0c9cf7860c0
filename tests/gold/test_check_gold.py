#!/usr/bin/env python3
"""The gold checker itself: a number without a tolerance, a key the gold file lacks, a value beyond its
tolerance and a changed string each fail and are named; a summary within its tolerances passes."""
import copy
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_gold import compare, load_tolerances  # noqa: E402

tol, ignore = load_tolerances()
gold = json.load(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "layers_05.json")))
failures = []


def expect(problems, needle, what):
    hit = [p for p in problems if needle in p]
    print(("ok   " if hit else "FAIL ") + what + (f": {hit[0]}" if hit else f": {problems}"))
    if not hit:
        failures.append(what)


same = copy.deepcopy(gold)
same["wall_seconds"] = 123.0  # ignored: the machine's
same["density_mean"] += 0.5 * tol["density_mean"]["abs"]
print(("ok   " if not compare(gold, same, tol, ignore) else "FAIL ") + "a summary within its tolerances passes")
if compare(gold, same, tol, ignore):
    failures.append("within tolerance")
new = copy.deepcopy(gold)
new["layers"][2]["unchecked_quantity"] = 1.0
g2 = copy.deepcopy(new)
expect(compare(g2, new, tol, ignore), "layers[2].unchecked_quantity: a number without a tolerance",
       "a number without a tolerance fails even when equal")
expect(compare(gold, new, tol, ignore), "layers[2].unchecked_quantity: in the new summary, not in the gold file",
       "a key missing from the gold file fails")
new = copy.deepcopy(gold)
new["layers"][3]["max_temperature"] += 2.0 * tol["max_temperature"]["abs"]
expect(compare(gold, new, tol, ignore), "layers[3].max_temperature: gold", "a value beyond its tolerance fails")
new = copy.deepcopy(gold)
new["solver"]["integrator"] = "something else"
expect(compare(gold, new, tol, ignore), "solver.integrator: gold", "a changed string fails")
print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
