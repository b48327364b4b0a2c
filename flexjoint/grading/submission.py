"""Reading the submissions: which files, and what each one is, before anything of it runs.

:func:`expand` turns the paths given to ``grade`` into the list of files
(every file of a folder gets a row); :func:`prepare` reads one file into a
:class:`Submission` -- its sheet, variant, student and code cells -- or the
problem that makes it an ``error:`` row; :func:`against_roster` grades it as
the variant the roster issued. A notebook whose metadata was lost (its cells
pasted into a new file) is recognised by its setup cell
(:func:`from_setup_cell`: the ``Checker(...)`` call is parsed, never run), and
its row's note says so (:data:`RECOVERED`).

No file stops, hangs or doubles the batch: folders are walked without
recursion (a folder deeper than :data:`MAX_DEPTH` is a row of its own, links
to folders are not followed), only regular files are opened (never blocking:
a FIFO, a device or a file of ``/proc`` or ``/sys`` is an ``error:`` row), and
:func:`same_files` finds a second name for a file already in the batch (a
link to another student's submission, a hard link) and a link that leads out
of the submitted folders, so neither is graded.
"""

from __future__ import annotations

import ast
import hashlib
import json
import re
import os
import stat
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from ..core.validate import UsageError
from ..exercises.questions import SHEETS
from .escape import path_text, terminal_text

__all__ = ["NOTEBOOK_SUFFIX", "MAX_FILE", "MAX_DEPTH", "Submission", "prepare", "against_roster",
           "graded_seed", "expand", "same_files", "code_cells", "from_setup_cell", "RECOVERED",
           "MAX_SETUP"]


#: Largest submitted file read, bytes.
MAX_FILE = 20 << 20
#: Deepest folder searched inside a submitted folder; one deeper is a row of its own.
MAX_DEPTH = 64
#: Suffixes read as notebooks (case does not matter).
NOTEBOOK_SUFFIX = ".ipynb"
#: The note of a submission whose sheet and variant were read from its setup cell.
RECOVERED = "sheet and variant read from the setup cell; notebook metadata missing"
#: Longest cell parsed for a setup cell, characters (a setup cell with measured data is ~20 kB).
MAX_SETUP = 200_000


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
    recovered : bool
        The sheet and variant were read from the setup cell (the metadata was lost).
    digest : str
        SHA-256 of the file's bytes, hex ("" when it was not read).
    """
    path: Path
    sheet: object = None
    seed: int | None = None
    student: str | None = None
    cells: list = field(default_factory=list)  # [[cell number (1-based), source], ...] code only
    sources: list = field(default_factory=list)  # every cell's source, for messages
    problem: str | None = None
    issued: int | None = None  # the roster's seed, when it differs from the claimed one
    recovered: bool = False
    digest: str = ""


def prepare(path: Path) -> Submission:
    """Read one file: its sheet, variant, student and code cells, or the problem with it.

    Parameters
    ----------
    path : Path

    Returns
    -------
    Submission
        With ``problem`` set when the file cannot be graded (not a regular
        file, a folder :func:`expand` did not search, not a notebook, too
        large, broken JSON, unknown sheet, bad seed). Only a regular file is
        ever opened, and opening it never blocks.
    """
    import nbformat

    sub = Submission(path)
    data = _read(path, sub)
    if data is None:
        return sub
    sub.digest = hashlib.sha256(data).hexdigest()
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
        meta, problem = from_setup_cell(sub.cells)
        if problem:
            sub.problem = problem
            return sub
        if meta is None:
            sub.problem = ("error: unknown sheet (no flexjoint metadata, and no setup cell "
                           "with check = Checker(...); use a sheet from build-exercises)")
            return sub
        sub.recovered = True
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


#: What a file that is not a regular one is, by its type.
_KINDS = {stat.S_IFIFO: "a FIFO", stat.S_IFCHR: "a device", stat.S_IFBLK: "a device",
          stat.S_IFSOCK: "a socket", stat.S_IFDIR: "a folder"}
#: Filesystems whose files are the system's, not anyone's submission (they look like empty
#: regular files, and reading one can block: /proc/kmsg).
_SYSTEM_FS = {"proc", "sysfs", "debugfs", "tracefs", "securityfs", "cgroup", "cgroup2",
              "configfs", "pstore", "bpf", "efivarfs", "fusectl", "binfmt_misc", "devpts",
              "mqueue", "hugetlbfs", "autofs", "rpc_pipefs", "nsfs"}


def _system_devices() -> set[int]:
    """Device numbers of the system's pseudo filesystems (/proc, /sys, ...) mounted here."""
    found = set()
    try:
        with open("/proc/self/mounts", encoding="utf-8", errors="replace") as fh:
            mounts = [line.split() for line in fh]
    except OSError:
        mounts = [["proc", "/proc", "proc"], ["sysfs", "/sys", "sysfs"]]
    for fields in mounts:
        if len(fields) >= 3 and fields[2] in _SYSTEM_FS:
            try:
                found.add(os.stat(fields[1].replace("\\040", " ")).st_dev)
            except OSError:
                continue
    return found


_SYSTEM = None


def _not_regular(path: Path, st) -> str:
    """The ``error:`` status of a file that is not a regular one (or a system file), else ''."""
    global _SYSTEM
    kind = stat.S_IFMT(st.st_mode)
    if kind == stat.S_IFDIR:
        if path.is_symlink():
            return "error: a link to a folder (links to folders are not followed)"
        try:
            os.scandir(path).close()
        except OSError as exc:
            return f"error: cannot read the folder ({exc.strerror}); its files were not searched"
        return (f"error: a folder nested more than {MAX_DEPTH} levels deep; its files were not "
                "searched")
    if kind != stat.S_IFREG:
        return (f"error: not a regular file ({_KINDS.get(kind, 'a special file')}); only "
                "regular files are read")
    if _SYSTEM is None:
        _SYSTEM = _system_devices()
    if st.st_dev in _SYSTEM:
        return "error: a file of the system (/proc or /sys), not a submission; not read"
    return ""


def _read(path: Path, sub: Submission):
    """The bytes of a regular notebook file (at most :data:`MAX_FILE`), or None with ``sub.problem``.

    The file is looked at before it is opened and opened without blocking
    (``O_NONBLOCK``), then checked again: a FIFO, a device or a file of /proc
    never holds up the batch.
    """
    try:
        st = os.stat(path)
    except OSError as exc:
        sub.problem = f"error: cannot read the file ({exc.strerror})"
        return None
    sub.problem = _not_regular(path, st) or None
    if sub.problem:
        return None
    if path.suffix.lower() != NOTEBOOK_SUFFIX:
        what = f"a {path.suffix} file" if path.suffix else "a file without a suffix"
        sub.problem = f"error: not a notebook ({what}; hand in the sheet's .ipynb file)"
        return None
    if st.st_size == 0:
        sub.problem = "error: not a notebook (an empty file)"
        return None
    if st.st_size > MAX_FILE:
        sub.problem = f"error: the file is larger than {MAX_FILE >> 20} MB"
        return None
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY | os.O_CLOEXEC)
    except OSError as exc:
        sub.problem = f"error: cannot read the file ({exc.strerror})"
        return None
    chunks, size = [], 0
    try:
        now = os.fstat(fd)
        if (now.st_dev, now.st_ino) != (st.st_dev, st.st_ino) or not stat.S_ISREG(now.st_mode):
            sub.problem = "error: the file changed while it was read; not graded"
            return None
        while size <= MAX_FILE:
            chunk = os.read(fd, min(1 << 20, MAX_FILE + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        sub.problem = f"error: cannot read the file ({exc.strerror})"
        return None
    finally:
        os.close(fd)
    if size > MAX_FILE:
        sub.problem = f"error: the file is larger than {MAX_FILE >> 20} MB"
        return None
    return b"".join(chunks)


#: The setup cell's first line: ``# Sheet ID, variant N[ for STUDENT]. ...``.
_SETUP_LINE = re.compile(r"#\s*Sheet\s+(\S+),\s*variant\s+(\S+?)(?:\s+for\s+([^\s.]+(?:\.[^\s.]+)*))?\.")


def _checker_call(tree):
    """The first ``Checker(...)`` call of a parsed cell, or None."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) \
                else None
            if name == "Checker":
                return node
    return None


def from_setup_cell(cells) -> tuple[dict | None, str | None]:
    """The sheet, variant and student a notebook's setup cell names, read without running it.

    The setup cell (:func:`flexjoint.exercises.sheets.setup_source`) makes the checker,
    ``check = Checker('02_twist_under_load', variant=123)``, under the comment ``# Sheet
    02_twist_under_load, variant 123 for ada. ...``. The first code cell with a
    ``Checker(...)`` call is parsed with :mod:`ast` (at most :data:`MAX_SETUP` characters;
    nothing of it is run) and only literals are read: the sheet id a string, the variant a
    whole number >= 0 (``variant=`` or the second argument; 0 when absent, as for
    ``Checker``); the student comes from the comment, when it names one.

    Parameters
    ----------
    cells : list of [int, str]
        ``[cell number, source]`` of the notebook's code cells.

    Returns
    -------
    (dict or None, str or None)
        ``{"sheet", "seed", "student"}`` and None; or None and the ``error:`` status of a
        setup cell that names no known sheet or no whole-number variant; or (None, None)
        when no cell makes a checker.
    """
    for number, source in cells:
        if "Checker" not in source[:MAX_SETUP]:
            continue
        if len(source) > MAX_SETUP:
            continue
        try:
            with warnings.catch_warnings():  # e.g. an invalid escape in the student's text
                warnings.simplefilter("ignore")
                call = _checker_call(ast.parse(source))
        except (SyntaxError, ValueError, RecursionError, MemoryError):
            continue
        if call is None:
            continue
        where = f"in the setup cell (cell {number}; the notebook metadata is missing)"
        args = list(call.args)
        sid = args[0] if args else next((k.value for k in call.keywords if k.arg == "sheet_id"),
                                        None)
        if not (isinstance(sid, ast.Constant) and isinstance(sid.value, str)):
            return None, f"error: the setup cell's Checker(...) names no sheet {where}"
        if sid.value not in SHEETS:
            return None, f"error: unknown sheet {sid.value[:60]!r} {where}"
        variant = args[1] if len(args) > 1 else next(
            (k.value for k in call.keywords if k.arg == "variant"), None)
        if variant is None:
            seed = 0
        elif (isinstance(variant, ast.Constant) and type(variant.value) is int
              and variant.value >= 0):
            seed = variant.value
        else:
            text = ast.get_source_segment(source, variant) or "?"
            return None, (f"error: bad variant {text[:40]!r} {where}: not a whole number >= 0")
        line = _SETUP_LINE.match(source.lstrip())
        student = line.group(3) if line and line.group(1) == sid.value else None
        return {"sheet": sid.value, "seed": seed, "student": student}, None
    return None, None


def code_cells(path: Path) -> tuple[str, list]:
    """A file's SHA-256 and its code cells, read as plain JSON (no validation, nothing run).

    For comparing a submission graded by an earlier batch (:mod:`flexjoint.grading.similarity`):
    cheaper than :func:`prepare`, and as safe (only a regular file is opened, at most
    :data:`MAX_FILE` bytes).

    Parameters
    ----------
    path : Path

    Returns
    -------
    (str, list of [int, str])
        The hex digest ("" when the file cannot be read) and ``[cell number (1-based),
        source]`` of each code cell (empty when it is not a notebook).
    """
    data = _read(path, Submission(path))
    if data is None:
        return "", []
    digest = hashlib.sha256(data).hexdigest()
    try:
        nb = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError):
        return digest, []
    cells = nb.get("cells") if isinstance(nb, dict) else None
    out = []
    for i, cell in enumerate(cells if isinstance(cells, list) else [], start=1):
        if isinstance(cell, dict) and cell.get("cell_type") == "code":
            source = cell.get("source")
            if isinstance(source, list) and all(isinstance(x, str) for x in source):
                source = "".join(source)
            if isinstance(source, str):
                out.append([i, source])
    return digest, out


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

    Folders are walked with a stack, not recursion; a folder more than
    :data:`MAX_DEPTH` levels below a named one is listed itself (its row says
    it was not searched), and a link to a folder is listed, not followed.
    FIFOs, devices and other special files are listed too: every file gets a
    row (:func:`prepare` opens only regular files).

    Parameters
    ----------
    items : list of str or Path
        The ``SUBMISSIONS`` arguments.

    Returns
    -------
    list of Path
        Without repeats; each folder's files sorted, in the order of `items`.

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
            out += sorted(_walk(p))
        elif p.exists() or p.is_symlink() or p.suffix.lower() == NOTEBOOK_SUFFIX:
            out.append(p)
        else:
            raise UsageError(f"SUBMISSIONS: {terminal_text(item)} is neither a file nor a folder")
    return list(dict.fromkeys(out))


def _walk(top: Path) -> list[Path]:
    """Every entry (not hidden, not a folder) under `top`, and each folder too deep to search."""
    found, stack = [], [(top, 0)]
    while stack:
        folder, depth = stack.pop()
        if depth > MAX_DEPTH:
            found.append(folder)  # a row of its own: not searched
            continue
        try:
            entries = list(os.scandir(folder))
        except OSError:
            found.append(folder)  # unreadable: its row says so
            continue
        for e in entries:
            if e.name.startswith("."):
                continue
            try:
                is_dir = e.is_dir(follow_symlinks=False)
            except OSError:
                is_dir = False
            if is_dir:
                stack.append((Path(e.path), depth + 1))
            else:
                found.append(Path(e.path))
    return found


def same_files(paths, roots=None) -> dict:
    """Files that must not be graded as they are: second names and links out of the submissions.

    A second name for a file already in the batch -- a link to another
    student's submission, a hard link -- is reported, not graded again (the
    file is graded once, under a name that is not a link, else the first). A
    link whose target is not in the batch and lies outside every submitted
    folder (`roots`) is not followed: it could be anyone's file (a sheet's
    solutions, say).

    Parameters
    ----------
    paths : list of Path
        The batch's files, as :func:`expand` lists them.
    roots : list of Path, optional
        The submitted folders (and each named file's own folder); by default
        each file's folder.

    Returns
    -------
    dict of Path to str
        The ``error:`` status of each such file.
    """
    if roots is None:
        roots = {Path(p).parent for p in paths}
    real = [os.path.realpath(r).rstrip(os.sep) + os.sep for r in roots]
    seen, out = {}, {}
    for p in sorted(paths, key=lambda p: Path(p).is_symlink()):  # a file's own name first
        try:
            st = os.stat(p)
        except OSError:
            continue  # missing, or a dangling link: prepare() says so
        if not stat.S_ISREG(st.st_mode):
            continue
        key = (st.st_dev, st.st_ino)
        if key in seen:
            out[p] = (f"error: the same file as {path_text(seen[key])}, graded once, as that "
                      "submission")
            continue
        seen[key] = p
        if Path(p).is_symlink() and not (os.path.realpath(p) + os.sep).startswith(tuple(real)):
            out[p] = (f"error: a link to a file outside the submissions "
                      f"({path_text(os.path.realpath(p))[:120]}); not graded (copy the file in "
                      "if it is the student's)")
    return out
