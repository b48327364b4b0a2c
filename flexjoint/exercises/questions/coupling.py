"""Sheet 01, *Two coordinates and the coupling*: the gear, the coupling torque, the two equations."""

from __future__ import annotations

from ...core.model import (
    Joint,
    coupling_torque,
    motor_torque,
    reflect_rotor_inertia,
    rotor_angle,
)
from .base import Hint, Part, Question, Sheet, flipped


def _jm(p):
    return reflect_rotor_inertia(p["J_rotor"], p["N"])


def _tau(p):
    """Coupling torque on the load at the sheet's instant, N m."""
    return float(coupling_torque(Joint(k=p["k"], c=p["c"]), p["twist"], p["twist_rate"]).total)


def _separate_torque(p, rng):
    """Draw the twist rate again until the coupling torque is clearly non-zero, so the
    direction the load starts to move in is never a tie."""
    lo, hi, step = RANGES["twist_rate"]
    while abs(_tau(p)) < 0.05:
        p["twist_rate"] = round(lo + step * int(rng.integers(0, round((hi - lo) / step) + 1)), 10)
    return {"twist_rate": p["twist_rate"]}


RANGES = dict(N=(5.0, 20.0, 1.0), J_rotor=(0.0001, 0.0004, 0.00005), k=(5.0, 16.0, 0.5),
              c=(0.1, 0.4, 0.05), twist=(0.02, 0.08, 0.005), twist_rate=(-1.5, -0.5, 0.1),
              theta=(0.1, 0.9, 0.05), u=(0.2, 1.0, 0.05), spin=(1.0, 5.0, 0.5))

_coupling_inputs = lambda p: [  # noqa: E731
    (p["k"], p["c"], p["twist"], p["twist_rate"]),
    (8.0, 0.2, 0.05, -1.0),
    (12.0, 0.0, -0.03, 2.0),
    (5.0, 0.5, 0.0, 0.4),
    (16.0, 0.1, 0.02, 0.0),
]

SHEET = Sheet(
    id="01_coupling",
    title="Two coordinates and the coupling",
    lesson="notebooks/01_two_coordinates.ipynb",
    defaults=dict(N=10.0, J_rotor=0.0002, Jl=0.08, k=8.0, c=0.2, twist=0.05, twist_rate=-1.0,
                  theta=0.3, u=0.5, spin=3.0),
    ranges=RANGES,
    info=dict(N=("", "gear ratio, rotor turns per joint turn"),
              J_rotor=("kg m²", "physical rotor inertia"),
              Jl=("kg m²", "load inertia"),
              k=("N m/rad", "stiffness"), c=("N m s/rad", "coupling damping"),
              twist=("rad", "twist θ − q at this instant"),
              twist_rate=("rad/s", "twist rate at this instant"),
              theta=("rad", "a motor-coordinate reading, joint side"),
              u=("N m", "a reflected motor torque"),
              spin=("rad/s", "a common speed of both sides")),
    derived=lambda p: {"Jm": _jm(p)},
    variant=_separate_torque,
    questions=(
        Question(
            "Jm_reflected", 1, "number",
            "A rotor of inertia J_rotor = {J_rotor:g} kg m² drives the joint through an "
            "ideal gear of ratio N = {N:g}. What inertia Jm does the motor have on the "
            "joint side?",
            _jm, unit="kg m²",
            hints=(Hint(lambda p: p["N"] * p["J_rotor"],
                        "You multiplied by N once; reflected inertia grows with N² "
                        "(kinetic energy is preserved)."),
                   Hint(lambda p: p["J_rotor"] / p["N"] ** 2,
                        "You divided by N²; seen from the slow joint side, the rotor "
                        "inertia is multiplied by N²."))),
        Question(
            "rotor_angle", 1, "number",
            "Going back through the gear: the motor coordinate reads θ = {theta:g} rad on the "
            "joint side. Through what angle φ has the physical rotor turned?",
            lambda p: float(rotor_angle(p["theta"], p["N"])), unit="rad",
            hints=(Hint(lambda p: p["theta"] / p["N"],
                        "You divided by N; the fast rotor turns N times as far as the joint "
                        "side: φ = N θ."),)),
        Question(
            "rotor_torque", 1, "number",
            "The reflected motor torque is u = {u:g} N m. What torque τ_motor does the physical "
            "motor produce at its shaft?",
            lambda p: float(motor_torque(p["u"], p["N"])), unit="N m",
            hints=(Hint(lambda p: p["u"] * p["N"],
                        "You multiplied by N; the gear multiplies the motor's torque by N on "
                        "its way to the joint, so τ_motor = u / N."),)),
        Question(
            "tau_spring", 1, "number",
            "With k = {k:g} N m/rad and twist δ = {twist:g} rad, what torque does the "
            "spring apply to the load?",
            lambda p: p["k"] * p["twist"], unit="N m",
            hints=(flipped(lambda p: p["k"] * p["twist"]),)),
        Question(
            "tau_total", 1, "number",
            "Add the damper: c = {c:g} N m s/rad and twist rate δ̇ = {twist_rate:g} rad/s. "
            "What total torque does the coupling transmit to the load?",
            _tau, unit="N m",
            hints=(Hint(lambda p: p["k"] * p["twist"] - p["c"] * p["twist_rate"],
                        "The damper's sign is flipped: τs = kδ + cδ̇, and a negative "
                        "twist rate gives a negative damper torque."),
                   Hint(lambda p: p["k"] * p["twist"],
                        "That is the spring part only; add the damper torque cδ̇."),
                   flipped(_tau))),
        Question(
            "theta_ddot", 1, "number",
            "With no motor torque and no load (u = τl = 0), what is the motor's acceleration "
            "θ̈ at this instant? Its inertia is the reflected Jm of your first answer.",
            lambda p: -_tau(p) / p["Jm"], unit="rad/s²", partial=0.5,
            hints=(Hint(lambda p: -_tau(p) / p["Jl"], "You divided by Jl: the motor equation "
                                                      "is Jm θ̈ = u − τs."),
                   Hint(lambda p: -_tau(p) / p["J_rotor"],
                        "You divided by the rotor's own inertia; on the joint side the motor "
                        "has the reflected inertia Jm = N² J_rotor."),
                   Hint(lambda p: _tau(p) / p["Jm"], "The sign is flipped: the coupling torque "
                                                     "pushes the motor back (Jm θ̈ = u − τs)."))),
        Question(
            "q_ddot", 1, "number",
            "And the load's acceleration q̈, with Jl = {Jl:g} kg m²?",
            lambda p: _tau(p) / p["Jl"], unit="rad/s²", partial=0.5,
            hints=(Hint(lambda p: _tau(p) / p["Jm"], "You divided by Jm: the load equation is "
                                                     "Jl q̈ = τs − τl."),
                   Hint(lambda p: -_tau(p) / p["Jl"], "The sign is flipped: the coupling torque "
                                                      "pushes the load forward (Jl q̈ = τs − τl)."))),
        Question(
            "load_start", 1, "choice",
            "Predict before you compute: if the load happens to be at rest at this instant, "
            "which way does it start to move?",
            lambda p: "forward" if _tau(p) > 0 else "backward",
            choices=("forward", "backward", "it stays put"),
            synonyms=(("positive", "forward"), ("negative", "backward")),
            hints=(Hint(lambda p: "backward" if _tau(p) > 0 else "forward",
                        "Work out τs = kδ + cδ̇ first, damper included: the load starts the way "
                        "τs pushes it (Jl q̈ = τs − τl with τl = 0)."),
                   Hint(lambda p: "it stays put",
                        "A load at rest still accelerates: Jl q̈ = τs, and τs is not zero "
                        "here."))),
        Question(
            "common_rotation_torque", 1, "number",
            "Predict: both sides spin together at θ̇ = q̇ = {spin:g} rad/s with no twist. What "
            "torque does the coupling transmit?",
            lambda p: 0.0, unit="N m", rtol=0.0, atol=1e-9,
            hints=(Hint(lambda p: p["c"] * p["spin"],
                        "The damper responds to the twist rate θ̇ − q̇, not to each speed; a "
                        "common rotation has none, so the damper transmits nothing."),
                   Hint(lambda p: p["k"] * p["spin"],
                        "k multiplies the twist, not a speed; with no twist and no twist rate "
                        "the coupling transmits nothing."))),
        Question(
            "coupling_torque", 2, "function",
            "Write the coupling law as a function of stiffness, damping, twist and twist rate. "
            "It is checked on several inputs, including yours (k = {k:g}, c = {c:g}, "
            "δ = {twist:g}, δ̇ = {twist_rate:g}).",
            lambda p: (lambda k, c, twist, twist_rate: k * twist + c * twist_rate),
            unit="N m", signature="coupling_torque(k, c, twist, twist_rate)",
            returns="the torque the coupling applies to the load, in N m",
            inputs=_coupling_inputs,
            # the spring part is right on its own: a student who drops (or flips) the damper
            # term earns it (calls 3 and 5 have c·δ̇ = 0)
            partial=(Part("the spring alone, c·δ̇ = 0", (2, 4), 1),
                     Part("with the damper", (0, 1, 3), 1)),
            hints=(Hint(lambda p: (lambda k, c, d, r: k * d - c * r),
                        "The damper's sign is flipped: τs = k·twist + c·twist_rate."),
                   Hint(lambda p: (lambda k, c, d, r: k * d),
                        "The damper term c·twist_rate is missing."),
                   Hint(lambda p: (lambda k, c, d, r: -(k * d + c * r)),
                        "The sign is flipped: this is the torque on the motor, not on the load."))),
    ),
)
