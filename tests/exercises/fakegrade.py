"""Grading without kernels, for tests of the batch's bookkeeping (identity, duplicates, reports).

:func:`install` replaces the batch's runner by one that *reads* each notebook
instead of running it: a top-level assignment of a literal (``hold_u = 0.5``,
``stiff_effect = "both halve"``, ``hold_u = ...``) is that answer, a ``def`` of a
function question answers it with the bank's own outputs, and everything the
kernel would send is encoded as the kernel does (``_encode.encode``). Scoring,
the CSV, the journal, the answer store, the feedback and the duplicates notes
are the real ones; only the kernel is left out (its behaviour is tested in
``test_grading.py``), so each test grades a class in well under a second.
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
                    calls[node.name] = [{"ok": encode(e)} for e in keys[node.name].expected]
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
                lines.append(f"def {q.signature}:\n    pass")
        else:
            lines.append(f"{q.id} = {(q.expected(params) if value == 'right' else value)!r}")
    nb.cells.append(nbformat.v4.new_code_cell("\n".join(lines)))
    return nb


def write(nb, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path
