"""mpirun -np 2 sinter run SCENE (fv3d) gives the serial temperatures and densities to solver
tolerance, prints once and writes one set of outputs (rank 0)."""
import json
import pathlib
import shutil
import subprocess
import sys

sinter, src, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
if shutil.which("mpirun") is None:
    print("mpirun not found: skipped (a 1-rank run would compare the serial solve with itself)")
    sys.exit(77)  # ctest's SKIP_RETURN_CODE
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
scene = str(src / "cases" / "paper_ss_fv3d.toml")
args = ["run", scene, "--set", "build.layers=2", "-q"]
serial = subprocess.run([sinter, *args, "--out", str(work / "serial")], capture_output=True, text=True, check=True)
mpi = subprocess.run(["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", sinter, *args, "--out",
                      str(work / "mpi")], capture_output=True, text=True, check=True)
a = json.loads((work / "serial" / "summary.json").read_text())
b = json.loads((work / "mpi" / "summary.json").read_text())
dT = max(abs(x[k] - y[k]) for x, y in zip(a["layers"], b["layers"]) for k in ("max_temperature", "max_cell_temperature"))
drho = max(abs(x["density_mean"] - y["density_mean"]) for x, y in zip(a["layers"], b["layers"]))
prints = mpi.stdout.count("predicted part density")
print(f"2 ranks vs serial: max |dT| {dT:.3e} K (row-mean and 3-D peaks), max |d density| {drho:.3e}, summary lines printed {prints}")
ok = dT < 1e-6 and drho < 1e-9 and prints == 1
sys.exit(0 if ok else 1)
