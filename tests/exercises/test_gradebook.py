"""``key`` (the instructor's answer key) and ``export`` (the gradebook), run as real commands.

Every expected value is computed here from the question bank (``make_key``
for each student's variant), never written down; the grades CSVs of the
export tests are made by hand (a few rows), not by running the grader.
"""

from __future__ import annotations

import csv
import io
import json

import pytest
from canvas_files import CANVAS_CLASS, ODD_NAME, Refused, canvas_export, parse

from flexjoint.exercises.checks import make_key
from flexjoint.exercises.questions import SHEETS, seed_for
from flexjoint.grading.results import BASE_COLUMNS

pytestmark = pytest.mark.slow


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.reader(fh))


def write_csv(path, rows):
    with open(path, "w", newline="", encoding="utf-8") as fh:
        csv.writer(fh).writerows(rows)
    return path


def max_score(sid):
    return sum(q.points for q in SHEETS[sid].questions)


def one_line_error(r, *words):
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert r.stdout == "" and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    for w in words:
        assert w in r.stderr, (w, r.stderr)


@pytest.fixture
def roster(tmp_path):
    """Three students: two with the derived seed, one with an explicit seed."""
    return write_csv(tmp_path / "roster.csv", [["student", "seed"], ["ada", ""], ["bob", "7"],
                                               ["cy", ""]])


#: The variants the roster above issues, derived here independently of the command.
SEEDS = {"ada": seed_for("ada"), "bob": 7, "cy": seed_for("cy")}


# -- the answer key -----------------------------------------------------------------------------
@pytest.fixture
def key_rows(fjx, roster, tmp_path):
    out = tmp_path / "nested" / "folder" / "key.csv"
    r = fjx.flexjoint("key", "--roster", roster, "--out", out)
    assert r.returncode == 0, r.stderr
    assert r.stderr == "" and str(out) in r.stdout
    assert [p.name for p in out.parent.iterdir()] == ["key.csv"]  # no temporary file left
    with open(out, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_key_has_a_row_per_student_sheet_and_question(key_rows):
    assert list(key_rows[0]) == ["student", "sheet", "seed", "question", "points", "expected",
                                 "unit", "rtol", "atol"]
    n_questions = sum(len(s.questions) for s in SHEETS.values())
    assert len(key_rows) == len(SEEDS) * n_questions
    wanted = [(st, sid, q.id) for st in SEEDS for sid, s in SHEETS.items() for q in s.questions]
    assert [(r["student"], r["sheet"], r["question"]) for r in key_rows] == wanted
    assert all(int(r["seed"]) == SEEDS[r["student"]] for r in key_rows)


def test_key_values_are_the_graders_at_full_precision(key_rows):
    seen = set()
    for row in key_rows:
        sheet = SHEETS[row["sheet"]]
        params = sheet.params(SEEDS[row["student"]])
        q = next(q for q in sheet.questions if q.id == row["question"])
        key = make_key(q, params)
        assert int(row["points"]) == q.points and row["unit"] == q.unit
        seen.add(q.kind)
        if q.kind == "number":
            assert float(row["expected"]) == key.expected  # repr: not a digit lost
            assert float(row["rtol"]) == q.rtol and float(row["atol"]) == q.atol
        elif q.kind == "choice":
            assert row["expected"] == key.expected and row["expected"] in q.choices
            assert row["rtol"] == row["atol"] == ""
        elif q.kind == "manual":  # the model answer its marker reads
            assert row["expected"] == key.expected == q.expected(params)
            assert row["rtol"] == row["atol"] == ""
        else:
            pairs = json.loads(row["expected"])
            assert [args for args, _ in pairs] == [list(a) for a in key.inputs]
            assert [out for _, out in pairs] == list(key.expected)
            reference = q.expected(params)
            for args, out in pairs:
                want = reference(*args)
                want = [float(x) for x in want] if isinstance(want, (list, tuple)) else float(want)
                assert out == want, (q.id, args)
            assert float(row["rtol"]) == q.rtol and float(row["atol"]) == q.atol
    assert seen == {"number", "choice", "function", "manual"}
    # the variants differ, so the seeds really were used
    by_student = {}
    for row in key_rows:
        by_student.setdefault(row["student"], []).append(row["expected"])
    assert by_student["ada"] != by_student["bob"] != by_student["cy"]


def test_without_a_roster_the_key_is_the_standard_variant(fjx, tmp_path):
    out = tmp_path / "key.csv"
    r = fjx.flexjoint("key", "--out", out, "--sheet", "04_damping", "--sheet", "02_twist_under_load")
    assert r.returncode == 0, r.stderr
    with open(out, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["sheet"] for r in rows] == (["02_twist_under_load"] * len(SHEETS["02_twist_under_load"].questions)
                                          + ["04_damping"] * len(SHEETS["04_damping"].questions))
    assert {(r["student"], r["seed"]) for r in rows} == {("", "0")}
    for row in rows:
        q = next(q for q in SHEETS[row["sheet"]].questions if q.id == row["question"])
        key = make_key(q, SHEETS[row["sheet"]].params(0))
        if q.kind == "number":
            assert float(row["expected"]) == key.expected


def test_one_students_key_as_a_table(fjx, roster):
    r = fjx.flexjoint("key", "--roster", roster, "--student", "bob")
    assert r.returncode == 0 and r.stderr == "", r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "Answer key for student bob"
    assert [x for x in lines if x.startswith("Answer key")] == ["Answer key for student bob"]
    for sid, sheet in SHEETS.items():
        params = sheet.params(SEEDS["bob"])
        assert f"{sid} (seed {SEEDS['bob']}, {max_score(sid)} points)" in lines
        start = lines.index(f"{sid} (seed {SEEDS['bob']}, {max_score(sid)} points)") + 1
        header = lines[start]
        column = header.index("expected")
        for i, q in enumerate(sheet.questions):
            line = lines[start + 1 + i]
            assert line.split()[0] == q.id
            key = make_key(q, params)
            shown = line[column:]  # the columns are aligned under the header
            if q.kind == "number":
                assert shown == f"{key.expected:.6g}"  # 6 significant figures
            elif q.kind == "choice":
                assert shown == key.expected
            elif q.kind == "manual":
                assert shown.startswith("marked by hand: " + key.expected[:30])
            else:
                n = len(key.inputs)
                assert shown.startswith(f"{n} checked calls; first: {q.id}(")


def test_one_students_key_as_csv(fjx, roster, tmp_path):
    out = tmp_path / "bob.csv"
    r = fjx.flexjoint("key", "--roster", roster, "--student", "bob", "--sheet", "05_energy",
                      "--out", out)
    assert r.returncode == 0, r.stderr
    with open(out, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert [(x["student"], x["question"]) for x in rows] == [
        ("bob", q.id) for q in SHEETS["05_energy"].questions]


# -- the gradebook export -----------------------------------------------------------------------
def grades_file(path, rows):
    """A grades CSV with the grader's columns (no question columns needed here)."""
    full = [{**dict.fromkeys(BASE_COLUMNS, ""), **r} for r in rows]
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=BASE_COLUMNS)
        w.writeheader()
        w.writerows(full)
    return path


def row(student, sheet, score, status="ok", submission=None, seed=None):
    return {"submission": submission or f"in/{student}/{sheet}.ipynb", "sheet": sheet,
            "status": status, "score": score, "max_score": max_score(sheet), "student": student,
            "seed": SEEDS.get(student, 0) if seed is None else seed}


@pytest.fixture
def canvas_roster(tmp_path):
    return write_csv(tmp_path / "class.csv", [
        ["student", "name", "id", "sis_user_id", "sis_login_id", "section"],
        ["cy", ODD_NAME, "1003", "S3", "cy@uni", "B"],
        ["ada", "Lovelace, Ada", "1001", "S1", "ada@uni", "A"],
        ["bob", "Bob", "1002", "S2", "bob@uni", "A"],
    ])


@pytest.fixture
def grades(tmp_path):
    return grades_file(tmp_path / "grades.csv", [
        row("ada", "01_coupling", 5, submission="in/ada/first.ipynb"),
        row("ada", "01_coupling", 7, submission="in/ada/second.ipynb"),
        row("ada", "02_twist_under_load", 0, status="error: the kernel died in cell 4; answers "
                                                     "before it graded"),
        row("cy", "02_twist_under_load", 6),
        row("cy", "04_damping", 3, status="timeout: cell 9 did not finish within --timeout 60 s"),
        {"submission": "in/stray.txt", "status": "error: not a notebook (a .txt file)",
         "score": 0},
    ])


def test_canvas_export_round_trip(fjx, canvas_roster, grades, tmp_path):
    out = tmp_path / "to" / "canvas.csv"
    r = fjx.flexjoint("export", grades, "--roster", canvas_roster, "--format", "canvas",
                      "--out", out, "--missing", "blank")
    assert r.returncode == 0, r.stderr
    table = read_csv(out)
    sheets = ["01_coupling", "02_twist_under_load", "04_damping"]  # the sheets handed in
    assert table[0] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", *sheets]
    assert table[1] == ["Points Possible", "", "", "", "", *[str(max_score(s)) for s in sheets]]
    assert table[2:] == [  # roster order; the higher of two scores; an error row scores 0
        [ODD_NAME, "1003", "S3", "cy@uni", "B", "", "6", "3"],
        ["Lovelace, Ada", "1001", "S1", "ada@uni", "A", "7", "0", ""],
        ["Bob", "1002", "S2", "bob@uni", "A", "", "", ""],  # handed nothing in
    ]
    assert "Ó'Brien".encode() in out.read_bytes() and "Séan".encode() in out.read_bytes()  # UTF-8
    dup = [x for x in r.stderr.splitlines() if "01_coupling" in x]
    assert len(dup) == 1 and "ada" in dup[0] and "higher score" in dup[0]
    assert "first.ipynb" in dup[0] and "second.ipynb" in dup[0]
    assert all(x.startswith("warning: ") for x in r.stderr.splitlines())
    assert [p.name for p in out.parent.iterdir()] == ["canvas.csv"]


def test_canvas_export_of_chosen_sheets_gives_blank_columns(fjx, canvas_roster, grades, tmp_path):
    out = tmp_path / "canvas.csv"
    r = fjx.flexjoint("export", grades, "--roster", canvas_roster, "--out", out, "--missing",
                      "blank", "--sheet", "06_numerical_check", "--sheet", "02_twist_under_load")
    assert r.returncode == 0, r.stderr
    table = read_csv(out)
    assert table[0][5:] == ["02_twist_under_load", "06_numerical_check"]
    assert table[1][5:] == [str(max_score("02_twist_under_load")), str(max_score("06_numerical_check"))]
    assert [x[5:] for x in table[2:]] == [["6", ""], ["0", ""], ["", ""]]
    assert "01_coupling" not in r.stderr  # a sheet left out has no duplicate warning


def test_plain_export_has_a_total(fjx, canvas_roster, grades, tmp_path):
    out = tmp_path / "plain.csv"
    r = fjx.flexjoint("export", grades, "--roster", canvas_roster, "--format", "plain",
                      "--out", out)
    assert r.returncode == 0, r.stderr
    table = read_csv(out)
    assert table[0] == ["student", "01_coupling", "02_twist_under_load", "04_damping", "total"]
    assert table[1:] == [["cy", "", "6", "3", "9"], ["ada", "7", "0", "", "7"],
                         ["bob", "", "", "", "0"]]


def test_a_roster_with_only_student_ids_still_names_every_row(fjx, roster, tmp_path):
    g = grades_file(tmp_path / "g.csv", [row("bob", "03_modal", 2.5)])
    out = tmp_path / "c.csv"
    r = fjx.flexjoint("export", g, "--roster", roster, "--out", out, "--missing", "blank")
    assert r.returncode == 0, r.stderr
    assert read_csv(out)[2:] == [["ada", "", "", "", "", ""], ["bob", "", "", "", "", "2.5"],
                                 ["cy", "", "", "", "", ""]]


def test_a_row_graded_as_another_variant_is_warned_about(fjx, roster, tmp_path):
    g = grades_file(tmp_path / "g.csv", [row("ada", "03_modal", 4, seed=0)])
    r = fjx.flexjoint("export", g, "--roster", roster, "--out", tmp_path / "c.csv")
    assert r.returncode == 0, r.stderr
    assert len(r.stderr.splitlines()) == 1
    assert "ada" in r.stderr and "03_modal" in r.stderr and "--roster" in r.stderr


def test_a_max_score_the_bank_no_longer_has_is_warned_about(fjx, roster, tmp_path):
    stale = {**row("bob", "05_energy", 3), "max_score": max_score("05_energy") + 1}
    g = grades_file(tmp_path / "g.csv", [stale])
    out = tmp_path / "c.csv"
    r = fjx.flexjoint("export", g, "--roster", roster, "--out", out)
    assert r.returncode == 0, r.stderr
    assert len(r.stderr.splitlines()) == 1 and "05_energy" in r.stderr and "max_score" in r.stderr
    assert read_csv(out)[1][5] == str(max_score("05_energy"))  # Points Possible: the bank's


# -- errors: one line, exit 2, nothing written --------------------------------------------------
def test_one_bad_row_never_blocks_the_class(fjx, canvas_roster, tmp_path):
    """A student the roster lacks, a score that is no number, a sheet the bank lacks: each row is
    left out with a warning naming its line; everyone else is exported."""
    g = grades_file(tmp_path / "g.csv", [row("ada", "01_coupling", 3), row("zoe", "01_coupling", 1),
                                         row("bob", "01_coupling", "lots"),
                                         {**row("cy", "01_coupling", 1), "sheet": "99_nope"},
                                         row("cy", "01_coupling", 4),
                                         row("yan", "03_modal", 1)])
    out = tmp_path / "c.csv"
    r = fjx.flexjoint("export", g, "--roster", canvas_roster, "--out", out, "--missing", "blank")
    assert r.returncode == 0, r.stderr
    table = read_csv(out)
    assert table[0][5:] == ["01_coupling", "03_modal"]
    assert [x[5:] for x in table[2:]] == [["4", ""], ["3", ""], ["", ""]]  # bob: blank
    warnings = r.stderr.strip().splitlines()
    assert all(x.startswith("warning: ") for x in warnings), warnings
    assert len(warnings) == 3, warnings
    strangers = next(x for x in warnings if "not in the roster" in x)
    assert "zoe" in strangers and "yan" in strangers and "line 3" in strangers
    bad = next(x for x in warnings if "'lots'" in x)
    assert "line 4" in bad and "bob" in bad and "blank" in bad
    assert any("line 5" in x and "'99_nope'" in x for x in warnings)


@pytest.mark.parametrize("content, words", [
    ("submission,sheet,student\nx.ipynb,01_coupling,ada\n", ["GRADES", "status", "score"]),
    ("", ["GRADES", "student, sheet, status, score"]),
])
def test_a_grades_file_it_cannot_use(fjx, canvas_roster, tmp_path, content, words):
    g = tmp_path / "g.csv"
    g.write_text(content, encoding="utf-8")
    out = tmp_path / "c.csv"
    one_line_error(fjx.flexjoint("export", g, "--roster", canvas_roster, "--out", out), *words)
    assert not out.exists()


def test_unreadable_files_are_named(fjx, canvas_roster, grades, tmp_path):
    out = tmp_path / "c.csv"
    one_line_error(fjx.flexjoint("export", tmp_path / "none.csv", "--roster", canvas_roster,
                                 "--out", out), "GRADES", "cannot read", "none.csv")
    one_line_error(fjx.flexjoint("export", grades, "--roster", tmp_path / "none.csv", "--out", out),
                   "--roster", "cannot read", "none.csv")
    latin = tmp_path / "latin.csv"
    latin.write_bytes("student,name\nada,Ó\n".encode("latin-1"))
    one_line_error(fjx.flexjoint("export", grades, "--roster", latin, "--out", out),
                   "--roster", "UTF-8")
    one_line_error(fjx.flexjoint("key", "--roster", latin), "--roster", "UTF-8")
    assert not out.exists()


def test_bad_export_options(fjx, canvas_roster, grades, tmp_path):
    out = tmp_path / "c.csv"
    out.write_text("keep me", encoding="utf-8")
    one_line_error(fjx.flexjoint("export", grades, "--roster", canvas_roster, "--out", out,
                                 "--format", "xlsx"), "--format", "canvas, plain", "'xlsx'")
    one_line_error(fjx.flexjoint("export", grades, "--roster", canvas_roster, "--out", out,
                                 "--sheet", "07_lab"), "--sheet", "'07_lab'", "01_coupling")
    one_line_error(fjx.flexjoint("export", grades, "--roster", canvas_roster), "--out")
    one_line_error(fjx.flexjoint("export", grades, "--out", out), "--roster")
    one_line_error(fjx.flexjoint("export", grades, "--roster", canvas_roster, "--out", grades),
                   "--out", "GRADES")
    assert out.read_text(encoding="utf-8") == "keep me"


def test_a_name_with_a_comma_must_be_quoted_in_the_roster(fjx, grades, tmp_path):
    """Every command refuses it alike: the cells after the comma would be read as the next columns."""
    bad = tmp_path / "r.csv"
    bad.write_text("student,name\nada,Ada\ncy,Ó'Brien, Séan\n", encoding="utf-8")
    for command in (["export", grades, "--out", tmp_path / "c.csv"], ["key"],
                    ["build-exercises", "--out", tmp_path / "issued"]):
        one_line_error(fjx.flexjoint(*command, "--roster", bad), "--roster", "line 3",
                       "more cells than the header")
    assert not (tmp_path / "issued").exists() and not (tmp_path / "c.csv").exists()


def test_bad_key_options(fjx, roster, tmp_path):
    one_line_error(fjx.flexjoint("key", "--roster", roster, "--student", "zoe"), "--student", "'zoe'")
    one_line_error(fjx.flexjoint("key", "--student", "ada"), "--student", "--roster")
    one_line_error(fjx.flexjoint("key", "--sheet", "nope"), "--sheet", "'nope'", "01_coupling")
    one_line_error(fjx.flexjoint("key", "--roster", tmp_path / "none.csv"), "--roster", "none.csv")
    one_line_error(fjx.flexjoint("key", "--roster", roster, "--out", roster), "--out", "--roster")
    one_line_error(fjx.flexjoint("key", "--bogus"), "--bogus")
    folder = tmp_path / "a_folder"
    folder.mkdir()
    one_line_error(fjx.flexjoint("key", "--out", folder), "--out", "a_folder")
    assert list(folder.iterdir()) == []


# -- one roster reader: every command reads a roster alike -------------------------------------
def flexjoint_roster(path):
    """flexjoint's own roster, saved as a spreadsheet saves it: a byte-order mark, CRLF, an extra
    column, a name with a comma and a double quote, names that are not ASCII."""
    rows = [["student", "name", "email", "id", "section"], ["cy", ODD_NAME, "c@u", "1003", "B"],
            ["ada", "Lovelace, Ada", "a@u", "1001", "A"], ["bob", "Bøb Ĳssel", "b@u", "1002", "A"]]
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\r\n").writerows(rows)
    path.write_bytes(buf.getvalue().encode("utf-8-sig"))
    return path


def stranger(fjx, path):
    """A real sheet naming a student no roster has: graded as an error row, never run."""
    nb = fjx.read(fjx.EXERCISES / "04_damping.ipynb")
    nb.metadata["flexjoint"]["student"] = "mallory"
    return fjx.write(nb, path)


@pytest.mark.parametrize("shape", ["flexjoint", "canvas"])
def test_every_command_reads_a_roster_alike(fjx, tmp_path, shape):
    """A byte-order mark, CRLF, extra columns and quoted names: build-exercises, key, export and
    grade read the same students (key and export once refused the mark, export the extra
    column, and every command Canvas's own export)."""
    if shape == "canvas":
        roster = canvas_export(tmp_path / "roster.csv", [("Homework 4", "444", 9)])
        people = [(uid, name, uid, sis, login, section)
                  for name, uid, sis, login, section in CANVAS_CLASS]
    else:
        roster = flexjoint_roster(tmp_path / "roster.csv")
        people = [("cy", ODD_NAME, "1003", "", "", "B"), ("ada", "Lovelace, Ada", "1001", "", "", "A"),
                  ("bob", "Bøb Ĳssel", "1002", "", "", "A")]
    ids = [p[0] for p in people]
    r = fjx.flexjoint("build-exercises", "--roster", roster, "--out", tmp_path / "issued")
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (tmp_path / "issued").iterdir()) == sorted(ids)
    meta = fjx.read(tmp_path / "issued" / ids[0] / "04_damping.ipynb").metadata["flexjoint"]
    assert (meta["student"], meta["seed"]) == (ids[0], seed_for(ids[0]))
    r = fjx.flexjoint("key", "--roster", roster, "--sheet", "04_damping", "--out", tmp_path / "k.csv")
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "k.csv", newline="", encoding="utf-8") as fh:
        key = list(csv.DictReader(fh))
    assert list(dict.fromkeys((k["student"], int(k["seed"])) for k in key)) == [
        (i, seed_for(i)) for i in ids]
    g = grades_file(tmp_path / "g.csv", [row(i, "04_damping", 4, seed=seed_for(i)) for i in ids])
    r = fjx.flexjoint("export", g, "--roster", roster, "--out", tmp_path / "c.csv")
    assert r.returncode == 0, r.stderr
    assert read_csv(tmp_path / "c.csv")[2:] == [[*p[1:], "4"] for p in people]
    r = fjx.flexjoint("grade", stranger(fjx, tmp_path / "s.ipynb"), "--roster", roster, "--out",
                      tmp_path / "grades.csv")
    assert r.returncode == 0, r.stderr
    with open(tmp_path / "grades.csv", newline="", encoding="utf-8") as fh:
        assert "not in the roster" in next(csv.DictReader(fh))["status"]


@pytest.mark.parametrize("rows, words", [
    ([("Lovelace, Ada", "1001", "S1", "ada@uni", "A"), ("Bob", "", "S2", "bob@uni", "A")],
     ["line 5", "'Bob' has no ID", "ID column", "flexjoint student id"]),
    ([("Ada", "1001", "", "", ""), ("Ada again", "1001", "", "", "")],
     ["line 5", "'1001'", "the ID column", "appears twice"]),
])
def test_a_canvas_roster_it_cannot_use(fjx, tmp_path, rows, words):
    roster = canvas_export(tmp_path / "r.csv", [("Homework 4", "444", 9)], students=rows)
    for command in (["build-exercises", "--out", tmp_path / "issued"], ["key"]):
        one_line_error(fjx.flexjoint(*command, "--roster", roster), "--roster", *words)


# -- Canvas's own gradebook export as the roster: titles, Points Possible, --missing ----------
#: The course the Canvas tests import into: its assignments, students and the grades it has.
#: Zoë's 01_coupling was graded by hand in Canvas (she handed nothing to flexjoint), Ada's is
#: an old grade the export replaces.
COURSE = {"assignments": {"12345": "Homework 1 - Coupling", "22222": "Twist under load",
                          "444": "Homework 4"},
          "students": {uid: name for name, uid, *_ in CANVAS_CLASS},
          "grades": {("1002", "12345"): "9", ("1001", "12345"): "5"}}


@pytest.fixture
def course_roster(tmp_path):
    """The course's gradebook export: the roster of every command."""
    points = {"12345": max_score("01_coupling"), "22222": max_score("02_twist_under_load"),
              "444": 9}
    return canvas_export(tmp_path / "course.csv", [(t, a, points[a]) for a, t in
                                                   COURSE["assignments"].items()],
                         grades=COURSE["grades"])


@pytest.fixture
def course_grades(tmp_path):
    """Ada and Cy handed in both sheets (Cy's 01_coupling scored 7.5: partial credit), Zoë and
    the test student nothing."""
    return grades_file(tmp_path / "g.csv", [
        row("1001", "01_coupling", 7, seed=seed_for("1001")),
        row("1001", "02_twist_under_load", 6, seed=seed_for("1001")),
        row("1003", "01_coupling", 7.5, seed=seed_for("1003")),
        row("1003", "02_twist_under_load", 0, status="error: the kernel died in cell 4; answers "
                                                     "before it graded", seed=seed_for("1003"))])


#: Homework 1's title in the course: sheet 01_coupling's column needs it (sheet 02's column is
#: titled like the sheet, so it is found without).
HOMEWORK_1 = ["--assignment", "01_coupling=Homework 1 - Coupling"]


def export_to(fjx, grades, roster, out, *options):
    r = fjx.flexjoint("export", grades, "--roster", roster, "--out", out, *options)
    assert r.returncode == 0, r.stderr
    return r, parse(out.read_text(encoding="utf-8"), COURSE)


def test_a_canvas_roster_gives_each_sheet_its_column(fjx, course_roster, course_grades, tmp_path):
    """``--assignment`` finds the export's ``Title (id)`` column; a sheet titled like a column is
    matched without it; the student columns are Canvas's own, so Canvas finds every row by ID."""
    out = tmp_path / "c.csv"
    r, canvas = export_to(fjx, course_grades, course_roster, out, *HOMEWORK_1)
    assert canvas["columns"] == {"Homework 1 - Coupling (12345)": "12345",
                                 "Twist under load (22222)": "22222"}  # no new assignment
    assert [x["user"] for x in canvas["rows"]] == ["1003", "1001"]  # roster order, matched by ID
    assert read_csv(out)[2][:5] == list(CANVAS_CLASS[0])  # the name, quoted, as Canvas has it
    without_section = io.StringIO()  # what Canvas refuses
    csv.writer(without_section).writerows(row[:4] + row[5:] for row in read_csv(out))
    with pytest.raises(Refused, match="Section"):
        parse(without_section.getvalue(), COURSE)
    lines = r.stdout.splitlines()
    assert "01_coupling -> 'Homework 1 - Coupling (12345)'" in lines[0] and "12345" in lines[0]
    assert "02_twist_under_load -> 'Twist under load (22222)'" in lines[1]
    assert r.stderr == ""


def test_points_possible_and_decimal_scores(fjx, course_roster, course_grades, tmp_path):
    _, canvas = export_to(fjx, course_grades, course_roster, tmp_path / "c.csv", *HOMEWORK_1)
    assert {h: float(p) for h, p in canvas["points"].items()} == {
        "Homework 1 - Coupling (12345)": max_score("01_coupling"),
        "Twist under load (22222)": max_score("02_twist_under_load")}
    cy = canvas["rows"][0]["cells"]
    assert cy == {"12345": "7.5", "22222": "0"}  # the error row counts as its 0


@pytest.mark.parametrize("missing", ["omit", "zero", "blank"])
def test_what_nothing_handed_in_does_in_canvas(fjx, course_roster, course_grades, tmp_path,
                                               missing):
    """omit (the default) leaves Zoë's row out, so Canvas keeps the grade it has; zero writes 0
    over it; only blank removes it."""
    options = HOMEWORK_1 + ([] if missing == "omit" else ["--missing", missing])
    r, canvas = export_to(fjx, course_grades, course_roster, tmp_path / "c.csv", *options)
    zoe = [(a, old, new) for user, a, old, new in canvas["changes"] if user == "1002"]
    handed_in = {("1001", "12345", "5", "7"), ("1001", "22222", "", "6"), ("1003", "12345", "", "7.5"),
                 ("1003", "22222", "", "0")}
    assert handed_in <= set(canvas["changes"])
    if missing == "omit":
        assert [x["user"] for x in canvas["rows"]] == ["1003", "1001"] and zoe == []
        assert "2 student(s) who handed none of them in are left out" in r.stdout
    elif missing == "zero":
        assert zoe == [("12345", "9", "0"), ("22222", "", "0")]
    else:
        assert zoe == [("12345", "9", "")]  # the grade Canvas had is removed
    removed = [c for c in canvas["changes"] if c[2] and not c[3]]
    assert (removed != []) == (missing == "blank")


def test_omit_keeps_what_canvas_has_for_a_sheet_not_handed_in(fjx, course_roster, tmp_path):
    """With Canvas's export as the roster, a sheet a student handed nothing in for gets the cell
    Canvas already has (a hand-entered 5 stays 5, an ungraded cell stays empty): the import
    changes exactly the grades handed in, nothing else."""
    g = grades_file(tmp_path / "g.csv", [row("1001", "02_twist_under_load", 3, seed=seed_for("1001")),
                                         row("1003", "01_coupling", 6, seed=seed_for("1003"))])
    out = tmp_path / "c.csv"
    _, canvas = export_to(fjx, g, course_roster, out, *HOMEWORK_1)
    cells = {x["user"]: x["cells"] for x in canvas["rows"]}
    assert cells == {"1003": {"12345": "6", "22222": ""}, "1001": {"12345": "5", "22222": "3"}}
    assert sorted(canvas["changes"]) == [("1001", "22222", "", "3"), ("1003", "12345", "", "6")]


def test_omit_stops_when_a_row_would_need_a_blank(fjx, canvas_roster, tmp_path):
    """A flexjoint roster knows nothing of Canvas's grades: a row that would need a cell left
    out stops the export (a blank would remove a grade)."""
    g = grades_file(tmp_path / "g.csv", [row("ada", "01_coupling", 7),
                                         row("cy", "02_twist_under_load", 3)])
    out = tmp_path / "c.csv"
    one_line_error(fjx.flexjoint("export", g, "--roster", canvas_roster, "--out", out),
                   "--missing omit", "2 student(s)", "ada: 02_twist_under_load",
                   "cy: 01_coupling", "--sheet", "--missing zero")
    assert not out.exists()
    r = fjx.flexjoint("export", g, "--roster", canvas_roster, "--out", out, "--sheet", "01_coupling")
    assert r.returncode == 0, r.stderr
    assert [x[0] for x in read_csv(out)[2:]] == ["Lovelace, Ada"]


def test_assignment_titles_with_a_flexjoint_roster(fjx, canvas_roster, grades, tmp_path):
    """The header is the title exactly, or ``Title (id)`` as given; a sheet --assignment names is
    exported even if nobody handed it in."""
    out = tmp_path / "c.csv"
    r, canvas = export_to(fjx, grades, canvas_roster, out, "--missing", "zero",
                          "--assignment", "01_coupling=Homework 4",
                          "--assignment", " 02_twist_under_load = Quiz 2 (22222) ",
                          "--assignment", "05_energy=Energy")
    assert read_csv(out)[0][5:] == ["Homework 4", "Quiz 2 (22222)", "04_damping", "Energy"]
    assert canvas["columns"] == {"Homework 4": "444", "Quiz 2 (22222)": "22222",
                                 "04_damping": "new: 04_damping", "Energy": "new: Energy"}
    assert [x.split(" -> ")[0] for x in r.stdout.splitlines()[:4]] == [
        "01_coupling", "02_twist_under_load", "04_damping", "05_energy"]


@pytest.mark.parametrize("options, words", [
    (["--assignment", "nope=Homework"], ["--assignment", "unknown sheet 'nope'", "01_coupling"]),
    (["--assignment", "01_coupling"], ["--assignment", "SHEET=TITLE"]),
    (["--assignment", "01_coupling= "], ["--assignment 01_coupling", "empty"]),
    (["--assignment", "01_coupling=A", "--assignment", "01_coupling=B"], ["given twice"]),
    (["--assignment", "01_coupling=Final Score"], ["Canvas reads past", "'Final Score'"]),
    (["--assignment", "01_coupling=ID"], ["student columns"]),
    (["--assignment", "01_coupling==SUM(A1)"], ["formula", "Title (id)"]),
    (["--assignment", "01_coupling=Twist under load"], ["both go to", "'Twist under load (22222)'"]),
    (["--assignment", "01_coupling=A", "--format", "plain"], ["--assignment", "--format plain"]),
    (["--assignment", "05_energy=A", "--sheet", "01_coupling"], ["--assignment 05_energy",
                                                                 "--sheet"]),
    (["--missing", "never"], ["--missing", "'never'"]),
])
def test_bad_assignment_and_missing_options(fjx, course_roster, course_grades, tmp_path, options,
                                            words):
    out = tmp_path / "c.csv"
    one_line_error(fjx.flexjoint("export", course_grades, "--roster", course_roster, "--out", out,
                                 *options), *words)
    assert not out.exists()


def test_a_title_two_canvas_columns_carry_must_be_given_with_its_id(fjx, course_grades, tmp_path):
    roster = canvas_export(tmp_path / "r.csv", [("Homework", "1", 11), ("Homework", "2", 11)])
    out = tmp_path / "c.csv"
    one_line_error(fjx.flexjoint("export", course_grades, "--roster", roster, "--out", out,
                                 "--assignment", "01_coupling=Homework"),
                   "2 Canvas columns titled 'Homework'", "ids 1, 2", '01_coupling="Homework (ID)"')
    r, _ = export_to(fjx, course_grades, roster, out, "--sheet", "01_coupling",
                     "--assignment", "01_coupling=Homework (2)")
    assert read_csv(out)[0][5:] == ["Homework (2)"] and r.stderr == ""


def test_canvas_roster_warnings(fjx, course_roster, course_grades, tmp_path):
    """A title the roster has no column of, a sheet without a column, points that disagree."""
    roster = canvas_export(tmp_path / "r.csv", [("Homework 1 - Coupling", "12345", 10)])
    r, canvas = export_to(fjx, course_grades, roster, tmp_path / "c.csv",
                          "--assignment", "01_coupling=Homework 1 - Coupling")
    warnings = r.stderr.strip().splitlines()
    assert len(warnings) == 2 and all(x.startswith("warning: ") for x in warnings)
    assert "Points Possible 10" in warnings[0] and f"at most {max_score('01_coupling')}" in warnings[0]
    assert "02_twist_under_load" in warnings[1] and "create" in warnings[1]
    assert canvas["columns"]["02_twist_under_load"] == "new: 02_twist_under_load"
    r, _ = export_to(fjx, course_grades, course_roster, tmp_path / "d.csv",
                     "--assignment", "01_coupling=Homework One")
    assert "no column with the title 'Homework One'" in r.stderr
