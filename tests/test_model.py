"""The Joint model: the seed's derived figures, the coupling, the hold, gear reflection, validation.

Reference figures are the seed lesson's printed values, compared at the
6-decimal rounding it shows (``fj.fmt``) or, for exact figures, with
``pytest.approx(abs=1e-12)``.
"""

import math
import re

import numpy as np
import pytest

import flexjoint as fj

SEED = fj.Joint(k=8.0)  # the lesson's default joint: Jm = 0.02, Jl = 0.08 kg m^2


# -- the seed's derived figures ---------------------------------------------------------
def test_seed_frequencies_and_period():
    assert fj.fmt(SEED.natural_frequency) == "22.360680"  # rad/s
    assert fj.fmt(SEED.natural_frequency_hz) == "3.558813"  # Hz
    assert fj.fmt(SEED.period, 3) == "0.281"  # "a period of about 0.281 s"
    # the three figures are one quantity in three units
    assert SEED.period == pytest.approx(1.0 / SEED.natural_frequency_hz, rel=1e-15, abs=0)


def test_seed_inertias():
    assert SEED.reduced_inertia == pytest.approx(0.016, abs=1e-15)  # kg m^2
    assert SEED.total_inertia == pytest.approx(0.10, abs=1e-15)
    # theta = alpha + 0.8 delta, q = alpha - 0.2 delta
    assert SEED.motor_share == pytest.approx(0.8, abs=1e-15)
    assert SEED.load_share == pytest.approx(0.2, abs=1e-15)


def test_seed_damping_ratio_and_critical_damping():
    j = fj.Joint(k=8.0, c=0.2)
    assert fj.fmt(j.damping_ratio) == "0.279508"
    assert fj.fmt(j.critical_damping) == "0.715542"  # N m s/rad
    assert j.regime == "underdamped"


@pytest.mark.parametrize("zeta, regime", [
    (0.0, "undamped"), (0.5, "underdamped"), (1.0, "critical"),
    (1.0 - 1e-10, "critical"), (1.0 + 1e-10, "critical"),
    (1.0 - 1e-6, "underdamped"), (1.0 + 1e-6, "overdamped"), (1e3, "overdamped"),
])
def test_regime_names(zeta, regime):
    c = zeta * SEED.critical_damping
    assert fj.Joint(k=8.0, c=c).regime == regime


def test_joint_is_immutable_and_replace_validates():
    j = fj.Joint(k=8.0, c=0.2)
    with pytest.raises(AttributeError):
        j.k = 9.0
    j2 = j.replace(k=16.0)
    assert (j2.k, j2.c, j2.Jm, j2.Jl) == (16.0, 0.2, 0.02, 0.08)
    assert j.k == 8.0
    with pytest.raises(ValueError, match=r"k \(N m/rad\)"):
        j.replace(k=-1.0)


# -- coupling torque, equations of motion -----------------------------------------------
def test_seed_coupling_example():
    # k = 8, c = 0.2, twist 0.05 rad, twist rate -1 rad/s: 0.4 - 0.2 = 0.2 N m
    spring, damper, total = fj.coupling_torque(fj.Joint(k=8.0, c=0.2), 0.05, -1.0)
    assert spring == pytest.approx(0.4, abs=1e-15)
    assert damper == pytest.approx(-0.2, abs=1e-15)
    assert total == pytest.approx(0.2, abs=1e-15)


def test_coupling_torque_broadcasts():
    twist = np.linspace(-0.1, 0.1, 12).reshape(3, 4)
    out = fj.coupling_torque(fj.Joint(k=8.0, c=0.2), twist, 2.0)
    assert out.total.shape == (3, 4)
    np.testing.assert_allclose(out.total, 8.0 * twist + 0.4, rtol=0, atol=1e-15)


def test_seed_initial_accelerations():
    # theta0 = 0.1 rad released: 0.8 N m in the spring gives -40 and 10 rad/s^2
    assert fj.initial_accelerations(SEED, theta0=0.1) == pytest.approx((-40.0, 10.0), abs=1e-12)


def test_rates_matches_the_equations_and_keeps_shape():
    j = fj.Joint(k=8.0, c=0.2, Jm=0.03, Jl=0.05)
    rng = np.random.default_rng(1)
    s = rng.normal(size=(4, 2, 3))
    d = fj.rates(j, s, u=0.3, load=-0.1)
    assert d.shape == (4, 2, 3)
    tau = j.k * (s[0] - s[1]) + j.c * (s[2] - s[3])
    np.testing.assert_allclose(d[2] * j.Jm, 0.3 - tau, rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(d[3] * j.Jl, tau + 0.1, rtol=1e-14, atol=1e-14)
    with pytest.raises(ValueError, match="state"):
        fj.rates(j, [0.0, 0.0, 0.0])


# -- the static hold (seed Exercise 1) ----------------------------------------------------
@pytest.mark.parametrize("k, twist, energy", [
    (8.0, "0.0625", 0.015625),
    (16.0, "0.03125", 0.0078125),
])
def test_seed_static_hold(k, twist, energy):
    hold = fj.static_hold(fj.Joint(k=k), 0.5)
    assert hold.u == pytest.approx(0.5, abs=1e-15)  # N m, the holding torque is the load
    assert fj.fmt(hold.twist, len(twist) - 2) == twist
    assert hold.spring_energy == pytest.approx(energy, abs=1e-15)


def test_seed_static_twist_in_degrees():
    # 0.0625 rad is "about 3.58 degrees"
    assert f"{math.degrees(fj.static_hold(SEED, 0.5).twist):.2f}" == "3.58"


def test_static_hold_is_an_equilibrium():
    j = fj.Joint(k=8.0, c=0.2)
    hold = fj.static_hold(j, 0.5)
    acc = fj.initial_accelerations(j, theta0=hold.twist, u=hold.u, load=0.5)
    assert acc == pytest.approx((0.0, 0.0), abs=1e-13)


# -- gear reflection -----------------------------------------------------------------------
def test_gear_reflection_round_trip_preserves_energy_and_power():
    N, J_rotor, tau_motor, phi, phi_dot = 50.0, 8e-6, 0.01, 3.0, 120.0
    Jm = fj.reflect_rotor_inertia(J_rotor, N)
    u = fj.reflect_motor_torque(tau_motor, N)
    theta = fj.reflected_angle(phi, N)
    assert Jm == pytest.approx(N * N * J_rotor, rel=1e-15, abs=0)
    assert fj.rotor_angle(theta, N) == pytest.approx(phi, rel=1e-15, abs=0)
    assert fj.motor_torque(u, N) == pytest.approx(tau_motor, rel=1e-15, abs=0)
    theta_dot = phi_dot / N
    assert 0.5 * Jm * theta_dot ** 2 == pytest.approx(0.5 * J_rotor * phi_dot ** 2, rel=1e-14, abs=0)
    assert u * theta_dot == pytest.approx(tau_motor * phi_dot, rel=1e-14, abs=0)


@pytest.mark.parametrize("func, args", [
    (fj.reflect_rotor_inertia, (1e-5, 0.0)),
    (fj.reflect_motor_torque, (0.1, -2.0)),
    (fj.reflected_angle, (1.0, float("nan"))),
    (fj.rotor_angle, (1.0, float("inf"))),
    (fj.motor_torque, (1.0, 0.0)),
])
def test_gear_ratio_must_be_positive(func, args):
    with pytest.raises(ValueError, match=r"\bN\b.*gear ratio"):
        func(*args)


def test_rotor_inertia_must_be_positive():
    with pytest.raises(ValueError, match=r"J_rotor \(kg m\^2\)"):
        fj.reflect_rotor_inertia(-1.0, 10.0)


# -- validation of the joint's parameters ------------------------------------------------
NAN, INF = float("nan"), float("inf")


@pytest.mark.parametrize("kwargs, name, unit", [
    ({"k": 0.0}, "k", "N m/rad"),
    ({"k": -1.0}, "k", "N m/rad"),
    ({"k": NAN}, "k", "N m/rad"),
    ({"k": INF}, "k", "N m/rad"),
    ({"k": 8.0, "c": -0.1}, "c", "N m s/rad"),
    ({"k": 8.0, "c": NAN}, "c", "N m s/rad"),
    ({"k": 8.0, "c": INF}, "c", "N m s/rad"),
    ({"k": 8.0, "Jm": 0.0}, "Jm", "kg m^2"),
    ({"k": 8.0, "Jm": -0.02}, "Jm", "kg m^2"),
    ({"k": 8.0, "Jm": NAN}, "Jm", "kg m^2"),
    ({"k": 8.0, "Jl": 0.0}, "Jl", "kg m^2"),
    ({"k": 8.0, "Jl": -INF}, "Jl", "kg m^2"),
])
def test_joint_rejects_bad_values_naming_parameter_and_unit(kwargs, name, unit):
    with pytest.raises(ValueError) as info:
        fj.Joint(**kwargs)
    message = str(info.value)
    assert message.startswith(f"{name} ({unit})"), message
    assert repr(kwargs[name]) in message  # the bad value is shown


@pytest.mark.parametrize("kwargs, name", [
    ({"k": "8"}, "k"), ({"k": True}, "k"), ({"k": None}, "k"), ({"k": [8.0]}, "k"),
    ({"k": 8.0, "c": "0.2"}, "c"), ({"k": 8.0, "c": False}, "c"),
    ({"k": 8.0, "Jm": "a"}, "Jm"), ({"k": 8.0, "Jl": 1j}, "Jl"),
])
def test_joint_rejects_non_numbers(kwargs, name):
    with pytest.raises(TypeError, match=rf"^{name} \("):
        fj.Joint(**kwargs)


def test_joint_accepts_numpy_scalars_as_floats():
    j = fj.Joint(k=np.float32(8.0), c=np.array(0.2), Jm=np.int64(1), Jl=0.08)
    assert all(type(v) is float for v in (j.k, j.c, j.Jm, j.Jl))


@pytest.mark.parametrize("bad, name", [
    ({"theta0": NAN}, "theta0 (rad)"), ({"q_dot0": INF}, "q_dot0 (rad/s)"),
    ({"u": NAN}, "u (N m)"), ({"load": INF}, "load (N m)"),
])
def test_initial_accelerations_validate(bad, name):
    with pytest.raises(ValueError, match=re.escape(name)):
        fj.initial_accelerations(SEED, **bad)


def test_static_hold_validates_load():
    with pytest.raises(ValueError, match=re.escape("load (N m)")):
        fj.static_hold(SEED, NAN)
    with pytest.raises(TypeError, match=re.escape("load (N m)")):
        fj.static_hold(SEED, "0.5")
