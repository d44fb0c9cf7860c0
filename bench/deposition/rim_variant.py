#!/usr/bin/env python3
"""A deposition scene whose vibrating disc has a rim: a wall normal to the shaking, shaken with the disc.

  python3 bench/deposition/rim_variant.py SCENE OUT.toml [--height H] [--radius R] [--amplitude A]

The paper explains its 0 g homogenisation by the cluster a shaken, confined granular sample forms about
the middle of the shaking axis (Opsomer et al.). That needs walls that move normal to their face; the flat
disc of the paper's part list moves only in its own plane. This variant tests whether such a wall would
bring the 0 g powder back: it writes OUT's directory a z-cylinder of radius R from z = 0 to H (binary STL,
OUT.rim.stl), adds it to SCENE as the mesh wall `rim` (type Al), and gives it a copy of every move of the
`bottom` part, so the rim shakes with the disc. --amplitude sets the amplitude of every move of the disc
that has one, and of its copies on the rim. Defaults: H = 7 mm (below the CI scene's screw blades at 8 mm), R = 56.5 mm (3.5 mm inside the tube,
less than a 6 mm sphere: nothing gets behind it). Results: docs/deposition.md, "Why the 0 g layer is lost".
"""
import argparse
import math
import os
import struct
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from probe_full import split_tables  # noqa: E402


def write_cylinder_stl(path, radius, height, segments=96, row=0.004):
    rows = max(1, math.ceil(height / row))
    tris = []
    for j in range(rows):
        z0, z1 = height * j / rows, height * (j + 1) / rows
        for i in range(segments):
            a0, a1 = 2 * math.pi * i / segments, 2 * math.pi * (i + 1) / segments
            p = (radius * math.cos(a0), radius * math.sin(a0))
            q = (radius * math.cos(a1), radius * math.sin(a1))
            tris += [((*p, z0), (*q, z0), (*q, z1)), ((*p, z0), (*q, z1), (*p, z1))]
    with open(path, "wb") as f:
        f.write(b"vibrating disc rim (bench/deposition/rim_variant.py)".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", 0.0, 0.0, 0.0))
            for v in t:
                f.write(struct.pack("<3f", *v))
            f.write(b"\0\0")
    return len(tris)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--height", type=float, default=0.007)
    ap.add_argument("--radius", type=float, default=0.0565)
    ap.add_argument("--amplitude", type=float)
    a = ap.parse_args()
    text = open(a.scene).read()
    scene = tomllib.loads(text)["granular"]
    if "rim" in scene.get("walls", {}):
        sys.exit(f"{a.scene}: already has a wall named rim")
    bottom_moves = {name: m for name, m in scene.get("moves", {}).items() if m.get("part") == "bottom"}
    if not bottom_moves:
        sys.exit(f"{a.scene}: no move of the part `bottom` to give the rim")
    stl = os.path.splitext(a.out)[0] + ".rim.stl"
    n = write_cylinder_stl(stl, a.radius, a.height)
    blocks = split_tables(text)
    out = []
    for header, lines in blocks:
        if a.amplitude is not None and header and header.startswith("granular.moves.") \
                and header.split(".", 2)[2] in bottom_moves:  # the disc's moves, as the rim's copies below
            lines = [f"amplitude = {a.amplitude:g}" if l.startswith("amplitude =") else l for l in lines]
        out += lines
    out += ["", f"[granular.walls.rim]   # rim_variant.py: {a.height * 1e3:g} mm high at r = {a.radius * 1e3:g} mm, shaken with the disc",
            'model = "stl"', f'file = "{os.path.basename(stl)}"', 'type = "Al"', ""]
    for name, m in bottom_moves.items():
        out.append(f"[granular.moves.{name}r]")
        for k, v in m.items():
            if k == "part":
                v = "rim"
            elif k == "amplitude" and a.amplitude is not None:
                v = a.amplitude
            out.append(f'{k} = "{v}"' if isinstance(v, str) else f"{k} = {str(v).lower()}" if isinstance(v, bool)
                       else f"{k} = {v!r}")
        out.append("")
    with open(a.out, "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"{a.out}: rim of {n} triangles ({stl}), moves {', '.join(n + 'r' for n in bottom_moves)}")


if __name__ == "__main__":
    main()
