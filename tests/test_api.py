"""The frequency, identification, piecewise and shaping modules: doctests, exports, light import.

test_docstrings.py walks these modules for numpydoc sections; its doctest run
covers only its CORE list, so their examples run here.
"""

import doctest
import importlib

import pytest
from test_import_light import loaded_after

import flexjoint as fj

MODULES = ("flexjoint.core.frequency", "flexjoint.core.identify", "flexjoint.core.piecewise",
           "flexjoint.core.shaping", "flexjoint.core.model", "flexjoint.core.readouts")


@pytest.mark.parametrize("name", MODULES)
def test_doctests_pass(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
                             verbose=False, report=False)
    assert result.attempted > 0 and result.failed == 0, name


def test_front_functions_are_exported():
    for name in ("frequency_response", "FrequencyResponse", "identify_ringdown", "RingdownFit",
                 "solve_piecewise", "PiecewiseResponse", "shaper", "Shaper",
                 "residual_vibration", "shaper_sensitivity"):
        assert name in fj.__all__ and hasattr(fj, name), name


def test_the_new_modules_import_light():
    code = "\n".join(f"import {m}" for m in MODULES)
    assert loaded_after(code) == ["numpy"]


def test_frequency_and_piecewise_use_stays_light():
    # scipy is needed only to identify a ringdown (find_peaks, least_squares)
    code = ("import flexjoint as fj\nj = fj.Joint(k=8.0, c=0.2)\n"
            "fj.frequency_response(j, [0.0, 1.0, 10.0]).phase_deg('q')\n"
            "s = fj.shaper(j, 'zvd')\nfj.solve_piecewise(j, [0.0, 0.5], s.shape_step(1.0)).twist\n"
            "fj.shaper_sensitivity(j, 'zv', [0.9, 1.1])")
    assert loaded_after(code) == ["numpy"]
