"""Grading without kernels, for tests of the batch's bookkeeping (identity, duplicates, reports).

:func:`install` replaces the batch's runner by one that *reads* each notebook
instead of running it: a top-level assignment of a literal (``hold_u = 0.5``,
``stiff_effect = "both halve"``, ``hold_u = ...``) is that answer; a function
whose docstring is :data:`RIGHT` returns the bank's own outputs, any other (the
sheet's placeholder) ``...``; everything is encoded as the kernel encodes it
(``_encode.encode``). Scoring, the CSV, the journal, the answer store, the
feedback and the duplicates notes are the real ones; only the kernel is left
out (its behaviour is tested in ``test_grading.py``), so each test grades a
class in well under a second.
"""

from __future__ import annotations

import ast
import copy
from pathlib import Path

import nbformat

from flexjoint.exercises._encode import encode
from flexjoint.exercises.questions import SHEETS
from flexjoint.grading import batch
from flexjoint.grading.submission import graded_seed

EXERCISES = Path(__file__).resolve().parents[2] / "exercises"
#: The docstring of a function that :class:`Runner` answers with the bank's own outputs (any
#: other function returns ``...`` on every call, as the sheet's placeholder does).
RIGHT = "fakegrade: the bank's own outputs"


class _Box:
    """Stands for the sandbox: nothing to isolate, nothing to check after a job."""
    mode, warning = "bwrap", None

    def release(self):
        pass


class Runner:
    """The batch's runner, reading answers from the notebook's literals; ``ran`` lists the files."""

    ran: list = []

    def __init__(self, frozen, *args):
        self.frozen = frozen

    def job(self, sub, slot):
        Runner.ran.append(sub.path)
        keys = self.frozen.keys[(sub.sheet.id, graded_seed(sub))]
        functions = {q.id for q in sub.sheet.questions if q.kind == "function"}
        values, calls = {}, {}
        for _, source in sub.cells:
            try:
                tree = ast.parse(source)
            except SyntaxError:
                continue
            for node in tree.body:
                if isinstance(node, ast.FunctionDef) and node.name in functions:
                    values[node.name] = {"t": "function", "name": node.name}
                    right = ast.get_docstring(node) == RIGHT
                    calls[node.name] = [{"ok": encode(e if right else ...)}
                                        for e in keys[node.name].expected]
                elif (isinstance(node, ast.Assign) and len(node.targets) == 1
                      and isinstance(node.targets[0], ast.Name)):
                    try:
                        values[node.targets[0].id] = encode(ast.literal_eval(node.value))
                    except ValueError:
                        continue
        return {"status": "ok", "values": values, "calls": calls, "cell_errors": [],
                "deaths": [], "output_bytes": 0}

    def stop(self):
        pass

    def close(self):
        pass


def install(monkeypatch):
    """Grade with :class:`Runner` until the test ends; returns the list of files it ran."""
    Runner.ran = []
    monkeypatch.setattr(batch, "Runner", Runner)
    monkeypatch.setattr(batch.sandbox, "resolve", lambda *a, **k: _Box())
    return Runner.ran


def answered(sid: str, answers: dict | None = None, student: str | None = None, seed: int = 0):
    """Sheet `sid`'s blank notebook with a last cell giving `answers` (question id -> literal).

    By default every question is answered right (the bank's expected value for `seed`; a
    function question with a ``def``); a value of ``...`` leaves it unanswered.
    """
    sheet = SHEETS[sid]
    params = sheet.params(seed)
    nb = nbformat.read(EXERCISES / f"{sid}.ipynb", as_version=4)
    nb = copy.deepcopy(nb)
    if student is not None:
        nb.metadata["flexjoint"]["student"] = student
    nb.metadata["flexjoint"]["seed"] = seed
    lines = []
    for q in sheet.questions:
        value = (answers or {}).get(q.id, "right")
        if value is ...:
            continue
        if q.kind == "function":
            if value == "right":
                lines.append(f"def {q.signature}:\n    {RIGHT!r}")
        else:
            lines.append(f"{q.id} = {(q.expected(params) if value == 'right' else value)!r}")
    nb.cells.append(nbformat.v4.new_code_cell("\n".join(lines)))
    return nb


def write(nb, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path


#: A choice answer no spreadsheet, terminal or page may run.
HOSTILE = '<img src=x onerror="alert(1)">=cmd|\' /C calc\'!A0'


def report_class(folder: Path, monkeypatch) -> Path:
    """A small class graded (without kernels) for the report: returns its grades CSV.

    Sheet 02: nine students, each with their own variant; three flip the sign of
    ``hold_u``, two give ``hold_twist`` in degrees, one answers ``stiff_effect`` with
    :data:`HOSTILE`, two leave answers out, and ``ada`` hands in twice (the first
    counts). Sheet 03: three students. One row's note says it is similar to another
    (as the similarity hints write it) with hostile text in it.
    """
    import csv as _csv
    import math

    from flexjoint.cli import main
    from flexjoint.exercises.questions import seed_for

    install(monkeypatch)
    sid = "02_twist_under_load"
    sheet = SHEETS[sid]
    names = ["ada", "bo", "cy", "di", "ed", "fay", "gus", "hal", "ivy"]
    for i, name in enumerate(names):
        seed = seed_for(name)
        p = sheet.params(seed)
        answers = {}
        if i in (1, 4, 7):
            answers["hold_u"] = -sheet.question("hold_u").expected(p)
        if i in (2, 5):
            answers["hold_twist"] = math.degrees(sheet.question("hold_twist").expected(p))
        if i == 3:
            answers["stiff_effect"] = HOSTILE
        if i in (6, 8):
            answers.update(balanced_peak=..., imposed_twist=..., hold=...)
        if i == 8:
            answers["hold_energy"] = 2 * sheet.question("hold_energy").expected(p)
        write(answered(sid, answers, student=name, seed=seed),
              folder / "in" / name / f"{sid}.ipynb")
    write(answered(sid, {"hold_u": ..., "hold_twist": ...}, student="ada", seed=seed_for("ada")),
          folder / "in" / "ada" / "again.ipynb")
    for i, name in enumerate(names[:3]):
        write(answered("03_modal", {"omega_n": 0.0} if i else {}, student=name,
                       seed=seed_for(name)), folder / "in" / name / "03_modal.ipynb")
    out = folder / "grades.csv"
    assert main(["grade", str(folder / "in"), "--out", str(out)]) == 0
    with open(out, newline="", encoding="utf-8") as fh:
        rows = list(_csv.DictReader(fh))
    bo = str(folder / "in" / "bo" / f"{sid}.ipynb")
    for r in rows:
        if r["submission"] == str(folder / "in" / "ed" / f"{sid}.ipynb"):
            r["note"] = f"similar to {bo}: identical code in cells 4, 7 <script>alert(2)</script>"
    with open(out, "w", newline="", encoding="utf-8") as fh:
        w = _csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return out
