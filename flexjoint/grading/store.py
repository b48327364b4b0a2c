"""The answer store: what each graded submission answered, kept beside the grades CSV.

``grade --out grades.csv`` keeps ``grades.answers.jsonl`` next to the CSV
(:func:`answers_path`): one JSON line per submission with what the grader read
from it and what it made of it --

* ``result``: the worker's validated result (:func:`flexjoint.grading.scoring.clean`)
  -- each answer as its kernel encoded it, a function question's outputs on the
  grader's inputs (``inputs``: those inputs), the cells that raised, where the
  run stopped, how the kernel ended -- and ``timeout``, the ``--timeout`` it ran
  under;
* ``cells``: its code cells (the look-up audit and the "never ran" messages read
  them) and ``n_cells``;
* its variant (``sheet``, ``seed``, ``issued``, ``student``) or the ``problem`` that
  kept it from running;
* its identity: ``where`` (:func:`flexjoint.grading.identity.where`), ``sha256`` of
  the bytes graded, ``mtime``, and ``path``, the name it was graded under;
* what it got: ``graded`` (the row's status, score and points, as the CSV holds
  them: a different cell there is an edit by hand) and ``verdicts`` (per
  question the state, points, the value as quoted and the hint that fired),
  which ``report`` counts; and ``feedback``, the folder its feedback went to.

``grade --rescore`` (:mod:`flexjoint.grading.rescore`) scores the records again
against the current question bank without running a notebook.

Like the grades journal, a line is appended and flushed as each submission
finishes, so a killed batch loses none (a cut last line is skipped); when a
batch ends, the file is written again, atomically, with each row's last record
(:meth:`AnswerStore.finish`). Every record is bounded: answers are kept as the
grader reads them (:func:`canonical`: at most what
:func:`flexjoint.exercises.answers.decode` looks at -- for a question marked by hand,
:func:`~flexjoint.exercises.answers.decode_manual`: its text, its figure's PNG), and a
record longer than
:data:`MAX_RECORD` keeps no code, or, if still too long, no answers -- its row
then needs ``--regrade`` to be scored again.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

from ..exercises import answers
from ..exercises._encode import MAX_ITEMS
from ..exercises.checks import points_text
from ..exercises.questions import SHEETS
from .identity import mtime, where
from .results import JsonLines
from .scoring import clean
from .submission import graded_seed

__all__ = ["VERSION", "MAX_RECORD", "MAX_TEXT", "answers_path", "canonical", "make_record",
           "graded_cells", "read_answers", "write_answers", "AnswerStore"]

#: Version of a record's layout (``"v"``); records of another version are not read.
VERSION = 1
#: Most characters of one record's JSON line (4 MiB).
MAX_RECORD = 4 << 20
#: Most characters kept of a verdict's message and quoted value.
MAX_TEXT = 300


def answers_path(out: Path) -> Path:
    """The answer store of the grades CSV `out`: ``grades.csv`` -> ``grades.answers.jsonl``.

    Parameters
    ----------
    out : Path

    Returns
    -------
    Path
        ``NAME.answers.jsonl`` for ``NAME.csv``; for any other name (``grades.tsv``,
        ``grades``) the whole name and ``.answers.jsonl``, so two grades files never
        share a store.

    Examples
    --------
    >>> answers_path(Path("term/grades.csv")).as_posix()
    'term/grades.answers.jsonl'
    >>> answers_path(Path("grades.tsv")).name
    'grades.tsv.answers.jsonl'
    """
    stem = out.name[:-4] if out.name.lower().endswith(".csv") else out.name
    return out.with_name(stem + ".answers.jsonl")


def _float(x: float):
    """A float as the encoding carries it: finite, or ``"nan"``, ``"inf"``, ``"-inf"``."""
    if x != x:
        return "nan"
    if x in (float("inf"), float("-inf")):
        return "inf" if x > 0 else "-inf"
    return x


def _encoded(v) -> dict:
    """The encoding of a value :func:`flexjoint.exercises.answers.decode` returned."""
    if v is answers.MISSING:
        return {"t": "missing"}
    if v is None:
        return {"t": "none"}
    if v is Ellipsis:
        return {"t": "ellipsis"}
    if isinstance(v, bool):
        return {"t": "bool", "v": v}
    if isinstance(v, float):
        return {"t": "num", "v": _float(v)}
    if isinstance(v, complex):
        return {"t": "complex", "re": _float(v.real), "im": _float(v.imag)}
    if isinstance(v, answers.Text):  # an answer marked by hand: its full length kept too
        return {"t": "str", "v": str(v), "n": v.length}
    if isinstance(v, str):
        return {"t": "str", "v": v}
    if isinstance(v, answers.Figure):
        return {"t": "figure", "png": v.png}
    if isinstance(v, list):
        return {"t": "list", "v": [_encoded(x) for x in v]}
    if isinstance(v, answers.Function):
        return {"t": "function", "name": v.__name__}
    return {"t": "other", "type": v.type, "repr": v.repr}  # an Opaque


def canonical(e, manual: str = "") -> dict:
    """An encoded answer as the grader reads it: bounded, and read back as the same value.

    Parameters
    ----------
    e : object
        An answer as a kernel sent it (parsed JSON, not trusted).
    manual : {"", "text", "figure"}
        The form of a question marked by hand, read as
        :func:`~flexjoint.exercises.answers.decode_manual` reads it.

    Returns
    -------
    dict
        The encoding of ``answers.decode(e)``: ``decode`` of it equals ``decode(e)``,
        and it holds no more than ``decode`` looks at (its item budget, depth and
        text length).

    Examples
    --------
    >>> canonical({"t": "str", "v": "x" * 500, "n": 500})["v"] == "x" * 200
    True
    >>> canonical({"t": "num", "v": 0.5, "junk": [1] * 9})
    {'t': 'num', 'v': 0.5}
    >>> len(canonical({"t": "str", "v": "x" * 500, "n": 900}, "text")["v"])
    500
    """
    return _encoded(answers.decode_manual(e, manual) if manual else answers.decode(e))


def _outputs(raw):
    """A function question's call payload, bounded, read back by the scorer as before."""
    if raw == "timeout" or not isinstance(raw, list):
        return raw if raw == "timeout" else None
    out = []
    for r in raw[:MAX_ITEMS + 1]:
        if isinstance(r, dict) and isinstance(r.get("raised"), str):
            out.append({"raised": r["raised"][:200]})
        elif isinstance(r, dict) and "ok" in r:
            out.append({"ok": canonical(r["ok"])})
        else:
            out.append({})
    return out if len(raw) <= MAX_ITEMS else None


def _result(raw, sheet) -> dict:
    """The worker's result as the store keeps it: validated, each answer canonical."""
    try:
        result = clean(raw)
    except ValueError as exc:
        return {"status": f"error: {exc}", "values": None}
    forms = {q.id: q.manual for q in sheet.questions} if sheet is not None else {}
    if isinstance(result.get("values"), dict):
        result["values"] = {q: canonical(result["values"][q], form) for q, form in forms.items()
                            if q in result["values"]}
    calls = result.get("calls") or {}
    result["calls"] = {q.id: _outputs(calls[q.id]) for q in (sheet.questions if sheet else ())
                       if q.kind == "function" and q.id in calls}
    return result


def graded_cells(row: dict, qids) -> dict:
    """The cells of a CSV row the grader writes (status, scores, points), as the CSV reads back.

    Parameters
    ----------
    row : dict
        A row of the grades CSV.
    qids : iterable of str
        Its sheet's question ids.

    Returns
    -------
    dict of str to str
        A question marked by hand is left out, and the score is without its points:
        its mark is the instructor's (``python -m flexjoint manual``), not the grader's.
    """
    sheet = SHEETS.get(str(row.get("sheet") or ""))
    hand = [q.id for q in sheet.manual] if sheet is not None else []
    names = ["status", "score", "max_score", *(q for q in qids if q not in hand)]
    out = {k: "" if row.get(k) is None else str(row.get(k)) for k in names}
    marked = [str(row.get(q) or "").strip() for q in hand]
    if any(marked):
        try:
            out["score"] = points_text(float(out["score"]) - sum(float(x) for x in marked if x))
        except ValueError:
            pass  # not a number: compared as it is
    return out


def _verdicts(graded: dict, keys) -> dict:
    """Each question's verdict as the store keeps it, with the hint that fired (if any)."""
    out = {}
    for qid, v in (graded.get("verdicts") or {}).items():
        hint = None
        if v.state in ("wrong", "partial") and keys and qid in keys:
            hint = next((text for _, text in keys[qid].hints if text and text in v.message), None)
        out[qid] = {"state": v.state, "points": v.points, "max": v.max_points,
                    "shown": v.shown[:MAX_TEXT], "message": v.message[:MAX_TEXT],
                    "hint": hint[:MAX_TEXT] if hint else None}
    return out


def make_record(sub, raw, row: dict, graded: dict, *, timeout: float, keys=None,
                feedback: Path | None = None, source: Path | None = None) -> dict:
    """The answer store's record of one graded submission (bounded by :data:`MAX_RECORD`).

    Parameters
    ----------
    sub : flexjoint.grading.submission.Submission
        As it was graded (``path``: the name its row has).
    raw : object
        What its worker returned (the scorer validates it again here), or None
        when it did not run.
    row : dict
        Its CSV row.
    graded : dict
        Its scores (:func:`flexjoint.grading.scoring.grade_one`), with the verdicts.
    timeout : float
        ``--timeout``, s.
    keys : dict, optional
        Question id -> :class:`flexjoint.exercises.checks.Key` of its variant
        (names the hint that fired).
    feedback : Path, optional
        The ``--feedback`` folder.
    source : Path, optional
        The file read (default ``sub.path``): its :func:`~flexjoint.grading.identity.where`
        and modification time.

    Returns
    -------
    dict
    """
    sheet = sub.sheet
    source = sub.path if source is None else source
    qids = [q.id for q in sheet.questions] if sheet is not None else []
    rec = {
        "v": VERSION, "submission": row["submission"], "path": os.fspath(sub.path),
        "where": where(source), "sha256": sub.digest, "mtime": mtime(source),
        "graded_at": time.time(),
        "sheet": sheet.id if sheet is not None else None, "seed": sub.seed,
        "issued": sub.issued, "graded_seed": graded_seed(sub), "student": sub.student,
        "problem": sub.problem, "timeout": timeout,
        "feedback": os.fspath(feedback.resolve()) if feedback is not None else None,
        "asked": qids,
        "inputs": {q.id: [list(a) for a in keys[q.id].inputs] for q in sheet.questions
                   if q.kind == "function" and keys and q.id in keys} if sheet else {},
        "n_cells": len(sub.sources), "cells": sub.cells,
        "result": None if sub.problem or raw is None else _result(raw, sheet),
        "graded": graded_cells(row, qids), "verdicts": _verdicts(graded, keys),
    }
    if len(JsonLines.line(rec)) > MAX_RECORD:
        rec.update(cells=None, too_large="its code cells")
        if len(JsonLines.line(rec)) > MAX_RECORD:
            rec.update(result=None, verdicts={}, too_large="its answers")
    return rec


def _records(path: Path) -> dict:
    """The records of a store file, the last of each submission winning (a cut line skipped)."""
    return {rec["submission"]: rec for rec in JsonLines.read(path, "the answer store")
            if rec.get("v") == VERSION and isinstance(rec.get("submission"), str)}


def read_answers(out: Path) -> dict:
    """The answer store of the grades CSV `out`: submission -> its last record.

    Parameters
    ----------
    out : Path
        The grades CSV (the store is :func:`answers_path` of it; none: empty).

    Returns
    -------
    dict of str to dict

    Raises
    ------
    UsageError
        The store exists but cannot be read.
    """
    return _records(answers_path(out))


class AnswerStore(JsonLines):
    """The records of a running batch, appended one JSON line each and flushed.

    Parameters
    ----------
    out : Path
        The grades CSV; the store is :func:`answers_path` of it.
    """

    def __init__(self, out: Path):
        super().__init__(answers_path(out))

    def finish(self, rows: dict, write: bool = True) -> None:
        """Write the store again, atomically: the last record of each row in `rows`.

        Parameters
        ----------
        rows : dict of str to dict
            Every row of the CSV (records of other submissions are dropped).
        write : bool, default True
            False when the batch failed before it graded anything: the file is
            then rewritten only if this batch appended records (and removed if
            it is empty).
        """
        self.close()
        if write or self.count:
            write_answers(self.path, {k: r for k, r in _records(self.path).items() if k in rows})
        elif not self.path.stat().st_size:
            self.path.unlink(missing_ok=True)


def write_answers(path: Path, records: dict) -> None:
    """Write a store file atomically: a temporary file in the same folder, then :func:`os.replace`.

    Parameters
    ----------
    path : Path
        The store (:func:`answers_path`).
    records : dict of str to dict
        Submission -> record; written sorted by submission.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    with os.fdopen(fd, "w", encoding="ascii") as fh:
        for key in sorted(records):
            fh.write(JsonLines.line(records[key]))
    os.replace(tmp, path)
