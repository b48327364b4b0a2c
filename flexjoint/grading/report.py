"""Item analysis of a class: ``python -m flexjoint report grades.csv --out DIR``.

It writes ``DIR/index.html``, one page that needs no server (open it from the
file system: its figures are PNGs inside the page, each with its alt text and a
caption, and it has no script and loads nothing), and ``DIR/items.csv``, a row
per sheet and question. Per sheet of the grades:

* the **score distribution** (a histogram) and the **share right per question**
  (a bar chart), drawn with matplotlib in the course's Okabe-Ito colours;
* per question: the submissions counted, the **share right** (full points), the
  **mean points**, the **discrimination index** (:func:`point_biserial`), the
  **most frequent wrong answers** and the **hints fired** (from the answer store
  beside the CSV, :mod:`flexjoint.grading.store`: the value as the feedback
  quotes it, and the hint's sentence, counted across variants), and how many
  left it unanswered;
* **similar submissions**: every row whose ``note`` has a similarity hint (a
  part that starts with ``similar``), with the note as it is.

A partly right answer (partial credit) counts among the wrong answers; a question
marked by hand counts only the rows already marked. Counted are the rows of a sheet
of the bank that have a score and count for their student: a duplicate that ``grade
--duplicates`` left out is not, nor a row that was not graded (blank score); both are
counted apart. Every text a
student controls -- file names, student ids, answers, notes -- goes into the
page through :func:`flexjoint.grading.escape.html_text` and into the CSV
through :func:`~flexjoint.grading.escape.csv_cell`.
"""

from __future__ import annotations

import base64
import csv
import io
import os
import re
import statistics
import tempfile
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from ..core.validate import UsageError
from ..exercises.questions import SHEETS
from .escape import csv_value, html_text, path_text
from .files import read_text, write_csv
from .results import counted, not_graded
from .store import read_answers

__all__ = ["SHOWN", "ITEM_COLUMNS", "point_biserial", "Item", "SheetStats", "analyse",
           "similar_rows", "figures", "write_report", "add_arguments", "run"]

#: Wrong answers and hints listed per question (the most frequent first).
SHOWN = 3
#: The columns of ``items.csv``.
ITEM_COLUMNS = ["sheet", "question", "kind", "points", "counted", "right", "share_right",
                "mean_points", "discrimination", "unanswered", "wrong_answers", "hints"]
#: Digits in a hint: a variant's own numbers, masked to count one hint across the class.
_DIGITS = re.compile(r"\d+(?:\.\d+)?(?:e[-+]?\d+)?")
#: The parts of a note (``; `` separates them; ``\;`` is a ``;`` inside one).
_PARTS = re.compile(r"(?<!\\); ")


def point_biserial(right, rest) -> float | None:
    """The discrimination index of one question: the point-biserial correlation.

    ``r = (M1 - M0) / s * sqrt(p q)``: `M1` and `M0` are the mean rest scores of
    the submissions that got the question right and of the others, `s` the
    standard deviation of all rest scores (population form), `p` the share right
    and ``q = 1 - p``. The rest score is the sheet's score without this
    question's points (the corrected item-total correlation), so a question does
    not correlate with itself. Near 1: the students who do well on the rest of
    the sheet get it right; near 0 or below: it does not separate them (a key or
    a wording to check).

    Parameters
    ----------
    right : sequence of bool
        Whether each submission got the question right.
    rest : sequence of float
        Each submission's rest score, points.

    Returns
    -------
    float or None
        In [-1, 1]; None when it is undefined: fewer than 3 submissions, all
        or none right, or every rest score alike.

    Examples
    --------
    >>> round(point_biserial([True, True, False, False], [9, 7, 4, 2]), 4)
    0.9285
    >>> point_biserial([True, True, True], [1, 2, 3]) is None
    True
    """
    n = len(right)
    if n < 3 or n != len(rest):
        return None
    ones = [x for r, x in zip(right, rest) if r]
    zeros = [x for r, x in zip(right, rest) if not r]
    s = statistics.pstdev(rest)
    if not ones or not zeros or s == 0:
        return None
    p = len(ones) / n
    return (statistics.fmean(ones) - statistics.fmean(zeros)) / s * (p * (1 - p)) ** 0.5


@dataclass
class Item:
    """One question's statistics over the submissions counted.

    Attributes
    ----------
    qid, kind : str
    points : int
        The bank's points for it.
    counted, right, unanswered : int
        Submissions counted; of them, with full points; and with no answer
        (from the answer store).
    mean_points : float or None
    discrimination : float or None
        :func:`point_biserial`.
    wrong : list of (str, int)
        The most frequent wrong answers as the feedback quotes them, and how often.
    hints : list of (str, int)
        The hints fired most, and how often.
    """

    qid: str
    kind: str
    points: int
    counted: int = 0
    right: int = 0
    unanswered: int = 0
    mean_points: float | None = None
    discrimination: float | None = None
    wrong: list = field(default_factory=list)
    hints: list = field(default_factory=list)

    @property
    def share_right(self) -> float | None:
        """Share of the submissions counted with full points (0..1), None if none."""
        return self.right / self.counted if self.counted else None


@dataclass
class SheetStats:
    """A sheet's statistics.

    Attributes
    ----------
    sheet : flexjoint.exercises.questions.Sheet
    scores : list of float
        The score of each submission counted, points.
    items : list of Item
        In the sheet's order.
    not_graded, not_counted, unstored : int
        Rows left out because they were not graded, or are duplicates that do
        not count; rows counted whose answers are not in the store.
    """

    sheet: object
    scores: list = field(default_factory=list)
    items: list = field(default_factory=list)
    not_graded: int = 0
    not_counted: int = 0
    unstored: int = 0


def _number(text) -> float | None:
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def _top(counter: Counter, shown: dict | None = None) -> list:
    """The :data:`SHOWN` most frequent entries (ties by text), each with how often."""
    ranked = sorted(counter.items(), key=lambda kv: (-kv[1], kv[0]))[:SHOWN]
    return [((shown or {}).get(k, k), n) for k, n in ranked]


def analyse(rows: dict, records: dict) -> list[SheetStats]:
    """The statistics of every sheet of the bank that `rows` hold.

    Parameters
    ----------
    rows : dict of str to dict
        The grades CSV's rows by submission.
    records : dict of str to dict
        The answer store's records by submission (may be empty).

    Returns
    -------
    list of SheetStats
        In the bank's order.
    """
    out = []
    for sheet in SHEETS.values():
        mine = [(k, r) for k, r in sorted(rows.items()) if r.get("sheet") == sheet.id]
        if not mine:
            continue
        st = SheetStats(sheet)
        use = []
        for k, r in mine:
            if not_graded(r) or _number(r.get("score")) is None:
                st.not_graded += 1
            elif not counted(r):
                st.not_counted += 1
            else:
                use.append((k, r))
        st.scores = [_number(r["score"]) for _, r in use]
        st.unstored = sum(1 for k, _ in use if k not in records)
        for q in sheet.questions:
            item = Item(q.id, q.kind, q.points)
            pts, right, wrong, hints, shown, totals = [], [], Counter(), Counter(), {}, []
            for (k, r), total in zip(use, st.scores):
                got = _number(r.get(q.id))
                if q.kind == "manual" and got is None:
                    continue  # still to mark by hand: not counted yet
                totals.append(total)
                verdict = ((records.get(k) or {}).get("verdicts") or {}).get(q.id) or {}
                full = verdict.get("max") if isinstance(verdict.get("max"), int) else q.points
                pts.append(got or 0.0)
                right.append(got is not None and got >= full > 0)
                if verdict.get("state") == "unanswered":
                    item.unanswered += 1
                elif verdict.get("state") in ("wrong", "partial") and not right[-1]:
                    wrong[str(verdict.get("shown"))] += 1
                    if verdict.get("hint"):
                        masked = _DIGITS.sub("#", verdict["hint"])
                        hints[masked] += 1
                        shown.setdefault(masked, verdict["hint"])
            item.counted, item.right = len(totals), sum(right)
            item.mean_points = statistics.fmean(pts) if pts else None
            item.discrimination = point_biserial(right, [s - p for s, p in zip(totals, pts)])
            item.wrong, item.hints = _top(wrong), _top(hints, shown)
            st.items.append(item)
        out.append(st)
    return out


def similar_rows(rows: dict) -> list[tuple[str, dict, str]]:
    """The rows whose note holds a similarity hint, with that part of the note.

    Parameters
    ----------
    rows : dict of str to dict

    Returns
    -------
    list of (str, dict, str)
        Submission, row and the note's similarity parts, sorted by sheet and submission.

    Examples
    --------
    >>> rows = {"a": {"sheet": "x", "note": "duplicate, counted (highest score): ...; "
    ...                                      "similar to b: identical code in cell 4"}}
    >>> similar_rows(rows)[0][2]
    'similar to b: identical code in cell 4'
    """
    out = []
    for key, row in rows.items():
        parts = [p for p in _PARTS.split(str(row.get("note") or "")) if
                 p.lower().startswith("similar")]
        if parts:
            out.append((key, row, "; ".join(parts)))
    return sorted(out, key=lambda x: (str(x[1].get("sheet") or ""), x[0]))


def _png(fig) -> str:
    """A figure's PNG, base64 (for a data URI)."""
    from ..view.chart import Chart

    return base64.b64encode(Chart(fig, "-").png()).decode("ascii")


def figures(st: SheetStats) -> list[tuple[str, str]]:
    """The sheet's two figures: (PNG as base64, one-line description) each.

    The score histogram (one bar per point, the mean dashed) and the share right
    per question (one bar each, in the sheet's order).

    Parameters
    ----------
    st : SheetStats

    Returns
    -------
    list of (str, str)
    """
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ..view.chart import DPI, WIDTH, finish_axes
    from ..view.style import DASHED, OKABE_ITO

    sheet, scores = st.sheet, st.scores
    most = sheet.max_score
    fig = Figure(figsize=(WIDTH, 2.8), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.hist(scores, bins=np.arange(-0.5, most + 1.5, 1.0), color=OKABE_ITO["blue"],
            edgecolor="white", label="submissions")
    if scores:
        mean = statistics.fmean(scores)
        ax.axvline(mean, color=OKABE_ITO["vermillion"], linestyle=DASHED,
                   label=f"mean {mean:.1f} points")
    ax.set_xlim(-0.5, most + 0.5)
    if most <= 20:
        ax.set_xticks(range(most + 1))
    ax.yaxis.get_major_locator().set_params(integer=True)
    finish_axes(ax, "Score (points)", "Submissions (count)", legend=False)
    ax.legend(frameon=False, fontsize="small", loc="upper left")
    if scores:
        hist = (f"Histogram of the {len(scores)} scores of sheet {sheet.id} (0 to {most} "
                f"points): mean {statistics.fmean(scores):.1f}, median "
                f"{statistics.median(scores):g}, lowest {min(scores):g}, highest {max(scores):g}; "
                f"{sum(s == most for s in scores)} with full marks, "
                f"{sum(s == 0 for s in scores)} with 0.")
    else:
        hist = f"Histogram of the scores of sheet {sheet.id}: no submission counted."
    out = [(_png(fig), hist)]
    items = st.items
    fig = Figure(figsize=(WIDTH, 0.9 + 0.28 * len(items)), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    share = [100.0 * (it.share_right or 0.0) for it in items]
    ax.barh(range(len(items)), share, color=OKABE_ITO["bluish_green"])
    ax.set_yticks(range(len(items)), [it.qid for it in items], fontsize="small")
    ax.invert_yaxis()
    ax.set_xlim(0, 100)
    ax.set_xlabel("Submissions right (%)")
    ax.set_ylabel("Question")
    ax.grid(True, axis="x", color="#dddddd", linewidth=0.6)
    ax.set_axisbelow(True)
    ranked = sorted(items, key=lambda it: it.share_right or 0.0)
    low = ", ".join(f"{it.qid} {100 * (it.share_right or 0):.0f} %" for it in ranked[:3])
    bars = (f"Bar chart of the share of the {len(scores)} submissions of sheet {sheet.id} that got "
            f"each of its {len(items)} questions right; the fewest: {low}.")
    out.append((_png(fig), bars))
    return out


_CSS = """
body { font: 15px/1.45 system-ui, sans-serif; max-width: 72rem; margin: 1.5rem auto;
       padding: 0 1rem; color: #111; }
table { border-collapse: collapse; margin: 0.8rem 0 1.6rem; font-size: 0.9rem; }
th, td { border: 1px solid #ccc; padding: 0.25rem 0.5rem; text-align: left; vertical-align: top; }
th { background: #f2f2f2; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 0.8rem 0; }
figcaption { font-size: 0.9rem; color: #333; max-width: 40rem; }
img { max-width: 100%; height: auto; }
code { font-size: 0.9em; }
"""


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _fmt(x, pattern: str = "{:.2f}") -> str:
    return "—" if x is None else pattern.format(x)


def _listed(pairs) -> str:
    return "<br>".join(f"{html_text(text)} ({n})" for text, n in pairs) or "—"


def _sheet_html(st: SheetStats, figs) -> list[str]:
    s = st.sheet
    scores = st.scores
    left = []
    if st.not_graded:
        left.append(f"{st.not_graded} not graded")
    if st.not_counted:
        left.append(f"{_count(st.not_counted, 'duplicate')} not counted")
    if st.unstored:
        left.append(f"{st.unstored} counted without stored answers (no wrong answers or hints "
                    "from them: graded before the answer store)")
    lines = [f'<section id="sheet-{s.id}">',
             f"<h2>{html_text(s.id)} — {html_text(s.title)}</h2>",
             f"<p>{_count(len(scores), 'submission')} counted"
             + (f" ({'; '.join(left)})" if left else "") + "."
             + (f" Mean {statistics.fmean(scores):.2f} of {s.max_score} points, median "
                f"{statistics.median(scores):g}." if scores else "") + "</p>"]
    for png, text in figs:
        alt = html_text(text, 600)
        lines += ["<figure>", f'<img src="data:image/png;base64,{png}" alt="{alt}">',
                  f"<figcaption>{alt}</figcaption>", "</figure>"]
    lines += ["<table>", "<thead><tr><th>question</th><th>kind</th><th>points</th>"
              "<th>share right</th><th>mean points</th><th>discrimination</th>"
              "<th>unanswered</th><th>most frequent wrong answers</th><th>hints fired</th>"
              "</tr></thead>", "<tbody>"]
    for it in st.items:
        lines.append(
            f"<tr><td><code>{html_text(it.qid)}</code></td><td>{it.kind}</td>"
            f'<td class="n">{it.points}</td>'
            f'<td class="n">{_fmt(it.share_right, "{:.0%}")}</td>'
            f'<td class="n">{_fmt(it.mean_points)}</td>'
            f'<td class="n">{_fmt(it.discrimination)}</td>'
            f'<td class="n">{it.unanswered}</td>'
            f"<td>{_listed(it.wrong)}</td><td>{_listed(it.hints)}</td></tr>")
    lines += ["</tbody>", "</table>", "</section>"]
    return lines


def _similar_html(found) -> list[str]:
    lines = ['<section id="similar">', "<h2>Similar submissions</h2>"]
    if not found:
        return lines + ["<p>No row's note flags a similar submission.</p>", "</section>"]
    lines += [f"<p>{_count(len(found), 'row')} whose note flags a similar submission (a hint to "
              "look, not a verdict; the scores are as graded).</p>", "<table>",
              "<thead><tr><th>sheet</th><th>submission</th><th>student</th><th>score</th>"
              "<th>note</th></tr></thead>", "<tbody>"]
    for key, row, note in found:
        lines.append(f"<tr><td>{html_text(row.get('sheet') or '')}</td><td>{html_text(key)}</td>"
                     f"<td>{html_text(row.get('student') or '')}</td>"
                     f'<td class="n">{html_text(row.get("score") or "")}</td>'
                     f"<td>{html_text(note, 1000)}</td></tr>")
    return lines + ["</tbody>", "</table>", "</section>"]


def write_report(grades: Path, out: Path, progress=None) -> list[SheetStats]:
    """Write ``out/index.html`` and ``out/items.csv`` for the grades CSV `grades`.

    Parameters
    ----------
    grades : Path
        A grades CSV of ``python -m flexjoint grade``; its answer store beside it
        is read when there is one.
    out : Path
        The folder (created if needed); only those two files are written there,
        each atomically.
    progress : callable, optional
        Called with the number of sheets; returns a
        :class:`flexjoint.view.progress.Progress`, advanced once per sheet.

    Returns
    -------
    list of SheetStats

    Raises
    ------
    UsageError
        An unreadable grades file, one without the columns ``submission``, ``sheet``
        and ``score``, or `out` that is a file.
    """
    text = read_text(grades, "GRADES")
    reader = csv.DictReader(io.StringIO(text))
    try:
        raw = list(reader)
    except csv.Error as exc:
        raise UsageError(f"GRADES: {path_text(grades)} line {reader.line_num} is not valid CSV "
                         f"({exc})") from None
    missing = [c for c in ("submission", "sheet", "score") if c not in (reader.fieldnames or [])]
    if missing:
        raise UsageError(f"GRADES: {path_text(grades)} has no column(s) {', '.join(missing)}; "
                         "give a grades file of python -m flexjoint grade")
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out: {path_text(out)} is a file; give a folder for the report")
    rows = {}
    for r in raw:
        row = {k: csv_value(v) if isinstance(v, str) else v for k, v in r.items() if k}
        if row.get("submission"):
            rows[row["submission"]] = row
    try:
        records = read_answers(grades)
    except UsageError as exc:
        raise UsageError(str(exc).replace("--out:", "GRADES:", 1)) from None
    stats = analyse(rows, records)
    meter = progress(len(stats)) if progress else None
    body = []
    try:
        for st in stats:
            body += _sheet_html(st, figures(st))
            if meter is not None:
                meter.advance()
    finally:
        if meter is not None:
            meter.close()
    contents = "".join(f'<li><a href="#sheet-{st.sheet.id}">{html_text(st.sheet.id)}</a> '
                       f"({len(st.scores)} counted)</li>" for st in stats)
    page = ["<!doctype html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
            '<meta name="viewport" content="width=device-width, initial-scale=1">',
            f"<title>Item analysis: {html_text(grades.name)}</title>", f"<style>{_CSS}</style>",
            "</head>", "<body>", "<h1>Item analysis</h1>",
            f"<p>From <code>{html_text(path_text(grades))}</code>: {len(rows)} rows"
            + ("" if records else " (no answer store beside it: no wrong answers or hints)")
            + f"; written {time.strftime('%Y-%m-%d %H:%M')}. Share right: the submissions "
              "counted with the question's full points. Discrimination: the point-biserial "
              "correlation between getting the question right and the rest of the sheet's "
              "score (−1 to 1; near 0 or below, the question does not separate the students "
              "who do well from the others: check its key and wording).</p>",
            f'<nav><ul>{contents}<li><a href="#similar">similar submissions</a></li></ul></nav>',
            *body, *_similar_html(similar_rows(rows)), "</body>", "</html>"]
    out.mkdir(parents=True, exist_ok=True)
    _write_text(out / "index.html", "\n".join(page) + "\n")
    table = [ITEM_COLUMNS]
    for st in stats:
        for it in st.items:
            table.append([st.sheet.id, it.qid, it.kind, it.points, it.counted, it.right,
                          _fmt(it.share_right, "{:.4f}").replace("—", ""),
                          _fmt(it.mean_points, "{:.4f}").replace("—", ""),
                          _fmt(it.discrimination, "{:.4f}").replace("—", ""), it.unanswered,
                          " | ".join(f"{t} ({n})" for t, n in it.wrong),
                          " | ".join(f"{t} ({n})" for t, n in it.hints)])
    write_csv(out / "items.csv", table)
    return stats


def _write_text(path: Path, text: str) -> None:
    """Write a text file atomically (a temporary file in its folder, then :func:`os.replace`)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        fh.write(text)
    os.replace(tmp, path)


def add_arguments(parser):
    """Add the ``report`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``report`` subparser; gets ``GRADES`` and ``--out``.
    """
    parser.add_argument("grades", metavar="GRADES",
                        help="grades CSV of python -m flexjoint grade (its answer store "
                             "NAME.answers.jsonl beside it gives the wrong answers and hints)")
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="folder for index.html (open it in a browser, no server needed) "
                             "and items.csv")


def run(args) -> int:
    """Write the item analysis of a grades CSV.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``report`` (see :func:`add_arguments`).

    Returns
    -------
    int
        0. Bad input raises :class:`flexjoint.core.validate.UsageError`.
    """
    from ..view.progress import Progress
    from .escape import terminal_text

    out = Path(args.out)
    stats = write_report(Path(args.grades), out, progress=lambda n: Progress(n, "report"))
    print(terminal_text(f"{len(stats)} sheets, {sum(len(s.scores) for s in stats)} submissions "
                        f"counted; report in {out / 'index.html'} and {out / 'items.csv'}"))
    return 0
