"""RK4 (``fj.simulate``): the seed lesson's printed table, to every digit, and fourth order."""

import numpy as np
import pytest

import flexjoint as fj

#: The seed lesson's "Expected output", verbatim.
SEED_OUTPUT = """\
free: twist=-0.061727, torque=-0.493818, energy=0.040000
damped: twist=-0.016094, torque=-0.337821, energy=0.009778
balanced: twist=0.072559, torque=0.711138, energy=0.024474
held: twist=0.062500, torque=0.500000, energy=0.015625
accelerating at 1 s: twist=0.050070, torque=0.400781, energy=1.260028
Natural frequency: 3.558813 Hz
Static twist at 0.5 N m: 0.062500 rad"""

#: The seed program's cases: (label, k, c, initial twist, motor torque, load, duration).
SEED_CASES = [
    ("free", 8, 0, 0.1, 0, 0, 0.1),
    ("damped", 8, 0.2, 0.1, 0, 0, 0.1),
    ("balanced", 8, 0.2, 0, 0.5, 0.5, 0.1),
    ("held", 8, 0.2, 0.0625, 0.5, 0.5, 0.1),
    ("accelerating at 1 s", 8, 0.2, 0, 0.5, 0, 1.0),
]


def test_rk4_reproduces_the_seed_table():
    lines = []
    for label, k, c, twist, motor, load, duration in SEED_CASES:
        tr = fj.simulate(fj.Joint(k=k, c=c), duration, theta0=twist, u=motor, load=load)
        lines.append(f"{label}: twist={tr.twist[-1]:.6f}, "
                     f"torque={tr.transmitted_torque[-1]:.6f}, energy={tr.stored_energy[-1]:.6f}")
    lines.append(f"Natural frequency: {fj.Joint(k=8).natural_frequency_hz:.6f} Hz")
    lines.append(f"Static twist at 0.5 N m: {fj.static_hold(fj.Joint(k=8), 0.5).twist:.6f} rad")
    assert "\n".join(lines) == SEED_OUTPUT


def test_presets_are_the_seed_program_cases():
    labels = {"free": "free", "damped": "damped", "balanced": "balanced", "held": "held",
              "accelerate": "accelerating at 1 s"}
    cases = {c[0]: c[1:] for c in SEED_CASES}
    for name, p in fj.PRESETS.items():
        assert (p.k, p.c, p.twist, p.u, p.load, p.time) == cases[labels[name]]


def test_rk4_grid_and_shapes():
    tr = fj.simulate(fj.Joint(k=8, c=0.2), 0.1, theta0=0.1, h=1e-3)
    assert tr.t.shape == (101,) and tr.state.shape == (4, 101)
    assert tr.t[-1] == pytest.approx(0.1, abs=1e-15)
    np.testing.assert_array_equal(tr.state[:, 0], [0.1, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(tr.final, tr.state[:, -1])
    assert tr.h == 1e-3 and tr.u == 0.0 and tr.load == 0.0


@pytest.mark.parametrize("zeta", [0.0, 0.28, 1.0, 3.0])
def test_rk4_error_falls_sixteenfold_per_halving(zeta):
    # Largest error over the coarsest grid's times (shared by every finer grid).
    j = fj.Joint(k=8.0, Jm=0.03, Jl=0.05)
    j = j.replace(c=zeta * j.critical_damping)
    kw = {"theta0": 0.1, "q0": -0.02, "theta_dot0": 1.5, "q_dot0": -0.7, "u": 0.3, "load": -0.2}
    steps = (2e-3, 1e-3, 5e-4, 2.5e-4)
    exact = fj.solve(j, steps[0] * np.arange(201), **kw).state
    errors = []
    for i, h in enumerate(steps):
        tr = fj.simulate(j, 0.4, h=h, **kw)
        errors.append(np.abs(tr.state[:, ::2 ** i] - exact).max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all((ratios > 14) & (ratios < 18)), ratios


def test_rk4_agrees_with_the_exact_solution_along_the_way():
    j = fj.Joint(k=8.0, c=0.2)
    tr = fj.simulate(j, 1.0, theta0=0.1, theta_dot0=-0.5, u=0.5, load=0.1)
    exact = fj.solve(j, tr.t, theta0=0.1, theta_dot0=-0.5, u=0.5, load=0.1)
    np.testing.assert_allclose(tr.state, exact.state, rtol=0, atol=1e-9)


@pytest.mark.parametrize("kwargs, message", [
    ({"duration": -0.1}, "duration (s) must be 0 or greater"),
    ({"duration": float("nan")}, "duration (s) must be finite"),
    ({"duration": 0.10005}, "duration (s) must be a whole number of steps"),
    ({"duration": 0.1, "h": 0.0}, "h (s) must be greater than 0"),
    ({"duration": 0.1, "theta0": float("inf")}, "theta0 (rad) must be finite"),
    ({"duration": 0.1, "q_dot0": float("nan")}, "q_dot0 (rad/s) must be finite"),
    ({"duration": 0.1, "load": float("nan")}, "load (N m) must be finite"),
])
def test_simulate_validates(kwargs, message):
    with pytest.raises(ValueError) as info:
        fj.simulate(fj.Joint(k=8.0), **kwargs)
    assert str(info.value).startswith(message)


def test_simulate_rejects_non_numbers():
    with pytest.raises(TypeError, match=r"^u \(N m\)"):
        fj.simulate(fj.Joint(k=8.0), 0.1, u="0.5")


# -- lesson 6's study helpers -----------------------------------------------------------
MU = 0.02 * 0.08 / 0.10          # reduced inertia of the course joint, kg m^2


def test_rk4_study_converges_at_fourth_order():
    import math

    from flexjoint.core.numeric import RK4_STEP_COUNTS, fitted_order, rk4_study

    study = rk4_study(fj.Joint(k=8), 0.1, theta0=0.1)
    np.testing.assert_allclose(study["step"], 0.1 / np.array(RK4_STEP_COUNTS))
    wn = math.sqrt(8 / MU)
    exact_twist = 0.1 * math.cos(wn * 0.1)
    np.testing.assert_allclose(study["twist_error"], np.abs(study["twist"] - exact_twist),
                               rtol=1e-6, atol=1e-15)
    assert round(study["twist"][-1], 6) == -0.061727                     # seed
    assert study["ratio"][-1] == pytest.approx(16.0, abs=0.5)
    assert fitted_order(study["step"], study["twist_error"]) == pytest.approx(4.0, abs=0.1)


def test_fitted_order():
    from flexjoint.core.numeric import fitted_order

    h = np.array([0.1, 0.05, 0.025, 0.0125])
    assert fitted_order(h, 3 * h ** 4) == pytest.approx(4.0, abs=1e-12)
    assert fitted_order(h, 3 * h ** 2, points=2) == pytest.approx(2.0, abs=1e-12)
    with pytest.raises(ValueError, match="step"):
        fitted_order([0.1], [1.0])


def test_solve_ivp_state_matches_expm(expm_reference):
    from flexjoint.core.numeric import solve_ivp_state

    joint = fj.Joint(k=8, c=0.2)
    t = np.linspace(0, 1, 11)
    got = solve_ivp_state(joint, t, theta0=0.0, u=0.5)
    np.testing.assert_allclose(got, expm_reference(joint, t, [0, 0, 0, 0], u=0.5), atol=1e-10)
