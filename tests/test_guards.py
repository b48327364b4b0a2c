"""Inputs that are finite but extreme, or of the wrong kind, get a named error.

Each case once produced a traceback from deep inside numpy, a NaN, or ran
the machine out of memory (found in a fresh-eyes review).
"""

import warnings

import numpy as np
import pytest

import flexjoint as fj

J = fj.Joint(k=8.0, c=0.2)


@pytest.mark.parametrize("kwargs, words", [
    ({"k": 8.0, "c": 1e300}, "too extreme"),
    ({"k": 8.0, "Jm": 1e-320}, "too extreme"),
    ({"k": 1e-320, "Jm": 1e300, "Jl": 1e300}, "too extreme"),
])
def test_joints_whose_rates_overflow_are_refused(kwargs, words):
    with pytest.raises(ValueError, match=words):
        fj.Joint(**kwargs)


@pytest.mark.parametrize("t, kwargs", [
    (1e300, {"u": 0.5}),
    (1.0, {"u": 1e308}),
    (1e200, {"theta_dot0": 1e200}),
])
def test_responses_that_would_overflow_are_refused(t, kwargs):
    with pytest.raises(ValueError, match=r"floating-point range by t = .* s: reduce"):
        fj.solve(J, t, **kwargs)


def test_range_check_does_not_reject_the_issue_extremes():
    heavy = fj.Joint(k=8.0).replace(c=1e3 * fj.Joint(k=8.0).critical_damping)
    r = fj.solve(heavy, np.linspace(0.0, 100.0, 11), theta0=0.1, theta_dot0=3.0, u=0.2)
    assert np.isfinite(r.state).all() and np.isfinite(r.damper_loss_exact).all()


def test_simpson_refuses_an_unbounded_evaluation_count():
    with pytest.raises(ValueError, match=r"quadrature_step \(s\) = 0.002 is too short"):
        fj.solve(J, 1e6, theta0=0.1).damper_loss


def test_exact_loss_refuses_an_unbounded_panel_count():
    with pytest.raises(ValueError, match=r"t \(s\) up to 1000000000.0 is too long"):
        fj.solve(J, 1e9, theta0=0.1).damper_loss_exact


def test_simulate_refuses_an_unbounded_step_count():
    with pytest.raises(ValueError, match=r"needs 100,000,000 RK4 steps"):
        fj.simulate(J, 1e4)


def test_simulate_warns_beyond_the_rk4_stability_limit():
    with pytest.warns(RuntimeWarning, match="stability limit"):
        fj.simulate(J, 1.0, h=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fj.simulate(J, 0.01, h=1e-3)  # well inside the limit: no warning


@pytest.mark.parametrize("call, words", [
    (lambda: fj.solve(J, True), r"t \(s\) must be a number"),
    (lambda: fj.solve(J, "0.1"), r"t \(s\) must be a number"),
    (lambda: fj.coupling_torque(J, "0.05", -1.0), r"twist \(rad\) must be a number"),
    (lambda: fj.coupling_torque(J, 0.05, [np.nan]), r"twist_rate \(rad/s\) must be finite"),
    (lambda: fj.rates(J, "abcd"), r"state \(rad and rad/s\) must be a number"),
    (lambda: fj.static_hold(None, 0.5), r"joint must be a flexjoint.Joint"),
    (lambda: fj.simulate(None, 0.1), r"joint must be a flexjoint.Joint"),
    (lambda: fj.initial_accelerations("k=8"), r"joint must be a flexjoint.Joint"),
    (lambda: fj.energy_ledger(None), r"response must be a flexjoint.Response"),
])
def test_wrong_kinds_name_the_parameter(call, words):
    with pytest.raises((TypeError, ValueError), match=words):
        call()


def test_readouts_never_show_negative_zero():
    values = fj.readouts(fj.preset("free").solve())
    assert all(not (isinstance(v, float) and v == 0.0 and np.signbit(v)) for v in values.values())
