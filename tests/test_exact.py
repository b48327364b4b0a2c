"""The exact solver against independent references, in every damping regime.

References: ``scipy.linalg.expm`` of the augmented 5x5 system (``conftest.py``),
``scipy.integrate.solve_ivp`` (DOP853), and the seed lesson's closed-form
statements about the free release.

Tolerances. Errors are measured per state field relative to that field's
largest magnitude over the time grid. ``expm`` itself rounds at about
``eps * ||A t||_1`` (scaling and squaring), which reaches 1e-9 for
``zeta = 1e3`` at 100 s, so the long-time comparison allows
``max(1e-10, 20 * eps * ||A t||_1)``; on the 2-second grid the bound is a
flat 1e-10 (observed errors there are below 5e-12).
"""

import itertools

import numpy as np
import pytest

import flexjoint as fj

EPS = np.finfo(float).eps
X0 = {"theta0": 0.1, "q0": -0.02, "theta_dot0": 1.5, "q_dot0": -0.7}
TORQUES = {"u": 0.3, "load": -0.2}
INERTIAS = [(0.02, 0.08), (0.03, 0.05), (0.5, 0.01)]
ZETAS = [0.0, 0.28, 0.999, 1 - 1e-9, 1.0, 1 + 1e-9, 1.001, 3.0, 50.0, 1e3]


def joint_at(zeta, Jm=0.02, Jl=0.08, k=8.0):
    """A joint with the given damping ratio."""
    j = fj.Joint(k=k, Jm=Jm, Jl=Jl)
    return j.replace(c=zeta * j.critical_damping)


def x0_list(kw):
    return [kw["theta0"], kw["q0"], kw["theta_dot0"], kw["q_dot0"]]


def relative_errors(state, ref):
    """Max error of each of the four fields divided by the field's largest |value|."""
    scale = np.abs(ref).reshape(4, -1).max(axis=1)
    return np.abs(state - ref).reshape(4, -1).max(axis=1) / np.maximum(scale, 1e-300)


# -- against expm ----------------------------------------------------------------------------
@pytest.mark.parametrize("Jm, Jl", INERTIAS)
@pytest.mark.parametrize("zeta", ZETAS)
def test_state_matches_expm_on_a_grid(expm_reference, zeta, Jm, Jl):
    j = joint_at(zeta, Jm, Jl)
    t = np.linspace(0.0, 2.0, 41)
    r = fj.solve(j, t, **X0, **TORQUES)
    ref = expm_reference(j, t, x0_list(X0), **TORQUES)
    assert relative_errors(r.state, ref).max() < 1e-10


@pytest.mark.parametrize("zeta", [1 - 1e-14, 1 - 1e-12, 1 + 1e-12, 1 + 1e-14, 1 + 1e-6])
def test_no_cancellation_next_to_critical(expm_reference, zeta):
    j = joint_at(zeta, 0.03, 0.05)
    t = np.linspace(0.0, 2.0, 41)
    r = fj.solve(j, t, **X0, **TORQUES)
    assert relative_errors(r.state, expm_reference(j, t, x0_list(X0), **TORQUES)).max() < 1e-10


@pytest.mark.parametrize("zeta", [0.0, 0.28, 1.0, 3.0, 1e3])
def test_long_times_match_expm(expm_reference, augmented, zeta):
    j = joint_at(zeta, 0.03, 0.05)
    t = np.linspace(0.0, 100.0, 26)
    r = fj.solve(j, t, **X0, **TORQUES)
    ref = expm_reference(j, t, x0_list(X0), **TORQUES)
    bound = max(1e-10, 20 * EPS * np.linalg.norm(augmented(j, **TORQUES) * t[-1], 1))
    assert relative_errors(r.state, ref).max() < bound


@pytest.mark.parametrize("zeta", [0.0, 0.28, 1.0, 3.0, 1e3])
def test_long_time_twist_with_bounded_mean_motion(expm_reference, zeta):
    # Zero momentum and balanced torques keep theta and q bounded, so the
    # reference twist theta - q does not lose digits to a growing mean angle.
    j = joint_at(zeta, 0.03, 0.05)
    kw = {"theta0": 0.1, "q0": -0.02, "theta_dot0": 1.5, "q_dot0": -0.9}  # 0.03*1.5 = 0.05*0.9
    t = np.linspace(0.0, 100.0, 51)
    r = fj.solve(j, t, **kw, u=0.3, load=0.3)
    ref = expm_reference(j, t, x0_list(kw), u=0.3, load=0.3)
    twist, rate = ref[0] - ref[1], ref[2] - ref[3]
    assert np.abs(r.twist - twist).max() < 2e-10 * np.abs(twist).max()
    assert np.abs(r.twist_rate - rate).max() < 2e-10 * np.abs(rate).max()


def test_derived_fields_follow_from_the_reference_state(expm_reference, augmented):
    j = joint_at(0.28, 0.03, 0.05)
    t = np.linspace(0.0, 1.0, 21)
    r = fj.solve(j, t, **X0, **TORQUES)
    th, q, thd, qd = expm_reference(j, t, x0_list(X0), **TORQUES)
    acc = augmented(j, **TORQUES)[2:4] @ np.vstack([th, q, thd, qd, np.ones_like(t)])
    J = j.Jm + j.Jl
    expected = {
        "twist": th - q, "twist_rate": thd - qd,
        "mean_angle": (j.Jm * th + j.Jl * q) / J, "mean_speed": (j.Jm * thd + j.Jl * qd) / J,
        "spring_torque": j.k * (th - q), "damper_torque": j.c * (thd - qd),
        "transmitted_torque": j.k * (th - q) + j.c * (thd - qd),
        "theta_ddot": acc[0], "q_ddot": acc[1],
        "kinetic_energy": 0.5 * (j.Jm * thd ** 2 + j.Jl * qd ** 2),
        "spring_energy": 0.5 * j.k * (th - q) ** 2,
        "stored_energy": 0.5 * (j.Jm * thd ** 2 + j.Jl * qd ** 2 + j.k * (th - q) ** 2),
        "motor_work": TORQUES["u"] * (th - X0["theta0"]),
        "load_work": TORQUES["load"] * (q - X0["q0"]),
    }
    for name, value in expected.items():
        np.testing.assert_allclose(getattr(r, name), value, rtol=0,
                                   atol=1e-11 * np.abs(value).max(), err_msg=name)
    assert r.initial_energy == pytest.approx(expected["stored_energy"][0], rel=1e-15, abs=0)
    J = j.Jm + j.Jl
    assert r.common_acceleration == pytest.approx((0.3 + 0.2) / J, rel=1e-15, abs=0)
    assert r.relative_equilibrium_twist == pytest.approx(
        (j.Jl * 0.3 - j.Jm * 0.2) / (J * j.k), rel=1e-15, abs=0)


def test_matches_solve_ivp_dop853():
    from scipy.integrate import solve_ivp

    j = joint_at(0.28, 0.03, 0.05)
    t = np.linspace(0.0, 1.0, 101)

    def f(_, s):
        return fj.rates(j, s, **TORQUES)

    sol = solve_ivp(f, (0.0, 1.0), x0_list(X0), method="DOP853", t_eval=t,
                    rtol=1e-13, atol=1e-15)
    assert sol.success
    r = fj.solve(j, t, **X0, **TORQUES)
    assert relative_errors(r.state, sol.y).max() < 1e-10


# -- continuity across critical damping --------------------------------------------------------
def test_continuous_across_critical_damping():
    t = np.linspace(0.0, 2.0, 201)
    fields = ("theta", "q", "theta_dot", "q_dot", "damper_loss_exact")
    runs = {z: fj.solve(joint_at(z, 0.03, 0.05), t, **X0, **TORQUES)
            for z in (1 - 1e-9, 1.0, 1 + 1e-9)}
    for name in fields:
        mid = getattr(runs[1.0], name)
        scale = np.abs(mid).max()
        for z in (1 - 1e-9, 1 + 1e-9):
            # the response moves by about dzeta * d(response)/dzeta ~ 1e-10 of its scale
            assert np.abs(getattr(runs[z], name) - mid).max() < 1e-9 * scale, (name, z)


# -- heavy damping and long times ---------------------------------------------------------------
ALL_FIELDS = ("theta", "q", "theta_dot", "q_dot", "twist", "twist_rate", "mean_angle",
              "mean_speed", "theta_ddot", "q_ddot", "spring_torque", "damper_torque",
              "transmitted_torque", "kinetic_energy", "spring_energy", "stored_energy",
              "motor_work", "load_work", "damper_loss", "damper_loss_exact",
              "energy_residual")


@pytest.mark.parametrize("zeta", [0.0, 1.0, 10.0, 1e3])
def test_no_overflow_or_nan_up_to_100_s(zeta):
    t = np.concatenate([np.linspace(0.0, 1e-3, 11), np.linspace(1.0, 100.0, 12)])
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        r = fj.solve(joint_at(zeta), t, **X0, **TORQUES)
        for name in ALL_FIELDS:
            assert np.isfinite(getattr(r, name)).all(), name


def test_heavy_damping_twist_creeps_to_equilibrium():
    # zeta = 1e3: the slow mode's rate is about omega_n / (2 zeta)
    j = joint_at(1e3)
    r = fj.solve(j, [0.0, 50.0, 100.0, 1e4], theta0=0.1)
    slow = j.natural_frequency / (2e3)
    assert np.all(np.diff(r.twist) < 0) and r.twist[-1] >= 0
    np.testing.assert_allclose(r.twist[1:3], 0.1 * np.exp(-slow * r.t[1:3]), rtol=1e-5)


# -- exactness at t = 0, shapes ------------------------------------------------------------------
@pytest.mark.parametrize("zeta", [0.0, 0.28, 1.0, 3.0, 1e3])
def test_exact_at_time_zero(zeta):
    r = fj.solve(joint_at(zeta, 0.03, 0.05), 0.0, **X0, **TORQUES)
    assert (r.theta, r.q, r.theta_dot, r.q_dot) == tuple(x0_list(X0))
    assert r.twist == X0["theta0"] - X0["q0"]
    assert r.twist_rate == X0["theta_dot0"] - X0["q_dot0"]
    assert r.motor_work == 0.0 and r.load_work == 0.0
    assert r.damper_loss == 0.0 and r.damper_loss_exact == 0.0
    assert r.stored_energy == r.initial_energy


def test_scalar_time_gives_0d_float_fields():
    r = fj.solve(fj.Joint(k=8.0, c=0.2), 0.1, theta0=0.1)
    for name in ALL_FIELDS:
        v = getattr(r, name)
        assert np.ndim(v) == 0, name
        assert isinstance(float(v), float)
    assert r.t.shape == ()
    assert r.state.shape == (4,)


@pytest.mark.parametrize("shape", [(), (0,), (7,), (3, 4), (2, 1, 3)])
def test_shapes_are_preserved(shape):
    t = np.linspace(0.0, 1.0, int(np.prod(shape))).reshape(shape)
    r = fj.solve(fj.Joint(k=8.0, c=0.2), t, **X0, **TORQUES)
    for name in ALL_FIELDS:
        assert np.shape(getattr(r, name)) == shape, name
    assert r.state.shape == (4,) + shape


def test_shaped_times_give_the_same_values_as_flat_ones():
    t = np.linspace(0.0, 1.0, 12)
    r = fj.solve(fj.Joint(k=8.0, c=0.2), t, **X0, **TORQUES)
    r2 = r(t.reshape(3, 4))
    for name in ("theta", "q_dot", "damper_loss", "damper_loss_exact"):
        np.testing.assert_array_equal(getattr(r2, name).ravel(), getattr(r, name))


def test_call_evaluates_the_same_experiment_at_other_times():
    r = fj.solve(fj.Joint(k=8.0, c=0.2), [0.0, 0.5], **X0, **TORQUES)
    r2 = r(0.1)
    direct = fj.solve(fj.Joint(k=8.0, c=0.2), 0.1, **X0, **TORQUES)
    assert r2.theta == direct.theta and r2.q_dot == direct.q_dot
    assert (r2.u, r2.load, r2.theta0, r2.joint) == (0.3, -0.2, 0.1, r.joint)
    assert "t.shape=()" in repr(r2)


def test_fields_are_lazy():
    r = fj.solve(fj.Joint(k=8.0, c=0.2), np.linspace(0.0, 1.0, 1001), theta0=0.1)
    r.twist
    computed = set(vars(r))
    for name in ("kinetic_energy", "damper_loss", "damper_loss_exact", "theta", "q_dot"):
        assert name not in computed


@pytest.mark.parametrize("t", [1e-8, 1e-6, 1e-4, 1e-2])
def test_displacements_keep_relative_accuracy_at_small_times(t):
    # From rest under a load, undamped: alpha = -(load/J) t**2/2 and
    # twist = twist_eq (1 - cos(omega_n t)) = 2 twist_eq sin(omega_n t/2)**2.
    j = fj.Joint(k=1.0, Jm=1.0, Jl=1.0)
    r = fj.solve(j, t, load=1.0)
    J, wn = j.Jm + j.Jl, j.natural_frequency
    twist = 2 * r.relative_equilibrium_twist * np.sin(0.5 * wn * t) ** 2
    alpha = -0.5 * t * t / J
    assert r.q == pytest.approx(alpha - j.Jm / J * twist, rel=1e-12, abs=0)
    # theta = -t**4/24 + ... is a cancellation of two t**2 terms: absolute rounding only
    assert abs(r.theta - (-t ** 4 / 24 + t ** 6 / 360)) <= 8 * EPS * t * t
    assert r.twist == pytest.approx(twist, rel=1e-12, abs=0)
    assert r.load_work == pytest.approx(1.0 * (alpha - j.Jm / J * twist), rel=1e-12, abs=0)


# -- the seed's free release ---------------------------------------------------------------------
def test_seed_free_release_mean_angle_and_cosine():
    j = fj.Joint(k=8.0)
    t = np.linspace(0.0, 1.0, 101)
    r = fj.solve(j, t, theta0=0.1)
    np.testing.assert_allclose(r.mean_angle, 0.02, rtol=0, atol=1e-16)  # alpha = 0.02 rad
    # delta(t) = delta0 cos(omega_n t), theta = alpha + 0.8 delta, q = alpha - 0.2 delta
    delta = 0.1 * np.cos(np.sqrt(8.0 / 0.016) * t)
    np.testing.assert_allclose(r.twist, delta, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.theta, 0.02 + 0.8 * delta, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.q, 0.02 - 0.2 * delta, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.stored_energy, 0.04, rtol=0, atol=1e-15)


def test_seed_half_period_angles():
    j = fj.Joint(k=8.0)
    r = fj.solve(j, j.period / 2, theta0=0.1)
    assert fj.fmt(r.twist) == "-0.100000"
    assert fj.fmt(r.theta) == "-0.060000"
    assert fj.fmt(r.q) == "0.040000"
    assert abs(r.theta_dot) < 1e-14 and abs(r.q_dot) < 1e-14  # both speeds back to zero


def test_seed_relative_equilibrium_and_common_acceleration():
    r = fj.solve(fj.Joint(k=8.0), 0.0, u=0.5)
    assert r.relative_equilibrium_twist == pytest.approx(0.05, abs=1e-15)
    assert r.common_acceleration == pytest.approx(5.0, abs=1e-14)


def test_damping_cannot_brake_common_rotation():
    # spinning together with no net torque: the shared speed continues
    r = fj.solve(fj.Joint(k=8.0, c=0.2), np.linspace(0.0, 5.0, 11), theta_dot0=2.0, q_dot0=2.0)
    np.testing.assert_allclose(r.theta_dot, 2.0, rtol=1e-15)
    np.testing.assert_allclose(r.q_dot, 2.0, rtol=1e-15)
    np.testing.assert_allclose(r.damper_loss_exact, 0.0, atol=0)


# -- validation ----------------------------------------------------------------------------------
NAN, INF = float("nan"), float("inf")
J8 = fj.Joint(k=8.0)


@pytest.mark.parametrize("t, message", [
    (-0.1, "t (s) must be 0 or greater"), ([0.1, -1e-9], "t (s) must be 0 or greater"),
    (NAN, "t (s) must be finite"), ([0.0, INF], "t (s) must be finite"),
])
def test_solve_rejects_bad_times(t, message):
    with pytest.raises(ValueError) as info:
        fj.solve(J8, t)
    assert str(info.value).startswith(message)


@pytest.mark.parametrize("t", ["abc", "0.1", [0.1, "x"], 1j, {"t": 0.1}, [None, 0.1], object(),
                               [[0.1], [0.1, 0.2]]])
def test_solve_rejects_non_numeric_times(t):
    with pytest.raises(TypeError, match=r"^t \(s\) must be a number or an array of numbers"):
        fj.solve(J8, t)


def test_solve_rejects_none_as_time_by_name():
    with pytest.raises(TypeError) as info:
        fj.solve(J8, None)
    assert str(info.value) == "t (s) must be a number or an array of numbers, got None"
    with pytest.raises(TypeError, match=r"^t \(s\) must be a number"):
        fj.solve(J8, 0.1)(None)


@pytest.mark.parametrize("name, unit", [
    ("theta0", "rad"), ("q0", "rad"), ("theta_dot0", "rad/s"), ("q_dot0", "rad/s"),
    ("u", "N m"), ("load", "N m"), ("quadrature_step", "s"),
])
@pytest.mark.parametrize("bad, error", [
    (NAN, ValueError), (INF, ValueError), (-INF, ValueError), ("0.1", TypeError),
    (True, TypeError), (None, TypeError),
])
def test_solve_rejects_bad_initial_values(name, unit, bad, error):
    with pytest.raises(error) as info:
        fj.solve(J8, 0.1, **{name: bad})
    assert str(info.value).startswith(f"{name} ({unit})")


@pytest.mark.parametrize("h", [0.0, -0.002])
def test_solve_rejects_non_positive_quadrature_step(h):
    with pytest.raises(ValueError, match=r"^quadrature_step \(s\) must be greater than 0"):
        fj.solve(J8, 0.1, quadrature_step=h)


def test_solve_rejects_a_non_joint():
    with pytest.raises(TypeError, match="joint must be a flexjoint.Joint"):
        fj.solve({"k": 8.0}, 0.1)


def test_a_bad_call_time_is_rejected_too():
    with pytest.raises(ValueError, match=r"^t \(s\)"):
        fj.solve(J8, 0.1)(-1.0)


# keep the grid honest: every regime appears in it
def test_grid_covers_every_regime():
    regimes = {joint_at(z, *m).regime for z, m in itertools.product(ZETAS, INERTIAS)}
    assert regimes == {"undamped", "underdamped", "critical", "overdamped"}


# -- properties (hypothesis) ---------------------------------------------------------------------
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st

finite = dict(allow_nan=False, allow_infinity=False)
experiments = st.fixed_dictionaries({
    "k": st.floats(0.5, 200.0, **finite),
    "zeta": st.one_of(st.floats(0.0, 5.0, **finite), st.sampled_from([1.0, 1e3]),
                      st.floats(5.0, 1e3, **finite)),
    "Jm": st.floats(0.005, 2.0, **finite),
    "Jl": st.floats(0.005, 2.0, **finite),
    "theta0": st.floats(-1.0, 1.0, **finite), "q0": st.floats(-1.0, 1.0, **finite),
    "theta_dot0": st.floats(-10.0, 10.0, **finite), "q_dot0": st.floats(-10.0, 10.0, **finite),
    "u": st.floats(-2.0, 2.0, **finite), "load": st.floats(-2.0, 2.0, **finite),
})
times = st.lists(st.floats(0.0, 10.0, **finite), min_size=1, max_size=8)


def run(ex, t):
    j = joint_at(ex["zeta"], ex["Jm"], ex["Jl"], ex["k"])
    kw = {k: ex[k] for k in ("theta0", "q0", "theta_dot0", "q_dot0", "u", "load")}
    return j, fj.solve(j, np.array(t), **kw)


# Rounding tolerances: the solver adds changes to the initial values, so its
# absolute error is a few ulps of the largest magnitude involved (initial or
# current values, and the twist-mode terms ``x0 = twist0 - twist_eq`` and
# ``twist_rate0 * t`` that are combined inside the change). Each scale below
# sums those magnitudes; the bound is 16 ulps of it for the kinematic
# identities and 1e-10 of it for the energy balance.
@settings(max_examples=150, deadline=None, derandomize=True, database=None)
@given(experiments, times)
def test_momentum_grows_by_net_torque_times_t(ex, t):
    j, r = run(ex, t)
    p = j.Jm * r.theta_dot + j.Jl * r.q_dot
    p0 = j.Jm * ex["theta_dot0"] + j.Jl * ex["q_dot0"]
    expected = p0 + (ex["u"] - ex["load"]) * r.t
    rate_scale = np.abs(r.twist_rate) + abs(ex["theta_dot0"] - ex["q_dot0"])
    scale = (j.Jm * (np.abs(r.theta_dot) + abs(ex["theta_dot0"]))
             + j.Jl * (np.abs(r.q_dot) + abs(ex["q_dot0"])) + np.abs(expected)
             + j.reduced_inertia * rate_scale)
    assert np.all(np.abs(p - expected) <= 16 * EPS * scale + 1e-300)


@settings(max_examples=150, deadline=None, derandomize=True, database=None)
@given(experiments, times)
def test_angles_split_into_mean_and_twist(ex, t):
    j, r = run(ex, t)
    J = j.Jm + j.Jl
    x0 = abs(ex["theta0"] - ex["q0"] - r.relative_equilibrium_twist)
    scale = (np.abs(r.theta) + np.abs(r.q) + np.abs(r.mean_angle) + np.abs(r.twist)
             + abs(ex["theta0"]) + abs(ex["q0"]) + x0
             + abs(ex["theta_dot0"] - ex["q_dot0"]) * r.t)
    bound = 16 * EPS * scale + 1e-300
    assert np.all(np.abs(r.theta - (r.mean_angle + j.Jl / J * r.twist)) <= bound)
    assert np.all(np.abs(r.q - (r.mean_angle - j.Jm / J * r.twist)) <= bound)
    assert np.all(np.abs(r.mean_angle - (j.Jm * r.theta + j.Jl * r.q) / J) <= bound)


@settings(max_examples=150, deadline=None, derandomize=True, database=None)
@given(experiments, times)
def test_energy_balance_with_exact_loss(ex, t):
    j, r = run(ex, t)
    loss = r.damper_loss_exact
    residual = r.energy_residual_with(loss)
    # The energies present, plus the scale at which the works and the spring
    # energy are rounded: |u| (|theta| + |theta0|), |load| (|q| + |q0|) and
    # k |twist| (|twist0| + |twist_eq|). Near t = 0 the energies themselves
    # vanish like t**2 while the angles keep their absolute rounding.
    twist_ref = abs(ex["theta0"] - ex["q0"]) + abs(r.relative_equilibrium_twist)
    scale = (r.initial_energy + r.stored_energy + np.abs(r.motor_work) + np.abs(r.load_work)
             + loss + abs(ex["u"]) * (np.abs(r.theta) + abs(ex["theta0"]))
             + abs(ex["load"]) * (np.abs(r.q) + abs(ex["q0"]))
             + j.k * (np.abs(r.twist) + twist_ref) * twist_ref)
    assert np.all(loss >= 0)
    assert np.all(np.abs(residual) <= 1e-10 * scale + 1e-300)


# -- Response.replace ----------------------------------------------------------------------
def test_replace_changes_only_what_it_names(expm_reference):
    j = joint_at(0.28)
    r = fj.solve(j, np.linspace(0.0, 1.0, 11), **X0, **TORQUES, quadrature_step=0.001)
    same = r.replace()
    np.testing.assert_array_equal(same.state, r.state)
    assert same.quadrature_step == 0.001
    # new times, load and joint; everything else is kept
    stiff = j.replace(k=20.0)
    t = np.array([0.05, 0.3])
    other = r.replace(t=t, load=0.4, joint=stiff)
    assert other.t.shape == (2,) and other.joint == stiff
    assert (other.theta0, other.q0, other.theta_dot0, other.q_dot0, other.u) == (
        X0["theta0"], X0["q0"], X0["theta_dot0"], X0["q_dot0"], TORQUES["u"])
    assert other.load == 0.4 and other.quadrature_step == 0.001
    ref = expm_reference(stiff, t, x0_list(X0), u=TORQUES["u"], load=0.4)
    assert relative_errors(other.state, ref).max() < 1e-10
    # a finer Simpson interval moves the Simpson loss towards the exact one
    at = r(1.0)
    finer = at.replace(quadrature_step=at.quadrature_step / 4)
    assert abs(finer.damper_loss - finer.damper_loss_exact) < abs(at.damper_loss
                                                                   - at.damper_loss_exact)


def test_replace_validates_like_solve():
    r = fj.solve(fj.Joint(k=8), 0.1, theta0=0.1)
    with pytest.raises(TypeError, match="unknown input.*theta_0"):
        r.replace(theta_0=0.2)
    with pytest.raises(ValueError, match=r"q0 \(rad\) must be finite"):
        r.replace(q0=float("nan"))
    with pytest.raises(ValueError, match=r"quadrature_step \(s\) must be greater than 0"):
        r.replace(quadrature_step=0.0)
