"""The grades CSV: its columns, reading it back on a rerun, and writing it atomically.

Every cell goes through :func:`flexjoint.grading.escape.csv_cell` (a text a
spreadsheet would evaluate gets a leading ``'``) and is read back through
:func:`~flexjoint.grading.escape.csv_value`, so a rerun finds its rows again.
"""

from __future__ import annotations

import csv
import os
import re
import tempfile
from pathlib import Path

from ..core.validate import UsageError
from ..exercises.questions import SHEETS
from .escape import csv_cell, csv_value

__all__ = ["BASE_COLUMNS", "not_graded", "read_rows", "mark_duplicates", "write_rows", "columns"]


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
        The ``--out`` file.

    Returns
    -------
    dict of str to dict

    Raises
    ------
    UsageError
        The file exists but cannot be read as a CSV.
    """
    if not path.exists():
        return {}
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            rows = [{k: csv_value(v) if isinstance(v, str) else v for k, v in r.items()}
                    for r in csv.DictReader(fh)]
        return {r["submission"]: r for r in rows if r.get("submission")}
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise UsageError(f"--out: cannot read the existing grades file {path} ({exc})") from None


def mark_duplicates(rows: dict) -> None:
    """Flag, in place, every row of a student who handed in the same sheet more than once.

    Parameters
    ----------
    rows : dict of str to dict
        Submission -> CSV row; each row's ``note`` is rewritten.
    """
    groups = {}
    for key, r in rows.items():
        if r.get("student") and r.get("sheet"):
            groups.setdefault((r["student"], r["sheet"]), []).append(key)
    for (student, sheet), keys in groups.items():
        for key in keys:
            note = rows[key].get("note", "") or ""
            note = re.sub(r"duplicate: [^;]*(; )?", "", note).strip("; ")
            if len(keys) > 1:
                others = ", ".join(k for k in sorted(keys) if k != key)
                dup = (f"duplicate: student {student} handed in {sheet} {len(keys)} times "
                       f"(also {others})")
                note = f"{dup}; {note}" if note else dup
            rows[key]["note"] = note


def write_rows(path: Path, rows: dict, columns: list[str]) -> None:
    """Write the CSV atomically: a temporary file in the same folder, then :func:`os.replace`.

    Parameters
    ----------
    path : Path
        The ``--out`` file.
    rows : dict of str to dict
        Submission -> row; written sorted by submission, duplicates flagged first.
    columns : list of str
        The header (:func:`columns`).
    """
    mark_duplicates(rows)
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
