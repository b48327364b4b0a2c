"""Limits that bound a submission, not a process: one memory cap and one CPU quota per job.

With root and control groups (here: cgroup v1 memory and cpu), each job slot
gets a group (:func:`flexjoint.grading.sandbox.job_groups`) that the kernel
joins before it starts, so everything it spawns shares one ``--memory`` cap
-- kernel memory included: files in the private ``/tmp`` count, however
small -- and one CPU. Measured facts, each a few seconds of plain Python in
the real sandbox command (no Jupyter kernel). Without root or cgroups they
are skipped: only the per-process limits hold then (README, "Without root").
"""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from flexjoint.grading import sandbox
from flexjoint.grading.runner import new_rundir, remove

pytestmark = pytest.mark.slow


def _run(code: str, memory_mb: int, mode: str = "bwrap", timeout: float = 120):
    """Run `code` as one job's kernel would run (slot 0 of a fresh batch's sandbox)."""
    if mode == "bwrap" and shutil.which("bwrap") is None:
        pytest.skip("bwrap (bubblewrap) is not installed")
    limits = sandbox.Limits(memory_mb=memory_mb)
    groups = sandbox.job_groups(1, limits)
    if groups is None:
        pytest.skip("no control groups here (needs root and writable memory and cpu groups)")
    box = sandbox.Sandbox(mode, limits, bwrap=shutil.which("bwrap"), groups=groups)
    folders = list(groups.folders)
    rundir = new_rundir()
    try:
        snapshot = rundir / "pkg"
        snapshot.mkdir()
        job = rundir / "job"
        job.mkdir()
        box.prepare_job(job)
        argv, env, cwd = box.kernel_command(job, snapshot, 0, command=[sys.executable, "-c", code])
        r = subprocess.run(argv, env=env, cwd=cwd, capture_output=True, text=True, check=False,
                           timeout=timeout)
        stat = {}
        for procs in groups.procs(0):
            folder = Path(procs).parent
            for name in ("memory.max_usage_in_bytes", "cpu.stat"):
                if (folder / name).exists():
                    stat[name] = (folder / name).read_text()
    finally:
        box.release()
        remove(rundir)
    assert not any(f.exists() for f in folders)  # the batch's groups are removed
    return r, stat


MEMORY = """
import json, subprocess, sys
child = "b = bytearray(200 << 20)\\nfor i in range(0, len(b), 4096): b[i] = 1\\nimport time\\ntime.sleep(3)"
ps = [subprocess.Popen([sys.executable, "-c", child]) for _ in range(4)]
print(json.dumps([p.wait() for p in ps]))
"""


@pytest.mark.parametrize("mode", ["bwrap", "none"])
def test_one_memory_cap_holds_all_of_a_jobs_processes(mode):
    # four processes of 200 MB each: every one is within the 512 MB per-process limit, the
    # four together are not; the job's cap stops some of them, not all
    r, stat = _run(MEMORY, 512, mode)
    codes = json.loads(r.stdout.strip().splitlines()[-1])
    assert codes.count(-9) >= 1 and codes.count(0) >= 1, (codes, r.stderr[-500:])
    assert int(stat["memory.max_usage_in_bytes"]) <= 512 << 20


FILES = """
n = 0
while n < 400_000:
    open(f"/tmp/f{n}", "w").close()
    n += 1
    if n % 20_000 == 0:
        print(n, flush=True)
print("all", flush=True)
"""


def test_empty_files_in_the_private_tmp_count_against_the_jobs_memory():
    # 400,000 empty files cost ~400 MB of kernel memory and no tmpfs blocks (--size never
    # stops them); charged to the job's group, they stop at its 128 MB cap
    r, stat = _run(FILES, 128, "bwrap")
    made = [int(x) for x in r.stdout.split() if x.isdigit()]
    assert "all" not in r.stdout and r.returncode != 0, r.stdout[-200:]
    assert made and made[-1] < 400_000
    assert int(stat["memory.max_usage_in_bytes"]) <= 128 << 20


CPU = """
import os, time
start = time.time()
pids = []
for _ in range(3):
    pid = os.fork()
    if pid == 0:
        while time.time() - start < 3:
            pass
        os._exit(0)
    pids.append(pid)
for pid in pids:
    os.waitpid(pid, 0)
t = os.times()
print(t.children_user + t.children_system, time.time() - start)
"""


def test_a_job_gets_one_cpu_however_many_processes_it_runs():
    r, stat = _run(CPU, 512, "bwrap")
    cpu, wall = map(float, r.stdout.split())
    assert cpu <= sandbox.JOB_CPUS * wall * 1.15 + 0.2, (cpu, wall)
    throttled = dict(line.split() for line in stat["cpu.stat"].splitlines())
    # the quota acted -- unless the shared machine gave the job less than one CPU anyway
    assert int(throttled["nr_throttled"]) > 0 or cpu < 0.9 * wall, (cpu, wall, throttled)


# -- grading without root ----------------------------------------------------------------------
def test_an_unprivileged_user_grades_a_class(fjx, tmp_path):
    """Run by a user that is not root, ``grade`` still grades (README: "Without root").

    The user is uid 1000 in a user namespace of its own (``unshare --user --map-user``):
    no capabilities on the machine, so no user ids to hand out and no control groups, as
    for an instructor's own account. (``setpriv`` to ``nobody`` cannot run this
    virtual environment here: its Python lives under /root, mode 700.)
    """
    import os

    if os.geteuid() != 0 or shutil.which("unshare") is None:
        pytest.skip("needs root and unshare (util-linux) to become an unprivileged user")
    shutil.copy(fjx.SOLUTIONS / "01_coupling.ipynb", tmp_path / "ada.ipynb")
    shutil.copy(fjx.EXERCISES / "02_twist_under_load.ipynb", tmp_path / "bob.ipynb")
    env = {"PATH": os.environ["PATH"], "HOME": str(tmp_path), "LANG": "C.UTF-8"}
    r = subprocess.run(["unshare", "--user", "--map-user=1000", "--map-group=1000",
                        sys.executable, "-c", "import os; print(os.geteuid())"],
                       capture_output=True, text=True, check=False, env=env)
    if r.returncode or r.stdout.strip() != "1000":
        pytest.skip(f"no unprivileged user namespace here ({r.stderr.strip()[:100]})")
    r = subprocess.run(["unshare", "--user", "--map-user=1000", "--map-group=1000",
                        sys.executable, "-m", "flexjoint", "grade", "ada.ipynb", "bob.ipynb",
                        "--out", "g.csv", "--jobs", "2"], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=300, check=False)
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "g.csv", newline="") as fh:
        rows = {row["submission"]: row for row in csv.DictReader(fh)}
    assert rows["ada.ipynb"]["status"] == "ok", (rows, r.stderr)
    assert rows["ada.ipynb"]["score"] == rows["ada.ipynb"]["max_score"]
    assert rows["bob.ipynb"]["status"] == "ok" and rows["bob.ipynb"]["score"] == "0"
    print(r.stderr)  # what the grader said about isolation (-s shows it)
