"""Files the instructor's commands read and write: text, rosters, CSVs, ``--sheet`` ids.

Rosters are read by :func:`read_class` and :func:`read_roster` of
:mod:`flexjoint.exercises.roster` (``build-exercises`` reads them there too, a
layer below grading), so every command reads a roster alike; the grading
commands import them from here.

Every file written goes through a temporary file in the same folder and
:func:`os.replace`, so a reader never sees half a file; nothing is written
when the input is bad. Bad input raises :class:`flexjoint.core.validate.UsageError`
(one line, exit status 2) naming the option or file.
"""

from __future__ import annotations

import contextlib
import csv
import os
import tempfile
from pathlib import Path

from ..core.validate import UsageError
from ..exercises.questions import SHEETS
from ..exercises.roster import read_class, read_roster
from .escape import csv_cell, terminal_text

__all__ = ["sheet_ids", "max_score", "read_text", "read_class", "read_roster", "distinct_output",
           "write_csv"]


def sheet_ids(given) -> list[str]:
    """The ``--sheet`` ids in the bank's order (all sheets when none is given).

    Parameters
    ----------
    given : list of str or None
        The ids given on the command line.

    Returns
    -------
    list of str

    Raises
    ------
    UsageError
        An id that is not a sheet of the bank (the message lists the known ones).
    """
    if not given:
        return list(SHEETS)
    unknown = [s for s in dict.fromkeys(given) if s not in SHEETS]
    if unknown:
        raise UsageError(f"--sheet: unknown sheet {', '.join(map(repr, unknown))}; "
                         f"known sheets: {', '.join(SHEETS)}")
    return [s for s in SHEETS if s in given]


def max_score(sheet_id: str) -> int:
    """The most points a sheet gives.

    Parameters
    ----------
    sheet_id : str
        A sheet of the question bank.

    Returns
    -------
    int
    """
    return sum(q.points for q in SHEETS[sheet_id].questions)


def read_text(path, option: str) -> str:
    """A file's UTF-8 text; a leading byte-order mark (Excel's "CSV UTF-8") is dropped.

    Parameters
    ----------
    path : str or Path
    option : str
        The option or argument that named the file (for messages).

    Returns
    -------
    str

    Raises
    ------
    UsageError
        The file cannot be read or is not UTF-8.
    """
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise UsageError(f"{option}: cannot read {terminal_text(path)}: {exc.strerror}") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise UsageError(f"{option}: {path} is not UTF-8 text (save it as a UTF-8 CSV)") from None


def distinct_output(out, **inputs) -> Path:
    """``--out`` as a Path, refused when it is one of the input files.

    Parameters
    ----------
    out : str or Path
        The ``--out`` value.
    **inputs : str or Path or None
        The input files by the option that named them (``None``: not given).

    Returns
    -------
    Path

    Raises
    ------
    UsageError
        `out` is one of the inputs.
    """
    target = Path(out)
    for option, path in inputs.items():
        if path is not None and target.resolve() == Path(path).resolve():
            raise UsageError(f"--out {out} is the {option} file; write somewhere else")
    return target


def write_csv(path, rows) -> None:
    """Write rows to a CSV file atomically (a temporary file, then :func:`os.replace`).

    Parent folders are created; the file is UTF-8, quoted by the :mod:`csv`
    module where a cell needs it (commas, quotes, line breaks), and a text a
    spreadsheet would evaluate as a formula gets a leading ``'``
    (:func:`flexjoint.grading.escape.csv_cell`; numbers stay numbers).

    Parameters
    ----------
    path : str or Path
        The file (``--out``).
    rows : iterable of list
        The rows, the header first.

    Raises
    ------
    flexjoint.core.validate.UsageError
        The file cannot be written (the message names ``--out``); nothing is
        left behind.
    """
    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "w", newline="", encoding="utf-8", errors="backslashreplace") as fh:
            csv.writer(fh).writerows([csv_cell(c) for c in row] for row in rows)
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        raise UsageError(f"--out: cannot write {path}: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
