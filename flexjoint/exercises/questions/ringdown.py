"""Sheet 09, *Identify the joint from a ring-down*: k and c from the student's own measured trace.

Each variant is a joint the student does not know (its stiffness and damping
are not shown): the setup cell holds a measured free decay of its twist,
sampled every ``dt`` seconds, with 0.1 % measurement noise. The answers are
keyed to what that trace says (:func:`flexjoint.identify_ringdown` on exactly
the samples shown), with tolerances that an estimate from a handful of
peaks meets; the true joint sits well inside them.

The damping is heavy enough to tell the damped frequency ωd of the trace from
the natural frequency ωn it asks for: a variant draws its damping ratio ζ
from 0.20 to 0.30, so ωn exceeds ωd by 2.1 % to 4.8 % -- twice the tolerance
of ``omega_n_id`` (1 %) at least, beyond what an estimate from the peaks
misses by -- and μωd² misses k by twice its tolerance (2 %). A variant draws
the inertias too, its stiffness scaled with them so ωn spans what it does with
the course inertias.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ...core.exact import solve
from ...core.identify import identify_ringdown
from ...core.model import Joint
from .base import INERTIA_RANGES, PER_CALL, Hint, Question, Sheet

#: Samples in a trace (the setup cell lists them).
SAMPLES = 400
#: Measurement noise, a share of the initial twist.
NOISE = 0.001
#: Damping ratios a variant's hidden joint has: (lowest, highest, step).
ZETA_RANGE = (0.20, 0.30, 0.01)


def _trace(p, rng):
    j = Joint(k=p["k_true"], c=p["c_true"], Jm=p["Jm"], Jl=p["Jl"])
    t = p["dt"] * np.arange(SAMPLES)
    twist = solve(j, t, theta0=p["twist0"]).twist
    return {"twist": twist + NOISE * p["twist0"] * rng.standard_normal(SAMPLES)}


def _damping(p, rng):
    """The hidden damping: a damping ratio drawn on :data:`ZETA_RANGE`, as a coefficient c_true."""
    lo, hi, step = ZETA_RANGE
    zeta = lo + step * int(rng.integers(0, round((hi - lo) / step) + 1))
    return {"c_true": 2.0 * zeta * math.sqrt(p["k_true"] * _mu(p))}


def _fit(p):
    return _identified(p["dt"], p["twist"], p["Jm"], p["Jl"])


@functools.lru_cache(maxsize=64)
def _identified(dt, twist, Jm, Jl):
    """The fit of a shown trace (cached: every question and hint of a variant uses it)."""
    return identify_ringdown(dt * np.arange(len(twist)), np.array(twist), Jm=Jm, Jl=Jl)


def _mu(p):
    return p["Jm"] * p["Jl"] / (p["Jm"] + p["Jl"])


def _log_decrement(peaks):
    """ln(first / last) / (number of periods between them), for successive peaks."""
    return math.log(peaks[0] / peaks[-1]) / (len(peaks) - 1)


SHEET = Sheet(
    id="09_ringdown",
    title="Identify the joint from a ring-down",
    lesson="notebooks/09_identify_from_a_ringdown.ipynb",
    defaults=dict(k_true=8.0, c_true=0.15, Jm=0.02, Jl=0.08, dt=0.005, twist0=0.1),
    ranges=dict(k_true=(5.0, 16.0, 0.1), twist0=(0.05, 0.15, 0.01), **INERTIA_RANGES),
    scaled=("k_true",),
    info=dict(Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia"),
              dt=("s", "sampling interval: sample i was taken at t = i·dt"),
              twist=("rad", "the measured twist of a free decay")),
    variant=_damping,
    data=_trace,
    questions=(
        Question(
            "damped_period", 1, "number",
            "Look at your trace (plot it against t = i·dt). What is the period Td of its "
            "oscillation, from the spacing of its peaks?",
            lambda p: 2 * math.pi / _fit(p).damped_frequency, unit="s", rtol=0.01,
            hints=(Hint(lambda p: math.pi / _fit(p).damped_frequency,
                        "That is half a period: from a peak to the next peak (same sign) is Td."),)),
        Question(
            "log_decrement", 1, "number",
            "How fast do the swings die out? Take the log decrement δ_log = ln(x0/xn)/n over n "
            "periods of clear peaks (above the noise).",
            lambda p: _fit(p).log_decrement, rtol=0.05,
            hints=(Hint(lambda p: _fit(p).log_decrement * 2,
                        "Twice the answer: did you compare a peak with the next trough (half a "
                        "period)? Use peaks of the same sign, one period apart."),
                   Hint(lambda p: math.exp(-_fit(p).log_decrement),
                        "That is the ratio of successive peaks; δ_log is its (negative) natural "
                        "logarithm."))),
        Question(
            "zeta_id", 1, "number",
            "What damping ratio ζ does that log decrement give?",
            lambda p: _fit(p).zeta, rtol=0.05,
            hints=(Hint(lambda p: _fit(p).log_decrement,
                        "That is δ_log itself; ζ = δ_log / √(4π² + δ_log²)."),)),
        Question(
            "omega_n_id", 1, "number",
            "What undamped natural frequency ωn does the trace give?",
            lambda p: _fit(p).natural_frequency, unit="rad/s", rtol=0.01, frequency=True,
            hints=(Hint(lambda p: _fit(p).damped_frequency,
                        "That is the damped frequency ωd = 2π/Td; ωn = ωd / √(1 − ζ²)."),)),
        Question(
            "k_id", 2, "number",
            "With the inertias of the setup cell, what stiffness k has the joint?",
            lambda p: _fit(p).k, unit="N m/rad", rtol=0.02,
            hints=(Hint(lambda p: p["Jm"] * _fit(p).natural_frequency ** 2,
                        "You used Jm; the twist oscillates with the reduced inertia μ = "
                        "Jm Jl/(Jm + Jl): k = μ ωn²."),
                   Hint(lambda p: p["Jl"] * _fit(p).natural_frequency ** 2,
                        "You used Jl; k = μ ωn² with μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: (p["Jm"] + p["Jl"]) * _fit(p).natural_frequency ** 2,
                        "You used Jm + Jl; k = μ ωn² with the reduced inertia μ."),
                   Hint(lambda p: _mu(p) * _fit(p).damped_frequency ** 2,
                        "You used ωd; the stiffness goes with the undamped ωn = ωd/√(1 − ζ²)."))),
        Question(
            "c_id", 2, "number",
            "And its damping coefficient c?",
            lambda p: _fit(p).c, unit="N m s/rad", rtol=0.06,
            hints=(Hint(lambda p: _fit(p).c / 2, "The factor 2 is missing: c = 2ζ√(kμ)."),
                   Hint(lambda p: 2 * _fit(p).zeta * math.sqrt(_fit(p).k * p["Jm"]),
                        "You used Jm; c = 2ζ√(kμ) with the reduced inertia μ."))),
        Question(
            "which_signal", 1, "choice",
            "Predict: why identify the joint from the twist rather than from the motor "
            "coordinate θ alone?",
            lambda p: "θ also holds the common motion",
            choices=("θ also holds the common motion", "θ is noisier", "θ does not oscillate"),
            hints=(Hint(lambda p: "θ does not oscillate",
                        "θ = α + (Jl/J) δ does oscillate, but on top of the mean angle α, which "
                        "drifts with any common motion; the twist carries the elastic mode "
                        "alone."),
                   Hint(lambda p: "θ is noisier",
                        "The sensor is not the point: θ mixes the rigid-body (common) motion "
                        "with the twist."))),
        Question(
            "log_decrement_of", 2, "function",
            "Write the log decrement of a list of successive peak values (same sign, one period "
            "apart).",
            lambda p: lambda peaks: _log_decrement(peaks),
            signature="log_decrement_of(peaks)", returns="delta_log, dimensionless",
            inputs=lambda p: [([0.1, 0.08, 0.064],), ([1.0, 0.5],),
                              ([0.2, 0.15, 0.11, 0.085, 0.062],), ([0.05, 0.049, 0.048, 0.047],)],
            partial=PER_CALL,
            hints=(Hint(lambda p: lambda peaks: math.log(peaks[0] / peaks[-1]),
                        "Divide by the number of periods between the first and last peak, "
                        "len(peaks) − 1."),
                   Hint(lambda p: lambda peaks: math.log(peaks[0] / peaks[-1]) / len(peaks),
                        "Between n + 1 peaks there are n periods: divide by len(peaks) − 1."))),
    ),
)
