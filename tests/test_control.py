"""PD position control with the motor or the load encoder (flexjoint.core.control, .stability,
.loop_response, .expm), against independent references.

References, all built here from the two equations of motion and the PD law
(nothing of flexjoint.core.control): the closed loop's state matrix assembled from
the mass, stiffness and damping matrices (``closed_loop``); its characteristic
polynomial by ``numpy.poly``; its poles by ``numpy.roots``; its step response
by ``scipy.signal.step`` and ``lsim`` (exact for a constant input), by
``scipy.linalg.expm`` of the augmented 5x5 matrix and by ``solve_ivp`` at
rtol 1e-12; its frequency response by ``scipy.signal.freqresp``; stability
by a Routh array built by hand; bandwidths by ``scipy.optimize.brentq`` on
the magnitude.
"""

import math
import warnings

import numpy as np
import pytest

import flexjoint as fj
from flexjoint.core import control, stability

COURSE = fj.Joint(k=8.0, c=0.2)  # Jm = 0.02, Jl = 0.08 kg m^2
JOINTS = [COURSE, fj.Joint(k=8.0), fj.Joint(k=20.0, c=0.05, Jm=0.05, Jl=0.03),
          fj.Joint(k=3.0, c=0.9, Jm=0.01, Jl=0.2), fj.Joint(k=500.0, c=2.0, Jm=0.3, Jl=0.7)]
IDS = ["course", "undamped", "light", "heavy", "stiff"]
DAMPED = [j for j in JOINTS if j.c > 0]


def gains(joint, wb, zeta=0.7):
    J = joint.Jm + joint.Jl
    return J * wb * wb, 2 * zeta * J * wb


def closed_loop(joint, wb, sensor, zeta=0.7):
    """``(A, b)`` of ``x' = A x + b r`` from M x'' + C x' + K x = e_m u and the PD law."""
    Kp, Kd = gains(joint, wb, zeta)
    M = np.diag([joint.Jm, joint.Jl])
    K = joint.k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    C = joint.c * np.array([[1.0, -1.0], [-1.0, 1.0]])
    em = np.array([1.0, 0.0])  # the torque acts on the motor
    cy = em if sensor == "motor" else np.array([0.0, 1.0])  # the encoder
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-Minv @ (K + Kp * np.outer(em, cy)), -Minv @ (C + Kd * np.outer(em, cy))]])
    b = np.concatenate([np.zeros(2), Minv @ em * Kp])
    return A, b


def poly_of_matrix(joint, wb, sensor, zeta=0.7):
    """Characteristic polynomial, highest first, as ``Jm Jl * poly(A)`` (from eigenvalues)."""
    A, _ = closed_loop(joint, wb, sensor, zeta)
    return joint.Jm * joint.Jl * np.poly(A)


def quartic(joint, wb, sensor, zeta=0.7):
    """``s^2 D + (Kd s + Kp) N_y`` by polynomial products (exact coefficients at any gain).

    Checked against :func:`poly_of_matrix` below; used for the sweeps, where
    ``np.poly`` of the eigenvalues loses the small coefficients at small gains.
    """
    Kp, Kd = gains(joint, wb, zeta)
    j, J = joint, joint.Jm + joint.Jl
    N = [j.Jl, j.c, j.k] if sensor == "motor" else [j.c, j.k]
    return np.polyadd(np.polymul([1.0, 0.0, 0.0], [j.Jm * j.Jl, j.c * J, j.k * J]),
                      np.polymul([Kd, Kp], N))


def routh_column(a):
    """First column of the Routh array of the polynomial `a` (highest power first)."""
    a = [float(v) for v in a]
    n = len(a)
    rows = [a[0::2], a[1::2] + [0.0] * (len(a[0::2]) - len(a[1::2]))]
    for _ in range(n - 2):
        up, lo = rows[-2], rows[-1]
        new = [(lo[0] * up[i + 1] - up[0] * lo[i + 1]) / lo[0] if lo[0] != 0 else -math.inf
               for i in range(len(up) - 1)] + [0.0]
        rows.append(new)
    return [r[0] for r in rows]


def routh_stable(a):
    return all(v > 0 for v in routh_column(a))


def relative_errors(state, ref):
    scale = np.abs(ref).reshape(4, -1).max(axis=1)
    return np.abs(state - ref).reshape(4, -1).max(axis=1) / scale


T_GRID = np.linspace(0.0, 3.0, 121)


# -- gains and the characteristic polynomial --------------------------------------------------
def test_gains_are_the_rigid_body_tuning():
    loop = fj.pd_loop(COURSE, 12.0, "load", zeta=0.5)
    assert (loop.Kp, loop.Kd) == pytest.approx(gains(COURSE, 12.0, 0.5), rel=1e-15, abs=0)
    assert control.pd_gains(COURSE, 12.0, 0.5) == (loop.Kp, loop.Kd)
    assert (loop.bandwidth, loop.sensor, loop.zeta) == (12.0, "load", 0.5)
    assert control.pd_loop(COURSE, 12.0).zeta == stability.DEFAULT_ZETA == 0.7


@pytest.mark.parametrize("sensor", stability.SENSORS)
@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_characteristic_polynomial_is_that_of_the_state_matrix(joint, sensor):
    for wb in (0.3, 7.0, 60.0):
        loop = control.pd_loop(joint, wb, sensor)
        ref = poly_of_matrix(joint, wb, sensor)
        np.testing.assert_allclose(quartic(joint, wb, sensor), ref, rtol=1e-11,
                                   atol=1e-13 * np.abs(ref).max())
        assert loop.characteristic.shape == (5,)
        np.testing.assert_allclose(loop.characteristic, ref, rtol=1e-11,
                                   atol=1e-13 * np.abs(ref).max())
        np.testing.assert_array_equal(
            control.characteristic_polynomial(joint, loop.Kp, loop.Kd, sensor),
            loop.characteristic)
        A, b = closed_loop(joint, wb, sensor)
        np.testing.assert_allclose(loop.state_matrix, A, rtol=1e-14, atol=1e-14 * abs(A).max())
        np.testing.assert_allclose(loop.input_matrix, b, rtol=1e-14, atol=0)


def test_characteristic_polynomial_symbols():
    # the module docstring's Delta = s^2 D + (Kd s + Kp) N_y, term by term, for the course joint
    j, Kp, Kd = COURSE, 10.0, 1.4
    D = [j.Jm * j.Jl, j.c * (j.Jm + j.Jl), j.k * (j.Jm + j.Jl)]
    for sensor, N in (("motor", [j.Jl, j.c, j.k]), ("load", [j.c, j.k])):
        ref = np.polyadd(np.polymul([1, 0, 0], D), np.polymul([Kd, Kp], N))
        np.testing.assert_allclose(control.characteristic_polynomial(j, Kp, Kd, sensor), ref,
                                   rtol=1e-15)


@pytest.mark.parametrize("sensor", stability.SENSORS)
@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_poles_are_the_roots_of_the_quartic(joint, sensor):
    for wb in (0.05, 2.0, 9.0, 40.0, 400.0):
        loop = control.pd_loop(joint, wb, sensor)
        roots = np.roots(quartic(joint, wb, sensor))
        assert loop.poles.shape == (4,) and loop.poles.dtype == complex
        scale = np.abs(roots).max()
        for r in roots:  # every root has a pole beside it, and vice versa
            assert np.abs(loop.poles - r).min() < 1e-9 * scale
        for p in loop.poles:
            assert np.abs(roots - p).min() < 1e-9 * scale


def test_poles_are_sorted_by_modulus_then_imaginary_part():
    for joint in JOINTS:
        for sensor in stability.SENSORS:
            p = control.pd_loop(joint, 9.0, sensor).poles
            key = list(zip(np.abs(p), p.imag, p.real))
            assert key == sorted(key)
            pairs = [(a, b) for a, b in zip(p[:-1], p[1:]) if a.imag != 0 and a == np.conj(b)]
            assert all(a.imag < 0 for a, _ in pairs)


# -- the exact step response ---------------------------------------------------------------------
def step_scipy(joint, wb, sensor, t, r=1.0):
    from scipy import signal

    A, b = closed_loop(joint, wb, sensor)
    sys = signal.StateSpace(A, (b * r)[:, None], np.eye(4), np.zeros((4, 1)))
    _, y = signal.step(sys, T=t)
    return y.T


def step_expm(joint, wb, sensor, t, r=1.0):
    from scipy.linalg import expm

    A, b = closed_loop(joint, wb, sensor)
    Z = np.zeros((5, 5))
    Z[:4, :4], Z[:4, 4] = A, b * r
    return np.array([(expm(Z * ti) @ np.eye(5)[4])[:4] for ti in t]).T


CASES = [(COURSE, 5.0, "load"), (COURSE, 30.0, "motor"), (JOINTS[1], 15.0, "motor"),
         (JOINTS[2], 1.0, "load"), (JOINTS[3], 50.0, "motor"), (JOINTS[4], 5.0, "load"),
         (COURSE, 9.5, "load")]  # the last one is unstable


@pytest.mark.parametrize("joint, wb, sensor", CASES)
def test_step_matches_scipy_signal_and_expm(joint, wb, sensor):
    r = control.pd_loop(joint, wb, sensor).step(T_GRID, r=0.7)
    ref = step_expm(joint, wb, sensor, T_GRID, 0.7)
    assert relative_errors(r.state, ref).max() < 1e-11
    assert relative_errors(r.state, step_scipy(joint, wb, sensor, T_GRID, 0.7)).max() < 1e-9


@pytest.mark.parametrize("joint, wb, sensor", CASES[:3])
def test_step_matches_solve_ivp(joint, wb, sensor):
    from scipy.integrate import solve_ivp

    A, b = closed_loop(joint, wb, sensor)
    sol = solve_ivp(lambda _, x: A @ x + b, (0.0, T_GRID[-1]), np.zeros(4), method="DOP853",
                    t_eval=T_GRID, rtol=1e-12, atol=1e-14)
    assert sol.success
    r = control.pd_loop(joint, wb, sensor).step(T_GRID)
    assert relative_errors(r.state, sol.y).max() < 1e-9


def test_step_fields_and_shapes():
    loop = control.pd_loop(COURSE, 8.0, "load")
    t = np.array([[0.0, 0.1], [0.5, 2.0]])
    r = loop.step(t, r=0.4)
    assert r.state.shape == (4, 2, 2) and r.q.shape == t.shape and r.t.shape == t.shape
    np.testing.assert_allclose(r.twist, r.theta - r.q, rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.twist_rate, r.theta_dot - r.q_dot, rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.u, loop.Kp * (0.4 - r.q) - loop.Kd * r.q_dot, rtol=1e-15)
    np.testing.assert_allclose(r.load_error, r.q - 0.4, rtol=0, atol=0)
    assert np.all(r.state[:, 0, 0] == 0.0) and r.u[0, 0] == loop.Kp * 0.4  # the torque step
    motor = control.pd_loop(COURSE, 8.0, "motor").step(0.3, r=0.4)
    assert motor.u == pytest.approx(motor.loop.Kp * (0.4 - motor.theta)
                                    - motor.loop.Kd * motor.theta_dot, rel=1e-14)
    scalar = loop.step(0.5, r=0.4)
    assert np.ndim(scalar.q) == 0 and isinstance(float(scalar.q), float)
    assert scalar.q == pytest.approx(r.q[1, 0], rel=1e-14)
    again = r(np.array([0.5]))
    assert again.r == 0.4 and again.q[0] == pytest.approx(scalar.q, rel=1e-14)
    # linear in r; a zero step stays at rest
    np.testing.assert_allclose(loop.step(t, r=-0.8).state, -2 * r.state, rtol=1e-12, atol=1e-16)
    assert not np.any(loop.step(t, r=0.0).state)


@pytest.mark.parametrize("sensor", stability.SENSORS)
def test_stable_loops_settle_at_the_reference(sensor):
    loop = control.pd_loop(COURSE, 6.0, sensor)
    end = loop.step([60.0, 1e4], r=0.3)
    np.testing.assert_allclose(end.state, [[0.3] * 2, [0.3] * 2, [0.0] * 2, [0.0] * 2],
                               rtol=0, atol=1e-12)


def test_small_times_keep_their_accuracy():
    # q starts as c Kp r t^3 / (6 Jm Jl) under the load loop (jerk from the damper)
    loop = control.pd_loop(COURSE, 5.0, "load")
    t = 1e-5
    j = COURSE
    leading = j.c * loop.Kp * t ** 3 / (6 * j.Jm * j.Jl)
    assert loop.step(t).q == pytest.approx(leading, rel=1e-3)
    assert loop.step(t).theta == pytest.approx(loop.Kp * t ** 2 / (2 * j.Jm), rel=1e-3)


# -- frequency response and bandwidth -------------------------------------------------------------
def freqresp(joint, wb, sensor, w):
    from scipy import signal

    A, b = closed_loop(joint, wb, sensor)
    Kp, Kd = gains(joint, wb)
    cy = np.array([1.0, 0, 0, 0]) if sensor == "motor" else np.array([0, 1.0, 0, 0])
    cyd = np.roll(cy, 2)
    C = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [1.0, -1.0, 0, 0], -Kp * cy - Kd * cyd])
    D = np.array([[0.0], [0.0], [0.0], [Kp]])
    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scipy's "badly conditioned" notes on the SISO split
        for i in range(4):
            _, H = signal.freqresp(signal.StateSpace(A, b[:, None], C[i:i + 1], D[i:i + 1]), w)
            rows.append(H)
    return np.array(rows)  # rows theta, q, twist, u; shape (4, n)


@pytest.mark.parametrize("joint, wb, sensor", CASES[:6])
def test_frequency_response_matches_scipy(joint, wb, sensor):
    w = np.concatenate([[0.0], np.logspace(-2, 3, 200)])
    fr = control.pd_loop(joint, wb, sensor).frequency_response(w)
    H = freqresp(joint, wb, sensor, w)
    for i, name in enumerate(control.OUTPUTS):
        got = getattr(fr, name)
        assert got.shape == w.shape
        scale = np.abs(H[i]).max()
        np.testing.assert_allclose(got, H[i], rtol=1e-9, atol=1e-11 * scale)
    assert fr.theta[0] == 1.0 and fr.q[0] == 1.0 and fr.twist[0] == 0.0
    np.testing.assert_allclose(fr.magnitude("q"), np.abs(H[1]), rtol=1e-9)
    np.testing.assert_allclose(fr.magnitude_db("theta"), 20 * np.log10(np.abs(H[0])),
                               rtol=0, atol=1e-8)


@pytest.mark.parametrize("joint, wb, sensor", CASES[:6])
def test_continuous_phase_is_the_unwrapped_angle(joint, wb, sensor):
    w = np.linspace(0.0, 400.0, 40001)  # dense enough for np.unwrap
    fr = control.pd_loop(joint, wb, sensor).frequency_response(w)
    for name in ("theta", "q"):
        ref = np.degrees(np.unwrap(np.angle(getattr(fr, name))))
        got = fr.phase_deg(name)
        if joint.c == 0 and name == "theta":  # undamped notch: a true 180 degree jump
            continue
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-7)
    for name in ("twist", "u"):  # they start as s^2: +180 degrees
        got = fr.phase_deg(name)
        assert got[1] == pytest.approx(180.0, abs=1.0)
        ref = np.degrees(np.unwrap(np.angle(getattr(fr, name)[1:])))
        np.testing.assert_allclose(got[1:] - got[1], ref - ref[0], rtol=0, atol=1e-7)


def first_crossing(joint, wb, sensor, row):
    """First frequency where |G| falls through 1/sqrt(2): dense scan, then brentq."""
    from scipy.optimize import brentq

    w = np.logspace(-3, 4, 70001)
    h = np.abs(freqresp(joint, wb, sensor, w)[row]) - 1 / math.sqrt(2)
    i = int(np.flatnonzero(h <= 0)[0])
    f = lambda x: abs(freqresp(joint, wb, sensor, np.array([x]))[row][0]) - 1 / math.sqrt(2)
    return brentq(f, w[i - 1], w[i], xtol=1e-15, rtol=1e-15)


@pytest.mark.parametrize("joint, wb, sensor", CASES[:6])
def test_bandwidth_is_the_first_minus_3_db_crossing(joint, wb, sensor):
    loop = control.pd_loop(joint, wb, sensor)
    assert loop.load_bandwidth == pytest.approx(first_crossing(joint, wb, sensor, 1), rel=1e-10)
    assert loop.bandwidth_of("theta") == pytest.approx(first_crossing(joint, wb, sensor, 0),
                                                       rel=1e-10)


def test_no_bandwidth_for_an_unstable_loop():
    loop = control.pd_loop(COURSE, 9.5, "load")
    assert not loop.stable
    assert math.isnan(loop.load_bandwidth) and math.isnan(loop.bandwidth_of("theta"))


# -- the lesson's claims: stability ---------------------------------------------------------------
SWEEP = np.logspace(-2, 4, 49)
MOTOR_JOINTS = JOINTS + [fj.Joint(k=1e4, c=0.0, Jm=2.0, Jl=0.01), fj.Joint(k=0.5, c=5.0),
                         fj.Joint(k=8.0, c=1e-4, Jm=0.5, Jl=0.5)]


@pytest.mark.parametrize("zeta", [0.05, 0.7, 3.0])
@pytest.mark.parametrize("joint", MOTOR_JOINTS)
def test_motor_loop_is_stable_at_every_bandwidth(joint, zeta):
    assert control.critical_bandwidth(joint, "motor", zeta) == math.inf
    for wb in SWEEP:
        a = quartic(joint, wb, "motor", zeta)
        assert routh_stable(a), (wb, routh_column(a))
        assert np.roots(a).real.max() < 0
        assert control.pd_loop(joint, wb, "motor", zeta).stable, wb


@pytest.mark.parametrize("zeta", [0.05, 0.7, 3.0])
@pytest.mark.parametrize("joint", [j for j in MOTOR_JOINTS if j.c == 0] + [fj.Joint(k=50.0, Jm=1.0, Jl=0.1)])
def test_undamped_load_loop_is_unstable_at_every_bandwidth(joint, zeta):
    assert control.critical_bandwidth(joint, "load", zeta) == 0.0
    for wb in SWEEP:
        a = quartic(joint, wb, "load", zeta)
        assert not routh_stable(a)
        assert np.roots(a).real.max() > 0
        assert not control.pd_loop(joint, wb, "load", zeta).stable


def routh_critical(joint, zeta):
    """The lowest bandwidth at which the hand-built Routh column has a non-positive entry."""
    def bad(wb):
        return min(routh_column(quartic(joint, wb, "load", zeta))) <= 0

    lo, hi = 1e-6, 1e-6
    while not bad(hi):
        lo, hi = hi, hi * 1.5
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        lo, hi = (lo, mid) if bad(mid) else (mid, hi)
    return hi


LOAD_JOINTS = DAMPED + [fj.Joint(k=8.0, c=3.0), fj.Joint(k=8.0, c=1e-3, Jm=0.5, Jl=0.05),
                        fj.Joint(k=2e3, c=40.0, Jm=0.01, Jl=1.0)]


@pytest.mark.parametrize("zeta", [0.1, 0.7, 2.0])
@pytest.mark.parametrize("joint", LOAD_JOINTS)
def test_load_loop_is_stable_exactly_below_the_critical_bandwidth(joint, zeta):
    wc = control.critical_bandwidth(joint, "load", zeta)
    assert 0 < wc < math.inf
    assert wc == pytest.approx(routh_critical(joint, zeta), rel=1e-9)
    for f, expected in ((1 - 1e-6, True), (1 + 1e-6, False)):
        a = quartic(joint, wc * f, "load", zeta)
        assert (np.roots(a).real.max() < 0) == expected, f
        assert control.pd_loop(joint, wc * f, "load", zeta).stable == expected, f
    for wb in wc * np.logspace(-4, -1e-3, 15):
        assert control.pd_loop(joint, wb, "load", zeta).stable
        assert np.roots(quartic(joint, wb, "load", zeta)).real.max() < 0
    for wb in wc * np.logspace(1e-3, 3, 15):
        assert not control.pd_loop(joint, wb, "load", zeta).stable
        assert np.roots(quartic(joint, wb, "load", zeta)).real.max() > 0


def test_course_critical_bandwidth_and_light_damping_limit():
    wc = control.critical_bandwidth(COURSE, "load")
    assert wc < COURSE.antiresonance  # below the antiresonance, 10 rad/s
    # at wc a pair of poles sits on the imaginary axis: |real part| tiny against |p|
    p = control.pd_loop(COURSE, wc, "load").poles
    assert np.min(np.abs(p.real) / np.abs(p)) < 1e-12
    for c in (1e-3, 1e-4):  # omega_c ~ c / (2 zeta mu) as c -> 0
        j = COURSE.replace(c=c)
        approx = c / (2 * 0.7 * j.reduced_inertia)
        assert control.critical_bandwidth(j, "load") == pytest.approx(approx, rel=30 * c)


# -- the lesson's claims: the held load -----------------------------------------------------------
@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_held_load_is_the_oscillator_against_a_fixed_motor(joint):
    from scipy.optimize import brentq

    h = control.held_load(joint)
    roots = np.roots([joint.Jl, joint.c, joint.k])
    assert np.abs(roots - h.pole).min() < 1e-12 * abs(h.pole)
    assert h.antiresonance == pytest.approx(math.sqrt(joint.k / joint.Jl), rel=1e-15)
    assert h.damping_ratio == pytest.approx(joint.c / (2 * math.sqrt(joint.k * joint.Jl)),
                                            rel=1e-15)
    g = lambda w: abs((joint.c * 1j * w + joint.k)
                      / (-joint.Jl * w * w + joint.c * 1j * w + joint.k)) - 1 / math.sqrt(2)
    wa = h.antiresonance
    assert h.bandwidth == pytest.approx(brentq(g, 1.0001 * wa, 10 * wa, xtol=1e-14),
                                        rel=1e-12)


@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_motor_loop_load_pole_tends_to_the_antiresonance(joint):
    h = control.held_load(joint)
    distances = []
    for wb in (30.0, 100.0, 300.0, 1000.0, 3000.0):
        loop = control.pd_loop(joint, wb * h.antiresonance / 10, "motor")
        distances.append(abs(loop.load_pole - h.pole) / h.antiresonance)
    distances = np.array(distances)
    assert np.all(np.diff(distances) < 0)
    assert distances[-1] < 1e-5
    # falling as 1/omega_b^2: a factor ~ 10 for each factor ~ 3.16 of bandwidth
    assert np.all(distances[1:] / distances[:-1] < 0.2)
    loop = control.pd_loop(joint, 300.0 * h.antiresonance, "motor")
    assert loop.load_pole_frequency == pytest.approx(h.antiresonance, rel=1e-5)
    assert loop.load_pole_damping == pytest.approx(h.damping_ratio, rel=1e-4, abs=1e-7)


@pytest.mark.parametrize("joint", DAMPED)
def test_motor_loop_load_bandwidth_stops_growing(joint):
    h = control.held_load(joint)
    wa = h.antiresonance
    bw = [control.pd_loop(joint, f * wa, "motor").load_bandwidth for f in (10, 100, 1000)]
    theta_bw = [control.pd_loop(joint, f * wa, "motor").bandwidth_of("theta")
                for f in (10, 100, 1000)]
    assert all(b < 1.2 * h.bandwidth for b in bw)  # bounded by the held load's bandwidth
    assert bw[-1] == pytest.approx(h.bandwidth, rel=1e-3)
    assert abs(bw[-1] - h.bandwidth) < abs(bw[0] - h.bandwidth)
    assert theta_bw[-1] > 50 * bw[-1]  # while the motor's bandwidth keeps growing


# -- root locus -------------------------------------------------------------------------------
@pytest.mark.parametrize("sensor", stability.SENSORS)
def test_root_locus_rows_are_the_poles_and_branches_are_continuous(sensor):
    w = np.logspace(-1, 2.5, 400)
    loci = control.root_locus(COURSE, w, sensor)
    assert loci.shape == (400, 4) and loci.dtype == complex
    np.testing.assert_array_equal(loci[0], control.pd_loop(COURSE, w[0], sensor).poles)
    for i in (0, 57, 211, 399):
        np.testing.assert_array_equal(np.sort_complex(loci[i]),
                                      np.sort_complex(control.pd_loop(COURSE, w[i], sensor).poles))
    # where the poles are well apart, no branch jumps (at a breakaway they move as a square root)
    steps = np.abs(np.diff(loci, axis=0)) / np.abs(loci[1:])  # per pole, relative
    near = np.array([[min(abs(a - b) for b in np.delete(row, i)) / abs(a)
                      for i, a in enumerate(row)] for row in loci])
    calm = (near[1:].min(axis=1) > 0.2) & (near[:-1].min(axis=1) > 0.2)
    assert calm.sum() > 250 and steps[calm].max() < 0.15  # a swap would move >= 0.2
    # and the branches are never longer than the rows taken in sorted order
    sorted_rows = np.array([control.pd_loop(COURSE, wb, sensor).poles for wb in w])
    assert np.abs(np.diff(loci, axis=0)).sum() <= np.abs(np.diff(sorted_rows, axis=0)).sum()
    assert control.root_locus(COURSE, [], sensor).shape == (0, 4)


# -- bad input -------------------------------------------------------------------------------
@pytest.mark.parametrize("call, error, words", [
    (lambda: control.pd_loop(COURSE, -1.0), ValueError, "bandwidth (rad/s)"),
    (lambda: control.pd_loop(COURSE, 0.0), ValueError, "bandwidth (rad/s)"),
    (lambda: control.pd_loop(COURSE, math.nan), ValueError, "bandwidth (rad/s)"),
    (lambda: control.pd_loop(COURSE, "5"), TypeError, "bandwidth (rad/s)"),
    (lambda: control.pd_loop(COURSE, True), TypeError, "bandwidth (rad/s)"),
    (lambda: control.pd_loop(COURSE, 1e200), ValueError, "bandwidth (rad/s)"),
    (lambda: control.pd_loop(COURSE, 5.0, zeta=0.0), ValueError, "zeta"),
    (lambda: control.pd_loop(COURSE, 5.0, sensor="encoder"), ValueError, "sensor"),
    (lambda: control.pd_loop("joint", 5.0), TypeError, "joint"),
    (lambda: control.critical_bandwidth(COURSE, "tachometer"), ValueError, "sensor"),
    (lambda: control.critical_bandwidth(COURSE, "load", zeta=-1), ValueError, "zeta"),
    (lambda: control.characteristic_polynomial(COURSE, 0.0, 1.0), ValueError, "Kp (N m/rad)"),
    (lambda: control.characteristic_polynomial(COURSE, 1.0, -1.0), ValueError, "Kd (N m s/rad)"),
    (lambda: control.root_locus(COURSE, [[1.0, 2.0]]), ValueError, "bandwidths (rad/s)"),
    (lambda: control.root_locus(COURSE, [1.0, -2.0]), ValueError, "bandwidths (rad/s)"),
    (lambda: control.pd_loop(COURSE, 5.0).step(-1.0), ValueError, "t (s)"),
    (lambda: control.pd_loop(COURSE, 5.0).step(1.0, r=math.inf), ValueError, "r (rad)"),
    (lambda: control.pd_loop(COURSE, 5.0).frequency_response(-2.0), ValueError, "omega (rad/s)"),
    (lambda: control.pd_loop(COURSE, 5.0).frequency_response(1.0).magnitude("x"), ValueError,
     "output"),
    (lambda: control.pd_loop(COURSE, 5.0).bandwidth_of("twist"), ValueError, "output"),
    (lambda: control.pd_loop(COURSE, 9.5, "load").step(1e6), ValueError, "t (s)"),
])
def test_bad_input_is_named(call, error, words):
    with pytest.raises(error) as info:
        call()
    assert words in str(info.value)
