"""Reading the submissions: which files, and what each one is, before anything of it runs.

:func:`expand` turns the paths given to ``grade`` into the list of files
(every file of a folder gets a row); :func:`prepare` reads one file into a
:class:`Submission` -- its sheet, variant, student and code cells -- or the
problem that makes it an ``error:`` row; :func:`against_roster` grades it as
the variant the roster issued.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..core.validate import UsageError
from ..exercises.questions import SHEETS
from .escape import terminal_text

__all__ = ["NOTEBOOK_SUFFIX", "MAX_FILE", "Submission", "prepare", "against_roster",
           "graded_seed", "expand"]


#: Largest submitted file read, bytes.
MAX_FILE = 20 << 20
#: Suffixes read as notebooks (case does not matter).
NOTEBOOK_SUFFIX = ".ipynb"


@dataclass
class Submission:
    """What the grader reads from a file before anything of it runs.

    Attributes
    ----------
    path : Path
        The file as given.
    sheet : flexjoint.exercises.questions.Sheet or None
        Its sheet (from the notebook's metadata).
    seed : int or None
        The variant its metadata claims.
    student : str or None
        The student its metadata names.
    cells : list of [int, str]
        ``[cell number (1-based), source]`` of every code cell.
    sources : list of str
        Every cell's source, for messages.
    problem : str or None
        The ``error: ...`` status that keeps it from running, if any.
    issued : int or None
        The roster's seed, when it differs from the claimed one.
    """
    path: Path
    sheet: object = None
    seed: int | None = None
    student: str | None = None
    cells: list = field(default_factory=list)  # [[cell number (1-based), source], ...] code only
    sources: list = field(default_factory=list)  # every cell's source, for messages
    problem: str | None = None
    issued: int | None = None  # the roster's seed, when it differs from the claimed one


def prepare(path: Path) -> Submission:
    """Read one file: its sheet, variant, student and code cells, or the problem with it.

    Parameters
    ----------
    path : Path

    Returns
    -------
    Submission
        With ``problem`` set when the file cannot be graded (not a notebook,
        too large, broken JSON, unknown sheet, bad seed).
    """
    import nbformat

    sub = Submission(path)
    if path.suffix.lower() != NOTEBOOK_SUFFIX:
        what = f"a {path.suffix} file" if path.suffix else "a file without a suffix"
        sub.problem = f"error: not a notebook ({what}; hand in the sheet's .ipynb file)"
        return sub
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_FILE + 1)
    except OSError as exc:
        sub.problem = f"error: cannot read the file ({exc.strerror})"
        return sub
    if len(data) > MAX_FILE:
        sub.problem = f"error: the file is larger than {MAX_FILE >> 20} MB"
        return sub
    try:
        nb = nbformat.reads(data.decode("utf-8"), as_version=4)
    except UnicodeDecodeError:
        sub.problem = "error: not a notebook (not UTF-8 text)"
        return sub
    except Exception as exc:
        sub.problem = ("error: not a notebook (broken JSON)"
                       if "JSON" in type(exc).__name__ or isinstance(exc, ValueError)
                       else f"error: not a valid notebook ({type(exc).__name__})")
        return sub
    cells = nb.get("cells") if isinstance(nb, dict) else None
    if not isinstance(cells, list):
        sub.problem = "error: not a valid notebook (no list of cells)"
        return sub
    for i, cell in enumerate(cells, start=1):
        if not isinstance(cell, dict) or not isinstance(cell.get("source"), str):
            sub.problem = f"error: not a valid notebook (cell {i} has no text source)"
            return sub
        sub.sources.append(cell["source"])
        if cell.get("cell_type") == "code":
            sub.cells.append([i, cell["source"]])
    meta = nb.get("metadata", {}).get("flexjoint") if isinstance(nb.get("metadata"), dict) else None
    if not isinstance(meta, dict) or "sheet" not in meta:
        sub.problem = ("error: unknown sheet (no flexjoint metadata; use a sheet from "
                       "build-exercises)")
        return sub
    sid = meta.get("sheet")
    if not isinstance(sid, str) or sid not in SHEETS:
        sub.problem = f"error: unknown sheet {str(sid)[:60]!r}"
        return sub
    sub.sheet = SHEETS[sid]
    student = meta.get("student")
    sub.student = student.strip()[:100] if isinstance(student, str) and student.strip() else None
    seed = meta.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        sub.problem = f"error: bad variant seed {str(seed)[:40]!r} in the metadata"
        return sub
    sub.seed = seed
    return sub


def against_roster(sub: Submission, roster: dict) -> None:
    """Grade as issued: set ``sub.issued`` (when it differs) or ``sub.problem``.

    Parameters
    ----------
    sub : Submission
    roster : dict of str to int
        Student id -> issued seed.
    """
    if sub.problem:
        return
    if sub.student is None:
        sub.problem = ("error: the notebook names no student (metadata flexjoint.student); "
                       "with --roster only copies issued by build-exercises --roster are graded")
    elif sub.student not in roster:
        sub.problem = f"error: student {sub.student[:60]!r} (notebook metadata) is not in the roster"
    elif roster[sub.student] != sub.seed:
        sub.issued = roster[sub.student]


def graded_seed(sub: Submission):
    """The variant a submission is graded as: the roster's when it was checked, else its own.

    Parameters
    ----------
    sub : Submission

    Returns
    -------
    int or None
    """
    return sub.issued if sub.issued is not None else sub.seed


def expand(items) -> list[Path]:
    """Submitted files: each file named, and every file (not hidden) in each folder named.

    Parameters
    ----------
    items : list of str or Path
        The ``SUBMISSIONS`` arguments.

    Returns
    -------
    list of Path
        Without repeats, in order.

    Raises
    ------
    UsageError
        An argument that is neither a file nor a folder (a missing ``.ipynb``
        is kept: it gets its own error row).
    """
    out = []
    for item in items:
        p = Path(item)
        if p.is_dir():
            out += sorted(x for x in p.rglob("*") if x.is_file() and not any(
                part.startswith(".") for part in x.relative_to(p).parts))
        elif p.exists() or p.suffix.lower() == NOTEBOOK_SUFFIX:
            out.append(p)
        else:
            raise UsageError(f"SUBMISSIONS: {terminal_text(item)} is neither a file nor a folder")
    return list(dict.fromkeys(out))
