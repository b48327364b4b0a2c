"""Sheet 06, *The numerical check*: an RK4 step, its error against the exact solution, its order.

Errors are the largest twist error over the whole run, not the error at one
instant: at one instant the error passes through zero as the phase of the
oscillation changes, so a ratio of two such errors can say almost anything;
the largest error over the run gives RK4's order, 4.0–4.1, for every variant
(a variant draws the inertias too, its stiffness scaled so that ωn spans what it
does with the course inertias: the order depends on ωn h; the run's length stays
0.1 s, since with another the largest error's phase can put the order below 4).
Measured this way it is 4.009 at the least, so the order is checked to 4
significant figures: the textbook 4 is accepted only where it is what is
measured, and elsewhere gets the hint to measure it.
"""

from __future__ import annotations

import math

import numpy as np

from ...core.exact import solve
from ...core.model import Joint
from ...core.numeric import simulate
from .base import INERTIA_RANGES, Hint, Part, Question, Sheet


def _joint(p):
    return Joint(k=p["k"], Jm=p["Jm"], Jl=p["Jl"])


def _error(p, h):
    """Largest |RK4 twist − exact twist| over the grid points of a run with step h, rad."""
    run = simulate(_joint(p), p["duration"], theta0=p["theta0"], h=h)
    exact = solve(_joint(p), run.t, theta0=p["theta0"]).twist
    return float(np.max(np.abs(run.twist - exact)))


_steps = ("0.01", "0.005", "0.0025", "0.001")


def _largest_fine_step(p):
    for h in _steps:
        if _error(p, float(h)) < p["tolerance"]:
            return h
    return "none"


def _rk4_reference(p):
    def rk4_step(k, c, state, h):
        j = Joint(k=k, c=c, Jm=p["Jm"], Jl=p["Jl"])
        theta, q, w, v = (float(x) for x in state)
        return simulate(j, h, theta0=theta, q0=q, theta_dot0=w, q_dot0=v, h=h).final.tolist()

    return rk4_step


def _euler(p):
    def euler_step(k, c, state, h):
        theta, q, w, v = state
        tau = k * (theta - q) + c * (w - v)
        return [theta + h * w, q + h * v, w - h * tau / p["Jm"], v + h * tau / p["Jl"]]

    return euler_step


SHEET = Sheet(
    id="06_numerical_check",
    title="The numerical check",
    lesson="notebooks/06_numerical_check.ipynb",
    defaults=dict(k=8.0, theta0=0.1, duration=0.1, h=0.01, h_fine=0.0001, tolerance=1e-7,
                  Jm=0.02, Jl=0.08),
    ranges=dict(k=(5.0, 16.0, 0.1), theta0=(0.05, 0.15, 0.001), **INERTIA_RANGES),
    scaled=("k",),
    info=dict(k=("N m/rad", "stiffness"), theta0=("rad", "initial twist (q0 = 0, both at rest)"),
              Jm=("kg m²", "motor inertia, joint side"), Jl=("kg m²", "load inertia"),
              duration=("s", "length of the run"), h=("s", "coarse RK4 step"),
              h_fine=("s", "the fine step of the lesson's check"),
              tolerance=("rad", "twist error allowed")),
    questions=(
        Question(
            "steps_needed", 1, "number",
            "How many RK4 steps of h = {h_fine:g} s cover a run of {duration:g} s?",
            lambda p: float(simulate(_joint(p), p["duration"], theta0=p["theta0"],
                                     h=p["h_fine"]).t.size - 1),
            rtol=0.0, atol=1e-9,
            hints=(Hint(lambda p: p["duration"] / p["h_fine"] + 1,
                        "That counts the grid points t = 0, h, …, T; there is one step fewer."),)),
        Question(
            "rk4_step", 2, "function",
            "Write one classical RK4 step of the flexible joint with the inertias Jm and Jl of "
            "the setup cell, no motor torque and no load: take the state [θ, q, θ̇, q̇] and "
            "return the state h seconds later.",
            _rk4_reference, unit="rad, rad/s",
            signature="rk4_step(k, c, state, h)",
            returns="the new state [theta, q, theta_dot, q_dot]",
            rtol=1e-7, atol=1e-12,
            inputs=lambda p: [(p["k"], 0.0, [p["theta0"], 0.0, 0.0, 0.0], p["h"]),
                              (8.0, 0.2, [0.1, 0.0, 0.0, 0.0], 0.01),
                              (12.0, 0.5, [0.3, -0.1, 1.0, -2.0], 0.005),
                              (5.0, 0.0, [0.0, 0.0, 1.0, 1.0], 0.02)],
            # the undamped step is the RK4 scheme itself; the damper is one more term
            partial=(Part("no damping, c = 0", (0, 3), 1), Part("with damping", (1, 2), 1)),
            hints=(Hint(_euler,
                        "That is one explicit Euler step; RK4 averages four slopes with "
                        "weights 1, 2, 2, 1 (divided by 6)."),)),
        Question(
            "rk4_error", 1, "number",
            "Run RK4 with h = {h:g} s from θ = {theta0:g} rad, q = 0 at rest, k = {k:g} N m/rad, "
            "no damping, for {duration:g} s. What is the largest difference between its twist "
            "and the exact solution's over the run (absolute value, at RK4's grid points)?",
            lambda p: _error(p, p["h"]), unit="rad", rtol=1e-2, atol=1e-12),
        Question(
            "order", 1, "number",
            "Halve the step to h/2 and measure the largest error again. Estimate the order of "
            "the method, p = log2(error at h / error at h/2).",
            lambda p: math.log2(_error(p, p["h"]) / _error(p, p["h"] / 2)), rtol=5e-4, atol=0.0,
            hints=(Hint(lambda p: _error(p, p["h"]) / _error(p, p["h"] / 2),
                        "That is the error ratio itself; the order is its base-2 logarithm."),
                   Hint(lambda p: 4.0,
                        "4 is the order the theory predicts for RK4; compute p from your two "
                        "measured errors."))),
        Question(
            "fine_enough", 1, "choice",
            "Of the steps 0.01, 0.005, 0.0025 and 0.001 s, which is the largest whose largest "
            "twist error over {duration:g} s is below {tolerance:g} rad?",
            _largest_fine_step, choices=_steps + ("none",),
            hints=(Hint(lambda p: "0.001", "0.001 s is fine enough, but a larger step is too."),)),
        Question(
            "halving_factor", 1, "choice",
            "Predict: RK4's error shrinks like hᵖ with p = 4. If you halve the step, by about "
            "what factor does the largest error shrink?",
            lambda p: "16", choices=("2", "4", "8", "16"),
            hints=(Hint(lambda p: "4",
                        "4 is the order p; the error shrinks by 2ᵖ when h halves."),
                   Hint(lambda p: "2", "That is first order (Euler); RK4 gains 2⁴."))),
    ),
)
