#!/usr/bin/env python3
"""Writes blade.stl: the flow-energy test's two-bladed impeller (bench/flow_energy/README in bench/README.md).

Scaled to the DEM's 2 mm spheres as the FT4's 23.5 mm blade is to its 25 mm vessel (0.94 of the vessel's
radius). Each blade is a flat plate along a radius, from the hub (2 mm) to the tip (18.8 mm), its chord
(6 mm = 3 d) pitched at `--pitch` degrees to the horizontal: a chosen stand-in for the FT4's twisted blade
(its drawing is not in the paper). The plate has no thickness: a mesh wall's contact is the distance to the
triangle, so spheres touch either face. The plate is cut radially into strips so that no triangle is long.
usage: make_blade.py [--pitch DEG] [--z0 M] OUT.stl
"""
import argparse
import math

ap = argparse.ArgumentParser()
ap.add_argument("out")
ap.add_argument("--pitch", type=float, default=45.0, help="chord angle to the horizontal, degrees")
ap.add_argument("--z0", type=float, default=0.002, help="height of the blade's lowest edge, m")
ap.add_argument("--hub", type=float, default=0.002)
ap.add_argument("--tip", type=float, default=0.0188)
ap.add_argument("--chord", type=float, default=0.006)
ap.add_argument("--strips", type=int, default=8)
a = ap.parse_args()

b = math.radians(a.pitch)
hc, hz = 0.5 * a.chord * math.cos(b), 0.5 * a.chord * math.sin(b)
zc = a.z0 + hz  # the chord's centre
tris = []
for blade in (0.0, math.pi):
    ex = (math.cos(blade), math.sin(blade))      # along the radius
    et = (-math.sin(blade), math.cos(blade))     # along the rotation (+theta)
    def p(r, s):  # r along the radius, s in [-1, 1] along the chord (rising towards +theta)
        return (r * ex[0] + s * hc * et[0], r * ex[1] + s * hc * et[1], zc + s * hz)
    rs = [a.hub + (a.tip - a.hub) * k / a.strips for k in range(a.strips + 1)]
    for r0, r1 in zip(rs[:-1], rs[1:]):
        q = [p(r0, -1), p(r1, -1), p(r1, 1), p(r0, 1)]
        tris += [(q[0], q[1], q[2]), (q[0], q[2], q[3])]

def normal(t):
    u = [t[1][i] - t[0][i] for i in range(3)]
    v = [t[2][i] - t[0][i] for i in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    m = math.sqrt(sum(c * c for c in n))
    return [c / m for c in n]

with open(a.out, "w") as f:
    f.write("solid blade\n")
    for t in tris:
        n = normal(t)
        f.write(f"  facet normal {n[0]:.9e} {n[1]:.9e} {n[2]:.9e}\n    outer loop\n")
        for v in t:
            f.write(f"      vertex {v[0]:.9e} {v[1]:.9e} {v[2]:.9e}\n")
        f.write("    endloop\n  endfacet\n")
    f.write("endsolid blade\n")
