#!/usr/bin/env python3
"""The deposition study's validation on the CI scene (cases/deposition_d6short.toml): our engine against the
paper's, LIGGGHTS 3.8.0, on the same bed and walls (tests/gold/deposition_liggghts.json, written by
bench/deposition_peer/gold.py from run.sh and scatter.sh).

  check_validation.py DIR CASE        CASE: g+1_k1e-4, g0_k1e-4, g-1_k1e-4, g+1_k1e5, g0_k1e5 or g-1_k1e5
  check_validation.py DIR --paper     the paper's claims beside ours and LIGGGHTS' (printed, never asserted)

DIR holds run_variant.py's runs, one directory per CASE. A CASE check asserts, after every move, the centres in
the printing region (r < 30 mm, z < 10 mm) and <phi> over its kept Voronoi cells against the mean of
LIGGGHTS' three runs, within 3x the sample deviation of the six runs of the gold file (three orders of
summation per engine: their round-off scatter), at least 3 centres and 0.01 in <phi>. <phi> is compared where
both our run and every LIGGGHTS run keep cells; a move where LIGGGHTS keeps cells and we do not (or the
reverse) fails unless some of the six runs also keep none there. The paper's claims are rows of the table in
docs/deposition.md (paper, ours, LIGGGHTS, why), not tests: the paper's engine does not meet them on these
beds either."""
import json
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
GOLD = os.path.join(HERE, "..", "gold", "deposition_liggghts.json")
CENTRES_FLOOR, PHI_FLOOR = 3.0, 0.01


def records(base, run):
    """centres and <phi> (None without kept cells) after each move, from the run's summary.json."""
    path = os.path.join(base, run, "summary.json")
    if not os.path.exists(path):
        sys.exit(f"check_validation.py: {path} missing: the run {run} did not finish")
    s = json.load(open(path))
    recs = {r["step"]: r["region"] for r in s["packing_analysis"]["records"]}
    out = {}
    for m in s["moves"]:
        if m.get("packing"):
            reg = recs[m["steps_at_end"]]
            out[m["name"]] = (reg["particles"], reg["phi_mean"] if reg["used"] > 0 else None)
    return out


def check_case(base, gold, case):
    ref = gold["cases"].get(case)
    if ref is None:
        sys.exit(f"check_validation.py: {GOLD} has no case {case} (it has {', '.join(gold['cases'])})")
    ours = records(base, ref["run"])
    lig = list(ref["liggghts"].values())
    six = lig + list(ref["sinter_scatter"].values())
    failures = 0
    for k, move in enumerate(gold["moves"]):
        if move not in ours:
            print(f"FAIL {case}, move {move}: not analysed in our run")
            failures += 1
            continue
        c, phi = ours[move]
        theirs = statistics.mean(r["centres"][k] for r in lig)
        tol = max(CENTRES_FLOOR, 3.0 * statistics.stdev(r["centres"][k] for r in six))
        ok = abs(c - theirs) <= tol
        failures += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {case}, after move {move}: region centres {c}, LIGGGHTS {theirs:.1f} "
              f"(mean of {len(lig)}), |difference| {abs(c - theirs):.1f} <= {tol:.1f}")
        phis = [r["phi"][k] for r in six]
        lig_phis = [r["phi"][k] for r in lig]
        if phi is not None and all(p is not None for p in lig_phis):
            kept = [p for p in phis if p is not None]
            spread = 3.0 * statistics.stdev(kept) if len(kept) > 1 else 0.0
            ptol = max(PHI_FLOOR, spread)
            m = statistics.mean(lig_phis)
            ok = abs(phi - m) <= ptol
            failures += not ok
            print(f"{'ok  ' if ok else 'FAIL'} {case}, after move {move}: <phi> {phi:.4f}, LIGGGHTS {m:.4f}, "
                  f"|difference| {abs(phi - m):.4f} <= {ptol:.4f}")
        else:
            # Not every run keeps cells here: where the six runs agree on keeping or not, so must we.
            states = {p is not None for p in phis}
            ok = len(states) == 2 or states == {phi is not None}
            failures += not ok
            print(f"{'ok  ' if ok else 'FAIL'} {case}, after move {move}: cells kept: ours {phi is not None}, "
                  f"the six runs {[p is not None for p in phis]}")
    print(f"deposition validation {case}: {failures} failed")
    return failures


def paper_table(base, gold):
    """The paper's claims beside ours and LIGGGHTS' (centres in the region after move 1; <phi> after 7 and 8)."""
    def lig_mean(case, move, q):
        ref = gold["cases"].get(case)
        if ref is None:
            return None
        vals = [r[q][gold["moves"].index(move)] for r in ref["liggghts"].values()]
        return None if any(v is None for v in vals) else statistics.mean(vals)
    fmt = lambda v, d=3: "-" if v is None else (f"{v:.{d}f}" if isinstance(v, float) else str(v))  # noqa: E731
    print("| claim | paper | ours | LIGGGHTS |")
    print("|---|---|---|---|")
    for case in sorted(gold["cases"]):
        if not os.path.exists(os.path.join(base, case, "summary.json")):
            continue
        r = records(base, case)
        g = gold["cases"][case]["g"]
        paper1 = "empty" if g in ("0", "-1") else "fills"
        print(f"| {case}: centres in the region after move 1 | {paper1} | {r['1'][0]} | {fmt(lig_mean(case, '1', 'centres'), 1)} |")
        print(f"| {case}: <phi> after move 7 | 0.55 | {fmt(r['7'][1])} | {fmt(lig_mean(case, '7', 'phi'))} |")
        print(f"| {case}: <phi> after move 8 | 0.87 | {fmt(r['8'][1])} | {fmt(lig_mean(case, '8', 'phi'))} |")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    base, what = sys.argv[1:]
    gold = json.load(open(GOLD))
    if what == "--paper":
        paper_table(base, gold)
        return 0
    return 1 if check_case(base, gold, what) else 0


if __name__ == "__main__":
    sys.exit(main())
