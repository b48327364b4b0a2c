"""Nothing a student writes is trusted as text: feedback, terminal, CSV cells.

A hostile class puts markup, escape sequences, control bytes, forged lines
and spreadsheet formulas wherever it can reach: a file name, the student id
in its metadata, an exception message, an answer's ``repr``, a line of its
source. The feedback must render as the text itself (as Markdown and as
HTML, raw HTML allowed), the terminal must get no control character and a
spreadsheet must evaluate no cell. Most tests here need no kernel: a
submission that names a student the roster lacks never runs.
"""

from __future__ import annotations

import csv
import html.parser
import json
import re
import unicodedata
from pathlib import Path

import pytest

from flexjoint.exercises.checks import Verdict
from flexjoint.exercises.questions import SHEETS
from flexjoint.grading.escape import UNSAFE, csv_cell, csv_value, markdown_text
from flexjoint.grading.feedback import write_feedback
from flexjoint.grading.results import read_rows, write_rows
from flexjoint.grading.submission import Submission

SHEET = SHEETS["02_twist_under_load"]

#: What a hostile notebook puts into every field it controls.
SCRIPT = "<script>alert('script')</script>"
IMG = '<img src=x onerror="alert(\'img\')">'
LINK = "[click](javascript:alert('link'))"
AUTOLINK = "<javascript:alert('auto')>"
ANSI = "\x1b[2J\x1b]0;pwned\x07"
CONTROL = "nul\x00bel\x07bs\x08del\x7f"
FORGED = "\n# Feedback: forged.ipynb\n\n- score: 11 / 11\n"
MATH = r"$\Huge\text{score: 11 / 11}$ \(x\)"
BIDI = "\u202eevil\u202c"
HOSTILE = f"{SCRIPT} {IMG} {LINK} {AUTOLINK} {ANSI} {CONTROL} {FORGED} {MATH} {BIDI}"
FORMULA = '=HYPERLINK("http://evil.example/?"&A1, "x")'


def _verdicts():
    out = {}
    for i, q in enumerate(SHEET.questions):
        if i == 0:
            out[q.id] = Verdict("correct", q.points, q.points, "", HOSTILE)
        else:
            out[q.id] = Verdict("wrong", 0, q.points, f"raised ValueError: {HOSTILE}", HOSTILE)
    return out


def _hostile_feedback(folder: Path, name: str = "x.ipynb") -> str:
    sub = Submission(Path("subs") / f"{IMG}{ANSI}{name}", sheet=SHEET, seed=0,
                     student=f"{FORGED}{SCRIPT}", sources=["x"] * 12,
                     cells=[[i, "x"] for i in range(1, 13)])
    graded = {"status": f"ok {FORGED}", "score": 1, "max_score": SHEET.max_score,
              "verdicts": _verdicts()}
    result = {"cell_errors": [{"cell": 3, "error": f"ValueError: {HOSTILE}"}],
              "stopped": {"cell": 5, "of": 12, "started": True, "source": HOSTILE[:60]},
              "deaths": [], "output_bytes": 0}
    write_feedback(sub, graded, result, folder)
    (md,) = folder.glob("*.md")
    return md.read_text(encoding="utf-8")


class _Tags(html.parser.HTMLParser):
    """Every tag and attribute of an HTML text, and its text."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.tags, self.attrs, self.text = [], [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        self.attrs += [(tag, k, v) for k, v in attrs]

    def handle_data(self, data):
        self.text.append(data)


def _renderings(text: str) -> dict:
    """The feedback as HTML, by the Markdown libraries notebooks use (raw HTML allowed)."""
    import mistune
    from markdown_it import MarkdownIt

    return {"mistune": mistune.html(text),  # nbconvert's library; passes raw HTML through
            "markdown-it": MarkdownIt("commonmark", {"html": True}).enable("table").render(text)}


#: The HTML the grader's own Markdown makes (headings, lists, bold, tables, paragraphs).
ALLOWED_TAGS = {"h1", "p", "ul", "li", "strong", "em", "table", "thead", "tbody", "tr", "th",
                "td", "code", "br"}


def test_every_control_and_format_character_is_unsafe():
    chars = [chr(c) for c in range(0x110000)
             if unicodedata.category(chr(c)) in ("Cc", "Cf", "Zl", "Zp", "Cs")]
    assert UNSAFE.sub("", "".join(chars)) == ""
    assert not UNSAFE.search("Zoë Ó'Brien 名前 δ=0.5 → ✓ 😀")  # ordinary text is kept


def test_feedback_forges_no_heading_or_score_and_keeps_no_control_byte(tmp_path):
    text = _hostile_feedback(tmp_path)
    lines = text.splitlines()
    assert [x for x in lines if x.startswith("#")] == [lines[0]]
    assert len([x for x in lines if x.startswith("- score:")]) == 1
    assert "- score: 1 / " in text
    assert not re.search("[\x00-\x09\x0b-\x1f\x7f]", text)
    assert "<" not in text and "$" not in text and "\\(" not in text


@pytest.mark.parametrize("library", ["mistune", "markdown-it"])
def test_feedback_renders_as_its_text_in_html(tmp_path, library):
    text = _hostile_feedback(tmp_path)
    page = _renderings(text)[library]
    tags = _Tags()
    tags.feed(page)
    assert set(tags.tags) <= ALLOWED_TAGS, set(tags.tags) - ALLOWED_TAGS
    assert {(t, k) for t, k, _ in tags.attrs} <= {("th", "style"), ("td", "style"),
                                                  ("th", "align"), ("td", "align")}
    assert tags.tags.count("h1") == 1
    shown = "".join(tags.text)
    assert "javascript:" not in "".join(v or "" for *_, v in tags.attrs)
    # the student's text is there to read, as text: markup, forged lines and all
    assert SCRIPT in shown and IMG in shown and "[click](javascript:alert('link'))" in shown
    assert "␛[2J␛]0;pwned␇" in shown and "nul␀bel␇bs␈del␡" in shown
    assert "␊# Feedback: forged.ipynb␊␊- score: 11 / 11␊" in shown
    assert "⟨U+202E⟩evil⟨U+202C⟩" in shown
    assert "＄＼Huge＼text{score: 11 / 11}＄ ＼(x＼)" in shown  # no math for MathJax


def test_a_long_field_is_cut_with_a_note():
    text = markdown_text("x" * 1000)
    assert text == "x" * 300 + " … (cut: 700 more characters)"
    assert markdown_text("# 1. heading") == "\\# 1. heading"
    assert markdown_text("12. item") == "12\\. item" and markdown_text("- item") == "\\- item"
    assert markdown_text("---") == "\\---" and markdown_text("-0.5 N m") == "-0.5 N m"


@pytest.mark.browser
def test_feedback_in_a_browser_runs_no_script(tmp_path, browser):
    """The hostile feedback, turned into HTML by mistune, in headless Chromium: no dialog."""
    page_file = tmp_path / "feedback.html"
    page_file.write_text("<!doctype html><meta charset=utf-8><body>"
                         + _renderings(_hostile_feedback(tmp_path))["mistune"], encoding="utf-8")
    dialogs = []
    page = browser[0].new_page()
    try:
        # the session's browser aborts every request not to 127.0.0.1; this file is local
        page.route("file://**", lambda route: route.continue_())
        page.on("dialog", lambda d: (dialogs.append(d.message), d.dismiss()))
        page.goto(page_file.as_uri())
        page.wait_for_timeout(300)
        found = page.evaluate("document.querySelectorAll('script, img, iframe, a').length")
        text = page.evaluate("document.body.innerText")
    finally:
        page.close()
    assert dialogs == [] and found == 0
    assert SCRIPT in text


# -- spreadsheets ----------------------------------------------------------------------------
@pytest.mark.parametrize("value, cell", [
    ("=1+1", "'=1+1"), ("+1+1.ipynb", "'+1+1.ipynb"), ("-2+3", "'-2+3"), ("@SUM(A1)", "'@SUM(A1)"),
    ("\t=1", "'\t=1"), ("\r=1", "'\r=1"), ("\uff1d1+1", "'\uff1d1+1"), ("'=1", "''=1"),
    ("-2.5", "-2.5"), ("+3", "+3"), ("1e-3", "1e-3"), (7, 7), (-0.5, -0.5), ("ada", "ada"),
    ("'quoted'", "'quoted'"), ("", ""),
])
def test_csv_cells_a_spreadsheet_would_evaluate_get_a_quote(value, cell):
    assert csv_cell(value) == cell
    if isinstance(value, str):
        assert csv_value(cell) == value  # read back exactly


def _raw_cells(path: Path) -> list[str]:
    with open(path, newline="", encoding="utf-8") as fh:
        return [c for row in csv.reader(fh) for c in row]


def _evaluated(cells) -> list[str]:
    """Cells a spreadsheet would read as a formula (numbers are numbers, not formulas)."""
    number = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
    return [c for c in cells if c[:1] in "=+-@\t\r\n\uff1d\uff0b\uff0d\uff20" and c
            and not number.fullmatch(c)]


def test_the_grades_csv_evaluates_nothing_and_reads_back(tmp_path):
    out = tmp_path / "grades.csv"
    rows = {"+1+1.ipynb": {"submission": "+1+1.ipynb", "sheet": "", "status": "error: x",
                           "score": 0, "student": FORMULA, "note": "-1+1"},
            "b.ipynb": {"submission": "b.ipynb", "sheet": "02_twist_under_load", "status": "ok",
                        "score": -1.5, "max_score": 12, "student": "@bob", "seed": 3}}
    write_rows(out, {k: dict(v) for k, v in rows.items()},
               ["submission", "sheet", "status", "score", "max_score", "student", "seed", "note"])
    assert _evaluated(_raw_cells(out)) == []
    assert "-1.5" in _raw_cells(out)  # a number stays a number
    back = read_rows(out)
    assert set(back) == {"+1+1.ipynb", "b.ipynb"}
    assert back["+1+1.ipynb"]["student"] == FORMULA and back["b.ipynb"]["student"] == "@bob"


# -- a whole class that attacks the text: grade --roster, export, key ------------------------
@pytest.fixture(scope="module")
def poisoned(fjx, tmp_path_factory):
    """Notebooks naming students the roster lacks (no kernel runs), graded, then exported."""
    d = tmp_path_factory.mktemp("poisoned")
    roster = d / "roster.csv"
    with open(roster, "w", newline="", encoding="utf-8") as fh:
        csv.writer(fh).writerows([["student", "name", "id"], ["ada", FORMULA, "1001"],
                                  ["bob", "+Bob", "1002"], ["sam", "-1-1", "1004"], ["cy", "@Cy", "1003"]])
    nb = fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb")
    subs = d / "subs"
    names = {"ansi": f"{ANSI}.ipynb", "formula": "+1+1.ipynb", "plain": "plain.ipynb"}
    students = {"ansi": f"{ANSI}mallory", "formula": FORMULA, "plain": "eve"}
    for key, name in names.items():
        nb.metadata["flexjoint"]["student"] = students[key]
        fjx.write(nb, subs / name)
    out = d / "grades.csv"
    grade = fjx.flexjoint("grade", *sorted(names.values()), "--out", out, "--roster", roster,
                          "--feedback", d / "feedback", cwd=subs)  # as `grade *.ipynb` names them
    canvas = fjx.flexjoint("export", out, "--roster", roster, "--out", d / "canvas.csv",
                           "--missing", "blank", cwd=d)  # every student a row: nobody handed in
    plain = fjx.flexjoint("export", out, "--roster", roster, "--format", "plain", "--out",
                          d / "plain.csv", cwd=d)
    key = fjx.flexjoint("key", "--roster", roster, "--out", d / "key.csv", cwd=d)
    return {"d": d, "grade": grade, "canvas": canvas, "plain": plain, "key": key, "out": out}


def test_grade_prints_no_control_character(poisoned):
    r = poisoned["grade"]
    assert r.returncode == 0, r.stderr
    printed = r.stdout + r.stderr
    assert not re.search("[\x00-\x09\x0b-\x1f\x7f]", printed), printed
    assert "\\x1b[2J\\x1b]0;pwned\\x07.ipynb" in printed  # shown, escaped


def test_a_row_that_never_ran_scores_0_and_is_not_listed_as_not_graded(poisoned):
    r = poisoned["grade"]
    assert "3 submissions, 0 ok; grades in" in r.stdout and "not graded" not in r.stdout
    with open(poisoned["out"], newline="", encoding="utf-8") as fh:
        assert [row["score"] for row in csv.DictReader(fh)] == ["0", "0", "0"]


def test_grade_writes_no_formula_into_the_grades_csv(poisoned):
    cells = _raw_cells(poisoned["out"])
    assert _evaluated(cells) == []
    assert "'+1+1.ipynb" in cells  # the file name, neutralised


@pytest.mark.parametrize("which", ["canvas", "plain"])
def test_export_writes_no_formula_and_prints_no_control_character(poisoned, which):
    r = poisoned[which]
    assert r.returncode == 0, r.stderr
    assert not re.search("[\x00-\x09\x0b-\x1f\x7f]", r.stdout + r.stderr), r.stderr
    cells = _raw_cells(poisoned["d"] / f"{which}.csv")
    assert _evaluated(cells) == []
    if which == "canvas":
        assert "'" + FORMULA in cells and "'+Bob" in cells and "'@Cy" in cells
        assert "'-1-1" in cells


def test_the_key_writes_no_formula_and_numbers_stay_numbers(poisoned):
    r = poisoned["key"]
    assert r.returncode == 0, r.stderr
    assert _evaluated(_raw_cells(poisoned["d"] / "key.csv")) == []
    with open(poisoned["d"] / "key.csv", newline="", encoding="utf-8") as fh:
        negative = [row["expected"] for row in csv.DictReader(fh)
                    if row["expected"].startswith(("-", "'"))]
    assert negative and all(float(x) < 0 for x in negative)  # numbers, not quoted text


def test_feedback_of_the_poisoned_rows_is_inert(poisoned):
    files = sorted((poisoned["d"] / "feedback").glob("*.md"))
    assert len(files) == 3
    for f in files:
        text = f.read_text(encoding="utf-8")
        assert not re.search("[\x00-\x09\x0b-\x1f\x7f]", text)
        assert [x for x in text.splitlines() if x.startswith("#")] == [text.splitlines()[0]]


# -- one real kernel: an exception message and a repr straight from the student's code -------
@pytest.mark.slow
def test_a_notebooks_own_messages_and_values_are_inert_in_its_feedback(fjx, tmp_path):
    nb = fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb")
    hostile = json.dumps(HOSTILE)
    nb = fjx.with_cells(nb, f"raise ValueError({hostile})",
                        f"class Evil:\n    def __repr__(self):\n        return {hostile}\n"
                        "hold_u = Evil()\nstiff_effect = " + hostile)
    sub = fjx.write(nb, tmp_path / "subs" / "evil.ipynb")
    r = fjx.flexjoint("grade", sub, "--out", tmp_path / "g.csv", "--feedback", tmp_path / "fb",
                      "--timeout", 60)
    assert r.returncode == 0, r.stderr
    (md,) = (tmp_path / "fb").glob("*.md")
    text = md.read_text(encoding="utf-8")
    assert not re.search("[\x00-\x09\x0b-\x1f\x7f]", text)
    assert len([x for x in text.splitlines() if x.startswith("- score:")]) == 1
    for library, page in _renderings(text).items():
        tags = _Tags()
        tags.feed(page)
        assert set(tags.tags) <= ALLOWED_TAGS, (library, set(tags.tags))
        assert tags.tags.count("h1") == 1, library
        assert "ValueError" in "".join(tags.text) and SCRIPT in "".join(tags.text), library
