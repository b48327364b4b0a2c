"""Lesson 05, ``notebooks/05_energy_and_work.ipynb``: the energy ledger and the damper loss.

Its figures (the ledger, the Simpson interval study) and its panel.
The sheet's questions: :mod:`flexjoint.exercises.questions.energy`.
"""

from __future__ import annotations

import numpy as np

from ..core.energy import QUADRATURE_INTERVALS, damper_loss_study
from ..core.exact import solve
from ..core.model import Joint
from ..core.numeric import fitted_order
from ..core.readouts import fmt, order_bound
from ..core.validate import real
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, slider
from .browser import live_panel
from .common import LESSON_TIMES, order_reference, short

__all__ = ["LEDGER_CURVES", "ledger_plot", "energy_ledger_figure",
           "damper_loss_convergence_figure", "panel_view", "panel"]

#: Ledger entries drawn by :func:`energy_ledger_figure`: (field, legend, colour).
LEDGER_CURVES = (
    ("kinetic_energy", "kinetic", "kinetic"),
    ("spring_energy", "spring", "spring"),
    ("damper_loss", "damper loss", "loss"),
    ("motor_work", "motor work", "motor_work"),
    ("load_work", "signed load work", "load_work"),
)
#: Names of the ledger curves in a figure's description.
_LEDGER_NAMES = {"kinetic_energy": "kinetic energy", "spring_energy": "spring energy",
                 "damper_loss": "damper loss", "motor_work": "motor work",
                 "load_work": "signed load work", "balance": "dashed balance"}
#: A ledger curve whose largest magnitude is below this share of the largest
#: curve's is described as lying along 0 J.
_NEAR_ZERO = 0.01


def ledger_plot(response, cursor=None) -> Plot:
    """The energy ledger of `response` over its times, as a :class:`Plot`.

    Parameters
    ----------
    response : flexjoint.Response
        Evaluated at a 1-D array of times, s.
    cursor : float, optional
        Replay time to mark, s.

    Returns
    -------
    Plot
        Curves keyed by the :data:`LEDGER_CURVES` fields (J) plus ``"balance"``:
        stored energy + damper loss + signed load work - motor work, which
        the ledger says stays equal to the initial energy (dashed).
    """
    t = response.t
    curves = [Curve(key, label, t, getattr(response, key), color)
              for key, label, color in LEDGER_CURVES]
    balance = (response.stored_energy + response.damper_loss + response.load_work
               - response.motor_work)
    curves.append(Curve("balance", "stored + loss + load work − motor work", t, balance,
                        "black", dashed=True))
    return Plot(curves, "Time (s)", "Energy (J)", cursor=cursor)


def energy_ledger_figure(response, cursor=None) -> Chart:
    """Lesson 5: every entry of the energy ledger against time, and its balance.

    Parameters
    ----------
    response : flexjoint.Response
        Evaluated at a 1-D array of times, s (e.g. :data:`LESSON_TIMES`).
    cursor : float, optional
        A time to mark, s.

    Returns
    -------
    Chart
        One plot, energy (J) against time (s); see :func:`ledger_plot`.
    """
    plot = ledger_plot(response, cursor)
    end = response(float(response.t[-1]))
    desc = (f"Energy ledger over {fmt(end.t, 1)} s for c = {short(response.joint.c)} N m s/rad, "
            f"u = {short(response.u)} N m, τl = {short(response.load)} N m: at the end the joint "
            f"stores {fmt(end.stored_energy)} J, the damper has taken {fmt(end.damper_loss)} J, "
            f"the motor has done {fmt(end.motor_work)} J and the signed load work is "
            f"{fmt(end.load_work)} J; the dashed balance stays at the initial "
            f"{fmt(end.initial_energy)} J.")
    # Curves that never leave the neighbourhood of 0 J lie on top of each other: say so.
    peaks = {c.key: float(np.max(np.abs(np.asarray(c.y, dtype=float)))) for c in plot.curves}
    near = _NEAR_ZERO * max(peaks.values())
    flat = [c.key for c in plot.curves if peaks[c.key] <= near]
    if len(flat) > 1:
        names = [_LEDGER_NAMES[key] for key in flat]
        largest = max(peaks[key] for key in flat)
        where = "are zero" if largest == 0.0 else f"stay within {fmt(largest)} J of zero"
        desc += (f" The {', '.join(names[:-1])} and {names[-1]} {where} throughout, so their "
                 f"curves overlap along 0 J.")
    return chart([plot], desc, height=3.8)


def damper_loss_convergence_figure(response, intervals=QUADRATURE_INTERVALS) -> Chart:
    """Lesson 5: the energy residual against the Simpson interval, log-log.

    Parameters
    ----------
    response : flexjoint.Response
        At one time, s (e.g. the damped preset at 0.1 s).
    intervals : sequence of int, default :data:`flexjoint.core.energy.QUADRATURE_INTERVALS`
        Even Simpson interval counts on ``[0, t]``.

    Returns
    -------
    Chart
        |residual| and |Simpson - exact loss| (J) against the interval (s) on
        log-log axes, with a dashed slope-4 reference.
    """
    study = damper_loss_study(response, intervals)
    h = study["step"]
    curves = [Curve("residual", "|energy residual|", h, np.abs(study["residual"]), "stored",
                    marker="o"),
              Curve("error", "|Simpson − exact loss|", h,
                    np.abs(study["simpson"] - study["exact"]), "loss", marker="x"),
              Curve("slope4", "slope 4", h, order_reference(h, study["residual"]), "black",
                    dashed=True)]
    desc = (f"Energy residual at t = {fmt(response.t, 3)} s against the Simpson interval on "
            f"log-log axes: it falls along a slope of {fmt(fitted_order(h, study['residual']), 2)}"
            f" (the last halving divides it by {fmt(study['ratio'][-1], 1)}) and matches the "
            f"Simpson-minus-exact loss error point for point.")
    return chart([Plot(curves, "Simpson interval h (s)", "Error (J)", xscale="log",
                       yscale="log")], desc, height=3.4)


#: Without a damper the ledger's residual is rounding alone, within this many last places
#: of the initial energy (lesson 5's test checks it over the whole replay).
ROUNDING_ULPS = 64


def _residual_text(residual, c, initial_energy) -> str:
    """The residual as ``-3.05e-10`` or, with no damper (nothing but rounding), ``< 1e-15``."""
    if c == 0.0:
        return order_bound(ROUNDING_ULPS * np.spacing(float(initial_energy)))
    return f"{float(residual):.2e}"


def panel_view(c=0.2, time=0.1, twist=0.1) -> View:
    """Lesson 5's panel: the energy ledger of the free release for one damping.

    Parameters
    ----------
    c : float, default 0.2
        Coupling damping, N m s/rad.
    time : float, default 0.1
        Replay time at which the ledger is read, s (0 to 1).
    twist : float, default 0.1
        Initial twist, rad (k = 8 N m/rad, at rest, no torques).

    Returns
    -------
    View
        Kinetic, spring, damper loss and stored + loss (J) against time (s),
        the cursor at `time`; readouts of every ledger entry at `time`.
    """
    time = real(time, "time", "s")
    twist = real(twist, "twist", "rad")
    joint = Joint(k=8.0, c=c)
    t = LESSON_TIMES
    r = solve(joint, t, theta0=twist)
    top = 1.05 * float(r.initial_energy)
    chart_plots = [Plot(
        [Curve("kinetic", "kinetic", t, r.kinetic_energy, "kinetic"),
         Curve("spring", "spring", t, r.spring_energy, "spring"),
         Curve("loss", "damper loss", t, r.damper_loss, "loss"),
         Curve("total", "stored + loss", t, r.stored_energy + r.damper_loss, "black",
                     dashed=True)],
        "Time (s)", "Energy (J)", cursor=time, ylim=(-0.02 * top, top))]
    at = r(time)
    description = (f"Energy of the free release of {twist:g} rad with c = {c:g} N m s/rad: "
                   f"at {time:g} s the joint stores {fmt(at.stored_energy)} J and the damper "
                   f"has taken {fmt(at.damper_loss)} J of the initial "
                   f"{fmt(at.initial_energy)} J.")
    readouts = [
        (f"Kinetic energy at {time:g} s (J)", fmt(at.kinetic_energy)),
        ("Spring energy (J)", fmt(at.spring_energy)),
        ("Stored energy (J)", fmt(at.stored_energy)),
        ("Damper loss, Simpson (J)", fmt(at.damper_loss)),
        ("Damper loss, exact (J)", fmt(at.damper_loss_exact)),
        ("Motor work (J)", fmt(at.motor_work)),
        ("Signed load work (J)", fmt(at.load_work)),
        ("Energy balance residual (J)", _residual_text(at.energy_residual, c, at.initial_energy)),
    ]
    note = ("No damper, no external torque: the stored energy never changes."
            if c == 0.0 else
            f"Stored energy plus damper loss: {fmt(at.stored_energy + at.damper_loss)} J, "
            f"the initial {fmt(at.initial_energy)} J up to the Simpson residual.")
    return View(chart_plots, description, readouts, note)


def panel(c=0.2, time=0.1) -> LivePanel:
    """Lesson 5: sliders for ``c`` and the replay time over the energy ledger.

    Parameters
    ----------
    c : float, default 0.2
        Initial damping, N m s/rad, in [0, 1.5].
    time : float, default 0.1
        Initial replay time, s, in [0, 1].

    Returns
    -------
    LivePanel
        Controls ``c`` and ``time``; view :func:`panel_view`.
    """
    controls = {"c": slider("c", c, 0.0, 1.5, 0.01, "N m s/rad"),
                "time": slider("time", time, 0.0, 1.0, 0.01, "s")}
    return live_panel(panel_view, controls, title="Energy ledger of the free release")
