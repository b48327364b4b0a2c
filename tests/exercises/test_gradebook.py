"""``key`` (the instructor's answer key) and ``export`` (the gradebook), run as real commands.

Every expected value is computed here from the question bank (``make_key``
for each student's variant), never written down; the grades CSVs of the
export tests are made by hand (a few rows), not by running the grader.
"""

from __future__ import annotations

import csv
import json

import pytest

from flexjoint.exercises.checks import make_key
from flexjoint.exercises.questions import SHEETS, seed_for
from flexjoint.grading.results import BASE_COLUMNS

#: A name with a comma, quotes and accents: it must survive the CSV round trip.
ODD_NAME = 'Ó\'Brien, "Séan"'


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
    assert seen == {"number", "choice", "function"}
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
                      "--out", out)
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
    r = fjx.flexjoint("export", grades, "--roster", canvas_roster, "--out", out,
                      "--sheet", "06_numerical_check", "--sheet", "02_twist_under_load")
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
    r = fjx.flexjoint("export", g, "--roster", roster, "--out", out)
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
def test_unknown_roster_columns_are_named_with_the_known_ones(fjx, grades, tmp_path):
    bad = write_csv(tmp_path / "r.csv", [["student", "email", "name", "grade"], ["ada", "a@b", "A", "1"]])
    out = tmp_path / "c.csv"
    r = fjx.flexjoint("export", grades, "--roster", bad, "--out", out)
    one_line_error(r, "--roster", "'email'", "'grade'", "known columns: student",
                   "sis_user_id", "section")
    assert not out.exists()


def test_one_bad_row_never_blocks_the_class(fjx, canvas_roster, tmp_path):
    """A student the roster lacks, a score that is no number, a sheet the bank lacks: each row is
    left out with a warning naming its line; everyone else is exported."""
    g = grades_file(tmp_path / "g.csv", [row("ada", "01_coupling", 3), row("zoe", "01_coupling", 1),
                                         row("bob", "01_coupling", "lots"),
                                         {**row("cy", "01_coupling", 1), "sheet": "99_nope"},
                                         row("cy", "01_coupling", 4),
                                         row("yan", "03_modal", 1)])
    out = tmp_path / "c.csv"
    r = fjx.flexjoint("export", g, "--roster", canvas_roster, "--out", out)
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
    bom = tmp_path / "bom.csv"
    bom.write_bytes("student,name\nada,Ó\n".encode("utf-8-sig"))
    one_line_error(fjx.flexjoint("key", "--roster", bom), "--roster", "byte-order mark")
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
    bad = tmp_path / "r.csv"
    bad.write_text("student,name\ncy,Ó'Brien, Séan\n", encoding="utf-8")
    one_line_error(fjx.flexjoint("export", grades, "--roster", bad, "--out", tmp_path / "c.csv"),
                   "--roster", "line 2", "more cells than the header")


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
