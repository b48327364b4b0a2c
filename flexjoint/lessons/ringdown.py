"""Lesson 09, ``notebooks/09_identify_from_a_ringdown.ipynb``: k and c from a tap test.

Its figures (the two encoders' traces, the least-squares decay) and its panel. The tap
test, the hand method and the noise study are in :mod:`flexjoint.core.identify`. The
sheet's questions: :mod:`flexjoint.exercises.questions.ringdown`.
"""

from __future__ import annotations

import copy
import functools
import math

import numpy as np

from ..core.identify import (RINGDOWN_NOISE_SEED, RINGDOWN_RATE, decrement_estimate,
                             identify_ringdown, ringdown_measurement)
from ..core.model import Joint
from ..core.readouts import fmt
from ..core.validate import nonnegative, positive
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, choice
from .browser import live_panel

__all__ = ["ringdown_traces_figure", "ringdown_fit_plot", "ringdown_fit_figure", "panel_view",
           "panel", "panel_table", "NOISE_OPTIONS", "DURATION_OPTIONS", "DAMPING_OPTIONS",
           "FIT_FIELDS"]

def ringdown_traces_figure(t, theta, q, *, Jm=0.02, Jl=0.08) -> Chart:
    """Lesson 9: what the two encoders record in a ring-down, and their difference.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, s.
    theta, q : array_like, shape (n,)
        Measured motor coordinate and load angle, rad.
    Jm, Jl : float, default 0.02, 0.08
        Inertias, kg m^2 (for the mean angle).

    Returns
    -------
    Chart
        Top: ``theta``, ``q`` and their mean angle (dashed), rad; bottom: the
        twist ``theta - q``, rad; against time (s).
    """
    t = np.asarray(t, dtype=float)
    theta, q = np.asarray(theta, dtype=float), np.asarray(q, dtype=float)
    alpha = (Jm * theta + Jl * q) / (Jm + Jl)
    twist = theta - q
    slope = float(np.polyfit(t, alpha, 1)[0])
    angles = Plot([Curve("theta", "Motor encoder θ", t, theta, "motor"),
                   Curve("q", "Load encoder q", t, q, "load"),
                   Curve("mean", "Mean angle α", t, alpha, "mean", dashed=True)],
                  "Time (s)", "Angle (rad)")
    twist_plot = Plot([Curve("twist", "Twist δ = θ − q", t, twist, "twist")],
                      "Time (s)", "Twist (rad)")
    desc = (f"Both encoders climb with the mean angle, which turns at {fmt(slope, 3)} rad/s, "
            f"and the swing rides on that ramp; their difference, the twist, swings about "
            f"{fmt(float(np.mean(twist[t >= 0.8 * t[-1]])), 3)} rad and dies away within "
            f"{fmt(float(t[-1]), 1)} s.")
    return chart([angles, twist_plot], desc)


def _envelope(fit, t):
    sigma = fit.zeta * fit.natural_frequency
    return fit.amplitude * np.exp(-sigma * (np.asarray(t, dtype=float) - fit.t0))


def ringdown_fit_plot(t, twist, fit=None) -> Plot:
    """A measured twist with its fitted decay, envelope and the turning points used.

    Parameters
    ----------
    t, twist : array_like, shape (n,)
        Sample times (s) and measured twist (rad).
    fit : flexjoint.RingdownFit, optional
        The fit of this trace; without it the fit's curves are empty (a
        live panel keeps its curve keys when a fit is refused).

    Returns
    -------
    Plot
        Curve keys ``measured``, ``fit`` (dashed), ``upper`` and ``lower``
        (the envelope ``offset +- A exp(-sigma t)``, dashed) and ``turns``
        (markers); twist in rad against time in s.
    """
    t, twist = np.asarray(t, dtype=float), np.asarray(twist, dtype=float)
    empty = np.empty(0)
    if fit is None:
        fitted = upper = lower = tx = ty = empty
        ft = empty
    else:
        ft = t
        fitted = fit.decay(t)
        env = _envelope(fit, t)
        upper, lower = fit.offset + env, fit.offset - env
        tx, ty = t[fit.peaks], twist[fit.peaks]
    return Plot([Curve("measured", "measured twist", t, twist, "twist"),
                 Curve("fit", "least-squares decay", ft, fitted, "black", dashed=True),
                 Curve("upper", "envelope offset + A e^(−σt)", ft, upper, "vermillion",
                       linestyle=(0, (1.5, 1.5))),
                 Curve("lower", "envelope offset − A e^(−σt)", ft, lower, "vermillion",
                       linestyle=(0, (1.5, 1.5))),
                 Curve("turns", "turning points used", tx, ty, "reddish_purple", marker="o")],
                "Time (s)", "Twist (rad)")


def ringdown_fit_figure(t, twist, fit) -> Chart:
    """Lesson 9: the least-squares decay of :func:`flexjoint.identify_ringdown` on a trace.

    Parameters
    ----------
    t, twist : array_like, shape (n,)
        Sample times (s) and measured twist (rad), the trace `fit` was made from.
    fit : flexjoint.RingdownFit

    Returns
    -------
    Chart
        See :func:`ringdown_fit_plot`.
    """
    desc = (f"The measured twist with the least-squares decay through every sample: "
            f"k = {fmt(fit.k, 3)} N m/rad, c = {fmt(fit.c, 4)} N m s/rad (ζ = "
            f"{fmt(fit.zeta, 4)}), inside the envelope A e^(−σt) with σ = "
            f"{fmt(fit.zeta * fit.natural_frequency, 3)} 1/s; the {fit.n_peaks} marked turning "
            f"points gave the starting log decrement.")
    return chart([ringdown_fit_plot(t, twist, fit)], desc, height=3.8)


def panel_view(noise=0.5, duration=1.0, c=0.2, *, k=8.0) -> View:
    """Lesson 9's panel: identify k and c from a noisy tap test.

    Parameters
    ----------
    noise : float, default 0.5
        Standard deviation of each encoder's noise, mrad.
    duration : float, default 1.0
        Length of the record, s.
    c : float, default 0.2
        True coupling damping, N m s/rad (underdamped at `k`).
    k : float, default 8.0
        True stiffness, N m/rad (course inertias).

    Returns
    -------
    View
        :func:`flexjoint.lessons.ringdown.ringdown_fit_plot` of the measured twist;
        readouts of the fit (k, c, their errors, the log decrement and the
        damped frequency) and of the turning points' estimates alone. When
        :func:`flexjoint.identify_ringdown` refuses the trace, the fit's
        curves are empty, its readouts are dashes and the note says why.
    """
    noise = nonnegative(noise, "noise", "mrad")
    duration = positive(duration, "duration", "s")
    joint = Joint(k=k, c=c)
    t, twist = ringdown_measurement(joint, 1e-3 * noise, duration)
    try:
        fit = identify_ringdown(t, twist, Jm=joint.Jm, Jl=joint.Jl)
    except ValueError as err:
        fit, reason = None, str(err).removeprefix("twist (rad): ")
    zeta = joint.damping_ratio
    truth = 2.0 * math.pi * zeta / math.sqrt(1.0 - zeta ** 2)
    setting = (f"Tap test at k = {k:g} N m/rad, c = {c:g} N m s/rad, {noise:g} mrad of noise "
               f"on each encoder, {duration:g} s recorded")
    if fit is None:
        blank = fmt(None)
        readouts = [("Turning points used", blank), ("Log decrement δ_log, fit", blank),
                    ("δ_log of the true joint", fmt(truth)),
                    ("Damped frequency fd, fit (Hz)", blank),
                    ("Stiffness k, fit (N m/rad)", blank), ("Error of k (%)", blank),
                    ("Damping c, fit (N m s/rad)", blank), ("Error of c (%)", blank),
                    ("k from the turning points (N m/rad)", blank),
                    ("c from the turning points (N m s/rad)", blank)]
        return View([ringdown_fit_plot(t, twist)],
                    f"{setting}: the fit refuses the trace, so only the measured twist is drawn.",
                    readouts, f"The fit refused the trace: {reason}.")
    k_hand, c_hand = decrement_estimate(fit.log_decrement_initial,
                                              fit.damped_frequency_initial,
                                              joint.reduced_inertia)
    readouts = [
        ("Turning points used", str(fit.n_peaks)),
        ("Log decrement δ_log, fit", fmt(fit.log_decrement, 4)),
        ("δ_log of the true joint", fmt(truth)),
        ("Damped frequency fd, fit (Hz)", fmt(fit.damped_frequency / (2.0 * math.pi), 4)),
        ("Stiffness k, fit (N m/rad)", fmt(fit.k, 4)),
        ("Error of k (%)", fmt(100.0 * (fit.k / k - 1.0), 2)),
        ("Damping c, fit (N m s/rad)", fmt(fit.c, 4)),
        ("Error of c (%)", fmt(100.0 * (fit.c / c - 1.0), 2)),
        ("k from the turning points (N m/rad)", fmt(k_hand, 4)),
        ("c from the turning points (N m s/rad)", fmt(c_hand, 4)),
    ]
    return View([ringdown_fit_plot(t, twist, fit)],
                f"{setting}: the least-squares decay gives k = {fmt(fit.k, 3)} N m/rad and "
                f"c = {fmt(fit.c, 4)} N m s/rad from {fit.n_peaks} turning points and every "
                f"sample.",
                readouts,
                f"The fit misses the true joint by {fmt(100 * abs(fit.k / k - 1), 2)} % in k and "
                f"{fmt(100 * abs(fit.c / c - 1), 2)} % in c.")


#: The panel's noise levels, mrad on each encoder: none, then roughly doubling (the fit's
#: errors grow in proportion) up to where the course joint's trace is refused.
NOISE_OPTIONS = (0.0, 0.1, 0.2, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0)
#: The panel's record lengths, s: finely around the shortest record that holds one damped
#: period (0.35 s is refused, 0.4 s is not), coarser up to 2 s.
DURATION_OPTIONS = (0.2, 0.3, 0.35, 0.4, 0.5, 0.75, 1.0, 1.5, 2.0)
#: The panel's true damping, N m s/rad: from light (many turning points) to towards critical
#: (0.72 N m s/rad at the course joint: the swings vanish).
DAMPING_OPTIONS = (0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
#: The :class:`flexjoint.RingdownFit` attributes a row of :func:`panel_table` holds, in order.
FIT_FIELDS = ("k", "c", "zeta", "natural_frequency", "damped_frequency", "log_decrement",
              "log_decrement_initial", "damped_frequency_initial", "offset", "amplitude",
              "phase", "t0")


def panel_table(noise=NOISE_OPTIONS, duration=DURATION_OPTIONS, c=DAMPING_OPTIONS, *,
                k=8.0) -> dict:
    """The fits behind lesson 9's panel, for every setting of its sliders (JSON-ready).

    The browser computes the measured twist itself (the exact response plus
    the noise, from the standard normals given here) and looks up what
    :func:`flexjoint.identify_ringdown` (scipy's least squares) made of it.
    The same table for the same grid is computed once per process.

    Parameters
    ----------
    noise : sequence of float, default :data:`NOISE_OPTIONS`
        Noise levels, mrad on each encoder.
    duration : sequence of float, default :data:`DURATION_OPTIONS`
        Record lengths, s.
    c : sequence of float, default :data:`DAMPING_OPTIONS`
        True damping, N m s/rad.
    k : float, default 8.0
        True stiffness, N m/rad (course inertias).

    Returns
    -------
    dict
        ``k``; the grid ``noise``, ``duration`` and ``c`` (lists, as given);
        ``normal``: ``numpy.random.default_rng(RINGDOWN_NOISE_SEED).standard_normal(2 n)``
        for the longest record's ``n`` samples, as a list (``standard_normal((2, m))`` of a
        shorter record is its first ``2 m``, row by row: the motor's ``m``, then the
        load's); ``fields``: :data:`FIT_FIELDS`; ``reasons``: the distinct messages of
        the refused traces; ``fits``: one entry per setting, noise slowest and ``c``
        fastest (index ``(i_noise * len(duration) + i_duration) * len(c) + i_c``), either
        ``{"fit": [the fit's FIT_FIELDS], "peaks": [its turning points' indices]}`` or
        ``{"refused": index into reasons}`` when ``identify_ringdown`` raises ValueError.
    """
    return copy.deepcopy(_table(tuple(map(float, noise)), tuple(map(float, duration)),
                                tuple(map(float, c)), float(k)))


@functools.lru_cache(maxsize=4)
def _table(noises, durations, dampings, k):
    n_max = max(int(round(d * RINGDOWN_RATE)) + 1 for d in durations)
    normal = np.random.default_rng(RINGDOWN_NOISE_SEED).standard_normal(2 * n_max)
    reasons, fits = [], [None] * (len(noises) * len(durations) * len(dampings))
    for i_c, c in enumerate(dampings):
        joint = Joint(k=k, c=c)
        for i_d, duration in enumerate(durations):
            for i_n, noise in enumerate(noises):
                # the trace panel_view fits: ringdown_measurement(joint, 1e-3 * noise, duration)
                t, twist = ringdown_measurement(joint, 1e-3 * noise, duration)
                try:
                    fit = identify_ringdown(t, twist, Jm=joint.Jm, Jl=joint.Jl)
                except ValueError as err:
                    if str(err) not in reasons:
                        reasons.append(str(err))
                    entry = {"refused": reasons.index(str(err))}
                else:
                    entry = {"fit": [float(getattr(fit, f)) for f in FIT_FIELDS],
                             "peaks": [int(i) for i in fit.peaks]}
                fits[(i_n * len(durations) + i_d) * len(dampings) + i_c] = entry
    return {"k": k, "noise": list(noises), "duration": list(durations), "c": list(dampings),
            "normal": normal.tolist(), "fields": list(FIT_FIELDS), "reasons": reasons,
            "fits": fits}


def panel(noise=0.5, duration=1.0, c=0.2) -> LivePanel:
    """Lesson 9: sliders for the noise, the record length and the true damping.

    Each slider steps through a few values (:data:`NOISE_OPTIONS`,
    :data:`DURATION_OPTIONS`, :data:`DAMPING_OPTIONS`), for each of which the
    fit is computed once, when the panel is built (:func:`panel_table`); the
    browser looks it up.

    Parameters
    ----------
    noise : float, default 0.5
        Initial noise of each encoder, mrad, one of :data:`NOISE_OPTIONS` (0 to 5).
    duration : float, default 1.0
        Initial record length, s, one of :data:`DURATION_OPTIONS` (0.2 to 2).
    c : float, default 0.2
        Initial true damping, N m s/rad, one of :data:`DAMPING_OPTIONS` (0.02 to 0.6).

    Returns
    -------
    LivePanel
        Controls ``noise``, ``duration`` and ``c``; view :func:`panel_view`,
        computed in the browser by ``lessons/ringdown.js`` from :func:`panel_table`.

    Raises
    ------
    ValueError
        A value not among its slider's options.
    """
    controls = {"noise": choice("noise", noise, NOISE_OPTIONS, "mrad"),
                "duration": choice("record length", duration, DURATION_OPTIONS, "s"),
                "c": choice("true c", c, DAMPING_OPTIONS, "N m s/rad")}
    return live_panel(panel_view, controls, table=panel_table(),
                      title="Identify k and c from a noisy tap test")
