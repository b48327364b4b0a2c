"""The energy ledger: exact damper loss against independent quadratures, Simpson's h**4.

References: ``scipy.integrate.quad`` of ``c * twist_rate**2`` with the twist
rate taken from ``scipy.linalg.expm`` of the augmented system, on geometric
breakpoints so the fast transient of a heavily damped joint is resolved; and
``scipy.integrate.solve_ivp`` (DOP853) with the loss as a fifth state.
"""

import numpy as np
import pytest

import flexjoint as fj
from flexjoint.core.quadrature import (
    exact_damper_loss,
    simpson_damper_loss,
    simpson_intervals,
)

X0 = {"theta0": 0.1, "q0": -0.02, "theta_dot0": 1.5, "q_dot0": -0.7}
TORQUES = {"u": 0.3, "load": -0.2}


def joint_at(zeta, Jm=0.03, Jl=0.05, k=8.0):
    j = fj.Joint(k=k, Jm=Jm, Jl=Jl)
    return j.replace(c=zeta * j.critical_damping)


def quad_loss(augmented, joint, t_end):
    """``integral_0^t c * twist_rate**2`` by adaptive quadrature of the expm twist rate."""
    from scipy.integrate import quad
    from scipy.linalg import expm

    A = augmented(joint, **TORQUES)
    z0 = np.array([X0["theta0"], X0["q0"], X0["theta_dot0"], X0["q_dot0"], 1.0])
    g = np.array([0.0, 0.0, 1.0, -1.0, 0.0])  # twist rate = g . z

    def power(s):
        return joint.c * (g @ (expm(A * s) @ z0)) ** 2

    edges = np.unique(np.concatenate([[0.0], t_end * np.logspace(-8, 0, 17)]))
    return sum(quad(power, a, b, epsabs=0.0, epsrel=1e-13, limit=200)[0]
               for a, b in zip(edges[:-1], edges[1:]))


@pytest.mark.parametrize("zeta", [0.05, 0.28, 1.0, 3.0, 50.0, 1e3])
def test_exact_loss_matches_quad_of_expm(augmented, zeta):
    j = joint_at(zeta)
    t = np.array([1e-3, 0.05, 0.3, 1.0, 2.0])
    r = fj.solve(j, t, **X0, **TORQUES)
    ref = np.array([quad_loss(augmented, j, ti) for ti in t])
    np.testing.assert_allclose(r.damper_loss_exact, ref, rtol=1e-10, atol=0)


def test_exact_loss_matches_solve_ivp_with_a_loss_state():
    from scipy.integrate import solve_ivp

    j = joint_at(0.28, 0.02, 0.08)
    t = np.linspace(0.0, 1.0, 51)

    def f(_, s):
        d = fj.rates(j, s[:4], **TORQUES)
        return np.append(d, j.c * (s[2] - s[3]) ** 2)

    y0 = [X0["theta0"], X0["q0"], X0["theta_dot0"], X0["q_dot0"], 0.0]
    sol = solve_ivp(f, (0.0, 1.0), y0, method="DOP853", t_eval=t, rtol=1e-13, atol=1e-16)
    assert sol.success
    r = fj.solve(j, t, **X0, **TORQUES)
    np.testing.assert_allclose(r.damper_loss_exact, sol.y[4], rtol=0,
                               atol=1e-10 * sol.y[4].max())


def test_exact_loss_is_not_the_balance():
    # With zero damping the loss is zero however the state moves.
    r = fj.solve(fj.Joint(k=8.0), np.linspace(0.0, 1.0, 11), **X0, **TORQUES)
    np.testing.assert_array_equal(r.damper_loss_exact, 0.0)
    np.testing.assert_array_equal(r.damper_loss, 0.0)
    np.testing.assert_allclose(r.energy_residual, 0.0, atol=1e-14)


def test_exact_loss_accepts_any_shape_and_order():
    j = joint_at(0.28)
    t = np.array([[0.7, 0.0], [0.2, 1.9]])
    r = fj.solve(j, t, **X0, **TORQUES)
    flat = r(np.sort(t.ravel())).damper_loss_exact
    assert r.damper_loss_exact.shape == (2, 2)
    np.testing.assert_allclose(np.sort(r.damper_loss_exact.ravel()), flat, rtol=1e-13, atol=0)
    assert np.all(np.diff(flat) > 0)  # loss only grows


# -- Simpson: the lab's ledger ------------------------------------------------------------------
def test_simpson_residual_falls_like_h_to_the_fourth():
    # t = 0.512 s gives 128, 256, 512 and 1024 intervals: exact halvings.
    j = fj.Joint(k=8.0, c=0.2)
    steps = [0.004, 0.002, 0.001, 0.0005]
    residual, error = [], []
    for h in steps:
        r = fj.solve(j, 0.512, theta0=0.1, theta_dot0=1.0, u=0.3, load=-0.1, quadrature_step=h)
        residual.append(float(r.energy_residual))
        error.append(float(r.damper_loss - r.damper_loss_exact))
    for series in (residual, error):
        orders = np.log2(np.abs(series[:-1]) / np.abs(series[1:]))
        assert np.all((orders > 3.7) & (orders < 4.3)), orders
    # the energy residual is exactly the Simpson error (up to rounding)
    np.testing.assert_allclose(residual, -np.array(error), rtol=1e-4)


def test_seed_ledger_residual_prints_as_zero():
    for name in fj.PRESETS:
        r = fj.preset(name).solve()
        assert fj.fmt(r.energy_residual) == "0.000000"
        assert abs(r.energy_residual) < 1e-8


@pytest.mark.parametrize("t, h, n", [
    (0.1, 0.002, 50), (0.101, 0.002, 52), (0.0, 0.002, 0), (1e-9, 0.002, 2),
    (0.512, 0.004, 128), (1.0, 0.003, 334),
])
def test_simpson_intervals_even_and_not_longer_than_h(t, h, n):
    got = int(simpson_intervals(t, h))
    assert got == n
    assert got % 2 == 0
    if got:
        assert t / got <= h * (1 + 1e-12)


def test_simpson_is_exact_for_cubic_power():
    # twist_rate(s) = s gives power s**2: Simpson integrates it exactly -> c t**3 / 3
    t = np.array([0.0, 0.3, 1.0])
    got = simpson_damper_loss(0.5, lambda s: s, t, h=0.1)
    np.testing.assert_allclose(got, 0.5 * t ** 3 / 3, rtol=1e-14, atol=0)


def test_exact_loss_of_an_exponential():
    # twist_rate = exp(-s): integral of c exp(-2 s) = c (1 - exp(-2 t)) / 2
    t = np.array([0.0, 0.01, 1.0, 30.0])
    got = exact_damper_loss(0.4, lambda s: np.exp(-s), t, rates=(1.0, 1.0))
    np.testing.assert_allclose(got, 0.2 * -np.expm1(-2.0 * t), rtol=1e-13, atol=0)


@pytest.mark.parametrize("func, args, message", [
    (simpson_damper_loss, (-0.1, np.cos, 1.0), "c (N m s/rad)"),
    (simpson_damper_loss, (0.1, np.cos, 1.0, 0.0), "quadrature_step (s)"),
    (simpson_damper_loss, (0.1, np.cos, -1.0), "t (s)"),
    (exact_damper_loss, (float("nan"), np.cos, 1.0, (1.0, 1.0)), "c (N m s/rad)"),
    (exact_damper_loss, (0.1, np.cos, float("inf"), (1.0, 1.0)), "t (s)"),
])
def test_quadratures_validate(func, args, message):
    with pytest.raises(ValueError) as info:
        func(*args)
    assert str(info.value).startswith(message)


def test_energy_ledger_is_the_lab_table():
    r = fj.preset("damped").solve()
    ledger = fj.energy_ledger(r)
    assert list(ledger) == ["kinetic_energy", "spring_energy", "stored_energy",
                            "initial_energy", "motor_work", "load_work", "damper_loss",
                            "damper_loss_exact", "energy_residual"]
    assert fj.fmt(ledger["stored_energy"]) == "0.009778"  # seed
    assert fj.fmt(ledger["damper_loss"]) == "0.030222"  # seed
    assert ledger["stored_energy"] + ledger["damper_loss_exact"] == pytest.approx(0.04, abs=1e-13)


# -- lesson 5's study: Simpson against the exact loss as the interval shrinks ---------
def test_damper_loss_study_converges_at_fourth_order(expm_reference):
    from scipy.integrate import quad

    from flexjoint.core.energy import QUADRATURE_INTERVALS, damper_loss_study
    from flexjoint.core.numeric import fitted_order

    damped = fj.preset("damped").solve()
    study = damper_loss_study(damped)
    np.testing.assert_allclose(study["step"], 0.1 / np.array(QUADRATURE_INTERVALS))
    # independent exact loss: scipy quad of c * twist_rate^2 from the expm reference
    joint = damped.joint

    def power(s):
        x = expm_reference(joint, np.array([s]), [0.1, 0, 0, 0])
        return joint.c * float(x[2, 0] - x[3, 0]) ** 2

    exact, _ = quad(power, 0.0, 0.1, epsabs=1e-15, epsrel=1e-12, limit=200)
    np.testing.assert_allclose(study["exact"], exact, rtol=1e-10)
    assert exact == pytest.approx(0.030222, abs=5e-7)                     # seed
    np.testing.assert_allclose(study["residual"], exact - study["simpson"], rtol=1e-6, atol=1e-15)
    assert study["ratio"][-1] == pytest.approx(16.0, abs=0.2)
    assert fitted_order(study["step"], study["residual"]) == pytest.approx(4.0, abs=0.05)


def test_damper_loss_study_rejects_bad_input():
    from flexjoint.core.energy import damper_loss_study

    with pytest.raises(ValueError, match="one time"):
        damper_loss_study(fj.preset("damped").solve([0.1, 0.2]))
    with pytest.raises(ValueError, match="even"):
        damper_loss_study(fj.preset("damped").solve(), intervals=(3, 6))
