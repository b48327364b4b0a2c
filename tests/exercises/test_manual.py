"""Questions marked by hand: recorded in the notebook, kept by the grader, marked with
``python -m flexjoint manual``, merged into the grades, and kept over every rerun of ``grade``.

The class is made from the real sheet 03 (its master, its student copy); every expected
score comes from the question bank (its points, its reference functions).
"""

from __future__ import annotations

import base64
import csv
import html.parser
import math
import struct
from pathlib import Path

import pytest

from flexjoint.exercises import _encode
from flexjoint.exercises.answers import Figure, Opaque, decode_manual
from flexjoint.exercises.checks import Checker
from flexjoint.exercises.questions import SHEETS, Question
from flexjoint.exercises.sheets import placeholder
from flexjoint.grading import manual
from flexjoint.grading.escape import csv_value

S = SHEETS["03_modal"]
TIMEOUT = 30  # s per notebook: a sheet takes ~3 s; matplotlib's first import in a fresh kernel more

#: A student text that tries every way out of a page, a spreadsheet and a terminal.
HOSTILE = ("</textarea></pre><script>alert(1)</script><img src=x onerror=alert(2)> "
           '=HYPERLINK("http://evil.example/","click") \x1b[31mred\x07\u202eevil\x00 ')
HOSTILE_ID = '=HYPERLINK("http://evil.example/")'


def _png_size(b64: str):
    data = base64.b64decode(b64)
    assert data[:8] == _encode.PNG_SIGNATURE
    return struct.unpack(">II", data[16:24])


# -- in the notebook ------------------------------------------------------------------------
def test_check_records_a_text_or_a_figure_and_says_who_marks_it(capsys):
    from matplotlib.figure import Figure as MplFigure

    for feedback in ("full", "form"):
        check = Checker("03_modal", feedback=feedback)
        check("why_lag", "The spring must accelerate the load.")
        check("why_lag", ...)
        check("why_lag", 0.05)
        fig = MplFigure()
        fig.add_subplot().plot([0, 1], [1, 0])
        check("release_plot", fig)
        check("release_plot", fig.axes[0])
        check("release_plot", "a plot")
        lines = capsys.readouterr().out.splitlines()
        assert lines[0] == ("• why_lag: recorded (a text of 36 characters) — a person marks it "
                            "after you hand the sheet in")
        assert lines[1].startswith("… why_lag: not answered yet — replace the ... with your answer")
        assert lines[2].startswith("✗ why_lag: not yet — why_lag should be your answer as text")
        assert lines[3] == lines[4] == ("• release_plot: recorded (a figure) — a person marks it "
                                        "after you hand the sheet in")
        assert lines[5].startswith("✗ release_plot: not yet — release_plot should be a "
                                   "matplotlib figure")


def test_a_manual_question_says_what_to_hand_in():
    q = S.question("why_lag")
    assert placeholder(q) == 'why_lag = ...  # your answer: a few sentences in quotes, "..."'
    assert "(2 points, marked by hand)" in q.render(S.params())
    assert placeholder(S.question("release_plot")).startswith("release_plot = ...  # your answer:")
    assert S.max_score == sum(q.points for q in S.questions)
    assert [q.id for q in S.manual] == ["why_lag", "release_plot"]


@pytest.mark.parametrize("kw", [{"kind": "manual"}, {"kind": "number", "manual": "text"},
                                {"kind": "manual", "manual": "essay"}])
def test_a_manual_question_needs_its_form(kw):
    with pytest.raises(ValueError, match="manual question needs manual="):
        Question("x", 1, text="?", expected=lambda p: "", **kw)


# -- what leaves the kernel ---------------------------------------------------------------
def test_the_encoder_keeps_a_bounded_text_and_a_bounded_png():
    from matplotlib.figure import Figure as MplFigure

    e = _encode.encode_manual("é" * 50_000, "text")
    assert len(e["v"]) == _encode.MANUAL_TEXT and e["n"] == 50_000
    text = decode_manual(e, "text")
    assert text == "é" * _encode.MANUAL_TEXT and text.length == 50_000
    fig = MplFigure(figsize=(40, 10))  # 4000 x 1000 px at the usual 100 dpi
    fig.add_subplot().plot(range(10))
    e = _encode.encode_manual(fig, "figure")
    width, height = _png_size(e["png"])
    assert max(width, height) <= _encode.FIGURE_PIXELS
    assert isinstance(decode_manual(e, "figure"), Figure)
    small = _encode.encode_manual(fig, "figure", limit=1000)
    assert small["t"] == "other" and "more than the grader keeps" in small["repr"]
    assert isinstance(decode_manual(small, "figure"), Opaque)

    class Hostile:
        def savefig(self, *a, **k):
            raise RuntimeError("no")

    assert _encode.encode_manual(Hostile(), "figure")["t"] == "other"


@pytest.mark.parametrize("e", [
    {"t": "figure", "png": "<img src=x onerror=alert(1)>"},
    {"t": "figure", "png": base64.b64encode(b"GIF89a not a png").decode()},
    {"t": "figure", "png": "A" * (_encode.FIGURE_TEXT + 4)},
    {"t": "figure", "png": 7},
])
def test_a_figure_that_is_not_a_bounded_png_is_not_kept(e):
    value = decode_manual(e, "figure")
    assert isinstance(value, Opaque) and value.type == "figure"


# -- applying marks (no kernel) -----------------------------------------------------------
def _row(key, **cols):
    row = {"submission": key, "sheet": S.id, "status": "ok", "score": "", "note": ""}
    row.update({q.id: 1 for q in S.questions if q.kind != "manual"})
    row.update({q.id: "" for q in S.manual}, **cols)
    return row


def test_marks_fill_their_columns_only_for_the_answer_they_were_given_to():
    auto = sum(1 for q in S.questions if q.kind != "manual")  # a point each (_row)
    rows = {"a": _row("a", score=auto), "b": _row("b", score=auto), "c": _row("c", score=auto)}
    digests = {"a": {"why_lag": "d1", "release_plot": "d2"},
               "b": {"why_lag": "new", "release_plot": "d3"}, "c": {}}
    rows["c"]["release_plot"] = 0  # not a figure: the grade's 0 stands
    rows["c"]["why_lag"] = 0
    marks = {("a", "why_lag"): manual.Mark("a", "why_lag", 1.5, "ok", "d1"),
             ("b", "why_lag"): manual.Mark("b", "why_lag", 2, "", "old")}
    for _ in range(2):  # applying twice changes nothing
        left, typed = manual.apply(rows, marks, digests)
        assert left == 3 and typed == []
        assert rows["a"]["why_lag"] == 1.5 and rows["a"]["release_plot"] == ""
        assert rows["a"]["score"] == auto + 1.5
        assert rows["a"]["note"] == "manual: 1 question to mark (2 points pending: release_plot)"
        assert rows["b"]["why_lag"] == "" and rows["b"]["score"] == auto
        assert rows["b"]["note"] == ("manual: 2 questions to mark (4 points pending: why_lag, "
                                     "release_plot), the answer to why_lag changed since it was "
                                     "marked")
        assert rows["c"]["note"] == "" and rows["c"]["score"] == auto


# -- a class, end to end ------------------------------------------------------------------
def _figure_cell(name):
    return ("from matplotlib.figure import Figure\n"
            f"{name} = Figure(figsize=(4, 3))\n{name}.add_subplot().plot([0, 1], [1, 0])")


@pytest.fixture(scope="module")
def graded(fjx, tmp_path_factory):
    """Three students of sheet 03, graded once: ada (the master), bob (modal_angles wrong on
    one call, a text and a figure), eve (a hostile text and id, no figure)."""
    d = tmp_path_factory.mktemp("manual")
    ada = fjx.read(fjx.SOLUTIONS / "03_modal.ipynb")
    ada.metadata["flexjoint"]["student"] = "ada"
    ex = fjx.read(fjx.EXERCISES / "03_modal.ipynb")
    bob = fjx.with_cells(ex, "def modal_angles(alpha, twist, Jm, Jl):\n"
                             "    if Jm == 0.05:\n        return [0.0, 0.0]\n"
                             "    return [alpha + Jl / (Jm + Jl) * twist, alpha - Jm / (Jm + Jl) * twist]",
                         'why_lag = "The spring must push the load; that needs a twist."',
                         _figure_cell("release_plot"))
    bob.metadata["flexjoint"]["student"] = "bob"
    eve = fjx.with_cells(ex, f"why_lag = {HOSTILE!r} + 'x' * 100_000", "release_plot = 42")
    eve.metadata["flexjoint"]["student"] = HOSTILE_ID
    for name, nb in (("ada", ada), ("bob", bob), ("eve", eve)):
        fjx.write(nb, d / "subs" / f"{name}.ipynb")
    # relative paths: the rows' keys (subs/ada.ipynb) hold in a copy of the folder too
    run = fjx.flexjoint("grade", "subs", "--out", "grades.csv", "--timeout", TIMEOUT, "--jobs", 2,
                        "--feedback", "feedback", cwd=d)
    assert run.returncode == 0, run.stderr
    return d


def _rows(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return {Path(r["submission"]).stem: {k: csv_value(v) for k, v in r.items()}
                for r in csv.DictReader(fh)}


def _auto(row):
    return sum(float(row[q.id]) for q in S.questions if q.kind != "manual")


@pytest.mark.slow
def test_the_grade_leaves_manual_questions_blank_and_scores_partly_right_functions(graded):
    rows = _rows(graded / "grades.csv")
    q = S.question("modal_angles")
    n = len(q.call_inputs(S.params()))
    assert rows["bob"]["modal_angles"] == f"{math.floor(q.points * (n - 1) * 100 / n) / 100:g}"
    assert rows["ada"]["modal_angles"] == str(q.points)
    for who in ("ada", "bob"):
        assert rows[who]["why_lag"] == rows[who]["release_plot"] == ""  # blank, not 0
        assert rows[who]["note"] == ("manual: 2 questions to mark (4 points pending: why_lag, "
                                     "release_plot)")
        assert float(rows[who]["score"]) == _auto(rows[who])
        assert rows[who]["max_score"] == str(S.max_score)
    assert rows["ada"]["score"] == str(S.max_score - 4)
    assert rows["eve"]["release_plot"] == "0" and rows["eve"]["why_lag"] == ""
    text = next((graded / "feedback").glob("*ada*.md")).read_text()
    assert "| `why_lag` | to mark / 2 |" in text and "(4 points still to mark by hand)" in text
    assert "| `release_plot` | to mark / 2 | a figure |" in text


def _sheet(fjx, d, out):
    r = fjx.flexjoint("manual", d / "grades.csv", "--sheet", "03_modal", "--out", out, cwd=d)
    assert r.returncode == 0, r.stderr
    return r


@pytest.mark.slow
def test_the_marking_sheet_escapes_and_bounds_what_students_wrote(fjx, graded):
    _sheet(fjx, graded, graded / "sheet.csv")
    with open(graded / "sheet.csv", newline="", encoding="utf-8") as fh:
        raw = list(csv.DictReader(fh))
    # question by question, then by student id (eve's starts with "=")
    assert [(csv_value(r["student"]), r["question"]) for r in raw] == (
        [(s, "why_lag") for s in sorted(["ada", "bob", HOSTILE_ID])]
        + [("ada", "release_plot"), ("bob", "release_plot")])
    eve = next(r for r in raw if r["submission"].endswith("eve.ipynb"))
    assert eve["student"] == "'" + HOSTILE_ID  # a spreadsheet shows it as text
    assert csv_value(eve["student"]) == HOSTILE_ID
    answer = eve["answer"]
    assert not any(ch in answer for ch in "\x1b\x07\x00\u202e")  # named, not copied
    assert "␛[31mred␇⟨U+202E⟩evil␀" in answer
    assert len(answer) < _encode.MANUAL_TEXT + 200 and "has 100" in answer
    assert next(r for r in raw if r["question"] == "release_plot")["answer"].startswith(
        "[a figure")
    _sheet(fjx, graded, graded / "sheet.html")
    page = (graded / "sheet.html").read_text(encoding="utf-8")

    class Tags(html.parser.HTMLParser):
        def __init__(self):
            super().__init__()
            self.tags = []

        def handle_starttag(self, tag, attrs):
            self.tags.append((tag, dict(attrs)))

    parser = Tags()
    parser.feed(page)
    scripts = [a for t, a in parser.tags if t == "script"]
    assert len(scripts) == 2 and scripts[0].get("type") == "application/json"
    assert [t for t, _ in parser.tags].count("textarea") == 5
    images = [a for t, a in parser.tags if t == "img"]
    assert len(images) == 2 and all(a["src"].startswith("data:image/png;base64,") for a in images)
    assert all(set(a) == {"class", "alt", "src"} for a in images)  # no onerror= came through
    assert "<script>alert" not in page and "</textarea></pre><script>" not in page
    assert "&lt;/textarea&gt;&lt;/pre&gt;&lt;script&gt;alert(1)" in page
    assert "\x1b" not in page and "\u202e" not in page
    csp = next(a["content"] for t, a in parser.tags
               if t == "meta" and a.get("http-equiv") == "Content-Security-Policy")
    assert "default-src 'none'" in csp and "script-src 'sha256-" in csp  # only its own script
    assert len(page) < 200_000  # eve's 100,000 characters are not all there


def _fill(path, marks, out):
    """Fill a marking sheet: (student, question) -> (points, comment)."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        points, comment = marks.get((csv_value(r["student"]), r["question"]), ("", ""))
        r["points"], r["comment"] = points, comment
    with open(out, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return out


@pytest.mark.slow
def test_marks_merge_into_the_grades_and_survive_every_rerun(fjx, graded, tmp_path):
    import shutil

    d = tmp_path / "class"
    shutil.copytree(graded, d)
    _sheet(fjx, d, d / "sheet.csv")
    filled = _fill(d / "sheet.csv", {("ada", "why_lag"): ("2", "clear"),
                                     ("bob", "why_lag"): ("1.5", "- say why torque needs twist"),
                                     ("ada", "release_plot"): ("2", "")}, d / "filled.csv")
    r = fjx.flexjoint("manual", d / "grades.csv", "--merge", filled, cwd=d)
    assert r.returncode == 0, r.stderr
    # 5 answers to mark (eve handed in no figure), 3 marked
    assert "merged 3 marks" in r.stdout and "; 2 questions still to mark" in r.stdout

    def check():
        rows = _rows(d / "grades.csv")
        assert rows["ada"]["score"] == str(S.max_score) and rows["ada"]["note"] == ""
        assert rows["bob"]["why_lag"] == "1.5" and rows["bob"]["release_plot"] == ""
        assert float(rows["bob"]["score"]) == _auto(rows["bob"]) + 1.5
        assert rows["bob"]["note"] == ("manual: 1 question to mark (2 points pending: "
                                       "release_plot)")
        return rows

    check()
    marks = (d / "grades.marks.csv").read_text(encoding="utf-8")
    r = fjx.flexjoint("grade", "subs", "--out", "grades.csv", cwd=d)  # resumes: nothing to run
    assert r.returncode == 0, r.stderr
    check()
    r = fjx.flexjoint("grade", "subs", "--out", "grades.csv", "--regrade", "--timeout", TIMEOUT,
                      "--jobs", 2, "--feedback", "feedback2", cwd=d)
    assert r.returncode == 0, r.stderr
    check()
    assert (d / "grades.marks.csv").read_text(encoding="utf-8") == marks  # grade never writes it
    text = next((d / "feedback2").glob("*bob*.md")).read_text()
    assert "| `why_lag` | 1.5 / 2 |" in text and "marked by hand: - say why torque needs twist" \
        in text
    r = fjx.flexjoint("grade", "--out", "grades.csv", "--rescore", cwd=d)  # no notebook runs
    assert r.returncode == 0, r.stderr
    assert "edited by hand" not in r.stdout and "0 changed" in r.stdout, r.stdout  # a mark is not
    check()
    # bob changes his text and hands in again: back to "to mark", his old mark kept
    nb = fjx.read(d / "subs" / "bob.ipynb")
    nb.cells = [c for c in nb.cells if not c.source.startswith("why_lag =")]
    fjx.write(fjx.with_cells(nb, 'why_lag = "Because of the spring."'), d / "subs" / "bob.ipynb")
    r = fjx.flexjoint("grade", "subs/bob.ipynb", "--out", "grades.csv", "--regrade",
                      "--timeout", TIMEOUT, cwd=d)
    assert r.returncode == 0, r.stderr
    rows = _rows(d / "grades.csv")
    assert rows["bob"]["why_lag"] == "" and "changed since it was marked" in rows["bob"]["note"]
    assert (d / "grades.marks.csv").read_text(encoding="utf-8") == marks


@pytest.mark.slow
def test_a_mark_typed_into_the_grades_csv_is_kept_as_a_mark(fjx, graded, tmp_path):
    import shutil

    d = tmp_path / "class"
    shutil.copytree(graded, d)
    with open(d / "grades.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        if r["submission"].endswith("bob.ipynb"):
            r["why_lag"] = "1"  # typed in a spreadsheet, not merged
    with open(d / "grades.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    r = fjx.flexjoint("grade", "subs/bob.ipynb", "--out", "grades.csv", "--regrade", "--timeout",
                      TIMEOUT, cwd=d)
    assert r.returncode == 0, r.stderr
    bob = _rows(d / "grades.csv")["bob"]
    assert bob["why_lag"] == "1" and float(bob["score"]) == _auto(bob) + 1
    assert bob["note"] == "manual: 1 question to mark (2 points pending: release_plot)"
    marks = manual.read_marks(d / "grades.marks.csv")
    assert marks[("subs/bob.ipynb", "why_lag")].points == 1
    assert marks[("subs/bob.ipynb", "why_lag")].comment == manual.TYPED


@pytest.mark.slow
@pytest.mark.parametrize("mark, words", [
    (("why_lag", "3"), "points must be a number from 0 to 2, got '3'"),
    (("why_lag", "-1"), "points must be a number from 0 to 2, got '-1'"),
    (("why_lag", "nan"), "points must be a number from 0 to 2, got 'nan'"),
    (("why_lag", "two"), "points must be a number from 0 to 2, got 'two'"),
    (("period", "1"), "'period' is not a question marked by hand on 03_modal"),
    (("release_plot", "1"), "has no answer to mark for release_plot"),  # eve's 42: no figure
])
def test_a_bad_mark_is_one_line_naming_its_row_and_question_and_nothing_is_written(
        fjx, graded, tmp_path, mark, words):
    import shutil

    d = tmp_path / "class"
    shutil.copytree(graded, d)
    before = (d / "grades.csv").read_bytes()
    qid, points = mark
    sheet = d / "bad.csv"
    sheet.write_text("submission,question,points,comment\n"
                     "subs/ada.ipynb,why_lag,1,\n"
                     f"subs/eve.ipynb,{qid},{points},\n", encoding="utf-8")
    r = fjx.flexjoint("manual", d / "grades.csv", "--merge", sheet, cwd=d)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert f"bad.csv line 3 (question {qid})" in r.stderr and words in r.stderr
    assert (d / "grades.csv").read_bytes() == before
    assert not (d / "grades.marks.csv").exists()


@pytest.mark.slow
def test_a_merge_names_an_unknown_submission_and_the_options_are_checked(fjx, graded, tmp_path):
    sheet = tmp_path / "x.csv"
    sheet.write_text("submission,question,points\nnowhere.ipynb,why_lag,1\n", encoding="utf-8")
    r = fjx.flexjoint("manual", graded / "grades.csv", "--merge", sheet)
    assert r.returncode == 2 and "line 2 (question why_lag): submission 'nowhere.ipynb' is not in" \
        in r.stderr
    for args, words in ((["--out", tmp_path / "m.txt"], "--out must end in .csv"),
                        ([], "give --out FILE"),
                        (["--out", graded / "grades.csv"], "is the GRADES file"),
                        (["--merge", sheet, "--sheet", "03_modal"], "--sheet is for --out")):
        r = fjx.flexjoint("manual", graded / "grades.csv", *args)
        assert r.returncode == 2 and words in r.stderr and len(r.stderr.splitlines()) == 1, \
            r.stderr
    r = fjx.flexjoint("manual", tmp_path / "none.csv", "--out", tmp_path / "m.csv")
    assert r.returncode == 2 and "GRADES: cannot read" in r.stderr


def test_the_item_analysis_counts_a_manual_question_once_marked_and_partial_answers_as_wrong():
    from flexjoint.grading.report import analyse

    auto = {q.id: q.points for q in S.questions if q.kind != "manual"}
    rows = {}
    for key, why_lag in (("a", 2), ("b", 1.5), ("c", "")):
        row = {"submission": key, "sheet": S.id, "status": "ok", "note": "", **auto,
               "why_lag": why_lag, "release_plot": ""}
        row["score"] = sum(x for x in row.values() if isinstance(x, (int, float)))
        rows[key] = {k: str(v) for k, v in row.items()}
    rows["c"]["period"] = "0.5"
    records = {"c": {"verdicts": {"period": {"state": "partial", "shown": "0.2838 s"}}}}
    (st,) = analyse(rows, records)
    items = {it.qid: it for it in st.items}
    assert items["why_lag"].counted == 2 and items["why_lag"].mean_points == 1.75
    assert items["why_lag"].right == 1
    assert items["release_plot"].counted == 0 and items["release_plot"].mean_points is None
    assert items["period"].counted == 3 and items["period"].wrong == [("0.2838 s", 1)]


def test_only_the_graders_own_note_says_questions_are_to_mark():
    """``has_pending`` (export's warning) reads the note ``pending_note`` writes, and not a file
    name in another note that copies its words (notes write a student's ``;`` as ``\\;``)."""
    from flexjoint.grading.manual import has_pending, pending_note

    manual = [q for q in S.questions if q.kind == "manual"]
    assert has_pending(pending_note("", manual)) and has_pending(pending_note("similar to x", manual))
    assert not has_pending(pending_note("similar to x", []))
    assert not has_pending("similar to a\\; manual: 2 questions to mark.ipynb: identical file")
