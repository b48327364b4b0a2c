"""Identity in a batch: copies are flagged, and a notebook that lost its metadata is still graded.

One small class is graded once (module fixture): the standard sheet 02 answered by
two students with the same code written differently, one of those files handed in
again under another name, and ada's issued variant pasted into a new notebook (no
metadata) -- as it is, with a setup cell naming an unknown sheet, and with a
variant that is not a number. Expected values come from the question bank.
"""

from __future__ import annotations

import csv

import nbformat
import pytest
from test_grading import TIMEOUT, answers_cell

from flexjoint.exercises.questions import SHEETS, seed_for
from flexjoint.exercises.sheets import build_exercise

pytestmark = pytest.mark.slow

SID = "02_twist_under_load"

#: An answer cell of some length (well over MIN_TOKENS tokens).
WORK = """\
import math
mu = Jm * Jl / (Jm + Jl)  # reduced inertia
hold_u = load
hold_twist = load / k
hold_energy = 0.5 * k * hold_twist ** 2
def hold(load, k):
    twist = load / k
    return load, twist, 0.5 * k * twist * twist
"""
#: The same code, written with other comments, spacing and blank lines.
WORK_RESTYLED = """\
import math


mu = Jm*Jl/(Jm+Jl)
hold_u=load   # the motor holds the load
hold_twist = load/k
hold_energy = 0.5*k*hold_twist**2

def hold(load,k):
    # the static hold
    twist = load/k
    return load,twist,0.5*k*twist*twist
"""

RECOVERED = "sheet and variant read from the setup cell; notebook metadata missing"


def pasted(nb, edit=lambda s: s):
    """`nb`'s cells in a new notebook (its metadata lost), the setup cell's source edited."""
    new = nbformat.v4.new_notebook()
    for c in nb.cells:
        cell = (nbformat.v4.new_code_cell if c.cell_type == "code"
                else nbformat.v4.new_markdown_cell)(c.source)
        if "Checker(" in c.source:
            cell.source = edit(c.source)
        new.cells.append(cell)
    return new


def read_csv(path):
    with open(path, newline="") as fh:
        return {r["submission"].rsplit("/", 1)[-1]: r for r in csv.DictReader(fh)}


@pytest.fixture(scope="module")
def batch(fjx, tmp_path_factory):
    d = tmp_path_factory.mktemp("identity")
    ex2 = fjx.read(fjx.EXERCISES / f"{SID}.ipynb")
    anna = fjx.write(fjx.with_cells(ex2, WORK), d / "subs" / "anna.ipynb")
    fjx.write(fjx.with_cells(ex2, WORK_RESTYLED), d / "subs" / "ben.ipynb")
    (d / "subs" / "anna_copy_renamed.ipynb").write_bytes(anna.read_bytes())
    ada_seed = seed_for("ada")
    issued = build_exercise(fjx.read(fjx.SOLUTIONS / f"{SID}.ipynb"), ada_seed, "ada")
    answered = fjx.with_cells(issued, answers_cell(SID, ada_seed))
    fjx.write(pasted(answered), d / "subs" / "pasted.ipynb")
    fjx.write(pasted(issued, lambda s: s.replace(f"'{SID}'", "'99_nope'")),
              d / "subs" / "tampered_sheet.ipynb")
    fjx.write(pasted(issued, lambda s: s.replace(f"variant={ada_seed}", "variant=int('7')")),
              d / "subs" / "tampered_variant.ipynb")
    run = fjx.flexjoint("grade", d / "subs", "--out", d / "grades.csv", "--timeout", TIMEOUT,
                        "--jobs", 2)
    assert run.returncode == 0, run.stderr
    return read_csv(d / "grades.csv"), run, d, answered


def test_the_same_notebook_under_another_name_and_the_same_code_are_flagged(batch):
    rows, run, d, _ = batch
    cell = len(nbformat.read(d / "subs" / "anna.ipynb", as_version=4).cells)  # the last cell
    subs = d / "subs"
    assert rows["anna.ipynb"]["note"] == (
        f"similar to {subs / 'anna_copy_renamed.ipynb'}: identical file / "
        f"similar to {subs / 'ben.ipynb'}: identical code in cell {cell}")
    assert rows["ben.ipynb"]["note"] == (
        f"similar to {subs / 'anna.ipynb'}: identical code in cell {cell} / "
        f"similar to {subs / 'anna_copy_renamed.ipynb'}: identical code in cell {cell}")
    # a hint, not a score change: the questions the code answers score
    answered = {"hold_u", "hold_twist", "hold_energy", "hold"}
    points = sum(q.points for q in SHEETS[SID].questions if q.id in answered)
    for name in ("anna.ipynb", "ben.ipynb", "anna_copy_renamed.ipynb"):
        assert rows[name]["status"] == "ok" and rows[name]["score"] == str(points)
    assert "3 submissions look like another student's" in run.stdout
    assert f"{subs / 'ben.ipynb'}: similar to {subs / 'anna.ipynb'}" in run.stdout
    assert "pasted.ipynb: similar" not in run.stdout


def test_a_notebook_without_metadata_is_graded_by_its_setup_cell(batch):
    rows, *_ = batch
    row = rows["pasted.ipynb"]
    assert row["status"] == "ok", row
    assert (row["sheet"], row["seed"], row["student"]) == (SID, str(seed_for("ada")), "ada")
    assert row["score"] == str(SHEETS[SID].max_score)
    assert row["note"] == RECOVERED


def test_a_tampered_setup_cell_is_an_error_row_with_the_reason(batch):
    rows, *_ = batch
    assert rows["tampered_sheet.ipynb"]["status"] == (
        "error: unknown sheet '99_nope' in the setup cell (cell 2; the notebook metadata is "
        "missing)")
    assert rows["tampered_variant.ipynb"]["status"] == (
        "error: bad variant \"int('7')\" in the setup cell (cell 2; the notebook metadata is "
        "missing): not a whole number >= 0")
    assert rows["tampered_sheet.ipynb"]["score"] == rows["tampered_variant.ipynb"]["score"] == "0"


def test_the_roster_wins_over_the_setup_cell(fjx, batch):
    _, _, d, answered = batch
    # ada's setup cell claims variant 0 now; the roster issued her seed_for("ada")
    sub = fjx.write(pasted(answered, lambda s: s.replace(f"variant={seed_for('ada')}",
                                                         "variant=0")), d / "r" / "ada0.ipynb")
    roster = d / "roster.csv"
    roster.write_text("student\nada\n")
    run = fjx.flexjoint("grade", sub, "--out", d / "roster.csv.out.csv", "--roster", roster,
                        "--timeout", TIMEOUT)
    assert run.returncode == 0, run.stderr
    row = read_csv(d / "roster.csv.out.csv")["ada0.ipynb"]
    assert row["status"] == "ok (variant mismatch: graded as issued)"
    assert row["seed"] == str(seed_for("ada")) and row["note"] == RECOVERED
    assert row["score"] == str(SHEETS[SID].max_score)  # her answers are her issued variant's
