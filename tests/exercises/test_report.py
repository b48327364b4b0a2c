"""The item analysis, ``python -m flexjoint report grades.csv --out DIR``.

Nothing told the instructor which question the class missed, which hint fired
most or how the scores spread. The statistics here are checked by another route
than the report's own: the share right and mean points counted from the grades
CSV by hand, the discrimination index against ``scipy.stats.pointbiserialr`` and
``numpy.corrcoef``. The class is graded without kernels (``fakegrade``): each
answer is one the bank's own expected values make, so a class costs well under a
second. The page is read in Chromium by ``tests/browser/test_report_in_browser.py``.
"""

from __future__ import annotations

import base64
import csv
from html.parser import HTMLParser

import numpy as np
import pytest

import fakegrade
from flexjoint.cli import main
from flexjoint.exercises.questions import SHEETS
from flexjoint.grading.report import point_biserial
from flexjoint.grading.results import counted


def test_the_discrimination_index_is_the_point_biserial_correlation():
    stats = pytest.importorskip("scipy.stats")
    rng = np.random.default_rng(22)
    for n in (3, 8, 40, 300):
        right = rng.random(n) < 0.6
        right[:2] = [True, False]  # both groups present
        rest = rng.integers(0, 12, n) + 3.0 * right
        ours = point_biserial(right.tolist(), rest.tolist())
        assert ours == pytest.approx(stats.pointbiserialr(right, rest).statistic, abs=1e-12)
        assert ours == pytest.approx(np.corrcoef(right.astype(float), rest)[0, 1], abs=1e-12)
    assert point_biserial([True] * 5, [1, 2, 3, 4, 5]) is None  # everyone right
    assert point_biserial([True, False, True], [2, 2, 2]) is None  # no spread in the rest
    assert point_biserial([True, False], [1, 2]) is None  # too few


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("report")
    with pytest.MonkeyPatch.context() as mp:
        grades = fakegrade.report_class(d, mp)
    assert main(["report", str(grades), "--out", str(d / "report")]) == 0
    return grades, d / "report"


def test_items_csv_holds_what_the_grades_give_counted_by_hand(report):
    grades, out = report
    with open(grades, newline="", encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(fh) if r["sheet"] and r["score"] and counted(r)]
    with open(out / "items.csv", newline="", encoding="utf-8") as fh:
        items = list(csv.DictReader(fh))
    sheets = [s for s in SHEETS.values() if any(r["sheet"] == s.id for r in rows)]
    assert [(i["sheet"], i["question"]) for i in items] == [(s.id, q.id) for s in sheets
                                                             for q in s.questions]
    for i in items:
        q = SHEETS[i["sheet"]].question(i["question"])
        # a question marked by hand counts the rows marked (a blank is still to mark)
        mine = [r for r in rows if r["sheet"] == i["sheet"]
                and (q.kind != "manual" or r[q.id].strip())]
        if not mine:
            assert (i["counted"], i["mean_points"]) == ("0", ""), i
            continue
        pts = np.array([float(r[q.id]) for r in mine])
        rest = np.array([float(r["score"]) for r in mine]) - pts
        right = pts == q.points
        assert (int(i["counted"]), int(i["right"])) == (len(mine), right.sum())
        assert float(i["share_right"]) == pytest.approx(right.mean(), abs=5e-5)
        assert float(i["mean_points"]) == pytest.approx(pts.mean(), abs=5e-5)
        if 0 < right.sum() < len(mine) and np.ptp(rest) > 0:
            r = np.corrcoef(right.astype(float), rest)[0, 1]
            assert float(i["discrimination"]) == pytest.approx(r, abs=5e-5), i
        else:
            assert i["discrimination"] == ""
    by = {(i["sheet"], i["question"]): i for i in items}
    hold_u = by["02_twist_under_load", "hold_u"]
    assert hold_u["counted"] == "9"  # ada's second hand-in does not count (--duplicates highest)
    # three students flipped the sign, each with their own variant: three values, one hint
    assert len(hold_u["wrong_answers"].split(" | ")) == 3
    assert all(w.endswith(" N m (1)") for w in hold_u["wrong_answers"].split(" | "))
    assert hold_u["hints"].startswith("The sign of τl is flipped")
    assert hold_u["hints"].endswith("(3)")
    assert by["02_twist_under_load", "hold_twist"]["hints"].startswith("That looks like degrees")
    assert by["02_twist_under_load", "balanced_peak"]["unanswered"] == "2"
    assert repr(fakegrade.HOSTILE) in by["02_twist_under_load", "stiff_effect"]["wrong_answers"]


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.scripts = [], 0

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs))
        self.scripts += tag == "script"


def test_the_page_embeds_its_figures_and_escapes_every_student_text(report):
    grades, out = report
    text = (out / "index.html").read_text(encoding="utf-8")
    page = _Page()
    page.feed(text)
    assert len(page.images) == 4 and page.scripts == 0
    for img in page.images:
        kind, data = img["src"].split(",", 1)
        assert kind == "data:image/png;base64"
        assert base64.b64decode(data)[:8] == b"\x89PNG\r\n\x1a\n"
        assert img["alt"].startswith(("Histogram of the ", "Bar chart of the share of the "))
    assert "onerror" not in "".join(str(img) for img in page.images)
    assert "&lt;img src=x onerror=&quot;alert(1)&quot;&gt;" in text
    assert "<script>" not in text and "&lt;script&gt;alert(2)&lt;/script&gt;" in text
    similar = text[text.index('<section id="similar">'):]
    assert "1 row whose note flags a similar submission" in similar
    assert str(grades.parent / "in" / "ed" / "02_twist_under_load.ipynb") in similar


@pytest.mark.parametrize("make, args, words", [
    (None, ["nowhere.csv", "--out", "r"], "GRADES: cannot read nowhere.csv"),
    ("a,b\n1,2\n", ["g.csv", "--out", "r"], "GRADES: g.csv has no column(s) submission, sheet, "
                                           "score"),
    ("submission,sheet,score\n", ["g.csv", "--out", "g.csv"], "--out: g.csv is a file"),
])
def test_bad_report_arguments_are_one_line_exit_2(tmp_path, monkeypatch, capsys, make, args,
                                                  words):
    monkeypatch.chdir(tmp_path)
    if make:
        (tmp_path / "g.csv").write_text(make)
    assert main(["report", *args]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()
