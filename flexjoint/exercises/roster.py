"""The class roster, read the same way by every command that takes ``--roster``.

``build-exercises``, ``grade``, ``key`` and ``export`` all read a roster with
:func:`read_class` (or :func:`read_roster`, its ``(student, seed)`` pairs), so a
byte-order mark, CRLF line ends, extra columns and quoted names are handled
alike everywhere. A roster is a CSV file (UTF-8, with or without a byte-order
mark) in one of two shapes:

* **flexjoint's own**: a ``student`` column (or ``id``, or ``student_id``: the
  first of these the header has), an optional ``seed`` column and, for the
  Canvas file of ``export``, any of ``name, id, sis_user_id, sis_login_id,
  section``. Other columns are read past.
* **Canvas's gradebook export**, as the instructor downloads it: a header that
  starts ``Student, ID`` (Canvas's test: its first cell holds ``Student`` and
  its second ``ID``; ``LastName, FirstName, ID`` for the split-name export),
  then ``SIS User ID, SIS Login ID`` (perhaps ``Integration ID``, ``Root
  Account``), ``Section``, one column per assignment headed ``Title (id)``,
  and computed totals (``Current Points``, ``Final Score``, ...). A row whose
  first cell holds ``Points Possible`` gives each assignment's points; a row of
  nothing but blanks, ``Muted`` or ``Manual Posting`` (the posting-policy row)
  is read past; every other row is a student, as Canvas's importer reads the
  file. **The flexjoint student id of a Canvas export is its ``ID`` column**
  (Canvas's numeric user id): every enrolled student has one (the SIS ids are
  blank for students added by hand and for Canvas's test student), it never
  changes, Canvas matches an imported row by it first, and it is what a
  flexjoint roster's ``id`` column already means when the roster has no
  ``student`` column. Its sheets go to ``OUT/<ID>/`` and its variant seed is
  derived from it.

A student id is 1 to 100 letters, digits, ``.``, ``_``, ``-`` or ``@``
(starting with a letter or digit): it names the student's folder. Bad input
raises :class:`flexjoint.core.validate.UsageError`, one line naming
``--roster`` and the line of the file.
"""

from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass
from pathlib import Path

from ..core.validate import UsageError
from .questions import seed_for

__all__ = ["DETAILS", "CANVAS_STUDENT_COLUMNS", "CANVAS_RESERVED", "CANVAS_TOTALS", "Student",
           "Assignment", "Roster", "title_and_id", "read_class", "read_roster"]

#: The optional columns of a flexjoint roster that fill the Canvas file's student columns.
DETAILS = ("name", "id", "sis_user_id", "sis_login_id", "section")
#: Canvas's student columns, each with the :data:`DETAILS` field it fills.
CANVAS_STUDENT_COLUMNS = {"Student": "name", "ID": "id", "SIS User ID": "sis_user_id",
                          "SIS Login ID": "sis_login_id", "Section": "section"}
#: Headers Canvas's importer keeps for its student columns (never an assignment's).
CANVAS_RESERVED = ("Student", "LastName", "FirstName", "ID", "SIS User ID", "SIS Login ID",
                   "Section", "Integration ID", "Root Account")
#: Headers of a Canvas export's computed totals: Canvas's importer reads past a column whose
#: header holds one of these (also after "Unposted" or an assignment group's name).
CANVAS_TOTALS = re.compile("Current Score|Current Points|Current Grade|Final Score|Final Points|"
                           "Final Grade|Override Score|Override Grade")
_STUDENT_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._@-]{0,99}$")
#: A row Canvas's importer reads past: every cell blank, ``Muted`` or ``Manual Posting ...``.
_POLICY_CELL = re.compile(r"^\s*(Muted|Manual Posting.*)?\s*$", re.IGNORECASE)
#: ``Title (id)``: Canvas's own split (a title, a space, the numeric id in parentheses).
_TITLE_ID = re.compile(r"(.*)\s\((\d+)\)", re.DOTALL)


@dataclass(frozen=True)
class Student:
    """One student of the roster.

    Attributes
    ----------
    student : str
        The flexjoint student id (a Canvas export: its ``ID``).
    seed : int
        The variant issued: the ``seed`` column, else derived from the id
        (:func:`flexjoint.exercises.questions.seed_for`).
    line : int
        Its line in the file (for messages).
    name, id, sis_user_id, sis_login_id, section : str
        What the Canvas file's student columns get (``""`` where the roster has none).
    canvas_grades : tuple of (str, str)
        A Canvas export's assignment columns for this student: (header, the cell as
        Canvas wrote it, ``""`` when ungraded); empty for a flexjoint roster.
    """

    student: str
    seed: int
    line: int
    name: str = ""
    id: str = ""
    sis_user_id: str = ""
    sis_login_id: str = ""
    section: str = ""
    canvas_grades: tuple = ()

    def canvas_grade(self, header: str) -> str:
        """What the Canvas export holds for this student under `header` (``""``: nothing).

        Parameters
        ----------
        header : str
            An assignment column's header, ``Title (id)``.

        Returns
        -------
        str
        """
        return dict(self.canvas_grades).get(header, "")


@dataclass(frozen=True)
class Assignment:
    """An assignment column of a Canvas gradebook export.

    Attributes
    ----------
    header : str
        The column's header as Canvas wrote it, ``Title (id)``.
    title : str
    id : str
        Canvas's numeric assignment id.
    points : float or None
        Its cell of the ``Points Possible`` row (None: no such row, or not a number).
    """

    header: str
    title: str
    id: str
    points: float | None = None


@dataclass(frozen=True)
class Roster:
    """A roster as every command reads it.

    Attributes
    ----------
    students : tuple of Student
        In file order.
    canvas : bool
        The file is a Canvas gradebook export.
    assignments : tuple of Assignment
        A Canvas export's assignment columns, in file order (empty otherwise).
    """

    students: tuple
    canvas: bool = False
    assignments: tuple = ()


def title_and_id(header: str) -> tuple[str, str | None]:
    """A column header split as Canvas's importer splits it: ``Title (id)``.

    Parameters
    ----------
    header : str

    Returns
    -------
    (str, str or None)
        The title and the numeric id; ``(header, None)`` when it ends in no ``(digits)``.

    Examples
    --------
    >>> title_and_id("Homework 1 - Coupling (12345)")
    ('Homework 1 - Coupling', '12345')
    >>> title_and_id("Homework (draft)")
    ('Homework (draft)', None)
    """
    m = _TITLE_ID.fullmatch(header)
    return (m.group(1), m.group(2)) if m else (header, None)


def _rows(path) -> list[tuple[int, list[str]]]:
    """The file's records with their line numbers; a byte-order mark is dropped."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise UsageError(f"--roster: cannot read {path}: {exc.strerror}") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise UsageError(f"--roster: {path} is not UTF-8 text (save the roster as CSV, "
                         "UTF-8)") from None
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        return [(reader.line_num, row) for row in reader]
    except csv.Error as exc:
        raise UsageError(f"--roster: {path} line {reader.line_num} is not valid CSV "
                         f"({exc})") from None


def _cell(row, i) -> str:
    return row[i].strip() if i is not None and i < len(row) else ""


def _number(text: str):
    try:
        return float(text)
    except ValueError:
        return None


def _student(n, sid, seed_text, what, seen, **details) -> Student:
    if not _STUDENT_ID.match(sid):
        raise UsageError(f"--roster: line {n}: student id {sid!r} ({what}) must be letters, "
                         "digits, '.', '_', '-' or '@'")
    if sid in seen:
        raise UsageError(f"--roster: line {n}: student {sid!r} ({what}) appears twice")
    seen.add(sid)
    try:
        seed = int(seed_text) if seed_text else seed_for(sid)
    except ValueError:
        raise UsageError(f"--roster: line {n}: seed must be an integer, got {seed_text!r}") from None
    if seed < 0:
        raise UsageError(f"--roster: line {n}: seed must be >= 0, got {seed}")
    return Student(sid, seed, n, **details)


def _canvas(path, header, rows) -> Roster:
    """A Canvas gradebook export (`header` already recognised as one)."""
    col = {name: i for i, name in reversed(list(enumerate(header)))}
    split = "Student" not in header[0]  # LastName, FirstName, ID, ...
    ident = 2 if split else 1  # where Canvas's importer reads the user id
    section = col.get("Section")
    start = max(i for i in (ident, col.get("SIS User ID"), col.get("SIS Login ID"),
                            col.get("Integration ID"), col.get("Root Account"), section, 0)
                if i is not None) + 1
    columns = [(i, h, *title_and_id(h)) for i, h in enumerate(header)
               if i >= start and not CANVAS_TOTALS.search(h)]
    columns = [c for c in columns if c[3] is not None]
    points, students, seen = {}, [], set()
    for n, row in rows:
        if row and "Points Possible" in row[0]:
            points = {i: _number(_cell(row, i)) for i, *_ in columns}
            continue
        if all(_POLICY_CELL.match(c) for c in row):
            continue
        if split:
            name = f"{_cell(row, 1)} {_cell(row, 0)}".strip()
        else:
            name = _cell(row, 0)
        sid = _cell(row, ident)
        if not sid:
            raise UsageError(f"--roster: line {n}: {name[:60] or 'a row'!r} has no ID; a Canvas "
                             "gradebook export's ID column (Canvas's user id) is the flexjoint "
                             "student id")
        students.append(_student(n, sid, _cell(row, col.get("seed")), "the ID column",
                                 seen, name=name, id=sid,
                                 sis_user_id=_cell(row, col.get("SIS User ID")),
                                 sis_login_id=_cell(row, col.get("SIS Login ID")),
                                 section=_cell(row, section),
                                 canvas_grades=tuple((h, _cell(row, i)) for i, h, *_ in columns)))
    found = tuple(Assignment(h, title, aid, points.get(i)) for i, h, title, aid in columns)
    return Roster(tuple(students), True, found)


def _flexjoint(path, header, rows) -> Roster:
    """A flexjoint roster: ``student`` (or ``id``/``student_id``), ``seed``, the details."""
    col = {name: i for i, name in reversed(list(enumerate(header)))}
    key = next((k for k in ("student", "id", "student_id") if k in col), None)
    if key is None:
        raise UsageError(f"--roster: {path} needs a 'student' column, has {header}; or give "
                         "Canvas's gradebook export (Student, ID, SIS User ID, SIS Login ID, "
                         "Section, ...), whose ID column is the student id")
    students, seen = [], set()
    for n, row in rows:
        students.append(_student(n, _cell(row, col[key]), _cell(row, col.get("seed")),
                                 f"column {key!r}", seen,
                                 **{d: _cell(row, col.get(d)) for d in DETAILS}))
    return Roster(tuple(students))


def read_class(path) -> Roster:
    """The roster's students (and a Canvas export's assignment columns).

    Parameters
    ----------
    path : str or Path
        The roster CSV (``--roster``): flexjoint's shape or Canvas's gradebook
        export (the module docstring says how each is read).

    Returns
    -------
    Roster

    Raises
    ------
    flexjoint.core.validate.UsageError
        An unreadable file, one that is not UTF-8 or not valid CSV, no students,
        no student id column, a bad or repeated student id, a bad seed, a row with
        more cells than the header (a name with a comma that is not quoted).
    """
    rows = _rows(path)
    while rows and not any(c.strip() for c in rows[0][1]):
        rows = rows[1:]
    if not rows:
        raise UsageError(f"--roster: {path} has no students")
    header = [c.strip() for c in rows[0][1]]
    body = [(n, row) for n, row in rows[1:] if any(c.strip() for c in row)]
    for n, row in body:
        if len(row) > len(header):
            raise UsageError(f"--roster: {path} line {n} has more cells than the header "
                             '(quote a name with a comma: "Doe, Jane")')
    canvas = len(header) > 3 and (("Student" in header[0] and "ID" in header[1])
                                  or (header[0] == "LastName" and header[1] == "FirstName"
                                      and "ID" in header[2]))
    roster = (_canvas if canvas else _flexjoint)(path, header, body)
    if not roster.students:
        raise UsageError(f"--roster: {path} has no students")
    return roster


def read_roster(path) -> list[tuple[str, int]]:
    """The roster's ``(student, seed)`` pairs, in file order.

    Parameters
    ----------
    path : str or Path
        The roster CSV (see :func:`read_class`).

    Returns
    -------
    list of (str, int)

    Raises
    ------
    flexjoint.core.validate.UsageError
        Anything :func:`read_class` refuses.
    """
    return [(s.student, s.seed) for s in read_class(path).students]
