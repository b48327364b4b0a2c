"""Sheet 12, *Plan the move*: the flat output, the flexible feedforward, a wrong stiffness."""

from __future__ import annotations

import functools

import numpy as np

from ...core.feedforward import PATH, flat_feedforward, rigid_feedforward
from ...core.model import Joint
from .base import PER_CALL, Hint, Question, Sheet

_P = np.polynomial.polynomial


def _joint(p, k=None):
    return Joint(k=p["k"] if k is None else k, c=p["c"], Jm=p["Jm"], Jl=p["Jl"])


def _s(m, tau):
    """``s^(m)(tau)``, the m-th derivative of the lesson's path, dimensionless."""
    return float(_P.polyval(tau, _P.polyder(PATH, m) if m else PATH))


def _y(p, m, frac):
    """``y^(m)`` at ``t = frac T``, rad/s^m."""
    return p["D"] * _s(m, frac) / p["T"] ** m


def _outcomes(p):
    """The residual twist the flexible and the rigid plan leave on the true joint, rad."""
    return _residuals(p["k"], p["c"], p["Jm"], p["Jl"], p["D"], p["T"], p["ratio"])


def _peaks(p):
    """The rigid and the flexible plan's peak torque, N m."""
    return _peak_torques(p["k"], p["c"], p["Jm"], p["Jl"], p["D"], p["T"])


@functools.lru_cache(maxsize=256)
def _peak_torques(k, c, Jm, Jl, D, T):
    model = Joint(k=k, c=c, Jm=Jm, Jl=Jl)
    return tuple(f(model, D, T).peak_torque for f in (rigid_feedforward, flat_feedforward))


@functools.lru_cache(maxsize=256)
def _residuals(k, c, Jm, Jl, D, T, ratio):
    # Two questions and their hints ask for these of one variant: computed once.
    model = Joint(k=k, c=c, Jm=Jm, Jl=Jl)
    true = model.replace(k=ratio * k)
    return tuple(f(model, D, T).outcome(true).residual_twist
                 for f in (flat_feedforward, rigid_feedforward))


def _better(p):
    flat, rigid = _outcomes(p)
    return "the flexible plan" if flat < rigid else "the rigid plan"


def _torque(terms):
    """A feedforward torque function with the given coefficient rule (the reference or a slip)."""
    def u(t, D, T, k, c, Jm, Jl):
        tau, J = t / T, Jm + Jl
        y2, y3, y4 = (D * _s(m, tau) / T ** m for m in (2, 3, 4))
        return terms(J, k, c, Jm, Jl, y2, y3, y4)
    return u


_FLAT = _torque(lambda J, k, c, Jm, Jl, y2, y3, y4: J * y2 + c * J / k * y3 + Jm * Jl / k * y4)


def _torque_quarter(p):
    j = _joint(p)
    return _FLAT(p["T"] / 4, p["D"], p["T"], j.k, j.c, j.Jm, j.Jl)


def _torque_inputs(p):
    return [(p["T"] / 4, p["D"], p["T"], p["k"], p["c"], p["Jm"], p["Jl"]),
            (0.1, 0.5, 0.3, 8.0, 0.2, 0.02, 0.08), (0.45, 0.5, 0.6, 8.0, 0.2, 0.02, 0.08),
            (0.2, -0.3, 0.4, 12.0, 0.0, 0.03, 0.06), (0.05, 1.0, 0.5, 5.0, 0.5, 0.02, 0.08)]


def _too_soft(p, rng):
    """A third of the class gets a model far too soft, where the rigid plan does better."""
    return {"ratio": float(rng.choice([2.2, 2.5, 3.0]))} if rng.random() < 1 / 3 else {}


SHEET = Sheet(
    id="12_plan_the_move",
    title="Plan the move",
    lesson="notebooks/12_plan_the_move.ipynb",
    defaults=dict(k=8.0, c=0.2, Jm=0.02, Jl=0.08, D=0.5, T=0.3, ratio=1.2),
    ranges=dict(k=(5.0, 16.0, 0.1), c=(0.05, 0.3, 0.01), D=(0.2, 1.0, 0.02), T=(0.2, 0.8, 0.01),
                ratio=(0.7, 1.3, 0.05)),
    info=dict(k=("N m/rad", "stiffness of the model"), c=("N m s/rad", "coupling damping"),
              Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia"),
              D=("rad", "the distance the load moves"), T=("s", "the time the move takes"),
              ratio=("", "true stiffness over the model's")),
    variant=_too_soft,
    questions=(
        Question(
            "load_lead", 1, "number",
            "The load moves by D = {D:g} rad in T = {T:g} s along the flat output y(t) = D s(t/T), "
            "with the lesson's 9th-order path s. The load is not y itself: q = y + (c/k) ẏ. "
            "By how much does it lead y at mid-move, t = T/2?",
            lambda p: p["c"] / p["k"] * _y(p, 1, 0.5), unit="rad",
            hints=(Hint(lambda p: _y(p, 1, 0.5),
                        "That is ẏ itself, in rad/s; the lead is (c/k) ẏ, in rad."),
                   Hint(lambda p: p["c"] / p["k"] * p["D"] * _s(1, 0.5),
                        "ẏ = (D/T) s′(t/T): the chain rule brings a factor 1/T."))),
        Question(
            "twist_quarter", 1, "number",
            "Which twist does the flexible plan need at t = T/4, a quarter of the way?",
            lambda p: p["Jl"] / p["k"] * _y(p, 2, 0.25), unit="rad",
            hints=(Hint(lambda p: _y(p, 2, 0.25) / p["k"],
                        "You divided ÿ by k alone; the spring accelerates the load, k δ ≈ Jl ÿ, "
                        "so δ = ÿ/ωa² with ωa² = k/Jl: use k/Jl in place of k."),
                   Hint(lambda p: (p["Jm"] + p["Jl"]) / p["k"] * _y(p, 2, 0.25),
                        "That uses the rigid inertia J = Jm + Jl; the spring drives the load "
                        "only, so the twist is (Jl/k) ÿ."),
                   Hint(lambda p: p["Jl"] / p["k"] * p["D"] * _s(2, 0.25),
                        "ÿ = (D/T²) s″(t/T): the chain rule brings a factor 1/T²."))),
        Question(
            "torque_quarter", 1, "number",
            "Which motor torque does the flexible feedforward apply at t = T/4?",
            _torque_quarter, unit="N m",
            hints=(Hint(lambda p: (p["Jm"] + p["Jl"]) * _y(p, 2, 0.25),
                        "That is the rigid feedforward J ÿ alone; the flexible joint also needs "
                        "(cJ/k) y⃛ + (Jm Jl/k) y⁽⁴⁾."),
                   Hint(lambda p: _torque_quarter(p) - p["c"] * (p["Jm"] + p["Jl"]) / p["k"]
                        * _y(p, 3, 0.25),
                        "You left out the damper's term (cJ/k) y⃛ (it comes from q = y + (c/k) ẏ)."),
                   Hint(lambda p: _torque_quarter(p) + (p["Jm"] + p["Jl"] - p["Jm"]) * p["Jl"]
                        / p["k"] * _y(p, 4, 0.25),
                        "The fourth-derivative term is (Jm Jl/k) y⁽⁴⁾, the product of the two "
                        "inertias; you used the rigid inertia J where Jm belongs."),
                   Hint(lambda p: _torque_quarter(p) - (1 - 1 / (p["Jm"] + p["Jl"])) * p["Jm"]
                        * p["Jl"] / p["k"] * _y(p, 4, 0.25),
                        "μ/k = Jm Jl/(J k) is J times too small for the fourth-derivative term: "
                        "it is (Jm Jl/k) y⁽⁴⁾."))),
        Question(
            "rigid_peak", 1, "number",
            "The rigid feedforward u = J ÿ moves a rigid body along the same path. What is its "
            "largest torque?",
            lambda p: _peaks(p)[0], unit="N m",
            hints=(Hint(lambda p: p["Jl"] / (p["Jm"] + p["Jl"]) * _peaks(p)[0],
                        "Newton's law for the rigid body moves both inertias: J = Jm + Jl."),
                   Hint(lambda p: _peaks(p)[1],
                        "That is the flexible plan's peak; the rigid one is J ÿ alone, largest "
                        "where y⃛ = 0."))),
        Question(
            "better_plan", 1, "choice",
            "Predict: both plans are made for k = {k:g} N m/rad, but the true stiffness is "
            "{ratio:g} times that. Which plan leaves the smaller twist ringing after the move?",
            _better, choices=("the flexible plan", "the rigid plan", "both the same"),
            hints=(Hint(lambda p: "the flexible plan" if _better(p) != "the flexible plan"
                        else "the rigid plan",
                        "Compare the two plans' ringing on the true joint: the flexible plan "
                        "leaves |r − 1| times the rigid plan's, r the stiffness ratio."),)),
        Question(
            "residual_ratio", 1, "number",
            "On that joint, what is the flexible plan's residual twist amplitude divided by the "
            "rigid plan's?",
            lambda p: _outcomes(p)[0] / _outcomes(p)[1],
            hints=(Hint(lambda p: p["ratio"],
                        "That is the stiffness ratio r itself; what is left is the relative "
                        "stiffness error, |r − 1|."),
                   Hint(lambda p: abs(1 - 1 / p["ratio"]),
                        "The error is relative to the model's stiffness: |k_true/k − 1|."))),
        Question(
            "flat_torque", 2, "function",
            "Write the flexible feedforward torque of a move by D in T along the lesson's path, "
            "at a time t inside the move.",
            lambda p: _FLAT, signature="flat_torque(t, D, T, k, c, Jm, Jl)", unit="N m",
            returns="the motor torque u at t, N m", inputs=_torque_inputs, partial=PER_CALL,
            hints=(Hint(lambda p: _torque(lambda J, k, c, Jm, Jl, y2, y3, y4: J * y2),
                        "That is the rigid feedforward J ÿ; add (cJ/k) y⃛ + (Jm Jl/k) y⁽⁴⁾."),
                   Hint(lambda p: _torque(lambda J, k, c, Jm, Jl, y2, y3, y4:
                                          J * y2 + Jm * Jl / k * y4),
                        "The damper's term (cJ/k) y⃛ is missing."),
                   Hint(lambda p: _torque(lambda J, k, c, Jm, Jl, y2, y3, y4:
                                          J * y2 + c * J / k * y3 + J * Jl / k * y4),
                        "The fourth-derivative term is (Jm Jl/k) y⁽⁴⁾, not (J Jl/k) y⁽⁴⁾."))),
    ),
)
