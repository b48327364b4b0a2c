"""Lesson 04, ``notebooks/04_damping_regimes.ipynb``: the four damping regimes of the twist.

Its figures (the regimes, common rotation, stiffness) and its panel. Every builder
computes what it draws with the core and writes its description from the same numbers.
The sheet's questions: :mod:`flexjoint.exercises.questions.damping`.
"""

from __future__ import annotations

from ..core.exact import solve
from ..core.model import Joint
from ..core.readouts import fmt, status
from ..core.validate import real
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, slider
from ..view.style import REGIME_LINESTYLES
from .browser import live_panel
from .common import LESSON_TIMES, short

__all__ = ["damping_cases", "damping_regimes_figure", "common_rotation_figure",
           "stiffness_figure", "panel_view", "panel"]

def damping_cases(joint):
    """The four damping values lesson 4 compares, at the stiffness of `joint`.

    Parameters
    ----------
    joint : flexjoint.Joint
        Its ``k`` (N m/rad) and inertias are kept; ``c`` is replaced.

    Returns
    -------
    list of flexjoint.Joint
        Undamped (``c = 0``), underdamped (the seed's ``c = 0.2`` N m s/rad,
        or ``0.3*c_crit`` when 0.2 is not below critical), critical
        (``c = c_crit``) and overdamped (``c = 2.5*c_crit``), in that order.
    """
    crit = joint.critical_damping
    under = 0.2 if 0.2 < crit else 0.3 * crit
    return [joint.replace(c=c) for c in (0.0, under, crit, 2.5 * crit)]


def _regime_label(joint):
    return f"{joint.regime}, ζ = {fmt(joint.damping_ratio, 2)}"


def damping_regimes_figure(k=8.0, twist=0.1, t=LESSON_TIMES) -> Chart:
    """Lesson 4: one released twist in the four damping regimes, on one axes.

    Parameters
    ----------
    k : float, default 8.0
        Stiffness, N m/rad (course inertias ``Jm = 0.02``, ``Jl = 0.08`` kg m^2).
    twist : float, default 0.1
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``, both at rest, no torques).
    t : array_like, shape (n,), default :data:`LESSON_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Twist (rad) against time (s), one curve per joint of
        :func:`damping_cases`; the curve keys are the regime names.
    """
    joints = damping_cases(Joint(k=k))
    curves = [Curve(j.regime, _regime_label(j), t, solve(j, t, theta0=twist).twist, j.regime,
                    linestyle=REGIME_LINESTYLES[j.regime])
              for j in joints]
    desc = (f"Twist after releasing {short(twist)} rad at k = {short(k)} N m/rad with four "
            f"dampers: c = 0 swings forever, c = {fmt(joints[1].c, 3)} N m s/rad swings inside "
            f"a shrinking envelope, the critical c = {fmt(joints[2].c)} N m s/rad returns "
            f"fastest without crossing zero, and c = {fmt(joints[3].c, 3)} N m s/rad creeps "
            f"back more slowly.")
    return chart([Plot(curves, "Time (s)", "Twist (rad)")], desc, height=3.6)


def common_rotation_figure(joint, spin=1.0, twist=0.1, t=LESSON_TIMES) -> Chart:
    """Lesson 4: the damper stops the twist but not the common rotation.

    Top: both sides start at speed `spin` with an initial `twist` and no
    external torque; the two speeds merge but keep turning at `spin`.
    Bottom: the free release (zero initial speeds) settles at its mean angle.

    Parameters
    ----------
    joint : flexjoint.Joint
        Use a damped joint (``c > 0``) to see the settling.
    spin : float, default 1.0
        Initial speed of both inertias, rad/s.
    twist : float, default 0.1
        Initial twist of both experiments, rad (``theta0 = twist``, ``q0 = 0``).
    t : array_like, shape (n,), default :data:`LESSON_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Two stacked plots: speeds (rad/s) and angles (rad) against time (s).
    """
    moving = solve(joint, t, theta0=twist, theta_dot0=spin, q_dot0=spin)
    still = solve(joint, t, theta0=twist)
    speeds = Plot([Curve("theta_dot", "Motor speed θ̇", t, moving.theta_dot, "motor"),
                   Curve("q_dot", "Load speed q̇", t, moving.q_dot, "load"),
                   Curve("mean_speed", "Mean speed α̇", t, moving.mean_speed, "mean",
                         dashed=True)],
                  "Time (s)", "Speed (rad/s)")
    angles = Plot([Curve("theta", "Motor coordinate θ", t, still.theta, "motor"),
                   Curve("q", "Load angle q", t, still.q, "load"),
                   Curve("mean_angle", "Mean angle α", t, still.mean_angle, "mean", dashed=True)],
                  "Time (s)", "Angle (rad)")
    desc = (f"With c = {short(joint.c)} N m s/rad: top, both sides spun at {short(spin)} rad/s "
            f"merge and keep turning at {fmt(moving.mean_speed[-1], 3)} rad/s; bottom, the "
            f"free release of {short(twist)} rad settles with both angles at the mean angle "
            f"{fmt(still.mean_angle[-1])} rad.")
    return chart([speeds, angles], desc)


def stiffness_figure(stiffnesses=(8.0, 32.0), twist=0.1, t=LESSON_TIMES) -> Chart:
    """Lesson 4: a stiffer spring released from the same twist is faster, not smaller.

    Parameters
    ----------
    stiffnesses : pair of float, default (8.0, 32.0)
        The two stiffnesses, N m/rad (undamped, course inertias).
    twist : float, default 0.1
        Initial twist, rad, the same for both.
    t : array_like, shape (n,), default :data:`LESSON_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Top: twist (rad); bottom: spring energy (J); against time (s).
    """
    if len(stiffnesses) != 2:
        raise ValueError(f"stiffnesses (N m/rad) must be two values, got {stiffnesses!r}")
    soft, stiff = (solve(Joint(k=k), t, theta0=twist) for k in stiffnesses)
    names = [f"k = {short(r.joint.k)} N m/rad" for r in (soft, stiff)]
    twist_plot = Plot([Curve("soft", names[0], t, soft.twist, "twist"),
                       Curve("stiff", names[1], t, stiff.twist, "reddish_purple")],
                      "Time (s)", "Twist (rad)")
    energy_plot = Plot([Curve("soft_energy", names[0], t, soft.spring_energy, "twist"),
                        Curve("stiff_energy", names[1], t, stiff.spring_energy,
                              "reddish_purple")],
                       "Time (s)", "Spring energy (J)")
    desc = (f"Both springs start at {short(twist)} rad and swing back to the same "
            f"{fmt(max(soft.twist.min(), stiff.twist.min()), 3)} rad, but the stiffer "
            f"one at {fmt(stiff.joint.natural_frequency_hz, 3)} Hz instead of "
            f"{fmt(soft.joint.natural_frequency_hz, 3)} Hz, starting with "
            f"{fmt(stiff.initial_energy, 3)} J of spring energy instead of "
            f"{fmt(soft.initial_energy, 3)} J.")
    return chart([twist_plot, energy_plot], desc)


def panel_view(k=8.0, c=0.2, twist=0.1) -> View:
    """Lesson 4's panel: the released twist for one damping, with its regime named.

    Parameters
    ----------
    k : float, default 8.0
        Stiffness, N m/rad.
    c : float, default 0.2
        Coupling damping, N m s/rad.
    twist : float, default 0.1
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``, at rest, no torques).

    Returns
    -------
    View
        Twist (rad) against time (s) in its regime's colour and line style
        (those of lesson 4's four-regime figure), with the undamped release
        dotted in the undamped colour behind it; readouts of zeta, the critical damping, the natural frequency and
        the twist at 0.1 s; the note is :func:`flexjoint.status`.
    """
    twist = real(twist, "twist", "rad")
    joint = Joint(k=k, c=c)
    t = LESSON_TIMES
    r = solve(joint, t, theta0=twist)
    free = solve(joint.replace(c=0.0), t, theta0=twist)
    reach = 1.05 * abs(twist)
    regime = joint.regime
    chart_plots = [Plot(
        [Curve("twist", f"twist, {regime}", t, r.twist, regime,
                     linestyle=REGIME_LINESTYLES[regime]),
         Curve("undamped", "undamped, same k", t, free.twist, "undamped",
                     linestyle=REGIME_LINESTYLES["undamped"])],
        "Time (s)", "Twist (rad)", cursor=0.1, ylim=(-reach, reach))]
    at = r(0.1)
    description = (f"Twist released from {twist:g} rad with k = {k:g} N m/rad and "
                   f"c = {c:g} N m s/rad: {joint.regime} (ζ = "
                   f"{fmt(joint.damping_ratio, 3)}), with the undamped swing dotted behind it.")
    readouts = [
        ("Damping ratio ζ", fmt(joint.damping_ratio)),
        ("Critical damping c_crit (N m s/rad)", fmt(joint.critical_damping)),
        ("Regime", joint.regime),
        ("Natural frequency fn (Hz)", fmt(joint.natural_frequency_hz)),
        ("Twist δ at 0.1 s (rad)", fmt(at.twist)),
        ("Mean angle α at 0.1 s (rad)", fmt(at.mean_angle)),
    ]
    return View(chart_plots, description, readouts, status(r))


def panel(k=8.0, c=0.2) -> LivePanel:
    """Lesson 4: sliders for ``k`` and ``c`` over the released twist, regime named live.

    Parameters
    ----------
    k : float, default 8.0
        Initial stiffness, N m/rad, in [1, 32].
    c : float, default 0.2
        Initial damping, N m s/rad, in [0, 3].

    Returns
    -------
    LivePanel
        Controls ``k`` and ``c``; view :func:`panel_view`.
    """
    controls = {"k": slider("k", k, 1.0, 32.0, 0.5, "N m/rad"),
                "c": slider("c", c, 0.0, 3.0, 0.01, "N m s/rad")}
    return live_panel(panel_view, controls, title="Damping regimes of the released twist")
