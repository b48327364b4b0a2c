"""Lesson 03, ``notebooks/03_modal_decomposition.ipynb``: the mean angle and the twist.

Its panel: the two coordinates around their mean, and the twist about its centre.
The sheet's questions: :mod:`flexjoint.exercises.questions.modal`.
"""

from __future__ import annotations

from ..core.exact import solve
from ..core.model import Joint
from ..core.readouts import fmt
from ..core.validate import real
from ..view.chart import Plot
from ..view.panel import LivePanel, View, slider
from .browser import live_panel
from .common import angle_plot, over_time, time_grid

__all__ = ["modal_plots", "panel_view", "panel"]

def modal_plots(r, *, cursor: float | None = None) -> list[Plot]:
    """The two coordinates with their mean (top) and the twist about its centre (bottom).

    The mean angle shares the angles' axis and the twist has its own, so a
    running-away alpha never squeezes the twist's oscillation or hides a shift
    of its centre.

    Parameters
    ----------
    r : flexjoint.Response
        Evaluated on a 1-D time grid, s.
    cursor : float, optional
        Time marked by a dotted vertical line, s.

    Returns
    -------
    list of Plot
        Top: keys ``theta``, ``q`` and ``mean`` (alpha, dashed), in rad.
        Bottom: keys ``twist`` and ``equilibrium`` (delta_eq, dashed), in rad.
    """
    return [angle_plot(r, cursor=cursor, mean=True),
            over_time(r, "Twist (rad)", cursor, [
                ("twist", "Twist δ", "twist", "twist", False),
                ("equilibrium", "Centre of the twist δ_eq", "relative_equilibrium_twist",
                 "reference", True)])]


def panel_view(k: float = 8.0, u: float = 0.0, load: float = 0.0, *,
               twist: float = 0.1) -> View:
    """Lesson 3: the two coordinates and the two modal coordinates.

    Parameters
    ----------
    k : float, default 8.0
        Stiffness, N m/rad (no damping, default inertias).
    u : float, default 0.0
        Reflected motor torque, N m.
    load : float, default 0.0
        Signed load torque, N m.
    twist : float, default 0.1
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``, at rest).

    Returns
    -------
    View
        Top: theta, q and their mean angle alpha (rad). Bottom: the twist delta
        and its centre delta_eq on their own axis, so a shift of delta_eq shows.
        Readouts of the modal quantities.
    """
    twist = real(twist, "twist", "rad")
    joint = Joint(k=k)
    r = solve(joint, time_grid(), theta0=twist, u=u, load=load)
    half = r(joint.period / 2)
    return View(
        modal_plots(r),
        f"Top: θ and q with their mean angle α, which moves with acceleration "
        f"{fmt(r.common_acceleration, 3)} rad/s²; bottom: the twist δ oscillates at "
        f"{fmt(joint.natural_frequency_hz, 3)} Hz about its centre δ_eq = "
        f"{fmt(r.relative_equilibrium_twist, 4)} rad.",
        [("Reduced inertia μ (kg m²)", fmt(joint.reduced_inertia)),
         ("Natural frequency ωn (rad/s)", fmt(joint.natural_frequency)),
         ("Natural frequency (Hz)", fmt(joint.natural_frequency_hz)),
         ("Period (s)", fmt(joint.period)),
         ("Initial mean angle α (rad)", fmt(r(0.0).mean_angle)),
         ("Relative equilibrium δ_eq (rad)", fmt(r.relative_equilibrium_twist)),
         ("Common acceleration (rad/s²)", fmt(r.common_acceleration)),
         ("θ after half a period (rad)", fmt(half.theta)),
         ("q after half a period (rad)", fmt(half.q))])


def panel() -> LivePanel:
    """Lesson 3's panel: sliders for k, u and the load torque."""
    return live_panel(panel_view, {
        "k": slider("k", 8.0, 2.0, 32.0, 0.5, "N m/rad"),
        "u": slider("u", 0.0, -1.0, 1.0, 0.05, "N m"),
        "load": slider("load τl", 0.0, -1.0, 1.0, 0.05, "N m")},
        title="Two coordinates, two modes: common motion and twist")
