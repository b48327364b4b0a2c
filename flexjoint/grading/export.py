"""The gradebook export: ``python -m flexjoint export``.

::

    python -m flexjoint export grades.csv --roster roster.csv --out canvas.csv
    python -m flexjoint export grades.csv --roster canvas-export.csv --sheet 01_coupling \\
        --assignment 01_coupling="Homework 1" --out canvas.csv

It turns the grades CSV of ``python -m flexjoint grade`` into one row per
roster student (in roster order) and one column per sheet. ``--format canvas``
(the default) writes a Canvas gradebook import file: Canvas's student columns
(:data:`CANVAS_COLUMNS`), one column per sheet, and a second row ``Points
Possible`` (each sheet's maximum score). Canvas matches a column to an
assignment only by its exact title or by ``Title (id)``, so each sheet's header
is (:func:`assignment_headers`): the ``--assignment SHEET=TITLE`` given for it,
written ``Title (id)`` when the roster is Canvas's own gradebook export with one
column of that title; else the export's column titled like the sheet (its id or
its title); else the sheet id. The command prints which sheet went to which
header. ``--format plain`` writes ``student``, the sheets and ``total``.

Nothing handed in (``--missing``, :data:`MISSING`): ``omit`` (the default)
leaves the student's row out, so Canvas keeps whatever it has for them; a
Canvas row cannot leave out one cell, so when a student handed in some of the
exported sheets but not others, the other cells hold what the roster -- Canvas's
own gradebook export -- holds there (Canvas sees no change); with a roster that
is not Canvas's export the export stops and says so (export one sheet at a
time, or choose). ``zero`` writes 0 (over a grade Canvas has, too);
``blank`` writes an empty cell, which **removes** a grade Canvas has. An
``error:`` row counts as its score (0), since something was handed in. Two rows
of one student and sheet give the one the grades CSV counts (``grade
--duplicates``: the higher score unless ``latest`` was chosen) and one warning
line. One bad
row never stops the export: a row of a student the roster lacks, with a score
that is not a number or a sheet the bank does not know is left out with a
warning line, and the rest of the class goes through.
"""

from __future__ import annotations

import csv
import io
import math
import sys
from dataclasses import dataclass

from ..core.validate import UsageError
from ..exercises.questions import SHEETS
from ..exercises.roster import (
    CANVAS_RESERVED,
    CANVAS_STUDENT_COLUMNS,
    CANVAS_TOTALS,
    title_and_id,
)
from .escape import csv_cell, csv_value, terminal_text
from .files import (
    distinct_output,
    max_score,
    read_class,
    read_text,
    sheet_ids,
    write_csv,
)
from .manual import has_pending
from .results import counted

__all__ = ["CANVAS_COLUMNS", "GRADES_COLUMNS", "FORMATS", "MISSING", "POINTS_POSSIBLE", "Grade",
           "read_grades", "gradebook", "parse_assignments", "assignment_headers",
           "gradebook_table", "add_arguments", "run"]


#: Canvas's student columns, each with the roster field it is filled from.
CANVAS_COLUMNS = CANVAS_STUDENT_COLUMNS
#: Columns of the grades CSV the export reads (``python -m flexjoint grade`` writes them).
GRADES_COLUMNS = ("student", "sheet", "status", "score")
#: ``--format`` values of ``export``.
FORMATS = ("canvas", "plain")
#: ``--missing`` values: what a sheet a student handed nothing in for becomes (default first).
MISSING = ("omit", "blank", "zero")
#: First cell of the Canvas file's second row.
POINTS_POSSIBLE = "Points Possible"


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
    counted : bool
        False for a duplicate that ``grade --duplicates`` left out (its note).
    """

    line: int
    submission: str
    student: str
    sheet: str
    status: str
    score: float
    seed: int | None = None
    max_score: float | None = None
    counted: bool = True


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
    text = read_text(path, "GRADES")
    reader = csv.DictReader(io.StringIO(text))
    try:
        fields = reader.fieldnames or []
        missing = [c for c in GRADES_COLUMNS if c not in fields]
        if missing:
            raise UsageError(f"GRADES: {path} has no column(s) {', '.join(missing)}; a grades file "
                             f"of python -m flexjoint grade has {', '.join(GRADES_COLUMNS)}")
        out, pending = [], []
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
                     f"{score_text[:40]!r}; the row is left out, as if nothing was handed in "
                     "(--missing: omit leaves Canvas's grade, zero writes 0, blank removes it)")
                continue
            if sheet and sheet not in SHEETS:
                warn(f"warning: GRADES line {n} ({who}): sheet {sheet[:40]!r} is not in the "
                     f"question bank (known sheets: {', '.join(SHEETS)}); the row is left out")
                continue
            if has_pending(row.get("note")):
                pending.append(row.get("submission") or who)
            seed = (row.get("seed") or "").strip()
            out.append(Grade(n, row.get("submission") or "", student, sheet, status, score,
                             int(seed) if seed.isdigit() else None,
                             _number((row.get("max_score") or "").strip()), counted(row)))
    except csv.Error as exc:
        raise UsageError(f"GRADES: {path} line {reader.line_num} is not valid CSV ({exc})") from None
    if pending:
        shown = ", ".join(pending[:3]) + (", ..." if len(pending) > 3 else "")
        warn(f"warning: {len(pending)} submission(s) still have questions to mark by hand, so "
             f"their score counts only what is marked ({shown}): python -m flexjoint manual "
             f"{path} --out marks.html, then --merge the marks")
    return out


def gradebook(grades, students, sheets, warn=None) -> dict:
    """Each roster student's score per sheet.

    Parameters
    ----------
    grades : list of Grade
        From :func:`read_grades`.
    students : sequence of flexjoint.exercises.roster.Student
        The roster's students (``student`` and ``seed`` are used).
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
    issued = {s.student: s.seed for s in students}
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
    book = {s.student: {} for s in students}
    bank_max = {}
    for (student, sheet), rows in groups.items():
        counting = [g for g in rows if g.counted] or rows
        best = max(counting, key=lambda g: g.score)
        book[student][sheet] = best.score
        if len(rows) > 1:
            warn(f"warning: student {student} handed in {sheet} {len(rows)} times ("
                 + ", ".join(g.submission or f"line {g.line}" for g in rows)
                 + ("); the gradebook takes the higher score" if len(counting) == len(rows) else
                    "); the gradebook takes the one the grades count (grade --duplicates)")
                 + f", {_score(best.score)}")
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


def parse_assignments(values) -> dict:
    """The ``--assignment SHEET=TITLE`` values, by sheet.

    Parameters
    ----------
    values : list of str or None
        As given on the command line.

    Returns
    -------
    dict
        sheet id -> the title as given (stripped).

    Raises
    ------
    flexjoint.core.validate.UsageError
        A value without ``=``, an unknown sheet id (named), an empty title, a sheet
        given twice, a title Canvas would not read as an assignment's header (one of
        its student columns or totals, or one that starts like a formula and has no
        ``(id)``).
    """
    out = {}
    for value in values or ():
        sheet, eq, title = value.partition("=")
        sheet, title = sheet.strip(), title.strip()
        if not eq:
            raise UsageError(f"--assignment {value!r}: give SHEET=TITLE, e.g. "
                             '--assignment 01_coupling="Homework 1"')
        if sheet not in SHEETS:
            raise UsageError(f"--assignment: unknown sheet {sheet!r}; known sheets: "
                             f"{', '.join(SHEETS)}")
        if not title:
            raise UsageError(f"--assignment {sheet}: the title is empty")
        if sheet in out:
            raise UsageError(f"--assignment {sheet}: given twice ({out[sheet]!r} and {title!r})")
        _check_header(sheet, title)
        out[sheet] = title
    return out


def _check_header(sheet: str, header: str) -> None:
    """Refuse a header Canvas could not match to an assignment."""
    aid = title_and_id(header)[1]
    if header in CANVAS_RESERVED:
        raise UsageError(f"--assignment {sheet}: {header!r} is one of Canvas's student columns")
    if CANVAS_TOTALS.search(header):
        raise UsageError(f"--assignment {sheet}: Canvas reads past a column whose header holds "
                         f"{CANVAS_TOTALS.search(header).group()!r} (its own totals); choose "
                         "another title")
    if aid is None and csv_cell(header) != header:
        raise UsageError(f"--assignment {sheet}: {header!r} starts like a spreadsheet formula, so "
                         "the file would hold it with a leading ' and Canvas would not match it; "
                         "give it as 'Title (id)' with the assignment's Canvas id")


def assignment_headers(sheets, given, roster, warn=None) -> dict:
    """Each sheet's header in the Canvas file, and how it was chosen.

    Parameters
    ----------
    sheets : list of str
        The sheets exported.
    given : dict
        From :func:`parse_assignments`.
    roster : flexjoint.exercises.roster.Roster
        The roster; when it is a Canvas gradebook export its assignment columns
        are matched.
    warn : callable, optional
        Called with one line per warning: a title the Canvas roster has no
        column of (Canvas would create an assignment), a sheet the Canvas roster
        has no column for, a column whose Points Possible differs from the
        sheet's maximum score.

    Returns
    -------
    dict
        sheet -> (header, how): `header` is what Canvas will match (``Title
        (id)`` when the id is known, else the exact title); `how` says why, in
        words.

    Raises
    ------
    flexjoint.core.validate.UsageError
        A title that several columns of the Canvas roster carry, a header Canvas
        would not read as an assignment, two sheets given one header.
    """
    columns = roster.assignments if roster.canvas else ()
    out, warnings = {}, []
    for sheet in sheets:
        wanted = given.get(sheet)
        aid = title_and_id(wanted)[1] if wanted else None
        if aid is not None:
            found = [c for c in columns if c.id == aid]
        elif wanted:
            found = [c for c in columns if c.title.strip() == wanted]
        else:
            found = [c for c in columns if c.title.strip() in (sheet, SHEETS[sheet].title)]
        if len(found) > 1:
            raise UsageError(f"{'--assignment ' if wanted else ''}{sheet}: the roster has "
                             f"{len(found)} Canvas columns titled {found[0].title!r} (ids "
                             f"{', '.join(c.id for c in found)}); give --assignment "
                             f'{sheet}="{found[0].title} (ID)" with the one you mean')
        most = _score(max_score(sheet))
        if found:
            header = found[0].header
            how = (f"the roster's Canvas column{'' if wanted else ' titled like the sheet'}: "
                   f"Canvas matches it by its id, {found[0].id}")
            if found[0].points is not None and found[0].points != max_score(sheet):
                warnings.append(f"warning: the roster's column {header!r} has Points Possible "
                                f"{_score(found[0].points)}, sheet {sheet} gives at most {most} "
                                f"(the export's Points Possible row says {most}): check the "
                                "assignment's points in Canvas")
        elif wanted:
            header = wanted
            how = (f"--assignment: Canvas matches assignment {aid}" if aid is not None else
                   "--assignment: Canvas matches a published assignment of exactly this title, "
                   "or creates one")
            if roster.canvas:
                what = f"id {aid}" if aid is not None else f"the title {wanted!r}"
                warnings.append(f"warning: --assignment {sheet}: the roster (a Canvas export) "
                                f"has no column with {what}; Canvas creates a new assignment "
                                "unless the course has one the export did not list")
        else:
            header = sheet
            how = ("its sheet id: Canvas matches a published assignment of exactly this title, "
                   f'or creates one (--assignment {sheet}="TITLE" names yours)')
            if roster.canvas:
                warnings.append(f"warning: {sheet}: the roster (a Canvas export) has no column "
                                f"titled {sheet!r} or {SHEETS[sheet].title!r}; Canvas will "
                                f'create an assignment {sheet!r}: give --assignment {sheet}='
                                '"TITLE" for yours')
        out[sheet] = (header, how)
    seen = {}
    for sheet, (header, _) in out.items():
        key = title_and_id(header)[1] or header
        if key in seen:
            raise UsageError(f"--assignment: sheets {seen[key]} and {sheet} would both go to "
                             f"the Canvas column {header!r}")
        seen[key] = sheet
    for line in warnings if warn else ():
        warn(line)
    return out


def gradebook_table(book, students, sheets, fmt: str = "canvas", headers=None,
                    missing: str = "omit") -> list[list]:
    """The gradebook file, row by row.

    Parameters
    ----------
    book : dict
        From :func:`gradebook`.
    students : sequence of flexjoint.exercises.roster.Student
        The roster's students, in its order.
    sheets : list of str
        One column per sheet.
    fmt : {"canvas", "plain"}, default "canvas"
        ``canvas``: the header (:data:`CANVAS_COLUMNS`, then each sheet's header),
        a ``Points Possible`` row (each sheet's maximum score), then the students;
        ``Student`` is the roster's name (the student id when the roster has no
        names). ``plain``: ``student``, the sheet ids and ``total`` (the sum of
        the scores handed in), one row per roster student.
    headers : dict, optional
        sheet -> header of its Canvas column (default: the sheet id); from
        :func:`assignment_headers` (its pairs) or plain strings.
    missing : {"omit", "blank", "zero"}, default "omit"
        A sheet the student handed nothing in for: ``omit`` -- in the Canvas
        file, the student's row is left out when they handed in none of
        `sheets`, and when they handed in some, the cell holds what the
        roster (Canvas's own export) holds there, so Canvas sees no change
        (a blank cell in the plain file); ``blank`` -- an empty cell;
        ``zero`` -- ``0``.

    Returns
    -------
    list of list

    Raises
    ------
    ValueError
        An unknown `fmt` or `missing`; with ``omit`` in the Canvas file and a
        roster that is not Canvas's export, a student who handed in some of
        `sheets` but not all (a Canvas row cannot leave a cell out; the message
        names them).
    """
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    if missing not in MISSING:
        raise ValueError(f"missing must be one of {', '.join(MISSING)}, got {missing!r}")
    headers = {s: (h[0] if isinstance(h, tuple) else h) for s, h in (headers or {}).items()}
    gap = "0" if missing == "zero" else ""
    if fmt == "plain":
        return [["student"] + list(sheets) + ["total"]] + [
            [s.student] + [_score(book[s.student].get(sh)) or gap for sh in sheets]
            + [_score(sum(book[s.student].get(sh, 0.0) for sh in sheets))] for s in students]
    def kept(s, sh):
        """Under omit, the cell of a sheet `s` handed nothing in for: what Canvas's own export
        (the roster) holds there, so the import changes nothing; None without one."""
        return s.canvas_grade(headers.get(sh, sh)) if s.canvas_grades else None

    if missing == "omit":
        partial = [(s.student, [sh for sh in sheets if sh not in book[s.student]])
                   for s in students if 0 < len(set(sheets) & set(book[s.student])) < len(sheets)
                   and any(kept(s, sh) is None for sh in sheets if sh not in book[s.student])]
        if partial:
            shown = "; ".join(f"{who}: {', '.join(gone)}" for who, gone in partial[:3])
            raise ValueError(
                f"--missing omit: {len(partial)} student(s) handed in some of these sheets but "
                f"not all ({shown}{'; ...' if len(partial) > 3 else ''}); a row of a Canvas "
                "import file cannot leave one cell out, and a blank cell removes a grade Canvas "
                "has: export one sheet at a time (--sheet ID; who handed nothing in for it is "
                "left out), or give --missing zero (writes 0) or --missing blank")
    named = any(s.name for s in students)
    rows = [list(CANVAS_COLUMNS) + [headers.get(sh, sh) for sh in sheets],
            [POINTS_POSSIBLE] + [""] * (len(CANVAS_COLUMNS) - 1)
            + [_score(max_score(sh)) for sh in sheets]]
    for s in students:
        scores = book[s.student]
        if missing == "omit" and not any(sh in scores for sh in sheets):
            continue
        who = [getattr(s, field) for field in CANVAS_COLUMNS.values()]
        if not named:
            who[0] = s.student
        rows.append(who + [_score(scores.get(sh)) if sh in scores
                           else (kept(s, sh) if missing == "omit" else gap) for sh in sheets])
    return rows


def add_arguments(parser):
    """Add the ``export`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``export`` subparser; gets the ``GRADES`` file, ``--roster``,
        ``--format``, ``--out``, ``--sheet`` and ``--assignment`` (repeatable)
        and ``--missing``.
    """
    parser.add_argument("grades", metavar="GRADES", help="the grades CSV of python -m flexjoint grade")
    parser.add_argument("--roster", required=True, metavar="CSV",
                        help="the roster given to build-exercises: 'student' (optional 'seed') "
                             "and any of name, id, sis_user_id, sis_login_id, section (other "
                             "columns are read past), or Canvas's gradebook export as downloaded "
                             "(its ID column is the student id; its 'Title (id)' columns are "
                             "matched to the sheets); one row per student, in its order")
    parser.add_argument("--format", default="canvas", metavar="{canvas,plain}",
                        help="canvas: a Canvas gradebook import file (default); plain: student, "
                             "one column per sheet, total")
    parser.add_argument("--out", required=True, metavar="CSV", help="the gradebook file to write")
    parser.add_argument("--sheet", action="append", default=None, metavar="ID",
                        help="a sheet column (repeatable; default: every sheet the grades have "
                             "and every sheet --assignment names)")
    parser.add_argument("--assignment", action="append", default=None, metavar="SHEET=TITLE",
                        help="the Canvas assignment a sheet's column goes to (repeatable), e.g. "
                             '01_coupling="Homework 1": Canvas matches a column only to an '
                             "assignment of exactly that title, or 'Title (id)' by its id; with "
                             "Canvas's gradebook export as --roster the title is written as its "
                             "column's 'Title (id)'. Default: the roster's column titled like the "
                             "sheet (its id or title), else the sheet id (Canvas creates an "
                             "assignment of that name)")
    parser.add_argument("--missing", default="omit", choices=MISSING,
                        help="a sheet a student handed nothing in for. omit (default, the one "
                             "that cannot change a grade in Canvas): the student's row is left "
                             "out, so Canvas keeps what it has; for a student who handed in some "
                             "of the sheets but not others, the others' cells repeat what "
                             "Canvas's gradebook export (the --roster) holds, and with another "
                             "roster the export stops (export one --sheet at a time). zero: writes 0, also over a grade Canvas has. blank: an "
                             "empty cell, which REMOVES a grade Canvas has (an ungraded cell "
                             "stays ungraded)")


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
    missing = getattr(args, "missing", "omit")
    given = parse_assignments(getattr(args, "assignment", None))
    if given and args.format != "canvas":
        raise UsageError("--assignment names Canvas columns; --format plain heads its columns "
                         "by sheet id")
    chosen = sheet_ids(args.sheet) if args.sheet else None
    if chosen:
        stray = [s for s in given if s not in chosen]
        if stray:
            raise UsageError(f"--assignment {stray[0]}: not one of the --sheet sheets "
                             f"({', '.join(chosen)})")
    out = distinct_output(args.out, **{"--roster": args.roster, "GRADES": args.grades})
    roster = read_class(args.roster)

    def warn(line):
        print(terminal_text(line), file=sys.stderr, flush=True)

    grades = read_grades(args.grades, warn)
    sheets = chosen or [s for s in SHEETS if s in given or any(g.sheet == s for g in grades)]
    headers = assignment_headers(sheets, given, roster, warn) if args.format == "canvas" else {}
    book = gradebook(grades, roster.students, sheets, warn)
    try:
        table = gradebook_table(book, roster.students, sheets, args.format, headers, missing)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    write_csv(out, table)
    for sheet, (header, how) in headers.items():
        print(terminal_text(f"{sheet} -> {header!r} ({how})"))
    rows = len(table) - (2 if args.format == "canvas" else 1)
    left = len(roster.students) - rows
    print(terminal_text(f"wrote the {args.format} gradebook of {rows} students and "
                        f"{len(sheets)} sheet(s) to {out}"
                        + (f"; {left} student(s) who handed none of them in are left out "
                           "(--missing omit: Canvas keeps what it has for them)" if left else "")))
    return 0
