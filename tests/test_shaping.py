"""Zero-vibration input shapers, their residual vibration and their sensitivity.

References: issue 11's printed figures for the course joint (ZV 0.7139 /
0.2861 at 0 and 0.1463 s); the shaper formulas evaluated with the lesson's
printed damping ratio 0.279508 and the damped period from the eigenvalues of
the state matrix; the twist of ``scipy.linalg.expm`` chained over the shaped
command (``test_piecewise.expm_chain``); and the input-shaping literature's
closed form of the residual vibration of an impulse sequence,
``V = exp(-sigma t_N) |sum A_i exp(sigma t_i) exp(j omega_d t_i)|``.
"""

import math

import numpy as np
import pytest
from test_piecewise import expm_chain

import flexjoint as fj

COURSE = fj.Joint(k=8.0, c=0.2)


def joint_at(zeta, Jm=0.02, Jl=0.08, k=8.0):
    j = fj.Joint(k=k, Jm=Jm, Jl=Jl)
    return j.replace(c=zeta * j.critical_damping)


def modal(augmented, joint):
    """``(sigma, omega_d)`` from the eigenvalues of the state matrix."""
    eig = np.linalg.eigvals(augmented(joint)[:4, :4])
    pair = eig[np.argmax(eig.imag)]
    return -pair.real, pair.imag


def classic_v(augmented, shaper, true_joint):
    sigma, wd = modal(augmented, true_joint)
    t, a = shaper.times, shaper.amplitudes
    return math.exp(-sigma * t[-1]) * abs(np.sum(a * np.exp(sigma * t) * np.exp(1j * wd * t)))


JOINTS = [joint_at(0.0), joint_at(0.05, 0.05, 0.03, 20.0), COURSE, joint_at(0.6, 0.01, 0.2, 3.0),
          joint_at(0.95)]
IDS = ["undamped", "light", "course", "heavy", "near-critical"]


# -- design ------------------------------------------------------------------------------------
def test_course_zv_figures():
    zv = fj.shaper(COURSE, "zv")
    assert [fj.fmt(a, 4) for a in zv.amplitudes] == ["0.7139", "0.2861"]
    assert [fj.fmt(t, 4) for t in zv.times] == ["0.0000", "0.1463"]
    assert zv.delay == zv.times[-1] and zv.kind == "zv"
    assert zv.damped_frequency == COURSE.damped_frequency
    assert fj.fmt(zv.damping_ratio) == "0.279508"


@pytest.mark.parametrize("kind", fj.core.shaping.KINDS)
def test_course_shapers_follow_the_formulas(augmented, kind):
    K = math.exp(-0.279508 * math.pi / math.sqrt(1 - 0.279508 ** 2))  # the lesson's zeta
    Td = 2 * math.pi / modal(augmented, COURSE)[1]
    s = fj.shaper(COURSE, kind)
    if kind == "zv":
        amplitudes, times = np.array([1, K]) / (1 + K), [0.0, Td / 2]
    else:
        amplitudes, times = np.array([1, 2 * K, K * K]) / (1 + K) ** 2, [0.0, Td / 2, Td]
    # the printed zeta is rounded to 5e-7, which moves K by ~2e-6 of itself
    np.testing.assert_allclose(s.amplitudes, amplitudes, rtol=1e-5, atol=0)
    np.testing.assert_allclose(s.times, times, rtol=1e-13, atol=0)
    sigma, wd = modal(augmented, COURSE)  # K = exp(-pi sigma/omega_d), unrounded
    K = math.exp(-math.pi * sigma / wd)
    exact = (np.array([1, K]) / (1 + K) if kind == "zv"
             else np.array([1, 2 * K, K * K]) / (1 + K) ** 2)
    np.testing.assert_allclose(s.amplitudes, exact, rtol=1e-12, atol=0)
    assert s.amplitudes.sum() == pytest.approx(1.0, abs=1e-15)
    assert s.delay == pytest.approx(Td / 2 if kind == "zv" else Td, rel=1e-13, abs=0)


def test_undamped_shapers_split_evenly():
    j = joint_at(0.0)
    np.testing.assert_allclose(fj.shaper(j, "zv").amplitudes, [0.5, 0.5], rtol=0, atol=1e-16)
    np.testing.assert_allclose(fj.shaper(j, "zvd").amplitudes, [0.25, 0.5, 0.25], rtol=0,
                               atol=1e-16)


def test_shape_step_is_a_staircase_ending_at_u():
    zvd = fj.shaper(COURSE, "zvd")
    steps = zvd.shape_step(-0.7)
    assert [t for t, _ in steps] == list(zvd.times)
    np.testing.assert_allclose([v for _, v in steps], -0.7 * np.cumsum(zvd.amplitudes),
                               rtol=1e-15, atol=0)
    assert steps[-1][1] == -0.7
    with pytest.raises(ValueError, match=r"u \(N m\) must be finite"):
        zvd.shape_step(np.nan)


def test_result_is_read_only():
    zv = fj.shaper(COURSE)
    with pytest.raises(ValueError):
        zv.amplitudes[0] = 1.0
    with pytest.raises(AttributeError):
        zv.delay = 0.0


# -- residual vibration --------------------------------------------------------------------------
@pytest.mark.parametrize("kind", fj.core.shaping.KINDS)
@pytest.mark.parametrize("joint", JOINTS, ids=IDS)
def test_no_residual_vibration_at_the_design_point(augmented, joint, kind):
    s = fj.shaper(joint, kind)
    shaped = fj.residual_vibration(joint, s.shape_step(0.5))
    plain = fj.residual_vibration(joint, [(0.0, 0.5)])
    assert shaped <= 1e-12 * plain
    # independently: after the last impulse the expm twist sits at its equilibrium
    wd = modal(augmented, joint)[1]
    t = s.delay + np.linspace(0.0, 3 * 2 * np.pi / wd, 31)
    th, q = expm_chain(augmented, joint, t, s.shape_step(0.5), [0.0] * 4)[:2]
    eq = joint.Jl * 0.5 / ((joint.Jm + joint.Jl) * joint.k)
    assert np.abs(th - q - eq).max() < 1e-11 * eq


def test_plain_step_residual_vibration_closed_form(augmented):
    # from rest, x0 = -twist_eq, v0 = 0: R = twist_eq * omega_n / omega_d
    for joint in JOINTS:
        sigma, wd = modal(augmented, joint)
        eq = joint.Jl * 0.5 / ((joint.Jm + joint.Jl) * joint.k)
        R = fj.residual_vibration(joint, [(0.0, 0.5)])
        assert R == pytest.approx(eq * math.hypot(sigma, wd) / wd, rel=1e-12, abs=0)


def test_residual_vibration_is_the_envelope_after_the_last_step(augmented):
    # a ZV shaper designed for k = 8 driving k = 10.4: something is left; the expm twist's
    # deviation, undone by the decay, peaks at R
    true = COURSE.replace(k=10.4)
    steps = fj.shaper(COURSE, "zv").shape_step(1.0)
    R = fj.residual_vibration(true, steps)
    sigma, wd = modal(augmented, true)
    tN = steps[-1][0]
    t = tN + np.linspace(0.0, 2 * 2 * np.pi / wd, 4001)
    th, q = expm_chain(augmented, true, t, steps, [0.0] * 4)[:2]
    eq = true.Jl / ((true.Jm + true.Jl) * true.k)
    undone = np.abs(th - q - eq) * np.exp(sigma * (t - tN))
    assert undone.max() == pytest.approx(R, rel=1e-5)
    assert R > 1e-3 * eq


def test_residual_vibration_needs_an_oscillating_joint():
    with pytest.raises(ValueError, match=r"joint: the damping ratio zeta = 3 .* 1 or more"):
        fj.residual_vibration(joint_at(3.0), [(0.0, 1.0)])


# -- sensitivity to the stiffness ------------------------------------------------------------------
RATIOS = np.linspace(0.5, 1.5, 21)


@pytest.mark.parametrize("kind", fj.core.shaping.KINDS)
@pytest.mark.parametrize("joint", JOINTS[:4], ids=IDS[:4])
def test_sensitivity_matches_the_impulse_formula(augmented, joint, kind):
    s = fj.shaper(joint, kind)
    v = fj.shaper_sensitivity(joint, kind, RATIOS)
    expected = [classic_v(augmented, s, joint.replace(k=r * joint.k)) for r in RATIOS]
    np.testing.assert_allclose(v, expected, rtol=1e-9, atol=1e-13)


@pytest.mark.parametrize("joint", JOINTS[:4], ids=IDS[:4])
def test_zv_is_steeper_than_zvd_and_both_vanish_at_one(joint):
    zv = fj.shaper_sensitivity(joint, "zv", RATIOS)
    zvd = fj.shaper_sensitivity(joint, "zvd", RATIOS)
    at_one = RATIOS == 1.0
    assert zv[at_one][0] < 1e-12 and zvd[at_one][0] < 1e-12
    assert np.all(zv[~at_one] > zvd[~at_one])
    # ZVD is flat at the design point (V ~ h^2), ZV is not (V ~ h)
    h = np.array([1e-3, 1e-2])
    zv_h = fj.shaper_sensitivity(joint, "zv", 1 + h)
    zvd_h = fj.shaper_sensitivity(joint, "zvd", 1 + h)
    assert zv_h[1] / zv_h[0] == pytest.approx(10.0, rel=0.05)
    assert zvd_h[1] / zvd_h[0] == pytest.approx(100.0, rel=0.1)
    # away from 1, both grow on each side
    assert np.all(np.diff(zv[RATIOS >= 1.0]) > 0) and np.all(np.diff(zv[RATIOS <= 1.0]) < 0)


def test_sensitivity_shapes_and_defaults():
    assert fj.shaper_sensitivity(COURSE).shape == (5,)
    assert np.ndim(fj.shaper_sensitivity(COURSE, "zv", 1.2)) == 0
    assert fj.shaper_sensitivity(COURSE, "zvd", RATIOS.reshape(3, 7)).shape == (3, 7)


# -- bad input ------------------------------------------------------------------------------------
@pytest.mark.parametrize("call, kind, words", [
    (lambda: fj.shaper(COURSE, "zvdd"), ValueError, r"kind must be one of 'zv', 'zvd', got 'zvdd'"),
    (lambda: fj.shaper(COURSE, None), ValueError, r"kind must be one of"),
    (lambda: fj.shaper(joint_at(1.0), "zv"), ValueError,
     r"joint: the damping ratio zeta = 1 \(c = .* N m s/rad, k = 8.0 N m/rad\) is 1 or more"),
    (lambda: fj.shaper(joint_at(2.5), "zvd"), ValueError, r"does not oscillate"),
    (lambda: fj.shaper("joint"), TypeError, r"joint must be a flexjoint.Joint"),
    (lambda: fj.shaper_sensitivity(COURSE, "zv", [1.0, 0.0]), ValueError,
     r"ratios \(true over assumed stiffness, dimensionless\) must be greater than 0, got 0.0"),
    (lambda: fj.shaper_sensitivity(COURSE, "zv", [np.nan]), ValueError,
     r"ratios .* must be finite"),
    (lambda: fj.shaper_sensitivity(COURSE, "zv", ["a"]), TypeError, r"ratios .* must be a number"),
    (lambda: fj.shaper_sensitivity(COURSE, "zv", [0.05]), ValueError,
     r"ratios: at ratio 0.05 the true joint: the damping ratio zeta = 1.25"),
    (lambda: fj.shaper_sensitivity(COURSE, "x"), ValueError, r"kind must be one of"),
])
def test_bad_input_is_named(call, kind, words):
    with pytest.raises(kind, match=words):
        call()
