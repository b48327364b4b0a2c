"""One Markdown feedback report per submission (``grade --feedback DIR``).

Per question: the points (part of them where an answer is partly right), the
student's value and the reason or hint -- or, for a question a person marks, that
it is still to mark (or the mark and the marker's comment); above them, how the
run went (a kernel that died, a cell that did not finish, cells that raised).

Every text the student controls -- the file name, the student id, an
exception message, a value's ``repr``, a line of source, a status that quotes
them -- goes in through :func:`flexjoint.grading.escape.markdown_text`: it
shows as written and is never read as Markdown, HTML or math, so a notebook
cannot forge a heading, a score or a script in its own feedback.
"""

from __future__ import annotations

import hashlib
import os
import re
import unicodedata
from pathlib import Path

from ..exercises.checks import MANUAL, PARTIAL, points_text
from .escape import markdown_text as md
from .escape import path_text
from .submission import Submission, graded_seed

__all__ = ["NAME_BYTES", "OUTPUT_NOTE", "feedback_name", "write_feedback"]


#: Output a notebook may print before the feedback says it was cut (the grader keeps none).
OUTPUT_NOTE = 4 << 20


#: Most bytes of the readable part of a feedback file's name.
NAME_BYTES = 150


def feedback_name(path) -> str:
    """The feedback file of a submission: its name's last parts, made safe, and a digest.

    ``ada/02.ipynb`` gives ``ada_02.ipynb-1f3a….md``: letters of any script,
    digits, ``.``, ``_`` and ``-`` are kept (in Unicode NFC), anything else
    becomes ``_``, and no name starts with ``.`` or ``-`` (never hidden, never
    an option), whatever ``..`` the path holds. The digest of the exact name
    (its row in the CSV) keeps apart names that read alike -- ``ada/02.ipynb``
    and ``ada_02.ipynb``, ``zoë`` typed as one character or two -- so no
    student's feedback overwrites another's, and the same submission graded
    again writes the same file.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    str
    """
    key = path_text(path)
    digest = hashlib.sha256(key.encode("utf-8")).hexdigest()[:12]
    parts = [x for x in unicodedata.normalize("NFC", key).split("/") if x not in ("", ".", "..")]
    slug = re.sub(r"[^\w.-]+", "_", "_".join(parts[-3:])).strip("._-")
    while len(slug.encode("utf-8")) > NAME_BYTES:
        slug = slug[1:]
    slug = slug.lstrip("._-") or "submission"
    return f"{slug}-{digest}.md"


def write_feedback(sub: Submission, graded: dict, result: dict, folder: Path):
    """Write one submission's Markdown feedback report into `folder`.

    The file is named by :func:`feedback_name` and written atomically.

    Parameters
    ----------
    sub : Submission
        The submission, as :func:`flexjoint.grading.submission.prepare` read it.
    graded : dict
        Its scores, as :func:`flexjoint.grading.scoring.grade_one` returns them
        (``status``, ``score``, ``max_score`` and ``verdicts``).
    result : dict
        The worker's validated result (cell errors, where the run stopped,
        deaths, output bytes).
    folder : Path
        The ``--feedback`` folder; created if needed.
    """
    folder.mkdir(parents=True, exist_ok=True)
    sheet = sub.sheet
    seed = graded_seed(sub)
    if sheet is None:
        head = ["- sheet: unknown"]
    else:
        who = f", student {md(sub.student)}" if sub.student else ""
        head = [f"- sheet: {sheet.id} (variant {seed if seed is not None else 'unknown'}{who})"]
    if sub.issued is not None:
        head.append(f"- variant: graded as issued by the roster (seed {sub.issued}); the "
                    f"notebook's metadata says seed {sub.seed}")
    max_score = graded.get("max_score")
    pending = sum(v.max_points for v in (graded.get("verdicts") or {}).values()
                  if v.state == MANUAL)
    head += [f"- status: {md(graded['status'])}",
             "- score: none, not graded (the grader could not read the answers; the notebook will "
             "be graded again)" if graded.get("score") is None else
             f"- score: {points_text(graded['score'])}" + (f" / {max_score}" if max_score else "")
             + (f" ({pending} point{'s' if pending != 1 else ''} still to mark by hand)"
                if pending else "")]
    printed = result.get("output_bytes") or 0
    if printed > OUTPUT_NOTE:
        head.append(f"- output: the notebook printed {printed / (1 << 20):.1f} MB; the grader "
                    f"kept none of it beyond {OUTPUT_NOTE >> 20} MB (output was truncated; "
                    "answers are read by name, not from the output)")
    lines = [f"# Feedback: {md(str(sub.path))}", ""] + head + [""]
    deaths = result.get("deaths") or []
    cells = sorted((d[1], d[2]) for d in deaths if d[0] == "cell" and isinstance(d[1], int))
    if cells:
        n, how = cells[0]
        why = ("died (os._exit, a crash or a memory limit)" if how == "died" else
               "stopped sending readable messages (did the notebook patch json or the "
               "kernel?)")
        lines += [f"**The kernel {why} in cell {n}**: it was started again without cell {n} "
                  "and the cells after it, so only answers defined before it were graded.", ""]
    stop = result.get("stopped")
    if stop and "of" in stop:
        what = "did not finish within" if stop["started"] else "was not reached within"
        later = (f"cells {stop['cell'] + 1}–{stop['of']} never ran"
                 if stop["cell"] < stop["of"] else "no cells came after it")
        src = f" ({md(stop['source'])})" if stop["source"] else ""
        lines += [f"**The run stopped at cell {stop['cell']} of {stop['of']}**{src}: it {what} "
                  f"the time budget (--timeout), so {later}; answers defined there were not "
                  "graded.", ""]
    cell_errors = result.get("cell_errors") or []
    if cell_errors:
        lines.append("Cells that raised an error (later cells still ran and were graded):")
        lines += [f"- cell {e['cell']}: {md(e['error'])}" for e in cell_errors[:50]] + [""]
    if sheet is not None and graded.get("verdicts"):
        lines += ["| question | points | your value | reason |", "|---|---|---|---|"]
        for q in sheet.questions:
            v = graded["verdicts"][q.id]
            reason = "correct" if v.state == "correct" and not v.message else (
                ("not answered: " if v.state == "unanswered" and not
                 v.message.startswith("never ran") else "")
                + ("partly right: " if v.state == PARTIAL else "")
                + ("marked by hand, still to mark: " if v.state == MANUAL else "") + v.message)
            got = "to mark" if v.state == MANUAL else points_text(v.points)
            lines.append(f"| `{q.id}` | {got} / {v.max_points} | {md(v.shown)} | "
                         f"{md(reason)} |")
    text = "\n".join(lines) + "\n"
    target = folder / feedback_name(sub.path)
    tmp = target.with_suffix(".md.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, target)
