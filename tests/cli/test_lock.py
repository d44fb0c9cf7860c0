"""One run per output directory. A directory whose lock another process holds is refused with exit 2, naming
that process, and nothing in it changes; a lock file left by a run that was killed is taken over with a note;
a run that ends normally leaves the lock file naming no holder. For sinter run and sinter dem, and a real
second sinter dem beside a running one."""
import fcntl
import os
import signal
import subprocess
import time

from common import *  # noqa: F401,F403

checks = 0
build_scene = os.path.join(SOURCE, "tests", "regression", "layers_05.toml")
dem_scene = os.path.join(CASES, "printer_reduced.toml")

for cmd, scene in (("run", build_scene), ("dem", dem_scene)):
    d = tmpdir(f"lock_{cmd}")
    lock = os.path.join(d, ".sinter.lock")
    with open(lock, "w+") as f:  # this test holds the lock, as a running sinter would
        fcntl.flock(f, fcntl.LOCK_EX)
        f.write("pid 4242 on testhost, started 2026-12-23T00:00:00Z: sinter run elsewhere\n")
        f.flush()
        before = sorted(os.listdir(d))
        r = run(cmd, scene, "--out", d, "-q")
        checks += 1
        expect(r.returncode == 2 and "is in use by another run" in r.stderr and "pid 4242 on testhost" in r.stderr,
               f"sinter {cmd} into a busy directory: rc {r.returncode}: {r.stderr}")
        checks += 1
        expect(sorted(os.listdir(d)) == before, f"sinter {cmd} wrote into a busy directory: {os.listdir(d)}")
        fcntl.flock(f, fcntl.LOCK_UN)
    # The same file, no longer held (its holder was killed): taken over with a note, and the run completes;
    # the killed run's temporaries go.
    open(os.path.join(d, ".checkpoint.h5.tmp.99999"), "w").write("half a checkpoint")
    r = run(cmd, scene, "--out", d)
    checks += 1
    expect(r.returncode == 0 and "did not end normally" in r.stderr and "pid 4242" in r.stderr,
           f"sinter {cmd} over a stale lock: rc {r.returncode}: {r.stderr}")
    checks += 1
    expect(open(lock).read() == "", f"sinter {cmd}: the lock file names a holder after a normal end: {open(lock).read()!r}")
    checks += 1
    expect(not os.path.exists(os.path.join(d, ".checkpoint.h5.tmp.99999")), f"sinter {cmd}: a killed run's temporary stayed")

# A sweep's directory the same way.
d = tmpdir("lock_sweep")
with open(os.path.join(d, ".sinter.lock"), "w+") as f:
    fcntl.flock(f, fcntl.LOCK_EX)
    f.write("pid 4343 on testhost, started 2026-12-23T00:00:00Z: sinter sweep elsewhere\n")
    f.flush()
    r = run("sweep", build_scene, "--vary", "thermal.lamp.power=300,400", "--out", d, "-q")
    checks += 1
    expect(r.returncode == 2 and "pid 4343 on testhost" in r.stderr and not os.path.exists(os.path.join(d, "sweep.csv")),
           f"sinter sweep into a busy directory: rc {r.returncode}: {r.stderr}")
r = run("sweep", build_scene, "--vary", "thermal.lamp.power=300,400", "--out", d, "-q")
checks += 1
expect(r.returncode == 0 and os.path.exists(os.path.join(d, "sweep.csv")) and "did not end normally" in r.stderr,
       f"sinter sweep over a stale lock: rc {r.returncode}: {r.stderr}")

# A real second run beside a running one, then the first killed and resumed.
d = tmpdir("lock_live")
first = subprocess.Popen([SINTER, "dem", dem_scene, "--out", d, "-q", "--set", "granular.time=5.0",
                          "--set", "granular.checkpoint_interval=0.01"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
lock = os.path.join(d, ".sinter.lock")
for _ in range(600):
    if os.path.exists(lock) and f"pid {first.pid}" in open(lock).read() and os.path.exists(os.path.join(d, "checkpoint.h5")):
        break
    time.sleep(0.05)
r = run("dem", dem_scene, "--out", d, "-q")
checks += 1
expect(r.returncode == 2 and f"pid {first.pid}" in r.stderr, f"a second sinter dem beside a running one: rc {r.returncode}: {r.stderr}")
first.send_signal(signal.SIGKILL)
first.wait()
r = run("dem", "--resume", d, "-q", "--set", "granular.time=5.0")  # --set is refused on resume: still exit 2
checks += 1
expect(r.returncode == 2, f"resume with --set: rc {r.returncode}")
# The killed run's lock is taken over by its resume (which we stop early: the run would take minutes).
p = subprocess.Popen([SINTER, "dem", "--resume", d], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
for _ in range(600):
    if f"pid {p.pid}" in open(lock).read():
        break
    time.sleep(0.05)
p.send_signal(signal.SIGTERM)
_, err = p.communicate()
checks += 1
expect("did not end normally" in err and f"pid {first.pid}" in err, f"resume of a killed run: {err[:400]}")
finish("cli.lock", checks)
