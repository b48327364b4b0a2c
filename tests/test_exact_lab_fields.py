"""The lab's fields (transmitted torque, stored energy) come from the state's matrix product.

They must agree with the fields they used to be built from (spring plus
damper torque, kinetic plus spring energy) to rounding, and the stored
energy must equal the initial energy exactly at ``t = 0``, for any joint and
state (seeded random draws), not only the lesson's.
"""

import numpy as np
import pytest

import flexjoint as fj


def random_cases(n, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        j = fj.Joint(k=10 ** rng.uniform(-1, 3), c=rng.uniform(0.0, 2.0),
                     Jm=10 ** rng.uniform(-3, 0), Jl=10 ** rng.uniform(-3, 0))
        values = rng.normal(size=4) * 10 ** rng.uniform(-3, 3, 4)
        start = dict(zip(("theta0", "q0", "theta_dot0", "q_dot0"), values))
        yield j, start, {"u": float(rng.normal()), "load": float(rng.normal())}


def test_stored_energy_is_the_initial_energy_at_time_zero():
    for j, start, torques in random_cases(500):
        r = fj.solve(j, [0.0, 0.3], **start, **torques)
        assert r.stored_energy[0] == r.initial_energy
        assert fj.solve(j, 0.0, **start).stored_energy == r.initial_energy


@pytest.mark.parametrize("seed", range(3))
def test_lab_fields_agree_with_their_parts(seed):
    t = np.linspace(0.0, 2.0, 201)
    for j, start, torques in random_cases(20, seed):
        r = fj.solve(j, t, **start, **torques)
        torque = r.spring_torque + r.damper_torque
        scale = np.abs(r.spring_torque).max() + np.abs(r.damper_torque).max()
        np.testing.assert_allclose(r.transmitted_torque, torque, rtol=0, atol=1e-13 * scale)
        energy = r.kinetic_energy + r.spring_energy
        np.testing.assert_allclose(r.stored_energy, energy, rtol=0,
                                   atol=1e-13 * np.abs(energy).max())


@pytest.mark.parametrize("c, regime", [(0.0, "undamped"), (0.2, "underdamped"),
                                       (2 * np.sqrt(8.0 * 0.5 * 0.25 / 0.75), "critical"),
                                       (10.0, "overdamped")])
def test_a_common_rotation_has_exactly_no_twist(c, regime):
    # The coefficients come from one linear map of the inputs; the twist terms
    # must come from the twist inputs alone, so that equal angles and speeds
    # give exactly zero twist and torque (not rounding left from theta0 - q0).
    # Every regime's basis is used (c_crit = 2*sqrt(k*mu)).
    j = fj.Joint(k=8.0, c=c, Jm=0.5, Jl=0.25)
    assert j.regime == regime
    t = np.linspace(0.0, 3.0, 301)
    r = fj.solve(j, t, theta0=1e6 + 0.1, q0=1e6 + 0.1, theta_dot0=3.7, q_dot0=3.7)
    assert not r.twist.any() and not r.twist_rate.any() and not r.transmitted_torque.any()
    np.testing.assert_array_equal(r.theta, r.q)
    assert np.all(r.stored_energy == r.initial_energy)


@pytest.mark.parametrize("c", [0.0, 0.2, 10.0])
def test_a_start_at_the_relative_equilibrium_does_not_oscillate_at_all(c):
    # The twist's offset from equilibrium is an input of the linear map of its
    # own, so a start exactly there (as the "held" preset's) stays exactly there.
    j = fj.Joint(k=8.0, c=c)
    torques = {"u": 0.3, "load": 0.5}
    twist_eq = fj.solve(j, 0.0, **torques).relative_equilibrium_twist
    r = fj.solve(j, np.linspace(0.0, 3.0, 301), theta0=twist_eq, **torques)
    assert np.all(r.twist == twist_eq) and not r.twist_rate.any()
    np.testing.assert_allclose(r.theta - r.q, r.twist, rtol=0, atol=1e-15)
