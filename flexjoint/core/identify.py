"""Identify the coupling's stiffness and damping from a measured free decay of the twist.

The front function is :func:`identify_ringdown`. With the two inertias known
(a data sheet, or a CAD model), a free decay of the twist -- the joint
released, no torque changing -- carries everything else: it is
``offset + A exp(-sigma t) cos(omega_d t + phi)`` with ``sigma = zeta
omega_n`` and ``omega_d = omega_n sqrt(1 - zeta**2)`` (``docs/conventions.md``),
so ``omega_n = sqrt(sigma**2 + omega_d**2)``, ``zeta = sigma/omega_n`` and::

    k = mu * omega_n**2,     c = 2 * zeta * sqrt(k * mu) = 2 * mu * sigma

It works in two steps.

1. **Log decrement.** The peaks and troughs of a damped cosine are half a
   damped period apart, and each swing from one to the next (peak to trough
   or trough to peak) is ``exp(-delta/2)`` times the one before, whatever
   the offset. Over ``m`` swings after the first, ``delta = 2 ln(h_0/h_m)/m
   = 2 pi zeta/sqrt(1 - zeta**2)``, and the turning points' spacing gives the
   damped period. (Measured from peak to peak, ``ln(x_0/x_n)/n`` over ``n``
   periods is the same number.)
2. **Least squares.** Starting there, :func:`scipy.optimize.least_squares`
   fits the exact decay to every sample. The decay is linear in the
   amplitudes and the offset, so only ``sigma`` and ``omega_d`` are iterated
   (variable projection); the rest is a linear least-squares solve.

Lesson 09's experiment lives here too: the tap test as two noisy encoders
record it (:func:`ringdown_measurement`), the hand method from a log
decrement and a damped frequency alone (:func:`decrement_estimate`), and
how both estimates degrade as the encoder noise grows
(:func:`ringdown_noise_study`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import validate
from .exact import solve
from .model import Joint

__all__ = ["identify_ringdown", "RingdownFit", "decrement_estimate", "TAP_SPEED",
           "ringdown_noise_study", "RINGDOWN_NOISE_SEED", "RINGDOWN_RATE",
           "ringdown_measurement"]

#: Peaks and troughs must stand out from their surroundings (their
#: prominence) by this many standard deviations of the noise, estimated from
#: the trace, and by 1e-3 of its range, so that noise is not taken for
#: oscillations.
PROMINENCE = 8.0
#: The log decrement uses the swings (peak to trough, half a period) that
#: are at least this share of the first one (smaller ones are mostly noise).
HEIGHT_SHARE = 0.1
#: Share of the trace's variance about its mean the fitted decay must explain.
MIN_EXPLAINED = 0.9
#: Fewest samples accepted.
MIN_SAMPLES = 8


@dataclass(frozen=True, eq=False)
class RingdownFit:
    """Stiffness and damping identified from a free decay of the twist.

    Returned by :func:`identify_ringdown`; arrays are read-only.

    Attributes
    ----------
    k : float
        Stiffness, ``mu * natural_frequency**2``, N m/rad.
    c : float
        Damping, ``2 * zeta * sqrt(k * mu)``, N m s/rad.
    zeta : float
        Damping ratio of the fitted decay, dimensionless.
    natural_frequency : float
        Undamped angular frequency ``omega_n``, rad/s.
    damped_frequency : float
        Angular frequency of the fitted oscillation ``omega_d``, rad/s.
    log_decrement : float
        ``2 pi zeta / sqrt(1 - zeta**2)`` of the fitted decay, dimensionless.
    peaks : ndarray of int, shape (n_peaks,)
        Indices into `t` of the turning points (peaks and troughs
        alternately, half a damped period apart) the log decrement used.
    peak_times : ndarray, shape (n_peaks,)
        Their times refined between samples (a local parabola), s.
    n_peaks : int
        How many turning points the log decrement used (>= 3, so at least
        one damped period).
    log_decrement_initial : float
        The log decrement from the swings between those turning points
        alone, before the fit, dimensionless.
    damped_frequency_initial : float
        ``pi`` over their mean spacing, before the fit, rad/s.
    offset : float
        The equilibrium twist the trace decays to, rad.
    amplitude : float
        Envelope ``A`` at ``t0``, rad.
    phase : float
        ``phi`` in ``A exp(-sigma (t - t0)) cos(omega_d (t - t0) + phi)``, rad.
    t0 : float
        The first time of the trace, s: the fit's time origin.
    residual_rms : float
        Root-mean-square difference between the trace and the fit, rad.
    Jm, Jl : float
        The inertias given, kg m^2.
    """

    k: float
    c: float
    zeta: float
    natural_frequency: float
    damped_frequency: float
    log_decrement: float
    peaks: np.ndarray
    peak_times: np.ndarray
    n_peaks: int
    log_decrement_initial: float
    damped_frequency_initial: float
    offset: float
    amplitude: float
    phase: float
    t0: float
    residual_rms: float
    Jm: float
    Jl: float

    @property
    def joint(self) -> Joint:
        """The identified :class:`flexjoint.Joint` (``k``, ``c`` and the given inertias)."""
        return Joint(k=self.k, c=self.c, Jm=self.Jm, Jl=self.Jl)

    def decay(self, t):
        """The fitted decay at times `t`, rad.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, finite.

        Returns
        -------
        ndarray
            ``offset + amplitude*exp(-sigma (t - t0))*cos(omega_d (t - t0) + phase)``,
            shape of `t`.
        """
        tau = validate.values(t, "t", "s") - self.t0
        sigma = self.zeta * self.natural_frequency
        with np.errstate(over="ignore"):
            return (self.offset + self.amplitude * np.exp(-sigma * tau)
                    * np.cos(self.damped_frequency * tau + self.phase))[()]


def identify_ringdown(t, twist, *, Jm, Jl) -> RingdownFit:
    """Estimate stiffness and damping from a measured free decay of the twist.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, s; finite and strictly increasing (any spacing), at
        least 8 of them. The trace should span two damped periods or more
        and sample each period several times.
    twist : array_like, shape (n,)
        Measured twist ``theta - q`` at those times, rad (noise allowed),
        during a free decay: no torque changes while it is recorded. A
        constant torque is fine; it only sets the offset.
    Jm, Jl : float
        Motor inertia (joint side) and load inertia, kg m^2; > 0.

    Returns
    -------
    RingdownFit
        ``k`` (N m/rad), ``c`` (N m s/rad), ``zeta``, the frequencies
        (rad/s), the log decrement, the peaks used and the estimates before
        the fit.

    Raises
    ------
    ValueError
        Shapes differ, values are not finite, times do not increase, an
        inertia is not positive, the trace shows fewer than two oscillation
        peaks clear of noise (too short, or ``zeta >= 1``: no oscillation),
        or the fitted decay does not explain the trace. The message names
        the parameter and its unit.
    TypeError
        An input is not a number or an array of numbers.

    Notes
    -----
    With 0.2 % noise (of the initial amplitude) on five periods or more,
    ``k`` and ``c`` come within 1 % of the truth for ``zeta`` from 0.02 to
    0.3 (``tests/test_identify.py``). The initial estimates are kept in the
    result so that the fit can be compared with the hand method.

    Examples
    --------
    >>> import flexjoint as fj
    >>> t = np.linspace(0.0, 1.5, 1501)
    >>> trace = fj.solve(fj.Joint(k=8.0, c=0.2), t, theta0=0.1).twist
    >>> fit = identify_ringdown(t, trace, Jm=0.02, Jl=0.08)
    >>> print(f"{fit.k:.4f} {fit.c:.4f} {fit.log_decrement:.3f}")
    8.0000 0.2000 1.829
    """
    Jm = validate.positive(Jm, "Jm", "kg m^2")
    Jl = validate.positive(Jl, "Jl", "kg m^2")
    t, x = _trace(t, twist)
    first = _first_estimates(t, x)
    sigma, wd, beta, rms = _fit(t - t[0], x, *first[:2])
    wn = math.hypot(sigma, wd)
    mu = Jm * Jl / (Jm + Jl)
    k, c = mu * wn * wn, 2.0 * mu * sigma
    if not (0.0 < k < math.inf and 0.0 <= c < math.inf):
        raise ValueError(f"twist (rad): the fitted decay gives k = {k!r} N m/rad and c = "
                         f"{c!r} N m s/rad, not a joint")
    peaks, peak_times, delta0 = first[2:]
    return RingdownFit(
        k=k, c=c, zeta=sigma / wn, natural_frequency=wn, damped_frequency=wd,
        log_decrement=2.0 * math.pi * sigma / wd, peaks=_frozen(peaks),
        peak_times=_frozen(peak_times), n_peaks=int(peaks.size), log_decrement_initial=delta0,
        damped_frequency_initial=first[1], offset=float(beta[2]),
        amplitude=math.hypot(beta[0], beta[1]), phase=math.atan2(-beta[1], beta[0]),
        t0=float(t[0]), residual_rms=rms, Jm=Jm, Jl=Jl)


def _frozen(a):
    a = np.array(a)
    a.setflags(write=False)
    return a


def _trace(t, twist):
    """Validated 1-d float arrays ``(t, twist)``."""
    t = validate.values(t, "t", "s")
    x = validate.values(twist, "twist", "rad")
    if t.ndim != 1:
        raise ValueError(f"t (s) must be a 1-d array of sample times, got shape {t.shape}")
    if x.shape != t.shape:
        raise ValueError(f"twist (rad) must have the shape of t (s), got {x.shape} and {t.shape}")
    if t.size < MIN_SAMPLES:
        raise ValueError(f"t (s) and twist (rad) need at least {MIN_SAMPLES} samples, got "
                         f"{t.size}")
    steps = np.diff(t)
    if not np.all(steps > 0.0):
        i = int(np.argmin(steps > 0.0)) + 1
        raise ValueError(f"t (s) must be strictly increasing, but t[{i}] = {float(t[i])!r} "
                         f"follows t[{i - 1}] = {float(t[i - 1])!r}")
    return t, x


def _vertex(t, x, i, half):
    """Time and value of the extremum near sample `i`: a parabola fitted within +-`half` s."""
    lo = min(np.searchsorted(t, t[i] - half), i - 1)
    hi = max(np.searchsorted(t, t[i] + half, side="right"), i + 2)
    tau = t[lo:hi] - t[i]
    scale = np.abs(tau).max()
    a, b, c0 = np.polyfit(tau / scale, x[lo:hi], 2)
    if a == 0.0:
        return t[i], x[i]
    u = -b / (2.0 * a)
    if not abs(u) <= 1.0:  # vertex outside the window: keep the sample
        return t[i], x[i]
    return t[i] + u * scale, c0 - b * b / (4.0 * a)


def _noise(x):
    """Robust estimate of the noise's standard deviation, rad.

    From fourth differences, which all but remove a smooth, well-sampled
    oscillation and multiply white noise by ``sqrt(70)``; the median of their
    size is robust to the few samples where the signal still shows.
    """
    d4 = np.diff(x, 4)
    return float(np.median(np.abs(d4))) / (0.6745 * math.sqrt(70.0))


def _first_estimates(t, x):
    """``(sigma, omega_d, extreme indices, their times, log decrement)`` from the extremes."""
    from scipy.signal import find_peaks

    span = float(x.max() - x.min())
    prominence = max(PROMINENCE * _noise(x), 1e-3 * span)
    extremes = []
    if span > 0.0:
        for sign in (1.0, -1.0):
            extremes += [(int(i), sign) for i in find_peaks(sign * x, prominence=prominence)[0]]
    # alternate maxima and minima (two alike in a row: keep the outer one)
    seq = []
    for i, sign in sorted(extremes):
        if seq and seq[-1][1] == sign:
            if sign * x[i] > sign * x[seq[-1][0]]:
                seq[-1] = (i, sign)
            continue
        seq.append((i, sign))
    if len(seq) < 3:
        raise ValueError(
            f"twist (rad): found {len(seq)} turning point(s) standing out from the noise; "
            "need 3 (a peak, a trough and a peak, or the reverse: one damped period): the "
            "trace is shorter than a period, or the twist does not oscillate (zeta >= 1, "
            "critically or over damped)")
    index = np.array([i for i, _ in seq])
    half = float(np.median(np.diff(t[index]))) / 16.0
    turns = np.array([_vertex(t, x, i, half) for i in index])  # (time, value) rows
    heights = np.abs(np.diff(turns[:, 1]))  # peak to trough, half a period apart
    used = 1  # heights used
    while used < heights.size and heights[used] >= HEIGHT_SHARE * heights[0]:
        used += 1
    if used < 2:
        raise ValueError(
            f"twist (rad): the second swing is {heights[1] / heights[0]:.3g} of the first "
            f"(< {HEIGHT_SHARE}): too little of the trace stands out from the noise for a "
            "log decrement")
    m = used - 1  # half periods between the first and last height used
    period = 2.0 * (turns[used, 0] - turns[0, 0]) / used
    delta = 2.0 * math.log(heights[0] / heights[m]) / m
    return (max(delta, 0.0) / period, 2.0 * math.pi / period, index[:used + 1],
            turns[:used + 1, 0], delta)


def _fit(tau, x, sigma0, wd0):
    """Least-squares ``(sigma, omega_d, [a, b, offset], rms)`` of the exact decay."""
    from scipy.optimize import least_squares

    def basis(p):
        env = np.exp(-p[0] * wd0 * tau)
        phase = p[1] * wd0 * tau
        return np.column_stack([env * np.cos(phase), env * np.sin(phase), np.ones_like(tau)])

    def residual(p):
        phi = basis(p)
        return phi @ np.linalg.lstsq(phi, x, rcond=None)[0] - x

    res = least_squares(residual, [sigma0 / wd0, 1.0], bounds=([0.0, 0.5], [np.inf, 2.0]),
                        x_scale=[max(sigma0 / wd0, 0.01), 1.0], xtol=1e-12, ftol=1e-12,
                        gtol=1e-12)
    sigma, wd = res.x[0] * wd0, res.x[1] * wd0
    phi = basis(res.x)
    beta = np.linalg.lstsq(phi, x, rcond=None)[0]
    r = phi @ beta - x
    spread = float(np.sum((x - x.mean()) ** 2))
    explained = 1.0 - float(r @ r) / spread
    if not (res.success and explained >= MIN_EXPLAINED):
        raise ValueError(
            f"twist (rad): a decaying cosine explains {100 * explained:.0f} % of the trace's "
            f"variance (need {100 * MIN_EXPLAINED:.0f} %): it does not look like a free decay "
            "of an oscillating twist")
    return float(sigma), float(wd), beta, math.sqrt(float(r @ r) / x.size)


def decrement_estimate(log_decrement, damped_frequency, reduced_inertia):
    """Stiffness and damping from a log decrement and a damped frequency (the hand method).

    ``zeta = delta / sqrt(4 pi**2 + delta**2)`` inverts ``delta = 2 pi zeta /
    sqrt(1 - zeta**2)``; then ``omega_n = omega_d / sqrt(1 - zeta**2)``,
    ``k = mu omega_n**2`` and ``c = 2 zeta sqrt(k mu)``.

    Parameters
    ----------
    log_decrement : float
        ``ln`` of the ratio of two peaks one damped period apart, dimensionless.
    damped_frequency : float
        ``2 pi / Td``, rad/s.
    reduced_inertia : float
        ``mu = Jm Jl / (Jm + Jl)``, kg m^2.

    Returns
    -------
    (float, float)
        ``k`` (N m/rad) and ``c`` (N m s/rad).
    """
    delta = float(log_decrement)
    zeta = delta / math.sqrt(4.0 * math.pi ** 2 + delta ** 2)
    wn = float(damped_frequency) / math.sqrt(1.0 - zeta ** 2)
    k = reduced_inertia * wn ** 2
    return k, 2.0 * zeta * math.sqrt(k * reduced_inertia)


#: A tap on the load: the load's speed just after it, rad/s (lesson 9's ring-down).
TAP_SPEED = 2.0


def ringdown_noise_study(joint, noise_levels, *, t=None, draws=20, seed=0,
                         tap_speed=TAP_SPEED) -> dict:
    """How the identified stiffness and damping degrade as encoder noise grows.

    For each noise level, `draws` tap tests (the joint at rest, the load
    struck to `tap_speed`) are measured by two encoders that each add
    Gaussian noise of that standard deviation; the twist ``theta - q`` goes
    to :func:`flexjoint.identify_ringdown`. The noise comes from
    ``numpy.random.default_rng(seed + i)`` for draw ``i``: the same numbers
    at every level, scaled.

    Parameters
    ----------
    joint : flexjoint.Joint
        The true joint.
    noise_levels : sequence of float
        Standard deviation of each encoder's noise, rad (>= 0).
    t : array_like, shape (n,), optional
        Sample times, s (default 0 to 1 s at 1 kHz).
    draws : int, default 20
        Noisy traces per level.
    seed : int, default 0
        First seed of the noise generators.
    tap_speed : float, default :data:`TAP_SPEED`
        Load speed just after the tap, rad/s.

    Returns
    -------
    dict of ndarray
        ``noise`` (rad); ``refused`` (how many traces the fit refused);
        root-mean-square relative errors (dimensionless) of the accepted
        fits, ``nan`` when all were refused: ``k_hand`` and ``c_hand`` (the
        log decrement and spacing of the turning points alone,
        :func:`decrement_estimate`), ``k_fit`` and ``c_fit`` (the
        least-squares fit).
    """
    t = np.linspace(0.0, 1.0, 1001) if t is None else np.asarray(t, dtype=float)
    true = solve(joint, t, q_dot0=tap_speed)
    mu = joint.reduced_inertia
    noise = [np.random.default_rng(seed + i).standard_normal((2, t.size)) for i in range(draws)]
    rows = []
    for level in noise_levels:
        errors, refused = [], 0
        for n in noise:
            twist = (true.theta + level * n[0]) - (true.q + level * n[1])
            try:
                fit = identify_ringdown(t, twist, Jm=joint.Jm, Jl=joint.Jl)
            except ValueError:
                refused += 1
                continue
            k_hand, c_hand = decrement_estimate(fit.log_decrement_initial,
                                                fit.damped_frequency_initial, mu)
            errors.append([k_hand / joint.k - 1, c_hand / joint.c - 1,
                           fit.k / joint.k - 1, fit.c / joint.c - 1])
        rms = (np.sqrt(np.mean(np.square(errors), axis=0)) if errors
               else np.full(4, np.nan))
        rows.append([float(level), refused, *rms])
    cols = np.array(rows, dtype=float).T
    return {"noise": cols[0], "refused": cols[1].astype(int), "k_hand": cols[2],
            "c_hand": cols[3], "k_fit": cols[4], "c_fit": cols[5]}


#: Seed of lesson 9's encoder noise (the lesson's tap test draws the same numbers).
RINGDOWN_NOISE_SEED = 9
#: Sample rate of lesson 9's encoders, Hz.
RINGDOWN_RATE = 1000


def ringdown_measurement(joint, noise, duration=1.0, *, seed=RINGDOWN_NOISE_SEED):
    """Lesson 9's tap test, measured: sample times and the noisy twist.

    The joint is at rest when a tap gives the load :data:`flexjoint.core.identify.TAP_SPEED`;
    both encoders sample at :data:`RINGDOWN_RATE` and add Gaussian noise,
    ``noise * numpy.random.default_rng(seed).standard_normal((2, n))`` (first
    row on the motor, second on the load), as the lesson's cell does.

    Parameters
    ----------
    joint : flexjoint.Joint
        The true joint.
    noise : float
        Standard deviation of each encoder's noise, rad (>= 0).
    duration : float, default 1.0
        Length of the record, s.
    seed : int, default :data:`RINGDOWN_NOISE_SEED`
        Seed of the noise generator.

    Returns
    -------
    t : ndarray, shape (n,)
        Sample times, s.
    twist : ndarray, shape (n,)
        Measured motor coordinate minus measured load angle, rad.
    """
    t = np.linspace(0.0, float(duration), int(round(float(duration) * RINGDOWN_RATE)) + 1)
    true = solve(joint, t, q_dot0=TAP_SPEED)
    n = float(noise) * np.random.default_rng(seed).standard_normal((2, t.size))
    return t, (true.theta + n[0]) - (true.q + n[1])
