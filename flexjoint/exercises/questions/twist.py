"""Sheet 02, *Twist under load*: hold a load at two stiffnesses, the balanced start, an imposed twist.

The lesson's Exercise 1 (questions ``hold_u`` … ``stiff_energy``), then the
balanced start that overshoots its equilibrium and a released twist that a
stiffer spring does not shrink.
"""

from __future__ import annotations

import math

from ...core.exact import solve
from ...core.model import Joint, static_hold
from .base import PER_CALL, Hint, Question, Sheet, doubled


def _joint(p, k=None):
    return Joint(k=p["k"] if k is None else k, Jm=p["Jm"], Jl=p["Jl"])


def _hold(p, k=None):
    return static_hold(_joint(p, k), p["load"])


def _balanced(p, t):
    return solve(_joint(p), t, u=p["load"], load=p["load"])


def _balanced_peak(p):
    """The twist at its first turning point, from the exact solution (half a period)."""
    return float(_balanced(p, _joint(p).period / 2).twist)


def _swing(p):
    """How far the released twist swings to the other side with the stiffer spring, rad."""
    j = _joint(p, p["k2"])
    return float(abs(solve(j, j.period / 2, theta0=p["twist0"]).twist))


def _load_sign(p, rng):
    """A third of the class holds a load that pushes forward (a negative load parameter)."""
    return {"load": -p["load"]} if rng.random() < 1 / 3 else {}


def _first_move(p):
    # Just after the start the spring is still untwisted: the load feels only -load.
    q_ddot0 = float(_balanced(p, 0.0).q_ddot)
    return "backward" if q_ddot0 < 0 else "forward"


SHEET = Sheet(
    id="02_twist_under_load",
    title="Twist under load",
    lesson="notebooks/02_twist_under_load.ipynb",
    defaults=dict(load=0.5, k=8.0, Jm=0.02, Jl=0.08, twist0=0.1),
    ranges=dict(load=(0.2, 1.0, 0.01), k=(4.0, 14.0, 0.1), twist0=(0.02, 0.2, 0.002)),
    info=dict(load=("N m", "signed load torque τl (the load feels −τl)"),
              k=("N m/rad", "stiffness"), k2=("N m/rad", "the doubled stiffness"),
              Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia"),
              twist0=("rad", "an imposed twist for the last questions")),
    derived=lambda p: {"k2": 2.0 * p["k"]},
    variant=_load_sign,
    questions=(
        Question(
            "hold_u", 1, "number",
            "The joint holds a load τl = {load:g} N m at rest, with k = {k:g} N m/rad. What "
            "reflected motor torque u does the hold need?",
            lambda p: _hold(p).u, unit="N m",
            hints=(Hint(lambda p: -_hold(p).u,
                        "The sign of τl is flipped: a positive load parameter applies −τl to "
                        "the load, so the motor must supply +τl through the spring."),)),
        Question(
            "hold_twist", 1, "number",
            "What twist does the spring need to hold it?",
            lambda p: _hold(p).twist, unit="rad",
            hints=(Hint(lambda p: -_hold(p).twist,
                        "The sign of τl is flipped: the spring must supply the torque τl on "
                        "the load, so the twist θ − q has the sign of τl."),
                   Hint(lambda p: p["load"] * p["k"], "You multiplied by k; twist = τl / k."))),
        Question(
            "hold_energy", 1, "number",
            "How much energy does the twisted spring store?",
            lambda p: _hold(p).spring_energy, unit="J",
            hints=(doubled(lambda p: _hold(p).spring_energy),
                   Hint(lambda p: 0.5 * p["k"] * abs(_hold(p).twist),
                        "The twist is not squared: E = ½ k δ²."))),
        Question(
            "stiff_twist", 1, "number",
            "Now double the stiffness to k2 = {k2:g} N m/rad, same load. What twist holds it?",
            lambda p: _hold(p, p["k2"]).twist, unit="rad",
            hints=(Hint(lambda p: _hold(p).twist, "That is the twist at k = {k:g}; use the "
                                                  "doubled stiffness."),)),
        Question(
            "stiff_energy", 1, "number",
            "And the spring energy at k2 = {k2:g} N m/rad?",
            lambda p: _hold(p, p["k2"]).spring_energy, unit="J",
            hints=(doubled(lambda p: _hold(p, p["k2"]).spring_energy),
                   Hint(lambda p: _hold(p).spring_energy,
                        "That is the energy at the old stiffness."))),
        Question(
            "stiff_effect", 1, "choice",
            "At a fixed load, what does doubling the stiffness do to the hold's twist and "
            "spring energy?",
            lambda p: ("both halve" if math.isclose(
                _hold(p, p["k2"]).spring_energy / _hold(p).spring_energy, 0.5) else "neither"),
            choices=("both halve", "twist halves, energy quarters", "both double", "neither"),
            hints=(Hint(lambda p: "twist halves, energy quarters",
                        "E = ½ k δ² and k doubled as well: ½ (2k) (δ/2)² is half the old "
                        "energy."),)),
        Question(
            "balanced_peak", 1, "number",
            "Start untwisted and at rest, with balanced torques u = τl = {load:g} N m and no "
            "damping (k = {k:g} N m/rad). What twist does the joint reach at its turning point, "
            "farthest from zero (with its sign)?",
            _balanced_peak, unit="rad",
            hints=(Hint(lambda p: _hold(p).twist,
                        "That is the equilibrium twist; starting from zero the undamped twist "
                        "overshoots it, to twice as far."),)),
        Question(
            "balanced_first", 1, "choice",
            "Predict: in that balanced start, which way does the load move first?",
            _first_move, choices=("forward", "backward", "neither"),
            synonyms=(("positive", "forward"), ("negative", "backward")),
            hints=(Hint(lambda p: "neither",
                        "The torques balance only once the spring is twisted. At the start the "
                        "spring carries nothing, so the load feels −τl alone."),
                   Hint(lambda p: "forward" if _first_move(p) == "backward" else "backward",
                        "At the start the spring is untwisted: the load feels only −τl, and "
                        "moves the way −τl points before the motor has twisted the spring."))),
        Question(
            "imposed_twist", 1, "number",
            "Predict, then compute: no load now. The joint is twisted by δ0 = {twist0:g} rad and "
            "released from rest, undamped, with the doubled stiffness k2 = {k2:g} N m/rad. How far "
            "does the twist swing to the other side (its magnitude)?",
            _swing, unit="rad",
            hints=(Hint(lambda p: p["twist0"] / 2,
                        "A stiffer spring holds a *load* with less twist, but it does not "
                        "shrink a twist you impose: released, it swings faster through the "
                        "same amplitude."),
                   Hint(lambda p: p["twist0"] * math.sqrt(2.0),
                        "The frequency grows with √k; the amplitude of a release from rest does "
                        "not change."))),
        Question(
            "hold", 2, "function",
            "Write the static hold as a function: for a signed load τl and stiffness k, return "
            "the reflected motor torque, the twist and the spring energy of the hold.",
            lambda p: (lambda load, k: [load, load / k, load * load / (2 * k)]),
            unit="N m, rad, J", signature="hold(load, k)",
            returns="[u, twist, spring_energy] in N m, rad and J",
            inputs=lambda p: [(p["load"], p["k"]), (0.5, 8.0), (-0.3, 12.0), (0.8, 5.5),
                              (0.0, 10.0)], partial=PER_CALL,
            hints=(Hint(lambda p: (lambda load, k: [-load, -load / k, load * load / (2 * k)]),
                        "The sign of τl is flipped: u = τl and δ = τl / k."),
                   Hint(lambda p: (lambda load, k: [load, load / k, load * load / k]),
                        "The spring energy has a factor ½: E = ½ k δ² = τl² / (2k)."),
                   Hint(lambda p: (lambda load, k: [load, load * k, 0.5 * k * (load * k) ** 2]),
                        "You multiplied by k; the hold's twist is τl / k."))),
    ),
)
