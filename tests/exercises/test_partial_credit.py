"""Partial credit: a function question scores per checked call or per part, a close number its
declared points; the points reach the check line, the feedback, the CSV and the gradebook.

Every expected score comes from the question bank itself: its declaration
(:attr:`Question.partial`) and its own reference functions. A student's function is the
bank's reference on some of the checked calls and perturbed on the others.
"""

from __future__ import annotations

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from flexjoint.exercises import _encode
from flexjoint.exercises.answers import describe
from flexjoint.exercises.checks import NEAR, Checker, evaluate, make_key
from flexjoint.exercises.questions import PER_CALL, SHEETS, Part, Question

FUNCTIONS = [(s.id, q.id) for s in SHEETS.values() for q in s.questions if q.kind == "function"]
NUMBERS = [(s.id, q.id) for s in SHEETS.values() for q in s.questions if q.kind == "number"]


def _perturbed(out):
    """A wrong output of the same shape: every number scaled and shifted."""
    return (np.asarray(out, dtype=float) * 1.37 + 0.11).tolist()


def _student(q, params, right):
    """The bank's reference function on the calls in `right`, perturbed on the others."""
    ref, inputs = q.expected(params), q.call_inputs(params)

    def f(*args):
        i = next(i for i, a in enumerate(inputs) if list(a) == list(args))
        out = ref(*args)
        return out if i in right else _perturbed(out)

    return f


def _expected_points(q, n, right):
    """The points the declaration gives for being right on the calls in `right` (of `n`)."""
    if right == set(range(n)):
        return q.points
    if q.partial is None:
        return 0
    if q.partial == PER_CALL:
        return math.floor(q.points * len(right) * 100 / n) / 100  # rounded down to 0.01
    return sum(part.points for part in q.partial if set(part.calls) <= right)


def _distinct(s, q):
    """Parameters of a variant whose checked calls all differ (in the standard variant the
    student's own numbers may repeat a fixed call)."""
    return next(p for p in map(s.params, range(1, 100))
                if len({repr(a) for a in q.call_inputs(p)}) == len(q.call_inputs(p)))


def _subsets(n):
    """Which calls are right: all, none, all but one (each), only one (each), the first half."""
    out = [set(range(n)), set(), set(range(n // 2))]
    out += [set(range(n)) - {i} for i in range(n)] + [{i} for i in range(n)]
    return out


@pytest.mark.parametrize("sid, qid", FUNCTIONS)
def test_a_function_right_on_some_calls_earns_what_the_bank_declares(sid, qid):
    s = SHEETS[sid]
    q = s.question(qid)
    p = _distinct(s, q)
    inputs = q.call_inputs(p)
    n = len(inputs)
    for right in _subsets(n):
        v = evaluate(q, p, _student(q, p, right))
        want = _expected_points(q, n, right)
        assert v.points == pytest.approx(want, abs=1e-12), (qid, sorted(right), v)
        assert v.state == ("correct" if want == q.points else "partial" if want else "wrong")
        if v.state != "partial":
            continue
        first = min(set(range(n)) - right)
        args = ", ".join(describe(list(a)) if isinstance(a, (list, tuple)) else describe(a)
                         for a in inputs[first])
        assert f"{qid}({args})" in v.message  # the first wrong call is quoted
        if q.partial == PER_CALL:
            assert v.message.startswith(f"{len(right)} of {n} calls right; wrong: ")
        else:
            done = [part for part in q.partial if set(part.calls) <= right]
            assert v.message.startswith(f"{len(done)} of {len(q.partial)} parts right (")
            assert all(part.name in v.message for part in done)


def test_partial_credit_is_declared_for_every_function_question():
    """The bank's decision: a function is scored per call, or per part where the parts teach
    (coupling_torque: the spring alone and with the damper; rk4_step: undamped, damped;
    loop_polynomial: each encoder)."""
    parts = {qid for sid, qid in FUNCTIONS if isinstance(SHEETS[sid].question(qid).partial, tuple)}
    assert parts == {"coupling_torque", "rk4_step", "loop_polynomial"}
    assert all(SHEETS[sid].question(qid).partial is not None for sid, qid in FUNCTIONS)


def _thirds():
    return Question("thirds", 2, "function", "Return x.", lambda p: (lambda x: x),
                    signature="thirds(x)", inputs=lambda p: [(1.0,), (2.0,), (3.0,)],
                    partial=PER_CALL)


@pytest.mark.parametrize("right, points", [({0}, 0.66), ({0, 1}, 1.33), ({0, 1, 2}, 2)])
def test_per_call_points_are_rounded_down_to_a_hundredth(right, points):
    q = _thirds()
    v = evaluate(q, {}, lambda x: x if x - 1 in right else -x)
    assert v.points == points  # 2/3 and 4/3 of a point are never rounded up


def test_without_a_declaration_a_function_is_all_or_nothing():
    s = SHEETS["01_coupling"]
    q, p = s.question("coupling_torque"), s.params()
    plain = dataclasses.replace(q, partial=None)
    n = len(q.call_inputs(p))
    v = evaluate(plain, p, _student(plain, p, set(range(n - 1))))
    assert v.state == "wrong" and v.points == 0


@pytest.mark.parametrize("sid, qid", NUMBERS)
def test_a_close_number_earns_the_declared_points_and_only_then(sid, qid):
    s = SHEETS[sid]
    q, p = s.question(qid), s.params()
    expected = q.expected(p)
    if q.rtol <= 0 or expected == 0 or q.rtol >= NEAR / 2:
        pytest.skip("no close band outside this question's tolerance")
    # outside the tolerance, inside the close band (on the side no classic mistake lies)
    tried = [(x, evaluate(q, p, x)) for x in (expected * (1 + NEAR / 2), expected * (1 - NEAR / 2))]
    assert all(abs(x - expected) > q.atol + q.rtol * abs(expected) for x, _ in tried)
    close, v = next(((x, v) for x, v in tried if "close — give more digits" in v.message),
                    tried[0])
    if "close" not in v.message:  # both sides are a classic mistake: never partial credit
        assert all(v.points == 0 for _, v in tried)
        return
    if q.partial is None:
        assert v.state == "wrong" and v.points == 0
        return
    assert v.state == "partial" and v.points == q.partial
    assert f"a close answer earns {q.partial:g} of {q.points} point" in v.message
    far = evaluate(q, p, expected * (1 + 3 * NEAR))
    assert far.points == 0 and "close" not in far.message
    assert evaluate(dataclasses.replace(q, partial=None), p, close).points == 0


def test_close_credit_is_declared_for_a_few_number_questions():
    """The bank's decision: a close answer to a chain of steps (where an early rounding
    spoils the last digits) earns half a point; precision questions earn nothing."""
    declared = {qid for sid, qid in NUMBERS if SHEETS[sid].question(qid).partial}
    assert declared == {"theta_ddot", "q_ddot", "period", "accel_motor_work"}
    assert all(SHEETS[sid].question(qid).partial == 0.5 for sid, qid in NUMBERS
               if qid in declared)


def test_an_answer_rounded_to_two_figures_is_close_but_a_classic_mistake_is_not():
    s = SHEETS["03_modal"]
    q, p = s.question("period"), s.params()
    expected = q.expected(p)
    rounded = float(f"{expected:.2g}")
    assert abs(rounded - expected) > q.rtol * abs(expected)
    assert evaluate(q, p, rounded).points == q.partial
    mistake = q.hints[0].wrong(p)  # 1/ωn for the period
    v = evaluate(q, p, mistake)
    assert v.points == 0 and "2π/ωn" in v.message


@pytest.mark.parametrize("make, words", [
    (lambda: Question("x", 1, "number", "?", lambda p: 1.0, partial=1), "partial credit is for"),
    (lambda: Question("x", 1, "number", "?", lambda p: 1.0, partial=0.5, rtol=0.0),
     "partial credit is for"),
    (lambda: Question("x", 1, "choice", "?", lambda p: "a", choices=("a", "b"), partial=0.5),
     "partial credit is for"),
    (lambda: Question("x", 2, "function", "?", lambda p: abs, signature="x(a)",
                      inputs=lambda p: [(1.0,)], partial=(Part("one", (0,), 1),)),
     "add up to 2"),
    (lambda: Question("x", 2, "function", "?", lambda p: abs, signature="x(a)",
                      inputs=lambda p: [(1.0,)], partial="per call"), "partial must be"),
])
def test_a_partial_declaration_that_does_not_fit_is_refused(make, words):
    with pytest.raises(ValueError, match=words):
        make()


def test_parts_must_cover_every_call_once():
    q = Question("x", 2, "function", "?", lambda p: abs, signature="x(a)",
                 inputs=lambda p: [(1.0,), (2.0,), (3.0,)],
                 partial=(Part("one", (0,), 1), Part("two", (0, 1), 1)))
    with pytest.raises(ValueError, match="cover each of its 3 calls once"):
        make_key(q, {})


def test_the_check_line_says_the_partial_points_and_why(capsys):
    check = Checker("01_coupling")
    check("coupling_torque", lambda k, c, twist, twist_rate: k * twist)
    line = capsys.readouterr().out.strip()
    assert line.startswith("◐ coupling_torque: partly right, 1/2 points — 1 of 2 parts right "
                           "(the spring alone, c·δ̇ = 0); wrong: with the damper: "
                           "coupling_torque(8, 0.2, 0.05, -1) returned 0.4")
    assert "The damper term c·twist_rate is missing." in line
    check = Checker("03_modal")
    p = check.params
    check("period", 2 * math.pi / math.sqrt(p["k"] * (p["Jm"] + p["Jl"]) / (p["Jm"] * p["Jl"]))
          * (1 + NEAR / 2))
    assert capsys.readouterr().out.startswith("◐ period: partly right, 0.5/1 point — ")


def _result(sheet, answers, calls):
    """A worker's result as the grader's cells send it (encoded answers and call outputs)."""
    values = {q.id: _encode.encode(answers.get(q.id, ...)) for q in sheet.questions
              if q.kind != "function"}
    values.update({qid: {"t": "function", "name": qid} for qid in calls})
    return {"status": "ok", "values": values, "cell_errors": [], "deaths": [],
            "calls": {qid: [{"ok": _encode.encode(o)} for o in outs]
                      for qid, outs in calls.items()}}


def test_partial_points_reach_the_feedback_the_csv_and_the_gradebook(tmp_path):
    from flexjoint.grading import export, results
    from flexjoint.grading.escape import markdown_text as md
    from flexjoint.grading.feedback import write_feedback
    from flexjoint.grading.freeze import freeze
    from flexjoint.grading.scoring import grade_one
    from flexjoint.grading.submission import Submission

    s = SHEETS["03_modal"]
    p = s.params()
    q = s.question("modal_angles")
    inputs = q.call_inputs(p)
    ref = q.expected(p)
    outs = [ref(*a) if i > 1 else _perturbed(ref(*a)) for i, a in enumerate(inputs)]  # 2 wrong
    period = s.question("period")
    answers = {"period": period.expected(p) * (1 + NEAR / 2),
               "omega_n": s.question("omega_n").expected(p)}
    sub = Submission(Path("ada.ipynb"), sheet=s, seed=0, student="ada", sources=["x"])
    row, graded, result = grade_one(sub, _result(s, answers, {"modal_angles": outs}), freeze(), 60)
    n = len(inputs)
    want = math.floor(q.points * (n - 2) * 100 / n) / 100
    assert row["modal_angles"] == want and row["period"] == period.partial
    assert row["score"] == pytest.approx(want + period.partial + 1)
    write_feedback(sub, graded, result, tmp_path / "fb")
    text = next((tmp_path / "fb").glob("*.md")).read_text()
    assert f"| `modal_angles` | {want:g} / 2 |" in text
    assert md(f"partly right: {n - 2} of {n} calls right; wrong: modal_angles(") in text
    assert "(and 1 more wrong call)" in text
    assert f"| `period` | {period.partial:g} / 1 |" in text
    out = tmp_path / "grades.csv"
    results.write_rows(out, {row["submission"]: row}, results.columns({"x": row}))
    with open(out, newline="") as fh:
        back = next(csv.DictReader(fh))
    assert back["modal_angles"] == f"{want:g}" and float(back["score"]) == row["score"]
    assert results.read_rows(out)["ada.ipynb"]["score"] == back["score"]
    roster = tmp_path / "roster.csv"
    roster.write_text("student\nada\n")
    grades = export.read_grades(out)
    students = export.read_class(roster).students
    book = export.gradebook(grades, students, [s.id])
    table = export.gradebook_table(book, students, [s.id], "plain")
    assert table[1][1] == back["score"] and "." in table[1][1]  # Canvas takes 7.5
