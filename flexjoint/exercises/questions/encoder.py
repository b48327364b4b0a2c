"""Sheet 08, *What the encoder sees*: a load error the motor encoder misses, resonance and antiresonance."""

from __future__ import annotations

import math

from ...core.frequency import frequency_response
from ...core.model import Joint
from .base import TOTAL_NOT_REDUCED, Hint, Question, Sheet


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
            "At which angular frequency does a sinusoidal motor torque leave the motor itself "
            "almost still (the antiresonance ωa of θ/u)?",
            _ra, unit="rad/s", frequency=True,
            hints=(Hint(lambda p: math.sqrt(p["k"] / p["Jm"]),
                        "You used Jm; the numerator of θ/u is Jl s² + c s + k: the load "
                        "swinging on the spring alone, √(k/Jl)."),
                   Hint(_rr, "That is the resonance √(k/μ), where θ/u peaks; the antiresonance "
                             "is the zero of Jl s² + c s + k, √(k/Jl)."))),
        Question(
            "antiresonance_hz", 1, "number",
            "And in Hz?",
            lambda p: _ra(p) / (2 * math.pi), unit="Hz",
            hints=(Hint(_ra, "That is in rad/s; a frequency in Hz is ω / (2π)."),)),
        Question(
            "resonance", 1, "number",
            "At which angular frequency does θ/u peak (the resonance ωr)?",
            _rr, unit="rad/s", frequency=True,
            hints=(Hint(_ra, "That is the antiresonance √(k/Jl); the resonance uses the reduced "
                             "inertia μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: math.sqrt(p["k"] / p["Jm"]),
                        "You used Jm; the twist mode has the reduced inertia μ."),
                   Hint(lambda p: math.sqrt(p["k"] / (p["Jm"] + p["Jl"])), TOTAL_NOT_REDUCED))),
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

