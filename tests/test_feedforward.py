"""Flat and rigid feedforward of a rest-to-rest move (flexjoint.core.feedforward), against independent references.

References, built here from the equations of motion (nothing of
flexjoint.core.feedforward but the plan's torque where a test says so): the path
polynomial solved from its ten boundary conditions; the flat inverse written
as polynomials in t (numpy.polynomial) and put back into both equations;
``scipy.linalg.expm`` of the 12-state system ``[theta, q, theta_dot, q_dot,
1, t, ..., t**7]`` (the joint driven by the torque's own generator) in the
original coordinates, continued after T by ``expm`` of the 4x4 state matrix;
``solve_ivp`` (DOP853, rtol 1e-12) restarted at T; the damped twist mode from
the eigenvalues of the state matrix.
"""

import math

import numpy as np
import pytest

import flexjoint as fj
from flexjoint.core import feedforward as ff

P = np.polynomial.polynomial
COURSE = fj.Joint(k=8.0, c=0.2)
D_MOVE = 0.5
TRUE_JOINTS = {"model": COURSE, "k-20%": COURSE.replace(k=6.4), "k+20%": COURSE.replace(k=9.6),
               "c*3": COURSE.replace(c=0.6), "undamped": COURSE.replace(c=0.0),
               "inertias": COURSE.replace(Jm=0.03, Jl=0.07)}


def path_coefficients():
    """The 9th-order s(tau): s(0) = 0, s(1) = 1, s' .. s'''' = 0 at both ends (a 10x10 solve)."""
    rows, rhs = [], []
    for end in (0.0, 1.0):
        for order in range(5):
            rows.append([math.perm(n, order) * end ** (n - order) if n >= order else 0.0
                         for n in range(10)])
            rhs.append(1.0 if (end == 1.0 and order == 0) else 0.0)
    return np.linalg.solve(np.array(rows), np.array(rhs))


def y_poly(D, T):
    """y(t) on [0, T] as a polynomial in t, lowest power first."""
    return path_coefficients() * D / T ** np.arange(10)


def torque_poly(joint, D, T, kind):
    y = y_poly(D, T)
    J = joint.Jm + joint.Jl
    u = J * P.polyder(y, 2)
    if kind == "flat":
        u = P.polyadd(u, P.polyadd(joint.c * J / joint.k * P.polyder(y, 3),
                                   joint.Jm * joint.Jl / joint.k * P.polyder(y, 4)))
    return u


def state_matrix(joint):
    k, c, Jm, Jl = joint.k, joint.c, joint.Jm, joint.Jl
    return np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-k / Jm, k / Jm, -c / Jm, c / Jm],
                     [k / Jl, -k / Jl, c / Jl, -c / Jl]], dtype=float)


def expm_response(true, u, T, t):
    """[theta, q, theta_dot, q_dot] at times t under the torque polynomial u (in t) on [0, T].

    In the scaled time tau = t/T, with the state [theta, q, T theta_dot, T q_dot, 1, tau, ...,
    tau**7] (the torque's coefficients in tau stay moderate; in t they span 1e0 to 1e6 and
    cost scipy's expm about 1e-9 of accuracy). Even so the monomial generator's alternating
    coefficients (the torque is their sum, 0 at tau = 1) limit this reference to about 1e-10
    of the state's size: the tolerances below are set by it. (A 40-digit mpmath evaluation of
    the same system, run once by hand, put flexjoint's response within 1e-13 of it and this
    reference within 1.2e-10.)
    """
    from scipy.linalg import expm

    u = np.concatenate([u, np.zeros(8 - len(u))]) * T ** np.arange(8)  # coefficients in tau
    S = state_matrix(true)
    A = np.zeros((12, 12))
    A[:2, 2:4] = np.eye(2)
    A[2:4, :2], A[2:4, 2:4] = S[2:, :2] * T * T, S[2:, 2:] * T
    A[2, 4:] = u * T * T / true.Jm  # the torque acts on the motor
    A[np.arange(5, 12), np.arange(4, 11)] = np.arange(1.0, 8.0)  # (tau^n)' = n tau^(n-1)
    z0 = np.zeros(12)
    z0[4] = 1.0
    end = (expm(A) @ z0)[:4]
    out = []
    for tau in np.asarray(t, dtype=float) / T:
        z = (expm(A * tau) @ z0)[:4] if tau <= 1 else expm(A[:4, :4] * (tau - 1)) @ end
        out.append(z * np.array([1.0, 1.0, 1.0 / T, 1.0 / T]))
    return np.array(out).T


def mode(true):
    """(sigma, omega_d) of the twist from the state matrix's eigenvalues."""
    eig = np.linalg.eigvals(state_matrix(true))
    pair = eig[np.argmax(eig.imag)]
    return -pair.real, pair.imag


def relative_errors(state, ref):
    scale = np.abs(ref).reshape(4, -1).max(axis=1)
    return np.abs(state - ref).reshape(4, -1).max(axis=1) / scale


def plan_of(kind, T, D=D_MOVE, model=COURSE):
    return (ff.flat_feedforward if kind == "flat" else ff.rigid_feedforward)(model, D, T)


# -- the path and the torque ----------------------------------------------------------------
def test_path_is_the_rest_to_rest_polynomial():
    np.testing.assert_allclose(ff.PATH, path_coefficients(), rtol=0, atol=1e-9)


@pytest.mark.parametrize("T", [0.3, 0.6, 2.0])
def test_path_and_its_derivatives(T):
    plan = ff.flat_feedforward(COURSE, -0.7, T)
    t = np.linspace(-0.2 * T, 1.2 * T, 141)
    y = y_poly(-0.7, T)
    inside = (t > 0) & (t < T)
    for order in range(5):
        got = plan.path(t, order)
        ref = np.where(inside, P.polyval(t, P.polyder(y, order)), 0.0)
        if order == 0:
            ref = np.where(t >= T, -0.7, ref)
        scale = np.abs(ref).max()
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * scale)
    assert plan.path(T) == -0.7 and plan.path(0.0) == 0.0
    for order in range(1, 5):  # exactly 0 at both ends; from inside, s^(n)(1 - e) ~ e^(5-n)
        eps = 1e-6
        lead = math.perm(5, order) * 126 * eps ** (5 - order) * 0.7 / T ** order
        assert abs(plan.path(T * (1 - eps), order)) == pytest.approx(lead, rel=1e-3)
        assert plan.path(0.0, order) == 0.0 and plan.path(T, order) == 0.0


@pytest.mark.parametrize("kind", ff.KINDS)
@pytest.mark.parametrize("T", [0.3, 0.6])
def test_torque_is_the_inverse_formula(kind, T):
    plan = plan_of(kind, T)
    t = np.linspace(-0.1, 1.3 * T, 301)
    ref = np.where((t > 0) & (t < T), P.polyval(t, torque_poly(COURSE, D_MOVE, T, kind)), 0.0)
    np.testing.assert_allclose(plan.torque(t), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    tau = np.linspace(0, 1, 11)
    np.testing.assert_allclose(P.polyval(tau, plan.coefficients), P.polyval(tau * T, torque_poly(
        COURSE, D_MOVE, T, kind)), rtol=0, atol=1e-11 * np.abs(ref).max())
    assert plan.torque(0.0) == 0.0 and plan.torque(T) == 0.0
    assert abs(plan.torque(T * (1 - 1e-9))) < 1e-6 * plan.peak_torque  # continuous at the end


def test_flat_output_inverts_both_equations():
    # y arbitrary polynomial: q = y + (c/k) y', theta = q + (Jl/k) y'' and u as in the module
    # docstring satisfy Jl q'' = tau_s and Jm theta'' = u - tau_s identically (load torque 0).
    j = fj.Joint(k=13.0, c=0.7, Jm=0.04, Jl=0.11)
    y = y_poly(0.9, 0.4)
    q = P.polyadd(y, j.c / j.k * P.polyder(y))
    theta = P.polyadd(q, j.Jl / j.k * P.polyder(y, 2))
    twist = P.polysub(theta, q)
    tau = P.polyadd(j.k * twist, j.c * P.polyder(twist))
    u = torque_poly(j, 0.9, 0.4, "flat")
    scale = np.abs(u).max()
    np.testing.assert_allclose(P.polysub(j.Jl * P.polyder(q, 2), tau), 0, atol=1e-12 * scale)
    np.testing.assert_allclose(P.polysub(j.Jm * P.polyder(theta, 2), P.polysub(u, tau)), 0,
                               atol=1e-12 * scale)
    # without its (c/k) y' term the load would not be right: the load equation fails
    twist_wrong = j.Jl / j.k * P.polyder(y, 2)  # theta - y with theta as above less (c/k) y'
    tau_wrong = P.polyadd(j.k * twist_wrong, j.c * P.polyder(twist_wrong))
    assert np.abs(P.polysub(j.Jl * P.polyder(y, 2), tau_wrong)).max() > 1e-3 * scale


@pytest.mark.parametrize("kind", ff.KINDS)
def test_planned_state(kind):
    plan = plan_of(kind, 0.4)
    t = np.linspace(0, 0.5, 51)
    y = y_poly(D_MOVE, 0.4)
    ys = [np.where(t < 0.4, P.polyval(t, P.polyder(y, n)), 0.0 if n else D_MOVE) for n in range(4)]
    j = COURSE
    if kind == "flat":
        q, qd = ys[0] + j.c / j.k * ys[1], ys[1] + j.c / j.k * ys[2]
        ref = [q + j.Jl / j.k * ys[2], q, qd + j.Jl / j.k * ys[3], qd]
    else:
        ref = [ys[0], ys[0], ys[1], ys[1]]
    np.testing.assert_allclose(plan.planned_state(t), ref, rtol=0, atol=1e-11)
    if kind == "flat":  # the plan's own joint follows its planned state exactly
        np.testing.assert_allclose(plan.response(t).state, plan.planned_state(t), rtol=0,
                                   atol=1e-13)


# -- the exact response -----------------------------------------------------------------------
@pytest.mark.parametrize("true", TRUE_JOINTS.values(), ids=TRUE_JOINTS.keys())
@pytest.mark.parametrize("kind", ff.KINDS)
@pytest.mark.parametrize("T", [0.3, 0.6])
def test_response_matches_expm_of_the_driven_system(T, kind, true):
    plan = plan_of(kind, T)
    t = np.linspace(0.0, 3 * T, 46)
    ref = expm_response(true, torque_poly(COURSE, D_MOVE, T, kind), T, t)
    r = plan.response(t, true)
    assert relative_errors(r.state, ref).max() < 1e-9
    for got, want in ((r.twist, ref[0] - ref[1]), (r.twist_rate, ref[2] - ref[3])):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * np.abs(ref).max())


@pytest.mark.parametrize("T, kind, true, tol", [
    (0.3, "flat", "k+20%", 1e-9), (0.3, "rigid", "model", 1e-9), (0.3, "flat", "c*3", 1e-9),
    (0.02, "rigid", "model", 1e-9), (0.02, "flat", "k-20%", 1e-9), (20.0, "flat", "k+20%", 1e-9),
    (1e-3, "rigid", "k+20%", 1e-8)])
def test_response_matches_solve_ivp(T, kind, true, tol):
    # Short moves (T << the period) and a long one (T >> it). Shorter flat moves need torques
    # and speeds (1e8 rad/s at T = 1 ms) that solve_ivp's rtol 1e-12 no longer resolves: there
    # a 40-digit mpmath expm, run once by hand, agreed with flexjoint to 1e-12 and not with it.
    from scipy.integrate import solve_ivp

    j = TRUE_JOINTS[true]
    u = torque_poly(COURSE, D_MOVE, T, kind)
    A = state_matrix(j)
    t_end = T + 0.5
    t = np.linspace(0.0, t_end, 61)
    x, out = np.zeros(4), []
    for lo, hi, torque in ((0.0, T, u), (T, t_end, np.zeros(1))):  # restart where u' jumps
        sol = solve_ivp(lambda ti, s: A @ s + np.array([0, 0, P.polyval(ti, torque) / j.Jm, 0]),
                        (lo, hi), x, method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True)
        assert sol.success
        sel = t[(t >= lo) & (t < hi)] if lo == 0.0 else t[t >= lo]
        out.append(sol.sol(sel))
        x = sol.y[:, -1]
    ref = np.concatenate(out, axis=1)
    r = plan_of(kind, T).response(t, j)
    assert relative_errors(r.state, ref).max() < tol


def test_response_fields_and_shapes():
    plan = ff.flat_feedforward(COURSE, 0.5, 0.3)
    t = np.array([[0.0, 0.1], [0.3, 0.7]])
    r = plan.response(t, TRUE_JOINTS["k-20%"])
    assert r.state.shape == (4, 2, 2) and r.q.shape == (2, 2) and r.t.shape == (2, 2)
    np.testing.assert_allclose(r.twist, r.theta - r.q, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(r.u, plan.torque(t))
    np.testing.assert_array_equal(r.load_error, r.q - 0.5)
    assert np.all(r.state[:, 0, 0] == 0.0)
    one = r(0.1)
    assert np.ndim(one.q) == 0 and one.q == pytest.approx(r.q[0, 1], rel=1e-14)
    assert r.joint == TRUE_JOINTS["k-20%"] and r.plan is plan
    o, again = r.outcome, plan.outcome(TRUE_JOINTS["k-20%"])
    np.testing.assert_array_equal(o.end_state, again.end_state)
    assert o.residual_twist == again.residual_twist and o.load_error == again.load_error


# -- what a move leaves ---------------------------------------------------------------------
@pytest.mark.parametrize("T", [0.3, 0.6, 0.05, 3.0])
def test_flat_leaves_nothing_on_its_model_and_rigid_does(T):
    flat, rigid = plan_of("flat", T), plan_of("rigid", T)
    t = np.linspace(0, T, 201)
    peak_twist = np.abs(flat.response(t).twist).max()
    o = flat.outcome()
    assert o.residual_twist <= 1e-14 * peak_twist
    assert abs(o.load_error) <= 1e-14 * D_MOVE
    np.testing.assert_allclose(o.end_state, [D_MOVE, D_MOVE, 0, 0], rtol=0, atol=1e-13)
    after = flat.response(T + np.linspace(0, 5, 51))  # and stays at rest
    np.testing.assert_allclose(after.state, np.array([[D_MOVE], [D_MOVE], [0], [0]])
                               * np.ones(51), rtol=0, atol=1e-13)
    r = rigid.outcome()
    assert r.residual_twist > 1e-6 * peak_twist and r.residual_twist > 1e3 * o.residual_twist
    assert o.final_angle == pytest.approx(D_MOVE, rel=1e-15)
    assert r.final_angle == pytest.approx(D_MOVE, rel=1e-15)


@pytest.mark.parametrize("true", TRUE_JOINTS.values(), ids=TRUE_JOINTS.keys())
@pytest.mark.parametrize("kind", ff.KINDS)
@pytest.mark.parametrize("T", [0.3, 0.6])
def test_residual_twist_is_the_free_oscillation_amplitude(T, kind, true):
    ref = expm_response(true, torque_poly(COURSE, D_MOVE, T, kind), T, [T])[:, 0]
    sigma, wd = mode(true)
    x, v = ref[0] - ref[1], ref[2] - ref[3]
    R = math.hypot(x, (v + sigma * x) / wd)
    o = plan_of(kind, T).outcome(true)
    assert o.residual_twist == pytest.approx(R, rel=1e-8, abs=1e-9)
    assert o.residual_load == pytest.approx(R * true.Jm / (true.Jm + true.Jl), rel=1e-8,
                                            abs=1e-9)
    assert o.load_error == pytest.approx(ref[1] - D_MOVE, rel=1e-8, abs=1e-9)
    np.testing.assert_allclose(o.end_state, ref, rtol=0, atol=1e-9 * np.abs(ref).max())
    # after T the twist is R exp(-sigma s) cos(wd s - phi): inside its envelope, touching it
    s = np.linspace(0, 4 * 2 * math.pi / wd, 4001)
    twist = plan_of(kind, T).response(T + s, true).twist
    envelope = o.residual_twist * np.exp(-sigma * s)  # the module's R, its own response
    assert np.all(np.abs(twist) <= envelope * (1 + 1e-9) + 1e-15)
    assert np.max(np.abs(twist) / np.maximum(envelope, 1e-300)) > 0.999 or R < 1e-9


@pytest.mark.parametrize("ratio", [0.6, 0.8, 1.25, 1.5])
@pytest.mark.parametrize("T", [0.3, 0.6])
def test_flat_residual_is_the_stiffness_error_times_the_rigid_one(T, ratio):
    # With only k wrong (k' = ratio k), D'(s) = D(s) + (k' - k) J, so the flat torque
    # u_f = (s^2 D/k) y gives twist/y = Jl s^2 D/(k D') = (Jl/k) s^2 - ((k' - k)/k) Jl J s^2/D',
    # and the rigid one u_r = J s^2 y gives Jl J s^2/D': after T (y'' = 0) the flat twist is
    # -(k' - k)/k times the rigid twist, so R_flat = |k' - k|/k R_rigid.
    true = COURSE.replace(k=ratio * COURSE.k)
    flat = plan_of("flat", T).outcome(true).residual_twist
    rigid = plan_of("rigid", T).outcome(true).residual_twist
    assert flat == pytest.approx(abs(ratio - 1) * rigid, rel=1e-9)


def test_final_angle_with_other_inertias():
    true = TRUE_JOINTS["inertias"].replace(Jm=0.05)  # total inertia 0.12 instead of 0.1
    for kind in ff.KINDS:
        o = plan_of(kind, 0.4).outcome(true)
        assert o.final_angle == pytest.approx(D_MOVE * 0.1 / 0.12, rel=1e-14)
        after = plan_of(kind, 0.4).response([0.4, 1.0, 3.0], true)
        mean = (true.Jm * after.theta + true.Jl * after.q) / (true.Jm + true.Jl)
        np.testing.assert_allclose(mean, o.final_angle, rtol=1e-13)  # no drift: zero impulse


def test_overdamped_true_joint_has_no_residual_oscillation():
    true = COURSE.replace(c=2.0 * COURSE.critical_damping)
    o = plan_of("rigid", 0.3).outcome(true)
    assert math.isnan(o.residual_twist) and math.isnan(o.residual_load)
    assert math.isfinite(o.load_error)


@pytest.mark.parametrize("kind", ff.KINDS)
@pytest.mark.parametrize("T", [0.3, 0.6, 0.05])
def test_peak_torque_is_the_maximum(kind, T):
    plan = plan_of(kind, T)
    t = np.linspace(0, T, 200001)
    sampled = np.abs(P.polyval(t, torque_poly(COURSE, D_MOVE, T, kind))).max()
    assert sampled <= plan.peak_torque * (1 + 1e-12)
    assert plan.peak_torque <= sampled * (1 + 1e-8)
    assert plan.outcome().peak_torque == plan.peak_torque


def test_zero_distance_moves_nothing():
    plan = ff.flat_feedforward(COURSE, 0.0, 0.5)
    r = plan.response([0.0, 0.2, 0.9], COURSE.replace(k=5.0))
    assert not np.any(r.state) and plan.peak_torque == 0.0 and r.outcome.residual_twist == 0.0


WORKED = [(T, kind, name) for T in (0.3, 0.6) for kind in ff.KINDS
          for name in ("model", "k-20%", "k+20%")]


@pytest.mark.parametrize("T, kind, name", WORKED)
def test_worked_cases_against_the_reference(T, kind, name):
    true = TRUE_JOINTS[name]
    ref = expm_response(true, torque_poly(COURSE, D_MOVE, T, kind), T, [T])[:, 0]
    sigma, wd = mode(true)
    x, v = ref[0] - ref[1], ref[2] - ref[3]
    o = plan_of(kind, T).outcome(true)
    assert o.residual_twist == pytest.approx(math.hypot(x, (v + sigma * x) / wd), rel=1e-8,
                                             abs=1e-9)
    assert o.load_error == pytest.approx(ref[1] - D_MOVE, rel=1e-8, abs=1e-9)
    if kind == "flat" and name == "model":
        assert o.residual_twist < 1e-15 and abs(o.load_error) < 1e-15
    else:
        assert o.residual_twist > 1e-3


# -- bad input -------------------------------------------------------------------------------
@pytest.mark.parametrize("call, error, words", [
    (lambda: ff.flat_feedforward(COURSE, 0.5, 0.0), ValueError, "duration (s)"),
    (lambda: ff.flat_feedforward(COURSE, 0.5, -1.0), ValueError, "duration (s)"),
    (lambda: ff.flat_feedforward(COURSE, 0.5, "1"), TypeError, "duration (s)"),
    (lambda: ff.flat_feedforward(COURSE, math.nan, 1.0), ValueError, "distance (rad)"),
    (lambda: ff.rigid_feedforward(COURSE, None, 1.0), TypeError, "distance (rad)"),
    (lambda: ff.flat_feedforward(COURSE, 1.0, 1e-80), ValueError, "duration (s)"),
    (lambda: ff.flat_feedforward(0.5, 1.0, 1.0), TypeError, "joint"),
    (lambda: ff.flat_feedforward(COURSE, 0.5, 1.0).response(-0.1), ValueError, "t (s)"),
    (lambda: ff.flat_feedforward(COURSE, 0.5, 1.0).response(0.1, "true"), TypeError, "joint"),
    (lambda: ff.flat_feedforward(COURSE, 0.5, 1.0).torque([0.1, math.inf]), ValueError, "t (s)"),
    (lambda: ff.flat_feedforward(COURSE, 0.5, 1.0).path(0.1, 5), ValueError, "order"),
    (lambda: ff.flat_feedforward(COURSE, 0.5, 1.0).path(0.1, True), ValueError, "order"),
])
def test_bad_input_is_named(call, error, words):
    with pytest.raises(error) as info:
        call()
    assert words in str(info.value)


# -- the two ways of solving the twist --------------------------------------------------------
@pytest.mark.parametrize("T, k", [(0.2, 4.0), (0.19, 4.0), (0.1, 16.0), (0.3, 32.0), (1.0, 4.0)])
@pytest.mark.parametrize("kind", ff.KINDS)
def test_series_solution_matches_solve_ivp_near_where_it_takes_over(T, k, kind):
    # lesson 12's panel reaches T = 0.2 s at k = 4 N m/rad, T min(omega_n, k/c) = 3.16 (series);
    # T = 0.19 s there is 3.004, and (0.1, 16) is 3.16: the series' worst cases in and near it
    from scipy.integrate import solve_ivp

    true = COURSE.replace(k=k)
    plan = plan_of(kind, T, model=COURSE.replace(k=0.8 * k))
    assert ff._Motion(plan, true).series
    u = torque_poly(plan.joint, D_MOVE, T, kind)
    A = state_matrix(true)
    t = np.linspace(0.0, T + 0.5, 61)
    x, out = np.zeros(4), []
    for lo, hi, torque in ((0.0, T, u), (T, T + 0.5, np.zeros(1))):
        sol = solve_ivp(lambda ti, s: A @ s + np.array([0, 0, P.polyval(ti, torque) / true.Jm, 0]),
                        (lo, hi), x, method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True)
        sel = t[(t >= lo) & (t < hi)] if lo == 0.0 else t[t >= lo]
        out.append(sol.sol(sel))
        x = sol.y[:, -1]
    ref = np.concatenate(out, axis=1)
    r = plan.response(t, true)
    assert relative_errors(r.state, ref).max() < 1e-9
    np.testing.assert_allclose(r.twist, ref[0] - ref[1], rtol=0,
                               atol=1e-9 * np.abs(ref[0] - ref[1]).max())


@pytest.mark.parametrize("T, k", [(0.2, 4.0), (0.3, 8.0), (0.6, 16.0), (1.0, 9.6)])
@pytest.mark.parametrize("kind", ff.KINDS)
def test_the_series_and_the_generator_agree(T, k, kind, monkeypatch):
    plan, true = plan_of(kind, T), COURSE.replace(k=k)
    t = np.linspace(0.0, 2 * T, 201)
    series = plan.response(t, true)
    monkeypatch.setattr(ff, "SERIES_FROM", math.inf)
    generator = plan.response(t, true)
    assert ff._Motion(plan, true).series is False
    for field in ("theta", "q", "twist", "twist_rate"):
        a, b = getattr(series, field), getattr(generator, field)
        np.testing.assert_allclose(a, b, rtol=0, atol=5e-12 * np.abs(b).max())


def test_public_names():
    assert fj.flat_feedforward is ff.flat_feedforward and fj.Feedforward is ff.Feedforward
    assert {"flat_feedforward", "rigid_feedforward", "Feedforward", "MoveResponse",
            "MoveOutcome"} <= set(fj.__all__)
