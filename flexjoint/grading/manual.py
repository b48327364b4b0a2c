"""Questions a person marks: their answers beside the grades CSV, the marks, and applying them.

``grade`` leaves a question marked by hand (``kind="manual"``) ungraded: its column is
blank, not 0, and the row's note says what is left to mark. What the student handed in
is kept beside the CSV, ``grades.csv`` -> ``grades.manual.jsonl`` (:class:`Store`: one
JSON line per graded submission, appended and flushed as each one finishes, so a killed
batch keeps them; compacted when the batch ends). The marks are the instructor's, in
``grades.marks.csv`` (:func:`beside`): ``python -m flexjoint manual --merge`` writes
it, ``grade`` never does.

Whenever ``grade`` writes the CSV it applies the marks again (:func:`apply`): a mark
fills its question's column when it was given to the answer the store holds (the same
digest of the text or the PNG), and the score is the sum of the row's question columns.
So a rerun of ``grade`` -- resuming, or ``--regrade`` -- keeps every mark; an answer the
student changed since it was marked goes back to "to mark", and its old mark stays in
the marks file.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import re
import tempfile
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

__all__ = ["ANSWERS_SUFFIX", "MARKS_SUFFIX", "MARK_COLUMNS", "Answer", "Mark", "Store",
           "beside", "answers_of", "digest", "read_answers", "read_marks",
           "write_marks", "mark_graded", "apply", "pending_note"]

#: ``grades.csv`` -> ``grades`` + this: the answers kept for marking.
ANSWERS_SUFFIX = ".manual.jsonl"
#: ``grades.csv`` -> ``grades`` + this: the instructor's marks.
MARKS_SUFFIX = ".marks.csv"
#: Columns of the marks file (and of a marking sheet, which adds the answer).
MARK_COLUMNS = ["submission", "sheet", "student", "question", "max_points", "points", "comment",
                "answer_digest"]


def beside(out, suffix: str) -> Path:
    """A file kept beside the grades CSV `out`: ``grades.csv`` -> ``grades`` + `suffix`.

    Parameters
    ----------
    out : str or Path
        The grades CSV.
    suffix : str
        :data:`ANSWERS_SUFFIX` (the answers to mark) or :data:`MARKS_SUFFIX` (the marks).

    Returns
    -------
    Path
    """
    out = Path(out)
    return out.with_name((out.stem if out.suffix.lower() == ".csv" else out.name) + suffix)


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


def answers_of(sheet, graded: dict, result: dict) -> dict:
    """The answers of one graded submission that are left to a person.

    Parameters
    ----------
    sheet : flexjoint.exercises.questions.Sheet
    graded : dict
        Its scores (:func:`flexjoint.grading.scoring.grade_one`): the questions whose
        verdict is ``manual`` are the ones to mark.
    result : dict
        The worker's validated result (its encoded ``values``).

    Returns
    -------
    dict
        Question id -> :class:`Answer`.
    """
    values = result.get("values") or {}
    out = {}
    for q in sheet.manual:
        v = (graded.get("verdicts") or {}).get(q.id)
        if v is None or v.state != MANUAL:
            continue
        value = _answers.decode_manual(values.get(q.id), q.manual)
        if isinstance(value, _answers.Figure):
            out[q.id] = Answer(q.id, "figure", png=value.png, digest=digest("figure", value.png))
        elif isinstance(value, str):
            length = getattr(value, "length", len(value))
            out[q.id] = Answer(q.id, "text", str(value), length, digest=digest("text", value))
        else:  # a figure the grader could not keep: the marker is told why
            why = value.repr if isinstance(value, _answers.Opaque) else "not kept"
            out[q.id] = Answer(q.id, q.manual, f"(not kept: {why})", digest=digest("none", why))
    return out


def _entry(line: str):
    """One line of the answers file as (submission, entry), or None (a cut or foreign line)."""
    try:
        e = json.loads(line)
    except ValueError:
        return None
    if not (isinstance(e, dict) and isinstance(e.get("submission"), str)
            and isinstance(e.get("answers"), dict)):
        return None
    return e["submission"], e


def _answer(qid: str, a) -> Answer | None:
    if not isinstance(a, dict) or a.get("form") not in ("text", "figure"):
        return None
    return Answer(qid, a["form"], str(a.get("text", "")), int(a.get("length") or 0),
                  str(a.get("png", "")), str(a.get("digest", "")))


def read_answers(path, figures: bool = True) -> dict:
    """The answers kept for marking, by submission (the last line of each wins).

    Parameters
    ----------
    path : str or Path
        The answers file (:func:`beside` the grades); a missing file has none.
    figures : bool, default True
        Keep the figures' PNGs (False: only what :func:`apply` needs).

    Returns
    -------
    dict
        Submission -> ``{"sheet", "student", "seed", "answers": {qid: Answer}}``.

    Raises
    ------
    UsageError
        The file exists but cannot be read.
    """
    out = {}
    try:
        fh = open(path, encoding="utf-8", errors="replace")  # noqa: SIM115 (closed below)
    except FileNotFoundError:
        return out
    except OSError as exc:
        raise UsageError(f"cannot read the answers kept for marking {path} ({exc.strerror})") \
            from None
    with fh:
        for line in fh:
            found = _entry(line)
            if found is None:
                continue
            key, e = found
            kept = {}
            for qid, a in e["answers"].items():
                answer = _answer(str(qid), a)
                if answer is not None:
                    kept[answer.question] = answer if figures else Answer(
                        answer.question, answer.form, answer.text[:200], answer.length, "",
                        answer.digest)
            out[key] = {"sheet": str(e.get("sheet", "")), "student": str(e.get("student", "")),
                        "seed": e.get("seed", ""), "answers": kept}
    return out


class Store:
    """The answers to mark of a batch, kept beside its grades CSV, and the marks applied to it.

    Parameters
    ----------
    out : Path
        The grades CSV (``--out``).

    Raises
    ------
    UsageError
        The marks file or the answers file exists but cannot be read (before anything
        is graded).
    """

    def __init__(self, out: Path):
        self.out = Path(out)
        self.path = beside(out, ANSWERS_SUFFIX)
        self.marks = read_marks(beside(out, MARKS_SUFFIX))
        self.digests = {k: {qid: a.digest for qid, a in e["answers"].items()}
                        for k, e in read_answers(self.path, figures=False).items()}
        self._fh = None
        self.added = 0

    def record(self, key: str, sub, row: dict, graded: dict, result: dict) -> None:
        """Keep one graded submission's answers to mark, and apply the marks it already has.

        The answers are appended to the answers file (one flushed line) before this
        returns. `row` and `graded` get the marks given to these very answers (the
        feedback then shows them and their comments).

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
            found = answers_of(sheet, graded, result)
        except Exception:  # a grader bug must not stop the batch: the row says "not kept"
            self.digests.pop(key, None)
            return
        entry = {"submission": key, "sheet": sheet.id, "student": sub.student or "",
                 "seed": row.get("seed", ""),
                 "answers": {qid: {"form": a.form, "text": a.text, "length": a.length,
                                   "png": a.png, "digest": a.digest} for qid, a in found.items()}}
        try:
            if self._fh is None:
                self.path.parent.mkdir(parents=True, exist_ok=True)
                self._fh = open(self.path, "a", encoding="utf-8")  # noqa: SIM115 (finish closes)
            self._fh.write(json.dumps(entry, ensure_ascii=True) + "\n")
            self._fh.flush()
        except OSError:  # not kept: the row says its answers are not kept (grade it again)
            self.digests.pop(key, None)
            return
        self.added += 1
        self.digests[key] = {qid: a.digest for qid, a in found.items()}
        mark_graded(graded, key, self.marks, self.digests[key])
        row.update(graded["points"], score=graded["score"])

    def finish(self, rows: dict) -> None:
        """Apply the marks to every row (read again: they may have been merged meanwhile)
        and compact the answers file to one line per submission.

        Parameters
        ----------
        rows : dict of str to dict
            Every row of the CSV about to be written; updated in place.
        """
        if self._fh is not None:
            self._fh.close()
            self._fh = None
        try:
            self.marks = read_marks(beside(self.out, MARKS_SUFFIX))
        except UsageError:
            pass  # unreadable now: the marks read when the batch started
        apply(rows, self.marks, self.digests)
        if self.added:
            try:
                _compact(self.path)
            except OSError:  # the appended lines are read the same (the last one wins)
                pass


def _compact(path: Path) -> None:
    """Rewrite the answers file with the last line of each submission only (atomically)."""
    last = {}
    with open(path, encoding="utf-8", errors="replace") as fh:
        for n, line in enumerate(fh):
            found = _entry(line)
            if found is not None:
                last[found[0]] = n
    keep = set(last.values())
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    with os.fdopen(fd, "w", encoding="utf-8") as out, \
            open(path, encoding="utf-8", errors="replace") as fh:
        for n, line in enumerate(fh):
            if n in keep:
                out.write(line if line.endswith("\n") else line + "\n")
    os.replace(tmp, path)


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


def pending_note(note, pending, changed=(), unstored=False) -> str:
    """A row's note with what is still to mark said once (the old saying replaced).

    Parameters
    ----------
    note : str
        The row's note so far.
    pending : list of Question
        The questions still to mark.
    changed : list of str
        Those whose answer changed since they were marked.
    unstored : bool
        Their answers are not kept (graded before answers were kept).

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
    if unstored:
        text += ", answers not kept: grade it again with --regrade to mark it"
    return f"{note}; {text}" if note else text


def apply(rows: dict, marks: dict, digests: dict) -> int:
    """Fill the manual questions' columns from the marks, and each row's score and note.

    Only rows of sheets with manual questions that were graded change. A question
    whose kept answer has a mark with its digest gets the mark's points; one with an
    answer kept but no such mark is blank (to mark); one with no answer kept keeps the
    grade's own points (0: not answered, or not a text or figure). The score is the sum
    of the row's question columns. Applying twice changes nothing.

    Parameters
    ----------
    rows : dict of str to dict
        Submission -> CSV row (as written, or as read back).
    marks : dict
        (submission, question) -> :class:`Mark`.
    digests : dict
        Submission -> {question id: digest} of the answers kept (:class:`Store`).

    Returns
    -------
    int
        Questions still to mark over all rows.
    """
    left = 0
    for key, row in rows.items():
        sheet = SHEETS.get(str(row.get("sheet") or ""))
        if sheet is None or not sheet.manual or not_graded(row) \
                or str(row.get("score", "")).strip() == "":
            continue
        kept = digests.get(key)
        pending, changed = [], []
        for q in sheet.manual:
            if kept is None:  # graded before answers were kept: blank is still to mark
                if str(row.get(q.id, "")).strip() == "":
                    pending.append(q)
                continue
            if q.id not in kept:
                continue
            m = marks.get((key, q.id))
            if m is not None and m.points is not None and m.digest == kept[q.id]:
                row[q.id] = round_points(m.points)
                continue
            if m is not None and m.points is not None:
                changed.append(q.id)
            row[q.id] = ""
            pending.append(q)
        row["score"] = total(row.get(q.id, "") for q in sheet.questions)
        row["note"] = pending_note(row.get("note"), pending, changed,
                                   unstored=kept is None and bool(pending))
        left += len(pending)
    return left
