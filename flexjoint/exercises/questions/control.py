"""Sheet 11, *Close the loop*: PD gains, the characteristic polynomial, the held load and the
critical bandwidth of the load-encoder loop."""

from __future__ import annotations

import math

from ...core.control import characteristic_polynomial, pd_gains, pd_loop
from ...core.model import Joint
from ...core.stability import critical_bandwidth, held_load
from .base import INERTIA_RANGES, Hint, Part, Question, Sheet


def _joint(p):
    return Joint(k=p["k"], c=p["c"], Jm=p["Jm"], Jl=p["Jl"])


def _J(p):
    return p["Jm"] + p["Jl"]


def _mu(p):
    return p["Jm"] * p["Jl"] / (p["Jm"] + p["Jl"])


def _gains(p):
    return pd_gains(_joint(p), p["wb"], p["zeta_c"])


def _load_high(p):
    stable = pd_loop(_joint(p), p["wb_high"], "load", p["zeta_c"]).stable
    return "stable" if stable else "unstable"


def _polynomial(k, c, Jm, Jl, Kp, Kd, on_load):
    """[a4, a3, a2, a1, a0] of s² D + (Kd s + Kp) N_y; on_load = 1 reads q, 0 reads θ."""
    sensor = "load" if on_load else "motor"
    return [float(a) for a in characteristic_polynomial(Joint(k=k, c=c, Jm=Jm, Jl=Jl), Kp, Kd,
                                                        sensor)]


def _wrong_zeros(k, c, Jm, Jl, Kp, Kd, on_load):
    return _polynomial(k, c, Jm, Jl, Kp, Kd, 0 if on_load else 1)


def _no_s2(k, c, Jm, Jl, Kp, Kd, on_load):
    """D + (Kd s + Kp) N_y: the rigid-body double integrator s² left out."""
    J = Jm + Jl
    N = [Jl, c, k] if not on_load else [0.0, c, k]
    return [
        0.0, Kd * N[0], Jm * Jl + Kd * N[1] + Kp * N[0], c * J + Kd * N[2] + Kp * N[1],
        k * J + Kp * N[2]]


def _inputs(p):
    g = _gains(p)
    base = (p["k"], p["c"], p["Jm"], p["Jl"], g.Kp, g.Kd)
    return [(*base, 0), (*base, 1), (8.0, 0.2, 0.02, 0.08, 2.5, 0.7, 1),
            (8.0, 0.0, 0.02, 0.08, 40.0, 2.8, 0), (20.0, 0.05, 0.05, 0.03, 3.0, 0.5, 1)]


SHEET = Sheet(
    id="11_close_the_loop",
    title="Close the loop",
    lesson="notebooks/11_close_the_loop.ipynb",
    defaults=dict(k=8.0, c=0.2, Jm=0.02, Jl=0.08, zeta_c=0.7, wb=5.0, wb_high=12.0),
    ranges=dict(k=(5.0, 16.0, 0.1), c=(0.05, 0.5, 0.01), wb=(2.0, 8.0, 0.1),
                wb_high=(6.0, 24.0, 0.5), **INERTIA_RANGES),
    scaled=("k", "c"),
    info=dict(k=("N m/rad", "stiffness"), c=("N m s/rad", "coupling damping"),
              Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia"),
              zeta_c=("", "damping ratio of the rigid-body tuning"),
              wb=("rad/s", "target bandwidth of the tuning"),
              wb_high=("rad/s", "a higher target bandwidth")),
    questions=(
        Question(
            "Kp", 1, "number",
            "Tune the PD loop u = Kp (r − y) − Kd ẏ as if the joint were one rigid body, for the "
            "bandwidth ωb = {wb:g} rad/s. What is the proportional gain Kp?",
            lambda p: float(_gains(p).Kp), unit="N m/rad",
            hints=(Hint(lambda p: p["Jm"] * p["wb"] ** 2,
                        "You used the motor inertia alone; a rigid joint moves both inertias "
                        "together: Kp = J ωb² with J = Jm + Jl."),
                   Hint(lambda p: _mu(p) * p["wb"] ** 2,
                        "That is the reduced inertia μ of the twist mode, the flexible one; "
                        "the rigid-body tuning uses J = Jm + Jl."),
                   Hint(lambda p: p["Jl"] * p["wb"] ** 2,
                        "You used the load inertia alone; the rigid body is J = Jm + Jl."),
                   Hint(lambda p: _J(p) * p["wb"],
                        "Kp = J ωb²: the bandwidth squared."))),
        Question(
            "Kd", 1, "number",
            "And the derivative gain Kd, for the damping ratio ζc = {zeta_c:g}?",
            lambda p: float(_gains(p).Kd), unit="N m s/rad",
            hints=(Hint(lambda p: _J(p) * p["wb"],
                        "That is J ωb without the factor 2ζc: a rigid body J s² + Kd s + Kp "
                        "has the damping ratio Kd/(2 J ωb), so Kd = 2 ζc J ωb."),
                   Hint(lambda p: p["zeta_c"] * _J(p) * p["wb"],
                        "The factor is 2ζc, not ζc: Kd = 2 ζc J ωb."),
                   Hint(lambda p: 2.0 * _J(p) * p["wb"],
                        "The factor is 2ζc, not 2: Kd = 2 ζc J ωb."),
                   Hint(lambda p: 2.0 * p["zeta_c"] * _mu(p) * p["wb"],
                        "That uses the reduced inertia μ; the rigid-body tuning uses "
                        "J = Jm + Jl."))),
        Question(
            "loop_polynomial", 2, "function",
            "Write the closed loop's characteristic polynomial s² D(s) + (Kd s + Kp) N_y(s) for "
            "either encoder: `on_load` is 1 for the load encoder (y = q), 0 for the motor "
            "encoder (y = θ).",
            lambda p: _polynomial, signature="loop_polynomial(k, c, Jm, Jl, Kp, Kd, on_load)",
            unit="", returns="[a4, a3, a2, a1, a0], the coefficients of s⁴ … s⁰",
            inputs=_inputs, rtol=1e-9, atol=1e-12,
            # each encoder's polynomial on its own: calls 1 and 4 read θ, the others q
            partial=(Part("the motor encoder, on_load = 0", (0, 3), 1),
                     Part("the load encoder, on_load = 1", (1, 2, 4), 1)),
            hints=(Hint(lambda p: _wrong_zeros,
                        "Those are the other encoder's zeros: the motor encoder has "
                        "N_θ = Jl s² + c s + k, the load encoder N_q = c s + k."),
                   Hint(lambda p: _no_s2,
                        "The plant is N_y/(s² D): the double integrator s² of the rigid motion "
                        "multiplies D, D = Jm Jl s² + c J s + k J."))),
        Question(
            "held_frequency", 1, "number",
            "With the motor encoder and a very high gain the motor is held at r, and the load "
            "swings on the spring against it. At what angular frequency (the antiresonance)?",
            lambda p: float(held_load(_joint(p)).antiresonance), unit="rad/s", frequency=True,
            hints=(Hint(lambda p: math.sqrt(p["k"]),
                        "That is √k: the load's frequency is √(k/Jl), k over the inertia that "
                        "moves."),
                   Hint(lambda p: math.sqrt(p["k"] / _mu(p)),
                        "That is ωn of the free joint, whose two inertias both move (μ); with "
                        "the motor held only Jl moves: ωa = √(k/Jl)."),
                   Hint(lambda p: math.sqrt(p["k"] / _J(p)),
                        "That uses the rigid inertia J; with the motor held only the load "
                        "moves: ωa = √(k/Jl)."))),
        Question(
            "held_damping", 1, "number",
            "What damping ratio ζa does that held oscillator have?",
            lambda p: float(held_load(_joint(p)).damping_ratio),
            hints=(Hint(lambda p: p["c"] / (2.0 * math.sqrt(p["k"] * _mu(p))),
                        "That is the free joint's ζ, with the reduced inertia μ; the held load "
                        "has only Jl moving: ζa = c/(2√(k Jl))."),
                   Hint(lambda p: p["c"] / (2.0 * math.sqrt(p["k"] / p["Jl"])),
                        "You used k/Jl where k Jl belongs: ζa = c/(2√(k Jl)) (c over the "
                        "critical damping 2√(k Jl) of the load on its spring)."),
                   Hint(lambda p: p["c"] / (2.0 * math.sqrt(p["k"] * _J(p))),
                        "That uses the rigid inertia J; only Jl moves: ζa = c/(2√(k Jl))."))),
        Question(
            "motor_loop_high", 1, "choice",
            "Predict: with the motor encoder, the target bandwidth is raised to "
            "ωb = {wb_high:g} rad/s (and on, as high as you like). Is the closed loop stable?",
            lambda p: "stable at every bandwidth",
            choices=("stable at every bandwidth", "unstable above some bandwidth",
                     "unstable at every bandwidth"),
            hints=(Hint(lambda p: "unstable above some bandwidth",
                        "With the motor encoder Kp and Kd act as a spring and a damper from the "
                        "motor to the ground: they cannot put energy into the joint."),)),
        Question(
            "where_poles_go", 1, "choice",
            "Predict: as the motor-encoder loop's bandwidth grows without bound, where do two "
            "of its four poles end?",
            lambda p: "at the roots of Jl s² + c s + k",
            choices=("at the roots of Jl s² + c s + k", "at −k/c", "at the origin",
                     "at the roots of Jm Jl s² + c J s + k J"),
            hints=(Hint(lambda p: "at −k/c",
                        "−k/c is the zero of N_q, the load encoder's numerator; the motor "
                        "encoder's poles head for the zeros of N_θ."),
                   Hint(lambda p: "at the roots of Jm Jl s² + c J s + k J",
                        "Those are the free joint's twist-mode poles, where the locus starts; "
                        "it ends at the zeros of N_θ."))),
        Question(
            "load_loop_high", 1, "choice",
            "Predict: now read the load encoder instead, at ωb = {wb_high:g} rad/s, with the "
            "same tuning. Is the closed loop stable?",
            _load_high, choices=("stable", "unstable"),
            hints=(Hint(lambda p: "stable" if _load_high(p) == "unstable" else "unstable",
                        "The load-encoder loop is stable only below its critical bandwidth: "
                        "compare ωb with it (Routh: a1 (a3 a2 − a4 a1) − a3² a0 > 0)."),)),
        Question(
            "critical_bw", 2, "number",
            "Find the critical bandwidth ωc of the load-encoder loop (ζc = {zeta_c:g}): the "
            "target bandwidth above which it is unstable.",
            lambda p: float(critical_bandwidth(_joint(p), "load", p["zeta_c"])), unit="rad/s",
            frequency=True,
            hints=(Hint(lambda p: math.sqrt(p["k"] / p["Jl"]),
                        "That is the antiresonance; the loop turns unstable where a pair of "
                        "roots of the quartic crosses the imaginary axis: find where "
                        "a1 (a3 a2 − a4 a1) − a3² a0 changes sign, by bisection."),
                   Hint(lambda p: p["c"] / (2.0 * p["zeta_c"] * _mu(p)),
                        "That is the light-damping estimate c/(2 ζc μ); find the exact "
                        "crossing, by bisection on the Routh condition or on the roots."))),
    ),
)
