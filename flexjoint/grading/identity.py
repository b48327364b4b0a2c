"""Which submission a file is: its resolved path and the SHA-256 of its bytes.

A row of the grades CSV is named by the path as it was typed the first time
(``submission``). A later ``grade`` run may spell the same file differently --
relative instead of absolute, ``./x/../x/a.ipynb``, through a linked folder --
so the grader matches files to rows by :func:`where`: the file's folder with
every link and ``..`` resolved, and the file's own name (a link *to a file* is
its own entry; :func:`flexjoint.grading.submission.same_files` deals with it).
The answer store (:mod:`flexjoint.grading.store`) keeps each row's ``where`` and
the SHA-256 of the bytes graded (``Submission.digest``, read again by
:func:`flexjoint.grading.submission.code_cells`),
so :func:`resume` tells a file already graded (kept: not run again) from one that
changed since (graded again, under its row's name).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from .escape import path_text
from .submission import code_cells

__all__ = ["where", "mtime", "Plan", "resume"]


def where(path) -> str:
    """The directory entry a path names, as text: its folder resolved, its own name kept.

    Parameters
    ----------
    path : str or os.PathLike
        Absolute or relative (to the working folder).

    Returns
    -------
    str
        :func:`~flexjoint.grading.escape.path_text` of the resolved folder joined
        with the file's name; the same for every spelling of the path.

    Examples
    --------
    >>> import os, tempfile
    >>> d = os.path.realpath(tempfile.mkdtemp())
    >>> os.mkdir(os.path.join(d, "x"))
    >>> where(os.path.join(d, "x", "..", "x", "a.ipynb")) == where(os.path.join(d, "x", "a.ipynb"))
    True
    """
    full = os.path.join(os.getcwd(), os.fspath(path))
    folder, name = os.path.split(full)
    return path_text(os.path.join(os.path.realpath(folder), name))


def mtime(path) -> float | None:
    """A file's modification time (s since the epoch, following links), None if it has none.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    float or None
    """
    try:
        return os.stat(path).st_mtime
    except (OSError, ValueError):
        return None


@dataclass
class Plan:
    """What a ``grade`` run does with each file, given the rows already graded.

    Attributes
    ----------
    todo : list of Path
        The files to grade (new, changed since graded, or ``--regrade``).
    keys : dict of Path to str
        Every file's row: the ``submission`` it is (or will be) graded as.
    spelling : dict of Path to Path
        A file to grade whose row was first graded under another spelling: the
        path the row and its feedback are named by.
    changed : list of Path
        Files graded again because their bytes changed since their row was graded.
    """

    todo: list = field(default_factory=list)
    keys: dict = field(default_factory=dict)
    spelling: dict = field(default_factory=dict)
    changed: list = field(default_factory=list)


def resume(paths, rows: dict, records: dict, regrade: bool = False, unhashed=()) -> Plan:
    """Match the files of a run to the rows already graded.

    A file whose :func:`where` is that of a row (its answer-store record; for
    a row graded before the store, the row's ``submission`` resolved from the
    working folder) is that row's submission: kept when its bytes hash as
    they did (or when the row has no record to compare with), graded again
    under that row's name when they changed or with `regrade`. A second
    spelling of one file in the same run is the same file (one row).

    Parameters
    ----------
    paths : list of Path
        The run's files (:func:`flexjoint.grading.submission.expand`).
    rows : dict of str to dict
        Rows already in the CSV (and its journal), by ``submission``.
    records : dict of str to dict
        The answer store's records (:func:`flexjoint.grading.store.read_answers`).
    regrade : bool, default False
    unhashed : collection of Path
        Files not read as themselves (a second name of another file in the
        run): never compared by content, as they were graded with none.

    Returns
    -------
    Plan
    """
    known = {}
    for key in rows:
        rec = records.get(key)
        if rec and isinstance(rec.get("where"), str):
            known[rec["where"]] = key
    for key in rows:  # graded before the store: the row's own name, from here
        if key not in records:
            known.setdefault(where(key), key)
    plan, seen = Plan(), {}
    for p in paths:
        w = where(p)
        if w in seen:  # another spelling of a file already in this run
            plan.keys[p] = plan.keys[seen[w]]
            continue
        seen[w] = p
        key = path_text(p)
        old = key if key in rows else known.get(w)
        plan.keys[p] = old or key
        if old is None:
            plan.todo.append(p)
            continue
        rec = records.get(old)
        now = "" if p in unhashed else code_cells(p)[0]
        if regrade or (rec is not None and now != rec.get("sha256")):
            plan.todo.append(p)
            if not regrade:
                plan.changed.append(p)
            if old != key:
                plan.spelling[p] = Path(rec["path"]) if rec and isinstance(
                    rec.get("path"), str) else Path(old)
    return plan
