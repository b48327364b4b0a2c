"""The gradebook export: ``python -m flexjoint export``.

::

    python -m flexjoint export grades.csv --roster roster.csv --format canvas --out canvas.csv

It turns the grades CSV of ``python -m flexjoint grade`` into one row per
roster student (in roster order) and one column per sheet, headed by the
sheet id. ``--format canvas`` writes a Canvas gradebook import file
(:data:`CANVAS_COLUMNS`, then the sheets; a second row ``Points Possible``);
``--format plain`` writes ``student``, the sheets and ``total``. A cell is
blank where the student handed nothing in for that sheet; an ``error:`` row
counts as its score (0), since something was handed in. Two rows of one
student and sheet give the higher score and one warning line. One bad row
never stops the export: a row of a student the roster lacks, with a score
that is not a number or a sheet the bank does not know is left out with a
warning line (its cell stays blank), and the rest of the class goes through.
"""

from __future__ import annotations

import csv
import io
import math
import sys
from dataclasses import dataclass
from pathlib import Path

from ..core.validate import UsageError
from ..exercises.questions import SHEETS
from ..exercises.sheets import read_roster
from .escape import csv_value, terminal_text
from .files import distinct_output, max_score, read_text, sheet_ids, write_csv

__all__ = ["CANVAS_COLUMNS", "ROSTER_COLUMNS", "GRADES_COLUMNS", "FORMATS", "POINTS_POSSIBLE",
           "Grade", "read_class", "read_grades", "gradebook", "gradebook_table",
           "add_arguments", "run"]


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
        as :func:`flexjoint.exercises.sheets.read_roster` derives it) and every other
        column of :data:`ROSTER_COLUMNS` (``""`` where absent).

    Raises
    ------
    flexjoint.core.validate.UsageError
        An unreadable file, an unknown column (the message lists the known
        ones), a row with more cells than the header, or anything
        :func:`~flexjoint.exercises.sheets.read_roster` refuses.
    """
    text = read_text(path, "--roster")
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


def read_grades(path, warn=None) -> list[Grade]:
    """The rows of a grades CSV written by ``python -m flexjoint grade``.

    Parameters
    ----------
    path : str or Path
        The CSV; it needs the columns :data:`GRADES_COLUMNS` (``seed``,
        ``max_score`` and ``submission`` are read when present).
    warn : callable, optional
        Called with one line per row left out: a score that is not a number,
        a sheet the question bank does not know. One bad row never stops the
        export; the rest of the class goes through.

    Returns
    -------
    list of Grade
        In file order, without the rows left out. A row whose status starts
        with ``error`` and whose score is blank scores 0.

    Raises
    ------
    flexjoint.core.validate.UsageError
        An unreadable file, missing columns, a file that is not valid CSV (the
        message names ``GRADES``).
    """
    warn = warn or (lambda line: None)
    text = read_text(path, "GRADES", bom=True)
    reader = csv.DictReader(io.StringIO(text))
    try:
        fields = reader.fieldnames or []
        missing = [c for c in GRADES_COLUMNS if c not in fields]
        if missing:
            raise UsageError(f"GRADES: {path} has no column(s) {', '.join(missing)}; a grades file "
                             f"of python -m flexjoint grade has {', '.join(GRADES_COLUMNS)}")
        out = []
        for raw in reader:
            n = reader.line_num
            row = {k: csv_value(v) if isinstance(v, str) else v for k, v in raw.items()}
            student, sheet = (row.get("student") or "").strip(), (row.get("sheet") or "").strip()
            status, score_text = row.get("status") or "", (row.get("score") or "").strip()
            score = _number(score_text)
            if score is None and not score_text and status.startswith("error"):
                score = 0.0
            who = f"{student or 'no student'}, {sheet or 'no sheet'}"
            if score is None:
                warn(f"warning: GRADES line {n} ({who}): score must be a number, got "
                     f"{score_text[:40]!r}; the row is left out, so its cell is blank (a blank "
                     "over a grade already in Canvas removes it)")
                continue
            if sheet and sheet not in SHEETS:
                warn(f"warning: GRADES line {n} ({who}): sheet {sheet[:40]!r} is not in the "
                     f"question bank (known sheets: {', '.join(SHEETS)}); the row is left out")
                continue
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
        Called with one line per warning: rows of students the roster lacks
        (left out), a student who handed in a sheet more than once (the
        higher score counts), a row graded as another variant than the roster
        issued, a ``max_score`` that differs from the question bank's, rows
        that name no student or no sheet.

    Returns
    -------
    dict
        student -> {sheet: score}; a sheet the student handed nothing in for
        is absent.
    """
    warn = warn or (lambda line: None)
    issued = {s["student"]: s["seed"] for s in students}
    strangers = [g for g in grades if g.student and g.student not in issued]
    if strangers:
        names = list(dict.fromkeys(g.student[:40] for g in strangers))
        warn(f"warning: {len(strangers)} row(s) name students not in the roster ("
             + ", ".join(map(repr, names[:10])) + (", ..." if len(names) > 10 else "")
             + f"; first at line {strangers[0].line}); they are left out: check who handed "
               "them in")
    grades = [g for g in grades if not (g.student and g.student not in issued)]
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
            if g.max_score is not None and g.max_score != max_score(sheet):
                bank_max.setdefault(sheet, g.max_score)
    for sheet, stated in bank_max.items():
        warn(f"warning: the grades give {sheet} a max_score of {_score(stated)}, the question bank "
             f"{max_score(sheet)}; Points Possible is the bank's")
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
                + [max_score(s) for s in sheets]]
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


def add_arguments(parser):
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


def run(args) -> int:
    """Write the gradebook of a grades CSV for the roster's students.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``export`` (see :func:`add_arguments`).

    Returns
    -------
    int
        0 (warnings go to stderr). Bad input raises
        :class:`flexjoint.core.validate.UsageError`; nothing is written then.
    """
    if args.format not in FORMATS:
        raise UsageError(f"--format must be one of {', '.join(FORMATS)}, got {args.format!r}")
    chosen = sheet_ids(args.sheet) if args.sheet else None
    out = distinct_output(args.out, **{"--roster": args.roster, "GRADES": args.grades})
    students = read_class(args.roster)

    def warn(line):
        print(terminal_text(line), file=sys.stderr, flush=True)

    grades = read_grades(args.grades, warn)
    sheets = chosen or [s for s in SHEETS if any(g.sheet == s for g in grades)]
    book = gradebook(grades, students, sheets, warn)
    write_csv(out, gradebook_table(book, students, sheets, args.format))
    print(terminal_text(f"wrote the {args.format} gradebook of {len(students)} students and "
                        f"{len(sheets)} sheet(s) to {out}"))
    return 0
