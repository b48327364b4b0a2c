"""Lesson 01, ``notebooks/01_two_coordinates.ipynb``: the two coordinates, gear reflection and the coupling torque.

Its figures (the free release, the spring and damper parts of the torque) and its panel
(the gear ratio). The sheet's questions: :mod:`flexjoint.exercises.questions.coupling`.
"""

from __future__ import annotations

import numpy as np

from ..core.exact import solve
from ..core.model import Joint, motor_torque, reflect_rotor_inertia, rotor_angle
from ..core.readouts import fmt
from ..core.validate import real
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, slider
from .browser import live_panel
from .common import angle_plot, time_grid, torque_plot, twist_plot

__all__ = ["release_chart", "torque_split_chart", "GEAR_ROTOR_INERTIA", "panel_view", "panel"]

def release_chart(twist: float = 0.1, k: float = 8.0, *, time: float = 0.1,
                  duration: float = 1.0) -> Chart:
    """The free release: twist (top) and the two angles around the mean (bottom).

    Parameters
    ----------
    twist : float, default 0.1
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``, both at rest).
    k : float, default 8.0
        Stiffness, N m/rad (no damping, default inertias).
    time : float, default 0.1
        Time marked by the cursor, s.
    duration : float, default 1.0
        Length of the response, s.

    Returns
    -------
    Chart
    """
    r = solve(Joint(k=k), time_grid(duration), theta0=twist)
    alpha = float(r.mean_angle[0])
    return chart([twist_plot(r, cursor=time), angle_plot(r, cursor=time)],
                 f"Free release from a {fmt(twist, 3)} rad twist at k = {fmt(k, 1)} N m/rad: "
                 f"the twist swings between ±{fmt(abs(twist), 3)} rad while θ and q move in "
                 f"opposite directions around the fixed mean angle {fmt(alpha, 3)} rad.")


def torque_split_chart(k: float = 8.0, c: float = 0.2, twist: float = 0.1, *,
                       time: float = 0.1, duration: float = 1.0) -> Chart:
    """Spring and damper parts of the transmitted torque in a damped release.

    Parameters
    ----------
    k : float, default 8.0
        Stiffness, N m/rad.
    c : float, default 0.2
        Coupling damping, N m s/rad.
    twist : float, default 0.1
        Initial twist, rad.
    time : float, default 0.1
        Time marked by the cursor, s.
    duration : float, default 1.0
        Length of the response, s.

    Returns
    -------
    Chart
    """
    r = solve(Joint(k=k, c=c), time_grid(duration), theta0=twist)
    at = r(time)
    return chart([torque_plot(r, cursor=time)],
                 f"Damped release (k = {fmt(k, 1)} N m/rad, c = {fmt(c, 2)} N m s/rad): the "
                 f"transmitted torque is the spring part plus the damper part; at t = "
                 f"{fmt(time, 2)} s they are {fmt(at.spring_torque)} and "
                 f"{fmt(at.damper_torque)} N m.")


#: Rotor inertia of lesson 1's gear panel, kg m^2 (gives Jm = 0.02 at N = 10).
GEAR_ROTOR_INERTIA = 2.0e-4


def panel_view(N: float = 10.0, *, J_rotor: float = GEAR_ROTOR_INERTIA, u: float = 0.5,
              theta_dot: float = 1.0, k: float = 8.0, twist: float = 0.1) -> View:
    """Lesson 1: what an ideal gear of ratio `N` does to the motor's quantities.

    Parameters
    ----------
    N : float, default 10.0
        Gear ratio (rotor turns per joint turn), dimensionless, > 0.
    J_rotor : float, default :data:`GEAR_ROTOR_INERTIA`
        Physical rotor inertia, kg m^2.
    u : float, default 0.5
        Reflected motor torque the readouts convert back to the rotor, N m.
    theta_dot : float, default 1.0
        Joint-side motor speed the energy and power readouts use, rad/s.
    k : float, default 8.0
        Stiffness of the release shown in the lower plot, N m/rad.
    twist : float, default 0.1
        Initial twist of that release, rad.

    Returns
    -------
    View
        Top: reflected inertia ``N**2 * J_rotor`` against N, with the load
        inertia for comparison. Bottom: the free release with that ``Jm``.
    """
    u = real(u, "u", "N m")
    theta_dot = real(theta_dot, "theta_dot", "rad/s")
    twist = real(twist, "twist", "rad")
    Jm = reflect_rotor_inertia(J_rotor, N)
    joint = Joint(k=k, Jm=Jm)
    ratios = np.linspace(1.0, 40.0, 157)
    top = Plot([
        Curve("inertia", "Jm = N² J_rotor", ratios, ratios ** 2 * J_rotor, "motor"),
        Curve("load_inertia", "Load inertia Jl", ratios, joint.Jl, "load", dashed=True),
        Curve("now", "Chosen N", N, Jm, "black", marker="o")],
        "Gear ratio N (rotor turns per joint turn)", "Inertia (kg m²)")
    r = solve(joint, time_grid(0.5), theta0=twist)
    bottom = angle_plot(r)
    phi_dot = float(rotor_angle(theta_dot, N))
    tau = float(motor_torque(u, N))
    return View(
        [top, bottom],
        f"At N = {fmt(N, 1)} the reflected motor inertia is {fmt(Jm)} kg m² (top); the "
        f"heavier the motor side, the less it moves in the release below.",
        [("Reflected motor inertia Jm (kg m²)", fmt(Jm)),
         ("Rotor torque τ_motor = u/N (N m)", fmt(tau)),
         ("Rotor speed φ̇ = N θ̇ (rad/s)", fmt(phi_dot)),
         ("Rotor kinetic energy (J)", fmt(0.5 * J_rotor * phi_dot ** 2)),
         ("Joint-side kinetic energy (J)", fmt(0.5 * Jm * theta_dot ** 2)),
         ("Rotor power (W)", fmt(tau * phi_dot)),
         ("Joint-side power (W)", fmt(u * theta_dot)),
         ("Twist natural frequency (Hz)", fmt(joint.natural_frequency_hz))],
        f"Torque, speed, energy and power for a reflected motor torque u = {fmt(u, 2)} N m "
        f"and a motor speed θ̇ = {fmt(theta_dot, 2)} rad/s on the joint side.")


def panel() -> LivePanel:
    """Lesson 1's panel: a gear-ratio slider."""
    return live_panel(panel_view, {"N": slider("N", 10.0, 1.0, 40.0, 0.5, "gear ratio")},
                      title="Gear reflection: the rotor behind an ideal gear of ratio N")
