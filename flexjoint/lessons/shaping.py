"""Lesson 10, ``notebooks/10_move_without_ringing.ipynb``: ZV and ZVD input shapers.

Its figures (shaped steps, the sensitivity to a wrong stiffness) and its panel. The
shapers, the shaped step, the settling time and the tolerance band are in
:mod:`flexjoint.core.shaping`. The sheet's questions: :mod:`flexjoint.exercises.questions.shaping`.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..core.model import Joint
from ..core.piecewise import solve_piecewise
from ..core.readouts import fmt
from ..core.shaping import (
    residual_vibration,
    settling_time,
    shaped_step,
    shaper_sensitivity,
    tolerance_band,
)
from ..core.validate import positive, real
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, choice, slider
from .browser import live_panel
from .common import LESSON_TIMES, short

__all__ = ["SHAPER_STYLES", "shaped_steps_figure", "SENSITIVITY_RATIOS", "sensitivity_plot",
           "sensitivity_mark", "sensitivity_figure", "SHAPER_CHOICES", "shaper_choice", "SHAPING_K_RANGE",
           "panel_view", "panel"]

#: How lessons 10's figures draw each shaper: (legend, colour, line style).
SHAPER_STYLES = {"none": ("plain step", "reddish_purple", "-"),
                 "zv": ("ZV", "blue", "-"),
                 "zvd": ("ZVD", "bluish_green", (0, (7, 2.5)))}
#: A residual vibration below this, rad, is rounding: described as no ringing.
_NO_RINGING = 1e-12


def shaped_steps_figure(joint, u=1.0, kinds=("none", "zv", "zvd"), t=LESSON_TIMES) -> Chart:
    """Lesson 10: the twist after a plain and a shaped torque step, and the torques.

    Parameters
    ----------
    joint : flexjoint.Joint
        Underdamped; the shapers are designed for it and drive it.
    u : float, default 1.0
        Size of the step, N m.
    kinds : sequence of {"none", "zv", "zvd"}, default all three
        Which commands to draw.
    t : array_like, shape (n,), default :data:`LESSON_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Top: the twist of each command (keys ``twist_<kind>``) and the dashed
        equilibrium twist, rad; bottom: the torques (``torque_<kind>``), N m;
        against time (s).
    """
    twists, torques, said = [], [], []
    for kind in kinds:
        label, color, style = SHAPER_STYLES[kind]
        segments = shaped_step(joint, kind, u)
        r = solve_piecewise(joint, t, segments)
        twists.append(Curve(f"twist_{kind}", label, t, r.twist, color, linestyle=style))
        torques.append(Curve(f"torque_{kind}", label, t, r.u, color, linestyle=style))
        R = residual_vibration(joint, segments)
        left = f"{fmt(R, 4)} rad of ringing" if R >= _NO_RINGING else "no ringing"
        said.append(f"the plain step leaves {left}" if kind == "none" else
                    f"{label}, complete at {fmt(segments[-1][0], 4)} s, leaves {left}")
        eq = float(r.relative_equilibrium_twist[-1])
    twists.append(Curve("equilibrium", "equilibrium twist", t, eq, "reference", dashed=True))
    desc = (f"Twist after a {short(u)} N m torque step at k = {short(joint.k)} N m/rad, c = "
            f"{short(joint.c)} N m s/rad (top) and the torques (bottom): about the equilibrium "
            f"{fmt(eq, 4)} rad, {'; '.join(said)}.")
    return chart([Plot(twists, "Time (s)", "Twist (rad)"),
                  Plot(torques, "Time (s)", "Motor torque u (N m)")], desc)


#: True-over-assumed stiffness ratios of lesson 10's sensitivity figure.
SENSITIVITY_RATIOS = np.linspace(0.4, 1.8, 281)


def sensitivity_plot(joint, ratios=SENSITIVITY_RATIOS, *, limit=0.05, against="ratio",
                     mark=None) -> Plot:
    """Residual vibration of ZV and ZVD relative to the plain step, against the stiffness error.

    Parameters
    ----------
    joint : flexjoint.Joint
        The joint the shapers are designed for (the assumed one).
    ratios : array_like, default :data:`SENSITIVITY_RATIOS`
        True over assumed stiffness, dimensionless (every true joint
        underdamped).
    limit : float, default 0.05
        A tolerance drawn as a dashed line, as a share of the plain step's vibration.
    against : {"ratio", "stiffness"}, default "ratio"
        The x axis: the ratio itself, or the true stiffness ``ratio * joint.k``
        (N m/rad) with short labels that fit a small live chart.
    mark : (float, float), optional
        A point ``(x, relative vibration)`` to mark, `x` in the unit of the x
        axis (a live panel's current setting).

    Returns
    -------
    Plot
        Keys ``zv``, ``zvd`` (in % of the plain step), ``limit`` and, with
        `mark`, ``now``.
    """
    if against not in ("ratio", "stiffness"):
        raise ValueError(f"against must be 'ratio' or 'stiffness', got {against!r}")
    r = np.asarray(ratios, dtype=float)
    x = r if against == "ratio" else r * joint.k
    curves = [Curve(kind, f"{SHAPER_STYLES[kind][0]} shaper", x,
                    100.0 * shaper_sensitivity(joint, kind, r), SHAPER_STYLES[kind][1],
                    linestyle=SHAPER_STYLES[kind][2]) for kind in ("zv", "zvd")]
    curves.append(Curve("limit", f"{short(100 * limit)} % of the plain step's", x,
                        100.0 * limit, "vermillion", dashed=True))
    if mark is not None:
        curves.append(sensitivity_mark(*mark))
    if against == "ratio":
        return Plot(curves, "True / assumed stiffness (ratio)",
                    "Residual vibration (% of plain step)")
    return Plot(curves, "True stiffness k (N m/rad)", "Vibration (%)")


def sensitivity_mark(x, value) -> Curve:
    """The marker of one setting on :func:`sensitivity_plot`.

    Parameters
    ----------
    x : float
        Where on the x axis: the stiffness ratio (dimensionless) or the true
        stiffness (N m/rad), as the plot's `against`.
    value : float
        Residual vibration relative to the plain step, as a share (drawn in %).

    Returns
    -------
    Curve
        Key ``now``.
    """
    return Curve("now", "this setting", float(x), 100.0 * float(value), "black", marker="o")


def sensitivity_figure(joint, ratios=SENSITIVITY_RATIOS, limit=0.05) -> Chart:
    """Lesson 10: how much vibration ZV and ZVD leave when the stiffness is wrong.

    Parameters
    ----------
    joint : flexjoint.Joint
        The joint the shapers are designed for.
    ratios : array_like, default :data:`SENSITIVITY_RATIOS`
        True over assumed stiffness, increasing, dimensionless.
    limit : float, default 0.05
        The tolerance drawn and quoted, as a share of the plain step's vibration.

    Returns
    -------
    Chart
        See :func:`sensitivity_plot`.
    """
    plot = sensitivity_plot(joint, ratios, limit=limit)
    bands = {c.key: tolerance_band(c.x, np.asarray(c.y) / 100.0, limit)
             for c in plot.curves if c.key in ("zv", "zvd")}
    desc = (f"Residual vibration of a shaped step relative to the plain step when the true "
            f"stiffness differs from the assumed {short(joint.k)} N m/rad: both vanish at ratio "
            f"1; ZV stays below {short(100 * limit)} % from {fmt(bands['zv'][0], 3)} to "
            f"{fmt(bands['zv'][1], 3)}, ZVD from {fmt(bands['zvd'][0], 3)} to "
            f"{fmt(bands['zvd'][1], 3)}.")
    return chart([plot], desc, height=3.8)


#: The shaper kinds of lesson 10's panel, in slider order, and what the slider shows.
SHAPER_CHOICES = (("none", "none"), ("zv", "ZV"), ("zvd", "ZVD"))


def shaper_choice(kind) -> tuple[str, str]:
    """The shaper that the panel's `kind` slider selects.

    Parameters
    ----------
    kind : float
        Index into :data:`SHAPER_CHOICES` (0, 1 or 2), dimensionless.

    Returns
    -------
    tuple of str
        ``(name, label)``: the name :func:`flexjoint.shaper` takes and what the slider shows.

    Raises
    ------
    ValueError, TypeError
        `kind` is not one of the indices (the message names it).
    """
    index = real(kind, "kind", "shaper index")
    if index not in range(len(SHAPER_CHOICES)):
        raise ValueError(f"kind (shaper index) must be 0, 1 or 2 (none, ZV, ZVD), got {index!r}")
    return SHAPER_CHOICES[int(index)]
#: Stiffnesses lesson 10's sliders offer, N m/rad (both the assumed and the true one).
SHAPING_K_RANGE = (2.0, 32.0)


@functools.lru_cache(maxsize=64)
def _sensitivity_curves(k_assumed: float, c: float) -> Plot:
    """The sensitivity plot over every true stiffness the panel offers (cached per design)."""
    lo, hi = SHAPING_K_RANGE
    ratios = np.linspace(lo / k_assumed, hi / k_assumed, 121)
    return sensitivity_plot(Joint(k=k_assumed, c=c), ratios, against="stiffness")


def panel_view(k_assumed=8.0, k_true=8.0, kind=1.0, *, c=0.2, u=1.0) -> View:
    """Lesson 10's panel: a step shaped for one stiffness, driving a joint of another.

    Parameters
    ----------
    k_assumed : float, default 8.0
        Stiffness the shaper is designed for, N m/rad.
    k_true : float, default 8.0
        Stiffness of the joint the command drives, N m/rad.
    kind : float, default 1.0
        Index into :data:`SHAPER_CHOICES`: 0 no shaper, 1 ZV, 2 ZVD.
    c : float, default 0.2
        Coupling damping of both joints, N m s/rad.
    u : float, default 1.0
        Size of the step, N m.

    Returns
    -------
    View
        Top: the twist of the true joint under the command and under the
        plain step, with its equilibrium (rad); middle: the command (N m);
        bottom: :func:`flexjoint.lessons.shaping.sensitivity_plot` of both shapers
        against every true stiffness the panel offers, this setting marked. Readouts of the shaper, the delay and the residual vibration.
    """
    k_assumed = positive(k_assumed, "k_assumed", "N m/rad")
    k_true = positive(k_true, "k_true", "N m/rad")
    name, label = shaper_choice(kind)
    assumed, true = Joint(k=k_assumed, c=c), Joint(k=k_true, c=c)
    segments = shaped_step(assumed, name, u)
    plain_segments = [(0.0, float(u))]
    t = LESSON_TIMES
    shaped = solve_piecewise(true, t, segments)
    plain = solve_piecewise(true, t, plain_segments)
    R, R0 = residual_vibration(true, segments), residual_vibration(true, plain_segments)
    if R < _NO_RINGING:
        R = 0.0   # rounding (about 1e-17 rad where the shaper is designed for the true joint)
    eq = float(shaped.relative_equilibrium_twist[-1])
    color, style = SHAPER_STYLES[name][1:]
    legend = "plain step (no shaper)" if name == "none" else f"{label}-shaped step"
    twist_plot = Plot([
        Curve("plain", "plain step", t, plain.twist, "reddish_purple",
                    linestyle=(0, (1, 1.5))),
        Curve("shaped", legend, t, shaped.twist, color, linestyle=style),
        Curve("equilibrium", "equilibrium twist", t, eq, "reference", dashed=True)],
        "Time (s)", "Twist (rad)")
    torque_plot = Plot([Curve("command", legend, t, shaped.u, color, linestyle=style)],
                       "Time (s)", "Torque u (N m)")
    ratio = k_true / k_assumed
    base = _sensitivity_curves(float(k_assumed), float(c))
    sensitivity = base._replace(curves=[*base.curves, sensitivity_mark(k_true, R / R0)])
    settle = settling_time(t, shaped.twist, eq)
    times = [s for s, _ in segments]
    amplitudes = np.diff([0.0] + [v for _, v in segments]) / u
    readouts = [
        ("Shaper", label),
        ("Designed for fd (Hz)", fmt(assumed.damped_frequency_hz, 4)),
        ("True fd (Hz)", fmt(true.damped_frequency_hz, 4)),
        ("Impulse amplitudes", " / ".join(fmt(a, 4) for a in amplitudes)),
        ("Impulse times (s)", " / ".join(fmt(s, 4) for s in times)),
        ("Command complete after (s)", fmt(times[-1], 4)),
        ("Residual vibration R (rad)", fmt(R)),
        ("R relative to the plain step (%)", fmt(100.0 * R / R0, 2)),
        ("Twist within ±5 % of δ_eq from (s)",
         fmt(settle, 3) if math.isfinite(settle) else f"> {t[-1]:g}"),
    ]
    how = "unshaped" if name == "none" else f"{label}-shaped for k = {k_assumed:g} N m/rad"
    description = (f"A {u:g} N m torque step, {how}, drives a joint of k = {k_true:g} N m/rad: "
                   f"it leaves {fmt(100 * R / R0, 1)} % of the plain step's ringing "
                   f"({fmt(R, 4)} rad).")
    return View([twist_plot, torque_plot, sensitivity], description, readouts,
                f"True / assumed stiffness = {fmt(ratio, 3)}.")


def panel(k_assumed=8.0, k_true=8.0, kind="zv") -> LivePanel:
    """Lesson 10: sliders for the assumed and the true stiffness and the shaper kind.

    Parameters
    ----------
    k_assumed, k_true : float, default 8.0
        Initial stiffnesses, N m/rad, in :data:`SHAPING_K_RANGE`.
    kind : {"none", "zv", "zvd"}, default "zv"
        Initial shaper.

    Returns
    -------
    LivePanel
        Controls ``k_assumed``, ``k_true`` and ``kind`` (a :func:`choice`
        slider read out as ``none``, ``ZV`` or ``ZVD``); view :func:`panel_view`.
    """
    names = [n for n, _ in SHAPER_CHOICES]
    if kind not in names:
        raise ValueError(f"kind must be one of {', '.join(map(repr, names))}, got {kind!r}")
    lo, hi = SHAPING_K_RANGE
    controls = {"k_assumed": slider("assumed k", k_assumed, lo, hi, 0.5, "N m/rad"),
                "k_true": slider("true k", k_true, lo, hi, 0.5, "N m/rad"),
                "kind": choice("shaper", float(names.index(kind)), range(len(names)),
                               labels=[label for _, label in SHAPER_CHOICES])}
    return live_panel(panel_view, controls, title="Shape a torque step for a stiffness")
