#!/usr/bin/env python3
"""Writes the deposition study's scenes (cases/deposition_*.toml) from one template.

The paper's deposition (paper-data.toml [dem], [dem.schedule]) at three resolutions:
  full     76,000 spheres of d = 2 mm, the paper's timings (a benchmark, not run in CI)
  d4       spheres coarse-grained to d = 4 mm in the same container, the paper's timings
  d6       d = 6 mm, the paper's timings
  d6short  d = 6 mm and every phase twice as fast (same displacements), the CI scene
  d6sealed d6short with the paper's fill rule: move 0 seals the container at 0.6; soft PS (E = 1e7 Pa)
  d6rcp    d6short with the paper's whole fill: frictionless until the g-level is set (sequential generation
           of RCP, frictionless spheres pack to random close packing), sealed at 0.6; the CI scene's PS
  d4rcp    the paper's whole fill at d = 4 mm, phases as d6short: frictionless fill, sealed where it leaves the fill
           unloaded as the paper's 0.6 leaves its own (0.6 / 0.64 of the fill's 0.605: 31.74 mm); E = 2e8 Pa
  d3rcp    the same at d = 3 mm (10,175 spheres), sealed at the fill's own surface among the parts (31.06 mm)
Every scene fills the annulus between the inner cylinder and the outer tube by sequential
generation, closes the bed with the closing disc (move 0), settles under +1 g, sets the
g-level (granular.gravity.z_changes; +1 g by default, --set for 0 g and -1 g) and runs
moves 1-8. Run: python3 bench/deposition/make_cases.py [DIR] (rewrites the eight files, in cases/ by default).
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, "..", "..", "cases")

R_IN, R_OUT = 0.0325, 0.060  # paper: 65 mm and 120 mm diameters


def scene(name, d, count, bed_height, speed, dt, note, threads=1, checkpoint=0.05, youngs=5e7, youngs_note=None,
          sealed=False, frictionless_fill=False, seal_height=None):
    """A scene's TOML text and the time its g-level is set."""
    """speed: 1 = the paper's timings; 2 = rotations and shaking at the paper's rates for half as long (twice
    the rate would put 15 m/s blade tips into the bed); translations always keep the paper's speed and travel,
    since powder must have the time to flow under the rising platform.
    sealed: move 0 is the paper's, a displacement that seals the container: the disc's face ends at bed_height,
    where the count fills the annulus at 0.6 (the paper's rule), instead of stopping on the bed's push. The
    vanes then end below the screw's top after move 2b, so they cover 40 % of the gap, clear of the blades.
    frictionless_fill: every pair is frictionless until the g-level is set (granular.frictionless_until), so the
    bed settles near random close packing and the seal squeezes it by a few per cent, not by a fifth.
    seal_height: with sealed, the disc's face stops here instead of at bed_height (a seal that leaves the fill
    unloaded, as the paper's 0.6 leaves its 0.62 fill); the g-level is still set when the 0.6 seal would set
    it, so the settle is longer by the travel not made."""
    t = lambda x: x / speed  # a duration at this speed
    v = lambda x: x * speed  # a velocity or frequency
    r = d / 2
    insert_top = bed_height / 0.3 * 0.6 + 0.012   # RSA near 0.3 over twice the bed's height
    disc0 = insert_top + 0.004                     # closing disc starts above the inserted powder
    vane = 0.006
    screw_top = bed_height - 0.010
    # The furthest move 0 may go (it stops on the bed's force first): after move 2b's further 5 mm the
    # vanes must still clear the screw blades by a diameter, or they would sweep through them.
    disc_end = screw_top + d + 0.005 + vane + 0.001
    height = disc0 + 0.006                         # container (tube) height
    t_fill = 0.05                               # free fall before the disc starts closing
    close_v = 0.23                                 # paper: 0.23 m/s (move 0)
    if sealed:
        disc_end = bed_height
    t_close = (disc0 - disc_end) / close_v        # never faster than the paper: it compacts the bed
    t_stop = t_close if seal_height is None else (disc0 - seal_height) / close_v
    t_settle = 0.05
    t_g = t_fill + t_close + t_settle              # the g-level is set here
    moves = []
    # paper [dem.schedule]: 1e5 steps of 5e-7 s = 0.05 s; move durations 2e5 steps = 0.1 s
    weight = count * 1050.0 * math.pi / 6 * d ** 3 * 9.81
    # Move 0 stops when the bed pushes back with a fifth of its weight (or at the end of its travel).
    if sealed:
        moves.append(("0", dict(part="disc", motion="translate", velocity_z=-close_v, start=t_fill, duration=t_stop)))
    else:
        moves.append(("0", dict(part="disc", motion="translate", velocity_z=-close_v, start=t_fill, duration=t_close,
                                until="force", threshold=0.2 * weight)))
    moves.append(("1", dict(part="inner", motion="translate", velocity_z=0.2, start=t_g, duration=0.1)))
    moves.append(("2a", dict(part="inner", motion="rotate", period=-0.025, after="1", duration=t(0.1))))
    moves.append(("2b", dict(part="disc", motion="translate", velocity_z=-0.05, after="1", duration=0.1)))
    moves.append(("3", dict(part="disc", motion="rotate", period=0.05, after="2b", duration=t(0.1))))
    moves.append(("4", dict(part="disc", motion="rotate", period=-0.05, after="3", duration=t(0.1))))
    moves.append(("5", dict(part="tube", motion="rotate", period=-0.025, after="4", duration=t(0.1))))
    moves.append(("6", dict(part="bottom", motion="shake", amplitude=0.001, frequency=20.0, after="5", duration=t(0.2))))
    moves.append(("7", dict(part="bottom", motion="shake", amplitude=0.001, frequency=20.0, direction_x=0.0,
                            direction_y=1.0, after="6", duration=t(0.2))))
    moves.append(("8", dict(part="inner", motion="translate", velocity_z=-0.1, after="7", duration=0.1)))
    end = t_g + 0.1 + max(0.1, t(0.1)) + t(0.1) * 3 + t(0.2) * 2 + 0.1 + 0.005
    out = [f"# {note}",
           "# Generated by bench/deposition/make_cases.py; docs/deposition.md explains the study.",
           "# g-level: --set 'granular.gravity.z_changes=[[T, G]]' with the T below (0 g: G = 0, -1 g: G = 9.81);",
           "# cohesion: --set granular.pairs.PS_PS.cohesion_energy_density=K (J/m^3).",
           "# one bed for all: run it to T (--set granular.time=T), then each g-level or K with --from that run",
           "# (sinter dem SCENE --out DIR --from RUN --set ...; docs/dem.md, \"Branches\").",
           "[scene]", f'name = "{name}"', "",
           "[granular]", f"dt = {dt:g}", f"time = {end:.6g}", f"output_interval = {t(0.002):.6g}",
           f"checkpoint_interval = {checkpoint:g}", "max_impact_speed = 10.0   # the screw's blade tips at 40 rev/s", ("max_overlap_fraction = 2.5   # sealed at the fill's surface, the compression (move 8) overlaps spheres by up to 0.62 r (docs/deposition.md)" if frictionless_fill and seal_height
            else "max_overlap_fraction = 2.5   # sealed at 0.6, the compression (move 8) overlaps spheres by up to 0.87 r (docs/deposition.md)" if frictionless_fill
            else "max_overlap_fraction = 2.5   # sealed at 0.6, soft spheres overlap by up to 0.82 r (docs/deposition.md)" if sealed
            else "max_overlap_fraction = 0.45   # vane impacts and pinches in the screw's ring reach 0.36 r (docs/deposition.md)"), f"threads = {threads}",
           (f"frictionless_until = {t_g:.6g}   # the fill: frictionless sequential generation of RCP (docs/deposition.md)"
            if frictionless_fill else None), "",
           "[granular.gravity]", "z = -9.81", f"z_changes = [[{t_g:.6g}, -9.81]]   # the settled bed gets its g-level here", "",
           "[granular.insert]              # the annulus between the cylinders, above the inner cylinder's blades",
           f"x_min = {-R_OUT}", f"x_max = {R_OUT}", f"y_min = {-R_OUT}", f"y_max = {R_OUT}",
           "z_min = 0.006", f"z_max = {insert_top:.4f}", f"r_min = {R_IN + 0.0005}", f"r_max = {R_OUT}",
           f"radius = {r:g}", f"count = {count}", "seed = 7", 'type = "PS"', "",
           "[granular.types.PS]", "id = 1", "density = 1050.0", f"youngs_modulus = {youngs:.0e}     # ".replace("e+0", "e") + (youngs_note or "softened from ~3 GPa as LIGGGHTS users do; at 2e7 a 7.5 m/s vane tip overlaps a 6 mm sphere by 0.2 r"), "",
           "[granular.types.Al]", "id = 2", "density = 2700.0", "youngs_modulus = 7e10", "poisson = 0.33", ""]
    for pair, b in (("PS_PS", "PS"), ("PS_Al", "Al")):
        out += [f"[granular.pairs.{pair}]", 'a = "PS"', f'b = "{b}"', "restitution = 0.5", "friction = 0.3",
                'rolling = "epsd2"', "rolling_friction = 0.1",
                "cohesion_energy_density = 1e-4     # J/m^3, the paper's lowest kappa" if pair == "PS_PS" else "", ""]
    geo = [f"height = {height:.4f}", "inner_blades = 0", "platform_height = 0.0005",
           f"closing_disc_height = {disc0:.4f}", f"closing_vane_depth = {vane}",
           ("closing_vane_span = 0.4   # below the screw's top after 2b: clear of the blades (r <= 51.75 mm < 52 mm)" if sealed
            else "closing_vane_span = 0.5   # clears both cylinders by more than a coarse diameter: no pinch"),
           "screw_bottom = 0.008", f"screw_top = {screw_top:.4f}"]
    for w, part in (("inner", "inner_cylinder"), ("disc", "closing_disc"), ("tube", "outer_tube"), ("bottom", "bottom_disc")):
        out += [f"[granular.walls.{w}]", 'model = "apparatus"', f'part = "{part}"', 'type = "Al"'] + geo + [""]
    out += ["[granular.walls.lid]            # closes the container above the closing disc", 'model = "plane"', 'type = "Al"',
            f"point_z = {height:.4f}", "normal_z = -1.0", ""]
    for mname, m in moves:
        out.append(f"[granular.moves.{mname}]")
        for k, val in m.items():
            out.append(f'{k} = "{val}"' if isinstance(val, str) else f"{k} = {val:.6g}")
        out.append("")
    out += ["[granular.analysis]            # paper: region r <= 15 d, 5 d high; rings of 2 d out to 20 d (d = 2 mm)",
            f"container_radius = {R_OUT}", "region_radius = 0.030", "region_height = 0.010", "ring_width = 0.004",
            "ring_max = 0.040", 'platform_part = "inner"', f"interval = {t(0.05):.6g}", ""]
    return "\n".join(x for x in out if x is not None) + "\n", t_g


def count_for(d, bed_height):
    annulus = math.pi * (R_OUT ** 2 - R_IN ** 2)
    return int(round(0.6 * annulus * bed_height / (math.pi / 6 * d ** 3)))


if __name__ == "__main__":
    import sys
    out_dir = sys.argv[1] if len(sys.argv) > 1 else CASES  # a test writes them elsewhere and compares
    specs = [
        ("deposition_full", "paper deposition, full scale", 0.002, 76000, None, 1, 5e-7,
         "The paper's deposition at full scale: 76,000 PS spheres, d = 2 mm, dt = 5e-7 s, all moves (a benchmark)."),
        ("deposition_d4", "paper deposition, d = 4 mm", 0.004, None, 0.030, 1, 1.05e-6,
         "The paper's deposition coarse-grained: d = 4 mm in the same container, a 30 mm bed, the paper's timings; PS at E = 2e8 Pa (at 5e7 the screw overlapped a 4 mm sphere by 0.385 r in move 5, docs/deposition.md)."),
        ("deposition_d6", "paper deposition, d = 6 mm", 0.006, None, 0.030, 1, 2.8e-6,
         "The paper's deposition coarse-grained: d = 6 mm in the same container, a 30 mm bed, the paper's timings."),
        ("deposition_d6short", "paper deposition, d = 6 mm, 2x faster", 0.006, None, 0.030, 2, 2.1e-6,
         "The CI scene: d = 6 mm, a 30 mm bed, every phase twice as fast with the same displacements."),
        ("deposition_d6sealed", "paper deposition, d = 6 mm, 2x faster, sealed", 0.006, None, 0.030, 2, 5.4e-6,
         "The CI scene with the paper's fill rule: move 0 seals the container at 0.6 (the disc's face at the bed's 30 mm), soft PS."),
        ("deposition_d6rcp", "paper deposition, d = 6 mm, 2x faster, RCP fill, sealed", 0.006, None, 0.030, 2, 2.1e-6,
         "The CI scene with the paper's whole fill: frictionless until the g-level is set (random close packing), sealed at 0.6."),
        ("deposition_d4rcp", "paper deposition, d = 4 mm, 2x faster, RCP fill, sealed unloaded", 0.004, None, 0.030, 2, 1.05e-6,
         "The paper's whole fill at d = 4 mm: frictionless until the g-level is set, sealed at 31.74 mm, where the fill is unloaded as the paper's (0.6 / 0.64 of its 0.605)."),
        ("deposition_d3rcp", "paper deposition, d = 3 mm, 2x faster, RCP fill, sealed at its surface", 0.003, None, 0.030, 2, 7.9e-7,
         "The paper's whole fill at d = 3 mm: frictionless until the g-level is set, sealed at the fill's own surface (31.06 mm)."),
    ]
    # Where the disc stops when it should not squeeze the fill: the paper counts 0.6 for a fill that packs to
    # 0.64 (frictionless RCP), so the seal keeps that ratio to what our fill packs to in this annulus
    # (bench/deposition/fill_packing_2026-12-21.md: 0.605 at d = 4 mm): 30 mm x 0.64 / 0.605 = 31.74 mm.
    # At d = 3 mm the seal is the fill's own surface among the parts: the top 2 % of the spheres' tops after the
    # same fill with the disc parked at 40 mm (31.06 mm; at d = 4 mm the same measure gives 32.53 mm).
    seals = {"deposition_d4rcp": 0.03174, "deposition_d3rcp": 0.03106}
    # d = 4 mm needs a stiffer PS: at 5e7 Pa the screw's ring overlapped a 4 mm sphere by 0.385 r (limit 0.35);
    # overlap ~ E^(-2/5) gives 0.22 r at 2e8 Pa, and the time step follows the Hertz limit (1.097e-6 s).
    stiff = {"deposition_d4": (2e8, "stiffer than the d = 6 mm scenes: at 5e7 the screw overlapped a 4 mm sphere by 0.385 r"),
             # The CI scene must not sit at the overlap limit: at 5e7 Pa two of its four runs stopped at a 0.36-0.44 r
             # pinch in the screw's ring once round-off moved their paths (2026-12-16); 1e8 Pa peaked at 0.21 r.
             "deposition_d6short": (1e8, "stiffer than deposition_d6: at 5e7 pinches in the screw's ring reached 0.44 r"),
             # Sealing a bed that settles at ~0.49 to 0.6 needs soft spheres: at 1e8 Pa the disc jammed at 32.9 mm (0.45 r).
             "deposition_d6sealed": (1e7, "soft enough to be sealed at 0.6: at 1e8 the disc jammed 2.9 mm short (0.45 r)"),
             # A frictionless fill settles at 0.57-0.58, so the seal is a 3-5 % squeeze that the CI scene's PS takes (0.13 r).
             "deposition_d6rcp": (1e8, "the CI scene's: the RCP fill seals at 0.6 with 0.13 r overlaps"),
             "deposition_d4rcp": (2e8, "as deposition_d4: at 5e7 the screw overlapped a 4 mm sphere by 0.385 r"),
             # Overlap under an impact, δ/r ~ (ρ v² / E)^(2/5), does not depend on r: d = 4 mm's modulus serves.
             "deposition_d3rcp": (2e8, "as deposition_d4: impact overlaps per radius do not depend on the size")}
    for fname, name, d, count, bed, speed, dt, note in specs:
        if count is None:
            count = count_for(d, bed)
        else:
            bed = count * math.pi / 6 * d ** 3 / 0.6 / (math.pi * (R_OUT ** 2 - R_IN ** 2))
        youngs, ynote = stiff.get(fname, (5e7, None))
        text, t_g = scene(name, d, count, bed, speed, dt, note, youngs=youngs, youngs_note=ynote,
                          sealed=fname.endswith(("sealed", "rcp")), frictionless_fill=fname.endswith("rcp"),
                          seal_height=seals.get(fname))
        with open(os.path.join(out_dir, fname + ".toml"), "w") as f:
            f.write(text)
        print(f"{fname}: {count} spheres, bed {bed * 1e3:.1f} mm, g set at {t_g:.4g} s")
