#!/usr/bin/env python3
"""Run a regression scene and compare its summary.json with the gold file.

Usage: run_gold.py SINTER SCENE GOLD OUTDIR [--set key=value ...] [--every-layer-sinters] [--regenerate]
With --regenerate the gold file is replaced by the new run (do this only on
purpose, after checking why the numbers moved; see tests/gold/README.md).
--set overrides a scene key as `sinter run --set` does (a shipped case at a layer count).
--every-layer-sinters: besides matching the gold, every layer must end the run denser than its compressed
packing by more than SINTERED (the 0.01 that `sintered_depth` counts in one exposure, here over all of them),
so a regression scene that only heats fails by name, and so does a gold regenerated from one.
"""
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SINTERED = 0.01  # final density rise over the compressed layer that counts as sintered (sintered_depth's 0.01)


def unsintered_layers(summary):
    """(index, density, compressed packing) of every layer that did not densify by SINTERED."""
    return [(l["index"], l["density_mean"], l["packing_compressed"]) for l in summary["layers"]
            if not l["density_mean"] - l["packing_compressed"] > SINTERED]


def main():
    must_sinter = "--every-layer-sinters" in sys.argv
    args = [a for a in sys.argv[1:] if a not in ("--regenerate", "--every-layer-sinters")]
    sets = []
    while "--set" in args:
        k = args.index("--set")
        sets += ["--set", args[k + 1]]
        del args[k:k + 2]
    if len(args) != 4:
        sys.exit(__doc__)
    sinter, scene, gold, out = args
    shutil.rmtree(out, ignore_errors=True)
    p = subprocess.run([sinter, "run", scene, "--out", out, "--quiet", *sets], capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        sys.exit(f"sinter failed on {scene} (exit {p.returncode})")
    new = os.path.join(out, "summary.json")
    if must_sinter:
        bad = unsintered_layers(json.load(open(new)))
        if bad:
            sys.exit(f"{scene}: layers that did not sinter (density rise <= {SINTERED}): " +
                     ", ".join(f"layer {i}: {d:.4f} from {c:.4f}" for i, d, c in bad))
    if "--regenerate" in sys.argv:
        shutil.copy(new, gold)
        print(f"regenerated {gold}")
        return
    sys.exit(subprocess.run([sys.executable, os.path.join(HERE, "check_gold.py"), gold, new]).returncode)


if __name__ == "__main__":
    main()
