"""The grades CSV: its columns, reading it back on a rerun, and writing it atomically.

While a batch runs, each finished submission's row is appended to a journal
next to the CSV (:class:`Journal`, ``grades.csv.partial``: one JSON line per
row, flushed), so the bookkeeping costs the same per submission for 10 or
10,000 of them; the CSV itself is written once, atomically, when the batch
ends (also when it stops), and the journal is removed. A batch killed before
that leaves the journal: :func:`read_rows` reads it too, so a rerun resumes.

Every cell goes through :func:`flexjoint.grading.escape.csv_cell` (a text a
spreadsheet would evaluate gets a leading ``'``) and is read back through
:func:`~flexjoint.grading.escape.csv_value`, so a rerun finds its rows again.
"""

from __future__ import annotations

import csv
import json
import os
import re
import tempfile
from pathlib import Path

from ..core.validate import UsageError
from ..exercises.questions import SHEETS
from .escape import csv_cell, csv_value

__all__ = ["BASE_COLUMNS", "DUPLICATES", "JsonLines", "Journal", "columns", "counted",
           "journal_path", "mark_duplicates", "not_graded", "read_rows", "write_rows"]


#: The CSV's first columns; one column per question follows. ``student`` is the id in
#: the notebook's metadata, ``seed`` the variant it was graded as, ``note`` flags e.g. a
#: second submission of the same sheet by the same student.
BASE_COLUMNS = ["submission", "sheet", "status", "score", "max_score", "student", "seed", "note"]


def not_graded(row: dict) -> bool:
    """Whether a CSV row is a notebook the grader ran but could not read (blank score).

    Parameters
    ----------
    row : dict
        A row of the grades CSV.

    Returns
    -------
    bool
    """
    score = row.get("score")
    return (str(row.get("status") or "").startswith("error")
            and (score is None or str(score).strip() == "") and bool(row.get("sheet")))


def read_rows(path: Path) -> dict:
    """The rows already in a grades CSV, by submission (empty when there is no file).

    Parameters
    ----------
    path : Path
        The ``--out`` file. The rows a batch killed before it finished
        appended to its journal (:func:`journal_path`) are read too, and win.

    Returns
    -------
    dict of str to dict

    Raises
    ------
    UsageError
        The file exists but cannot be read as a CSV.
    """
    rows = {}
    if path.exists():
        try:
            with open(path, newline="", encoding="utf-8") as fh:
                found = [{k: csv_value(v) if isinstance(v, str) else v for k, v in r.items()}
                         for r in csv.DictReader(fh)]
        except (OSError, UnicodeDecodeError, csv.Error) as exc:
            raise UsageError(f"--out: cannot read the existing grades file {path} "
                             f"({exc})") from None
        rows = {r["submission"]: r for r in found if r.get("submission")}
    rows.update(_journal_rows(journal_path(path)))
    return rows


def journal_path(path: Path) -> Path:
    """The journal of the grades CSV `path`: ``grades.csv`` -> ``grades.csv.partial``.

    Parameters
    ----------
    path : Path

    Returns
    -------
    Path
    """
    return path.with_name(path.name + ".partial")


def _journal_rows(path: Path) -> dict:
    """The rows a batch that did not finish appended (a cut last line is skipped)."""
    return {row["submission"]: {str(k): "" if v is None else str(v) for k, v in row.items()}
            for row in JsonLines.read(path, "the unfinished batch's rows")
            if isinstance(row.get("submission"), str)}


class JsonLines:
    """A file a running batch appends JSON lines to, each flushed before :meth:`add` returns.

    Parameters
    ----------
    path : Path
        The file (its folder is created; an existing file is appended to).
    """

    def __init__(self, path: Path):
        self.path = path
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fh = open(self.path, "a+b")  # noqa: SIM115 (closed by close)
        if self._fh.tell():
            self._fh.seek(-1, os.SEEK_END)
            if self._fh.read(1) != b"\n":
                self._fh.write(b"\n")  # end the line a killed batch cut short: the next is whole
        #: Lines appended by this batch.
        self.count = 0

    def add(self, item: dict) -> None:
        """Append one line, flushed to the operating system before this returns.

        Parameters
        ----------
        item : dict
            Anything :func:`json.dumps` writes without NaN or infinity; written as ASCII.
        """
        self._fh.write(self.line(item).encode("ascii"))
        self._fh.flush()
        self.count += 1

    @staticmethod
    def read(path: Path, what: str) -> list:
        """The objects of a file of JSON lines, in order (a cut or broken line is skipped).

        Parameters
        ----------
        path : Path
            The file; none there: no objects.
        what : str
            What the file holds, for the message when it cannot be read.

        Returns
        -------
        list of dict

        Raises
        ------
        UsageError
            The file exists but cannot be read (the message names ``--out``).
        """
        try:
            with open(path, encoding="utf-8", errors="replace") as fh:
                lines = fh.readlines()
        except FileNotFoundError:
            return []
        except OSError as exc:
            raise UsageError(f"--out: cannot read {what} {path} ({exc})") from None
        items = []
        for line in lines:
            try:
                item = json.loads(line)
            except ValueError:
                continue  # the line being written when a batch was killed
            if isinstance(item, dict):
                items.append(item)
        return items

    @staticmethod
    def line(item: dict) -> str:
        """The line :meth:`add` writes for `item`: compact ASCII JSON and a line feed.

        Parameters
        ----------
        item : dict

        Returns
        -------
        str
        """
        return json.dumps(item, ensure_ascii=True, allow_nan=False, separators=(",", ":")) + "\n"

    def close(self) -> None:
        """Close the file (the lines stay)."""
        self._fh.close()


class Journal(JsonLines):
    """Finished rows of a running batch, appended one JSON line each and flushed.

    Parameters
    ----------
    out : Path
        The grades CSV; the journal is :func:`journal_path` of it.
    """

    def __init__(self, out: Path):
        super().__init__(journal_path(out))

    def add(self, row: dict) -> None:
        """Append one row, flushed to the operating system before this returns.

        Parameters
        ----------
        row : dict
            A CSV row; values are kept as text (as the CSV reads back).
        """
        super().add({k: "" if v is None else str(v) for k, v in row.items()})

    def finish(self, out: Path, rows: dict, write: bool = True, duplicates: str = "highest",
               when: dict | None = None) -> None:
        """Write the CSV once, atomically, with every row; then remove the journal.

        Parameters
        ----------
        out : Path
            The grades CSV.
        rows : dict of str to dict
            Every row (old and new).
        write : bool, default True
            False when the batch failed before it graded anything: then the
            CSV is written only if this batch appended rows, and a journal left
            by an earlier batch is kept.
        duplicates : {"highest", "latest"}, default "highest"
        when : dict of str to float, optional
            Which duplicate counts (:func:`mark_duplicates`).
        """
        self.close()
        if write or self.count:
            write_rows(out, rows, columns(rows), duplicates, when)
        elif self.path.stat().st_size:
            return
        self.path.unlink(missing_ok=True)


#: ``grade --duplicates``: which of a student's submissions of one sheet counts -- the
#: highest score (ties: the first by name), or the latest file (by its modification time
#: when graded; ties: the last by name), among those with a score if any has one.
DUPLICATES = ("highest", "latest")
#: How a note says which counts.
_WHY = {"highest": "highest score", "latest": "latest file"}
#: A note's duplicate part: up to the next ``;`` (one in a file name is written ``\;``).
_DUPLICATE = re.compile(
    r"duplicate(?:, (?:counted|not counted) \([a-z ]+\))?: (?:[^;\\]|\\.)*(; )?")


def counted(row: dict) -> bool:
    """Whether a row counts for its student and sheet (not a duplicate ``--duplicates`` left out).

    Parameters
    ----------
    row : dict
        A row of the grades CSV.

    Returns
    -------
    bool

    Examples
    --------
    >>> counted({"note": "duplicate, not counted (latest file): student ada handed in 02 2 times"})
    False
    >>> counted({"note": ""})
    True
    """
    return not str(row.get("note") or "").startswith("duplicate, not counted")


def _part(text: str) -> str:
    """Text inside one part of a note: a ``;`` (which ends a part) written ``\\;``."""
    return text.replace(";", "\\;")


def _score(row: dict) -> float:
    try:
        return float(row.get("score"))
    except (TypeError, ValueError):
        return float("-inf")  # not graded (blank): never above a score


def _counting(keys: list, rows: dict, policy: str, when: dict) -> str:
    """The submission that counts of one student's submissions of one sheet."""
    keys = sorted(keys)
    if policy == "highest":
        return max(keys, key=lambda k: (_score(rows[k]), -keys.index(k)))
    scored = [k for k in keys if _score(rows[k]) > float("-inf")] or keys
    return max(scored, key=lambda k: (when.get(k) if when.get(k) is not None else float("-inf"),
                                      keys.index(k)))


def mark_duplicates(rows: dict, policy: str = "highest", when: dict | None = None) -> None:
    """Flag, in place, every row of a student who handed in the same sheet more than once.

    Parameters
    ----------
    rows : dict of str to dict
        Submission -> CSV row; each row's ``note`` is rewritten. Of each
        student's submissions of a sheet one counts (its note says
        ``duplicate, counted (...)``), the others say ``duplicate, not counted
        (...)`` and stay in the CSV (:func:`counted`).
    policy : {"highest", "latest"}, default "highest"
        See :data:`DUPLICATES`.
    when : dict of str to float, optional
        Submission -> its file's modification time (s), for ``"latest"``.
    """
    groups = {}
    for key, r in rows.items():
        if r.get("student") and r.get("sheet"):
            groups.setdefault((r["student"], r["sheet"]), []).append(key)
    for (student, sheet), keys in groups.items():
        best = _counting(keys, rows, policy, when or {}) if len(keys) > 1 else None
        for key in keys:
            note = _DUPLICATE.sub("", rows[key].get("note", "") or "").strip("; ")
            if len(keys) > 1:
                others = ", ".join(_part(k) for k in sorted(keys) if k != key)
                dup = (f"duplicate, {'counted' if key == best else 'not counted'} "
                       f"({_WHY[policy]}): student {_part(student)} handed in {sheet} "
                       f"{len(keys)} times (also {others})")
                note = f"{dup}; {note}" if note else dup
            rows[key]["note"] = note


def write_rows(path: Path, rows: dict, columns: list[str], duplicates: str = "highest",
               when: dict | None = None) -> None:
    """Write the CSV atomically: a temporary file in the same folder, then :func:`os.replace`.

    Parameters
    ----------
    path : Path
        The ``--out`` file.
    rows : dict of str to dict
        Submission -> row; written sorted by submission, duplicates flagged first.
    columns : list of str
        The header (:func:`columns`).
    duplicates : {"highest", "latest"}, default "highest"
    when : dict of str to float, optional
        How :func:`mark_duplicates` picks the row that counts.
    """
    mark_duplicates(rows, duplicates, when)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    with os.fdopen(fd, "w", newline="", encoding="utf-8", errors="backslashreplace") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore", restval="")
        w.writeheader()
        for key in sorted(rows):
            w.writerow({k: csv_cell(v) for k, v in rows[key].items()})
    os.replace(tmp, path)


def columns(rows: dict) -> list[str]:
    """The CSV's columns: :data:`BASE_COLUMNS`, the questions of the sheets present, then extras.

    Parameters
    ----------
    rows : dict of str to dict
        Submission -> row.

    Returns
    -------
    list of str
    """
    cols = list(BASE_COLUMNS)
    for s in SHEETS.values():
        cols += [q.id for q in s.questions if any(r.get("sheet") == s.id for r in rows.values())]
    extra = sorted({k for r in rows.values() for k in r} - set(cols))
    return cols + extra
