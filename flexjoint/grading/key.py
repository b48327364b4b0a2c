"""The instructor's answer key: ``python -m flexjoint key``.

::

    python -m flexjoint key --roster roster.csv --out key.csv      # every student's answers
    python -m flexjoint key --roster roster.csv --student ada      # one student, as a table

The key has one row per student, sheet and question (:data:`KEY_COLUMNS`):
the expected answer of the variant issued to that student, computed by
:func:`flexjoint.exercises.checks.make_key` exactly as the grader computes it. The
roster is read by :func:`flexjoint.exercises.roster.read_roster`, as
``build-exercises --roster`` reads it (also Canvas's gradebook export, whose
``ID`` column is the student id), so each row's ``seed`` is the variant the
student was issued. Numbers are written with ``repr`` (they read back as
the same float), a choice as its option text, a function question as JSON: a
list of pairs ``[inputs, expected output]``, one per call the grader makes; a
question marked by hand as the model answer its marker reads.
Without a roster the key is the standard variant (seed 0) and the ``student``
column is empty.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from ..core.validate import UsageError
from ..exercises.answers import number_text
from ..exercises.checks import Key, make_key
from ..exercises.questions import SHEETS
from .escape import terminal_text
from .files import distinct_output, max_score, read_roster, sheet_ids, write_csv

__all__ = ["KEY_COLUMNS", "KeyEntry", "answer_key", "key_row", "key_table", "add_arguments",
           "run"]


#: Columns of the answer key CSV.
KEY_COLUMNS = ["student", "sheet", "seed", "question", "points", "expected", "unit", "rtol", "atol"]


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
    question : flexjoint.exercises.questions.Question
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
        ``(student, seed)`` pairs, as :func:`flexjoint.exercises.roster.read_roster`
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
        text for a choice, for a function question JSON text: a list of
        ``[inputs, expected output]`` pairs, and for a question marked by hand the
        model answer. ``rtol`` and ``atol`` (``repr``) are blank for a choice and
        a question marked by hand.
    """
    q, key = entry.question, entry.key
    if q.kind == "function":
        pairs = [[list(args), out] for args, out in zip(key.inputs, key.expected)]
        expected = json.dumps(pairs, default=_json_default)
    elif q.kind in ("choice", "manual"):
        expected = str(key.expected)
    else:
        expected = _full(float(key.expected))
    tol = ["", ""] if q.kind in ("choice", "manual") else [_full(float(q.rtol)),
                                                           _full(float(q.atol))]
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
    if q.kind == "manual":
        text = str(key.expected)
        return "marked by hand: " + (text if len(text) <= 60 else text[:59] + "…")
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
        tol = ["", ""] if q.kind in ("choice", "manual") else [f"{q.rtol:g}", f"{q.atol:g}"]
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
            lines += ["", f"{e.sheet} (seed {e.seed}, {max_score(e.sheet)} points)", line(head)]
        lines.append(line(cells[id(e)]))
    return "\n".join(lines)


def add_arguments(parser):
    """Add the ``key`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``key`` subparser; gets ``--roster``, ``--out``, ``--student`` and
        ``--sheet`` (repeatable).
    """
    parser.add_argument("--roster", default=None, metavar="CSV",
                        help="the roster given to build-exercises --roster (or Canvas's gradebook "
                             "export: its ID column is the student id): one key per student "
                             "(default: the standard variant)")
    parser.add_argument("--out", default=None, metavar="CSV",
                        help="write the key as CSV here (default: print it as a table)")
    parser.add_argument("--student", default=None, metavar="ID",
                        help="only this roster student")
    parser.add_argument("--sheet", action="append", default=None, metavar="ID",
                        help=f"only this sheet (repeatable): {', '.join(SHEETS)}")


def run(args) -> int:
    """Write (or print) the answer key the options ask for.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``key`` (see :func:`add_arguments`).

    Returns
    -------
    int
        0. Bad options raise :class:`flexjoint.core.validate.UsageError`.
    """
    sheets = sheet_ids(args.sheet)
    if args.roster is None:
        if args.student is not None:
            raise UsageError("--student needs --roster CSV (a student's variant comes from the "
                             "roster)")
        students = [("", 0)]
    else:
        students = read_roster(args.roster)
        if args.student is not None:
            students = [(s, seed) for s, seed in students if s == args.student.strip()]
            if not students:
                raise UsageError(f"--student: {args.student!r} is not in the roster {args.roster}")
    out = None if args.out is None else distinct_output(args.out, **{"--roster": args.roster})
    try:
        entries = answer_key(students, sheets)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if out is None:
        print(key_table(entries))
        return 0
    write_csv(out, [KEY_COLUMNS] + [key_row(e) for e in entries])
    per = sum(len(SHEETS[s].questions) for s in sheets)
    print(terminal_text(f"wrote {len(entries)} rows ({len(students)} "
                        f"student{'s' if len(students) != 1 else ''} x {per} questions) to {out}"))
    return 0
