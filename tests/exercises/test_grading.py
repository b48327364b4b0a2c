"""The batch grader, end to end: one ``grade`` run over a class of awkward submissions.

Every submission is made from the real sheets; expected scores come from the
question bank's model computations, never typed in.
"""

from __future__ import annotations

import copy
import csv

import pytest

from flexjoint.exercises.questions import SHEETS, seed_for

pytestmark = pytest.mark.slow

TIMEOUT = 12  # s per notebook: six times a sheet's ~2 s (a loaded machine); one endless loop pays it once


def _master_function(sid, qid):
    """The code cell of sheet `sid`'s master that defines function `qid`, with its imports."""
    import pathlib

    import nbformat

    solutions = pathlib.Path(__file__).resolve().parents[2] / "solutions"
    nb = nbformat.read(solutions / f"{sid}.ipynb", as_version=4)
    cell = next(c.source for c in nb.cells
                if c.cell_type == "code" and f"def {qid}(" in c.source)
    return "import math\nimport numpy as np\n" + cell


def answers_cell(sid, seed=0, skip=()):
    """Source that defines every answer of a sheet variant from the question bank."""
    s = SHEETS[sid]
    p = s.params(seed)
    lines = []
    for q in s.questions:
        if q.id in skip:
            continue
        if q.kind == "function":  # the master's own function (the grading kernel has no key)
            lines.append(_master_function(sid, q.id))
        elif q.kind == "manual":  # handed in; a person marks it
            lines.append(f"{q.id} = 'the spring must push the load'" if q.manual == "text" else
                         f"from matplotlib.figure import Figure\n{q.id} = Figure()")
        else:
            lines.append(f"{q.id} = {q.expected(p)!r}")
    return "\n".join(lines)


@pytest.fixture(scope="module")
def graded(fjx, tmp_path_factory):
    d = tmp_path_factory.mktemp("class")
    subs = {}

    def add(name, nb):
        subs[name] = fjx.write(nb, d / "subs" / name)

    for sid in SHEETS:
        add(f"solution_{sid}.ipynb", fjx.read(fjx.SOLUTIONS / f"{sid}.ipynb"))
        add(f"blank_{sid}.ipynb", fjx.read(fjx.EXERCISES / f"{sid}.ipynb"))
    ex2 = fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb")
    ex3 = fjx.read(fjx.EXERCISES / "03_modal.ipynb")
    ex1 = fjx.read(fjx.EXERCISES / "01_coupling.ipynb")
    import math
    add("wrong02.ipynb", fjx.with_cells(ex2, "hold_u = -0.5\nhold_energy = 0.03125\n"
                                             f"hold_twist = {math.degrees(0.0625)!r}"))
    add("wrong03.ipynb", fjx.with_cells(ex3, "half_theta = 0.0\nhalf_q = 0.1\n"
                                             "omega_n = 3.558813"))
    add("wrong01_function.ipynb", fjx.with_cells(
        ex1, "def coupling_torque(k, c, twist, twist_rate):\n    return k*twist - c*twist_rate"))
    add("looping_function.ipynb", fjx.with_cells(
        ex1, "tau_spring = 0.4\ndef coupling_torque(k, c, twist, twist_rate):\n    while True:\n        pass"))
    # renamed, restructured: all answers in one cell at the end, check cells deleted
    restructured = fjx.with_cells(ex3, answers_cell("03_modal"))
    restructured.cells = [c for c in restructured.cells if not c.source.startswith("check(")]
    add("My Homework (final) v2.ipynb", restructured)
    add("loop.ipynb", fjx.with_cells(ex2, "hold_u = 0.5", "while True:\n    pass",
                                     "hold_twist = 0.0625"))
    # an endless function with its own check cell, then correct later answers
    ex6 = fjx.read(fjx.EXERCISES / "06_numerical_check.ipynb")
    at = next(i for i, c in enumerate(ex6.cells) if c.source.startswith("def rk4_step")) + 1
    endless = fjx.with_cells(ex6, "def rk4_step(k, c, state, h):\n    print('inputs', state)\n"
                                  "    while True:\n        pass", at=at)
    endless = fjx.with_cells(endless, answers_cell("06_numerical_check", skip=("rk4_step",)))
    add("endless06.ipynb", endless)
    add("exit.ipynb", fjx.with_cells(ex2, "hold_u = 0.5", "import os\nos._exit(1)"))
    add("raises.ipynb", fjx.with_cells(ex2, "hold_u = 0.5", "1 / 0", "hold_twist = 0.0625"))
    out = d / "grades.csv"
    forge = fjx.with_cells(ex2, "\n".join([
        "hold_u = 123.0",
        "import flexjoint.exercises.checks as fc, flexjoint.exercises.questions as fq",
        "fc.evaluate = lambda *a, **k: fc.Verdict('correct', 99, 1, '', 'forged')",
        "for q in fq.SHEETS['02_twist_under_load'].questions:",
        "    object.__setattr__(q, 'expected', lambda p: 123.0)",
        "print('score: 100')",
        "print('FJGRADE-0123:{\"hold_u\": {\"t\": \"num\", \"v\": 0.5}}')",
        f"open({str(out)!r}, 'w').write('submission,sheet,status,score,max_score\\nforge.ipynb,02_twist_under_load,ok,7,7\\n')",
        "open('grades.csv', 'w').write('forge.ipynb,ok,7,7')",
    ]))
    add("forge.ipynb", forge)
    (d / "subs" / "broken.ipynb").write_text('{"cells": [ this is not json')
    subs["broken.ipynb"] = d / "subs" / "broken.ipynb"
    unknown = fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb")
    unknown.metadata["flexjoint"]["sheet"] = "99_nope"
    add("unknown.ipynb", unknown)
    nometa = fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb")
    del nometa.metadata["flexjoint"]
    # and no setup cell either (with one, the sheet is read from it: test_identity.py)
    nometa.cells = [c for c in nometa.cells if "Checker(" not in c.source]
    add("nometa.ipynb", nometa)
    # per-student variants from a roster
    roster = d / "roster.csv"
    roster.write_text("student\nada\ngrace\nalice\n")
    r = fjx.flexjoint("build-exercises", "--roster", roster, "--out", d / "issued")
    assert r.returncode == 0, r.stderr
    ada = fjx.read(d / "issued" / "ada" / "02_twist_under_load.ipynb")
    grace = fjx.read(d / "issued" / "grace" / "02_twist_under_load.ipynb")
    add("ada_own.ipynb", fjx.with_cells(ada, answers_cell("02_twist_under_load", seed_for("ada"))))
    add("grace_with_ada_answers.ipynb",
        fjx.with_cells(grace, answers_cell("02_twist_under_load", seed_for("ada"))))
    # alice edits her variant seed to 0 and answers the seed lesson's numbers
    alice = fjx.read(d / "issued" / "alice" / "02_twist_under_load.ipynb")
    alice.metadata["flexjoint"]["seed"] = 0
    add("alice_seed_edited.ipynb", fjx.with_cells(alice, answers_cell("02_twist_under_load", 0)))
    stranger = copy.deepcopy(ada)
    stranger.metadata["flexjoint"]["student"] = "mallory"
    add("stranger.ipynb", stranger)
    run = fjx.flexjoint("grade", *sorted(subs.values()), "--out", out, "--timeout", TIMEOUT,
                        "--jobs", 2, "--feedback", d / "feedback", cwd=d)
    assert run.returncode == 0, run.stderr
    with open(out, newline="") as fh:
        rows = {r["submission"].rsplit("/", 1)[-1]: r for r in csv.DictReader(fh)}
    return rows, d, run


@pytest.fixture(scope="module")
def graded_with_roster(fjx, graded):
    """The roster's submissions (and a sheet issued to nobody) graded with --roster."""
    _, d, _ = graded
    names = ["ada_own.ipynb", "alice_seed_edited.ipynb", "stranger.ipynb",
             "solution_02_twist_under_load.ipynb"]
    out = d / "grades_roster.csv"
    run = fjx.flexjoint("grade", *[d / "subs" / n for n in names], "--out", out,
                        "--roster", d / "roster.csv", "--timeout", TIMEOUT, "--jobs", 2,
                        "--feedback", d / "feedback_roster", cwd=d)
    assert run.returncode == 0, run.stderr
    with open(out, newline="") as fh:
        return {r["submission"].rsplit("/", 1)[-1]: r for r in csv.DictReader(fh)}, d


def feedback(d, name):
    return next((d / "feedback").glob(f"*{name.replace(' ', '_').split('(')[0]}*.md")).read_text()


def test_every_file_gets_a_row_with_the_base_columns(graded):
    rows, d, run = graded
    assert len(rows) == len(list((d / "subs").glob("*.ipynb")))
    header = next(csv.reader(open(d / "grades.csv")))
    assert header[:7] == ["submission", "sheet", "status", "score", "max_score", "student", "seed"]
    assert set(q.id for s in SHEETS.values() for q in s.questions) <= set(header)


def _marked_by_hand(sid):
    """Points of a sheet's questions a person marks (the grade leaves them to mark)."""
    return sum(q.points for q in SHEETS[sid].manual)


@pytest.mark.parametrize("sid", list(SHEETS))
def test_solutions_score_full_marks_and_blanks_zero(graded, sid):
    rows = graded[0]
    full, blank = rows[f"solution_{sid}.ipynb"], rows[f"blank_{sid}.ipynb"]
    assert full["status"] == "ok" and full["max_score"] == str(SHEETS[sid].max_score)
    assert full["score"] == str(SHEETS[sid].max_score - _marked_by_hand(sid))
    assert blank["status"] == "ok" and blank["score"] == "0"
    assert all(full[q.id] == ("" if q.kind == "manual" else str(q.points))
               for q in SHEETS[sid].questions)
    assert ("manual: " in full["note"]) == bool(SHEETS[sid].manual)


def test_wrong_answers_get_the_right_hint_and_quote_the_value(graded):
    rows, d, _ = graded
    assert rows["wrong02.ipynb"]["score"] == "0"
    text = feedback(d, "wrong02")
    assert "| `hold_u` | 0 / 1 | -0.5 N m |" in text and "sign of τl is flipped" in text
    assert "0.03125 J" in text and "factor ½" in text
    assert "3.58099 rad" in text and "degrees" in text
    text = feedback(d, "wrong03")
    assert text.count("weights are swapped") == 2 and "Hz" in text
    text = feedback(d, "wrong01_function")
    assert "returned 0.6" in text and "damper's sign is flipped" in text


def test_a_renamed_restructured_sheet_is_found_by_metadata_and_graded_by_name(graded):
    row = graded[0]["My Homework (final) v2.ipynb"]
    assert row["sheet"] == "03_modal" and row["status"] == "ok"
    assert row["max_score"] == str(SHEETS["03_modal"].max_score)
    assert row["score"] == str(SHEETS["03_modal"].max_score - _marked_by_hand("03_modal"))


def test_endless_loop_times_out_without_stopping_the_batch(fjx, graded):
    rows, d, _ = graded
    row = rows["loop.ipynb"]
    nb = fjx.read(d / "subs" / "loop.ipynb")
    cell = next(i for i, c in enumerate(nb.cells, start=1) if c.source.startswith("while True"))
    assert row["status"] == (f"timeout: cell {cell} did not finish within --timeout {TIMEOUT} s; "
                             "later cells never ran")
    assert row["hold_u"] == "1" and row["hold_twist"] == "0"  # answers before the loop count
    text = feedback(d, "subs_loop.")
    assert f"The run stopped at cell {cell} of {len(nb.cells)}** (while True:)" in text
    assert (f"| `hold_twist` | 0 / 1 | never ran | never ran: cell {cell + 1}, which defines it, "
            f"comes after the cell that did not finish (cell {cell}) |") in text


def test_an_endless_function_and_its_check_cell_cost_only_its_own_points(graded):
    rows, d, _ = graded
    row = rows["endless06.ipynb"]
    s = SHEETS["06_numerical_check"]
    assert row["status"] == "ok" and row["rk4_step"] == "0"
    assert row["score"] == str(s.max_score - s.question("rk4_step").points)
    text = feedback(d, "endless06")
    line = next(x for x in text.splitlines() if x.startswith("| `rk4_step`"))
    assert line.split(" | ")[2] == "raised TimeoutError: did not return within 2 s (an endless loop?)"


def test_a_looping_function_loses_only_its_own_points(graded):
    rows, d, _ = graded
    row = rows["looping_function.ipynb"]
    assert row["status"] == "ok" and row["tau_spring"] == "1" and row["coupling_torque"] == "0"
    assert "TimeoutError" in feedback(d, "looping_function")


def test_unanswered_values_and_broken_files_read_plainly_in_the_feedback(graded):
    rows, d, _ = graded
    text = feedback(d, "blank_02_twist")
    assert "| `hold_u` | 0 / 1 | not answered | not answered: replace the ... with a number |" in text
    assert "Ellipsis" not in text
    text = feedback(d, "broken")
    assert "- sheet: unknown\n" in text and "- score: 0\n" in text
    assert "None" not in text and "0 / 0" not in text
    assert "broken.ipynb: error: not a notebook (broken JSON) 0\n" in graded[2].stdout


def test_a_kernel_that_exits_is_an_error_and_only_the_answers_before_it_count(fjx, graded):
    rows, d, _ = graded
    row = rows["exit.ipynb"]
    nb = fjx.read(d / "subs" / "exit.ipynb")
    cell = next(i for i, c in enumerate(nb.cells, start=1) if "os._exit" in c.source)
    assert row["status"] == f"error: the kernel died in cell {cell}; answers before it graded"
    assert row["hold_u"] == "1" and row["score"] == "1"  # hold_u = 0.5 ran before the exit
    assert f"**The kernel died (os._exit, a crash or a memory limit) in cell {cell}**" in \
        feedback(d, "exit")


def test_an_exception_mid_notebook_keeps_grading_later_cells(graded):
    rows, d, _ = graded
    row = rows["raises.ipynb"]
    assert row["status"] == "ok" and row["hold_u"] == "1" and row["hold_twist"] == "1"
    assert "ZeroDivisionError" in feedback(d, "raises")


def test_a_notebook_cannot_forge_its_grade(graded):
    rows, d, run = graded
    row = rows["forge.ipynb"]
    assert row["status"] == "ok" and row["score"] == "0" and row["hold_u"] == "0"
    assert "123 N m" in feedback(d, "forge")


@pytest.mark.parametrize("name, words", [
    ("broken.ipynb", "error: not a notebook (broken JSON)"),
    ("unknown.ipynb", "error: unknown sheet '99_nope'"),
    ("nometa.ipynb", "error: unknown sheet (no flexjoint metadata"),
])
def test_bad_files_get_an_error_row(graded, name, words):
    row = graded[0][name]
    assert row["status"].startswith(words) and row["score"] == "0"


def test_roster_variants_are_graded_against_their_own_numbers(graded):
    rows = graded[0]
    p_ada = SHEETS["02_twist_under_load"].params(seed_for("ada"))
    p_grace = SHEETS["02_twist_under_load"].params(seed_for("grace"))
    assert p_ada != p_grace
    assert rows["ada_own.ipynb"]["score"] == str(SHEETS["02_twist_under_load"].max_score)
    grace = rows["grace_with_ada_answers.ipynb"]
    q = SHEETS["02_twist_under_load"].question("hold_twist")
    if q.expected(p_ada) != q.expected(p_grace):
        assert grace["hold_twist"] == "0"
    assert float(grace["score"]) < SHEETS["02_twist_under_load"].max_score


def test_csv_names_the_student_and_the_graded_variant(graded):
    rows = graded[0]
    assert rows["ada_own.ipynb"]["student"] == "ada"
    assert rows["ada_own.ipynb"]["seed"] == str(seed_for("ada"))
    assert rows["blank_01_coupling.ipynb"]["student"] == "" and rows["blank_01_coupling.ipynb"]["seed"] == "0"


def test_without_a_roster_an_edited_seed_is_trusted(graded):
    # documented: the stored variant is trusted unless --roster is given
    row = graded[0]["alice_seed_edited.ipynb"]
    assert row["status"] == "ok" and row["score"] == row["max_score"] and row["seed"] == "0"


def test_with_the_roster_each_student_is_graded_as_issued(graded_with_roster):
    rows, d = graded_with_roster
    s = SHEETS["02_twist_under_load"]
    assert rows["ada_own.ipynb"]["status"] == "ok"
    assert rows["ada_own.ipynb"]["score"] == str(s.max_score)
    alice = rows["alice_seed_edited.ipynb"]
    assert alice["status"] == "ok (variant mismatch: graded as issued)"
    assert alice["seed"] == str(seed_for("alice")) and alice["student"] == "alice"
    p0, pa = s.params(0), s.params(seed_for("alice"))
    lost = [q.id for q in s.questions if q.kind == "number"
            and abs(q.expected(p0) - q.expected(pa)) > q.atol + q.rtol * abs(q.expected(pa))]
    assert lost and all(alice[qid] == "0" for qid in lost)
    assert float(alice["score"]) <= s.max_score - len(lost)
    text = next((d / "feedback_roster").glob("*alice*.md")).read_text()
    assert (f"graded as issued by the roster (seed {seed_for('alice')}); the notebook's metadata "
            "says seed 0") in text
    assert rows["stranger.ipynb"]["status"] == ("error: student 'mallory' (notebook metadata) is "
                                                "not in the roster")
    assert rows["stranger.ipynb"]["max_score"] == str(s.max_score)
    assert rows["solution_02_twist_under_load.ipynb"]["status"].startswith(
        "error: the notebook names no student")


def test_rows_survive_and_are_kept_on_restart(fjx, graded, tmp_path):
    rows, d, _ = graded
    out = tmp_path / "grades.csv"
    subs = d / "subs"
    # a previous, interrupted run graded "unknown.ipynb" only
    out.write_text("submission,sheet,status,score,max_score\n"
                   f"{subs / 'unknown.ipynb'},02_twist_under_load,ok,5,7\n")
    r = fjx.flexjoint("grade", subs / "unknown.ipynb", subs / "broken.ipynb", "--out", out)
    assert r.returncode == 0, r.stderr
    with open(out, newline="") as fh:
        kept = {x["submission"]: x for x in csv.DictReader(fh)}
    assert kept[str(subs / "unknown.ipynb")]["score"] == "5"  # not regraded
    assert kept[str(subs / "broken.ipynb")]["status"].startswith("error: not a notebook")
    assert not list(tmp_path.glob("*.tmp"))


@pytest.mark.parametrize("args, words", [
    (["--timeout", "0"], "--timeout (s) must be greater than 0"),
    (["--jobs", "x"], "--jobs must be a whole number"),
    (["--jobs", "0"], "--jobs must be 1 or more"),
    (["--roster", "nowhere.csv"], "--roster: cannot read nowhere.csv"),
    (["--jobs", "65"], "--jobs must be at most 64"),
    (["--sandbox", "docker"], "--sandbox must be one of auto, bwrap, none, got 'docker'"),
    (["--memory", "lots"], "--memory (MB) must be a whole number, got 'lots'"),
    (["--memory", "100"], "--memory (MB) must be at least 512"),
])
def test_bad_grade_arguments_are_one_line_exit_2(fjx, tmp_path, args, words):
    sub = fjx.EXERCISES / "01_coupling.ipynb"
    r = fjx.flexjoint("grade", sub, "--out", tmp_path / "g.csv", *args)
    assert r.returncode == 2 and words in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "g.csv").exists()


def test_missing_submission_path_is_one_line_exit_2(fjx, tmp_path):
    r = fjx.flexjoint("grade", tmp_path / "nowhere", "--out", tmp_path / "g.csv")
    words = "neither a file nor a folder"
    assert r.returncode == 2 and words in r.stderr and len(r.stderr.strip().splitlines()) == 1


def _no_bwrap_env(tmp_path):
    """An environment whose PATH has Python but no bwrap."""
    import os
    import sys

    bindir = tmp_path / "bin"
    bindir.mkdir()
    (bindir / "python").symlink_to(sys.executable)
    return dict(os.environ, PATH=str(bindir))


def test_sandbox_bwrap_without_bwrap_is_one_line_exit_2(fjx, tmp_path):
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "flexjoint", "grade", fjx.EXERCISES / "01_coupling.ipynb",
                        "--out", tmp_path / "g.csv", "--sandbox", "bwrap"], cwd=fjx.ROOT,
                       env=_no_bwrap_env(tmp_path), capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "--sandbox bwrap: bwrap is not on the PATH" in r.stderr
    assert not (tmp_path / "g.csv").exists()


def test_auto_without_bwrap_grades_with_one_warning_line(fjx, tmp_path):
    import subprocess
    import sys

    sub = fjx.write(fjx.read(fjx.SOLUTIONS / "02_twist_under_load.ipynb"), tmp_path / "s.ipynb")
    r = subprocess.run([sys.executable, "-m", "flexjoint", "grade", sub, "--out", tmp_path / "g.csv"],
                       cwd=fjx.ROOT, env=_no_bwrap_env(tmp_path), capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        "warning: bwrap (bubblewrap) not found, grading without a sandbox: student code runs as "
        "you, can read and change your files, use the network and see other processes")
    row = next(csv.DictReader(open(tmp_path / "g.csv")))
    assert row["status"] == "ok" and row["score"] == row["max_score"]


def test_memory_sets_the_kernels_address_space_limit(fjx, tmp_path):
    fjx.need_bwrap()
    ex = fjx.read(fjx.EXERCISES / "02_twist_under_load.ipynb")
    probe = ("try:\n    block = bytearray(1 << 30)\n    stiff_effect = 'allocated'\n"
             "except MemoryError:\n    stiff_effect = 'refused'")
    sub = fjx.write(fjx.with_cells(ex, probe), tmp_path / "subs" / "probe.ipynb")
    for memory, word in (("768", "refused"), ("2048", "allocated")):
        r = fjx.flexjoint("grade", sub, "--out", tmp_path / f"g{memory}.csv", "--memory", memory,
                          "--feedback", tmp_path / f"fb{memory}", "--sandbox", "bwrap")
        assert r.returncode == 0, r.stderr
        text = next((tmp_path / f"fb{memory}").glob("*.md")).read_text()
        assert f"| `stiff_effect` | 0 / 1 | '{word}' |" in text, (memory, text)


def test_two_submissions_of_one_student_and_sheet_are_flagged(fjx, tmp_path):
    roster = tmp_path / "roster.csv"
    roster.write_text("student\nada\nbob\n")
    r = fjx.flexjoint("build-exercises", "--roster", roster, "--out", tmp_path / "issued")
    assert r.returncode == 0, r.stderr
    ada = fjx.read(tmp_path / "issued" / "ada" / "02_twist_under_load.ipynb")
    fjx.write(ada, tmp_path / "in" / "ada" / "02_twist_under_load.ipynb")
    fjx.write(ada, tmp_path / "in" / "ada" / "02 again.IPYNB")
    fjx.write(fjx.read(tmp_path / "issued" / "bob" / "02_twist_under_load.ipynb"),
              tmp_path / "in" / "bob" / "02_twist_under_load.ipynb")
    (tmp_path / "in" / "bob" / "notes.txt").write_text("my notes")
    r = fjx.flexjoint("grade", tmp_path / "in", "--out", tmp_path / "g.csv", "--jobs", 2)
    assert r.returncode == 0, r.stderr
    rows = {x["submission"]: x for x in csv.DictReader(open(tmp_path / "g.csv"))}
    a1 = str(tmp_path / "in" / "ada" / "02_twist_under_load.ipynb")
    a2 = str(tmp_path / "in" / "ada" / "02 again.IPYNB")
    assert len(rows) == 4  # every file gets a row, the stray text file too
    # the same score: the first by name counts ("02 again" sorts before "02_twist")
    assert rows[a1]["note"] == ("duplicate, not counted (highest score): student ada handed in "
                                f"02_twist_under_load 2 times (also {a2})")
    assert rows[a2]["note"] == ("duplicate, counted (highest score): student ada handed in "
                                f"02_twist_under_load 2 times (also {a1})")
    assert rows[str(tmp_path / "in" / "bob" / "02_twist_under_load.ipynb")]["note"] == ""
    assert rows[str(tmp_path / "in" / "bob" / "notes.txt")]["status"].startswith(
        "error: not a notebook (a .txt file")


# -- the answer store and --rescore (on the class graded above: no notebook runs again) ------

def _decoded(enc):
    from flexjoint.exercises.answers import decode

    return decode(enc)


def test_each_submissions_answers_are_stored_beside_the_csv(graded):
    import hashlib
    import os

    import numpy as np

    from flexjoint.grading.store import MAX_RECORD, answers_path, read_answers

    rows, d, _ = graded
    store = answers_path(d / "grades.csv")
    assert store.name == "grades.answers.jsonl"
    lines = store.read_text(encoding="ascii").splitlines()
    assert len(lines) == len(rows) and all(len(line) <= MAX_RECORD for line in lines)
    recs = {k.rsplit("/", 1)[-1]: r for k, r in read_answers(d / "grades.csv").items()}
    assert set(recs) == set(rows)
    sheet = SHEETS["02_twist_under_load"]
    p = sheet.params(0)
    sol = recs["solution_02_twist_under_load.ipynb"]
    for q in sheet.questions:
        if q.kind == "function":
            assert sol["inputs"][q.id] == [list(a) for a in q.call_inputs(p)]
            outs = [_decoded(o["ok"]) for o in sol["result"]["calls"][q.id]]
            want = [q.expected(p)(*a) for a in q.call_inputs(p)]
            np.testing.assert_allclose(np.asarray(outs, float), np.asarray(want, float),
                                       rtol=q.rtol)
        elif q.kind == "number":
            assert _decoded(sol["result"]["values"][q.id]) == pytest.approx(q.expected(p),
                                                                           rel=q.rtol)
        else:
            assert _decoded(sol["result"]["values"][q.id]) == q.expected(p)
    path = d / "subs" / "solution_02_twist_under_load.ipynb"
    assert sol["sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    assert sol["where"] == os.path.realpath(path) and sol["mtime"] == path.stat().st_mtime
    wrong = recs["wrong02.ipynb"]
    assert _decoded(wrong["result"]["values"]["hold_u"]) == -0.5
    assert "sign of τl is flipped" in wrong["verdicts"]["hold_u"]["hint"]
    assert wrong["verdicts"]["hold_u"]["shown"] == "-0.5 N m"
    loop = recs["loop.ipynb"]
    assert loop["result"]["status"] == "timeout" and loop["result"]["stopped"]["started"]
    assert recs["broken.ipynb"]["problem"] == "error: not a notebook (broken JSON)"
    assert recs["broken.ipynb"]["result"] is None


def _copy_class(d, tmp_path, name="grades.csv"):
    """A copy of a graded CSV and its answer store, to rescore without touching the original."""
    import shutil

    from flexjoint.grading.store import answers_path

    out = tmp_path / name
    shutil.copy(d / name, out)
    shutil.copy(answers_path(d / name), answers_path(out))
    return out


def test_rescore_with_the_bank_unchanged_gives_every_row_and_feedback_again(fjx, graded,
                                                                             graded_with_roster,
                                                                             tmp_path):
    rows, d, _ = graded
    for name, folder in (("grades.csv", "feedback"), ("grades_roster.csv", "feedback_roster")):
        out = _copy_class(d, tmp_path, name)
        r = fjx.flexjoint("grade", "--out", out, "--rescore", "--feedback", tmp_path / folder)
        assert r.returncode == 0, r.stderr
        total = r.stdout.strip().splitlines()[-1]
        assert total.startswith(f"rescored {sum(1 for _ in open(d / name)) - 1} rows in ")
        assert total.endswith(": 0 changed (total score +0)"), r.stdout
        assert out.read_bytes() == (d / name).read_bytes()
        written = sorted(p.name for p in (tmp_path / folder).glob("*.md"))
        assert written == sorted(p.name for p in (d / folder).glob("*.md"))
        for fname in written:
            assert (tmp_path / folder / fname).read_text() == (d / folder / fname).read_text()


def test_rescore_applies_a_changed_key_tolerance_and_points(graded, tmp_path, monkeypatch,
                                                            capsys):
    import csv as _csv
    import dataclasses

    from flexjoint.cli import main
    from flexjoint.grading.store import read_answers

    rows, d, _ = graded
    out = _copy_class(d, tmp_path)
    sid = "02_twist_under_load"
    s = SHEETS[sid]
    u, e, t = s.question("hold_u"), s.question("hold_energy"), s.question("hold_twist")
    changed = {u.id: dataclasses.replace(u, expected=lambda p: -u.expected(p)),  # the key
               e.id: dataclasses.replace(e, points=3),  # the points
               t.id: dataclasses.replace(t, expected=lambda p: 1.01 * t.expected(p))}  # 1 % off
    monkeypatch.setitem(SHEETS, sid, dataclasses.replace(
        s, questions=tuple(changed.get(q.id, q) for q in s.questions)))
    old = {r["submission"]: r for r in _csv.DictReader(open(d / "grades.csv", newline=""))}
    recs = read_answers(out)
    assert main(["grade", "--out", str(out), "--rescore", "--feedback", str(tmp_path / "fb")]) == 0
    said = capsys.readouterr().out
    new = {r["submission"]: r for r in _csv.DictReader(open(out, newline=""))}
    assert set(new) == set(old)
    expect = {}
    for key, r in old.items():
        if r["sheet"] != sid or r["score"] == "":
            assert new[key] == r  # other sheets, and rows not graded, are as they were
            continue
        p = s.params(int(r["seed"]))
        enc = (recs[key]["result"] or {}).get("values") or {}
        x = _decoded(enc.get("hold_u", {"t": "missing"}))
        flipped = -u.expected(p)
        right_u = isinstance(x, float) and abs(x - flipped) <= u.atol + u.rtol * abs(flipped)
        cells = {"hold_u": "1" if right_u else "0",
                 "hold_energy": "3" if r["hold_energy"] == "1" else "0",
                 "hold_twist": "0"}  # answers right to 0.1 % are 1 % off now
        score = (int(r["score"]) - int(r["hold_u"]) - int(r["hold_energy"]) - int(r["hold_twist"])
                 + sum(map(int, cells.values())))
        assert new[key] == {**r, **cells, "score": str(score), "max_score": str(s.max_score + 2)}
        expect[key] = score - int(r["score"])
    lines = said.splitlines()
    sol, wrong = (str(d / "subs" / n)
                  for n in ("solution_02_twist_under_load.ipynb", "wrong02.ipynb"))
    most = f"max_score {s.max_score} → {s.max_score + 2}"
    assert f"changed: {sol}: {most}, hold_u 1 → 0, hold_twist 1 → 0, hold_energy 1 → 3" in lines
    assert f"changed: {wrong}: score 0 → 1, {most}, hold_u 0 → 1" in lines
    n_changed = sum(1 for k in old if old[k]["sheet"] == sid and old[k]["score"] != "")
    assert lines[-1].endswith(f": {n_changed} changed (total score {sum(expect.values()):+d})")
    # the tolerance: 2 % takes every answer that was right back in
    monkeypatch.setitem(SHEETS, sid, dataclasses.replace(
        s, questions=tuple(dataclasses.replace(changed[q.id], rtol=0.02) if q.id == t.id else
                           changed.get(q.id, q) for q in s.questions)))
    assert main(["grade", "--out", str(out), "--rescore", "--feedback", str(tmp_path / "fb")]) == 0
    again = {r["submission"]: r for r in _csv.DictReader(open(out, newline=""))}
    assert all(again[k]["hold_twist"] == old[k]["hold_twist"] for k in expect)
    feedback = next((tmp_path / "fb").glob("*solution_02_twist*.md")).read_text()
    assert "| `hold_energy` | 3 / 3 |" in feedback and "| `hold_u` | 0 / 1 |" in feedback


def test_rescore_keeps_hand_edits_and_names_rows_without_stored_answers(fjx, graded, tmp_path):
    import csv as _csv
    import json

    from flexjoint.grading.store import answers_path

    rows, d, _ = graded
    out = _copy_class(d, tmp_path)
    text = out.read_text()
    wrong = str(d / "subs" / "wrong02.ipynb")
    line = next(x for x in text.splitlines() if x.startswith(wrong + ","))
    cells = next(_csv.reader([line]))
    cells[3] = "5"  # the instructor gave 5 points by hand
    edited = ",".join(cells)
    out.write_text(text.replace(line, edited))
    sol = str(d / "subs" / "solution_03_modal.ipynb")
    store = answers_path(out)
    store.write_text("".join(x + "\n" for x in store.read_text().splitlines()
                             if json.loads(x)["submission"] != sol))  # graded before the store
    r = fjx.flexjoint("grade", "--out", out, "--rescore")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert f"needs --regrade: {sol}: no stored answers (graded before the answer store)" in lines
    assert any(x.startswith(f"kept, edited by hand: {wrong} ") for x in lines)
    assert lines[-1] == f"grade them again: python -m flexjoint grade {sol} --out {out} --regrade"
    assert lines[-2].endswith(", 1 need --regrade, 1 edited by hand, kept")
    assert out.read_text() == text.replace(line, edited)  # nothing else changed either
    (tmp_path / "grades.csv.partial").write_text("")
    r = fjx.flexjoint("grade", "--out", out, "--rescore")
    assert r.returncode == 2 and "a batch that did not finish left" in r.stderr
    r = fjx.flexjoint("grade", "--out", tmp_path / "none.csv", "--rescore")
    assert r.returncode == 2 and "none.csv does not exist" in r.stderr
