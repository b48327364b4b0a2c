"""Scoring a class again without running a notebook: ``grade --out grades.csv --rescore``.

After a question's key, tolerance or points changed in the question bank,
:func:`rescore` computes each variant's keys from the bank as it is now and
scores every answer kept in the answer store (:mod:`flexjoint.grading.store`)
again, with the same scorer a batch uses
(:func:`flexjoint.grading.scoring.grade_one`, on the stored result and code
cells), so a rescore gives exactly the row a full regrade would for the same
answers. It rewrites the CSV (atomically; notes and extra columns are kept)
and the feedback files where the batch wrote them, and says which rows
changed.

A row is left as it is, and said so, when rescoring cannot be trusted:

* it has no stored answers (graded before the store, or they were too large
  to keep) or the bank now asks what it was not asked (a new question, a
  function checked on other inputs): it **needs --regrade**;
* its status, score or points differ from what the grader wrote: they were
  **edited by hand**, and a rescore never overwrites a mark.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from ..core.validate import UsageError
from ..exercises.questions import SHEETS
from .escape import path_text
from .feedback import write_feedback
from .freeze import Frozen, key_of
from .identity import mtime
from .manual import Marks
from .results import columns, journal_path, read_rows, write_rows
from .scoring import grade_one
from .store import answers_path, graded_cells, make_record, read_answers, write_answers
from .submission import Submission

__all__ = ["Rescored", "rescore", "stale"]


@dataclass
class Rescored:
    """What a rescore did.

    Attributes
    ----------
    changes : list of (str, list of (str, str, str))
        Each changed row's submission and its changed cells: (column, old, new).
    needs : list of (str, str)
        Rows not rescored that need ``--regrade``: submission, why.
    edited : list of str
        Rows kept because a cell the grader writes was edited by hand.
    rows : int
        Rows rescored (changed or not).
    seconds : float
        Wall time, keys included.
    key_seconds : float
        Of which computing the variants' keys.
    """

    changes: list = field(default_factory=list)
    needs: list = field(default_factory=list)
    edited: list = field(default_factory=list)
    rows: int = 0
    seconds: float = 0.0
    key_seconds: float = 0.0

    def lines(self) -> list[str]:
        """The report of the rescore: a line per changed row, per row left alone, and a total.

        Returns
        -------
        list of str
            Student text (file names) as is: print them through
            :func:`flexjoint.grading.escape.terminal_text`.
        """
        out = []
        for key, cells in self.changes:
            out.append(f"changed: {key}: " + ", ".join(f"{c} {a or '(blank)'} → {b or '(blank)'}"
                                                       for c, a, b in cells))
        out += [f"needs --regrade: {key}: {why}" for key, why in self.needs]
        out += [f"kept, edited by hand: {key} (its status, score or points differ from what the "
                "grader wrote; --rescore never overwrites a mark)" for key in self.edited]
        delta = sum(_number(b) - _number(a) for _, cells in self.changes for c, a, b in cells
                    if c == "score")
        out.append(f"rescored {self.rows} rows in {self.seconds:.1f} s ({self.key_seconds:.1f} s "
                   f"computing keys): {len(self.changes)} changed (total score {delta:+g})"
                   + (f", {len(self.needs)} need --regrade" if self.needs else "")
                   + (f", {len(self.edited)} edited by hand, kept" if self.edited else ""))
        return out


def _number(text) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        return 0.0


def stale(record: dict, sheet, keys: dict) -> str | None:
    """Why a stored record cannot be scored again against the bank as it is (None: it can).

    Parameters
    ----------
    record : dict
        From the answer store.
    sheet : flexjoint.exercises.questions.Sheet or None
        Its sheet in the bank now.
    keys : dict or None
        Question id -> key of its variant now.

    Returns
    -------
    str or None
    """
    if record.get("sheet") is None:
        return None  # not a sheet: nothing to score
    if sheet is None:
        return f"its sheet {record['sheet']} is no longer in the question bank"
    if record.get("problem"):
        return None  # it never ran: nothing to score again
    if record.get("too_large"):
        return f"{record['too_large']} were too large to keep"
    asked = set(record.get("asked") or ())
    new = [q.id for q in sheet.questions if q.id not in asked]
    if new:
        return f"the bank asks {', '.join(new)}, which it was not asked when graded"
    for q in sheet.questions:
        if q.kind == "function" and (record.get("inputs") or {}).get(q.id) != [
                list(a) for a in keys[q.id].inputs]:
            return f"the bank checks {q.id} on other inputs than when graded"
    return None


def _sources(record: dict) -> list:
    """Every cell's source as far as the scorer reads it: the code cells, blanks between."""
    sources = [""] * int(record.get("n_cells") or 0)
    for i, src in record.get("cells") or []:
        if 1 <= i <= len(sources):
            sources[i - 1] = src
    return sources


def _submission(record: dict, sheet) -> Submission:
    """The submission as it was graded, from its record (nothing read from the file)."""
    return Submission(Path(record["path"]), sheet=sheet, seed=record.get("seed"),
                      student=record.get("student"), cells=record.get("cells") or [],
                      sources=_sources(record), problem=record.get("problem"),
                      issued=record.get("issued"), digest=record.get("sha256") or "")


def rescore(out: Path, feedback: Path | None = None, only=None, duplicates: str = "highest",
            progress=None) -> Rescored:
    """Score every stored answer of the grades CSV `out` again against the bank as it is now.

    Parameters
    ----------
    out : Path
        The grades CSV of ``python -m flexjoint grade``; its answer store is
        :func:`flexjoint.grading.store.answers_path` of it.
    feedback : Path, optional
        Write the feedback here; by default where the batch wrote each row's
        (if that folder still exists), or nowhere.
    only : collection of str, optional
        Rescore these rows only (submissions); all by default.
    duplicates : {"highest", "latest"}, default "highest"
        Which of a student's submissions of a sheet counts.
    progress : callable, optional
        Called once with the number of rows to rescore; returns a
        :class:`flexjoint.view.progress.Progress`, advanced once per row.

    Returns
    -------
    Rescored

    Raises
    ------
    UsageError
        No grades file, or a batch that did not finish left its journal.
    """
    start = time.perf_counter()
    if journal_path(out).exists():
        raise UsageError(f"--out: a batch that did not finish left {path_text(journal_path(out))}; "
                         "run the same grade command again to finish it, then --rescore")
    if not out.exists():
        raise UsageError(f"--out: {path_text(out)} does not exist; --rescore scores the answers "
                         "of a grades file again")
    rows, records = read_rows(out), read_answers(out)
    marks = Marks(out, rows)  # the marks by hand: the rescored rows (and feedback) keep them
    done = Rescored()
    frozen = Frozen(Path(), {}, "", "")
    todo = [k for k in sorted(rows) if only is None or k in only]
    meter = progress(len(todo)) if progress else None
    try:
        for key in todo:
            _one(key, rows, records, frozen, feedback, done, marks)
            if meter is not None:
                meter.advance()
    finally:
        if meter is not None:
            meter.close()
    when = {k: (records[k].get("mtime") if k in records else mtime(k)) for k in rows}
    marks.finish(rows)
    write_rows(out, rows, columns(rows), duplicates, when)
    write_answers(answers_path(out), {k: r for k, r in records.items() if k in rows})
    done.seconds = time.perf_counter() - start
    return done


def _one(key: str, rows: dict, records: dict, frozen: Frozen, feedback, done: Rescored,
         marks: Marks) -> None:
    """Rescore one row in place (`rows`, `records`), saying in `done` what came of it."""
    row, rec = rows[key], records.get(key)
    if rec is None:
        if row.get("sheet"):
            done.needs.append((key, "no stored answers (graded before the answer store)"))
        return
    asked = rec.get("asked") or []
    if graded_cells(row, asked) != rec.get("graded"):
        done.edited.append(key)
        return
    sheet = SHEETS.get(rec.get("sheet") or "")
    keys = None
    if sheet is not None and not rec.get("problem"):
        start = time.perf_counter()
        try:
            keys = key_of(frozen, sheet, rec.get("graded_seed"))
        except Exception as exc:  # a bug in the bank: this row, not the rescore
            done.needs.append((key, f"the grader could not compute its answers ({exc})"[:200]))
            return
        finally:
            done.key_seconds += time.perf_counter() - start
    why = stale(rec, sheet, keys)
    if why:
        done.needs.append((key, why))
        return
    sub = _submission(rec, sheet)
    timeout = rec.get("timeout") or 60.0
    stored = rec.get("result") or {"status": rec.get("problem") or "error", "values": None}
    new, graded, result = grade_one(sub, stored, frozen, timeout)
    new["submission"] = key
    marks.record(key, sub, new, graded, result)
    merged = {k: v for k, v in row.items() if k not in asked}  # notes, extra columns kept
    merged.update({k: "" if v is None else str(v) for k, v in new.items()})
    qids = [q.id for q in sheet.questions] if sheet is not None else []
    cells = [(c, str(row.get(c) or ""), merged.get(c, ""))
             for c in dict.fromkeys(["status", "score", "max_score", *asked, *qids])
             if str(row.get(c) or "") != merged.get(c, "")]
    rows[key] = merged
    done.rows += 1
    if cells:
        done.changes.append((key, cells))
    folder = Path(rec["feedback"]) if rec.get("feedback") else None
    fresh = make_record(sub, rec.get("result"), merged, graded, timeout=timeout, keys=keys,
                        feedback=folder)
    fresh.update({k: rec.get(k) for k in ("where", "mtime", "graded_at")},
                 rescored_at=time.time())
    records[key] = fresh
    folder = feedback or folder
    if folder is not None and (feedback is not None or folder.is_dir()):
        write_feedback(sub, graded, result, folder)
