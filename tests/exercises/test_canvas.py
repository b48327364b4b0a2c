"""A term's round trip through Canvas: its gradebook export in, sheets issued, graded, exported.

The roster is Canvas's own gradebook export (a byte-order mark, CRLF, extra
columns, a posting-policy and a ``Points Possible`` row, a name with a comma
and a double quote, names that are not ASCII); the sheets are issued from it
and a small class is graded for real; the export is read back by
:func:`canvas_files.parse`, the rules of Canvas's importer, into a course that
already has a grade the instructor entered by hand. Expected scores are the
points of the questions each student answered, from the question bank.
"""

from __future__ import annotations

import csv

import pytest
from canvas_files import CANVAS_CLASS, canvas_export, parse

from flexjoint.exercises.questions import SHEETS, seed_for

pytestmark = pytest.mark.slow

TIMEOUT = 30  # s per notebook: a sheet runs in ~2 s
#: The course: sheet 02's assignment has a title of the instructor's (it needs --assignment),
#: sheet 04's is titled like the sheet (found without). Zoë handed nothing to flexjoint; her
#: grade of sheet 02 was entered by hand in Canvas and must survive the import.
COURSE = {"assignments": {"22222": "Homework 2 - Twist", "444": SHEETS["04_damping"].title},
          "students": {uid: name for name, uid, *_ in CANVAS_CLASS},
          "grades": {("1002", "22222"): "9"}}
#: Who answers which sheet, leaving out which questions (function questions are never answered
#: here, so every student scores less than the maximum).
WORK = {"1001": {"02_twist_under_load": (), "04_damping": ()},
        "1003": {"02_twist_under_load": ("stiff_effect",), "04_damping": ("regime", "zeta")}}


def answered(sid, seed, skip):
    """The answers of a sheet variant from the question bank, and the points they earn."""
    sheet, params = SHEETS[sid], SHEETS[sid].params(seed)
    asked = [q for q in sheet.questions if q.kind != "function" and q.id not in skip]
    return "\n".join(f"{q.id} = {q.expected(params)!r}" for q in asked), sum(q.points for q in asked)


def sheet_max(sid):
    return sum(q.points for q in SHEETS[sid].questions)


def test_a_term_through_canvas(fjx, tmp_path):
    roster = canvas_export(tmp_path / "course.csv",
                           [(title, aid, sheet_max(sid)) for (aid, title), sid in
                            zip(COURSE["assignments"].items(), ["02_twist_under_load", "04_damping"])],
                           grades=COURSE["grades"])
    r = fjx.flexjoint("build-exercises", "--roster", roster, "--out", tmp_path / "issued")
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (tmp_path / "issued").iterdir()) == sorted(COURSE["students"])
    expected, back = {}, []
    for uid, sheets in WORK.items():
        for sid, skip in sheets.items():
            nb = fjx.read(tmp_path / "issued" / uid / f"{sid}.ipynb")
            assert nb.metadata["flexjoint"]["seed"] == seed_for(uid)  # the variant of its ID
            source, points = answered(sid, seed_for(uid), skip)
            back.append(fjx.write(fjx.with_cells(nb, source), tmp_path / "back" / f"{uid}-{sid}.ipynb"))
            expected[uid, sid] = points
    grades = tmp_path / "grades.csv"
    r = fjx.flexjoint("grade", *back, "--roster", roster, "--out", grades, "--jobs", 2,
                      "--timeout", TIMEOUT)
    assert r.returncode == 0, r.stderr
    with open(grades, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert {(x["student"], x["sheet"]): float(x["score"]) for x in rows} == expected
    out = tmp_path / "canvas.csv"
    r = fjx.flexjoint("export", grades, "--roster", roster, "--out", out,
                      "--assignment", "02_twist_under_load=Homework 2 - Twist")
    assert r.returncode == 0 and r.stderr == "", r.stderr
    assert r.stdout.splitlines()[:2] == [
        "02_twist_under_load -> 'Homework 2 - Twist (22222)' (the roster's Canvas column: "
        "Canvas matches it by its id, 22222)",
        "04_damping -> 'Damping regimes (444)' (the roster's Canvas column titled like the "
        "sheet: Canvas matches it by its id, 444)"]
    text = out.read_bytes().decode("utf-8")
    canvas = parse(text, COURSE)
    assert canvas["columns"] == {"Homework 2 - Twist (22222)": "22222",
                                 "Damping regimes (444)": "444"}  # no assignment created
    assert {h: float(p) for h, p in canvas["points"].items()} == {
        "Homework 2 - Twist (22222)": sheet_max("02_twist_under_load"),
        "Damping regimes (444)": sheet_max("04_damping")}
    # roster order, every row found by ID; Zoë and the test student handed nothing in: left out
    assert [x["user"] for x in canvas["rows"]] == ["1003", "1001"]
    ids = {"02_twist_under_load": "22222", "04_damping": "444"}
    assert {(x["user"], a): float(v) for x in canvas["rows"] for a, v in x["cells"].items()} == {
        (uid, ids[sid]): points for (uid, sid), points in expected.items()}
    assert not [c for c in canvas["changes"] if c[2] and not c[3]]  # no grade removed
    assert not [c for c in canvas["changes"] if c[0] == "1002"]  # Zoë's 9 stays
    names = {x[1]: x[0] for x in csv.reader(text.splitlines()[2:])}
    assert names == {uid: name for name, uid, *_ in CANVAS_CLASS if uid in WORK}  # exactly
