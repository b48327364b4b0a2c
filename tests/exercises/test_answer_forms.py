"""The in-notebook check and the batch grader agree on every form an answer can take.

A table of forms -- the right number as a Fraction, a Decimal, a complex with
zero imaginary part, numpy scalars of every precision, arrays and lists nested
three deep, and the usual wrong kinds -- is put into real sheets, graded by
``python -m flexjoint grade`` (the values travel out of a real kernel), and
compared with :class:`flexjoint.exercises.checks.Checker` on the same values here.
"""

from __future__ import annotations

import csv
import re
from decimal import Decimal  # noqa: F401  (used by the forms)
from fractions import Fraction  # noqa: F401

import numpy as np  # noqa: F401
import pytest

from flexjoint.exercises.checks import Checker

pytestmark = pytest.mark.slow

SHEET = "02_twist_under_load"
NUMBERS = ["hold_u", "hold_twist", "hold_energy", "stiff_twist", "stiff_energy", "balanced_peak"]

# (form, is it the right answer?) -- {x} is the expected value
FORMS = [
    ("{x!r}", True), ("Fraction({x!r})", True), ("Decimal('{x!r}')", True),
    ("complex({x!r}, 0)", True), ("np.complex128({x!r})", True), ("np.longdouble({x!r})", True),
    ("np.float32({x!r})", True), ("[[[{x!r}]]]", True), ("np.array([[[{x!r}]]])", True),
    ("({x!r},)", True), ("np.array({x!r})", True), ("np.int64(0) + {x!r}", True),
    ("np.clongdouble({x!r})", True), ("[np.float16({x!r})]", True), ("np.complex64({x!r})", True),
    ("'{x!r}'", False), ("True", False), ("None", False), ("...", False),
    ("complex({x!r}, 1)", False), ("[{x!r}, {x!r}]", False), ("{{'v': {x!r}}}", False),
    ("float('nan')", False), ("object()", False), ("lambda: {x!r}", False),
    ("Decimal('NaN')", False), ("[]", False), ("10**400", False), ("np.zeros(5000)", False),
    ("{x!r} * 1.5", False), ("-{x!r}", False), ("np.array([{x!r}, 1.0])", False),
]
CHOICES = [("' Both-Halve '", True), ("np.str_('both halve')", True), ("['both halve']", True),
           ("b'both halve'", False), ("0", False)]


def _slots(check):
    """[(notebook index, question id, source of the value, right?)] covering every form."""
    expected = {qid: check.key(qid).expected for qid in NUMBERS}
    slots = []
    for i, (form, right) in enumerate(FORMS):
        qid = NUMBERS[i % len(NUMBERS)]
        slots.append((i // len(NUMBERS), qid, form.format(x=expected[qid]), right))
    for j, (form, right) in enumerate(CHOICES):
        slots.append((j, "stiff_effect", form, right))
    return slots


def _same(text):
    """Text as compared: the feedback's Markdown escapes undone, memory addresses blanked."""
    text = re.sub(r"\\([*_`\[\]~|#+=.)-])", r"\1", text)
    for escaped, plain in (("&lt;", "<"), ("&gt;", ">"), ("\uff04", "$"), ("\uff3c", "\\"),
                           ("&amp;", "&")):
        text = text.replace(escaped, plain)
    return re.sub(r"0x[0-9a-f]+", "0x…", text)


def _reason(v):
    if v.state == "correct":
        return "correct"
    return ("not answered: " if v.state == "unanswered" else "") + v.message


@pytest.fixture(scope="module")
def graded(fjx, tmp_path_factory):
    d = tmp_path_factory.mktemp("forms")
    check = Checker(SHEET)
    slots = _slots(check)
    sheet = fjx.read(fjx.EXERCISES / f"{SHEET}.ipynb")
    for n in sorted({s[0] for s in slots}):
        lines = ["from fractions import Fraction", "from decimal import Decimal",
                 "import numpy as np"]
        lines += [f"{qid} = {src}" for i, qid, src, _ in slots if i == n]
        fjx.write(fjx.with_cells(sheet, "\n".join(lines)), d / "subs" / f"forms{n}.ipynb")
    r = fjx.flexjoint("grade", d / "subs", "--out", d / "g.csv", "--feedback", d / "fb",
                      "--jobs", 2, "--timeout", 30)
    assert r.returncode == 0, r.stderr
    with open(d / "g.csv", newline="") as fh:
        rows = {r["submission"].rsplit("/", 1)[-1]: r for r in csv.DictReader(fh)}
    feedback = {}
    for n in sorted({s[0] for s in slots}):
        text = next((d / "fb").glob(f"*forms{n}.ipynb-*.md")).read_text()
        for line in text.splitlines():
            if line.startswith("| `"):
                cells = [c.strip() for c in line.strip("|").split(" | ")]
                feedback[(n, cells[0].strip("`"))] = cells
    return check, slots, rows, feedback


def test_every_form_gets_the_same_verdict_in_the_notebook_and_from_the_grader(graded):
    check, slots, rows, feedback = graded
    assert len(slots) == len(FORMS) + len(CHOICES)
    for n, qid, src, _ in slots:
        value = eval(src)  # the same expression the notebook ran
        here = check.verdict(qid, value)
        points, shown, reason = feedback[(n, qid)][1:]
        assert rows[f"forms{n}.ipynb"][qid] == str(here.points), (src, here)
        assert points == f"{here.points} / {here.max_points}", src
        assert _same(shown) == _same(here.shown), (src, shown, here.shown)
        assert _same(reason) == _same(_reason(here)), (src, reason, here.message)


def test_a_right_number_in_any_reasonable_form_scores(graded):
    check, slots, rows, _ = graded
    for n, qid, src, right in slots:
        got = rows[f"forms{n}.ipynb"][qid]
        assert got == ("1" if right else "0"), (src, got)
