"""Lesson 06, ``notebooks/06_numerical_check.ipynb``: RK4 against the exact solution.

Its figures (convergence, agreement with ``solve_ivp``) and its panel (the RK4 step).
The sheet's questions: :mod:`flexjoint.exercises.questions.numerical`.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.numeric import (
    RK4_STEP_COUNTS,
    fitted_order,
    rk4_study,
    simulate,
    solve_ivp_state,
)
from ..core.presets import preset
from ..core.readouts import fmt, order_bound
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, choice
from .browser import live_panel
from .common import order_reference, short

__all__ = ["rk4_convergence_figure", "agreement_figure", "RK4_PANEL_STEPS", "panel_view",
           "panel"]

def rk4_convergence_figure(joint, duration=0.1, counts=RK4_STEP_COUNTS, **initial) -> Chart:
    """Lesson 6: RK4's error against its step on log-log axes.

    Parameters
    ----------
    joint : flexjoint.Joint
    duration : float, default 0.1
        End time, s.
    counts : sequence of int, default :data:`flexjoint.core.numeric.RK4_STEP_COUNTS`
        Numbers of RK4 steps over `duration`.
    **initial
        Initial state and torques, as for :func:`flexjoint.simulate`.

    Returns
    -------
    Chart
        Twist and load-angle errors at `duration` (rad) against the step (s),
        with a dashed slope-4 reference.
    """
    study = rk4_study(joint, duration, counts, **initial)
    h = study["step"]
    curves = [Curve("twist_error", "twist error", h, study["twist_error"], "twist", marker="o"),
              Curve("q_error", "load angle error", h, study["q_error"], "load", marker="x"),
              Curve("slope4", "slope 4", h, order_reference(h, study["twist_error"]), "black",
                    dashed=True)]
    desc = (f"RK4 error at t = {short(duration)} s against the exact solution, on log-log axes: "
            f"the twist error falls along a slope of "
            f"{fmt(fitted_order(h, study['twist_error']), 2)}, and the last halving of the "
            f"step divides it by {fmt(study['ratio'][-1], 1)} (fourth order predicts 16).")
    return chart([Plot(curves, "RK4 step h (s)", f"Error at {short(duration)} s (rad)",
                       xscale="log", yscale="log")], desc, height=3.4)


def agreement_figure(preset_name="damped", duration=1.0, h=1e-4) -> Chart:
    """Lesson 6: RK4, scipy's solve_ivp and the exact twist of one preset.

    Parameters
    ----------
    preset_name : str, default "damped"
        A key of :data:`flexjoint.PRESETS`.
    duration : float, default 1.0
        End time, s (a whole number of steps `h`).
    h : float, default 1e-4
        RK4 step, s.

    Returns
    -------
    Chart
        Top: the exact twist (rad) with RK4 and solve_ivp points; bottom: the
        largest |RK4 - exact| and |solve_ivp - exact| twist so far (rad), log scale.
    """
    p = preset(preset_name)
    initial = dict(theta0=p.twist, u=p.u, load=p.load)
    rk4 = simulate(p.joint, duration, h=h, **initial)
    t = rk4.t
    exact = p.solve(t)
    ivp = solve_ivp_state(p.joint, t, **initial)
    ivp_twist = ivp[0] - ivp[1]
    every = max(1, (t.size - 1) // 40)
    # Largest difference so far: a readable envelope of round-off-sized noise.
    worst_rk4 = np.maximum.accumulate(np.abs(rk4.twist - exact.twist))
    worst_ivp = np.maximum.accumulate(np.abs(ivp_twist - exact.twist))
    later = t >= 10 * h
    top = Plot([Curve("exact", "exact", t, exact.twist, "twist"),
                Curve("rk4", "RK4", t[::every], rk4.twist[::every], "load", marker="o"),
                Curve("ivp", "solve_ivp", t[::every], ivp_twist[::every], "mean", marker="x")],
               "Time (s)", "Twist (rad)")
    bottom = Plot([Curve("d_rk4", "RK4", t[later], worst_rk4[later], "load"),
                   Curve("d_ivp", "solve_ivp", t[later], worst_ivp[later], "mean")],
                  "Time (s)", "Largest |difference| (rad)", yscale="log")
    desc = (f"{p.title} over {short(duration)} s: RK4 with h = {short(h)} s and scipy's "
            f"solve_ivp lie on the exact twist (top); the largest differences so far (bottom) "
            f"stay {order_bound(worst_rk4[-1])} rad and {order_bound(worst_ivp[-1])} rad.")
    return chart([top, bottom], desc)


def _decades(values) -> tuple[float, float]:
    """Whole decades around the positive `values` (log-axis limits that never clip them)."""
    positive = np.asarray(values, dtype=float)
    positive = positive[positive > 0]
    if positive.size == 0:
        return (1e-16, 1.0)
    lo = 10.0 ** math.floor(math.log10(positive.min()))
    hi = 10.0 ** math.ceil(math.log10(positive.max()))
    return (lo, hi if hi > lo else 10 * lo)


#: RK4 steps offered by lesson 6's slider, s (whole divisions of 0.1 s and 0.5 s).
RK4_PANEL_STEPS = (0.02, 0.01, 0.005, 0.0025, 0.002, 0.001, 0.0005, 0.00025, 0.0001)


def panel_view(h=0.005, duration=0.5) -> View:
    """Lesson 6's panel: RK4's twist error for one step, against the exact solution.

    The experiment is the free release (k = 8 N m/rad, 0.1 rad, at rest).

    Parameters
    ----------
    h : float, default 0.005
        RK4 step, s; `duration` and 0.1 s must be whole numbers of steps.
    duration : float, default 0.5
        Length of the run, s.

    Returns
    -------
    View
        |RK4 - exact| twist (rad, log scale) against time (s); readouts of the
        RK4 and exact twist at 0.1 s, their difference, the largest error of
        the run and the factor by which halving `h` shrinks it.
    """
    p = preset("free")
    run = simulate(p.joint, duration, h=h, theta0=p.twist)
    half = simulate(p.joint, duration, h=h / 2, theta0=p.twist)
    t = run.t
    exact = p.solve(t)
    error = np.abs(run.twist - exact.twist)
    worst = float(error.max())
    worst_half = float(np.abs(half.twist - p.solve(half.t).twist).max())
    i = int(round(0.1 / h))
    later = t > 0.0
    chart_plots = [Plot(
        [Curve("error", "|RK4 − exact| twist", t[later], error[later], "twist")],
        "Time (s)", "Twist error (rad)", yscale="log", cursor=0.1,
        ylim=_decades(error[later]))]
    description = (f"Twist error of RK4 with h = {h:g} s ({run.t.size - 1} steps) on the free "
                   f"release: the largest over {duration:g} s is {worst:.2e} rad.")
    readouts = [
        ("RK4 twist δ at 0.1 s (rad)", fmt(run.twist[i])),
        ("Exact twist δ at 0.1 s (rad)", fmt(exact.twist[i])),
        ("Error at 0.1 s (rad)", f"{error[i]:.2e}"),
        (f"Largest error over {duration:g} s (rad)", f"{worst:.2e}"),
        ("Error shrinks when h is halved by", f"{worst / worst_half:.1f}x"),
    ]
    return View(chart_plots, description, readouts,
                "Fourth order: halving the step should divide the error by about 16.")


def panel(h=0.005) -> LivePanel:
    """Lesson 6: a slider over RK4 steps showing the error against the exact twist.

    Parameters
    ----------
    h : float, default 0.005
        Initial step, s; one of :data:`RK4_PANEL_STEPS`.

    Returns
    -------
    LivePanel
        Control ``h`` (a :func:`choice` slider read out as ``0.005 s``); view
        :func:`panel_view`.
    """
    if h not in RK4_PANEL_STEPS:
        raise ValueError(f"h (s) must be one of {RK4_PANEL_STEPS}, got {h!r}")
    return live_panel(panel_view, {"h": choice("h", h, RK4_PANEL_STEPS, "s")},
                      title="RK4 step and its error")
