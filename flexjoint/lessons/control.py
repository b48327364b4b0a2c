"""Lesson 11, ``notebooks/11_close_the_loop.ipynb``: PD control with the motor or the load encoder.

Its figures (the root locus over the bandwidth for both encoders, step responses at a few
bandwidths, the load's bandwidth against the target) and its panel. The physics is in the
core: :func:`flexjoint.pd_loop`, :func:`flexjoint.critical_bandwidth`,
:func:`flexjoint.held_load`, :func:`flexjoint.root_locus`. The sheet's questions:
:mod:`flexjoint.exercises.questions.control`.
"""

from __future__ import annotations

import functools

import numpy as np

from ..core.control import pd_loop, root_locus
from ..core.model import Joint
from ..core.readouts import fmt
from ..core.stability import DEFAULT_ZETA, critical_bandwidth, held_load
from ..core.validate import real
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, choice, slider
from .browser import live_panel
from .common import short

__all__ = ["SENSOR_STYLES", "LOCUS_BANDWIDTHS", "STEP_TIMES", "STEP_BANDWIDTHS", "root_locus_plot",
           "root_locus_figure", "step_plot", "step_figure", "load_bandwidth_figure",
           "SENSOR_CHOICES", "sensor_choice", "BANDWIDTH_RANGE", "pole_map", "panel_view", "panel"]

#: How lesson 11 draws each encoder's loop: (legend, colour, line style).
SENSOR_STYLES = {"motor": ("motor encoder (y = θ)", "motor", "-"),
                 "load": ("load encoder (y = q)", "load", (0, (6, 2)))}
#: Target bandwidths of the root-locus figure, rad/s.
LOCUS_BANDWIDTHS = np.geomspace(0.5, 40.0, 400)
#: Times of the step responses, s: 0 to 3 s every 5 ms.
STEP_TIMES = np.linspace(0.0, 3.0, 601)
#: Bandwidths of the step-response figure, rad/s, and their line styles.
STEP_BANDWIDTHS = ((2.0, (0, (1, 1.5))), (5.0, (0, (6, 2))), (10.0, "-"))
#: Vertical limits of a step response that leaves them (an unstable loop), per rad of step.
_UNSTABLE_YLIM = (-1.0, 3.0)
#: An overshoot below this share of the step is none.
_NO_OVERSHOOT = 1e-9


def _branches(loci, upper=False):
    """The columns of :func:`root_locus`'s array joined by NaN gaps: x (real), y (imaginary)."""
    x, y = [], []
    for m in range(loci.shape[1]):
        branch = loci[:, m]
        if upper:
            branch = np.where(branch.imag >= 0.0, branch, np.nan)
        x += [branch.real, [np.nan]]
        y += [branch.imag, [np.nan]]
    return np.concatenate(x[:-1]), np.concatenate(y[:-1])


def root_locus_plot(joint, bandwidths=LOCUS_BANDWIDTHS, zeta=DEFAULT_ZETA) -> Plot:
    """The closed-loop poles of both encoders' loops as the target bandwidth grows.

    Parameters
    ----------
    joint : flexjoint.Joint
    bandwidths : array_like, default :data:`LOCUS_BANDWIDTHS`
        Target bandwidths, rad/s, increasing.
    zeta : float, default 0.7
        Damping ratio of the rigid-body tuning, dimensionless.

    Returns
    -------
    Plot
        Keys ``motor`` and ``load`` (every branch, gaps between them), ``open`` (the
        joint's own poles, where both loci start), ``zeros_motor`` (the roots of ``Jl s**2
        + c s + k``, where two motor-loop poles end) and, when ``c > 0``, ``zero_load``
        (``-k/c``) and ``crossing`` (the load loop's pair on the imaginary axis at the
        critical bandwidth); real part in 1/s, imaginary part in rad/s.
    """
    curves = []
    for sensor in ("motor", "load"):
        label, color, style = SENSOR_STYLES[sensor]
        x, y = _branches(root_locus(joint, bandwidths, sensor, zeta))
        curves.append(Curve(sensor, label, x, y, color, linestyle=style))
    J = joint.total_inertia
    open_poles = np.roots([joint.Jm * joint.Jl, joint.c * J, joint.k * J])
    curves.append(Curve("open", "joint alone (twist mode)", open_poles.real, open_poles.imag,
                        "black", marker="o"))
    zeros = np.roots([joint.Jl, joint.c, joint.k])
    curves.append(Curve("zeros_motor", "zeros of N_θ (the held load)", zeros.real, zeros.imag,
                        "bluish_green", marker="o"))
    if joint.c > 0:
        curves.append(Curve("zero_load", "zero of N_q (−k/c)", -joint.k / joint.c, 0.0,
                            "reddish_purple", marker="o"))
        wc = critical_bandwidth(joint, "load", zeta)
        p = pd_loop(joint, wc, "load", zeta).poles
        p = p[np.argsort(np.abs(p.real))[:2]]
        curves.append(Curve("crossing", f"load loop at ωc = {fmt(wc, 3)} rad/s", 0.0 * p.real,
                            p.imag, "vermillion", marker="o"))
    return Plot(curves, "Real part σ (1/s)", "Imaginary part ω (rad/s)")


def root_locus_figure(joint, bandwidths=LOCUS_BANDWIDTHS, zeta=DEFAULT_ZETA,
                      xlim=None) -> Chart:
    """Lesson 11: the root locus over the target bandwidth, both encoders on one figure.

    Parameters
    ----------
    joint : flexjoint.Joint
    bandwidths : array_like, default :data:`LOCUS_BANDWIDTHS`
        Target bandwidths, rad/s, increasing.
    zeta : float, default 0.7
        Damping ratio of the tuning, dimensionless.
    xlim : (float, float), optional
        Limits of the real axis, 1/s (the far-left poles of a stiff motor loop
        leave them); default ``(-4.5 * antiresonance, 1.5 * antiresonance)``.

    Returns
    -------
    Chart
        See :func:`root_locus_plot`.
    """
    plot = root_locus_plot(joint, bandwidths, zeta)
    wc = critical_bandwidth(joint, "load", zeta)
    h = held_load(joint)
    lo, hi = float(np.min(bandwidths)), float(np.max(bandwidths))
    crossing = (f"the load loop crosses into the right half-plane at ωb = {fmt(wc, 3)} rad/s"
                if wc > 0 else "the load loop starts in the right half-plane (c = 0)")
    desc = (f"Closed-loop poles as the target bandwidth ωb grows from {short(lo)} to "
            f"{short(hi)} rad/s, k = {short(joint.k)} N m/rad, c = {short(joint.c)} N m s/rad: "
            f"both loci start at the joint's own poles; two motor-loop poles end at the held "
            f"load's zeros (ωa = {fmt(h.antiresonance, 3)} rad/s, ζa = {fmt(h.damping_ratio, 4)}) "
            f"and stay left of the imaginary axis; {crossing}.")
    c = chart([plot], desc, height=4.6)
    ax = c.figure.axes[0]
    wa = joint.antiresonance
    ax.set_xlim(*(xlim if xlim is not None else (-4.5 * wa, 1.5 * wa)))
    ax.set_ylim(-4.0 * wa, 4.0 * wa)
    ax.axvline(0.0, color="#888888", linewidth=0.8, zorder=0)
    return c


def step_plot(joint, sensor, bandwidths=STEP_BANDWIDTHS, t=STEP_TIMES, zeta=DEFAULT_ZETA,
              r=1.0) -> Plot:
    """Motor coordinate and load angle after a reference step, for one encoder at a few bandwidths.

    Parameters
    ----------
    joint : flexjoint.Joint
    sensor : {"motor", "load"}
    bandwidths : sequence of (float, line style), default :data:`STEP_BANDWIDTHS`
        Target bandwidths, rad/s, and how each is drawn.
    t : array_like, default :data:`STEP_TIMES`
        Times, s.
    zeta : float, default 0.7
        Damping ratio of the tuning, dimensionless.
    r : float, default 1.0
        The step, rad.

    Returns
    -------
    Plot
        Keys ``theta_<sensor>_<wb>``, ``q_<sensor>_<wb>`` (rad) and ``reference_<sensor>``; vertical limits fixed
        when a loop is unstable.
    """
    curves, unstable = [], False
    for wb, style in bandwidths:
        loop = pd_loop(joint, wb, sensor, zeta)
        s = loop.step(t, r)
        unstable |= not loop.stable
        tag = f"ωb = {short(wb)}" + ("" if loop.stable else " (unstable)")
        curves.append(Curve(f"theta_{sensor}_{short(wb)}", f"θ, {tag}", t, s.theta, "motor",
                            linestyle=style))
        curves.append(Curve(f"q_{sensor}_{short(wb)}", f"q, {tag}", t, s.q, "load", linestyle=style))
    curves.append(Curve(f"reference_{sensor}", "reference r", t, float(r), "reference",
                        dashed=True))
    ylim = tuple(r * v for v in _UNSTABLE_YLIM) if unstable else None
    return Plot(curves, "Time (s)", f"{sensor.capitalize()}-encoder loop: angle (rad)", ylim=ylim)


def step_figure(joint, bandwidths=STEP_BANDWIDTHS, t=STEP_TIMES, zeta=DEFAULT_ZETA) -> Chart:
    """Lesson 11: step responses of θ and q with each encoder at a few bandwidths.

    Parameters
    ----------
    joint : flexjoint.Joint
    bandwidths : sequence of (float, line style), default :data:`STEP_BANDWIDTHS`
        Target bandwidths, rad/s.
    t : array_like, default :data:`STEP_TIMES`
        Times, s.
    zeta : float, default 0.7
        Damping ratio of the tuning, dimensionless.

    Returns
    -------
    Chart
        Top: the motor-encoder loop; bottom: the load-encoder loop (:func:`step_plot`).
    """
    said = []
    for sensor in ("motor", "load"):
        parts = []
        for wb, _ in bandwidths:
            loop = pd_loop(joint, wb, sensor, zeta)
            if loop.stable:
                peak = float(np.max(loop.step(t).q))
                parts.append(f"{short(wb)} rad/s: load peak {fmt(peak, 3)} rad")
            else:
                parts.append(f"{short(wb)} rad/s: unstable")
        said.append(f"{sensor} encoder — " + ", ".join(parts))
    ws = ", ".join(short(wb) for wb, _ in bandwidths)
    desc = (f"Motor coordinate θ (blue) and load angle q (orange) after a 1 rad reference step "
            f"at ωb = {ws} rad/s, k = {short(joint.k)} N m/rad, c = {short(joint.c)} N m s/rad; "
            f"{'; '.join(said)}.")
    return chart([step_plot(joint, s, bandwidths, t, zeta) for s in ("motor", "load")], desc,
                 height=7.4)


def load_bandwidth_figure(joint, bandwidths=None, zeta=DEFAULT_ZETA) -> Chart:
    """Lesson 11: the load's −3 dB bandwidth against the target, for both encoders.

    Parameters
    ----------
    joint : flexjoint.Joint
    bandwidths : array_like, optional
        Target bandwidths, rad/s (default 0.5 to 100 antiresonances' tenths:
        ``geomspace(0.05, 10, 121) * antiresonance``).
    zeta : float, default 0.7
        Damping ratio of the tuning, dimensionless.

    Returns
    -------
    Chart
        Keys ``motor``, ``load`` (``nan`` where the loop is unstable), ``target``
        (the rigid body's, dashed) and ``held`` (the held load's bandwidth, the
        motor loop's limit); rad/s against rad/s, log axes.
    """
    wa = joint.antiresonance
    w = (np.geomspace(0.05, 10.0, 121) * wa if bandwidths is None
         else np.asarray(bandwidths, dtype=float))
    curves = []
    for sensor in ("motor", "load"):
        label, color, style = SENSOR_STYLES[sensor]
        bw = np.array([pd_loop(joint, float(wb), sensor, zeta).load_bandwidth for wb in w])
        curves.append(Curve(sensor, label, w, bw, color, linestyle=style))
    h = held_load(joint)
    curves.append(Curve("held", "the held load's bandwidth", w, h.bandwidth, "bluish_green",
                        linestyle=(0, (7, 2, 1.5, 2))))
    curves.append(Curve("target", "load bandwidth = ωb (a rigid joint)", w, w, "black",
                        linestyle=(0, (1, 1.5))))
    wc = critical_bandwidth(joint, "load", zeta)
    desc = (f"The load's −3 dB bandwidth against the target ωb (k = {short(joint.k)} N m/rad, "
            f"c = {short(joint.c)} N m s/rad): with the motor encoder it follows ωb at first, "
            f"then stops near the held load's {fmt(h.bandwidth, 3)} rad/s; with the load "
            f"encoder it ends where the loop turns unstable, ωb = {fmt(wc, 3)} rad/s.")
    return chart([Plot(curves, "Target bandwidth ωb (rad/s)", "Load bandwidth (rad/s)",
                       xscale="log", yscale="log")], desc, height=3.8)


#: The encoders of the panel, in slider order, and what the slider shows.
SENSOR_CHOICES = (("motor", "motor"), ("load", "load"))
#: Target bandwidths the panel's slider offers, rad/s.
BANDWIDTH_RANGE = (1.0, 40.0)


def sensor_choice(sensor) -> str:
    """The encoder that the panel's `sensor` slider selects.

    Parameters
    ----------
    sensor : float
        Index into :data:`SENSOR_CHOICES` (0 motor, 1 load), dimensionless.

    Returns
    -------
    str
        ``"motor"`` or ``"load"``.

    Raises
    ------
    ValueError, TypeError
        `sensor` is not one of the indices (the message names it).
    """
    index = real(sensor, "sensor", "encoder index")
    if index not in range(len(SENSOR_CHOICES)):
        raise ValueError(f"sensor (encoder index) must be 0 or 1 (motor, load), got {index!r}")
    return SENSOR_CHOICES[int(index)][0]


def _upper(poles):
    """The poles in the upper half-plane and on the real axis: their real and imaginary parts."""
    p = np.asarray(poles)
    p = p[p.imag >= 0.0]
    return p.real, p.imag


@functools.lru_cache(maxsize=64)
def _locus(c: float, sensor: str, k: float, zeta: float):
    """Every pole over the panel's bandwidths, upper half-plane, as dots (cached per setting)."""
    joint = Joint(k=k, c=c)
    x, y = [], []
    for wb in np.geomspace(*BANDWIDTH_RANGE, 40):
        re, im = _upper(pd_loop(joint, float(wb), sensor, zeta).poles)
        x += list(re)
        y += list(im)
    return np.array(x), np.array(y)


def pole_map(loop) -> Plot:
    """The panel's pole map: the loop's poles, where they go as ωb grows, and the zeros.

    Parameters
    ----------
    loop : flexjoint.PDLoop

    Returns
    -------
    Plot
        Upper half-plane (the lower one mirrors it). Keys ``locus`` (the poles at 40
        bandwidths over :data:`BANDWIDTH_RANGE`), ``zeros`` (of ``N_y``: where two poles
        end) and ``poles`` (this setting); real part in 1/s, imaginary part in rad/s.
    """
    j = loop.joint
    lx, ly = _locus(j.c, loop.sensor, j.k, loop.zeta)
    if loop.sensor == "motor":
        zeros = np.roots([j.Jl, j.c, j.k])
        zx, zy = _upper(zeros)
        zlabel = "zeros of N_θ (held load)"
    else:
        zx, zy = (np.array([-j.k / j.c]), np.array([0.0])) if j.c > 0 else (np.zeros(0),
                                                                           np.zeros(0))
        zlabel = "zero of N_q (−k/c)"
    px, py = _upper(loop.poles)
    color = SENSOR_STYLES[loop.sensor][1]
    return Plot([Curve("locus", "poles as ωb grows", lx, ly, "sky_blue", marker="."),
                 Curve("zeros", zlabel, zx, zy, "bluish_green", marker="o"),
                 Curve("poles", "poles at this ωb", px, py, color, marker="o")],
                "Real part σ (1/s)", "Imaginary part ω (rad/s)")


def panel_view(bandwidth=8.0, c=0.2, sensor=0.0, *, k=8.0, zeta=DEFAULT_ZETA, r=1.0) -> View:
    """Lesson 11's panel: a PD loop on one encoder, its load's step response and its poles.

    Parameters
    ----------
    bandwidth : float, default 8.0
        Target bandwidth ``omega_b`` of the rigid-body tuning, rad/s.
    c : float, default 0.2
        Coupling damping, N m s/rad.
    sensor : float, default 0.0
        Index into :data:`SENSOR_CHOICES`: 0 the motor encoder, 1 the load encoder.
    k : float, default 8.0
        Stiffness, N m/rad.
    zeta : float, default 0.7
        Damping ratio of the tuning, dimensionless.
    r : float, default 1.0
        The reference step, rad.

    Returns
    -------
    View
        Top: the load angle and the motor coordinate after the step, with the
        reference (rad; fixed limits when the loop is unstable); bottom:
        :func:`pole_map`. Readouts of the gains, stability, the critical bandwidth,
        the held load's damping and the pole nearest it.
    """
    name = sensor_choice(sensor)
    joint = Joint(k=k, c=c)
    loop = pd_loop(joint, bandwidth, name, zeta)
    r = real(r, "r", "rad")
    t = STEP_TIMES
    s = loop.step(t, r)
    label, color, style = SENSOR_STYLES[name]
    step = Plot([Curve("q", "load angle q", t, s.q, "load"),
                 Curve("theta", "motor coordinate θ", t, s.theta, "motor",
                       linestyle=(0, (1, 1.5))),
                 Curve("reference", "reference r", t, r, "reference", dashed=True)],
                "Time (s)", "Angle (rad)",
                ylim=None if loop.stable else (r * _UNSTABLE_YLIM[0], r * _UNSTABLE_YLIM[1]))
    h = loop.held
    wc = loop.critical_bandwidth
    if name == "motor":
        critical = "none (stable)"
    elif wc == 0.0:
        critical = "0 (c = 0)"
    else:
        critical = fmt(wc, 3)
    if loop.stable:
        over = float(np.max(s.q)) / r - 1.0
        overshoot = fmt(100.0 * over, 1) if over > _NO_OVERSHOOT else "none"
    else:
        overshoot = "unbounded"
    readouts = [
        ("Encoder", name),
        ("Kp = J ωb² (N m/rad)", fmt(loop.Kp, 3)),
        ("Kd = 2 ζc J ωb (N m s/rad)", fmt(loop.Kd, 3)),
        ("Closed loop", "stable" if loop.stable else "unstable"),
        ("Critical bandwidth ωc (rad/s)", critical),
        ("Held load: ωa (rad/s)", fmt(h.antiresonance, 3)),
        ("Held load: damping ζa", fmt(h.damping_ratio, 4)),
        ("Pole nearest it: |p| (rad/s)", fmt(loop.load_pole_frequency, 3)),
        ("Pole nearest it: damping", fmt(loop.load_pole_damping, 4)),
        ("Load overshoot (%)", overshoot),
    ]
    state = "stable" if loop.stable else "unstable"
    description = (f"PD control with the {label} at ωb = {short(bandwidth)} rad/s, c = "
                   f"{short(c)} N m s/rad: the loop is {state}; the load's step response "
                   f"(top) and the closed-loop poles in the upper half-plane (bottom).")
    return View([step, pole_map(loop)], description, readouts,
                f"Kp = {fmt(loop.Kp, 3)} N m/rad, Kd = {fmt(loop.Kd, 3)} N m s/rad.")


def panel(bandwidth=8.0, c=0.2, sensor="motor") -> LivePanel:
    """Lesson 11: sliders for the target bandwidth, the damping and the encoder.

    Parameters
    ----------
    bandwidth : float, default 8.0
        Initial target bandwidth, rad/s, in :data:`BANDWIDTH_RANGE`.
    c : float, default 0.2
        Initial coupling damping, N m s/rad (0 to 1.5).
    sensor : {"motor", "load"}, default "motor"
        Initial encoder.

    Returns
    -------
    LivePanel
        Controls ``bandwidth``, ``c`` and ``sensor`` (a :func:`choice` slider read out as
        ``motor`` or ``load``); view :func:`panel_view`.
    """
    names = [n for n, _ in SENSOR_CHOICES]
    if sensor not in names:
        raise ValueError(f"sensor must be one of {', '.join(map(repr, names))}, got {sensor!r}")
    lo, hi = BANDWIDTH_RANGE
    controls = {"bandwidth": slider("ωb", bandwidth, lo, hi, 0.5, "rad/s"),
                "c": slider("c", c, 0.0, 1.5, 0.05, "N m s/rad"),
                "sensor": choice("encoder", float(names.index(sensor)), range(len(names)),
                                 labels=[label for _, label in SENSOR_CHOICES])}
    return live_panel(panel_view, controls, title="Close the loop on the motor or the load")
