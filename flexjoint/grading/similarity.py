"""Similarity hints: submissions of one sheet that look copied from one another.

After a batch is graded, :func:`mark` adds a hint to the ``note`` of each row
that shares with another student's submission of the same sheet

* the **same file** (the bytes' SHA-256): one notebook handed in under two names
  or by two students (not the sheet handed in blank: it has code or answers of
  the student's);
* **identical answer-cell code**: a code cell of at least :data:`MIN_TOKENS`
  Python tokens that is the same once comments, blank lines and spacing are
  removed (:func:`normal_code`). A placeholder or a check cell is shorter; a cell
  shared by more than :func:`common_limit` students of the sheet is the lesson's
  or the sheet's own code, not a copy, and is left out;
* **identical number answers, not all right**: the same value (as the feedback
  shows it, 6 significant figures) for every one of at least :data:`MIN_ANSWERS`
  answered number questions, where one of them is wrong for its own variant. Two
  students with one variant who are both right agree by necessity and are not
  flagged; with different variants (their keys differ) identical values mean one
  of them answered the other's numbers.

It is a hint for the instructor to look, never a change of score. The note
reads ``similar to <submission>: identical code in cells 4, 7`` (the cells of
this notebook), several others joined by `` / ``. A submission's names in it
are :func:`~flexjoint.grading.escape.path_text` of its path, student ids
:func:`~flexjoint.grading.escape.terminal_text`, and a ``;`` (which separates
the note's parts) is written ``\\;``.

Cost: everything goes through hash buckets -- a bucket per file hash, per
(sheet, cell) and per (sheet, answer set) -- so a class of 10,000 costs a pass
over its cells; a bucket lists at most :data:`SHOWN` others for each member,
never every pair.
"""

from __future__ import annotations

import hashlib
import io
import re
import tokenize
from dataclasses import dataclass, field

from ..exercises.questions import SHEETS
from .escape import terminal_text
from .submission import code_cells

__all__ = ["MIN_TOKENS", "MIN_ANSWERS", "SHOWN", "MAX_CELL", "Print", "normal_code", "fingerprint",
           "kept_print", "common_limit", "mark", "flagged", "PREFIX"]

#: Fewest Python tokens (comments and layout not counted) of a cell whose copy is a hint.
MIN_TOKENS = 40
#: Fewest answered number questions whose identical values are a hint.
MIN_ANSWERS = 3
#: Other submissions a note names, at most (the rest are counted).
SHOWN = 3
#: How a similarity hint starts in the note.
PREFIX = "similar to "
#: Longest cell tokenized, characters; a longer one is compared line by line (cheaper).
MAX_CELL = 100_000

_SKIP = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT,
         tokenize.ENDMARKER, tokenize.ENCODING}
_LAYOUT = {tokenize.NEWLINE: "\n", tokenize.INDENT: "{", tokenize.DEDENT: "}"}


@dataclass
class Print:
    """What a submission is compared by.

    Attributes
    ----------
    sheet : str
        Its sheet id ("" when unknown).
    person : str
        Who handed it in: the student id, or the submission itself when it names none.
    digest : str
        SHA-256 of the file ("" when unread).
    cells : dict of str to int
        Hash of each non-trivial code cell's :func:`normal_code` -> its cell number.
    answers : tuple or None
        ``(question id, shown value)`` of each answered number question; None when
        unknown (not graded in this batch) or fewer than :data:`MIN_ANSWERS`.
    wrong : bool
        One of `answers` is wrong for the submission's own variant.
    """

    sheet: str
    person: str
    digest: str = ""
    cells: dict = field(default_factory=dict)
    answers: tuple | None = None
    wrong: bool = False


def normal_code(source: str) -> tuple[str, int]:
    """A code cell without comments, blank lines or spacing, and its number of tokens.

    Parameters
    ----------
    source : str
        The cell's source (student code: it is tokenized, never run).

    Returns
    -------
    (str, int)
        The tokens joined by single spaces (indentation and line ends kept as
        markers, so blocks still differ), and how many tokens it has, ``...`` not
        counted. Source that does not tokenize (a magic, an unclosed string) or
        is longer than :data:`MAX_CELL` is compared line by line, ``#`` to the end
        of a line dropped.

    Examples
    --------
    >>> normal_code("x = 1  # one\\n\\n\\ny=x*2")
    ('x = 1 \\n y = x * 2 \\n', 8)
    >>> normal_code("x = 1\\n")[0] == normal_code("x=1   # the same\\n")[0]
    True
    """
    try:
        if len(source) > MAX_CELL:
            raise ValueError("too long to tokenize")
        toks = list(tokenize.generate_tokens(io.StringIO(source).readline))
    except (tokenize.TokenError, SyntaxError, ValueError, RecursionError):
        lines = [" ".join(line.split("#", 1)[0].split()) for line in source.splitlines()]
        lines = [x for x in lines if x]
        return "\n".join(lines), sum(len(x.split()) for x in lines)
    words, count = [], 0
    for t in toks:
        if t.type in _LAYOUT:
            words.append(_LAYOUT[t.type])
        elif t.type not in _SKIP:
            words.append(t.string)
            count += t.string != "..."
    return " ".join(words), count


def _is_setup(source: str) -> bool:
    """The sheet's setup cell (its numbers and the checker), the same for a whole variant."""
    return source.lstrip().startswith("# Sheet ") and "Checker(" in source


def fingerprint(sheet, person: str, digest: str, cells, verdicts=None) -> Print:
    """A submission's :class:`Print`.

    Parameters
    ----------
    sheet : flexjoint.exercises.questions.Sheet or None
    person : str
        The student id, or the submission's own name when it names no student.
    digest : str
        SHA-256 of the file, hex ("" when unknown).
    cells : list of [int, str]
        ``[cell number, source]`` of each code cell.
    verdicts : dict of str to flexjoint.exercises.checks.Verdict, optional
        The graded answers; without them the answers are unknown.

    Returns
    -------
    Print
    """
    out = Print(sheet.id if sheet is not None else "", person, digest)
    for number, source in cells:
        if _is_setup(source):
            continue
        text, count = normal_code(source)
        if count >= MIN_TOKENS:
            out.cells.setdefault(hashlib.sha256(text.encode("utf-8", "replace")).hexdigest(),
                                 number)
    if sheet is not None and verdicts:
        answered = [(q.id, verdicts[q.id]) for q in sheet.questions
                    if q.kind == "number" and q.id in verdicts
                    and verdicts[q.id].state in ("correct", "partial", "wrong")
                    and not verdicts[q.id].message.startswith("not graded")]
        if len(answered) >= MIN_ANSWERS:
            out.answers = tuple((qid, v.shown) for qid, v in answered)
            out.wrong = any(v.state != "correct" for _, v in answered)
    return out


def kept_print(path, key: str, row: dict) -> Print:
    """The :class:`Print` of a submission an earlier batch graded (its file read again, not run).

    Parameters
    ----------
    path : Path
        The file.
    key : str
        Its row's ``submission``.
    row : dict
        Its CSV row (``sheet`` and ``student``).

    Returns
    -------
    Print
        Without answers (they are not in the CSV).
    """
    digest, cells = code_cells(path)
    return fingerprint(SHEETS.get(row.get("sheet") or ""), row.get("student") or key, digest,
                       cells)


def common_limit(count: int) -> int:
    """Most students who may share a cell before it counts as the lesson's or the sheet's code.

    Parameters
    ----------
    count : int
        Submissions of the sheet in the batch.

    Returns
    -------
    int
        ``max(5, count // 10)``.
    """
    return max(5, count // 10)


def _name(key: str) -> str:
    return terminal_text(key).replace(";", "\\;")


def _groups(prints: dict):
    """(kind, members) of every bucket with two people or more; members: key -> [cell numbers]."""
    buckets = {}
    per_sheet = {}
    for key, p in prints.items():
        per_sheet[p.sheet] = per_sheet.get(p.sheet, 0) + 1
        if p.digest and (p.cells or p.answers is not None):  # not a sheet handed in blank
            buckets.setdefault(("file", p.digest), {})[key] = []
        for h, number in p.cells.items():
            buckets.setdefault(("code", p.sheet, h), {}).setdefault(key, []).append(number)
        if p.answers is not None:
            buckets.setdefault(("answers", p.sheet, p.answers), {})[key] = []
    for bucket, members in buckets.items():
        if len(members) < 2:
            continue
        people = {prints[k].person for k in members}
        if len(people) < 2:
            continue
        if bucket[0] == "code" and len(people) > common_limit(per_sheet[bucket[1]]):
            continue  # the lesson's or the sheet's own code
        if bucket[0] == "answers" and not any(prints[k].wrong for k in members):
            continue  # one variant, all right: they agree because they are right
        yield bucket[0], members


def _findings(prints: dict) -> dict:
    """key -> ({other key: {"file", "cells", "answers"}}, how many more others it shares with).

    Each bucket is sorted once and each member takes the first :data:`SHOWN` others of
    it, so a bucket of m members costs m log m, not m² (a class that all hands in one file).
    """
    found, more = {}, {}
    for kind, members in _groups(prints):
        order = sorted(members)
        count = {}
        for k in order:
            count[prints[k].person] = count.get(prints[k].person, 0) + 1
        for key in order:
            me = prints[key]
            mine = found.setdefault(key, {})
            others = len(order) - count[me.person]
            taken = 0
            for other in order:
                if taken == SHOWN:
                    break
                if prints[other].person == me.person:
                    continue
                taken += 1
                if other not in mine and len(mine) >= SHOWN:
                    continue
                what = mine.setdefault(other, {"file": False, "cells": [], "answers": 0})
                if kind == "file":
                    what["file"] = True
                elif kind == "code":
                    what["cells"] += members[key]
                else:
                    what["answers"] = len(me.answers)
            more[key] = max(more.get(key, 0), others - taken)
    return {k: (v, more.get(k, 0)) for k, v in found.items() if v}


def _text(found: dict, extra: int) -> str:
    parts = []
    for other in sorted(found):
        what = found[other]
        if what["file"]:
            reasons = ["identical file"]
        else:
            reasons = []
            cells = sorted(set(what["cells"]))
            if cells:
                reasons.append(f"identical code in cell{'s' if len(cells) > 1 else ''} "
                               + ", ".join(map(str, cells)))
            if what["answers"]:
                reasons.append(f"the same answers to {what['answers']} number questions, "
                               "not all right")
        parts.append(f"{PREFIX}{_name(other)}: {' and '.join(reasons)}")
    text = " / ".join(parts)
    return text + (f" / and {extra} more" if extra else "")


_OLD = re.compile(r"(?:^|; )" + PREFIX + r"(?:[^;\\]|\\.)*")


def mark(rows: dict, prints: dict) -> list[str]:
    """Write the similarity hints into the rows' notes, in place.

    Parameters
    ----------
    rows : dict of str to dict
        Submission -> CSV row (all rows of the CSV).
    prints : dict of str to Print
        The :class:`Print` of each submission of this batch. Their notes' hints are
        written anew; a hint a row had that this batch could not check again (the
        answers of a row it did not grade) is kept.

    Returns
    -------
    list of str
        The submissions flagged, sorted.
    """
    findings = _findings(prints)
    flagged_keys = []
    for key in prints:
        row = rows.get(key)
        if row is None:
            continue
        note = str(row.get("note") or "")
        old = _OLD.search(note)
        rest = _OLD.sub("", note).strip("; ")
        found, extra = findings.get(key, ({}, 0))
        text = _text(found, extra) if found else ""
        if old and prints[key].answers is None:  # not graded now: keep what it said before
            named = tuple(f"{PREFIX}{_name(o)}: " for o in found)
            kept = [seg for seg in old.group(0).lstrip("; ").split(" / ")
                    if "same answers" in seg and not seg.startswith(named)]
            text = " / ".join([text] * bool(text) + kept)
        if text:
            flagged_keys.append(key)
        row["note"] = "; ".join(x for x in (rest, text) if x)
    return sorted(flagged_keys)


def flagged(rows: dict, keys) -> list[str]:
    """The batch's closing lines about similar submissions (empty when none).

    Parameters
    ----------
    rows : dict of str to dict
        Submission -> CSV row.
    keys : iterable of str
        The batch's submissions, in order.

    Returns
    -------
    list of str
        A count, then ``<submission>: <hint>`` for at most 10 of them.
    """
    hits = []
    for key in keys:
        m = _OLD.search(str(rows.get(key, {}).get("note") or ""))
        if m:
            hits.append(f"  {terminal_text(key)}: {m.group(0).lstrip('; ')}")
    if not hits:
        return []
    head = (f"{len(hits)} submission{'s' if len(hits) > 1 else ''} look like another "
            "student's (a hint in the note column, not a change of score):")
    tail = [f"  ... and {len(hits) - 10} more (see the note column)"] if len(hits) > 10 else []
    return [head, *hits[:10], *tail]
