"""The marking page of ``python -m flexjoint manual --out marks.html``, filled in headless Chromium.

A small class of sheet 03 is scored in this process from answers as the grader's cells
send them (no kernel), its marking page written, opened from disk (as an instructor
opens it: no server) and filled: a mark out of range is refused, two marks are typed,
the page saves its CSV, and ``manual --merge`` puts those marks into the grades.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from flexjoint.cli import main
from flexjoint.exercises import _encode
from flexjoint.exercises.questions import SHEETS

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.timeout(300)]

S = SHEETS["03_modal"]


def _class(folder: Path) -> Path:
    """grades.csv (and the answers kept beside it) of two students: ada hands in a text and
    a figure, eve a hostile text."""
    from matplotlib.figure import Figure

    from flexjoint.grading import results
    from flexjoint.grading.freeze import freeze, key_of
    from flexjoint.grading.manual import Marks
    from flexjoint.grading.scoring import grade_one
    from flexjoint.grading.store import AnswerStore, make_record
    from flexjoint.grading.submission import Submission

    fig = Figure(figsize=(4, 2.5))
    fig.add_subplot().plot([0, 1, 2], [0, 1, 0])
    answers = {"ada": {"why_lag": "The spring must push the load, and torque needs twist.",
                       "release_plot": _encode.encode_manual(fig, "figure")},
               "eve": {"why_lag": "</textarea><script>alert(1)</script> =HYPERLINK(\"x\")"}}
    out = folder / "grades.csv"
    marks, store, rows, frozen = Marks(out), AnswerStore(out), {}, freeze()
    key_of(frozen, S, 0)
    for who, given in answers.items():
        values = {q.id: ({"t": "missing"} if q.id not in given else given[q.id]
                         if isinstance(given[q.id], dict) else _encode.encode_manual(given[q.id],
                                                                                     "text"))
                  for q in S.questions}
        sub = Submission(Path(f"subs/{who}.ipynb"), sheet=S, seed=0, student=who, sources=["x"])
        raw = {"status": "ok", "values": values}
        row, graded, result = grade_one(sub, raw, frozen, 60)
        marks.record(row["submission"], sub, row, graded, result)
        rows[row["submission"]] = row
        store.add(make_record(sub, raw, row, graded, timeout=60))  # as grade keeps it
    marks.finish(rows)
    store.finish(rows)
    results.write_rows(out, rows, results.columns(rows))
    return out


def test_two_marks_typed_in_the_page_are_saved_and_merged(page, tmp_path):
    grades = _class(tmp_path)
    html = tmp_path / "marks.html"
    assert main(["manual", str(grades), "--out", str(html)]) == 0
    dialogs = []
    page.on("dialog", lambda d: (dialogs.append(d.message), d.dismiss()))
    # opened from disk, as an instructor opens it (the session's browser lets no request leave
    # 127.0.0.1; this page may read its own file, and asks for nothing else)
    page.route(html.as_uri(), lambda route: route.continue_())
    page.goto(html.as_uri())
    cards = page.locator("article.fj-answer")
    assert cards.count() == 3  # ada's and eve's texts, ada's figure
    page.wait_for_function("() => document.getElementById('fj-count').textContent === "
                           "'0 of 3 marked'")  # the page's own script ran under its policy
    assert page.locator("script").count() == 2
    assert "</textarea><script>alert(1)</script>" in page.locator("pre.fj-text").nth(1).inner_text()
    assert page.locator("img.fj-figure").evaluate("img => img.naturalWidth") > 100

    ada, eve = cards.nth(0), cards.nth(1)
    assert "ada" in ada.locator("h3").inner_text() and "eve" in eve.locator("h3").inner_text()
    ada.locator("input.fj-points").fill("5")  # more than the question's 2 points
    page.get_by_role("button", name="Save marks CSV").click()
    assert page.locator("#fj-status").inner_text().startswith("Not saved: 1 answer(s)")
    assert "fj-bad" in ada.get_attribute("class")
    ada.locator("input.fj-points").fill("1.5")
    ada.locator("textarea.fj-comment").fill("- say why a torque needs a twist")
    eve.locator("input.fj-points").fill("0")
    assert page.locator("#fj-count").inner_text() == "2 of 3 marked"
    with page.expect_download() as info:
        page.get_by_role("button", name="Save marks CSV").click()
    saved = tmp_path / "saved.csv"
    info.value.save_as(saved)
    assert info.value.suggested_filename == "marks.csv"
    assert "Saved marks.csv" in page.locator("#fj-status").inner_text()
    page.screenshot(path=str(tmp_path / "page.png"), full_page=True)

    assert main(["manual", str(grades), "--merge", str(saved)]) == 0
    with open(grades, newline="", encoding="utf-8") as fh:
        rows = {Path(r["submission"]).stem: r for r in csv.DictReader(fh)}
    assert rows["ada"]["why_lag"] == "1.5" and rows["ada"]["release_plot"] == ""
    assert rows["eve"]["why_lag"] == "0" and rows["eve"]["note"] == ""
    assert rows["ada"]["note"] == "manual: 1 question to mark (2 points pending: release_plot)"
    with open(tmp_path / "grades.marks.csv", newline="", encoding="utf-8") as fh:
        marks = {(Path(r["submission"]).stem, r["question"]): r for r in csv.DictReader(fh)}
    assert marks[("ada", "why_lag")]["comment"] == "'- say why a torque needs a twist"
    eve.locator("input.fj-points").fill("1")  # typed, not saved: kept over a reload
    page.reload()
    assert page.locator("article.fj-answer input.fj-points").nth(1).input_value() == "1"
    # written again after the merge, the page shows the merged marks (not what was typed
    # over the page before), and keeps what is typed over it
    assert main(["manual", str(grades), "--out", str(html)]) == 0
    page.reload()
    points = page.locator("article.fj-answer input.fj-points")
    assert [points.nth(i).input_value() for i in range(3)] == ["1.5", "0", ""]
    assert page.locator("textarea.fj-comment").first.input_value() == \
        "- say why a torque needs a twist"
    assert page.locator("#fj-count").inner_text() == "2 of 3 marked"
    points.nth(2).fill("2")
    page.reload()
    assert page.locator("article.fj-answer input.fj-points").nth(2).input_value() == "2"
    assert dialogs == [] and page.page_errors == []  # eve's script never ran
