"""Sheet 04, *Damping regimes*: ζ, critical damping, naming a regime, what the damper cannot touch.

Variants spread the damping over all four regimes -- undamped, underdamped,
critical, overdamped -- so a class does not share one answer: a variant
first picks the regime, then a damping coefficient on the 0.05 N m s/rad grid
that has it. Critical damping needs c = 2√(kμ) exactly, so those variants
take the course inertias and a stiffness for which that is a grid value
(k = 10 or 22.5 N m/rad: c_crit = 0.8 or 1.2 N m s/rad); the others draw
the inertias too (:data:`~flexjoint.exercises.questions.base.INERTIA_RANGES`).
"""

from __future__ import annotations

import math

from ...core.exact import solve
from ...core.model import Joint
from .base import (
    COURSE_INERTIAS,
    INERTIA_RANGES,
    PER_CALL,
    TOTAL_NOT_REDUCED,
    Hint,
    Question,
    Sheet,
)

REGIMES = ("undamped", "underdamped", "critical", "overdamped")

#: Stiffnesses (N m/rad) whose critical damping is a multiple of 0.05 with Jm = 0.02, Jl = 0.08.
CRITICAL_K = (10.0, 22.5)


def _joint(p, c=None):
    return Joint(k=p["k"], c=p["c"] if c is None else c, Jm=p["Jm"], Jl=p["Jl"])


def _mu(p):
    return p["Jm"] * p["Jl"] / (p["Jm"] + p["Jl"])


def _c_crit(p):
    return 2.0 * math.sqrt(p["k"] * _mu(p))


def _on_grid(rng, lo, hi, step=0.05):
    """A multiple of `step` strictly between lo and hi, or None when there is none."""
    first, last = math.floor(lo / step + 1e-9) + 1, math.ceil(hi / step - 1e-9) - 1
    if first > last:
        return None
    return round(step * int(rng.integers(first, last + 1)), 10)


def _regimes(p, rng):
    """Pick the regime of c (and of the heavier c2), then damping values that have it."""
    regime = REGIMES[int(rng.choice(4, p=[0.15, 0.4, 0.2, 0.25]))]
    if regime == "critical":  # the course inertias, whose critical damping is on the grid
        p["Jm"], p["Jl"] = COURSE_INERTIAS
        p["k"] = float(CRITICAL_K[int(rng.integers(0, len(CRITICAL_K)))])
    crit = _c_crit(p)
    c = {"undamped": 0.0, "critical": round(crit, 10),
         "underdamped": _on_grid(rng, 0.05, 0.85 * crit),
         "overdamped": _on_grid(rng, 1.15 * crit, 2.5 * crit)}[regime]
    # The heavier damper: still underdamped for some, overdamped for the others.
    c2 = _on_grid(rng, max(c, 0.05), 0.9 * crit) if rng.random() < 0.4 else None
    if c2 is None:
        c2 = _on_grid(rng, max(c, 1.1 * crit), max(c, 1.1 * crit) + 1.5 * crit)
    return {"k": p["k"], "Jm": p["Jm"], "Jl": p["Jl"], "c": c, "c2": c2,
            "c3": _on_grid(rng, 2.0 * crit, 4.0 * crit)}


def _regime_hint(c_of):
    def wrong(p):
        z = _joint(p, c_of(p)).damping_ratio
        if abs(z - 1.0) <= 1e-9:
            return "overdamped"
        return "overdamped" if z < 1 else "underdamped"

    return Hint(wrong, "Compare ζ = c / (2√(kμ)) with 1: below 1 the twist oscillates inside a "
                       "decaying envelope (underdamped), above 1 it creeps back without "
                       "oscillating (overdamped); ζ = 1, to rounding, is critical damping, and "
                       "c = 0 is undamped.")


def _slow_root(p):
    """The slower decay rate |s| of the overdamped twist with the heavy damper c3, 1/s."""
    mu, c, k = _mu(p), p["c3"], p["k"]
    return (c - math.sqrt(c * c - 4.0 * k * mu)) / (2.0 * mu)


def _kept(p):
    """Kinetic energy left in common motion after the damper has stopped the twist, J."""
    J = p["Jm"] + p["Jl"]
    return 0.5 * J * (p["Jm"] * p["spin"] / J) ** 2


SHEET = Sheet(
    id="04_damping",
    title="Damping regimes",
    lesson="notebooks/04_damping_regimes.ipynb",
    defaults=dict(k=8.0, c=0.2, c2=1.5, c3=2.0, spin=2.0, Jm=0.02, Jl=0.08),
    ranges=dict(k=(5.0, 16.0, 0.1), spin=(1.0, 5.0, 0.1), **INERTIA_RANGES),
    scaled=("k",),
    info=dict(k=("N m/rad", "stiffness"), c=("N m s/rad", "coupling damping"),
              c2=("N m s/rad", "a heavier damper"), c3=("N m s/rad", "a heavy damper"),
              spin=("rad/s", "a speed"),
              Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia")),
    variant=_regimes,
    questions=(
        Question(
            "zeta", 1, "number",
            "With k = {k:g} N m/rad and c = {c:g} N m s/rad, what is the damping ratio ζ of the "
            "twist?",
            lambda p: _joint(p).damping_ratio,
            hints=(Hint(lambda p: 2 * _joint(p).damping_ratio,
                        "The factor 2 is missing: ζ = c / (2√(kμ))."),
                   Hint(lambda p: p["c"] / (2 * math.sqrt(p["k"] * p["Jm"])),
                        "You used Jm; the twist mode has the reduced inertia μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: p["c"] / (2 * math.sqrt(p["k"] * (p["Jm"] + p["Jl"]))),
                        TOTAL_NOT_REDUCED))),
        Question(
            "c_critical", 1, "number",
            "Which damping coefficient makes the twist critically damped?",
            _c_crit, unit="N m s/rad",
            hints=(Hint(lambda p: _c_crit(p) / 2, "The factor 2 is missing: c_crit = 2√(kμ)."),
                   Hint(lambda p: 2 * math.sqrt(p["k"] * p["Jm"]),
                        "You used Jm; use the reduced inertia μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: 2 * math.sqrt(p["k"] * (p["Jm"] + p["Jl"])), TOTAL_NOT_REDUCED))),
        Question(
            "regime", 1, "choice",
            "Name the damping regime at c = {c:g} N m s/rad.",
            lambda p: _joint(p).regime, choices=REGIMES,
            synonyms=(("critically damped", "critical"), ("critical damping", "critical"),
                      ("no damping", "undamped"), ("not damped", "undamped")),
            hints=(_regime_hint(lambda p: p["c"]),)),
        Question(
            "regime_c2", 1, "choice",
            "Name the regime with the heavier damper c2 = {c2:g} N m s/rad.",
            lambda p: _joint(p, p["c2"]).regime, choices=REGIMES,
            synonyms=(("critically damped", "critical"), ("critical damping", "critical")),
            hints=(_regime_hint(lambda p: p["c2"]),)),
        Question(
            "damping_ratio", 2, "function",
            "Write the damping ratio as a function of the four parameters.",
            lambda p: (lambda k, c, Jm, Jl: c / (2 * math.sqrt(k * Jm * Jl / (Jm + Jl)))),
            signature="damping_ratio(k, c, Jm, Jl)", returns="zeta, dimensionless",
            inputs=lambda p: [(p["k"], p["c"], p["Jm"], p["Jl"]), (8.0, 0.2, 0.02, 0.08),
                              (16.0, 1.0, 0.05, 0.05), (2.0, 0.0, 0.1, 0.3), (9.0, 3.0, 0.01, 0.2)],
            partial=PER_CALL,
            hints=(Hint(lambda p: (lambda k, c, Jm, Jl: c / math.sqrt(k * Jm * Jl / (Jm + Jl))),
                        "The factor 2 is missing: ζ = c / (2√(kμ))."),
                   Hint(lambda p: (lambda k, c, Jm, Jl: c / (2 * math.sqrt(k * Jm))),
                        "You used Jm; use μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: (lambda k, c, Jm, Jl: c / (2 * math.sqrt(k * (Jm + Jl)))),
                        TOTAL_NOT_REDUCED))),
        Question(
            "slow_rate", 1, "number",
            "With the heavy damper c3 = {c3:g} N m s/rad the twist is overdamped: μs² + c3 s + k "
            "= 0 has two negative real roots. What is the slower decay rate |s| of the twist?",
            _slow_root, unit="1/s",
            hints=(Hint(lambda p: p["k"] / p["c3"],
                        "k/c is the heavy-damping approximation of the slow root; solve the "
                        "quadratic exactly: |s| = (c − √(c² − 4kμ)) / (2μ)."),
                   Hint(lambda p: (p["c3"] + math.sqrt(p["c3"] ** 2 - 4 * p["k"] * _mu(p)))
                        / (2 * _mu(p)),
                        "That is the fast root; the twist's slow return is set by the smaller "
                        "rate, (c − √(c² − 4kμ)) / (2μ)."))),
        Question(
            "spin_speed", 1, "number",
            "Both inertias spin together at {spin:g} rad/s with no twist and no external "
            "torque, damper c = {c:g} N m s/rad. What is the motor speed one second later?",
            lambda p: float(solve(_joint(p), 1.0, theta_dot0=p["spin"], q_dot0=p["spin"]).theta_dot),
            unit="rad/s",
            hints=(Hint(lambda p: 0.0,
                        "The damper acts on the twist rate θ̇ − q̇ only; a common rotation has "
                        "none, so nothing brakes it."),)),
        Question(
            "kept_energy", 1, "number",
            "Predict: now only the motor spins, at θ̇ = {spin:g} rad/s, the load at rest and no "
            "twist, no external torque, damper c2. When the twist has died out, how much kinetic "
            "energy is left? (E = ½Jα̇² + ½μδ̇² + ½kδ²: the damper can remove only the last two.)",
            _kept, unit="J",
            hints=(Hint(lambda p: 0.0,
                        "The damper stops the twist, not the common motion: the angular "
                        "momentum Jm θ̇ stays, so both end at α̇ = Jm θ̇ / (Jm + Jl)."),
                   Hint(lambda p: 0.5 * p["Jm"] * p["spin"] ** 2,
                        "That is the initial kinetic energy; the damper removes the part in "
                        "the twist, ½μδ̇², and leaves ½Jα̇²."),
                   Hint(lambda p: 0.5 * p["Jm"] * (p["Jm"] * p["spin"] / (p["Jm"] + p["Jl"])) ** 2,
                        "Both inertias end at the common speed: use J = Jm + Jl in ½Jα̇²."))),
    ),
)
