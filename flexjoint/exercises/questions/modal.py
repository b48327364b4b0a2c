"""Sheet 03, *Common motion and elastic oscillation*: the mean angle, the twist, ωn, δ_eq.

The lesson's Exercise 2 (release the spring: questions ``release_theta_ddot``
… ``half_q``), then what stays fixed, the relative equilibrium under a motor
torque and a load (and, marked by hand, why the load lags), rebuilding the two
angles from the two modes, and a plot of the release made with them (marked by
hand).
"""

from __future__ import annotations

import math

import numpy as np

from ...core.exact import solve
from ...core.model import Joint, initial_accelerations
from .base import INERTIA_RANGES, PER_CALL, TOTAL_NOT_REDUCED, Hint, Question, Sheet, doubled


def _joint(p):
    return Joint(k=p["k"], Jm=p["Jm"], Jl=p["Jl"])


def _free(p, t):
    return solve(_joint(p), t, theta0=p["theta0"])


def _half_period(p):
    return _free(p, _joint(p).period / 2)


def _swapped_half(p):
    """Reconstruction with the inertia weights swapped (a classic mistake)."""
    r = _half_period(p)
    J = p["Jm"] + p["Jl"]
    alpha, d = float(r.mean_angle), float(r.twist)
    return alpha + p["Jm"] / J * d, alpha - p["Jl"] / J * d


def _forced(p, t, u, load):
    return solve(_joint(p), t, u=u, load=load)


def _fixed(p):
    """What stays fixed when u2 and load2 are applied from rest, untwisted (or the release)."""
    t = np.linspace(0.0, 1.0, 21)
    r = _free(p, t) if p["u2"] == p["load2"] == 0.0 else _forced(p, t, p["u2"], p["load2"])
    spans = {"motor angle": np.ptp(r.theta), "load angle": np.ptp(r.q), "twist": np.ptp(r.twist),
             "mean angle": np.ptp(r.mean_angle)}
    still = [name for name, span in spans.items() if span < 1e-12]
    return still[0] if still else "none"


def _fixed_text(p):
    if p["u2"] == p["load2"] == 0.0:
        return "Predict: which quantity stays fixed during this free release?"
    return ("Predict: from rest and untwisted, the motor torque u = {u2:g} N m and the load "
            "τl = {load2:g} N m are switched on together. Which quantity stays fixed while the "
            "joint moves?").format(**p)


def _scenario(p, rng):
    """Half of the class balances the torques (the mean angle stays put), half does not."""
    u2 = p["u"]
    return {"u2": u2,
            "load2": u2 if rng.random() < 0.5 else round(u2 / 2, 10)}


def _twist_eq(p, u, load):
    return float(_forced(p, 0.0, u, load).relative_equilibrium_twist)


def _lag_rubric(p):
    """What a full answer to ``why_lag`` says, with this variant's numbers."""
    J = p["Jm"] + p["Jl"]
    tau = p["Jl"] * p["u"] / J
    return ("Only the spring pushes the load, so it must carry the torque that gives Jl its "
            f"share of the common acceleration: τs = Jl u/(Jm + Jl) = {tau:.4g} N m. A spring "
            "transmits torque only when it is twisted, so the motor runs ahead of the load by "
            f"δ_eq = τs/k = {_twist_eq(p, p['u'], 0.0):.4g} rad. A stiffer spring needs less "
            "twist for the same torque: the lag shrinks as 1/k (a heavier load takes a larger "
            "share of u and lags more). 2 points: the spring must accelerate the load, torque "
            "needs twist, and the lag goes as 1/k; 1 point: one of these, or the right "
            "direction without the reason.")


def _plot_rubric(p):
    """What a full answer to ``release_plot`` shows, with this variant's numbers."""
    J = p["Jm"] + p["Jl"]
    alpha = p["Jm"] * p["theta0"] / J
    swing_theta, swing_q = p["Jl"] / J * p["theta0"], p["Jm"] / J * p["theta0"]
    return (f"θ and q oscillate in antiphase about the constant mean angle α = Jm θ0/(Jm + Jl) "
            f"= {alpha:.4g} rad with the period {_joint(p).period:.4g} s: θ between "
            f"{alpha - swing_theta:.4g} and {alpha + swing_theta:.4g} rad, q between "
            f"{alpha - swing_q:.4g} and {alpha + swing_q:.4g} rad (the light motor swings "
            f"Jl/Jm = {p['Jl'] / p['Jm']:.3g} times as far as the load); two periods shown, axes "
            "labelled with units, a legend. 2 points: the curves right and labelled; 1 point: "
            "the curves right but unlabelled, or labelled with the weights swapped.")


SHEET = Sheet(
    id="03_modal",
    title="Common motion and elastic oscillation",
    lesson="notebooks/03_modal_decomposition.ipynb",
    defaults=dict(theta0=0.1, k=8.0, u=0.5, load=0.2, Jm=0.02, Jl=0.08, u2=0.0, load2=0.0),
    ranges=dict(theta0=(0.05, 0.15, 0.005), k=(5.0, 16.0, 0.1), u=(0.3, 0.8, 0.01),
                load=(0.1, 0.6, 0.01), **INERTIA_RANGES),
    scaled=("k",),
    info=dict(theta0=("rad", "initial motor coordinate (q0 = 0, both at rest)"),
              k=("N m/rad", "stiffness"),
              Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia"),
              u=("N m", "a constant motor torque for the later questions"),
              load=("N m", "a signed load torque τl for the later questions (the load feels −τl)"),
              u2=("N m", "motor torque of the 'what stays fixed' question"),
              load2=("N m", "load torque of the 'what stays fixed' question")),
    variant=_scenario,
    questions=(
        Question(
            "release_theta_ddot", 1, "number",
            "Release the spring: k = {k:g} N m/rad, no damping or external torques, θ = "
            "{theta0:g} rad, q = 0, both at rest (inertias Jm and Jl as in the setup cell). "
            "What is the motor's initial acceleration?",
            lambda p: initial_accelerations(_joint(p), theta0=p["theta0"])[0],
            unit="rad/s²",
            hints=(Hint(lambda p: -p["k"] * p["theta0"] / p["Jl"],
                        "You divided by Jl; the motor equation is Jm θ̈ = u − τs."),
                   Hint(lambda p: p["k"] * p["theta0"] / p["Jm"],
                        "The sign is flipped: the twisted spring pulls the motor back."))),
        Question(
            "release_q_ddot", 1, "number",
            "And the load's initial acceleration?",
            lambda p: initial_accelerations(_joint(p), theta0=p["theta0"])[1],
            unit="rad/s²",
            hints=(Hint(lambda p: p["k"] * p["theta0"] / p["Jm"],
                        "You divided by Jm; the load equation is Jl q̈ = τs − τl."),
                   Hint(lambda p: -p["k"] * p["theta0"] / p["Jl"],
                        "The sign is flipped: the twisted spring pushes the load forward."))),
        Question(
            "release_energy", 1, "number",
            "What is the total energy of the release? (It stays constant without damping.)",
            lambda p: float(_free(p, 0.0).initial_energy), unit="J",
            hints=(doubled(lambda p: float(_free(p, 0.0).initial_energy)),)),
        Question(
            "omega_n", 1, "number",
            "What is the angular natural frequency ωn of the twist?",
            lambda p: _joint(p).natural_frequency, unit="rad/s", frequency=True,
            hints=(Hint(lambda p: math.sqrt(p["k"] / p["Jm"]),
                        "You used Jm; the twist oscillates with the reduced inertia "
                        "μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: math.sqrt(p["k"] / p["Jl"]),
                        "You used Jl; the twist oscillates with the reduced inertia "
                        "μ = Jm Jl/(Jm + Jl), smaller than either."),
                   Hint(lambda p: math.sqrt(p["k"] / (p["Jm"] + p["Jl"])), TOTAL_NOT_REDUCED))),
        Question(
            "period", 1, "number",
            "What is the period of the elastic oscillation?",
            lambda p: _joint(p).period, unit="s", partial=0.5,
            hints=(Hint(lambda p: 1.0 / _joint(p).natural_frequency,
                        "That is 1/ωn; the period is 2π/ωn (ωn is in rad/s)."),
                   Hint(lambda p: _joint(p).natural_frequency_hz,
                        "That is the frequency in Hz, not the period."))),
        Question(
            "half_theta", 1, "number",
            "Where is the motor after half an elastic period?",
            lambda p: float(_half_period(p).theta), unit="rad",
            hints=(Hint(lambda p: _swapped_half(p)[0],
                        "The Jm and Jl weights are swapped: θ = α + Jl/(Jm + Jl)·δ — the "
                        "light motor swings the most."),
                   Hint(lambda p: float(_half_period(p).twist) * p["Jl"] / (p["Jm"] + p["Jl"]),
                        "You left out the mean angle α, which stays at its initial value."))),
        Question(
            "half_q", 1, "number",
            "Where is the load after half an elastic period?",
            lambda p: float(_half_period(p).q), unit="rad",
            hints=(Hint(lambda p: _swapped_half(p)[1],
                        "The Jm and Jl weights are swapped: q = α − Jm/(Jm + Jl)·δ."),
                   Hint(lambda p: -float(_half_period(p).twist) * p["Jm"] / (p["Jm"] + p["Jl"]),
                        "You left out the mean angle α, which stays at its initial value."))),
        Question(
            "fixed_quantity", 1, "choice", _fixed_text, _fixed,
            choices=("motor angle", "load angle", "twist", "mean angle", "none"),
            synonyms=(("mean", "mean angle"), ("alpha", "mean angle"), ("α", "mean angle"),
                      ("nothing", "none"), ("common angle", "mean angle")),
            hints=(Hint(lambda p: "mean angle" if _fixed(p) == "none" else "none",
                        "Add the two equations: J α̈ = u − τl, whatever the coupling does. The "
                        "mean angle stays put only if u = τl (and it starts at rest)."),
                   Hint(lambda p: "twist",
                        "The twist oscillates: the spring starts untwisted (or twisted) and "
                        "the torques on the two sides differ."))),
        Question(
            "twist_eq", 1, "number",
            "Now apply a constant motor torque u = {u:g} N m with no load (still k = {k:g} "
            "N m/rad). About which twist does the joint oscillate?",
            lambda p: _twist_eq(p, p["u"], 0.0), unit="rad",
            hints=(Hint(lambda p: p["u"] / p["k"],
                        "u/k is the twist of a static hold; here the whole joint accelerates, "
                        "so only the share Jl/(Jm + Jl) of u twists the spring."),
                   Hint(lambda p: p["Jm"] * p["u"] / ((p["Jm"] + p["Jl"]) * p["k"]),
                        "The Jm and Jl weights are swapped: δ_eq = Jl u / ((Jm + Jl) k)."))),
        Question(
            "common_acc", 1, "number",
            "And the common (mean) acceleration?",
            lambda p: float(_forced(p, 0.0, p["u"], 0.0).common_acceleration), unit="rad/s²",
            hints=(Hint(lambda p: p["u"] / p["Jm"],
                        "You divided by Jm; the mean angle moves with the total inertia Jm + Jl."),
                   Hint(lambda p: p["u"] * (p["Jm"] + p["Jl"]) / (p["Jm"] * p["Jl"]),
                        "You divided by μ; the mean angle moves with the total inertia Jm + Jl."))),
        Question(
            "why_lag", 2, "manual",
            "Explain in two or three sentences: while the motor torque u = {u:g} N m "
            "accelerates the joint, why does the load lag the motor by the twist δ_eq you "
            "found? Would a stiffer spring make the lag larger or smaller?",
            _lag_rubric, manual="text"),
        Question(
            "twist_eq_both", 1, "number",
            "Keep u = {u:g} N m and add the load τl = {load:g} N m. About which twist does the "
            "joint oscillate now?",
            lambda p: _twist_eq(p, p["u"], p["load"]), unit="rad",
            hints=(Hint(lambda p: (p["Jl"] * p["u"] - p["Jm"] * p["load"])
                        / ((p["Jm"] + p["Jl"]) * p["k"]),
                        "The load's sign is flipped: a load that holds the load back *adds* to "
                        "the twist, δ_eq = (Jl u + Jm τl) / ((Jm + Jl) k)."),
                   Hint(lambda p: (p["Jm"] * p["u"] + p["Jl"] * p["load"])
                        / ((p["Jm"] + p["Jl"]) * p["k"]),
                        "The weights are swapped: u is weighted by Jl and τl by Jm."),
                   Hint(lambda p: (p["u"] - p["load"]) / p["k"],
                        "(u − τl)/k mixes the two modes: u − τl accelerates the mean angle; the "
                        "twist feels Jl u + Jm τl shared over Jm + Jl."),
                   Hint(lambda p: _twist_eq(p, p["u"], 0.0),
                        "That is the twist without the load; the load twists the spring "
                        "further."))),
        Question(
            "modal_angles", 2, "function",
            "Write the way back from the two modes to the two angles: given the mean angle α, "
            "the twist δ and the inertias, return the motor coordinate θ and the load angle q.",
            lambda p: (lambda alpha, twist, Jm, Jl:
                       [alpha + Jl / (Jm + Jl) * twist, alpha - Jm / (Jm + Jl) * twist]),
            unit="rad", signature="modal_angles(alpha, twist, Jm, Jl)",
            returns="[theta, q] in rad",
            inputs=lambda p: [(p["theta0"] * p["Jm"] / (p["Jm"] + p["Jl"]), -p["theta0"],
                               p["Jm"], p["Jl"]),
                              (0.02, -0.1, 0.02, 0.08), (0.5, 0.2, 0.05, 0.05),
                              (-1.0, 0.03, 0.1, 0.3)], partial=PER_CALL,
            hints=(Hint(lambda p: (lambda a, d, Jm, Jl: [a + Jm / (Jm + Jl) * d,
                                                         a - Jl / (Jm + Jl) * d]),
                        "The weights are swapped: θ = α + Jl/(Jm + Jl)·δ, q = α − Jm/(Jm + Jl)·δ "
                        "(the light side swings the most)."),
                   Hint(lambda p: (lambda a, d, Jm, Jl: [a + d / 2, a - d / 2]),
                        "Equal halves hold only for equal inertias; weight by Jl/(Jm + Jl) and "
                        "Jm/(Jm + Jl)."))),
        Question(
            "release_plot", 2, "manual",
            "Use your `modal_angles` to plot the release (θ = {theta0:g} rad, q = 0, both at "
            "rest, no damping) over two elastic periods: the motor coordinate θ(t), the load "
            "angle q(t) and the mean angle α, with the twist δ(t) = θ0 cos ωn t. Label the axes "
            "with their units and add a legend.",
            _plot_rubric, manual="figure"),
    ),
)
