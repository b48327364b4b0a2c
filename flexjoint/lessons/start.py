"""Lesson 00, ``notebooks/00_start_here.ipynb``: the first slider, the free release read at an instant.
"""

from __future__ import annotations

from ..core.exact import solve
from ..core.model import Joint
from ..core.readouts import fmt
from ..core.validate import real
from ..view.panel import LivePanel, View, slider
from .browser import live_panel
from .common import angle_plot, time_grid, twist_plot

__all__ = ["panel_view", "panel"]

def panel_view(twist: float = 0.1, time: float = 0.1, k: float = 8.0) -> View:
    """Lesson 0: the free release, read at a chosen instant.

    Parameters
    ----------
    twist : float, default 0.1
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``, at rest).
    time : float, default 0.1
        Readout instant, s (the chart's cursor).
    k : float, default 8.0
        Stiffness, N m/rad (no damping, default inertias).

    Returns
    -------
    View
        Twist and angle plots over one second; readouts at `time`.
    """
    twist = real(twist, "twist", "rad")
    time = real(time, "time", "s")
    r = solve(Joint(k=k), time_grid(), theta0=twist)
    at = r(time)
    return View(
        [twist_plot(r, cursor=time), angle_plot(r, cursor=time)],
        f"Free release from a {fmt(twist, 3)} rad twist; the dotted line marks the readout "
        f"time {fmt(time, 2)} s, where the twist is {fmt(at.twist)} rad.",
        [("Motor coordinate θ (rad)", fmt(at.theta)), ("Load angle q (rad)", fmt(at.q)),
         ("Twist δ (rad)", fmt(at.twist)),
         ("Transmitted torque (N m)", fmt(at.transmitted_torque)),
         ("Stored energy (J)", fmt(at.stored_energy))])


def panel() -> LivePanel:
    """Lesson 0's panel: sliders for the initial twist and the readout time."""
    return live_panel(panel_view, {
        "twist": slider("initial twist", 0.1, -0.2, 0.2, 0.01, "rad"),
        "time": slider("readout time", 0.1, 0.0, 1.0, 0.01, "s")},
        title="Free release: move the sliders and watch the readouts follow")
