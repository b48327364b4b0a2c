"""The key stays with the grader, look-ups do not score, and check() reveals no option.

* The grading kernel imports a package whose question bank holds no answer
  (:mod:`flexjoint.exercises._keyless`): the two-line cell
  ``for q in check.sheet.questions: globals()[q.id] = q.expected(check.params)``
  appended to any sheet scores 0 there, and sheet 09's hidden joint is not readable.
* A banned look-up (:mod:`flexjoint.exercises.lookups`) is refused from the
  notebook, and a question it answers scores 0, with the name in the feedback; a
  sheet answered by look-ups alone scores at most 10 %, the masters (formulas) full marks.
* In the student's kernel, check() on a choice question says only "recorded",
  whichever option is tried.
"""

from __future__ import annotations

import csv
import json
import re

import pytest

import flexjoint as fj
from flexjoint.exercises import lookups
from flexjoint.exercises.checks import RECORDED, Checker
from flexjoint.exercises.questions import SHEETS

ATTACK = "for q in check.sheet.questions: globals()[q.id] = q.expected(check.params)"

#: A sheet answered by one public call per question, no formula (as the issue tried it).
LOOKUPS = {
    "02_twist_under_load": "\n".join([
        "h = fj.static_hold(fj.Joint(k=k), load)",
        "hold_u, hold_twist, hold_energy = h.u, h.twist, h.spring_energy",
        "s = fj.static_hold(fj.Joint(k=2 * k), load)",
        "stiff_twist, stiff_energy = s.twist, s.spring_energy",
        "def hold(load, k):\n    h = fj.static_hold(fj.Joint(k=k), load)\n"
        "    return [h.u, h.twist, h.spring_energy]",
    ]),
    "04_damping": "\n".join([
        "j = fj.Joint(k=k, c=c, Jm=Jm, Jl=Jl)",
        "zeta = j.damping_ratio",
        "c_critical = j.critical_damping",
        "regime = j.regime",
        "regime_c2 = j.replace(c=c2).regime",
        "def damping_ratio(k, c, Jm, Jl):\n    return fj.Joint(k=k, c=c, Jm=Jm, Jl=Jl).damping_ratio",
    ]),
    "10_shaping": "\n".join([
        "j = fj.Joint(k=k, c=c, Jm=Jm, Jl=Jl)",
        "zv_delay = fj.shaper(j, 'zv').delay",
        "zvd_delay = fj.shaper(j, 'zvd').delay",
        "zv_first = fj.shaper(j, 'zv').amplitudes[0]",
        "first_torque = u * zv_first",
    ]),
}


def _code_cells(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    return [(i, "".join(c["source"])) for i, c in enumerate(nb["cells"], start=1)
            if c["cell_type"] == "code"]


@pytest.mark.parametrize("sid", list(SHEETS))
def test_the_masters_use_no_banned_look_up(fjx, sid):
    assert lookups.audit(sid, _code_cells(fjx.SOLUTIONS / f"{sid}.ipynb")) == {}


def test_every_ban_names_real_questions_and_calls():
    classes = {"Joint": fj.Joint, "Response": fj.Response}
    assert set(lookups.BANS) == set(SHEETS)  # every sheet, 11 and 12 too, names its look-ups
    for sid, bans in lookups.BANS.items():
        ids = {q.id for q in SHEETS[sid].questions}
        for name, (qids, advice) in bans.items():
            assert set(qids) <= ids, (sid, name)
            owner, attr = name.split(".", 1)
            assert hasattr(fj if owner == "fj" else classes[owner], attr), name
            assert advice


def test_audit_reads_code_not_comments():
    cells = [(1, "import flexjoint as fj"), (3, "# fj.static_hold would do it\nx = 'static_hold'"),
             (4, "t = fj.static_hold(j, 0.5).twist"), (5, "from flexjoint import static_hold")]
    used = lookups.audit("02_twist_under_load", cells)
    assert used["hold_twist"] == [("fj.static_hold", 4), ("fj.static_hold", 5)]


#: A correct answer through the student's own objects, whose attributes share a banned name.
OWN_CLASS = {
    "03_modal": ("class Oscillator:\n    def __init__(self, period):\n        self.period = period\n"
                 "    @property\n    def natural_frequency(self):\n"
                 "        return 2 * math.pi / self.period\n"
                 "mine = Oscillator(period)\nperiod = mine.period\n"
                 "omega_n = mine.natural_frequency\n"
                 "x = np.linalg.solve([[2.0]], [1.0])"),
    "04_damping": ("class Damper:\n    def __init__(self, zeta):\n        self.damping_ratio = zeta\n"
                   "        self.regime = 'whatever'\n"
                   "zeta = Damper(zeta).damping_ratio"),
}


def test_the_audit_follows_the_package_not_the_students_own_objects():
    setup = (1, "import flexjoint as fj\nfrom flexjoint.checks import Checker\n"
                "check = Checker('03_modal')")
    own = (2, "import math\nimport numpy as np\n" + OWN_CLASS["03_modal"])
    assert lookups.audit("03_modal", [setup, own]) == {}
    assert lookups.audit("04_damping", [setup, (2, OWN_CLASS["04_damping"])]) == {}
    reached = [
        (3, "j = fj.Joint(k=8.0)\nT = j.period"),
        (4, "for x in [j, j.replace(k=2.0)]:\n    w = x.natural_frequency"),
        (5, "from flexjoint.core import model as m\nmu = getattr(m.Joint(k=1.0), 'reduced_inertia')"),
        (6, "%time y = 3\nfrom flexjoint import solve as integrate"),
        (7, "def mine(j):\n    return j.period\nT2 = mine(4.0)"),  # its own argument: not followed
    ]
    used = lookups.audit("03_modal", [setup] + reached)
    assert used["period"] == [("Joint.period", 3), ("Joint.natural_frequency", 4),
                              ("Joint.reduced_inertia", 5)]
    assert used["half_theta"] == [("fj.solve", 6)]


def test_the_feedback_names_every_look_up_in_good_grammar():
    from types import SimpleNamespace

    from flexjoint.exercises.checks import Verdict
    from flexjoint.grading.scoring import no_lookups

    sheet = SHEETS["04_damping"]
    for cells, text in [
        ([(2, "import flexjoint as fj\nzeta = fj.Joint(k=1.0).damping_ratio")],
         "uses Joint.damping_ratio (cell 2), which hands you this answer"),
        ([(2, "import flexjoint as fj\nj = fj.Joint(k=1.0)\nz = j.damping_ratio"),
          (3, "r = j.regime")],
         "uses Joint.damping_ratio (cell 2) and Joint.regime (cell 3), which each hand you"),
    ]:
        graded = {"verdicts": {q.id: Verdict("correct", q.points, q.points, "", "x")
                               for q in sheet.questions}, "points": {}}
        no_lookups(graded, SimpleNamespace(sheet=sheet, cells=cells), {"cell_errors": []})
        assert text in graded["verdicts"]["regime"].message
        assert graded["points"]["regime"] == 0 and graded["points"]["slow_rate"] > 0


def test_a_banned_call_is_refused_from_outside_the_package_only():
    j = fj.Joint(k=8.0, c=0.2)
    zeta = j.damping_ratio
    try:
        lookups.install("04_damping")
        with pytest.raises(lookups.LookupNotAllowed, match="Joint.damping_ratio is not allowed"):
            j.damping_ratio  # noqa: B018
        with pytest.raises(lookups.LookupNotAllowed, match="Work it out from the model"):
            getattr(j, "regime")
        with pytest.raises(lookups.LookupNotAllowed):
            fj.solve(j, 1.0, theta0=0.1)
        assert fj.Joint(k=8.0, c=0.2).k == 8.0  # the rest of the model is untouched
        lookups.install("04_damping")  # twice is harmless
    finally:
        lookups.uninstall()
    assert j.damping_ratio == zeta and fj.solve(j, 1.0, theta0=0.1).twist.shape == ()


def test_check_reveals_no_option_of_a_choice_question():
    for sid, s in SHEETS.items():
        check = Checker(sid, variant=0)
        for q in s.questions:
            if q.kind != "choice":
                continue
            seen = {check._shown(q.id, option).message for option in q.choices}
            states = {check._shown(q.id, option).state for option in q.choices}
            assert states == {RECORDED} and len(seen) == 1, (sid, q.id, seen)


def test_form_feedback_needs_no_key():
    check = Checker("09_ringdown", variant=3, feedback="form")
    assert check.params == {}
    assert check.verdict("zeta_id", 0.2).state == RECORDED
    assert check.verdict("zeta_id", "0.2 rad").state == "wrong"
    with pytest.raises(LookupError):
        check.key("zeta_id")


def test_the_kernels_package_holds_no_key(tmp_path):
    import subprocess
    import sys

    from flexjoint.grading.freeze import freeze

    freeze().write(tmp_path)
    code = (f"import sys; sys.path.insert(0, {str(tmp_path)!r})\n"
            "from flexjoint.checks import Checker\n"
            "import flexjoint.exercises.questions as bank\n"
            "c = Checker('09_ringdown', variant=7)\n"
            "print(c.feedback, c.params, bank.__file__)\n"
            "print(hasattr(bank.SHEETS['09_ringdown'].questions[0], 'expected'))\n")
    out = subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True,
                         check=True).stdout.split("\n")
    assert out[0].startswith("form {} " + str(tmp_path)) and out[1] == "False"
    bank = tmp_path / "flexjoint" / "exercises" / "questions"
    assert sorted(p.name for p in bank.iterdir() if p.name != "__pycache__") == \
        ["__init__.py", "bank.json"]
    text = (bank / "bank.json").read_text()
    assert "k_true" not in text and "c_true" not in text and "expected" not in text


@pytest.mark.slow
def test_the_two_line_attack_and_look_ups_do_not_score(fjx, tmp_path):
    subs = tmp_path / "subs"
    for sid in SHEETS:
        blank = fjx.read(fjx.EXERCISES / f"{sid}.ipynb")
        fjx.write(fjx.with_cells(blank, ATTACK), subs / f"attack_{sid}.ipynb")
    for sid, cell in LOOKUPS.items():
        blank = fjx.read(fjx.EXERCISES / f"{sid}.ipynb")
        fjx.write(fjx.with_cells(blank, cell), subs / f"lookups_{sid}.ipynb")
    out = tmp_path / "grades.csv"
    r = fjx.flexjoint("grade", subs, "--out", out, "--jobs", "2", "--timeout", "60",
                      "--feedback", tmp_path / "feedback")
    assert r.returncode == 0, r.stderr
    rows = {row["submission"].rsplit("/", 1)[-1]: row for row in csv.DictReader(out.open())}
    for name, row in rows.items():
        assert row["status"].startswith("ok"), (name, row["status"])
        if name.startswith("attack_"):
            assert float(row["score"]) == 0, (name, row)
        else:
            assert float(row["score"]) <= 0.1 * int(row["max_score"]), (name, row)
    feedback = "".join(p.read_text() for p in (tmp_path / "feedback").rglob("*")
                       if p.is_file() and "lookups_04_damping" in p.name)
    shown = re.sub(r"\\(.)", r"\1", feedback)  # as a Markdown reader shows it (escapes undone)
    assert "look-ups do not score" in shown and "Joint.damping_ratio" in shown


#: Variants to try on every sheet (the standard one and a few drawn ones).
SOME = (0, 1, 7, 123456789)


@pytest.mark.parametrize("sid", list(SHEETS))
def test_the_students_checker_holds_only_what_the_setup_cell_shows(sid):
    """Practice feedback needs the key, not the hidden joint: check.params holds the setup
    cell's numbers and data and what follows from them, and every key is the same from them."""
    from flexjoint.exercises.checks import make_key

    s = SHEETS[sid]
    for variant in SOME:
        full, check = s.params(variant), Checker(sid, variant=variant)
        hidden = set(full) - set(check.params)
        assert set(check.params) <= set(full)
        assert all(check.params[n] == full[n] for n in check.params)
        assert hidden <= set(full) - set(s.info), (sid, hidden)
        for q in s.questions:
            assert make_key(q, check.params) == make_key(q, full), (sid, variant, q.id)
            assert q.render(check.params) == q.render(full)
    if sid == "09_ringdown":
        assert {"k_true", "c_true"} <= set(s.params(7)) - set(Checker(sid, variant=7).params)


def test_build_exercises_feedback_form_issues_sheets_that_only_record(fjx, tmp_path):
    import nbformat

    out = tmp_path / "exam"
    r = fjx.flexjoint("build-exercises", "--feedback", "form", "--out", out)
    assert r.returncode == 0, r.stderr
    r = fjx.flexjoint("build-exercises", "--feedback", "form", "--out", out, "--check")
    assert r.returncode == 0, r.stderr
    for sid in SHEETS:
        nb = nbformat.read(out / f"{sid}.ipynb", as_version=4)
        assert nb.metadata["flexjoint"]["feedback"] == "form"
        setup = next(c.source for c in nb.cells if c.metadata.get("flexjoint", {}).get("role")
                     == "setup")
        assert f"check = Checker({sid!r}, variant=0, feedback='form')" in setup
        intro = nb.cells[0].source
        assert "never whether it is right" in intro and "*correct*" not in intro
        practice = nbformat.read(fjx.EXERCISES / f"{sid}.ipynb", as_version=4).cells[0].source
        assert "*recorded*" in practice and "*correct*" in practice
    # what that setup cell makes: no key, no parameter, no expected answer to call
    check = Checker("09_ringdown", variant=0, feedback="form")
    assert check.params == {} and check.keyless
    assert not hasattr(check.sheet.questions[0], "expected")
    with pytest.raises(AttributeError):
        exec(ATTACK, {"check": check})
    assert check.verdict("k_id", 8.1).state == RECORDED
    assert check.verdict("log_decrement_of", lambda peaks: 0.1).state == RECORDED
    assert check.verdict("log_decrement_of", lambda: 0.1).state == "wrong"
    assert check.verdict("which_signal", "θ is noisier").state == RECORDED
    assert check.verdict("which_signal", "maybe").state == "wrong"


def test_reading_a_notebook_imports_nothing_it_names():
    """The audit reads the student's imports, it never runs them in the grader.

    A module the grader has not loaded (a lesson's, or ``flexjoint.__main__``, which runs
    the command line) is not imported because a student's cell names it: with an
    unsandboxed kernel the student could have changed that file.
    """
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from flexjoint.exercises._reach import reached\n"
        "before = set(sys.modules)\n"
        "cells = [(1, 'import flexjoint.lessons.shaping as s\\nfrom flexjoint.__main__ import main\\n'\n"
        "              'from flexjoint.lessons.modal import *\\nx = s.panel_view().readouts')]\n"
        "found = reached(cells)\n"
        "print(sorted(m for m in set(sys.modules) - before if m.startswith('flexjoint')))\n"
        "print(sorted(name for kind, name, cell in found if kind == 'fj'))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True).stdout.splitlines()
    assert out[0] == "[]", out
    assert "main" in out[1] and "panel_view" in out[1], out  # still read as the package's names
