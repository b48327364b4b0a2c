"""Damped frequency, antiresonance and the frequency response, against independent references.

References: the eigenvalues of the state matrix (``numpy.linalg.eigvals`` of
the 4x4 block of the ``augmented`` fixture's matrix), the roots of the transfer
function's numerator (``numpy.roots``), ``scipy.signal.freqs`` of the two
equations' transfer functions, the state-space solve ``(j omega I - A) X = B``,
and a ``solve_ivp`` run under ``u = cos(omega t)`` started on the harmonic
solution. Issue 11's printed figures are compared at the digits it prints.
"""

import warnings

import numpy as np
import pytest

import flexjoint as fj

COURSE = fj.Joint(k=8.0, c=0.2)  # Jm = 0.02, Jl = 0.08 kg m^2
JOINTS = [COURSE, fj.Joint(k=8.0), fj.Joint(k=20.0, c=0.05, Jm=0.05, Jl=0.03),
          fj.Joint(k=3.0, c=0.9, Jm=0.01, Jl=0.2)]


def joint_at(zeta, Jm=0.02, Jl=0.08, k=8.0):
    j = fj.Joint(k=k, Jm=Jm, Jl=Jl)
    return j.replace(c=zeta * j.critical_damping)


def state_matrix(augmented, joint):
    return augmented(joint)[:4, :4]


# -- damped frequency and antiresonance -------------------------------------------------------
def test_course_joint_figures(augmented):
    # issue 11: 3.417 Hz damped, antiresonance 10 rad/s = 1.5915 Hz
    assert fj.fmt(COURSE.damped_frequency_hz, 3) == "3.417"
    assert fj.fmt(COURSE.antiresonance_hz, 4) == "1.5915"
    assert COURSE.antiresonance == pytest.approx(10.0, rel=1e-15, abs=0)
    # the lesson's figures: 22.360680 rad/s undamped, zeta 0.279508; wd = wn sqrt(1 - zeta^2)
    assert fj.fmt(COURSE.natural_frequency) == "22.360680"
    assert fj.fmt(COURSE.damping_ratio) == "0.279508"
    eig = np.linalg.eigvals(state_matrix(augmented, COURSE))
    assert COURSE.damped_frequency == pytest.approx(eig.imag.max(), rel=1e-13, abs=0)
    assert fj.fmt(COURSE.damped_frequency, 4) == "21.4695"
    assert COURSE.damped_frequency_hz * 2 * np.pi == pytest.approx(COURSE.damped_frequency,
                                                                   rel=1e-15, abs=0)


@pytest.mark.parametrize("Jm, Jl", [(0.02, 0.08), (0.5, 0.01)])
@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.28, 0.9, 0.999999])
def test_damped_frequency_is_the_eigenvalues_imaginary_part(augmented, zeta, Jm, Jl):
    j = joint_at(zeta, Jm, Jl)
    eig = np.linalg.eigvals(state_matrix(augmented, j))
    assert j.damped_frequency == pytest.approx(eig.imag.max(), rel=1e-9, abs=0)
    assert j.damped_frequency == pytest.approx(
        j.natural_frequency * np.sqrt(1 - j.damping_ratio ** 2), rel=1e-9, abs=0)


@pytest.mark.parametrize("zeta", [1.0, 1.0 + 1e-9, 3.0, 1e3])
def test_no_damped_frequency_without_oscillation(zeta):
    j = joint_at(zeta)
    assert np.isnan(j.damped_frequency) and np.isnan(j.damped_frequency_hz)


@pytest.mark.parametrize("zeta", [1 - 1e-15, 1 - 1e-12, 1.0, 1 + 1e-15])
def test_damped_frequency_and_solver_agree_on_oscillation(zeta):
    from flexjoint.core.exact import _TwistMode

    j = joint_at(zeta, 0.03, 0.05)
    assert np.isnan(j.damped_frequency) == (not _TwistMode(j).oscillatory)


@pytest.mark.parametrize("joint", [fj.Joint(k=8.0), fj.Joint(k=20.0, Jm=0.05, Jl=0.03)])
def test_antiresonance_is_the_zero_of_the_motor_response(joint):
    # theta/u = (Jl s^2 + c s + k)/(...): without damping its zeros are +-j sqrt(k/Jl)
    zeros = np.roots([joint.Jl, joint.c, joint.k])
    assert np.abs(zeros.imag).max() == pytest.approx(joint.antiresonance, rel=1e-14, abs=0)
    fr = fj.frequency_response(joint, [joint.antiresonance, 0.5 * joint.antiresonance])
    assert abs(fr.theta[0]) < 1e-14 * abs(fr.theta[1])


# -- the frequency response against references -------------------------------------------------
OMEGA = np.concatenate([np.logspace(-2, 3, 181), [10.0, 22.0, 23.0]])


def freqs_reference(joint, omega):
    from scipy.signal import freqs

    k, c, Jm, Jl = joint.k, joint.c, joint.Jm, joint.Jl
    J = Jm + Jl
    den = np.polymul([1.0, 0.0, 0.0], [Jm * Jl, c * J, k * J])
    return {"theta": freqs([Jl, c, k], den, worN=omega)[1],
            "q": freqs([c, k], den, worN=omega)[1],
            "twist": freqs([Jl], [Jm * Jl, c * J, k * J], worN=omega)[1]}


@pytest.mark.parametrize("joint", JOINTS, ids=lambda j: f"k{j.k}-c{j.c}-Jm{j.Jm}")
def test_matches_scipy_freqs(joint):
    omega = OMEGA[np.abs(OMEGA - joint.natural_frequency) > 1e-3]  # c = 0: skip the pole
    fr = fj.frequency_response(joint, omega)
    for name, ref in freqs_reference(joint, omega).items():
        np.testing.assert_allclose(getattr(fr, name), ref, rtol=1e-12, atol=0, err_msg=name)


@pytest.mark.parametrize("joint", JOINTS, ids=lambda j: f"k{j.k}-c{j.c}-Jm{j.Jm}")
def test_matches_the_state_space_solve(augmented, joint):
    # x' = A x + B u with u = exp(j w t): x = (j w I - A)^-1 B, x = [theta, q, j w theta, j w q]
    A = state_matrix(augmented, joint)
    B = np.array([0.0, 0.0, 1.0 / joint.Jm, 0.0])
    omega = np.array([0.3, 3.0, 9.0, 15.0, 40.0, 300.0])
    fr = fj.frequency_response(joint, omega)
    for i, w in enumerate(omega):
        x = np.linalg.solve(1j * w * np.eye(4) - A, B)
        np.testing.assert_allclose([fr.theta[i], fr.q[i], fr.twist[i]], [x[0], x[1], x[0] - x[1]],
                                   rtol=1e-11, atol=0)
        np.testing.assert_allclose(x[2:], 1j * w * x[:2], rtol=1e-11, atol=0)


@pytest.mark.parametrize("w", [4.0, 21.5, 60.0])
def test_harmonic_solution_solves_the_equations_in_time(w):
    # Started on Re(G) with speed Re(j w G), the joint driven by u = cos(w t) follows
    # Re(G exp(j w t)) exactly: no transient at all (solve_ivp, DOP853).
    from scipy.integrate import solve_ivp

    j = COURSE
    fr = fj.frequency_response(j, w)
    th, q = complex(fr.theta), complex(fr.q)
    x0 = [th.real, q.real, (1j * w * th).real, (1j * w * q).real]
    t = np.linspace(0.0, 2.0, 201)
    sol = solve_ivp(lambda s, x: fj.rates(j, x, u=np.cos(w * s)), (0.0, 2.0), x0,
                    method="DOP853", t_eval=t, rtol=1e-12, atol=1e-14)
    assert sol.success
    for row, g in ((sol.y[0], th), (sol.y[1], q), (sol.y[0] - sol.y[1], complex(fr.twist))):
        expected = (g * np.exp(1j * w * t)).real
        np.testing.assert_allclose(row, expected, rtol=0, atol=1e-9 * abs(g))


def test_twist_is_theta_minus_q():
    fr = fj.frequency_response(COURSE, OMEGA)
    np.testing.assert_allclose(fr.twist, fr.theta - fr.q, rtol=1e-10,
                               atol=1e-12 * np.abs(fr.theta).max())


# -- omega = 0, extremes and shapes -------------------------------------------------------------
def test_zero_frequency_is_the_rigid_body_pole():
    fr = fj.frequency_response(COURSE, [0.0, 1e-6])
    assert fr.theta[0] == complex(-np.inf, 0.0) and fr.q[0] == complex(-np.inf, 0.0)
    assert fr.magnitude("theta")[0] == np.inf and fr.magnitude_db("q")[0] == np.inf
    # the twist is the static twist a constant 1 N m holds: solve()'s equilibrium twist
    hold = fj.solve(COURSE, 0.0, u=1.0).relative_equilibrium_twist
    assert fr.twist[0] == pytest.approx(hold, rel=1e-15, abs=0)
    # wrapped and unwrapped phases at 0 are the limits from above
    for name in fj.core.frequency.OUTPUTS:
        assert fr.phase(name)[0] == pytest.approx(fr.phase(name)[1], abs=1e-5), name
        assert fr.phase(name, unwrapped=True)[0] == pytest.approx(
            fr.phase(name, unwrapped=True)[1], abs=1e-5), name


@pytest.mark.parametrize("joint", [COURSE, fj.Joint(k=8.0)], ids=["damped", "undamped"])
def test_extreme_frequencies_give_no_nan_and_no_warning(joint):
    omega = [0.0, 1e-300, 1e-160, 1e-100, 1e100, 1e160, 1e300, joint.natural_frequency]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fr = fj.frequency_response(joint, omega)
        for name in fj.core.frequency.OUTPUTS:
            for v in (getattr(fr, name), fr.magnitude_db(name), fr.phase(name),
                      fr.phase_deg(name)):
                assert not np.isnan(v).any(), (name, v)
    assert np.all(fr.magnitude("theta")[4:7] < 1e-150)  # ~ 1/(Jm omega^2)
    assert np.all(np.isinf(fr.theta[:2]))


def test_undamped_resonance_is_unbounded():
    j = fj.Joint(k=8.0)
    fr = fj.frequency_response(j, j.natural_frequency * np.array([1 - 1e-9, 1.0, 1 + 1e-9]))
    assert np.all(fr.magnitude("twist") > 1e6)


@pytest.mark.parametrize("shape", [(), (0,), (5,), (3, 4), (2, 1, 3)])
def test_shapes_are_kept(shape):
    omega = np.linspace(0.5, 50.0, int(np.prod(shape))).reshape(shape)
    fr = fj.frequency_response(COURSE, omega)
    assert fr.omega.shape == shape
    for name in fj.core.frequency.OUTPUTS:
        assert getattr(fr, name).shape == shape and getattr(fr, name).dtype == complex
        assert fr.magnitude(name).shape == fr.phase_deg(name).shape == shape
    flat = fj.frequency_response(COURSE, omega.reshape(-1))
    np.testing.assert_array_equal(fr.theta.reshape(-1), flat.theta)


def test_result_is_read_only():
    fr = fj.frequency_response(COURSE, [1.0, 2.0])
    with pytest.raises(ValueError):
        fr.theta[0] = 0.0
    with pytest.raises(AttributeError):
        fr.omega = np.array([3.0])


# -- magnitude and phase helpers -----------------------------------------------------------------
def test_magnitude_and_db():
    fr = fj.frequency_response(COURSE, OMEGA)
    np.testing.assert_allclose(fr.magnitude("q"), np.abs(fr.q), rtol=1e-15, atol=0)
    np.testing.assert_allclose(fr.magnitude_db("twist"), 20 * np.log10(np.abs(fr.twist)),
                               rtol=1e-13, atol=1e-13)
    assert np.array_equal(fr.magnitude(), fr.magnitude("theta"))


@pytest.mark.parametrize("joint", JOINTS, ids=lambda j: f"k{j.k}-c{j.c}-Jm{j.Jm}")
def test_unwrapped_phase_is_continuous_and_agrees_with_the_values(joint):
    omega = np.logspace(-3, 6, 5001)
    if joint.c == 0:  # keep away from the undamped pole and zero (magnitude inf and 0)
        omega = omega[np.abs(omega - joint.natural_frequency) > 1e-2 * joint.natural_frequency]
        omega = omega[np.abs(omega - joint.antiresonance) > 1e-2 * joint.antiresonance]
    fr = fj.frequency_response(joint, omega)
    for name in fj.core.frequency.OUTPUTS:
        value = getattr(fr, name)
        phase = fr.phase(name, unwrapped=True)
        np.testing.assert_allclose(np.exp(1j * phase), value / np.abs(value), rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.angle(value), fr.phase(name), rtol=0, atol=0)
        if joint.c:
            assert np.abs(np.diff(fr.phase_deg(name))).max() < 10.0, name
    deg = {name: fr.phase_deg(name) for name in fj.core.frequency.OUTPUTS}
    assert deg["theta"][0] == pytest.approx(-180.0, abs=0.1)
    assert deg["q"][0] == pytest.approx(-180.0, abs=0.1)
    assert deg["twist"][0] == pytest.approx(0.0, abs=0.1)
    assert deg["theta"][-1] == pytest.approx(-180.0, abs=1.0)
    assert deg["twist"][-1] == pytest.approx(-180.0, abs=1.0)
    assert deg["q"][-1] == pytest.approx(-270.0 if joint.c else -360.0, abs=1.0)


def test_unwrapped_phase_does_not_depend_on_sampling_order():
    omega = np.array([500.0, 1.0, 22.0, 0.1, 10.0])
    fr = fj.frequency_response(COURSE, omega)
    fr_rev = fj.frequency_response(COURSE, omega[::-1])
    np.testing.assert_array_equal(fr.phase_deg("q"), fr_rev.phase_deg("q")[::-1])


# -- bad input ------------------------------------------------------------------------------------
@pytest.mark.parametrize("omega, kind, words", [
    (-1.0, ValueError, r"omega \(rad/s\) must be 0 or greater, got -1.0"),
    ([1.0, -0.5], ValueError, r"omega \(rad/s\) must be 0 or greater"),
    ([1.0, np.nan], ValueError, r"omega \(rad/s\) must be finite"),
    (np.inf, ValueError, r"omega \(rad/s\) must be finite"),
    ("10", TypeError, r"omega \(rad/s\) must be a number"),
    (None, TypeError, r"omega \(rad/s\) must be a number"),
    (True, TypeError, r"omega \(rad/s\) must be a number"),
    ([1j], TypeError, r"omega \(rad/s\) must be a number"),
])
def test_bad_omega_is_named(omega, kind, words):
    with pytest.raises(kind, match=words):
        fj.frequency_response(COURSE, omega)


def test_bad_joint_and_output_are_named():
    with pytest.raises(TypeError, match="joint must be a flexjoint.Joint"):
        fj.frequency_response(None, 1.0)
    fr = fj.frequency_response(COURSE, 1.0)
    with pytest.raises(ValueError, match=r"output must be one of 'theta', 'q', 'twist', got 'x'"):
        fr.magnitude("x")
