"""The seed lesson's printed figures, from the browser twin alone.

The reference values are the strings the seed lesson prints (``tests/seed_figures.py``, typed
in from the lesson, nothing computed): the free release (k = 8 N m/rad, theta0 = 0.1 rad, at
rest) read at 0.10 s gives twist -0.061727 rad and transmitted torque -0.493818 N m, and so on
for every figure listed, for the default readouts and each preset. They are checked twice in
JavaScript, each number shown by JavaScript's fmt: through presets.js (solve at the preset's
time) and through lab.js (a lab frame with the preset's settings).
"""

from __future__ import annotations

import pytest

import flexjoint as fj
from jsrun import run_js
from seed_figures import DEFAULT_READOUTS, PRESET_READOUTS

FIGURES = {"free": DEFAULT_READOUTS, **PRESET_READOUTS}


@pytest.fixture(scope="module")
def answers():
    cases = [{"op": "presets"}]
    for name, p in fj.PRESETS.items():
        cases.append({"op": "presetReadouts", "name": name})
        cases.append({"op": "lab", "values": {"k": p.k, "c": p.c, "twist": p.twist, "u": p.u,
                                              "load": p.load, "time": p.time}})
    cases.append({"op": "fmtReadouts", "joint": {"k": 8.0}, "t": 0.1, "inputs": {"theta0": 0.1}})
    results, _ = run_js(cases)
    assert all("ok" in r for r in results), results
    return results


def test_free_release_twist_and_torque(answers):
    """k = 8, theta0 = 0.1 free release at 0.1 s: twist -0.061727 rad, torque -0.493818 N m."""
    shown = answers[-1]["ok"]
    assert shown["twist"] == "-0.061727"
    assert shown["transmitted_torque"] == "-0.493818"


def test_presets_are_pythons(answers):
    js = answers[0]["ok"]
    assert [p["name"] for p in js] == list(fj.PRESETS)
    for p in js:
        py = fj.PRESETS[p["name"]]
        assert p == {"name": py.name, "title": py.title, "k": py.k, "c": py.c, "twist": py.twist,
                     "u": py.u, "load": py.load, "time": py.time}


@pytest.mark.parametrize("name", list(fj.PRESETS))
def test_seed_figures(answers, name):
    i = 1 + 2 * list(fj.PRESETS).index(name)
    by_preset, by_lab = answers[i]["ok"], answers[i + 1]["ok"]["shown"]  # JavaScript's fmt
    for key, printed in FIGURES[name].items():
        assert by_preset[key] == printed, (name, key, by_preset[key])
        assert by_lab[key] == printed, (name, key, by_lab[key])
