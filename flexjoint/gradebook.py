"""Instructor tools: the answer key of a class, and the gradebook for Canvas.

Two subcommands live here (:data:`KEY` and :data:`EXPORT` in
:data:`flexjoint.cli.COMMANDS`)::

    python -m flexjoint key --roster roster.csv --out key.csv      # every student's answers
    python -m flexjoint key --roster roster.csv --student ada      # one student, as a table
    python -m flexjoint export grades.csv --roster roster.csv --format canvas --out canvas.csv

**The key** has one row per student, sheet and question (:data:`KEY_COLUMNS`):
the expected answer of the variant issued to that student, computed by
:func:`flexjoint.checks.make_key` exactly as the grader computes it. The roster
is read by :func:`flexjoint.sheets.read_roster`, as ``build-exercises
--roster`` reads it, so each row's ``seed`` is the variant the student was
issued. Numbers are written with ``repr`` (they read back as the same float),
a choice as its option text, a function question as JSON: a list of pairs
``[inputs, expected output]``, one per call the grader makes. Without a roster
the key is the standard variant (seed 0) and the ``student`` column is empty.

**The export** turns the grades CSV of ``python -m flexjoint grade`` into one
row per roster student (in roster order) and one column per sheet, headed by
the sheet id. ``--format canvas`` writes a Canvas gradebook import file
(:data:`CANVAS_COLUMNS`, then the sheets; a second row ``Points Possible``);
``--format plain`` writes ``student``, the sheets and ``total``. A cell is
blank where the student handed nothing in for that sheet; an ``error:`` row
counts as its score (0), since something was handed in. Two rows of one
student and sheet give the higher score and one warning line.

Every file written goes through a temporary file in the same folder and
:func:`os.replace`, so a reader never sees half a file; nothing is written
when the input is bad. Bad input raises :class:`flexjoint._checks.UsageError`
(one line, exit status 2) naming the option or file.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, NamedTuple

from ._checks import UsageError
from .answers import number_text
from .checks import Key, make_key
from .questions import SHEETS
from .sheets import read_roster

__all__ = ["KEY_COLUMNS", "CANVAS_COLUMNS", "ROSTER_COLUMNS", "GRADES_COLUMNS", "FORMATS",
           "KeyEntry", "Grade", "Subcommand", "answer_key", "key_row", "key_table",
           "read_class", "read_grades", "gradebook", "gradebook_table",
           "write_csv", "add_key_arguments", "run_key", "add_export_arguments", "run_export",
           "KEY", "EXPORT"]

#: Columns of the answer key CSV.
KEY_COLUMNS = ["student", "sheet", "seed", "question", "points", "expected", "unit", "rtol", "atol"]

#: Canvas's student columns, each with the roster column it is filled from.
CANVAS_COLUMNS = {"Student": "name", "ID": "id", "SIS User ID": "sis_user_id",
                  "SIS Login ID": "sis_login_id", "Section": "section"}

#: Columns a roster may have (``student`` -- or ``student_id`` -- and ``seed`` as for
#: ``build-exercises``; the others are copied into the Canvas file).
ROSTER_COLUMNS = ("student", "student_id", "seed", "name", "id", "sis_user_id", "sis_login_id",
                  "section")

#: Columns of the grades CSV the export reads (``python -m flexjoint grade`` writes them).
GRADES_COLUMNS = ("student", "sheet", "status", "score")

#: ``--format`` values of ``export``.
FORMATS = ("canvas", "plain")

#: First cell of the Canvas file's second row.
POINTS_POSSIBLE = "Points Possible"


# -- shared -------------------------------------------------------------------------------------
def _sheet_ids(given) -> list[str]:
    """The ``--sheet`` ids in the bank's order (all sheets when none is given)."""
    if not given:
        return list(SHEETS)
    unknown = [s for s in dict.fromkeys(given) if s not in SHEETS]
    if unknown:
        raise UsageError(f"--sheet: unknown sheet {', '.join(map(repr, unknown))}; "
                         f"known sheets: {', '.join(SHEETS)}")
    return [s for s in SHEETS if s in given]


def _max_score(sheet_id: str) -> int:
    return sum(q.points for q in SHEETS[sheet_id].questions)


def _text(path, option: str, bom: bool = False) -> str:
    """A file's UTF-8 text; `bom` accepts (and drops) a leading byte-order mark."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise UsageError(f"{option}: cannot read {path}: {exc.strerror}") from None
    try:
        text = data.decode("utf-8-sig" if bom else "utf-8")
    except UnicodeDecodeError:
        raise UsageError(f"{option}: {path} is not UTF-8 text (save it as a UTF-8 CSV)") from None
    if text.startswith("\ufeff"):
        raise UsageError(f"{option}: {path} starts with a byte-order mark (Excel's 'CSV UTF-8'); "
                         "save it as a plain UTF-8 CSV, as build-exercises reads it")
    return text


def _roster(path) -> list[tuple[str, int]]:
    """The roster's (student, seed) pairs, read as ``build-exercises --roster`` reads them."""
    _text(path, "--roster")  # an unreadable or non-UTF-8 file: a message naming --roster
    return read_roster(Path(path))


def _distinct_output(out, **inputs) -> Path:
    """``--out`` as a Path, refused when it is one of the input files."""
    target = Path(out)
    for option, path in inputs.items():
        if path is not None and target.resolve() == Path(path).resolve():
            raise UsageError(f"--out {out} is the {option} file; write somewhere else")
    return target


def write_csv(path, rows) -> None:
    """Write rows to a CSV file atomically (a temporary file, then :func:`os.replace`).

    Parent folders are created; the file is UTF-8, quoted by the :mod:`csv`
    module where a cell needs it (commas, quotes, line breaks).

    Parameters
    ----------
    path : str or Path
        The file (``--out``).
    rows : iterable of list
        The rows, the header first.

    Raises
    ------
    flexjoint._checks.UsageError
        The file cannot be written (the message names ``--out``); nothing is
        left behind.
    """
    path = Path(path)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as fh:
            csv.writer(fh).writerows(rows)
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        raise UsageError(f"--out: cannot write {path}: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


class Subcommand(NamedTuple):
    """A subcommand's two functions, as :func:`flexjoint.cli.main` calls them.

    Attributes
    ----------
    add_arguments : callable
        ``add_arguments(parser)`` adds the options to the subcommand's parser.
    run : callable
        ``run(args) -> int`` runs it with the parsed options.
    """

    add_arguments: Callable
    run: Callable


# -- the answer key -------------------------------------------------------------------------
@dataclass(frozen=True)
class KeyEntry:
    """One question's key for one student's variant.

    Attributes
    ----------
    student : str
        The roster's student id; ``""`` for the standard variant.
    sheet : str
        The sheet id.
    seed : int
        The variant (0: the standard numbers).
    question : flexjoint.questions.Question
    key : flexjoint.checks.Key
        What the grader checks the answer against (:func:`flexjoint.checks.make_key`).
    """

    student: str
    sheet: str
    seed: int
    question: object
    key: Key


def answer_key(students, sheets=None) -> list[KeyEntry]:
    """Every question's key for each student's variant.

    Parameters
    ----------
    students : list of (str, int)
        ``(student, seed)`` pairs, as :func:`flexjoint.sheets.read_roster`
        returns them; ``[("", 0)]`` for the standard variant.
    sheets : list of str, optional
        Sheet ids, in the order wanted; every sheet of the bank by default.

    Returns
    -------
    list of KeyEntry
        Student by student, sheet by sheet, question by question.

    Raises
    ------
    ValueError
        The question bank could not compute an answer (names the sheet,
        question and seed).
    """
    out = []
    for student, seed in students:
        for sid in (list(SHEETS) if sheets is None else sheets):
            params = SHEETS[sid].params(seed)
            for q in SHEETS[sid].questions:
                try:
                    key = make_key(q, params)
                except Exception as exc:  # a bug in the bank: say where, in one line
                    raise ValueError(f"sheet {sid}, question {q.id}, seed {seed}: the question "
                                     f"bank could not compute the answer "
                                     f"({type(exc).__name__}: {exc})") from None
                out.append(KeyEntry(student, sid, seed, q, key))
    return out


def _json_default(value):
    if hasattr(value, "item"):  # numpy scalars
        return value.item()
    raise TypeError(f"cannot write {type(value).__name__} in the key")


def _full(x) -> str:
    """A number as ``repr`` writes it: it reads back as the same float."""
    return repr(float(x)) if isinstance(x, float) else str(x)


def key_row(entry: KeyEntry) -> list:
    """The answer key CSV row of one entry, in :data:`KEY_COLUMNS` order.

    Parameters
    ----------
    entry : KeyEntry

    Returns
    -------
    list
        ``expected`` is ``repr`` of the float for a number question, the option
        text for a choice, and for a function question JSON text: a list of
        ``[inputs, expected output]`` pairs. ``rtol`` and ``atol`` (``repr``)
        are blank for a choice question.
    """
    q, key = entry.question, entry.key
    if q.kind == "function":
        pairs = [[list(args), out] for args, out in zip(key.inputs, key.expected)]
        expected = json.dumps(pairs, default=_json_default)
    elif q.kind == "choice":
        expected = str(key.expected)
    else:
        expected = _full(float(key.expected))
    tol = ["", ""] if q.kind == "choice" else [_full(float(q.rtol)), _full(float(q.atol))]
    return [entry.student, entry.sheet, entry.seed, q.id, q.points, expected, q.unit, *tol]


def _short(value) -> str:
    """A value to 6 significant figures (lists item by item)."""
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_short(v) for v in value) + "]"
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return number_text(float(value))
    return str(value)


def _shown(entry: KeyEntry) -> str:
    q, key = entry.question, entry.key
    if q.kind == "function":
        n = len(key.inputs)
        if not n:
            return "0 checked calls"
        args = ", ".join(_short(a) for a in key.inputs[0])
        return (f"{n} checked call{'s' if n != 1 else ''}; first: {q.id}({args}) -> "
                f"{_short(key.expected[0])}")
    return _short(key.expected)


def key_table(entries) -> str:
    """The answer key as a readable table: one block per student and sheet.

    Parameters
    ----------
    entries : list of KeyEntry
        From :func:`answer_key`.

    Returns
    -------
    str
        Aligned columns ``question, points, unit, rtol, atol, expected``;
        numbers to 6 significant figures, a function question as ``N checked
        calls`` and its first call. (The CSV of :func:`key_row` keeps every
        digit.)
    """
    head = ["question", "points", "unit", "rtol", "atol", "expected"]
    cells = {}
    for e in entries:
        q = e.question
        tol = ["", ""] if q.kind == "choice" else [f"{q.rtol:g}", f"{q.atol:g}"]
        cells[id(e)] = [q.id, str(q.points), q.unit, *tol, _shown(e)]
    widths = [max([len(h)] + [len(c[i]) for c in cells.values()]) for i, h in enumerate(head)]

    def line(row):
        return "  " + "  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip()

    lines, block = [], None
    for e in entries:
        if block is None or block[0] != e.student:
            if lines:
                lines.append("")
            lines.append(f"Answer key for student {e.student}" if e.student
                         else "Answer key, standard variant")
        if block != (e.student, e.sheet):
            block = (e.student, e.sheet)
            lines += ["", f"{e.sheet} (seed {e.seed}, {_max_score(e.sheet)} points)", line(head)]
        lines.append(line(cells[id(e)]))
    return "\n".join(lines)


def add_key_arguments(parser):
    """Add the ``key`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``key`` subparser; gets ``--roster``, ``--out``, ``--student`` and
        ``--sheet`` (repeatable).
    """
    parser.add_argument("--roster", default=None, metavar="CSV",
                        help="the roster given to build-exercises --roster: one key per student "
                             "(default: the standard variant)")
    parser.add_argument("--out", default=None, metavar="CSV",
                        help="write the key as CSV here (default: print it as a table)")
    parser.add_argument("--student", default=None, metavar="ID",
                        help="only this roster student")
    parser.add_argument("--sheet", action="append", default=None, metavar="ID",
                        help=f"only this sheet (repeatable): {', '.join(SHEETS)}")


def run_key(args) -> int:
    """Write (or print) the answer key the options ask for.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``key`` (see :func:`add_key_arguments`).

    Returns
    -------
    int
        0. Bad options raise :class:`flexjoint._checks.UsageError`.
    """
    sheets = _sheet_ids(args.sheet)
    if args.roster is None:
        if args.student is not None:
            raise UsageError("--student needs --roster CSV (a student's variant comes from the "
                             "roster)")
        students = [("", 0)]
    else:
        students = _roster(args.roster)
        if args.student is not None:
            students = [(s, seed) for s, seed in students if s == args.student.strip()]
            if not students:
                raise UsageError(f"--student: {args.student!r} is not in the roster {args.roster}")
    out = None if args.out is None else _distinct_output(args.out, **{"--roster": args.roster})
    try:
        entries = answer_key(students, sheets)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if out is None:
        print(key_table(entries))
        return 0
    write_csv(out, [KEY_COLUMNS] + [key_row(e) for e in entries])
    per = sum(len(SHEETS[s].questions) for s in sheets)
    print(f"wrote {len(entries)} rows ({len(students)} student{'s' if len(students) != 1 else ''}"
          f" x {per} questions) to {out}")
    return 0


# -- the gradebook export ---------------------------------------------------------------------
def read_class(path) -> list[dict]:
    """The roster's students with their Canvas details, in roster order.

    Parameters
    ----------
    path : str or Path
        The roster CSV: a ``student`` column (optional ``seed``), as for
        ``build-exercises --roster``, and any of ``name, id, sis_user_id,
        sis_login_id, section``.

    Returns
    -------
    list of dict
        One per student: ``student`` (the id), ``seed`` (the issued variant,
        as :func:`flexjoint.sheets.read_roster` derives it) and every other
        column of :data:`ROSTER_COLUMNS` (``""`` where absent).

    Raises
    ------
    flexjoint._checks.UsageError
        An unreadable file, an unknown column (the message lists the known
        ones), a row with more cells than the header, or anything
        :func:`~flexjoint.sheets.read_roster` refuses.
    """
    text = _text(path, "--roster")
    students = read_roster(Path(path))
    reader = csv.DictReader(io.StringIO(text))
    unknown = [c for c in reader.fieldnames or () if c not in ROSTER_COLUMNS]
    if unknown:
        raise UsageError(f"--roster: {path} has unknown column(s) {', '.join(map(repr, unknown))}; "
                         f"known columns: {', '.join(ROSTER_COLUMNS)}")
    rows = []
    for row in reader:
        if None in row:
            raise UsageError(f"--roster: {path} line {reader.line_num} has more cells than the "
                             'header (quote a name with a comma: "Doe, Jane")')
        rows.append(row)
    out = []
    for (student, seed), row in zip(students, rows, strict=True):
        details = {c: (row.get(c) or "").strip() for c in ROSTER_COLUMNS}
        out.append({**details, "student": student, "seed": seed})
    return out


@dataclass(frozen=True)
class Grade:
    """One row of the grades CSV, as the export reads it.

    Attributes
    ----------
    line : int
        Its line in the file (for messages).
    submission : str
    student : str
    sheet : str
    status : str
    score : float
    seed : int or None
        The variant it was graded as (None when blank).
    max_score : float or None
    """

    line: int
    submission: str
    student: str
    sheet: str
    status: str
    score: float
    seed: int | None = None
    max_score: float | None = None


def _number(text: str):
    try:
        x = float(text)
    except ValueError:
        return None
    return x if math.isfinite(x) else None


def read_grades(path) -> list[Grade]:
    """The rows of a grades CSV written by ``python -m flexjoint grade``.

    Parameters
    ----------
    path : str or Path
        The CSV; it needs the columns :data:`GRADES_COLUMNS` (``seed``,
        ``max_score`` and ``submission`` are read when present).

    Returns
    -------
    list of Grade
        In file order. A row whose status starts with ``error`` and whose
        score is blank scores 0.

    Raises
    ------
    flexjoint._checks.UsageError
        An unreadable file, missing columns, a score that is not a number, a
        sheet the question bank does not know (the message names ``GRADES``).
    """
    text = _text(path, "GRADES", bom=True)
    reader = csv.DictReader(io.StringIO(text))
    try:
        fields = reader.fieldnames or []
        missing = [c for c in GRADES_COLUMNS if c not in fields]
        if missing:
            raise UsageError(f"GRADES: {path} has no column(s) {', '.join(missing)}; a grades file "
                             f"of python -m flexjoint grade has {', '.join(GRADES_COLUMNS)}")
        out = []
        for row in reader:
            n = reader.line_num
            student, sheet = (row.get("student") or "").strip(), (row.get("sheet") or "").strip()
            status, score_text = row.get("status") or "", (row.get("score") or "").strip()
            score = _number(score_text)
            if score is None and not score_text and status.startswith("error"):
                score = 0.0
            if score is None:
                raise UsageError(f"GRADES: {path} line {n}: score must be a number, "
                                 f"got {score_text!r}")
            if sheet and sheet not in SHEETS:
                raise UsageError(f"GRADES: {path} line {n}: sheet {sheet!r} is not in the question "
                                 f"bank; known sheets: {', '.join(SHEETS)}")
            seed = (row.get("seed") or "").strip()
            out.append(Grade(n, row.get("submission") or "", student, sheet, status, score,
                             int(seed) if seed.isdigit() else None,
                             _number((row.get("max_score") or "").strip())))
    except csv.Error as exc:
        raise UsageError(f"GRADES: {path} line {reader.line_num} is not valid CSV ({exc})") from None
    return out


def gradebook(grades, students, sheets, warn=None) -> dict:
    """Each roster student's score per sheet.

    Parameters
    ----------
    grades : list of Grade
        From :func:`read_grades`.
    students : list of dict
        From :func:`read_class` (``student`` and ``seed`` are used).
    sheets : list of str
        The sheet ids wanted; rows of other sheets are left out.
    warn : callable, optional
        Called with one line per warning: a student who handed in a sheet more
        than once (the higher score counts), a row graded as another variant
        than the roster issued, a ``max_score`` that differs from the question
        bank's, rows that name no student or no sheet.

    Returns
    -------
    dict
        student -> {sheet: score}; a sheet the student handed nothing in for
        is absent.

    Raises
    ------
    ValueError
        Students in the grades that are not in the roster (all named).
    """
    warn = warn or (lambda line: None)
    issued = {s["student"]: s["seed"] for s in students}
    strangers = list(dict.fromkeys(g.student for g in grades if g.student and g.student not in issued))
    if strangers:
        raise ValueError(f"student(s) not in the roster: {', '.join(strangers)}")
    orphans = [g for g in grades if not (g.student and g.sheet)]
    if orphans:
        warn(f"warning: {len(orphans)} row(s) name no student or no sheet (line {orphans[0].line}: "
             f"{orphans[0].submission or '?'}: {orphans[0].status[:60]}); they are left out of "
             "the gradebook")
    groups = {}
    for g in grades:
        if g.student and g.sheet in sheets:
            groups.setdefault((g.student, g.sheet), []).append(g)
    book = {s["student"]: {} for s in students}
    bank_max = {}
    for (student, sheet), rows in groups.items():
        best = max(rows, key=lambda g: g.score)
        book[student][sheet] = best.score
        if len(rows) > 1:
            warn(f"warning: student {student} handed in {sheet} {len(rows)} times ("
                 + ", ".join(g.submission or f"line {g.line}" for g in rows)
                 + f"); the gradebook takes the higher score, {_score(best.score)}")
        for g in rows:
            if g.seed is not None and g.seed != issued[student]:
                warn(f"warning: line {g.line}: {student}'s {sheet} was graded as seed {g.seed}, "
                     f"but the roster issued seed {issued[student]}; grade it again with "
                     "--roster")
            if g.max_score is not None and g.max_score != _max_score(sheet):
                bank_max.setdefault(sheet, g.max_score)
    for sheet, stated in bank_max.items():
        warn(f"warning: the grades give {sheet} a max_score of {_score(stated)}, the question bank "
             f"{_max_score(sheet)}; Points Possible is the bank's")
    return book


def _score(x) -> str:
    """A score as a CSV cell: ``7`` for 7.0, ``2.5`` for 2.5, blank for None."""
    if x is None:
        return ""
    return str(int(x)) if float(x).is_integer() else repr(float(x))


def gradebook_table(book, students, sheets, fmt: str = "canvas") -> list[list]:
    """The gradebook file, row by row.

    Parameters
    ----------
    book : dict
        From :func:`gradebook`.
    students : list of dict
        From :func:`read_class`; one row each, in its order.
    sheets : list of str
        One column per sheet, headed by its id.
    fmt : {"canvas", "plain"}, default "canvas"
        ``canvas``: the header (:data:`CANVAS_COLUMNS`, then the sheets), a
        ``Points Possible`` row (each sheet's maximum score), then the students;
        ``Student`` is the roster's ``name`` (the student id when the roster
        has no names). ``plain``: ``student``, the sheets and ``total`` (the
        sum of the scores, 0 when nothing was handed in).

    Returns
    -------
    list of list
        A sheet's cell is blank where the student handed nothing in.

    Raises
    ------
    ValueError
        An unknown `fmt`.
    """
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    named = any(s["name"] for s in students)
    if fmt == "canvas":
        rows = [list(CANVAS_COLUMNS) + list(sheets),
                [POINTS_POSSIBLE] + [""] * (len(CANVAS_COLUMNS) - 1)
                + [_max_score(s) for s in sheets]]
    else:
        rows = [["student"] + list(sheets) + ["total"]]
    for s in students:
        scores = book[s["student"]]
        cells = [_score(scores.get(sheet)) for sheet in sheets]
        if fmt == "canvas":
            who = [s[col] for col in CANVAS_COLUMNS.values()]
            if not named:
                who[0] = s["student"]
            rows.append(who + cells)
        else:
            rows.append([s["student"]] + cells
                        + [_score(sum(scores.get(sheet, 0.0) for sheet in sheets))])
    return rows


def add_export_arguments(parser):
    """Add the ``export`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``export`` subparser; gets the ``GRADES`` file, ``--roster``,
        ``--format``, ``--out`` and ``--sheet`` (repeatable).
    """
    parser.add_argument("grades", metavar="GRADES", help="the grades CSV of python -m flexjoint grade")
    parser.add_argument("--roster", required=True, metavar="CSV",
                        help="the roster: 'student' (optional 'seed') and any of name, id, "
                             "sis_user_id, sis_login_id, section; one row per student, in its order")
    parser.add_argument("--format", default="canvas", metavar="{canvas,plain}",
                        help="canvas: a Canvas gradebook import file (default); plain: student, "
                             "one column per sheet, total")
    parser.add_argument("--out", required=True, metavar="CSV", help="the gradebook file to write")
    parser.add_argument("--sheet", action="append", default=None, metavar="ID",
                        help="a sheet column (repeatable; default: every sheet the grades have)")


def run_export(args) -> int:
    """Write the gradebook of a grades CSV for the roster's students.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``export`` (see :func:`add_export_arguments`).

    Returns
    -------
    int
        0 (warnings go to stderr). Bad input raises
        :class:`flexjoint._checks.UsageError`; nothing is written then.
    """
    if args.format not in FORMATS:
        raise UsageError(f"--format must be one of {', '.join(FORMATS)}, got {args.format!r}")
    chosen = _sheet_ids(args.sheet) if args.sheet else None
    out = _distinct_output(args.out, **{"--roster": args.roster, "GRADES": args.grades})
    students = read_class(args.roster)
    grades = read_grades(args.grades)
    sheets = chosen or [s for s in SHEETS if any(g.sheet == s for g in grades)]
    try:
        book = gradebook(grades, students, sheets,
                         warn=lambda line: print(line, file=sys.stderr, flush=True))
    except ValueError as exc:
        raise UsageError(f"GRADES: {args.grades}: {exc} (--roster {args.roster})") from None
    write_csv(out, gradebook_table(book, students, sheets, args.format))
    print(f"wrote the {args.format} gradebook of {len(students)} students and {len(sheets)} "
          f"sheet(s) to {out}")
    return 0


#: ``python -m flexjoint key``.
KEY = Subcommand(add_key_arguments, run_key)
#: ``python -m flexjoint export``.
EXPORT = Subcommand(add_export_arguments, run_export)
