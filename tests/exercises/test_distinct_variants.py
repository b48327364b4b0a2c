"""Every student of a class of 200 has an answer key of their own, on every sheet.

A student's key is the tuple of the expected answers of their variant (what
:func:`flexjoint.exercises.checks.make_key` computes from the bank's own
``expected``: a number, an option, or a function's outputs on the grader's
inputs). Two students who share it can hand in the same answers and both be
right, so no two of a 200-name roster may share it on any sheet.

The roster's keys are compared by refining buckets: students are grouped by
their first answer, then only students still sharing a group have their next
answer computed, and so on -- exact, and far cheaper than every key in full.

``build-exercises --roster`` refuses a roster in which two students would get the
same numbers (which the draws above make rare), naming the student and a seed
for the roster's ``seed`` column that gives them numbers of their own.
"""

from __future__ import annotations

import pytest

from flexjoint.exercises.checks import make_key
from flexjoint.exercises.questions import SHEETS, seed_for

pytestmark = pytest.mark.slow

ROSTER = [f"s{i:04d}@uni.example" for i in range(200)]


def _hashable(x):
    if isinstance(x, (list, tuple)):
        return tuple(_hashable(v) for v in x)
    return x


def sharing(sheet, seeds):
    """Groups (of 2 or more indices into `seeds`) whose whole keys are identical."""
    params = {}
    groups = [list(range(len(seeds)))]
    for q in sheet.questions:
        nxt = []
        for group in groups:
            buckets = {}
            for i in group:
                if i not in params:
                    params[i] = sheet.params(seeds[i])
                buckets.setdefault(_hashable(make_key(q, params[i]).expected), []).append(i)
            nxt += [g for g in buckets.values() if len(g) > 1]
        groups = nxt
        if not groups:
            break
    return groups


@pytest.fixture(scope="module")
def roster_seeds():
    return [seed_for(s) for s in ROSTER]


@pytest.mark.parametrize("sid", list(SHEETS))
def test_no_two_students_of_200_share_a_whole_key(sid, roster_seeds):
    groups = sharing(SHEETS[sid], roster_seeds)
    shared = sorted(ROSTER[i] for g in groups for i in g)
    assert not shared, f"{len(shared)} of {len(ROSTER)} students share their whole key: {shared[:6]}"
