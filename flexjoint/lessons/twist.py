"""Lesson 02, ``notebooks/02_twist_under_load.ipynb``: holding a load with a twisted spring.

Its figure (an old twist after the stiffness changes) and its panel (the hold).
The sheet's questions: :mod:`flexjoint.exercises.questions.twist`.
"""

from __future__ import annotations

import numpy as np

from ..core.exact import solve
from ..core.model import Joint, static_hold
from ..core.readouts import fmt
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, slider
from .browser import live_panel
from .common import angle_plot, time_grid, twist_plot

__all__ = ["restart_chart", "panel_view", "panel"]

def restart_chart(load: float = 0.5, k_old: float = 8.0, k_new: float = 16.0, *,
                  c: float = 0.2, duration: float = 1.0) -> Chart:
    """Why an old twist is not an equilibrium after the stiffness changes.

    Both experiments hold `load` with ``u = load`` and start at rest with the
    twist ``load / k_old`` that holds it at `k_old`.

    Parameters
    ----------
    load : float, default 0.5
        Signed load torque, N m (also the motor torque ``u``).
    k_old, k_new : float, default 8.0, 16.0
        Stiffness the initial twist was set for, and the new stiffness, N m/rad.
    c : float, default 0.2
        Coupling damping, N m s/rad.
    duration : float, default 1.0
        Length of the response, s.

    Returns
    -------
    Chart
    """
    t = time_grid(duration)
    old_twist = load / k_old
    held = solve(Joint(k=k_old, c=c), t, theta0=old_twist, u=load, load=load)
    moved = solve(Joint(k=k_new, c=c), t, theta0=old_twist, u=load, load=load)
    return chart([Plot([
        Curve("held", f"k = {fmt(k_old, 0)}: held", t, held.twist, "twist"),
        Curve("moved", f"k = {fmt(k_new, 0)}, same twist", t, moved.twist, "reddish_purple"),
        Curve("new_equilibrium", f"Equilibrium at k = {fmt(k_new, 0)}", t,
              moved.relative_equilibrium_twist, "reference", dashed=True)],
        "Time (s)", "Twist (rad)")],
        f"Starting from the {fmt(old_twist, 4)} rad twist that holds {fmt(load, 2)} N m at "
        f"k = {fmt(k_old, 0)}, the joint stays put; at k = {fmt(k_new, 0)} the same twist "
        f"rings down towards the new equilibrium {fmt(moved.relative_equilibrium_twist, 5)} rad.")


def panel_view(load: float = 0.5, k: float = 8.0, *, c: float = 0.2) -> View:
    """Lesson 2: the static hold and the balanced-torques start from zero twist.

    Parameters
    ----------
    load : float, default 0.5
        Signed load torque, N m; the motor applies ``u = load``.
    k : float, default 8.0
        Stiffness, N m/rad.
    c : float, default 0.2
        Coupling damping, N m s/rad.

    Returns
    -------
    View
        Twist of the start from rest at zero twist against its equilibrium
        (top) and the two angles (bottom); readouts of the static hold.
    """
    joint = Joint(k=k, c=c)
    hold = static_hold(joint, load)
    r = solve(joint, time_grid(), u=load, load=load)
    peak = float(r.twist[np.argmax(np.abs(r.twist))])
    ratio = fmt(peak / hold.twist, 3) if hold.twist != 0 else "n/a"
    return View(
        [twist_plot(r), angle_plot(r)],
        f"Balanced torques of {fmt(load, 2)} N m applied to an untwisted joint at k = "
        f"{fmt(k, 1)} N m/rad: the twist overshoots to {fmt(peak, 4)} rad before settling "
        f"at the static twist {fmt(hold.twist, 5)} rad.",
        [("Holding motor torque u (N m)", fmt(hold.u)),
         ("Static twist δ = τl/k (rad)", fmt(hold.twist)),
         ("Static twist (degrees)", fmt(np.degrees(hold.twist), 3)),
         ("Spring energy at the hold (J)", fmt(hold.spring_energy)),
         ("Peak twist from zero twist (rad)", fmt(peak)),
         ("Peak / static twist", ratio),
         ("Twist at 0.1 s from zero twist (rad)", fmt(r(0.1).twist))])


def panel() -> LivePanel:
    """Lesson 2's panel: sliders for the load torque and the stiffness."""
    return live_panel(panel_view, {
        "load": slider("load τl", 0.5, -1.0, 1.0, 0.05, "N m"),
        "k": slider("k", 8.0, 2.0, 32.0, 0.5, "N m/rad")},
        title="Twist under load: hold it still, or start from zero twist")
