#!/usr/bin/env python3
"""Cost of the full-scale deposition (cases/deposition_full.toml: 76,000 spheres, d = 2 mm, dt = 5e-7 s),
measured on the full case itself, one probe per phase: each probe is the full scene with only that phase's
moves, started at t = 0 on the inserted bed and run for STEPS steps; its loop time per step, times the
phase's steps in the paper's schedule, is the phase's projected wall time. A full run takes about 6.7 h
on 2 threads here (docs/deposition.md, "Cost"); the probes take minutes.

  python3 bench/deposition/probe_full.py [--steps N] [--threads T] [--sinter BIN] [--out DIR] [--bed RUN]

What a probe does not reproduce: the bed state of the real phase (the probes start from the sequential
insertion, before the fill settles and the disc closes), so contact counts differ; the motion of the part,
which sets how often the neighbour lists are rebuilt (the turning parts' drift bound), is the phase's own.

--bed RUN starts every probe of moves 1-8 from the packed bed instead: RUN is a run of the full case to the
end of its settling (`sinter dem cases/deposition_full.toml -o RUN --set granular.time=0.440842`), whose
final particles (positions and velocities) the probes load, with the closing disc where move 0 stopped it.
The fill and move 0 are then not probed: RUN's own summary gives their wall time.
Prints a table (Markdown) and writes DIR/probe_full.json. A probe already finished in DIR with the same steps
and threads is kept, not rerun: an interrupted sweep resumes (delete DIR to measure again).
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENE = os.path.join(ROOT, "cases", "deposition_full.toml")
DT = 5e-7
# phase -> (moves it runs, simulated seconds in the full case); "fill" is the free fall of the inserted bed
# (the case's 0.05 s before move 0 and its settle after it: 0.44 s in all, move 0 included, see project_full.py)
PHASES = [
    ("fill (free fall)", [], 0.05 + 0.05),
    ("0 (closing disc down)", ["0"], 0.34),
    ("1 (platform up)", ["1"], 0.1),
    ("2a+2b (inner turns, disc down)", ["2a", "2b"], 0.1),
    ("3 (disc turns)", ["3"], 0.1),
    ("4 (disc turns back)", ["4"], 0.1),
    ("5 (screw turns)", ["5"], 0.1),
    ("6 (shake x)", ["6"], 0.2),
    ("7 (shake y)", ["7"], 0.2),
    ("8 (compress)", ["8"], 0.1),
]


def split_tables(text):
    """(header, lines) blocks of a TOML file; the first block (header None) is what precedes any table."""
    blocks, header, lines = [], None, []
    for line in text.splitlines():
        m = re.match(r"^\[([^\]]+)\]", line)
        if m:
            blocks.append((header, lines))
            header, lines = m.group(1), [line]
        else:
            lines.append(line)
    blocks.append((header, lines))
    return blocks


def bed_of(run):
    """(particles file, closing disc height) at the end of a fill run of the full case."""
    s = json.load(open(os.path.join(run, "summary.json")))
    scene = tomllib.load(open(SCENE, "rb"))["granular"]
    height = scene["walls"]["disc"]["closing_disc_height"]
    m0 = next(m for m in s["moves"] if m["name"] == "0")
    v0 = scene["moves"]["0"]["velocity_z"]
    return os.path.abspath(os.path.join(run, "particles_final.csv")), height + v0 * (m0["end"] - m0["start"])


def probe_scene(text, moves, steps, bed=None):
    duration = steps * DT
    out = []
    for header, lines in split_tables(text):
        if bed and header == "granular.insert":
            continue
        if bed:
            lines = [re.sub(r"^closing_disc_height = .*", f"closing_disc_height = {bed[1]!r}", l) for l in lines]
            lines = [l for l in lines if not l.startswith("z_changes")]
        if header and header.startswith("granular.moves."):
            name = header[len("granular.moves."):]
            if name not in moves:
                continue
            body = [l for l in lines if not re.match(r"^(start|after|duration|until|threshold)\s*=", l)]
            body.insert(1, f"start = 0.0\nduration = {duration!r}")
            out += body
            continue
        if header == "granular":
            lines = [re.sub(r"^time = .*", f"time = {duration!r}", l) for l in lines]
            if bed:
                lines.insert(1, f'particles_file = "{bed[0]}"')
            lines = [re.sub(r"^(checkpoint_interval|snapshot_interval|output_interval) = .*",
                            rf"\1 = {duration!r}", l) for l in lines]
        if header == "granular.analysis":
            continue  # the Voronoi analysis at the end is not part of the phase's cost
        out += lines
    return "\n".join(out) + "\n"


def kept_probe(run, steps, threads):
    """The summary of a finished probe already in RUN with the same steps and threads, else None: an
    interrupted sweep resumes where it stopped (delete DIR to measure again)."""
    path = os.path.join(run, "summary.json")
    if not os.path.exists(path):
        return None
    s = json.load(open(path))
    return s if s.get("steps") == steps and s.get("threads", threads) == threads else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--sinter", default=os.path.join(ROOT, "build", "sinter"))
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "probe_full"))
    ap.add_argument("--only", help="run only the phases whose name starts with this")
    ap.add_argument("--bed", help="a fill run of the full case: probe moves 1-8 on its packed bed")
    a = ap.parse_args()
    # A killed sweep still removes its probe scene from cases/ and stops its sinter (subprocess.run kills the
    # child when SystemExit unwinds through it).
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    bed = bed_of(a.bed) if a.bed else None
    os.makedirs(a.out, exist_ok=True)
    text = open(SCENE).read()
    results, total = [], 0.0
    print(f"full case probes: {a.steps} steps each, {a.threads} thread(s), {a.sinter}")
    if bed:
        print(f"on the packed bed of {a.bed} (closing disc at z = {bed[1]:.5f} m)")
    print("| phase | steps in the full case | probe particle-steps/s | full builds per 1,000 steps | "
          "mesh-list builds per 1,000 steps | projected wall |")
    print("|---|---|---|---|---|---|")
    for name, moves, seconds in PHASES:
        if a.only and not name.startswith(a.only):
            continue
        if bed and moves in ([], ["0"]):
            continue
        tag = name.split()[0]
        run = os.path.join(a.out, tag)
        s = kept_probe(run, a.steps, a.threads)
        if s is None:
            scene = os.path.join(ROOT, "cases", f".probe_full_{tag}.toml")  # beside the case: its STL paths resolve
            with open(scene, "w") as f:
                f.write(probe_scene(text, moves, a.steps, bed))
            try:
                p = subprocess.run([a.sinter, "dem", scene, "-o", run, "-q", "--set", f"granular.threads={a.threads}"],
                                   capture_output=True, text=True)
            finally:
                os.remove(scene)
            if p.returncode != 0:
                sys.exit(f"probe {name}: sinter failed ({p.returncode}): {p.stderr.strip()}")
            s = json.load(open(os.path.join(run, "summary.json")))
        pss = s["particle_steps_per_second"]
        full_steps = round(seconds / DT)
        wall = full_steps * s["particles"] / pss
        total += wall
        rebuilds = 1000.0 * s["neighbour_builds"] / s["steps"]
        mesh_rebuilds = 1000.0 * s.get("mesh_list_builds", 0) / s["steps"]
        results.append({"phase": name, "moves": moves, "full_steps": full_steps, "probe_steps": s["steps"],
                        "particles": s["particles"], "particle_steps_per_second": pss,
                        "neighbour_builds": s["neighbour_builds"], "mesh_list_builds": s.get("mesh_list_builds", 0),
                        "projected_wall_seconds": wall})
        print(f"| {name} | {full_steps:,} | {pss:.3g} | {rebuilds:.1f} | {mesh_rebuilds:.1f} | {wall / 3600:.2f} h |",
              flush=True)
    print(f"| **total** | | | | | **{total / 3600:.1f} h** on {a.threads} thread(s) |")
    with open(os.path.join(a.out, "probe_full.json"), "w") as f:
        json.dump({"steps": a.steps, "threads": a.threads, "bed": a.bed, "phases": results,
                   "projected_wall_seconds": total}, f, indent=1)


if __name__ == "__main__":
    main()
