"""sinter dem's packing analysis at move ends ([granular.analysis], issue 5): records in summary.json,
packing.csv and rings.csv with units, the same numbers as `sinter analyze` on the same particles, and a
killed run resumes with the same analyses."""
import csv
import json
import os

from common import *  # noqa: F401,F403

scene = os.path.join(CASES, "printer_reduced.toml")
SET = ["--set", "granular.time=0.1", "--set", "granular.analysis.interval=0.01", "--set",
       "granular.analysis.platform_part=inner", "--set", "granular.checkpoint_interval=0.01"]
ref = tmpdir("dem_analysis")
run("dem", scene, "--out", ref, "-q", *SET, check=0)
checks = 0
s = load_summary(ref)
recs = s["packing_analysis"]["records"]
checks += 1
m1 = next(m for m in s["moves"] if m["name"] == "1")
expect(m1.get("packing") is not None and m1["analysed_at"] >= m1["end"] - 1e-12,
       f"move 1 carries the analysis taken when it ended: {m1}")
checks += 1
expect([r["after"] for r in recs].count("1") == 1, "one record after move 1")
rows = list(csv.DictReader(open(os.path.join(ref, "packing.csv"))))
checks += 1
expect(len(rows) == len(recs) and "phi_mean[1]" in rows[0] and "solid_fraction[1]" in rows[0],
       f"packing.csv: {len(rows)} rows for {len(recs)} records, header {list(rows[0])}")
rings = list(csv.DictReader(open(os.path.join(ref, "rings.csv"))))
checks += 1
expect(len(rings) == 10 * len(recs) and "r_inner[m]" in rings[0], f"rings.csv: {len(rings)} rows")

# The final record against sinter analyze on particles_final.csv with the same container and region.
last = recs[-1]
checks += 1
expect(last["step"] == s["steps"], f"last record at step {last['step']}, run ended at {s['steps']}")
parts = read_particles(os.path.join(ref, "particles_final.csv"))
top = max(float(p["z"]) + float(p["radius"]) for p in parts) + 1e-9
an = os.path.join(ref, "analyze")
run("analyze", os.path.join(ref, "particles_final.csv"), "--box", f"-0.06,0.06,-0.06,0.06,0,{top!r}",
    "--cylinder", "0.06", "--center", "0,0", "--bottom", "0", "--region-radius", "15", "--region-height", "5",
    "--ring-width", "2", "--ring-max", "20", "--keep-layer-cells", "--platform", f"0.0325,{last['platform_z']!r}",
    "--out", an, check=0)
a = json.load(open(os.path.join(an, "analysis.json")))
for k in ("particles", "used"):
    checks += 1
    expect(a["region"][k] == last["region"][k], f"region {k}: analyze {a['region'][k]}, dem {last['region'][k]}")
for k in ("phi_mean", "solid_fraction"):
    checks += 1
    expect(abs(a["region"][k] - last["region"][k]) <= 1e-12, f"region {k}: analyze {a['region'][k]}, dem {last['region'][k]}")

# Killed and resumed: the same records.
out = tmpdir("dem_analysis_killed")
kill_after_first_checkpoint(["dem", scene, "--out", out, "-q", *SET], out)
checks += 1
expect(not os.path.exists(os.path.join(out, "summary.json")), "killed run left summary.json (or finished too fast)")
run("dem", "--resume", out, "-q", check=0)
for f in ("packing.csv", "rings.csv", "particles_final.csv"):
    checks += 1
    expect(open(os.path.join(ref, f)).read() == open(os.path.join(out, f)).read(), f"{f} differs after resume")

# Bad input: a platform part that is not an inner cylinder.
checks += 1
r = run("dem", scene, "--out", tmpdir("dem_analysis_bad"), "--set", "granular.analysis.platform_part=tube")
expect(r.returncode == 2 and "granular.analysis.platform_part" in r.stderr, r.stderr)
finish("dem_analysis", checks)
