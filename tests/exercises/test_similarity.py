"""Similarity hints: the same file, identical answer-cell code, identical answers not all right.

The hints are computed from :class:`~flexjoint.grading.similarity.Print` objects
(the unit tests build them from real sheets and real verdicts, via
:func:`flexjoint.exercises.checks.evaluate`), and one small batch shows them in
the CSV's note column and the batch's closing lines.
"""

from __future__ import annotations

import csv
import time

import pytest

from test_identity import WORK, WORK_RESTYLED

from flexjoint.exercises.checks import evaluate
from flexjoint.exercises.questions import SHEETS, seed_for
from flexjoint.grading.similarity import (
    MIN_ANSWERS,
    MIN_TOKENS,
    Print,
    common_limit,
    fingerprint,
    flagged,
    mark,
    normal_code,
)

S2 = SHEETS["02_twist_under_load"]

def rows_for(prints):
    return {k: {"submission": k, "note": ""} for k in prints}


def verdicts(sheet, seed, values):
    """Real verdicts of `values` (question id -> value) for a variant."""
    p = sheet.params(seed)
    return {q.id: evaluate(q, p, values.get(q.id, ...)) for q in sheet.questions}


def right_values(sheet, seed):
    p = sheet.params(seed)
    return {q.id: q.expected(p) for q in sheet.questions if q.kind == "number"}


def test_code_is_compared_without_comments_spacing_or_blank_lines():
    assert normal_code(WORK)[0] == normal_code(WORK_RESTYLED)[0]
    assert normal_code(WORK)[1] >= MIN_TOKENS
    assert normal_code(WORK)[0] != normal_code(WORK.replace("0.5 * k", "k / 2"))[0]
    # a placeholder and a check cell are short: never a hint
    assert normal_code("hold_u = ...  # your answer, in N m")[1] < MIN_TOKENS
    # what does not tokenize is still compared (line by line)
    text, count = normal_code("%timeit x = 'unclosed\n y = 2  # two")
    assert "two" not in text and count > 0


def test_identical_answer_cell_code_is_a_hint_naming_the_cells():
    prints = {"a.ipynb": fingerprint(S2, "ada", "", [[2, "# Sheet 02, variant 1\ncheck = Checker()"],
                                                      [4, WORK], [5, "check('hold_u')"]]),
              "b.ipynb": fingerprint(S2, "bob", "", [[3, "x = 1"], [7, WORK_RESTYLED]]),
              "c.ipynb": fingerprint(S2, "cy", "", [[4, WORK.replace("0.5 * k", "k / 2")]])}
    rows = rows_for(prints)
    assert mark(rows, prints) == ["a.ipynb", "b.ipynb"]
    assert rows["a.ipynb"]["note"] == "similar to b.ipynb: identical code in cell 4"
    assert rows["b.ipynb"]["note"] == "similar to a.ipynb: identical code in cell 7"
    assert rows["c.ipynb"]["note"] == ""


def test_the_same_student_twice_and_the_sheets_own_cells_are_not_hints():
    # the same student's two files: the duplicate note says so already
    prints = {"a1.ipynb": fingerprint(S2, "ada", "f00", [[4, WORK]]),
              "a2.ipynb": fingerprint(S2, "ada", "f00", [[4, WORK]])}
    rows = rows_for(prints)
    assert mark(rows, prints) == [] and rows["a1.ipynb"]["note"] == ""
    # a cell more than common_limit students share is the lesson's or the sheet's code
    n = 30
    shared = {f"s{i}.ipynb": fingerprint(S2, f"s{i}", "", [[4, WORK]]) for i in range(n)}
    assert n > common_limit(n)
    rows = rows_for(shared)
    assert mark(rows, shared) == []


def test_an_identical_file_is_a_hint_and_another_hint_part_is_kept():
    prints = {"x.ipynb": fingerprint(S2, "x.ipynb", "abc", [[4, WORK]]),
              "y.ipynb": fingerprint(S2, "y.ipynb", "abc", [[4, WORK]])}
    rows = rows_for(prints)
    rows["x.ipynb"]["note"] = "duplicate: student x handed in 02 2 times (also z)"
    mark(rows, prints)
    assert rows["x.ipynb"]["note"] == ("duplicate: student x handed in 02 2 times (also z); "
                                       "similar to y.ipynb: identical file")
    mark(rows, prints)  # written again, not twice
    assert rows["x.ipynb"]["note"].count("similar to") == 1
    # the sheet handed in blank twice is the same file, but nothing of a student's is copied
    blank = {"x.ipynb": fingerprint(S2, "x.ipynb", "abc", [[4, "hold_u = ..."]]),
             "y.ipynb": fingerprint(S2, "y.ipynb", "abc", [[4, "hold_u = ..."]])}
    assert mark(rows_for(blank), blank) == []


def test_answers_identical_and_not_all_right_are_a_hint_right_ones_of_one_variant_are_not():
    right = right_values(S2, 0)
    wrong = {qid: v * 1.1 for qid, v in right.items()}
    assert len(right) >= MIN_ANSWERS
    prints = {"r1.ipynb": fingerprint(S2, "r1", "", [], verdicts(S2, 0, right)),
              "r2.ipynb": fingerprint(S2, "r2", "", [], verdicts(S2, 0, right)),
              "w1.ipynb": fingerprint(S2, "w1", "", [], verdicts(S2, 0, wrong)),
              "w2.ipynb": fingerprint(S2, "w2", "", [], verdicts(S2, 0, wrong))}
    rows = rows_for(prints)
    assert mark(rows, prints) == ["w1.ipynb", "w2.ipynb"]
    n = len(right)
    assert rows["w1.ipynb"]["note"] == (f"similar to w2.ipynb: the same answers to {n} number "
                                        "questions, not all right")


def test_another_variants_answers_handed_in_are_a_hint():
    ada, grace = seed_for("ada"), seed_for("grace")
    hers = right_values(S2, ada)
    prints = {"ada.ipynb": fingerprint(S2, "ada", "", [], verdicts(S2, ada, hers)),
              "grace.ipynb": fingerprint(S2, "grace", "", [], verdicts(S2, grace, hers))}
    assert not prints["ada.ipynb"].wrong and prints["grace.ipynb"].wrong
    rows = rows_for(prints)
    assert mark(rows, prints) == ["ada.ipynb", "grace.ipynb"]
    assert "similar to ada.ipynb: the same answers" in rows["grace.ipynb"]["note"]


def test_a_hint_a_batch_could_not_check_again_is_kept():
    """A row graded before (no answers now) keeps its answers hint; its code hint is redone."""
    prints = {"a.ipynb": fingerprint(S2, "a", "", [[4, WORK]]),
              "b.ipynb": fingerprint(S2, "b", "", [[4, WORK]])}
    rows = rows_for(prints)
    rows["a.ipynb"]["note"] = ("similar to old.ipynb: the same answers to 5 number questions, "
                               "not all right")
    mark(rows, prints)
    assert rows["a.ipynb"]["note"] == ("similar to b.ipynb: identical code in cell 4 / similar "
                                       "to old.ipynb: the same answers to 5 number questions, "
                                       "not all right")


def test_names_in_a_hint_cannot_break_the_note():
    """A ';' (the note's separator) and control characters in a name are escaped."""
    bad = "x;\x1b[31m; y.ipynb"
    prints = {bad: fingerprint(S2, bad, "d", [[4, WORK]]),
              "z.ipynb": fingerprint(S2, "z", "d", [[4, WORK]])}
    rows = rows_for(prints)
    mark(rows, prints)
    note = rows["z.ipynb"]["note"]
    assert "\x1b" not in note and ";" not in note.replace("\\;", "")
    mark(rows, prints)
    assert rows["z.ipynb"]["note"] == note


def test_ten_thousand_submissions_cost_a_pass_not_every_pair():
    """One file handed in by 10,000 students, each also with a cell of their own."""
    n = 10_000
    prints = {f"s{i:05d}.ipynb": Print(S2.id, f"s{i}", "same", {f"cell{i}": 4, "shared": 5})
              for i in range(n)}
    rows = rows_for(prints)
    start = time.perf_counter()
    assert len(mark(rows, prints)) == n
    took = time.perf_counter() - start
    assert took < 5, took  # 0.4 s here; every pair would be 5e7 of them
    assert rows["s00000.ipynb"]["note"].endswith(f"and {n - 1 - 3} more")
    lines = flagged(rows, list(rows))
    assert lines[0].startswith(f"{n} submissions look like another student's")
    assert len(lines) == 12 and "more" in lines[-1]


def test_close_answers_with_partial_credit_count_as_answers_not_all_right():
    s1 = SHEETS["01_coupling"]
    close = right_values(s1, 0)
    declared = [q.id for q in s1.questions if q.kind == "number" and q.partial]
    assert declared  # theta_ddot, q_ddot: half a point for a close answer
    close.update({qid: close[qid] * 1.01 for qid in declared})
    found = verdicts(s1, 0, close)
    assert {found[qid].state for qid in declared} == {"partial"}
    prints = {"a.ipynb": fingerprint(s1, "a", "", [], found),
              "b.ipynb": fingerprint(s1, "b", "", [], verdicts(s1, 0, close))}
    rows = rows_for(prints)
    assert mark(rows, prints) == ["a.ipynb", "b.ipynb"]
    n = sum(q.kind == "number" for q in s1.questions)
    assert rows["a.ipynb"]["note"] == (f"similar to b.ipynb: the same answers to {n} number "
                                       "questions, not all right")
