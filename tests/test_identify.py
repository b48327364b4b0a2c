"""Identifying k and c from a free decay of the twist.

The traces are the twist of ``scipy.linalg.expm`` of the augmented system
(``conftest.expm_reference``), not of flexjoint's solver, released from
several states with a constant load (so the decay has an offset), sampled
over six damped periods, with seeded Gaussian noise of 0.2 % of the initial
amplitude. The truth is the joint that made the trace; the log decrement's
reference is ``2 pi zeta / sqrt(1 - zeta**2)`` with the lesson's figure
``zeta = 0.279508`` for the course joint (issue 11 prints 1.829).
"""

import numpy as np
import pytest

import flexjoint as fj

INERTIAS = [(0.02, 0.08, 8.0), (0.05, 0.03, 20.0), (0.01, 0.2, 3.0)]
ZETAS = [0.02, 0.1, 0.279508, 0.3]
STARTS = {"release": [0.1, 0.0, 0.0, 0.0], "pushed": [0.1, 0.0, 0.5, 0.0],
          "struck": [0.0, 0.0, 1.0, -0.25]}
LOAD = 0.3  # N m: the twist decays to Jm*load/(J k), not to 0


def joint_at(zeta, Jm, Jl, k):
    j = fj.Joint(k=k, Jm=Jm, Jl=Jl)
    return j.replace(c=zeta * j.critical_damping)


def trace(expm_reference, joint, start, periods=6.0, samples=1200):
    """``(t, twist, initial amplitude)`` of a free decay, from expm."""
    t = np.linspace(0.0, periods * 2 * np.pi / joint.damped_frequency, samples)
    th, q = expm_reference(joint, t, STARTS[start], load=LOAD)[:2]
    twist = th - q
    equilibrium = joint.Jm * LOAD / ((joint.Jm + joint.Jl) * joint.k)
    return t, twist, np.abs(twist - equilibrium).max()


def log_decrement(zeta):
    return 2 * np.pi * zeta / np.sqrt(1 - zeta ** 2)


# -- noise-free -------------------------------------------------------------------------------
def test_course_joint_log_decrement(expm_reference):
    j = fj.Joint(k=8.0, c=0.2)
    t, x, _ = trace(expm_reference, j, "release")
    fit = fj.identify_ringdown(t, x, Jm=0.02, Jl=0.08)
    assert fj.fmt(fit.log_decrement_initial, 3) == "1.829"  # issue 11's figure
    assert fit.log_decrement_initial == pytest.approx(log_decrement(0.279508), rel=1e-4, abs=0)
    assert fit.log_decrement == pytest.approx(log_decrement(j.damping_ratio), rel=1e-9, abs=0)
    assert fit.k == pytest.approx(8.0, rel=1e-9, abs=0)
    assert fit.c == pytest.approx(0.2, rel=1e-9, abs=0)
    assert fj.fmt(fit.zeta) == "0.279508" and fj.fmt(fit.natural_frequency) == "22.360680"
    assert fit.offset == pytest.approx(0.02 * LOAD / (0.1 * 8.0), rel=1e-9, abs=0)


@pytest.mark.parametrize("start", STARTS)
@pytest.mark.parametrize("zeta", ZETAS)
def test_log_decrement_alone_on_a_noise_free_trace(expm_reference, augmented, zeta, start):
    Jm, Jl, k = INERTIAS[1]
    j = joint_at(zeta, Jm, Jl, k)
    t, x, _ = trace(expm_reference, j, start)
    fit = fj.identify_ringdown(t, x, Jm=Jm, Jl=Jl)
    # the swings between refined turning points, before any fitting
    assert fit.log_decrement_initial == pytest.approx(log_decrement(zeta), rel=1e-4, abs=0)
    eig = np.linalg.eigvals(augmented(j)[:4, :4])
    assert fit.damped_frequency_initial == pytest.approx(eig.imag.max(), rel=1e-4, abs=0)
    assert fit.n_peaks >= 3 and fit.peaks.size == fit.peak_times.size == fit.n_peaks
    assert np.all(np.diff(fit.peak_times) > 0)
    # the fit then recovers the joint to rounding-level accuracy
    assert fit.k == pytest.approx(k, rel=1e-8, abs=0)
    assert fit.c == pytest.approx(j.c, rel=1e-8, abs=0)


# -- with noise: within 1 % ----------------------------------------------------------------------
@pytest.mark.parametrize("Jm, Jl, k", INERTIAS)
@pytest.mark.parametrize("zeta", ZETAS)
def test_within_one_percent_with_noise(expm_reference, zeta, Jm, Jl, k):
    j = joint_at(zeta, Jm, Jl, k)
    for start in ("release", "struck"):
        t, x, amplitude = trace(expm_reference, j, start)
        for seed in range(5):
            noise = np.random.default_rng(seed).normal(0.0, 0.002 * amplitude, x.size)
            fit = fj.identify_ringdown(t, x + noise, Jm=Jm, Jl=Jl)
            assert abs(fit.k / j.k - 1) < 0.01, (start, seed, fit.k)
            assert abs(fit.c / j.c - 1) < 0.01, (start, seed, fit.c)
            # the fit leaves the noise, no more
            assert fit.residual_rms == pytest.approx(0.002 * amplitude, rel=0.15)


def test_five_periods_unevenly_sampled(expm_reference):
    j = joint_at(0.05, *INERTIAS[0])
    rng = np.random.default_rng(7)
    t = np.sort(rng.uniform(0.0, 5 * 2 * np.pi / j.damped_frequency, 800))
    th, q = expm_reference(j, t, STARTS["release"])[:2]
    fit = fj.identify_ringdown(t, th - q + rng.normal(0.0, 2e-4, t.size), Jm=0.02, Jl=0.08)
    assert fit.k == pytest.approx(j.k, rel=0.01, abs=0)
    assert fit.c == pytest.approx(j.c, rel=0.01, abs=0)


def test_result_fields_and_the_fitted_decay(expm_reference):
    j = fj.Joint(k=8.0, c=0.2)
    t, x, _ = trace(expm_reference, j, "pushed")
    fit = fj.identify_ringdown(list(t), list(x), Jm=0.02, Jl=0.08)  # lists are fine
    assert fit.joint == fj.Joint(k=fit.k, c=fit.c, Jm=0.02, Jl=0.08)
    np.testing.assert_allclose(fit.decay(t), x, rtol=0, atol=1e-10)
    assert fit.t0 == 0.0 and fit.Jm == 0.02 and fit.Jl == 0.08
    assert fit.zeta == pytest.approx(fit.c / (2 * np.sqrt(fit.k * 0.016)), rel=1e-12, abs=0)
    assert fit.damped_frequency == pytest.approx(
        fit.natural_frequency * np.sqrt(1 - fit.zeta ** 2), rel=1e-12, abs=0)
    with pytest.raises(ValueError):
        fit.peaks[0] = 1
    assert isinstance(fit.n_peaks, int) and isinstance(fit.k, float)


# -- bad input ----------------------------------------------------------------------------------
T = np.linspace(0.0, 1.0, 1001)
RING = fj.solve(fj.Joint(k=8.0, c=0.2), T, theta0=0.1).twist
STIFF = fj.Joint(k=8.0)


@pytest.mark.parametrize("t, twist, words", [
    (T, RING[:10], r"twist \(rad\) must have the shape of t \(s\), got \(10,\) and \(1001,\)"),
    (T[::-1], RING, r"t \(s\) must be strictly increasing, but t\[1\] = 0.999 follows"),
    (np.r_[T[:5], T[4:-1]], RING, r"t \(s\) must be strictly increasing"),
    (T, np.r_[np.nan, RING[1:]], r"twist \(rad\) must be finite"),
    (np.r_[T[:-1], np.inf], RING, r"t \(s\) must be finite"),
    (T.reshape(7, 143), RING.reshape(7, 143), r"t \(s\) must be a 1-d array"),
    (T[:5], RING[:5], r"need at least 8 samples, got 5"),
    (T, fj.solve(STIFF.replace(c=3 * STIFF.critical_damping), T, theta0=0.1,
                 theta_dot0=-5.0).twist, r"twist \(rad\): found 0 turning point.*zeta >= 1"),
    (T, fj.solve(STIFF.replace(c=STIFF.critical_damping), T, theta0=0.1,
                 theta_dot0=-5.0).twist, r"twist \(rad\): found 1 turning point.*zeta >= 1"),
    (T[:250], RING[:250], r"twist \(rad\): found 1 turning point.*shorter than a period"),
    (T, np.random.default_rng(0).normal(size=1001), r"twist \(rad\): found 0 turning point"),
    (T, np.zeros(1001), r"twist \(rad\): found 0 turning point"),
])
def test_bad_traces_are_named(t, twist, words):
    with pytest.raises(ValueError, match=words):
        fj.identify_ringdown(t, twist, Jm=0.02, Jl=0.08)


@pytest.mark.parametrize("kwargs, kind, words", [
    ({"Jm": 0.0, "Jl": 0.08}, ValueError, r"Jm \(kg m\^2\) must be greater than 0, got 0.0"),
    ({"Jm": 0.02, "Jl": -1.0}, ValueError, r"Jl \(kg m\^2\) must be greater than 0"),
    ({"Jm": np.nan, "Jl": 0.08}, ValueError, r"Jm \(kg m\^2\) must be finite"),
    ({"Jm": "0.02", "Jl": 0.08}, TypeError, r"Jm \(kg m\^2\) must be a real number"),
])
def test_bad_inertias_are_named(kwargs, kind, words):
    with pytest.raises(kind, match=words):
        fj.identify_ringdown(T, RING, **kwargs)


def test_inertias_are_keyword_only_and_required():
    with pytest.raises(TypeError):
        fj.identify_ringdown(T, RING, 0.02, 0.08)
    with pytest.raises(TypeError):
        fj.identify_ringdown(T, RING)


def test_strings_are_not_numbers():
    with pytest.raises(TypeError, match=r"twist \(rad\) must be a number"):
        fj.identify_ringdown(T, ["a"] * T.size, Jm=0.02, Jl=0.08)
