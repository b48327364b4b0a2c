"""Sheet 08, *What the encoder sees*: a load error the motor encoder misses, resonance and antiresonance.

The resonance and the antiresonance asked for are the poles and zeros of θ/u without the
damper, √(k/μ) and √(k/Jl): with it, the peak and the dip of |θ/u| move (at c = 0.2 the peak is
at 21.52 rad/s, 3.8 % below √(k/μ)), and a student who finds them by a dense search of the
damped |θ/u| is told so.
"""

from __future__ import annotations

import math

import numpy as np

from ...core.frequency import frequency_response
from ...core.model import Joint
from .base import PER_CALL, TOTAL_NOT_REDUCED, Hint, Question, Sheet


def _joint(p):
    return Joint(k=p["k"], c=p["c"], Jm=p["Jm"], Jl=p["Jl"])


def _gain(p, output):
    return float(frequency_response(_joint(p), p["omega_probe"]).magnitude(output))


def _ra(p):
    return math.sqrt(p["k"] / p["Jl"])


def _rr(p):
    return _joint(p).natural_frequency


def _side(p):
    if p["bw"] < _ra(p):
        return "below the antiresonance"
    return "between the antiresonance and the resonance" if p["bw"] < _rr(p) else "above the resonance"


def _motor_gain(omega, k, c, Jm, Jl):
    """|θ/u| of the joint at angular frequency omega (rad/s), rad per N m."""
    s = 1j * omega
    return abs((Jl * s * s + c * s + k) / (s * s * (Jm * Jl * s * s + c * (Jm + Jl) * s
                                                   + k * (Jm + Jl))))


def _damped_extremum(p, kind):
    """Where |θ/u| of the damped joint peaks (``"peak"``, near √(k/μ)) or dips (``"dip"``,
    near √(k/Jl)), rad/s, to about 1e-9 relative.

    Raises
    ------
    ValueError
        The damped |θ/u| has no such extremum (a heavy damper flattens the peak).
    """
    from scipy.optimize import minimize_scalar

    wa, wr = _ra(p), _rr(p)
    w = np.linspace(0.2 * wa, 3.0 * wr, 20001)
    g = _motor_gain(w, p["k"], p["c"], p["Jm"], p["Jl"])
    sign = -1.0 if kind == "peak" else 1.0
    inner = sign * g[1:-1]
    found = np.flatnonzero((inner < sign * g[:-2]) & (inner < sign * g[2:])) + 1
    if found.size == 0:
        raise ValueError(f"|theta/u| has no {kind} here")
    i = found[np.argmin(np.abs(w[found] - (wr if kind == "peak" else wa)))]
    best = minimize_scalar(lambda x: sign * _motor_gain(x, p["k"], p["c"], p["Jm"], p["Jl"]),
                           bounds=(w[i - 1], w[i + 1]), method="bounded",
                           options={"xatol": 1e-10 * w[i]})
    return float(best.x)


SHEET = Sheet(
    id="08_encoder",
    title="What the encoder sees",
    lesson="notebooks/08_what_the_encoder_sees.ipynb",
    defaults=dict(k=8.0, c=0.2, Jm=0.02, Jl=0.08, load=0.5, omega_probe=15.0, bw=5.0),
    ranges=dict(k=(5.0, 16.0, 0.5), c=(0.05, 0.4, 0.05), Jl=(0.04, 0.16, 0.01),
                load=(0.2, 0.8, 0.05), omega_probe=(4.0, 40.0, 1.0), bw=(2.0, 60.0, 1.0)),
    info=dict(k=("N m/rad", "stiffness"), c=("N m s/rad", "coupling damping"),
              Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia"),
              load=("N m", "a static load torque τl"),
              omega_probe=("rad/s", "a probing frequency"),
              bw=("rad/s", "a motor-side controller's bandwidth")),
    questions=(
        Question(
            "hidden_error", 1, "number",
            "The joint holds the load τl = {load:g} N m at rest and the motor encoder reads its "
            "target exactly. By how much does the load angle differ from the motor coordinate, "
            "q − θ?",
            lambda p: -p["load"] / p["k"], unit="rad",
            hints=(Hint(lambda p: p["load"] / p["k"],
                        "That is the twist δ = θ − q; the load *lags* the motor by it, so "
                        "q − θ = −τl/k."),
                   Hint(lambda p: 0.0, "The encoder on the motor cannot see it, but the load is "
                                       "not where the motor is: a held load twists the spring."),
                   Hint(lambda p: -p["load"] * p["k"], "You multiplied by k; δ = τl / k."))),
        Question(
            "antiresonance", 1, "number",
            "Without the damper (c = 0), θ/u has a pair of zeros on the imaginary axis: at that "
            "angular frequency a sinusoidal motor torque leaves the motor itself still. Which "
            "angular frequency is it (the antiresonance ωa of θ/u)?",
            _ra, unit="rad/s", frequency=True,
            hints=(Hint(lambda p: math.sqrt(p["k"] / p["Jm"]),
                        "You used Jm; the numerator of θ/u is Jl s² + c s + k: the load "
                        "swinging on the spring alone, √(k/Jl)."),
                   Hint(_rr, "That is the resonance √(k/μ), where θ/u has its poles; the "
                             "antiresonance is the zero of Jl s² + k, √(k/Jl)."),
                   Hint(lambda p: _damped_extremum(p, "dip"),
                        "That is where |θ/u| dips with the damper (c = {c:g} N m s/rad), which "
                        "moves the dip; the antiresonance asked for is the zero of θ/u without "
                        "the damper, √(k/Jl)."))),
        Question(
            "antiresonance_hz", 1, "number",
            "And in Hz?",
            lambda p: _ra(p) / (2 * math.pi), unit="Hz",
            hints=(Hint(_ra, "That is in rad/s; a frequency in Hz is ω / (2π)."),)),
        Question(
            "resonance", 1, "number",
            "And without the damper, at which angular frequency does θ/u have its poles, where "
            "the twist would swing without bound (the resonance ωr)?",
            _rr, unit="rad/s", frequency=True,
            hints=(Hint(_ra, "That is the antiresonance √(k/Jl); the resonance uses the reduced "
                             "inertia μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: math.sqrt(p["k"] / p["Jm"]),
                        "You used Jm; the twist mode has the reduced inertia μ."),
                   Hint(lambda p: math.sqrt(p["k"] / (p["Jm"] + p["Jl"])), TOTAL_NOT_REDUCED),
                   Hint(lambda p: _damped_extremum(p, "peak"),
                        "That is where |θ/u| peaks with the damper (c = {c:g} N m s/rad), which "
                        "moves the peak below the pole; the resonance asked for is the pole of "
                        "θ/u without the damper, √(k/μ)."))),
        Question(
            "load_gain", 1, "number",
            "A motor torque u = U cos(ωt) at ω = {omega_probe:g} rad/s: what is the amplitude "
            "ratio |q/u| of the load's steady swing (rad per N m)?",
            lambda p: _gain(p, "q"), unit="rad/(N m)",
            hints=(Hint(lambda p: _gain(p, "theta"),
                        "That is the motor's |θ/u|; the load's is |(c s + k) / (s² D(s))| with "
                        "D = Jm Jl s² + c J s + k J."),
                   Hint(lambda p: abs((p["c"] * 1j * p["omega_probe"] + p["k"])
                                      / ((1j * p["omega_probe"]) ** 2 * (
                                          p["Jm"] * p["Jl"] * (1j * p["omega_probe"]) ** 2
                                          + p["k"] * (p["Jm"] + p["Jl"])))),
                        "The damper term c J s is missing from D(s)."))),
        Question(
            "motor_gain", 2, "function",
            "Write |θ/u| as a function of the frequency and the joint's parameters.",
            lambda p: _motor_gain, unit="rad/(N m)",
            signature="motor_gain(omega, k, c, Jm, Jl)",
            returns="|theta/u| in rad per N m",
            inputs=lambda p: [(p["omega_probe"], p["k"], p["c"], p["Jm"], p["Jl"]),
                              (10.0, 8.0, 0.2, 0.02, 0.08), (22.0, 8.0, 0.05, 0.02, 0.08),
                              (3.0, 12.0, 0.5, 0.05, 0.01), (50.0, 5.0, 0.0, 0.02, 0.2)],
            partial=PER_CALL,
            rtol=1e-6, atol=1e-15,
            hints=(Hint(lambda p: (lambda w, k, c, Jm, Jl: abs(
                (c * 1j * w + k) / ((1j * w) ** 2 * (Jm * Jl * (1j * w) ** 2
                                                    + c * (Jm + Jl) * 1j * w + k * (Jm + Jl))))),
                        "That is the load's |q/u|: the motor's numerator is Jl s² + c s + k."),
                   Hint(lambda p: (lambda w, k, c, Jm, Jl: abs(
                       (Jl * (1j * w) ** 2 + c * 1j * w + k)
                       / (Jm * Jl * (1j * w) ** 2 + c * (Jm + Jl) * 1j * w + k * (Jm + Jl)))),
                        "The rigid-body factor 1/s² is missing: a torque also turns the whole "
                        "joint."))),
        Question(
            "bandwidth_side", 1, "choice",
            "Predict: a motor-side controller is tuned to a bandwidth of {bw:g} rad/s. Where is "
            "that for this joint?",
            _side, choices=("below the antiresonance", "between the antiresonance and the resonance",
                            "above the resonance"),
            hints=(Hint(lambda p: "above the resonance" if _side(p) != "above the resonance"
                        else "below the antiresonance",
                        "Compute both: ωa = √(k/Jl) and ωr = √(k/μ) (ωa < ωr always)."),)),
        Question(
            "antiresonant_sensor", 1, "choice",
            "Predict: which encoder's response to the motor torque has an antiresonance (a "
            "frequency where it barely moves)?",
            lambda p: "the motor encoder (θ)",
            choices=("the motor encoder (θ)", "the load encoder (q)", "both", "neither"),
            synonyms=(("motor", "the motor encoder (θ)"), ("theta", "the motor encoder (θ)"),
                      ("θ", "the motor encoder (θ)"), ("load", "the load encoder (q)"),
                      ("q", "the load encoder (q)")),
            hints=(Hint(lambda p: "the load encoder (q)",
                        "q/u = (c s + k) / (s² D(s)) has no pair of zeros near the imaginary "
                        "axis; θ/u's numerator Jl s² + c s + k has them at about √(k/Jl)."),
                   Hint(lambda p: "both", "Only θ/u's numerator has the zeros at √(k/Jl)."))),
    ),
)

