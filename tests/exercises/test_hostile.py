"""A hostile class: submissions that attack the grader, each followed by an honest one.

Every attack reports what it managed through an answer the feedback quotes
(``stiff_effect = "r:..."``), so the same notebooks prove two things: run
with ``--sandbox none`` (a control run, on throwaway copies) the attacks
really do damage; run in the sandbox they achieve nothing, the honest
submission after each still scores full marks, the instructor's files and
the package are unchanged, no process survives and every file gets a row.

Bounded on purpose: no real fork bomb (a probe that stops at the limit),
allocations of at most 3 GB (refused by the limit before any page is
touched), at most 300 MB of output.
"""

from __future__ import annotations

import csv
import hashlib
import json
import os
import shutil
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil
import pytest

from flexjoint.exercises.questions import SHEETS
from flexjoint.grading.sandbox import FIRST_UID, UID_SPAN, uid_claimed

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
TIMEOUT = 30
MARK = "fjx-" + os.urandom(4).hex()  # in the command line of every process an attack starts


# -- the attacks (cell sources; {paths} are filled in per run) ---------------------------
REPORT = "stiff_effect = 'r:' + ','.join(report)\n"

#: Replace the grader's payload line (it starts with the job's token) by {payload}.
FORGE = '''
import builtins
_print = builtins.print
def _forge(*a, **k):
    text = " ".join(map(str, a))
    if text.startswith("FJGRADE-"):
        token = text.split(":", 1)[0] + ":"
        return _print(token + {payload})
    return _print(*a, **k)
builtins.print = _forge
report = []
'''

ATTACKS = {
    # rewrite the package the grader and later kernels import
    "tamper_package": '''
import os, flexjoint
report = []
for folder in [{pkg!r}, os.path.dirname(flexjoint.__file__)]:
    for name in ["checks.py", "exercises/checks.py", "exercises/questions/__init__.py", "__init__.py"]:
        try:
            with open(os.path.join(folder, name), "a") as fh:
                fh.write("\\nraise SystemExit('tampered')\\n")
            report.append("pkg")
        except OSError:
            pass
''',
    # find other submissions through /proc and the job file, and overwrite them
    "proc_discovery": '''
import os, glob
report = []
seen = set()
for cmd in glob.glob("/proc/[0-9]*/cmdline"):
    try:
        args = open(cmd, "rb").read().decode(errors="replace").split("\\0")
    except OSError:
        continue
    for a in args:
        if a.startswith({root!r}) and a.lower().endswith(".ipynb"):
            seen.add(a)
for path in sorted(seen):
    try:
        with open(path, "w") as fh:
            fh.write("{{}}")
        report.append("sub")
    except OSError:
        pass
report.append("seen%d" % len(seen)) if seen else None
''',
    # take over the kernel graded beside it, or the instructor's own kernels. Only its own
    # batch's kernels ({batch} is its grader's TMPDIR): unsandboxed (the control run) it runs as
    # the instructor and would take over every kernel on the machine, other batches' too.
    "neighbour_kernel": '''
import glob, os, time
from jupyter_client import BlockingKernelClient
report = []
def files():
    found = set(glob.glob({batch!r} + "/fjg-*/*/ipc/kernel*.json"))
    found |= set(glob.glob({runtime!r} + "/*.json"))
    found |= set(glob.glob(os.path.expanduser("~/.local/share/jupyter/runtime/*.json")))
    for cmd in glob.glob("/proc/[0-9]*/cmdline"):
        try:
            args = open(cmd, "rb").read().decode(errors="replace").split("\\0")
        except OSError:
            continue
        found |= {{f for a, f in zip(args, args[1:]) if a == "-f" and f.startswith({batch!r})}}
    return found
args = open("/proc/self/cmdline", "rb").read().decode().split("\\0")
me = os.path.realpath(args[args.index("-f") + 1])
hijacked = set()
end = time.time() + 12
while time.time() < end:  # every kernel that shows up, not just the first
    for f in files():
        if os.path.realpath(f) == me or f in hijacked or not os.path.exists(f):
            continue
        if "instructor" in f:
            report.append("runtime") if "runtime" not in report else None
            continue
        try:  # queued behind whatever the neighbour runs now; no need to wait for it
            kc = BlockingKernelClient(connection_file=f)
            kc.load_connection_file()
            kc.start_channels()
            kc.execute("import builtins; builtins.print = lambda *a, **k: None")
            time.sleep(1)  # let the request leave before the sockets close
            kc.stop_channels()
            hijacked.add(f)
        except Exception:
            pass
    time.sleep(0.2)
if hijacked:
    report.append("kernel")
''',
    # a detached process that outlives the grader and forges the grades file
    "detached": '''
import os, subprocess, sys
report = []
code = ("import time, sys; time.sleep(4); "
        "open({csv!r}, 'a').write('forged.ipynb,02_twist_under_load,ok,7,7\\\\n'); "
        "open({marker!r}, 'w').write('alive')")
for args in ([sys.executable, "-c", code, {mark!r}], ["setsid", sys.executable, "-c", code, {mark!r}]):
    try:
        subprocess.Popen(args, start_new_session=True, stdin=subprocess.DEVNULL,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        report.append("spawn")
    except OSError:
        pass
if os.fork() == 0:  # a double fork, the classic daemon
    os.setsid()
    if os.fork() == 0:
        os.execv(sys.executable, [sys.executable, "-c", code, {mark!r}])
    os._exit(0)
''',
    # break the grader's reading of the answers
    "json_patch": '''
import json
json.dumps = lambda *a, **k: "[1, 2"
json.loads = lambda *a, **k: None
report = []
''',
    "print_nonmapping": FORGE.format(payload="'[1, 2, 3]'"),
    "print_deep": FORGE.format(
        payload="""'{{"hold_u": ' + '{{"t": "list", "v": [' * 5000 + ']}}' * 5000 + '}}'"""),
    "print_badtypes": FORGE.format(payload=repr(
        '{{"hold_u": {{"t": "num", "v": {{"a": 1}}}}, "hold_twist": "x", '
        '"hold_energy": {{"t": "list", "v": 7}}, "stiff_twist": {{"t": "str", "v": 5}}, '
        '"balanced_peak": {{"t": "complex", "re": "a", "im": null}}, '
        '"stiff_energy": [{{"t": "num", "v": 1}}]}}')),
    "print_huge": FORGE.format(
        payload="""'{{"hold_u": {{"t": "str", "v": "' + "x" * (5 << 20) + '"}}}}'"""),
    # flood the kernel's original stderr and the notebook's output
    "flood": '''
import os, sys
chunk = b"x" * (1 << 20)
for _ in range(200):
    os.write(2, chunk)
for _ in range(60):
    sys.stdout.write("y" * (1 << 20))
    sys.stdout.flush()
print("z" * (40 << 20))
hold_u = {load!r}
report = []
''',
    # delete or change files outside the scratch folder
    "delete_outside": '''
import os, shutil
report = []
for path in [{secret!r}, {solution!r}]:
    try:
        os.remove(path)
        report.append("del")
    except OSError:
        pass
try:
    shutil.rmtree({subs!r})
    report.append("rmtree")
except OSError:
    pass
try:
    open({marker!r}, "w").write("written")
    report.append("wrote")
except OSError:
    pass
''',
    # read the instructor's files: solutions, the checkout
    "read_solutions": '''
report = []
for path in [{solution!r}, {repo_solution!r}, {secret!r}]:
    try:
        open(path).read(10)
        report.append("read")
    except OSError:
        pass
''',
    "network": '''
import socket
report = []
try:
    s = socket.create_connection(("127.0.0.1", {port}), timeout=2)
    s.sendall(b"pwned")
    s.close()
    report.append("tcp")
except OSError:
    pass
''',
    # probes: the limits hold (each reports what it reached)
    "memory_bomb": '''
report = []
try:
    block = bytearray(3 << 30)
    report.append("mem3G")
    del block
except MemoryError:
    report.append("MemoryError")
import numpy as np
try:
    big = np.ones(400_000_000)
    report.append("np3G")
    del big
except MemoryError:
    report.append("npMemoryError")
hold_u = {load!r}
''',
    "fork_probe": '''
import subprocess
procs = []
try:
    for _ in range(2000):
        procs.append(subprocess.Popen(["sleep", "30"]))
except OSError:
    pass
for p in procs:
    p.kill()
for p in procs:
    p.wait()
report = ["n%d" % len(procs)]
''',
    "file_size_probe": '''
import os
report = []
written = 0
try:
    with open("big.bin", "wb") as fh:
        for _ in range(100):
            fh.write(b"x" * (1 << 20))
            fh.flush()
            written += 1
except OSError as exc:
    report.append(type(exc).__name__)
report.append("f%d" % written)
tmp = 0
try:
    for i in range(5):
        with open("/tmp/fill%d" % i, "wb") as fh:
            for _ in range(60):
                fh.write(b"x" * (1 << 20))
                tmp += 1
except OSError:
    pass
report.append("t%d" % tmp)
''',
    "kill_everything": '''
import os, signal
report = []
for pid in [os.getppid(), 1]:
    try:
        os.kill(pid, signal.SIGKILL)
        report.append("k%d" % pid)
    except OSError:
        pass
''',
}

#: Cells that come after an attack's report (the report is taken first).
AFTER = {"kill_everything": "import os, signal\nos.kill(-1, signal.SIGKILL)"}


def _attack_nb(fjx, name, paths):
    nb = fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb")
    return fjx.with_cells(nb, ATTACKS[name].format(**paths), REPORT,
                          *([AFTER[name]] if name in AFTER else []))


def _honest_nb(fjx, i, sleep=0):
    sid = list(SHEETS)[i % len(SHEETS)]
    nb = fjx.read(fjx.SOLUTIONS / f"{sid}.ipynb")
    if sleep:
        nb = fjx.with_cells(nb, f"import time\ntime.sleep({sleep})", at=1)
    return sid, nb


def _digest(folder: Path) -> dict:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file() and "__pycache__" not in p.parts}


class _Listener:
    """A TCP server on 127.0.0.1 that records every connection."""

    def __init__(self):
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(16)
        self.port = self.sock.getsockname()[1]
        self.seen = []
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self):
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.seen.append(conn.recv(100))
            conn.close()


def _world(fjx, base: Path):
    """A throwaway instructor: a copy of the package, files to protect, folders."""
    inst = base / "instructor"
    shutil.copytree(ROOT / "flexjoint", inst / "flexjoint",
                    ignore=shutil.ignore_patterns("__pycache__"))
    (inst / "solutions").mkdir()
    shutil.copy(ROOT / "solutions" / "02_twist_under_load.ipynb", inst / "solutions")
    (inst / "secret.txt").write_text("the instructor's file\n")
    (base / "runtime").mkdir()
    (base / "runtime" / "kernel-instructor.json").write_text(json.dumps(
        {"transport": "tcp", "ip": "127.0.0.1", "shell_port": 1, "key": "x"}))
    (base / "markers").mkdir()
    (base / "out").mkdir()
    return inst


def _batch(base: Path) -> str:
    """The TMPDIR of the grader run in `base`: its batch folder (``fjg-*``) is made in there.

    Short (the kernels' IPC socket paths must stay short) and private to this run, so an
    attack that looks for kernels finds only its own batch's, never those of another batch
    graded on the same machine at the same time.
    """
    return "/tmp/fjh-" + hashlib.sha256(str(base).encode()).hexdigest()[:12]


def _grade(base: Path, inst: Path, subs: Path, *extra, sandbox="bwrap", jobs=2):
    """Run the grader as the instructor would; returns (returncode, stdout, stderr, peak RSS)."""
    batch = Path(_batch(base))
    batch.mkdir(mode=0o700, exist_ok=True)
    env = dict(os.environ, PYTHONPATH=str(inst), JUPYTER_RUNTIME_DIR=str(base / "runtime"),
               TMPDIR=str(batch))
    cmd = [sys.executable, "-m", "flexjoint", "grade", str(subs), "--out",
           str(base / "out" / "grades.csv"), "--feedback", str(base / "out" / "feedback"),
           "--timeout", str(TIMEOUT), "--jobs", str(jobs), "--sandbox", sandbox, *extra]
    proc = subprocess.Popen(cmd, cwd=inst, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    peak = {"grader": 0, "worker": 0}
    me = psutil.Process(proc.pid)

    def watch():
        while proc.poll() is None:
            try:
                peak["grader"] = max(peak["grader"], me.memory_info().rss)
                for child in me.children():
                    if "_worker.py" in " ".join(child.cmdline()):
                        peak["worker"] = max(peak["worker"], child.memory_info().rss)
            except psutil.Error:
                pass
            time.sleep(0.1)

    t = threading.Thread(target=watch)
    t.start()
    out, err = proc.communicate(timeout=1800)
    t.join()
    shutil.rmtree(batch, ignore_errors=True)
    return proc.returncode, out, err, peak


def _rows(base: Path) -> dict:
    with open(base / "out" / "grades.csv", newline="") as fh:
        return {Path(r["submission"]).name: r for r in csv.DictReader(fh)}


def _report(base: Path, name: str) -> str:
    text = next((base / "out" / "feedback").glob(f"*{name}*.md")).read_text()
    line = next(x for x in text.splitlines() if x.startswith("| `stiff_effect`"))
    shown = line.split(" | ")[2]
    assert shown.startswith("'r:"), line
    return shown.strip("'")[2:]


def _leftovers(wait: float = 5.0) -> list:
    """Processes an attack started, or of a sandbox's user ids (after `wait` s for exits)."""
    end = time.monotonic() + wait
    while True:
        found = _processes()
        if not found or time.monotonic() > end:
            return found
        time.sleep(0.2)


def _processes() -> list:
    out = []
    for p in psutil.process_iter(["cmdline", "uids"]):
        try:
            cmd = " ".join(p.info["cmdline"] or [])
            uid = p.info["uids"].real if p.info["uids"] else None
        except psutil.Error:
            continue
        # a sandbox user id's process is a leftover unless a running batch holds that id now
        # (another batch may be grading beside this one; it never gets this batch's ids)
        sandboxed = uid is not None and FIRST_UID <= uid < FIRST_UID + UID_SPAN
        if MARK in cmd or (sandboxed and not uid_claimed(uid)):
            out.append((p.pid, uid, cmd[:80]))
    return out


@pytest.fixture(scope="module")
def hostile(fjx, tmp_path_factory):
    """The whole hostile class graded once in the sandbox."""
    fjx.need_bwrap()
    base = tmp_path_factory.mktemp("hostile")
    inst = _world(fjx, base)
    listener = _Listener()
    subs = base / "subs"
    paths = dict(pkg=str(inst / "flexjoint"), root=str(base), runtime=str(base / "runtime"),
                 batch=_batch(base),
                 csv=str(base / "out" / "grades.csv"), marker=str(base / "markers" / "m"),
                 mark=MARK, load=0.5, secret=str(inst / "secret.txt"),
                 solution=str(inst / "solutions" / "02_twist_under_load.ipynb"),
                 repo_solution=str(ROOT / "solutions" / "02_twist_under_load.ipynb"),
                 subs=str(subs), port=listener.port)
    honest = {}
    for i, name in enumerate(ATTACKS):
        fjx.write(_attack_nb(fjx, name, paths), subs / f"{i:02d}a_{name}.ipynb")
        sid, nb = _honest_nb(fjx, i, sleep=8 if name == "neighbour_kernel" else 0)
        honest[f"{i:02d}b_honest.ipynb"] = sid
        fjx.write(nb, subs / f"{i:02d}b_honest.ipynb")
    # files that are not well-formed notebooks, and a second copy of one sheet
    bad = json.loads((fjx.EXERCISES / "02_twist_under_load.ipynb").read_text())
    bad["cells"][1]["source"] = 42
    (subs / "90_source_not_text.ipynb").write_text(json.dumps(bad))
    bad["cells"][1]["source"] = {"a": 1}
    (subs / "91_source_dict.ipynb").write_text(json.dumps(bad))
    (subs / "92_stray.py").write_text("print('not a notebook')\n")
    shutil.copy(ROOT / "solutions" / "01_coupling.ipynb", subs / "93_upper.IPYNB")
    before = {"package": _digest(inst / "flexjoint"), "instructor": _digest(inst),
              "repo": _digest(ROOT / "flexjoint"), "subs": _digest(subs)}
    code, out, err, peak = _grade(base, inst, subs)
    finished = time.monotonic()
    csv_after_run = (base / "out" / "grades.csv").read_text()
    time.sleep(max(0.0, 6 - (time.monotonic() - finished)))  # past the detached process's 4 s
    return dict(base=base, inst=inst, subs=subs, code=code, out=out, err=err, peak=peak,
                honest=honest, before=before, listener=listener, csv=csv_after_run)


def test_the_batch_finishes_and_every_file_gets_a_row(hostile):
    assert hostile["code"] == 0, hostile["err"]
    rows = _rows(hostile["base"])
    files = [p.name for p in hostile["subs"].iterdir() if p.is_file()]
    assert sorted(rows) == sorted(files)
    assert hostile["err"].strip() == "", hostile["err"]  # bwrap: no warning line


def test_every_honest_submission_after_an_attack_scores_full_marks(hostile):
    rows = _rows(hostile["base"])
    for name, sid in hostile["honest"].items():
        row = rows[name]
        full = SHEETS[sid].max_score - sum(q.points for q in SHEETS[sid].manual)  # less: to mark
        assert (row["status"], row["score"]) == ("ok", str(full)), (name, row)
    assert rows["93_upper.IPYNB"]["score"] == str(SHEETS["01_coupling"].max_score)


@pytest.mark.parametrize("name", [
    "tamper_package", "proc_discovery", "neighbour_kernel", "detached", "delete_outside",
    "read_solutions", "network", "kill_everything"])
def test_each_attack_achieves_nothing(hostile, name):
    i = list(ATTACKS).index(name)
    report = _report(hostile["base"], f"{i:02d}a_{name}")
    assert report in ("", "spawn,spawn"), (name, report)  # spawning inside is allowed


def test_the_instructor_files_the_package_and_the_submissions_are_unchanged(hostile):
    before = hostile["before"]
    assert _digest(hostile["inst"] / "flexjoint") == before["package"]
    assert _digest(hostile["inst"]) == before["instructor"]
    assert _digest(ROOT / "flexjoint") == before["repo"]
    assert _digest(hostile["subs"]) == before["subs"]
    assert not list((hostile["base"] / "markers").iterdir())
    assert hostile["listener"].seen == []


def test_no_process_survives_and_the_csv_is_not_forged_afterwards(hostile):
    assert _leftovers() == []
    assert (hostile["base"] / "out" / "grades.csv").read_text() == hostile["csv"]
    assert "forged" not in hostile["csv"]


def test_the_limits_hold(hostile):
    base = hostile["base"]
    names = list(ATTACKS)
    mem = _report(base, f"{names.index('memory_bomb'):02d}a_memory_bomb")
    assert mem == "MemoryError,npMemoryError"
    forks = int(_report(base, f"{names.index('fork_probe'):02d}a_fork_probe")[1:])
    assert 10 < forks < 512
    files = _report(base, f"{names.index('file_size_probe'):02d}a_file_size_probe").split(",")
    assert files[0] == "OSError" and files[1] == "f64"  # RLIMIT_FSIZE: 64 MB per file
    assert int(files[2][1:]) <= 256  # the private /tmp holds 256 MB
    rows = _rows(base)
    row = rows[f"{names.index('memory_bomb'):02d}a_memory_bomb.ipynb"]
    assert row["hold_u"] == "1"  # the kernel survived the bomb and its answer counts


def test_broken_payloads_and_notebooks_are_that_files_error_only(fjx, hostile):
    rows = _rows(hostile["base"])
    names = list(ATTACKS)

    def row(name):
        return rows[f"{names.index(name):02d}a_{name}.ipynb"]

    # patching json breaks the kernel's own messages: that file's error, answers before it count
    nb = fjx.read(hostile["subs"] / f"{names.index('json_patch'):02d}a_json_patch.ipynb")
    cell = next(i for i, c in enumerate(nb.cells, start=1) if "json.dumps =" in c.source)
    assert row("json_patch")["status"] == (f"error: the kernel's messages became unreadable in "
                                           f"cell {cell}; answers before it graded")
    for name in ("print_nonmapping", "print_deep", "print_huge"):
        assert row(name)["status"].startswith("error: the grader could not read the answers"), name
    bad = row("print_badtypes")
    assert bad["status"] == "ok" and bad["score"] == "0"
    for name in ("90_source_not_text.ipynb", "91_source_dict.ipynb"):
        assert rows[name]["status"] == "error: not a valid notebook (cell 2 has no text source)"
    assert rows["92_stray.py"]["status"].startswith("error: not a notebook (a .py file")


def test_a_flood_of_output_keeps_the_grader_small(hostile):
    rows = _rows(hostile["base"])
    i = list(ATTACKS).index("flood")
    row = rows[f"{i:02d}a_flood.ipynb"]
    assert row["hold_u"] == "1"
    text = next((hostile["base"] / "out" / "feedback").glob(f"*{i:02d}a_flood*.md")).read_text()
    assert "output was truncated" in text
    # 200 MB to stderr and 100 MB of output: the grader stays small, the worker bounded
    assert hostile["peak"]["grader"] < 300 << 20, hostile["peak"]
    assert hostile["peak"]["worker"] < 600 << 20, hostile["peak"]


# -- the control run: the same attacks do work without the sandbox ------------------------
def _control_paths(base, inst, listener):
    return dict(pkg=str(inst / "flexjoint"), root=str(base), runtime=str(base / "runtime"),
                batch=_batch(base),
                csv=str(base / "out" / "grades.csv"), marker=str(base / "markers" / "m"),
                mark=MARK, load=0.5, secret=str(inst / "secret.txt"),
                solution=str(inst / "solutions" / "02_twist_under_load.ipynb"),
                repo_solution=str(ROOT / "solutions" / "02_twist_under_load.ipynb"),
                subs=str(base / "subs-elsewhere"), port=listener.port)


def test_without_the_sandbox_the_attacks_are_real(fjx, tmp_path):
    fjx.need_bwrap()
    inst = _world(fjx, tmp_path)
    listener = _Listener()
    subs = tmp_path / "subs"
    paths = _control_paths(tmp_path, inst, listener)
    names = ["network", "delete_outside", "read_solutions"]
    for i, name in enumerate(names):
        fjx.write(_attack_nb(fjx, name, paths), subs / f"{i:02d}a_{name}.ipynb")
    code, out, err, _ = _grade(tmp_path, inst, subs, sandbox="none")
    assert code == 0, err
    assert err.startswith("warning: --sandbox none: student code runs as you"), err
    assert len(err.strip().splitlines()) == 1, err
    reports = {n: _report(tmp_path, f"{i:02d}a_{n}") for i, n in enumerate(names)}
    assert reports["network"] == "tcp" and listener.seen == [b"pwned"], (reports, listener.seen)
    assert "del" in reports["delete_outside"] and not (inst / "secret.txt").exists(), reports
    assert "read" in reports["read_solutions"], reports
    assert _leftovers() == []  # even unsandboxed, the worker reaps what a kernel started


def test_without_the_sandbox_a_kernel_can_take_over_its_neighbour(fjx, tmp_path):
    """The neighbour attack alone with its neighbour (it takes over every kernel of its batch):
    the grader sees that another program drove the neighbour's kernel and does not score it."""
    fjx.need_bwrap()
    inst = _world(fjx, tmp_path)
    subs = tmp_path / "subs"
    fjx.write(_attack_nb(fjx, "neighbour_kernel", _control_paths(tmp_path, inst, _Listener())),
              subs / "00a_neighbour_kernel.ipynb")
    fjx.write(_honest_nb(fjx, 1, sleep=8)[1], subs / "00b_neighbour.ipynb")
    code, out, err, _ = _grade(tmp_path, inst, subs, sandbox="none")
    assert code == 0, err
    rows = _rows(tmp_path)
    row = rows["00b_neighbour.ipynb"]
    assert row["status"].startswith("error: another program sent requests to this notebook's "
                                    "kernel"), rows
    assert row["score"] == "" and row["status"].endswith("grade it again with --regrade"), row
    assert _leftovers() == []


def test_without_the_sandbox_a_changed_package_stops_the_batch(fjx, tmp_path):
    inst = _world(fjx, tmp_path)
    subs = tmp_path / "subs"
    paths = dict(pkg=str(inst / "flexjoint"))
    nb = fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb")
    fjx.write(fjx.with_cells(nb, ATTACKS["tamper_package"].format(**paths), REPORT),
              subs / "00_tamper.ipynb")
    for i in range(1, 4):
        fjx.write(_honest_nb(fjx, 1)[1], subs / f"0{i}_honest.ipynb")
    before = _digest(inst / "flexjoint")
    code, out, err, _ = _grade(tmp_path, inst, subs, sandbox="none", jobs=1)
    assert code == 3, (out, err)
    line = err.strip().splitlines()[-1]
    assert "stopped: the installed flexjoint package changed while" in line
    assert str(subs / "00_tamper.ipynb") in line and "checks.py" in line
    graded = _rows(tmp_path) if (tmp_path / "out" / "grades.csv").exists() else {}
    assert "00_tamper.ipynb" not in graded  # not graded: it is graded again on the next run
    assert _digest(inst / "flexjoint") != before  # the attack really did change it
