"""What several lessons share: the course's time grids and the plots of a response against time.

Each ``*_plot`` turns a :class:`flexjoint.Response` evaluated on a time grid into one
:class:`flexjoint.view.chart.Plot`, for the lessons' static charts and live panels alike.
"""

from __future__ import annotations

import numpy as np

from ..view.chart import Curve, Plot

__all__ = ["time_grid", "over_time", "angle_plot", "twist_plot", "torque_plot", "LESSON_TIMES",
           "short", "order_reference"]

def time_grid(duration: float = 1.0, points: int = 501) -> np.ndarray:
    """Evenly spaced times ``0 .. duration`` for the course's charts, s.

    Parameters
    ----------
    duration : float, default 1.0
        Last time, s (> 0).
    points : int, default 501
        Number of samples (2 ms apart for the default one second).

    Returns
    -------
    ndarray, shape (points,)
    """
    if not duration > 0:
        raise ValueError(f"duration (s) must be greater than 0, got {duration!r}")
    return np.linspace(0.0, float(duration), int(points))


def over_time(r, ylabel: str, cursor, curves) -> Plot:
    """Fields of the Response `r` against its times, as one :class:`flexjoint.view.chart.Plot`.

    Parameters
    ----------
    r : flexjoint.Response
        Evaluated on a 1-D time grid, s.
    ylabel : str
        The y axis label, with its unit.
    cursor : float or None
        Time marked by a dotted vertical line, s.
    curves : sequence of (str, str, str, str, bool)
        ``(key, legend, field of r, colour, dashed)`` per curve.

    Returns
    -------
    Plot
    """
    return Plot([Curve(key, label, r.t, getattr(r, field), color, dashed=dashed)
                 for key, label, field, color, dashed in curves],
                "Time (s)", ylabel, cursor=cursor)


def angle_plot(r, *, cursor: float | None = None, mean: bool = True) -> Plot:
    """Motor coordinate and load angle (and optionally the mean angle) against time.

    Parameters
    ----------
    r : flexjoint.Response
        Evaluated on a 1-D time grid, s.
    cursor : float, optional
        Time marked by a dotted vertical line, s.
    mean : bool, default True
        Add the inertia-weighted mean angle alpha as a dashed curve.

    Returns
    -------
    Plot
        Curve keys ``theta``, ``q`` and (if `mean`) ``mean``; angles in rad.
    """
    curves = [("theta", "Motor coordinate θ (joint side)", "theta", "motor", False),
              ("q", "Load angle q", "q", "load", False)]
    if mean:
        curves.append(("mean", "Mean angle α", "mean_angle", "mean", True))
    return over_time(r, "Angle (rad)", cursor, curves)


def twist_plot(r, *, cursor: float | None = None) -> Plot:
    """Twist and its relative-equilibrium reference against time.

    Parameters
    ----------
    r : flexjoint.Response
        Evaluated on a 1-D time grid, s.
    cursor : float, optional
        Time marked by a dotted vertical line, s.

    Returns
    -------
    Plot
        Curve keys ``twist`` and ``equilibrium`` (dashed); twist in rad.
    """
    return over_time(r, "Twist (rad)", cursor, [
        ("twist", "Twist δ = θ − q", "twist", "twist", False),
        ("equilibrium", "Relative equilibrium δ_eq", "relative_equilibrium_twist", "reference",
         True)])


def torque_plot(r, *, cursor: float | None = None) -> Plot:
    """Spring, damper and transmitted torque on the load against time.

    Parameters
    ----------
    r : flexjoint.Response
        Evaluated on a 1-D time grid, s.
    cursor : float, optional
        Time marked by a dotted vertical line, s.

    Returns
    -------
    Plot
        Curve keys ``spring``, ``damper``, ``transmitted``; torques in N m.
    """
    return over_time(r, "Torque on the load (N m)", cursor, [
        ("spring", "Spring kδ", "spring_torque", "spring", False),
        ("damper", "Damper cδ̇", "damper_torque", "loss", True),
        ("transmitted", "Transmitted τs", "transmitted_torque", "stored", False)])


#: Times the figures of lessons 4 and 5 draw: 0 to 1 s every 1 ms, s.
LESSON_TIMES = np.linspace(0.0, 1.0, 1001)


def short(value) -> str:
    """A parameter the caller chose, written as briefly as it was given (``8``, ``0.2``).

    Parameters
    ----------
    value : float

    Returns
    -------
    str
        ``f"{value:g}"``.
    """
    return f"{float(value):g}"


def order_reference(x, y, order=4):
    """``y`` of a line of slope `order` on log-log axes through the smallest-x point.

    Parameters
    ----------
    x : array_like, shape (n,)
        The x values (a step or an interval, s), > 0.
    y : array_like, shape (n,)
        The measured values; the line passes through ``|y|`` at the smallest x.
    order : float, default 4
        The slope: the order of the method.

    Returns
    -------
    ndarray, shape (n,)
    """
    x = np.asarray(x, dtype=float)
    i = int(np.argmin(x))
    return abs(y[i]) * (x / x[i]) ** order
