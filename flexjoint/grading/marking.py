"""Marking by hand: ``python -m flexjoint manual``.

::

    python -m flexjoint manual grades.csv --sheet 03_modal --out marks.html  # a page to mark in
    python -m flexjoint manual grades.csv --out marks.csv                    # or a CSV to fill
    python -m flexjoint manual grades.csv --merge marks.csv                  # the marks, merged

``--out`` writes a marking sheet of the answers to the questions a person marks, as
``grade`` kept them in the answer store (:mod:`flexjoint.grading.store`,
:mod:`flexjoint.grading.manual`): one row per answer -- the submission,
student, question, the most points, the points and comment so far, the answer's digest
and the answer itself. As ``.csv`` it is a file to fill in a spreadsheet (a figure is
only named there); as ``.html`` it is one self-contained page, opened from disk with no
server, that shows each answer (the text, the figure) with the question and the model
answer for the student's variant, and saves the marks CSV it is filled in with.

``--merge`` checks every row of a filled sheet first -- a known submission, a
question marked by hand, points from 0 to that question's points; the first bad row
is a one-line error that names its line and question, and nothing is written -- then
puts its marks into ``grades.marks.csv`` beside the grades (a blank ``points`` stays
to mark) and writes the grades CSV again with them applied. ``grade`` applies the
same marks whenever it writes the CSV, so they survive every rerun.

Everything a student wrote -- the answers, the student id, the file name -- is
escaped wherever it goes: into the page as text (:func:`flexjoint.grading.escape.html_text`,
under a content security policy that runs only the page's own script), into the CSV
with :func:`~flexjoint.grading.escape.csv_cell`, onto the terminal with
:func:`~flexjoint.grading.escape.terminal_text`.
"""

from __future__ import annotations

import base64
import csv
import hashlib
import io
import json
import math
import re
import sys
from dataclasses import dataclass, replace
from pathlib import Path

from ..core.validate import UsageError
from ..exercises._encode import MANUAL_TEXT
from ..exercises.checks import round_points
from ..exercises.questions import SHEETS
from .escape import (
    csv_value,
    html_text,
    path_text,
    plain_text,
    shell_word,
    terminal_text,
)
from .files import distinct_output, read_text, sheet_ids, write_csv
from .identity import mtime
from .manual import MARK_COLUMNS, Mark, apply, kept, marks_path, read_marks, write_marks
from .results import columns, journal_path, read_rows, write_rows
from .store import answers_path, read_answers

__all__ = ["SHEET_COLUMNS", "Item", "items", "sheet_rows", "page", "merge", "add_arguments",
           "run"]

#: Columns of a marking sheet: the marks file's, then the answer.
SHEET_COLUMNS = MARK_COLUMNS + ["answer"]


@dataclass(frozen=True)
class Item:
    """One answer to mark, with what the marker needs beside it.

    Attributes
    ----------
    submission : str
        The submission's row key in the grades CSV.
    sheet : flexjoint.exercises.questions.Sheet
    student : str
    seed : int
        The variant it was graded as.
    question : flexjoint.exercises.questions.Question
    answer : flexjoint.grading.manual.Answer
    mark : flexjoint.grading.manual.Mark or None
        Its mark so far (given to this very answer), if any.
    stale : bool
        A mark was given to an earlier answer of this submission (it does not apply).
    """

    submission: str
    sheet: object
    student: str
    seed: int
    question: object
    answer: object
    mark: Mark | None = None
    stale: bool = False


def _seed(text) -> int:
    try:
        return max(0, int(str(text).strip()))
    except ValueError:
        return 0


def _grades(path) -> dict:
    """The rows of the grades CSV, refused in one line when it is missing or unreadable."""
    read_text(path, "GRADES")
    try:
        return read_rows(Path(path))
    except UsageError as exc:
        raise UsageError(str(exc).replace("--out: ", "GRADES: ", 1)) from None


def items(grades, sheets=None) -> list[Item]:
    """Every answer kept for marking, question by question, then student by student.

    Parameters
    ----------
    grades : str or Path
        The grades CSV (the answers are read from its answer store, the marks from
        beside it).
    sheets : list of str, optional
        Only these sheets (every sheet by default).

    Returns
    -------
    list of Item

    Raises
    ------
    UsageError
        No answer store beside `grades`, or a file cannot be read.
    """
    rows = _grades(grades)
    if not answers_path(Path(grades)).exists():
        raise UsageError(f"GRADES: no answers are kept beside {terminal_text(grades)} "
                         f"({answers_path(Path(grades)).name} is missing); grade the class "
                         "again with --regrade")
    marks = read_marks(marks_path(grades))
    out = []
    for key, rec in read_answers(Path(grades)).items():
        row, sheet = rows.get(key), SHEETS.get(rec.get("sheet") or "")
        if row is None or sheet is None or (sheets and sheet.id not in sheets):
            continue
        for qid, a in (kept(rec) or {}).items():
            m = marks.get((key, qid))
            fits = m is not None and m.digest == a.digest
            out.append(Item(key, sheet, str(rec.get("student") or row.get("student") or ""),
                            _seed(rec.get("graded_seed", row.get("seed"))), sheet.question(qid), a,
                            m if fits else None, m is not None and not fits and m.points is not None))
    order = {q.id: i for s in SHEETS.values() for i, q in enumerate(s.questions)}
    sheet_order = {sid: i for i, sid in enumerate(SHEETS)}
    return sorted(out, key=lambda it: (sheet_order[it.sheet.id], order[it.question.id],
                                       it.student, it.submission))


def _digests(records: dict) -> dict:
    """Submission -> {question id: digest} of the answers to mark kept (None: not kept)."""
    out = {}
    for key, rec in records.items():
        found = kept(rec)
        out[key] = None if found is None else {q: a.digest for q, a in found.items()}
    return out


def _answer_text(item: Item) -> str:
    a = item.answer
    if a.form == "figure" and a.png:
        return "[a figure: open the HTML marking sheet (--out marks.html) to see it]"
    note = f" (the student's text has {a.length} characters)" if a.length > len(a.text) else ""
    return plain_text(a.text, MANUAL_TEXT) + note


def sheet_rows(found) -> list[list]:
    """The marking sheet as CSV rows, the header first (:data:`SHEET_COLUMNS`).

    Parameters
    ----------
    found : list of Item

    Returns
    -------
    list of list
        Points and comment are those marked so far; the answer's control
        characters are shown by name (:func:`~flexjoint.grading.escape.plain_text`).
    """
    rows = [SHEET_COLUMNS]
    for it in found:
        m = it.mark
        rows.append([it.submission, it.sheet.id, it.student, it.question.id, it.question.points,
                     "" if m is None or m.points is None else round_points(m.points),
                     "" if m is None else m.comment, it.answer.digest, _answer_text(it)])
    return rows


def _script_json(value) -> str:
    """JSON that is safe inside a ``<script>`` element (no ``<``, ``>`` or ``&`` as they are)."""
    text = json.dumps(value, ensure_ascii=True)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


#: Most characters of the bank's own texts on the page (a question, a model answer).
_BANK_TEXT = 10_000
#: Most characters of a path or a command on the page.
_LINE = 2000


def _shown_points(mark) -> str:
    """A mark's points as the page shows them (blank: still to mark)."""
    return "" if mark is None or mark.points is None else str(round_points(mark.points))


def _bank_html(text: str) -> str:
    """A question's text or model answer (the bank's, not a student's) as HTML: escaped, its
    `code` spans shown as code."""
    return re.sub(r"`([^`<>]+)`", r"<code>\1</code>", html_text(text, _BANK_TEXT))


def _card(i: int, it: Item) -> str:
    a, q = it.answer, it.question
    who = html_text(it.student or "no student id", 100)
    head = f'<h3>{who} <span class="fj-note">· {html_text(it.submission, 300)}</span></h3>'
    if a.form == "figure" and a.png:
        body = (f'<img class="fj-figure" alt="the figure {who} handed in for {q.id}" '
                f'src="data:image/png;base64,{a.png}">')
    else:
        cut = (f'<p class="fj-note">The student\'s text has {a.length} characters; the first '
               f'{len(a.text)} are shown.</p>' if a.length > len(a.text) else "")
        body = f'<pre class="fj-text">{html_text(a.text, MANUAL_TEXT, lines=True)}</pre>{cut}'
    params = it.sheet.params(it.seed)
    stale = ('<p class="fj-flag">This answer changed since it was marked: mark it again.</p>'
             if it.stale else "")
    m = it.mark
    points, comment = _shown_points(m), "" if m is None else m.comment
    return (f'<article class="fj-answer" data-i="{i}">{head}{stale}{body}'
            f"<details><summary>The question and its model answer for this student's variant "
            f"(seed {it.seed})</summary><p>{_bank_html(q.body(params))}</p>"
            f"<p><b>Model answer:</b> {_bank_html(q.expected(params))}</p></details>"
            f'<div class="fj-fields"><label>Points (0–{q.points})<input class="fj-points" '
            f'type="text" inputmode="decimal" autocomplete="off" value="{html_text(points, 20)}" '
            f'aria-label="points for {who}, {q.id}"></label>'
            f'<label>Comment<textarea class="fj-comment" aria-label="comment for {who}, '
            f'{q.id}">{html_text(comment, MANUAL_TEXT, lines=True)}</textarea></label></div>'
            "</article>")


def page(found, grades, filename: str = "marks.csv") -> str:
    """The marking page: every answer with fields for its points and comment, and a Save button.

    Parameters
    ----------
    found : list of Item
    grades : str or Path
        The grades CSV (named on the page and in the merge command it shows).
    filename : str, default "marks.csv"
        The name the saved marks CSV gets.

    Returns
    -------
    str
        One self-contained HTML document: no request leaves it (its content security
        policy allows only its own script and style and ``data:`` images), and every
        text a student wrote is escaped.
    """
    here = Path(__file__).parent
    script = (here / "marking.js").read_text(encoding="utf-8")
    style = (here / "marking.css").read_text(encoding="utf-8")
    merge_cmd = (f"python -m flexjoint manual {shell_word(path_text(grades))} --merge "
                 f"{shell_word(filename)}")
    data = {"id": hashlib.sha256(path_text(Path(grades).resolve()).encode("utf-8",
                                                                           "surrogatepass"))
            .hexdigest()[:16], "filename": filename, "merge": merge_cmd,
            "columns": MARK_COLUMNS,
            "rows": [{"submission": it.submission, "sheet": it.sheet.id, "student": it.student,
                      "question": it.question.id, "max": it.question.points,
                      "digest": it.answer.digest, "points": _shown_points(it.mark),
                      "comment": "" if it.mark is None else it.mark.comment} for it in found]}
    digest = base64.b64encode(hashlib.sha256(script.encode("utf-8")).digest()).decode("ascii")
    csp = (f"default-src 'none'; img-src data:; style-src 'unsafe-inline'; "
           f"script-src 'sha256-{digest}'; base-uri 'none'; form-action 'none'")
    sections, last = [], None
    for i, it in enumerate(found):
        if (it.sheet.id, it.question.id) != last:
            last = (it.sheet.id, it.question.id)
            q, n = it.question, sum(1 for x in found if (x.sheet.id, x.question.id) == last)
            sections.append(f'<h2>{it.sheet.id}: <code>{q.id}</code> ({q.points} point'
                            f'{"s" if q.points != 1 else ""}, {n} answer{"s" if n != 1 else ""})'
                            f'</h2><p class="fj-question">{_bank_html(q.body(it.sheet.params(0)))} '
                            '<span class="fj-note">(standard numbers)</span></p>')
        sections.append(_card(i, it))
    if not found:
        sections.append("<p>No answers to mark.</p>")
    title = f"Marking by hand: {html_text(path_text(grades), _LINE)}"
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta http-equiv="Content-Security-Policy" content="{html_text(csp, _LINE)}">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{title}</title><style>{style}</style></head><body>"
            f"<h1>{title}</h1>"
            '<p class="fj-note">Type the points (blank: still to mark) and a comment for each '
            "answer, then <b>Save marks CSV</b> and merge the file: "
            f"<code>{html_text(merge_cmd, _LINE)}</code>. What you type is kept in this browser, so a "
            "reload loses nothing. The page holds the model answers: keep it with the answer "
            "key.</p>"
            + "".join(sections)
            + '<footer><button id="fj-save" type="button">Save marks CSV</button>'
            '<span id="fj-count"></span><span id="fj-status" role="status"></span></footer>'
            f'<script type="application/json" id="fj-marks-data">{_script_json(data)}</script>'
            f"<script>{script}</script></body></html>\n")


def _points(text: str):
    """A mark's points as typed, or None when blank; ValueError when not a finite number."""
    text = text.strip()
    if not text:
        return None
    x = float(text)
    if not math.isfinite(x):
        raise ValueError(text)
    return x


def merge(grades, filled, warn=None) -> tuple[int, int, int]:
    """Merge a filled marking sheet into the marks beside `grades`, then apply them.

    Parameters
    ----------
    grades : str or Path
        The grades CSV.
    filled : str or Path
        A marking sheet with marks (``submission``, ``question``, ``points``; ``comment``
        and ``answer_digest`` are read when present), e.g. the page's saved CSV.
    warn : callable, optional
        Called with one line per warning (a mark given to an answer that has changed since).

    Returns
    -------
    (int, int, int)
        Marks merged, marks that replaced a different one, questions still to mark.

    Raises
    ------
    UsageError
        A bad row (the message names its line and question), a file that cannot be
        read; nothing is written then.
    """
    warn = warn or (lambda line: None)
    rows = _grades(grades)
    records = read_answers(Path(grades))
    digests = _digests(records)
    marks = read_marks(marks_path(grades))
    text = read_text(filled, "--merge")
    reader = csv.DictReader(io.StringIO(text))
    new = {}
    try:
        fields = reader.fieldnames or []
        missing = [c for c in ("submission", "question", "points") if c not in fields]
        if missing:
            raise UsageError(f"--merge: {terminal_text(filled)} has no column(s) "
                             f"{', '.join(missing)}; fill the sheet of python -m flexjoint "
                             "manual GRADES --out FILE")
        for raw in reader:
            r = {k: csv_value(v) if isinstance(v, str) else "" for k, v in raw.items() if k}
            key, qid = r.get("submission", ""), r.get("question", "").strip()
            place = (f"{terminal_text(filled)} line {reader.line_num} (question "
                     f"{terminal_text(qid[:40]) or '?'})")
            where = f"--merge: {place}"
            row = rows.get(key)
            if row is None:
                raise UsageError(f"{where}: submission {terminal_text(key[:120])!r} is not in "
                                 f"{terminal_text(grades)}")
            sheet = SHEETS.get(str(row.get("sheet") or ""))
            q = next((q for q in (sheet.manual if sheet else ()) if q.id == qid), None)
            if q is None:
                raise UsageError(f"{where}: {qid[:40]!r} is not a question marked by hand on "
                                 f"{row.get('sheet') or 'its sheet'}")
            try:
                points = _points(r.get("points", ""))
            except ValueError:
                points = -1.0
            if points is not None and not 0 <= points <= q.points:
                raise UsageError(f"{where}: points must be a number from 0 to {q.points}, got "
                                 f"{terminal_text(r.get('points', '')[:20])!r}")
            comment = r.get("comment", "") or ""
            if points is None and not comment.strip():
                continue  # still to mark
            now = (digests.get(key) or {}).get(qid)
            if now is None and points is not None:
                raise UsageError(f"{where}: {terminal_text(key[:120])!r} has no answer to mark "
                                 f"for {qid} (not answered, or graded before answers were "
                                 "kept: grade it again with --regrade)")
            given = (r.get("answer_digest") or "").strip() or now or ""
            if given != now and points is not None:
                warn(f"warning: {place}: the answer changed since this sheet was written; the "
                     "mark is kept but applies only to the answer it was given to (write the "
                     "sheet again and mark the new answer)")
            new[(key, qid)] = Mark(key, qid, points, comment, given, sheet.id,
                                   str(row.get("student") or ""), q.points)
    except csv.Error as exc:
        raise UsageError(f"--merge: {terminal_text(filled)} line {reader.line_num} is not "
                         f"valid CSV ({exc})") from None
    changed = sum(1 for k, m in new.items() if k in marks and marks[k].points is not None
                  and m.points is not None and marks[k].points != m.points)
    for k, m in new.items():
        old = marks.get(k)
        if m.points is None and old is not None:  # a comment alone keeps the points marked
            m = replace(m, points=old.points if old.digest == m.digest else None)
        marks[k] = m
    left, _ = apply(rows, marks, digests)  # a mark typed into the CSV is kept too
    write_marks(marks_path(grades), marks)
    if journal_path(Path(grades)).exists():
        warn(f"warning: a grade batch is running on {terminal_text(grades)} (or was stopped: "
             f"{journal_path(Path(grades)).name} exists); the marks are saved in "
             f"{marks_path(grades).name} and grade applies them when it writes the CSV")
    else:  # which duplicate counts stays as grade decided it (--duplicates)
        latest = any("(latest file)" in str(r.get("note") or "") for r in rows.values())
        when = {k: records[k].get("mtime") if k in records else mtime(k) for k in rows}
        write_rows(Path(grades), rows, columns(rows), "latest" if latest else "highest", when)
    return len(new), changed, left


def add_arguments(parser):
    """Add the ``manual`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``manual`` subparser; gets the ``GRADES`` file, ``--out``, ``--merge`` and
        ``--sheet`` (repeatable).
    """
    parser.add_argument("grades", metavar="GRADES", help="the grades CSV of python -m flexjoint "
                        "grade (the answers and marks are kept beside it)")
    parser.add_argument("--out", default=None, metavar="FILE",
                        help="write a marking sheet: FILE.csv to fill in a spreadsheet, or "
                             "FILE.html, a page that shows every answer (figures too) and "
                             "saves the marks CSV")
    parser.add_argument("--merge", default=None, metavar="CSV",
                        help="merge a filled marking sheet: its points (0 to each question's "
                             "points; blank: still to mark) and comments go into "
                             "GRADES.marks.csv and the grades CSV")
    parser.add_argument("--sheet", action="append", default=None, metavar="ID",
                        help="with --out: only this sheet (repeatable; default every sheet)")


def run(args) -> int:
    """Write a marking sheet, or merge a filled one.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``manual`` (see :func:`add_arguments`).

    Returns
    -------
    int
        0. Bad input raises :class:`flexjoint.core.validate.UsageError`; nothing is
        written then.
    """
    if (args.out is None) == (args.merge is None):
        raise UsageError("give --out FILE (write a marking sheet) or --merge CSV (merge the "
                         "marks), not both")

    def say(line, stream=None):
        print(terminal_text(line), file=stream or sys.stdout, flush=True)

    grades = Path(args.grades)
    if args.merge is not None:
        if args.sheet:
            raise UsageError("--sheet is for --out; --merge merges every row of its file")
        n, changed, left = merge(grades, args.merge, lambda line: say(line, sys.stderr))
        say(f"merged {n} mark{'s' if n != 1 else ''} from {args.merge} into "
            f"{marks_path(grades)}" + (f" ({changed} changed)" if changed else "")
            + f"; {left} question{'s' if left != 1 else ''} still to mark in {grades}")
        return 0
    out = distinct_output(args.out, GRADES=grades)
    if out.resolve() in {marks_path(grades).resolve(), answers_path(grades).resolve()}:
        raise UsageError(f"--out {args.out} is where the marks and answers are kept; write the "
                         "sheet somewhere else")
    kind = out.suffix.lower()
    if kind not in (".csv", ".html", ".htm"):
        raise UsageError(f"--out must end in .csv (a sheet to fill) or .html (a page), got "
                         f"{terminal_text(args.out)!r}")
    found = items(grades, sheet_ids(args.sheet) if args.sheet else None)
    if kind == ".csv":
        write_csv(out, sheet_rows(found))
    else:
        text = page(found, grades, f"{out.stem}.csv")
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            tmp = out.with_name(f".{out.name}.tmp")
            tmp.write_text(text, encoding="utf-8")
            tmp.replace(out)
        except OSError as exc:
            raise UsageError(f"--out: cannot write {terminal_text(out)}: {exc.strerror}") from None
    todo = sum(1 for it in found if it.mark is None or it.mark.points is None)
    say(f"wrote {len(found)} answer{'s' if len(found) != 1 else ''} to mark ({todo} still to "
        f"mark) to {out}; fill it, then: python -m flexjoint manual {shell_word(str(grades))} "
        f"--merge " + (shell_word(str(out)) if kind == ".csv" else "MARKS.csv (the page saves it)"))
    return 0
