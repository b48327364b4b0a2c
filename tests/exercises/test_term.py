"""The README's "A term with flexjoint": its seven commands, run as written, on a small class.

The commands are read from the README's block (so the walk-through cannot drift from what the
package does) and run in order in a course folder (``solutions/``) holding ``course.csv``, a Canvas gradebook export
(:func:`canvas_files.canvas_export`). Between them the test does what the instructor does by
hand: puts two students' sheet 03 into ``back/`` (under names of their own), and fills the
marking sheet the page would download. Expected scores come from the question bank: the
points of the questions each student answered, plus the marks given by hand.
"""

from __future__ import annotations

import csv
import re
import shlex

import pytest
from canvas_files import CANVAS_CLASS, canvas_export, parse

from flexjoint.exercises.questions import SHEETS, seed_for
from flexjoint.grading.escape import csv_value

pytestmark = pytest.mark.slow

SHEET = "03_modal"
#: Who hands in what: the questions left unanswered and the mark their explanation gets.
CLASS = {"1001": {"skip": (), "why_lag": "The spring pushes the load only once it is twisted.",
                  "mark": "2"},
         "1003": {"skip": ("period",), "why_lag": "Because of inertia.", "mark": "0.5"}}
COURSE = {"assignments": {"333": SHEETS[SHEET].title},
          "students": {uid: name for name, uid, *_ in CANVAS_CLASS}, "grades": {}}


def readme_commands(readme):
    """The ``python -m flexjoint ...`` lines of the README's term walk-through, as argv lists."""
    text = readme.read_text(encoding="utf-8")
    section = text.split("### A term with flexjoint", 1)[1]
    block = re.search(r"```bash\n(.*?)```", section, re.S).group(1)
    out = []
    for line in block.splitlines():
        words = shlex.split(line, comments=True)
        if words:
            assert words[:3] == ["python", "-m", "flexjoint"], line
            out.append(words[3:])
    return out


def hand_in(fjx, folder):
    """Each student's issued sheet 03 with the bank's answers (functions and the figure left
    out), copied to ``back/`` under a name of the student's choosing; the points it earns."""
    sheet = SHEETS[SHEET]
    expected = {}
    for uid, work in CLASS.items():
        params = sheet.params(seed_for(uid))
        asked = [q for q in sheet.questions
                 if q.kind in ("number", "choice") and q.id not in work["skip"]]
        source = "\n".join(f"{q.id} = {q.expected(params)!r}" for q in asked)
        source += f"\nwhy_lag = {work['why_lag']!r}"
        nb = fjx.read(folder / "issued" / uid / f"{SHEET}.ipynb")
        fjx.write(fjx.with_cells(nb, source), folder / "back" / f"modal homework {uid} (final).ipynb")
        expected[uid] = sum(q.points for q in asked) + float(work["mark"])
    return expected


def fill_marks(fjx, folder):
    """What the marking page's Save button downloads: the marking sheet with the marks typed in
    (the same sheet as ``manual --out marks.csv`` writes)."""
    r = fjx.flexjoint("manual", "grades.csv", "--out", "sheet.csv", cwd=folder)
    assert r.returncode == 0, r.stderr
    with open(folder / "sheet.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    for row in rows:
        if row["question"] == "why_lag":
            row["points"] = CLASS[csv_value(row["student"])]["mark"]
    with open(folder / "marks.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def grades(folder):
    with open(folder / "grades.csv", newline="", encoding="utf-8") as fh:
        return {r["student"]: r for r in csv.DictReader(fh)}


def test_a_term_as_the_readme_tells_it(fjx, tmp_path):
    commands = readme_commands(fjx.ROOT / "README.md")
    assert [c[0] for c in commands] == ["build-exercises", "grade", "manual", "manual", "grade",
                                        "report", "export"]
    (tmp_path / "solutions").symlink_to(fjx.SOLUTIONS)  # the course's folder, as the README has it
    canvas_export(tmp_path / "course.csv", [(SHEETS[SHEET].title, "333", SHEETS[SHEET].max_score)])
    expected = None
    for argv in commands:
        if argv[0] == "manual" and "--merge" in argv:
            fill_marks(fjx, tmp_path)
        r = fjx.flexjoint(*argv, cwd=tmp_path)
        assert r.returncode == 0, (argv, r.stdout, r.stderr)
        if argv[0] == "build-exercises":
            expected = hand_in(fjx, tmp_path)
        elif argv[0] == "grade" and "--rescore" not in argv:
            rows = grades(tmp_path)
            assert set(rows) == set(CLASS) and all(x["status"] == "ok" for x in rows.values())
            assert all(x["why_lag"] == "" and "manual:" in x["note"] for x in rows.values())
            assert len(list((tmp_path / "feedback").iterdir())) == len(CLASS)
            # exported now, the explanations are not marked yet: export says so
            early = fjx.flexjoint("export", "grades.csv", "--roster", "course.csv", "--out",
                                  "early.csv", cwd=tmp_path)
            assert early.returncode == 0, early.stderr
            assert "2 submission(s) still have questions to mark by hand" in early.stderr
        elif argv[0] == "manual" and "--merge" not in argv:
            page = (tmp_path / "marks.html").read_text(encoding="utf-8")
            assert all(w["why_lag"] in page for w in CLASS.values())
        elif argv[0] == "manual":
            assert {s: float(x["score"]) for s, x in grades(tmp_path).items()} == expected
        elif argv[0] == "grade":  # --rescore: the bank did not change, nor does a score
            assert "changed:" not in r.stdout, r.stdout
            assert {s: float(x["score"]) for s, x in grades(tmp_path).items()} == expected
        elif argv[0] == "report":
            html = (tmp_path / "report" / "index.html").read_text(encoding="utf-8")
            assert SHEET in html and "<img" in html
            with open(tmp_path / "report" / "items.csv", newline="", encoding="utf-8") as fh:
                items = {row["question"] for row in csv.DictReader(fh)}
            assert items == {q.id for q in SHEETS[SHEET].questions}
    assert r.stderr == ""  # everything is marked: export warns of nothing
    canvas = parse((tmp_path / "canvas.csv").read_text(encoding="utf-8"), COURSE)
    assert canvas["columns"] == {f"{SHEETS[SHEET].title} (333)": "333"}  # no new assignment
    assert {x["user"]: float(x["cells"]["333"]) for x in canvas["rows"]} == expected
