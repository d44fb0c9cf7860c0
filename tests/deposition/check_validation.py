#!/usr/bin/env python3
"""The deposition study's validation (issue 5) on the CI scene, from the runs of run_variant.py:
  - after move 1 the printing region is empty at 0 g and -1 g, not at +1 g (powder flows in under
    gravity only); with 6 mm spheres the powder enters at the platform's rim, so the +1 g side counts
    the slab under the whole platform (>= 3 centres; 7 measured, 1 of them inside the 30 mm region);
  - after homogenisation (moves 6-7) <phi> at +1 g and 0 g differ by less than 10 %;
  - after compression (move 8) <phi> is higher than after homogenisation, for every g-level and for
    kappa = 1e-4 and 1e5 J/m^3;
  - peer: at +1 g, 0 g and -1 g the region's centres after every move are LIGGGHTS 3.8.0's on the same scene and
    bed (tests/gold/deposition_liggghts.json, bench/deposition_peer), within the engines' round-off scatter.
check_validation.py DIR [CLAIM]: DIR holds g+1_k1e-4, g0_k1e-4, g-1_k1e-4, g+1_k1e5; CLAIM is move1,
homogenisation, compression or peer (default: all). ctest runs each claim as its own test (tests/CMakeLists.txt);
docs/deposition.md gives the measured numbers and why the homogenisation claim is not reproduced yet: on
this scene the screw's spin empties the 0 g region after move 5 and the flat shaking disc cannot refill it;
a container sealed at the paper's 0.6 (cases/deposition_d6sealed.toml; cases/deposition_d6rcp.toml, filled
frictionless to random close packing) keeps the layer but then fails move 1; filled frictionless and sealed
unloaded at d = 4 mm (cases/deposition_d4rcp.toml) it fails move 1 at -1 g only.
Any directory of bench/deposition/g_levels.py runs can be checked the same way."""
import json
import os
import sys

base = sys.argv[1]
claims = sys.argv[2:] or ["move1", "homogenisation", "compression", "peer"]
failures = []


def expect(cond, msg):
    print(("ok   " if cond else "FAIL ") + msg)
    if not cond:
        failures.append(msg)


def after(run):
    """The region's packing after each move, by move name."""
    with open(os.path.join(base, run, "summary.json")) as f:
        s = json.load(f)
    return {m["name"]: m.get("packing") for m in s["moves"]}


runs = {name: after(name) for name in ("g+1_k1e-4", "g0_k1e-4", "g-1_k1e-4", "g+1_k1e5")}
for name, moves in runs.items():
    missing = [m for m in ("1", "7", "8") if moves.get(m) is None]
    expect(not missing, f"{name}: analysed after moves 1, 7 and 8 (missing {missing})")
if failures:
    sys.exit(1)

# Move 1: the region fills only where gravity pulls powder down into the gap the platform opened.
for name in ("g0_k1e-4", "g-1_k1e-4") if "move1" in claims else ():
    n = runs[name]["1"]["particles"]
    expect(n == 0, f"{name}: printing region empty after move 1 ({n} particles)")
def under_platform(run, move, r_platform=0.0325):
    """Centres of the bottom slab under the platform after a move: the rings inside its rim."""
    with open(os.path.join(base, run, "summary.json")) as f:
        recs = json.load(f)["packing_analysis"]["records"]
    rec = next(r for r in recs if move in r["after"].split("+"))
    return sum(q["particles"] for q in rec["rings"] if q["r_outer"] <= r_platform + 1e-12)


if "move1" in claims:
    # Powder enters at the platform's rim (28-32 mm, just outside the 30 mm region with 6 mm spheres):
    # the claim is checked on the region and on the whole disc under the platform.
    n1 = runs["g+1_k1e-4"]["1"]["particles"]
    u1 = under_platform("g+1_k1e-4", "1")
    expect(u1 >= 3, f"g+1_k1e-4: powder under the platform after move 1 ({u1} inside the rim, {n1} of them in the region)")
    for name in ("g0_k1e-4", "g-1_k1e-4"):
        u = under_platform(name, "1")
        expect(u == 0, f"{name}: nothing under the platform after move 1 ({u} inside the rim)")

# Moves 6-7: homogenisation makes the layer independent of gravity.
if "homogenisation" in claims:
    p1, p0 = runs["g+1_k1e-4"]["7"]["phi_mean"], runs["g0_k1e-4"]["7"]["phi_mean"]
    rel = abs(p1 - p0) / p0 if p0 > 0 else float("inf")
    expect(rel < 0.10, f"<phi> after move 7: +1 g {p1:.4f}, 0 g {p0:.4f}, relative difference {rel:.3f} < 0.10")

# Move 8: compression raises <phi>.
for name, moves in runs.items() if "compression" in claims else ():
    a7, a8 = moves["7"]["phi_mean"], moves["8"]["phi_mean"]
    expect(a8 > a7, f"{name}: <phi> after compression {a8:.4f} > after homogenisation {a7:.4f}")

# The peer: LIGGGHTS on the same scene from the same bed, at each g-level of the gold file: it loses the 0 g
# and -1 g layers as we do, and refills the +1 g one as we do (docs/deposition.md).
if "peer" in claims:
    import statistics
    gold_path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "gold", "deposition_liggghts.json")
    with open(gold_path) as f:
        gold = json.load(f)
    for level, ref in gold["g_levels"].items():
        lig = list(ref["liggghts"].values())
        everyone = lig + list(ref["sinter_scatter"].values())
        for k, move in enumerate(gold["moves"]):
            ours = runs[ref["run"]][move]["particles"]
            theirs = statistics.mean(run[k] for run in lig)
            tol = max(3.0, 3.0 * statistics.stdev(run[k] for run in everyone))
            expect(abs(ours - theirs) <= tol, f"{level} g, after move {move}: region centres {ours}, LIGGGHTS {theirs:.1f} "
                   f"(mean of {len(lig)}), |difference| {abs(ours - theirs):.1f} <= {tol:.1f}")

print(f"deposition validation: {len(failures)} failed")
sys.exit(1 if failures else 0)
