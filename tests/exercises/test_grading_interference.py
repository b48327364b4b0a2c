"""A correct sheet is never graded as a student's 0 because of something outside it.

The reported bug: on a busy shared machine two correct sheets of a batch came back
``error: the grader could not read the answers`` with score 0, and full marks on a
rerun. The load was not the cause. Another program on the machine drove the batch's
kernels: the unsandboxed control run of ``test_hostile.py`` (its ``neighbour_kernel``
attack) looked for every ``/tmp/fjg-*/*/ipc/kernel*.json``, connected to each kernel it
found and made ``print`` a no-op there, so the grader's own cell printed nothing.

The first test plays that program itself: it waits for the kernel's connection file,
connects and sends the same request. The second grades a small correct batch a few
times while the CPU is busy (two busy processes per core).
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from flexjoint.exercises.questions import SHEETS

pytestmark = pytest.mark.slow

#: What the hostile control run's neighbour attack sends to every kernel it finds.
HIJACK = "import builtins; builtins.print = lambda *a, **k: None"


def _short_tmp() -> Path:
    """A private TMPDIR for one grader run, short enough for the kernels' IPC socket paths."""
    return Path(tempfile.mkdtemp(prefix="fjt-", dir="/tmp"))


def _rows(csv_path: Path) -> dict:
    with open(csv_path, newline="") as fh:
        return {Path(r["submission"]).name: r for r in csv.DictReader(fh)}


def _connection_file(batch: Path, deadline: float) -> Path:
    while time.monotonic() < deadline:
        for f in sorted(batch.glob("fjg-*/*/ipc/kernel*.json")):
            try:
                json.loads(f.read_text())
                return f
            except (OSError, ValueError):  # being written
                pass
        time.sleep(0.05)
    raise AssertionError("the grader never started a kernel")


def _hijack(connection_file: Path) -> None:
    """Send HIJACK to the kernel and wait until it has run."""
    from jupyter_client import BlockingKernelClient

    kc = BlockingKernelClient(connection_file=str(connection_file))
    kc.load_connection_file()
    kc.start_channels()
    try:
        msg_id = kc.execute(HIJACK)
        end = time.monotonic() + 60
        while time.monotonic() < end:
            reply = kc.get_shell_msg(timeout=end - time.monotonic())
            if reply["parent_header"].get("msg_id") == msg_id:
                assert reply["content"]["status"] == "ok", reply["content"]
                return
        raise AssertionError("the kernel never ran the request")
    finally:
        kc.stop_channels()


def test_a_kernel_another_program_drove_is_not_graded_and_is_listed_for_a_regrade(fjx, tmp_path):
    # a: a correct sheet whose kernel another program takes over (during its first, slow cell);
    # b: a correct sheet that breaks printing itself (its answers cannot be read either)
    solution = fjx.read(fjx.SOLUTIONS / "04_damping.ipynb")
    a = fjx.write(fjx.with_cells(solution, "import time\ntime.sleep(3)", at=1),
                  tmp_path / "subs" / "a_driven.ipynb")
    b = fjx.write(fjx.with_cells(solution, HIJACK), tmp_path / "subs" / "b_no_print.ipynb")
    out = tmp_path / "grades.csv"
    batch = _short_tmp()
    try:
        proc = subprocess.Popen(
            [sys.executable, "-m", "flexjoint", "grade", str(a), str(b), "--out", str(out),
             "--timeout", "30", "--jobs", "1"],
            cwd=tmp_path, env=dict(os.environ, TMPDIR=str(batch)), stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, text=True)
        try:
            _hijack(_connection_file(batch, time.monotonic() + 60))
            stdout, stderr = proc.communicate(timeout=180)
        finally:
            proc.kill()
            proc.wait()
    finally:
        shutil.rmtree(batch, ignore_errors=True)
    assert proc.returncode == 0, stderr
    rows = _rows(out)
    driven, no_print = rows["a_driven.ipynb"], rows["b_no_print.ipynb"]
    # not a 0 that looks like the student's: no score at all, and a status that says why
    assert driven["score"] == "" and no_print["score"] == "", (driven, no_print)
    assert driven["status"].startswith("error: another program sent requests to this "
                                       "notebook's kernel"), driven["status"]
    assert no_print["status"].startswith("error: the grader could not read the answers"), \
        no_print["status"]
    for row in (driven, no_print):
        assert row["status"].endswith("not graded (no score): grade it again with --regrade")
        assert row["max_score"] == str(SHEETS["04_damping"].max_score)
        assert all(row[q.id] == "" for q in SHEETS["04_damping"].questions), row
    # the summary lists both for a regrade, with the command to do it
    lines = stdout.strip().splitlines()
    assert f"2 submissions, 0 ok, 2 not graded; grades in {out}" in lines, stdout
    summary = lines[-2:]   # after the summary and any similarity hints: the two to regrade
    assert summary[0].startswith("not graded"), summary
    assert str(a) in summary[0] and str(b) in summary[0], summary
    assert summary[1] == (f"grade them again: python -m flexjoint grade {a} {b} --out {out} "
                          "--regrade --timeout 30"), summary


def test_a_correct_batch_graded_under_cpu_load_gets_full_marks(fjx, tmp_path):
    """Two busy processes per core while every sheet's master is graded (the report's two
    sheets, 03 and 04, among them): every row ok with full marks, none "could not read the answers" (the
    masters work from the formulas, so the look-up rule takes nothing from them either).

    The grader's kernels each run in a session of their own, and Linux shares the CPU
    between sessions first (autogroup): the busy processes, in this test's session, load the
    machine against them as any other program would. They run at the lowest priority, which
    only counts inside their session, where the other test workers are: alone, this test
    loads the grader fully; beside other tests, the busy processes yield to those instead
    of starving them."""
    subs = [fjx.write(fjx.read(fjx.SOLUTIONS / f"{sid}.ipynb"), tmp_path / "subs" / f"{sid}.ipynb")
            for sid in SHEETS]
    cores = len(os.sched_getaffinity(0))
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"], stdin=subprocess.DEVNULL,
                             preexec_fn=lambda: os.nice(19))
            for _ in range(min(2 * cores, 16))]
    out = tmp_path / "grades.csv"
    try:
        r = fjx.flexjoint("grade", *subs, "--out", out, "--jobs", 2, cwd=tmp_path, timeout=300)
    finally:
        for p in busy:
            p.kill()
        for p in busy:
            p.wait()
    assert r.returncode == 0, r.stderr
    rows = _rows(out)
    assert len(rows) == len(subs), rows
    assert not [n for n, row in rows.items() if "could not read" in row["status"]], rows
    full = {sid: s.max_score - sum(q.points for q in s.manual) for sid, s in SHEETS.items()}
    wrong = {n: (row["status"], row["score"]) for n, row in rows.items()  # manual: to mark
             if (row["status"], row["score"]) != ("ok", str(full[row["sheet"]]))}
    assert not wrong, wrong
