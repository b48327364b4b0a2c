"""Lesson 12, ``notebooks/12_plan_the_move.ipynb``: feedforward from the flexible model.

Its figures (the planned path and its torques, rigid against flexible feedforward, the
residual twist against a wrong stiffness) and its panel. The plans and their exact
responses are in :mod:`flexjoint.core.feedforward`. The sheet's questions:
:mod:`flexjoint.exercises.questions.feedforward`.
"""

from __future__ import annotations

import numpy as np

from ..core.feedforward import flat_feedforward, rigid_feedforward
from ..core.model import Joint
from ..core.readouts import fmt
from ..core.validate import positive, real
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, choice, slider
from .browser import live_panel
from .common import short

__all__ = ["PLAN_STYLES", "PANEL_TIMES", "path_figure", "moves_figure", "ROBUSTNESS_RATIOS",
           "robustness_figure", "PLAN_CHOICES", "plan_choice", "FEEDFORWARD_K_RANGE",
           "DURATION_RANGE", "panel_view", "panel"]

#: How lesson 12 draws each plan: (legend, colour, line style).
PLAN_STYLES = {"rigid": ("rigid feedforward", "reddish_purple", (0, (7, 2.5))),
               "flat": ("flexible feedforward", "blue", "-")}
#: Times of lesson 12's figures and panel: 0 to 1.5 s every 1 ms.
PANEL_TIMES = np.linspace(0.0, 1.5, 1501)
#: A residual twist or a load error below this, rad, is rounding: shown as 0.
_ROUNDING = 1e-12


def _plan(kind, joint, distance, duration):
    return (flat_feedforward if kind == "flat" else rigid_feedforward)(joint, distance, duration)


def _clean(x):
    return 0.0 if abs(x) < _ROUNDING else x


def path_figure(joint, distance=0.5, duration=0.3, t=PANEL_TIMES) -> Chart:
    """Lesson 12: the planned path of the load and motor, and the two plans' torques.

    Parameters
    ----------
    joint : flexjoint.Joint
        The model the plans are made for.
    distance : float, default 0.5
        ``D``, rad.
    duration : float, default 0.3
        ``T``, s.
    t : array_like, shape (n,), default :data:`PANEL_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Top: the flat output ``y`` (key ``y``), the planned load angle ``q = y +
        (c/k) y'`` (``q``) and motor coordinate (``theta``), rad; bottom: the
        flexible and rigid torques (``torque_flat``, ``torque_rigid``), N m;
        against time (s).
    """
    flat, rigid = (_plan(kind, joint, distance, duration) for kind in ("flat", "rigid"))
    theta, q, _, _ = flat.planned_state(t)
    angles = Plot([Curve("y", "flat output y", t, flat.path(t), "reference", dashed=True),
                   Curve("q", "planned load angle q", t, q, "load"),
                   Curve("theta", "planned motor coordinate θ", t, theta, "motor")],
                  "Time (s)", "Angle (rad)", cursor=duration)
    torques = Plot([Curve(f"torque_{p.kind}", PLAN_STYLES[p.kind][0], t, p.torque(t),
                          PLAN_STYLES[p.kind][1], linestyle=PLAN_STYLES[p.kind][2])
                    for p in (flat, rigid)], "Time (s)", "Motor torque u (N m)", cursor=duration)
    lead = float(np.max(theta - q))
    desc = (f"A {short(distance)} rad move in {short(duration)} s planned for k = {short(joint.k)} "
            f"N m/rad, c = {short(joint.c)} N m s/rad: the motor runs up to {fmt(lead, 4)} rad "
            f"ahead of the load (top); the flexible torque peaks at {fmt(flat.peak_torque, 3)} "
            f"N m, the rigid one at {fmt(rigid.peak_torque, 3)} N m (bottom).")
    return chart([angles, torques], desc)


def moves_figure(joint, distance=0.5, duration=0.3, t=PANEL_TIMES) -> Chart:
    """Lesson 12: rigid and flexible feedforward driving the joint they are planned for.

    Parameters
    ----------
    joint : flexjoint.Joint
        The model, and the joint that moves.
    distance : float, default 0.5
        ``D``, rad.
    duration : float, default 0.3
        ``T``, s.
    t : array_like, shape (n,), default :data:`PANEL_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Top: the load angle under each plan (keys ``q_flat``, ``q_rigid``) and the
        target (``target``), rad; bottom: the twists (``twist_flat``,
        ``twist_rigid``), rad; against time (s), the end of the move marked.
    """
    loads, twists, said = [], [], []
    for kind in ("flat", "rigid"):
        label, color, style = PLAN_STYLES[kind]
        r = _plan(kind, joint, distance, duration).response(t)
        loads.append(Curve(f"q_{kind}", label, t, r.q, color, linestyle=style))
        twists.append(Curve(f"twist_{kind}", label, t, r.twist, color, linestyle=style))
        o = r.outcome
        said.append(f"{label} leaves {fmt(_clean(o.residual_twist), 4)} rad of twist ringing "
                    f"and the load {fmt(_clean(o.load_error), 4)} rad off at T")
    loads.append(Curve("target", "target D", t, float(distance), "reference", dashed=True))
    desc = (f"A {short(distance)} rad move in {short(duration)} s on k = {short(joint.k)} N m/rad, "
            f"c = {short(joint.c)} N m s/rad: load angle (top) and twist (bottom); "
            f"{'; '.join(said)}.")
    return chart([Plot(loads, "Time (s)", "Load angle q (rad)", cursor=duration),
                  Plot(twists, "Time (s)", "Twist (rad)", cursor=duration)], desc)


#: True over model stiffness of lesson 12's robustness figure.
ROBUSTNESS_RATIOS = np.linspace(0.5, 1.5, 201)


def robustness_figure(joint, distance=0.5, durations=(0.3, 0.6),
                      ratios=ROBUSTNESS_RATIOS) -> Chart:
    """Lesson 12: the twist each plan leaves ringing when the true stiffness is not the model's.

    Parameters
    ----------
    joint : flexjoint.Joint
        The model the plans are made for.
    distance : float, default 0.5
        ``D``, rad.
    durations : sequence of float, default (0.3, 0.6)
        Move durations ``T``, s (drawn solid, then dashed).
    ratios : array_like, default :data:`ROBUSTNESS_RATIOS`
        True over model stiffness, dimensionless.

    Returns
    -------
    Chart
        Residual twist amplitude (rad) against the ratio, keys
        ``<kind>_<i>`` for each plan and duration index ``i``.
    """
    r = np.asarray(ratios, dtype=float)
    curves, said = [], []
    for i, T in enumerate(durations):
        for kind in ("rigid", "flat"):
            label, color, _ = PLAN_STYLES[kind]
            plan = _plan(kind, joint, distance, T)
            R = np.array([plan.outcome(joint.replace(k=x * joint.k)).residual_twist for x in r])
            curves.append(Curve(f"{kind}_{i}", f"{label}, T = {short(T)} s", r, R, color,
                                linestyle="-" if i == 0 else (0, (5, 3))))
        at = [_plan(kind, joint, distance, T).outcome(joint.replace(k=1.2 * joint.k))
              .residual_twist for kind in ("rigid", "flat")]
        said.append(f"at T = {short(T)} s and 20 % stiffer, rigid {fmt(at[0], 3)} rad, flexible "
                    f"{fmt(at[1], 3)} rad")
    desc = (f"Twist left ringing after a {short(distance)} rad move planned for k = "
            f"{short(joint.k)} N m/rad, against the true stiffness: the flexible plan's is "
            f"|ratio − 1| times the rigid plan's, 0 at ratio 1; {'; '.join(said)}.")
    return chart([Plot(curves, "True / model stiffness (ratio)", "Residual twist R (rad)")],
                 desc, height=3.8)


#: The plans of lesson 12's panel, in slider order, and what the slider shows.
PLAN_CHOICES = (("rigid", "rigid"), ("flat", "flexible"))
#: Stiffnesses lesson 12's sliders offer, N m/rad (the model's and the true one).
FEEDFORWARD_K_RANGE = (4.0, 16.0)
#: Move durations lesson 12's slider offers, s.
DURATION_RANGE = (0.2, 1.0)


def plan_choice(plan) -> tuple[str, str]:
    """The plan that the panel's `plan` slider selects.

    Parameters
    ----------
    plan : float
        Index into :data:`PLAN_CHOICES` (0 or 1), dimensionless.

    Returns
    -------
    tuple of str
        ``(kind, label)``: ``"rigid"`` or ``"flat"``, and what the slider shows.

    Raises
    ------
    ValueError, TypeError
        `plan` is not one of the indices (the message names it).
    """
    index = real(plan, "plan", "plan index")
    if index not in range(len(PLAN_CHOICES)):
        raise ValueError(f"plan (plan index) must be 0 or 1 (rigid, flexible), got {index!r}")
    return PLAN_CHOICES[int(index)]


def panel_view(duration=0.3, k_model=8.0, k_true=8.0, plan=1.0, *, c=0.2, distance=0.5) -> View:
    """Lesson 12's panel: a move planned for one stiffness, driving a joint of another.

    Parameters
    ----------
    duration : float, default 0.3
        ``T``, s.
    k_model : float, default 8.0
        Stiffness the plan is made for, N m/rad.
    k_true : float, default 8.0
        Stiffness of the joint the torque drives, N m/rad.
    plan : float, default 1.0
        Index into :data:`PLAN_CHOICES`: 0 rigid, 1 flexible feedforward.
    c : float, default 0.2
        Coupling damping of both joints, N m s/rad.
    distance : float, default 0.5
        ``D``, rad.

    Returns
    -------
    View
        Top: the load angle of the true joint and the planned one (rad);
        middle: the twist and the planned twist (rad); bottom: the torque
        (N m); the end of the move marked. Readouts of the residual twist,
        the load's error at ``T``, the peak torque.
    """
    duration = positive(duration, "duration", "s")
    k_model = positive(k_model, "k_model", "N m/rad")
    k_true = positive(k_true, "k_true", "N m/rad")
    kind, label = plan_choice(plan)
    model, true = Joint(k=k_model, c=c), Joint(k=k_true, c=c)
    move = _plan(kind, model, distance, duration)
    t = PANEL_TIMES
    r = move.response(t, true)
    o = r.outcome
    planned = move.planned_state(t)
    legend, color, style = PLAN_STYLES[kind]
    planned_twist = planned[0] - planned[1]
    load_plot = Plot([
        Curve("planned_q", "planned load path", t, planned[1], "reference", dashed=True),
        Curve("q", "load angle q", t, r.q, "load"),
        Curve("theta", "motor coordinate θ", t, r.theta, "motor")],
        "Time (s)", "Angle (rad)", cursor=duration)
    twist_plot = Plot([
        Curve("planned_twist", "planned twist", t, planned_twist, "reference", dashed=True),
        Curve("twist", "twist δ", t, r.twist, "twist")],
        "Time (s)", "Twist (rad)", cursor=duration)
    torque_plot = Plot([Curve("torque", legend, t, r.u, color, linestyle=style)],
                       "Time (s)", "Torque u (N m)", cursor=duration)
    R, error = _clean(o.residual_twist), _clean(o.load_error)
    readouts = [
        ("Plan", label),
        ("Model k (N m/rad)", fmt(k_model, 1)),
        ("True k (N m/rad)", fmt(k_true, 1)),
        ("Residual twist R (rad)", fmt(R)),
        ("Load swing after T (rad)", fmt(_clean(o.residual_load))),
        ("Load error at T (mrad)", fmt(1000.0 * error, 3)),
        ("Peak torque (N m)", fmt(o.peak_torque, 4)),
    ]
    description = (f"A {short(distance)} rad move in {short(duration)} s, {legend} for k = "
                   f"{short(k_model)} N m/rad, drives a joint of k = {short(k_true)} N m/rad: "
                   f"{fmt(R, 4)} rad of twist left ringing, the load {fmt(error, 4)} rad off at T, "
                   f"peak torque {fmt(o.peak_torque, 3)} N m.")
    return View([load_plot, twist_plot, torque_plot], description, readouts,
                f"True / model stiffness = {fmt(k_true / k_model, 3)}.")


def panel(duration=0.3, k_model=8.0, k_true=8.0, plan="flat") -> LivePanel:
    """Lesson 12: sliders for the move's duration, the model's and the true stiffness, the plan.

    Parameters
    ----------
    duration : float, default 0.3
        Initial duration, s, in :data:`DURATION_RANGE`.
    k_model, k_true : float, default 8.0
        Initial stiffnesses, N m/rad, in :data:`FEEDFORWARD_K_RANGE`.
    plan : {"rigid", "flat"}, default "flat"
        Initial plan.

    Returns
    -------
    LivePanel
        Controls ``duration``, ``k_model``, ``k_true`` and ``plan`` (a
        :func:`choice` slider read out as ``rigid`` or ``flexible``); view
        :func:`panel_view`.
    """
    kinds = [k for k, _ in PLAN_CHOICES]
    if plan not in kinds:
        raise ValueError(f"plan must be one of {', '.join(map(repr, kinds))}, got {plan!r}")
    lo, hi = FEEDFORWARD_K_RANGE
    controls = {"duration": slider("T", duration, *DURATION_RANGE, 0.05, "s"),
                "k_model": slider("model k", k_model, lo, hi, 0.4, "N m/rad"),
                "k_true": slider("true k", k_true, lo, hi, 0.4, "N m/rad"),
                "plan": choice("plan", float(kinds.index(plan)), range(len(kinds)),
                               labels=[label for _, label in PLAN_CHOICES])}
    return live_panel(panel_view, controls, title="Plan a move for a stiffness")
