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

import re

import pytest

from flexjoint.exercises.checks import make_key
from flexjoint.exercises.questions import SHEETS, seed_for
from flexjoint.exercises.sheets import same_numbers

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


def test_the_200_roster_passes_the_check_build_exercises_makes():
    assert same_numbers([(s, seed_for(s)) for s in ROSTER]) is None


def test_build_exercises_refuses_two_students_with_the_same_numbers(fjx, tmp_path):
    roster = tmp_path / "roster.csv"
    roster.write_text(f"student,seed\nada,\nbob,{seed_for('ada')}\n")  # bob: ada's numbers
    r = fjx.flexjoint("build-exercises", "--roster", roster, "--out", tmp_path / "out")
    assert r.returncode == 2 and not (tmp_path / "out").exists()
    first = next(iter(SHEETS))
    line = r.stderr.strip().splitlines()[-1]
    assert (f"--roster: students ada and bob would get the same numbers on sheet {first} (the "
            "same answers); give ada another variant: seed ") in line
    seed = int(re.search(r"another variant: seed (\d+) in the roster's seed column$", line)[1])
    # the seed it proposes gives ada numbers of her own on every sheet
    assert same_numbers([("ada", seed), ("bob", seed_for("ada"))]) is None
    assert all(SHEETS[s].shown(seed) != SHEETS[s].shown(seed_for("ada")) for s in SHEETS)
    # a seed of the instructor's own for everyone (the standard numbers, say) is theirs to give
    assert same_numbers([("ada", 0), ("bob", 0)]) is None
