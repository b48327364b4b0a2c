"""Questions a person marks: their answers, the marks beside the grades CSV, and applying them.

``grade`` leaves a question marked by hand (``kind="manual"``) ungraded: its column is
blank, not 0, and the row's note says what is left to mark. What the student handed in
-- a text, a figure as a PNG -- is in the answer store beside the CSV, with every other
answer (:mod:`flexjoint.grading.store`, ``grades.answers.jsonl``). The marks are the
instructor's, in ``grades.marks.csv`` (:func:`marks_path`): ``python -m flexjoint manual
--merge`` writes it; ``grade`` only adds to it a mark typed straight into a manual
question's column of the grades CSV, so that a regrade does not lose it.

Whenever ``grade`` (or ``grade --rescore``) writes the CSV it applies the marks again
(:class:`Marks`, :func:`apply`): a mark fills its question's column when it was given to
the answer the store holds (the same digest of the text or the PNG), and the score is the
sum of the row's question columns. So a rerun -- resuming, ``--regrade``, ``--rescore`` --
keeps every mark; an answer the student changed since it was marked goes back to "to
mark", and its old mark stays in the marks file.
"""

from __future__ import annotations

import csv
import hashlib
import io
import re
from dataclasses import dataclass
from pathlib import Path

from ..core.validate import UsageError
from ..exercises import answers as _answers
from ..exercises.checks import CORRECT, MANUAL, PARTIAL, WRONG, Verdict, round_points
from ..exercises.questions import SHEETS
from .escape import csv_value
from .files import read_text, write_csv
from .results import not_graded
from .scoring import total
from .store import read_answers

__all__ = ["MARKS_SUFFIX", "MARK_COLUMNS", "TYPED", "Answer", "Mark", "Marks", "marks_path",
           "digest", "answers_of", "kept", "read_marks", "write_marks", "mark_graded", "apply",
           "pending_note"]

#: ``grades.csv`` -> ``grades`` + this: the instructor's marks.
MARKS_SUFFIX = ".marks.csv"
#: Columns of the marks file (and of a marking sheet, which adds the answer).
MARK_COLUMNS = ["submission", "sheet", "student", "question", "max_points", "points", "comment",
                "answer_digest"]
#: The comment of a mark ``grade`` found typed into the grades CSV (and kept).
TYPED = "typed into the grades CSV"


def marks_path(out) -> Path:
    """Where the marks of the grades CSV `out` are kept: ``grades.csv`` -> ``grades.marks.csv``.

    Parameters
    ----------
    out : str or Path
        The grades CSV.

    Returns
    -------
    Path
        ``NAME.marks.csv`` for ``NAME.csv``; for any other name the whole name and
        ``.marks.csv``.
    """
    out = Path(out)
    stem = out.name[:-4] if out.name.lower().endswith(".csv") else out.name
    return out.with_name(stem + MARKS_SUFFIX)


@dataclass(frozen=True)
class Answer:
    """One answer a person marks, as the grader kept it.

    Attributes
    ----------
    question : str
        The question id.
    form : {"text", "figure"}
    text : str
        The text (at most ``MANUAL_TEXT`` characters); for a figure, why it was not
        kept (``""`` when it was).
    length : int
        The student's full text length (characters).
    png : str
        A figure's PNG, base64 (``""`` for text, or a figure not kept).
    digest : str
        16 hex digits of SHA-256 over the form and the text or PNG: a mark applies
        to the answer with this digest only.
    """

    question: str
    form: str
    text: str = ""
    length: int = 0
    png: str = ""
    digest: str = ""


def digest(form: str, content: str) -> str:
    """The digest a mark is tied to: 16 hex digits of SHA-256 over the form and the content.

    Parameters
    ----------
    form : {"text", "figure"}
    content : str
        The text, or the PNG as base64.

    Returns
    -------
    str
    """
    data = f"{form}\0{content}".encode("utf-8", "surrogatepass")
    return hashlib.sha256(data).hexdigest()[:16]


def _answer(q, value) -> Answer:
    """The :class:`Answer` of a (decoded) value a manual question's verdict left to mark."""
    if isinstance(value, _answers.Figure):
        return Answer(q.id, "figure", png=value.png, digest=digest("figure", value.png))
    if isinstance(value, str):
        return Answer(q.id, "text", str(value), getattr(value, "length", len(value)),
                      digest=digest("text", value))
    why = value.repr if isinstance(value, _answers.Opaque) else "not kept"
    return Answer(q.id, q.manual, f"(not kept: {why})", digest=digest("none", why))


def answers_of(sheet, states: dict, values: dict) -> dict:
    """The answers of one graded submission that are left to a person.

    Parameters
    ----------
    sheet : flexjoint.exercises.questions.Sheet
    states : dict
        Question id -> its verdict's state: the ``manual`` ones are to mark.
    values : dict
        Question id -> the answer as encoded (the worker's result, or the store's).

    Returns
    -------
    dict
        Question id -> :class:`Answer`.
    """
    return {q.id: _answer(q, _answers.decode_manual(values.get(q.id), q.manual))
            for q in sheet.manual if states.get(q.id) == MANUAL}


def kept(record: dict):
    """The answers to mark in one record of the answer store.

    Parameters
    ----------
    record : dict
        From :func:`flexjoint.grading.store.read_answers`.

    Returns
    -------
    dict or None
        Question id -> :class:`Answer` (empty: nothing to mark); None when the
        record keeps no answers (they were too large to keep).
    """
    sheet = SHEETS.get(record.get("sheet") or "")
    if sheet is None or not sheet.manual or record.get("problem"):
        return {}
    result = record.get("result")
    if not isinstance(result, dict) or not isinstance(result.get("values"), dict):
        return None
    states = {qid: v.get("state") for qid, v in (record.get("verdicts") or {}).items()
              if isinstance(v, dict)}
    return answers_of(sheet, states, result["values"])


@dataclass(frozen=True)
class Mark:
    """The instructor's mark of one answer.

    Attributes
    ----------
    submission, question : str
        Which answer: the submission's CSV key and the question id.
    points : float or None
        None: still to mark (a comment alone may be kept).
    comment : str
    digest : str
        The :class:`Answer` digest of the answer that was marked.
    sheet, student : str
    max_points : int or str
    """

    submission: str
    question: str
    points: float | None
    comment: str = ""
    digest: str = ""
    sheet: str = ""
    student: str = ""
    max_points: object = ""


def read_marks(path) -> dict:
    """The marks file: (submission, question) -> :class:`Mark` (no file: no marks).

    Parameters
    ----------
    path : str or Path
        ``grades.marks.csv`` (:func:`beside` the grades).

    Returns
    -------
    dict

    Raises
    ------
    UsageError
        The file exists but is not a marks file this package wrote.
    """
    path = Path(path)
    if not path.exists():
        return {}
    text = read_text(path, "the marks file")
    out = {}
    try:
        reader = csv.DictReader(io.StringIO(text))
        if not set(MARK_COLUMNS) <= set(reader.fieldnames or ()):
            raise UsageError(f"the marks file {path} lacks the columns {', '.join(MARK_COLUMNS)}; "
                             "it is written by python -m flexjoint manual --merge")
        for raw in reader:
            r = {k: csv_value(v) if isinstance(v, str) else "" for k, v in raw.items()}
            try:
                points = float(r["points"]) if r["points"].strip() else None
            except ValueError:
                raise UsageError(f"the marks file {path} line {reader.line_num}: points "
                                 f"{r['points'][:20]!r} is not a number") from None
            out[(r["submission"], r["question"])] = Mark(
                r["submission"], r["question"], points, r["comment"], r["answer_digest"],
                r["sheet"], r["student"], r["max_points"])
    except csv.Error as exc:
        raise UsageError(f"the marks file {path} is not valid CSV ({exc})") from None
    return out


def write_marks(path, marks: dict) -> None:
    """Write the marks file atomically (every cell made safe for a spreadsheet).

    Parameters
    ----------
    path : str or Path
    marks : dict
        (submission, question) -> :class:`Mark`.
    """
    rows = [MARK_COLUMNS]
    for (key, qid), m in sorted(marks.items()):
        rows.append([key, m.sheet, m.student, qid, m.max_points,
                     "" if m.points is None else round_points(m.points), m.comment, m.digest])
    write_csv(path, rows)


def _verdict(v: Verdict, mark: Mark) -> Verdict:
    """A manual question's verdict once it is marked: its points, "marked by hand" and the
    marker's comment."""
    points = round_points(mark.points)
    state = CORRECT if points >= v.max_points else PARTIAL if points > 0 else WRONG
    comment = " ".join(mark.comment.split())
    return Verdict(state, points, v.max_points, "marked by hand" + (f": {comment}" if comment
                                                                     else ""), v.shown)


def mark_graded(graded: dict, key: str, marks: dict, digests: dict) -> None:
    """Give the manual verdicts of one submission their marks, where there are (in place).

    Parameters
    ----------
    graded : dict
        From :func:`flexjoint.grading.scoring.grade_one`; its ``verdicts``, ``points``
        and ``score`` are updated.
    key : str
        The submission's CSV key.
    marks : dict
        (submission, question) -> :class:`Mark`.
    digests : dict
        Question id -> digest of the answer kept for it.
    """
    for qid, v in list((graded.get("verdicts") or {}).items()):
        m = marks.get((key, qid))
        if v.state == MANUAL and m is not None and m.points is not None \
                and m.digest == digests.get(qid):
            graded["verdicts"][qid] = _verdict(v, m)
            graded["points"][qid] = round_points(m.points)
    if graded.get("points") is not None and graded.get("score") is not None:
        graded["score"] = total(graded["points"].values())


#: The part of a note this module writes (so a later write replaces it).
_NOTE = re.compile(r"manual: [^;]*(; )?")


def has_pending(note) -> bool:
    """Whether a row's note says, as :func:`pending_note` writes it, that questions are to mark.

    Only a part of the note of its own counts (at its start or after a ``"; "`` that is not
    ``"\\; "``): other notes write a student's ``;`` as ``\\;``, so no file name can make one
    look like it.

    Parameters
    ----------
    note : str
        The row's note.

    Returns
    -------
    bool
    """
    return bool(re.search(r"(^|(?<!\\); )manual: \d+ questions? to mark", note or ""))


def pending_note(note, pending, changed=()) -> str:
    """A row's note with what is still to mark said once (the old saying replaced).

    Parameters
    ----------
    note : str
        The row's note so far.
    pending : list of Question
        The questions still to mark.
    changed : list of str
        Those whose answer changed since they were marked.

    Returns
    -------
    str
    """
    note = _NOTE.sub("", note or "").strip("; ")
    if not pending:
        return note
    n, points = len(pending), sum(q.points for q in pending)
    text = (f"manual: {n} question{'s' if n != 1 else ''} to mark ({points} point"
            f"{'s' if points != 1 else ''} pending: {', '.join(q.id for q in pending)})")
    if changed:
        text += f", the answer to {', '.join(changed)} changed since it was marked"
    return f"{note}; {text}" if note else text


def _typed(text, q):
    """The points typed into a manual question's column, or None (blank, or not a mark)."""
    try:
        x = float(str(text).strip())
    except ValueError:
        return None
    return x if 0 <= x <= q.points else None


def apply(rows: dict, marks: dict, digests: dict) -> tuple[int, list]:
    """Fill the manual questions' columns from the marks, and each row's score and note.

    Only rows of sheets with manual questions that were graded change. A question
    whose kept answer has a mark with its digest gets the mark's points; one with an
    answer kept but no mark at all keeps points typed into its column by hand (they
    become its mark, see the return value), else it is blank (to mark); one with no
    answer kept keeps the grade's own points (0: not answered, or not a text or a
    figure). The score is the sum of the row's question columns. Applying twice
    changes nothing.

    Parameters
    ----------
    rows : dict of str to dict
        Submission -> CSV row (as written, or as read back).
    marks : dict
        (submission, question) -> :class:`Mark`; a mark typed into the CSV is added.
    digests : dict
        Submission -> {question id: digest} of the answers kept; a row without them
        (None, or absent: graded before the answer store, or too large to keep) is
        left as it is.

    Returns
    -------
    (int, list)
        Questions still to mark over all rows, and the (submission, question) keys of
        the marks found typed into the CSV (added to `marks`).
    """
    left, typed = 0, []
    for key, row in rows.items():
        sheet = SHEETS.get(str(row.get("sheet") or ""))
        if sheet is None or not sheet.manual or not_graded(row) \
                or str(row.get("score", "")).strip() == "":
            continue
        found = digests.get(key)
        if found is None:  # its answers are not kept (graded before, too large): left as it is
            continue
        pending, changed = [], []
        for q in sheet.manual:
            if q.id not in found:
                continue
            m = marks.get((key, q.id))
            if m is None and _typed(row.get(q.id, ""), q) is not None:
                m = marks[(key, q.id)] = Mark(key, q.id, _typed(row[q.id], q), TYPED,
                                              found[q.id], sheet.id, str(row.get("student") or ""),
                                              q.points)
                typed.append((key, q.id))
            if m is not None and m.points is not None and m.digest == found[q.id]:
                row[q.id] = round_points(m.points)
                continue
            if m is not None and m.points is not None:
                changed.append(q.id)
            row[q.id] = ""
            pending.append(q)
        row["score"] = total(row.get(q.id, "") for q in sheet.questions)
        row["note"] = pending_note(row.get("note"), pending, changed)
        left += len(pending)
    return left, typed


class Marks:
    """The marks of one grades CSV, applied to the rows a command writes.

    Parameters
    ----------
    out : Path
        The grades CSV.
    rows : dict, optional
        Its rows as read before anything is graded: points typed into a manual
        question's column are taken as its mark now, so grading the row again does
        not lose them.

    Raises
    ------
    UsageError
        The marks file or the answer store cannot be read (before anything is graded).
    """

    def __init__(self, out: Path, rows: dict | None = None):
        self.out = Path(out)
        self.marks = read_marks(marks_path(out))
        self.digests = {}
        for key, rec in read_answers(self.out).items():
            found = kept(rec)
            self.digests[key] = None if found is None else {q: a.digest for q, a in found.items()}
        self.typed = {}
        if rows:
            _, typed = apply({k: dict(r) for k, r in rows.items()}, self.marks, self.digests)
            self.typed = {k: self.marks[k] for k in typed}

    def record(self, key: str, sub, row: dict, graded: dict, result: dict) -> None:
        """Note one graded submission's answers to mark, and give it the marks it has.

        `row` and `graded` get the marks given to these very answers (the feedback
        then shows them, with their comments). Never raises for a bad answer.

        Parameters
        ----------
        key : str
            The submission's CSV key.
        sub : flexjoint.grading.submission.Submission
        row, graded, result : dict
            From :func:`flexjoint.grading.scoring.grade_one`.
        """
        sheet = sub.sheet
        if sheet is None or not sheet.manual or graded.get("score") is None:
            return
        try:
            states = {qid: v.state for qid, v in (graded.get("verdicts") or {}).items()}
            found = answers_of(sheet, states, result.get("values") or {})
        except Exception:  # a grader bug must not stop the batch: the row says "not kept"
            self.digests[key] = None
            return
        self.digests[key] = {qid: a.digest for qid, a in found.items()}
        mark_graded(graded, key, self.marks, self.digests[key])
        row.update(graded["points"], score=graded["score"])

    def finish(self, rows: dict) -> None:
        """Apply the marks to every row about to be written (read again: some may have been
        merged meanwhile), and keep the marks found typed into the CSV in the marks file.

        Parameters
        ----------
        rows : dict of str to dict
            Every row of the CSV about to be written; updated in place.
        """
        try:
            self.marks = read_marks(marks_path(self.out))
        except UsageError:
            pass  # unreadable now: the marks read when the command started
        for k, m in self.typed.items():
            self.marks.setdefault(k, m)
        _, typed = apply(rows, self.marks, self.digests)
        keep = {k: self.marks[k] for k in typed} | self.typed
        if keep:
            try:
                marks = read_marks(marks_path(self.out))
                write_marks(marks_path(self.out), {**keep, **marks})  # never over a merged mark
            except (UsageError, OSError):
                pass  # the grades CSV still holds them; the next run tries again
