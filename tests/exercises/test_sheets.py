"""build-exercises: student copies, staleness check, roster variants, and running the sheets."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from flexjoint.exercises.questions import SHEETS, seed_for
from flexjoint.exercises.sheets import BEGIN, END, strip_solution


def test_exercises_are_up_to_date(fjx):
    r = fjx.flexjoint("build-exercises", "--check")
    assert r.returncode == 0, r.stderr


def test_check_fails_on_a_stale_or_missing_sheet(fjx, tmp_path):
    out = tmp_path / "ex"
    shutil.copytree(fjx.EXERCISES, out)
    nb = fjx.read(out / "02_twist_under_load.ipynb")
    nb.cells[0].source += "\nedited by hand"
    fjx.write(nb, out / "02_twist_under_load.ipynb")
    (out / "04_damping.ipynb").unlink()
    r = fjx.flexjoint("build-exercises", "--check", "--out", out)
    assert r.returncode == 1
    assert "02_twist_under_load.ipynb: stale" in r.stderr and "04_damping.ipynb: missing" in r.stderr


def test_one_sheet_per_lesson_with_matching_names(fjx):
    sols = sorted(p.name for p in fjx.SOLUTIONS.glob("*.ipynb"))
    assert sols == sorted(f"{sid}.ipynb" for sid in SHEETS)
    assert sorted(p.name for p in fjx.EXERCISES.glob("*.ipynb")) == sols


@pytest.mark.parametrize("sid", list(SHEETS))
def test_student_copy_has_no_solution_and_no_outputs(fjx, sid):
    sol = fjx.read(fjx.SOLUTIONS / f"{sid}.ipynb")
    ex = fjx.read(fjx.EXERCISES / f"{sid}.ipynb")
    assert ex.metadata["flexjoint"]["sheet"] == sid and ex.metadata["flexjoint"]["seed"] == 0
    text = "\n".join(c.source for c in ex.cells)
    assert BEGIN not in text and END not in text
    assert all(not c.outputs and c.execution_count is None for c in ex.cells if c.cell_type == "code")
    for q in SHEETS[sid].questions:  # every answer has its placeholder
        assert (f"{q.id} = ..." in text) or (f"def {q.signature}:" in text), q.id
    # the solution computes what the copy leaves out
    assert sum(BEGIN in c.source for c in sol.cells) >= len(SHEETS[sid].questions) - 1


def test_strip_solution_placeholders_and_marker_errors():
    s = SHEETS["02_twist_under_load"]
    src = f"x = 1\n{BEGIN}\nheld = 2\nhold_u, hold_twist = 0.5, 0.0625\n{END}\nprint(x)"
    out, found = strip_solution(src, s)
    assert found and out.splitlines() == [
        "x = 1", "hold_u = ...  # your answer, in N m",
        "hold_twist = ...  # your answer, in rad", "print(x)"]
    assert strip_solution(f"{BEGIN}\nfoo()\n{END}", s)[0] == "# your code here"
    for bad in (f"{BEGIN}\nx=1", f"{END}\n", f"{BEGIN}\n{BEGIN}\n{END}"):
        with pytest.raises(ValueError, match="SOLUTION"):
            strip_solution(bad, s)


def test_roster_writes_one_variant_per_student(fjx, tmp_path):
    roster = tmp_path / "roster.csv"
    roster.write_text("student,name\nada,Ada L\ngrace,Grace H\n")
    r = fjx.flexjoint("build-exercises", "--roster", roster, "--out", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    nb = fjx.read(tmp_path / "out" / "ada" / "02_twist_under_load.ipynb")
    meta = nb.metadata["flexjoint"]
    p = SHEETS["02_twist_under_load"].params(seed_for("ada"))
    assert meta["student"] == "ada" and meta["seed"] == seed_for("ada")
    assert meta["params"] == SHEETS["02_twist_under_load"].shown(seed_for("ada"))  # shown numbers only
    text = "\n".join(c.source for c in nb.cells)
    assert f"load = {p['load']!r}" in text and f"variant={seed_for('ada')}" in text
    assert f"τl = {p['load']:g} N m" in text  # the question text has the student's numbers
    assert len(list((tmp_path / "out" / "grace").glob("*.ipynb"))) == len(SHEETS)


@pytest.mark.parametrize("content, words", [
    ("name\nada\n", "needs a 'student' column"),
    ("student\nada\nada\n", "appears twice"),
    ("student\n../evil\n", "student id"),
    ("student,seed\nada,x\n", "seed must be an integer"),
])
def test_bad_roster_is_one_line_exit_2(fjx, tmp_path, content, words):
    roster = tmp_path / "r.csv"
    roster.write_text(content)
    r = fjx.flexjoint("build-exercises", "--roster", roster, "--out", tmp_path / "o")
    assert r.returncode == 2 and words in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_roster_needs_out(fjx, tmp_path):
    r = fjx.flexjoint("build-exercises", "--roster", tmp_path / "r.csv")
    assert r.returncode == 2 and "--roster needs --out" in r.stderr


#: Every student sheet, each its own xdist group (so the workers share them out).
SHEET_FILES = [pytest.param(p.name, marks=pytest.mark.xdist_group(f"exercise {p.name}"))
               for p in sorted((Path(__file__).resolve().parents[2] / "exercises").glob("*.ipynb"))]


@pytest.mark.slow
@pytest.mark.parametrize("name", SHEET_FILES)
def test_every_exercise_sheet_runs_top_to_bottom_without_an_error(fjx, name):
    """What ``--nbval-lax`` checks of a sheet without NBVAL markers: every cell runs clean."""
    from nbclient import NotebookClient

    nb = fjx.read(fjx.EXERCISES / name)
    assert "NBVAL" not in str(nb), "a marked cell would be compared under --nbval-lax"
    NotebookClient(nb, timeout=120, kernel_name="python3").execute(cwd=str(fjx.ROOT))
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert not errors, errors


@pytest.mark.slow
def test_blank_sheet_checks_say_not_answered_yet(fjx):
    from nbclient import NotebookClient

    nb = fjx.read(fjx.EXERCISES / "01_coupling.ipynb")
    NotebookClient(nb, timeout=60, kernel_name="python3").execute(cwd=str(fjx.ROOT))
    checks = [c for c in nb.cells if c.cell_type == "code" and c.source.startswith("check(")]

    def text(cell):  # printed, or shown as coloured feedback (its text/plain is the line)
        return "".join(o.get("text", "") or o.get("data", {}).get("text/plain", "")
                       for o in cell.outputs)

    assert checks and all("not answered yet" in text(c) for c in checks)
    assert not any(o.output_type == "error" for c in nb.cells if c.cell_type == "code"
                   for o in c.outputs)


@pytest.mark.parametrize("sid", list(SHEETS))
def test_how_this_sheet_works_states_the_precision(fjx, sid):
    intro = fjx.read(fjx.EXERCISES / f"{sid}.ipynb").cells[0].source
    assert "**How this sheet works.**" in intro
    assert "4 significant figures (within 0.1 %)" in intro and "close — give more digits" in intro


def test_a_roster_with_a_byte_order_mark_or_not_utf8(fjx, tmp_path):
    bom = tmp_path / "bom.csv"
    bom.write_bytes("\ufeffstudent\nada\n".encode("utf-8"))
    r = fjx.flexjoint("build-exercises", "--roster", bom, "--out", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "ada" / "01_coupling.ipynb").exists()
    latin = tmp_path / "latin.csv"
    latin.write_bytes("student\nzo\xe9\n".encode("latin-1"))
    r = fjx.flexjoint("build-exercises", "--roster", latin, "--out", tmp_path / "out2")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "--roster:" in r.stderr and "not UTF-8" in r.stderr
