#!/usr/bin/env python3
"""LIGGGHTS 3.8.0 inputs for the deposition peer: the CI deposition scene from our settled +1 g bed.

  make_inputs.py SCENE BED OUT [T_END]        (/usr/bin/python3: needs h5py)

SCENE is cases/deposition_d6short.toml (or a scene of the same apparatus: deposition_d4rcp.toml), BED a `sinter dem` run of it that ended just before the g-level
change at T (bench/deposition/g_levels.py's bed), OUT the LIGGGHTS working directory. Writes
  OUT/bed.data        the bed's particles (atom_style granular: id type diameter density x y z, and the
                      Velocities section with v and omega), from BED/checkpoint.h5
  OUT/in.deposition   the deck: materials and contact pairs from SCENE, the four apparatus parts as
                      fix mesh/surface from OUT/walls/<wall>.stl (export them with `sinter dem SCENE
                      --export-walls OUT/walls --from BED`: their pose at the bed's time), the lid plane,
                      and the moves after the bed's time, each a fix move/mesh over its own steps.
  OUT/schedule.json   the steps of every move and of the analyses (the first output step after a move's
                      end, where `sinter dem` analyses: the comparison reads both engines there)
The deck takes `-var g G` (m/s^2, downward; 0 for 0 g, 9.81 for +1 g, -9.81 for -1 g), applied from T on, as
`--set granular.gravity.z_changes=[[T, -G]]` does for our branch; before T the bed's +1 g. T_END (s, default
the scene's granular.time) ends the deck early: moves that start at or after it are left out.
Step k of the deck is time k dt, as in our run (reset_timestep to the bed's step count).
"""
import json
import math
import os
import sys
import tomllib

import h5py
import numpy as np


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    scene_path, bed, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    scene = tomllib.load(open(scene_path, "rb"))
    g = scene["granular"]
    dt = g["dt"]
    types = g["types"]
    ps, al = types["PS"], types["Al"]
    if ps["id"] != 1 or al["id"] != 2:
        sys.exit("expected PS = type 1, Al = type 2")
    nu_ps = ps.get("poisson", 0.3)  # the scene leaves PS at the default 0.3 (scene.resolved.toml)
    nu_al = al.get("poisson", 0.3)
    pairs = g["pairs"]
    # The pair laws as the bed ran them (its --set values included), where the bed wrote its resolved scene.
    resolved = os.path.join(bed, "scene.resolved.toml")
    if os.path.exists(resolved):
        pairs = tomllib.load(open(resolved, "rb"))["granular"]["pairs"]
    pp, pa = pairs["PS_PS"], pairs["PS_Al"]
    if pp.get("tangential_reduce", False) or pa.get("tangential_reduce", False):
        sys.exit("tangential_reduce = true: the deck writes LIGGGHTS' default (off)")
    for p in (pp, pa):
        if p.get("rolling") != "epsd2" or p.get("model", "hertz") != "hertz":
            sys.exit("the deck writes hertz + epsd2: the scene's pairs differ")
    kappa = pp.get("cohesion_energy_density", 0.0)
    if pa.get("cohesion_energy_density", 0.0) != 0.0:
        sys.exit("PS-Al cohesion: the deck has none on the walls")

    # -- the bed
    with h5py.File(os.path.join(bed, "checkpoint.h5"), "r") as h:
        t_bed = float(h.attrs["time"])
        step_bed = int(h.attrs["steps"])
        p = {k: h["particles"][k][:] for k in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "radius", "type", "id")}
        moves_state = h["moves"][:]
    order = np.argsort(p["id"])
    n = len(order)
    dens = {1: ps["density"], 2: al["density"]}
    lines = [f"LIGGGHTS data file: {bed}/checkpoint.h5 at t = {t_bed!r} s (step {step_bed}), {n} spheres", "",
             f"{n} atoms", "2 atom types", "",
             "-0.07 0.07 xlo xhi", "-0.07 0.07 ylo yhi", "-0.01 0.11 zlo zhi", "", "Atoms", ""]
    for k, i in enumerate(order):
        lines.append(f"{k + 1} {int(p['type'][i])} {2 * p['radius'][i]!r} {dens[int(p['type'][i])]!r} "
                     f"{p['x'][i]!r} {p['y'][i]!r} {p['z'][i]!r}")
    lines += ["", "Velocities", ""]
    for k, i in enumerate(order):
        lines.append(f"{k + 1} {p['vx'][i]!r} {p['vy'][i]!r} {p['vz'][i]!r} {p['wx'][i]!r} {p['wy'][i]!r} {p['wz'][i]!r}")
    open(os.path.join(out, "bed.data"), "w").write("\n".join(lines) + "\n")

    # -- the moves: windows as the scene's schedule makes them (start, or the end of `after` + delay)
    names = list(g["moves"].keys())
    win = {}
    for k, name in enumerate(names):  # move 0 (ended by a force condition in the bed) from the checkpoint
        win[name] = (float(moves_state[3 * k]), float(moves_state[3 * k + 1]))
    for name in names:
        m = g["moves"][name]
        if win[name][0] < t_bed:
            continue
        s = win[m["after"]][1] + m.get("delay", 0.0) if "after" in m else m["start"]
        win[name] = (s, s + m["duration"])
    t_g = g["gravity"]["z_changes"][0][0]
    t_end = float(sys.argv[4]) if len(sys.argv) == 5 else g["time"]
    out_every = round(g["output_interval"] / dt)
    step = lambda t: round(t / dt)  # noqa: E731
    end_step = math.ceil(t_end / dt - 1e-9)

    def fix_for(name):
        m = g["moves"][name]
        mesh = m["part"]
        if m["motion"] == "translate":
            v = [m.get(f"velocity_{a}", 0.0) for a in "xyz"]
            return f"move/mesh mesh {mesh} linear {v[0]!r} {v[1]!r} {v[2]!r}"
        if m["motion"] == "rotate":  # ours: angle += 2 pi t / period about +z, negative = clockwise
            axis = "0 0 1" if m["period"] > 0 else "0 0 -1"
            return f"move/mesh mesh {mesh} rotate origin 0 0 0 axis {axis} period {abs(m['period'])!r}"
        if m["motion"] == "shake":  # ours: offset = A e sin(2 pi f (t - t0)), LIGGGHTS' wiggle from the fix's creation
            e = np.array([m.get("direction_x", 1.0), m.get("direction_y", 0.0), m.get("direction_z", 0.0)])
            a = m["amplitude"] * e / np.linalg.norm(e)
            return f"move/mesh mesh {mesh} wiggle amplitude {a[0]!r} {a[1]!r} {a[2]!r} period {1.0 / m['frequency']!r}"
        sys.exit(f"move {name}: motion {m['motion']} not written")

    events = {}  # step -> list of commands, in order
    later = [nm for nm in names if t_bed <= win[nm][0] < t_end]
    for nm in later:
        if step(win[nm][1]) <= end_step:
            events.setdefault(step(win[nm][1]), []).append(f"unfix mv_{nm}")
    for nm in later:
        events.setdefault(step(win[nm][0]), []).append(f"fix mv_{nm} all {fix_for(nm)}")
    if step(t_g) <= step_bed:
        sys.exit("the bed ends after the g-level change")
    events.setdefault(step(t_g), []).extend([  # g > 0 pulls to -z (+1 g), g < 0 to +z (-1 g), 0: none
        "unfix grav", "variable gabs equal abs(${g})",
        'if "${g} > 0" then "fix grav all gravity ${gabs} vector 0.0 0.0 -1.0"',  # 3.8.0's if: no elif without else
        'if "${g} < 0" then "fix grav all gravity ${gabs} vector 0.0 0.0 1.0"'])
    analyses = {}
    for nm in later:
        a = math.ceil(step(win[nm][1]) / out_every) * out_every
        if a > end_step:
            continue
        analyses[nm] = a
        events.setdefault(a, []).append(f"write_dump all custom post/after_{nm}.txt id type x y z vx vy vz omegax omegay omegaz radius")
    events.setdefault(end_step, []).append("write_dump all custom post/end.txt id type x y z vx vy vz omegax omegay omegaz radius")
    # unfix before fix at one step (a part's next move starts where its last ends)
    for s in events:
        events[s].sort(key=lambda c: 0 if c.startswith("unfix mv_") else 2 if c.startswith("write_dump") else 1)

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    rel = lambda q: os.path.relpath(os.path.abspath(q), root)  # noqa: E731
    deck = f"""# LIGGGHTS 3.8.0 peer of {rel(scene_path)} from the settled +1 g bed {rel(bed)} (t = {t_bed!r} s, step {step_bed}).
# Generated by bench/deposition_peer/make_inputs.py: every value below is the scene's (see README in this folder).
# Run: liggghts -in in.deposition -var g G   (from T = {t_g!r} s, G = 0: 0 g; 9.81: +1 g throughout; -9.81: -1 g)
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
processors      1 1 1

read_data       bed.data
reset_timestep  {step_bed}

neighbor        0.001 bin
neigh_modify    delay 0

hard_particles  yes   # LIGGGHTS refuses E > 1e9 Pa in SI without it: the walls are Al, 7e10 Pa
# PS (type 1): E {ps['youngs_modulus']!r} Pa, nu {nu_ps!r}; Al (type 2, the walls): E {al['youngs_modulus']!r} Pa, nu {nu_al!r}
fix m1 all property/global youngsModulus peratomtype {ps['youngs_modulus']!r} {al['youngs_modulus']!r}
fix m2 all property/global poissonsRatio peratomtype {nu_ps!r} {nu_al!r}
fix m3 all property/global coefficientRestitution peratomtypepair 2 {pp['restitution']!r} {pa['restitution']!r} {pa['restitution']!r} {pa['restitution']!r}
fix m4 all property/global coefficientFriction peratomtypepair 2 {pp['friction']!r} {pa['friction']!r} {pa['friction']!r} {pa['friction']!r}
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 {pp['rolling_friction']!r} {pa['rolling_friction']!r} {pa['rolling_friction']!r} {pa['rolling_friction']!r}
fix m6 all property/global cohesionEnergyDensity peratomtypepair 2 {kappa!r} 0.0 0.0 0.0

pair_style      gran model hertz tangential history cohesion sjkr rolling_friction epsd2
pair_coeff      * *
timestep        {dt!r}

# the apparatus parts at their pose at the bed's time (sinter dem SCENE --export-walls walls --from BED)
fix inner  all mesh/surface file walls/inner.stl type 2
fix disc   all mesh/surface file walls/disc.stl type 2
fix tube   all mesh/surface file walls/tube.stl type 2
fix bottom all mesh/surface file walls/bottom.stl type 2
fix walls all wall/gran model hertz tangential history rolling_friction epsd2 mesh n_meshes 4 meshes inner disc tube bottom
fix lid all wall/gran model hertz tangential history rolling_friction epsd2 primitive type 2 zplane {g['walls']['lid']['point_z']!r}

fix grav all gravity 9.81 vector 0.0 0.0 -1.0
fix integr all nve/sphere

thermo_style    custom step time atoms ke cpu
thermo          {10 * out_every}
thermo_modify   lost warn norm no flush yes
dump            snap all custom {5 * out_every} post/snap_*.txt id type x y z vx vy vz omegax omegay omegaz radius
dump_modify     snap pad 7 sort id
"""
    steps = sorted(s for s in events if s >= step_bed)
    cur = step_bed
    for s in steps:
        if s > cur:
            deck += f"run             {s - cur}\n"
            cur = s
        for c in events[s]:
            deck += c + "\n"
    open(os.path.join(out, "in.deposition"), "w").write(deck)
    json.dump({"dt": dt, "bed_time": t_bed, "bed_step": step_bed, "end_step": end_step, "out_every": out_every,
               "windows": {nm: win[nm] for nm in names}, "window_steps": {nm: [step(win[nm][0]), step(win[nm][1])] for nm in later},
               "analysis_steps": analyses}, open(os.path.join(out, "schedule.json"), "w"), indent=1)
    print(f"{out}: bed.data ({n} spheres at t = {t_bed!r} s), in.deposition ({len(later)} moves), schedule.json")


if __name__ == "__main__":
    main()
