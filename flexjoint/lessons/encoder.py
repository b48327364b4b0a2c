"""Lesson 08, ``notebooks/08_what_the_encoder_sees.ipynb``: motor versus load sensing.

Its figures (the Bode plot of θ and q per motor torque, the load's motion per motor
motion, the servo move) and its Bode panel. The physics they draw is in the core
(:func:`flexjoint.frequency_response`, :func:`flexjoint.core.frequency.load_per_motor`,
:func:`flexjoint.core.servo.servo_move`). The sheet's questions:
:mod:`flexjoint.exercises.questions.encoder`.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ..core.frequency import frequency_response, load_per_motor
from ..core.model import Joint
from ..core.readouts import fmt
from ..core.servo import ServoMove
from ..core.validate import positive
from ..view.chart import Chart, Curve, Plot, chart
from ..view.panel import LivePanel, View, slider
from .browser import live_panel
from .common import short

__all__ = ["BODE_OMEGA", "bode_omega", "bode_plots", "bode_description", "bode_figure",
           "load_per_motor_figure", "servo_move_figure", "panel_view", "panel"]

#: Frequencies of lesson 8's Bode plots, rad/s: three whole decades, 1 to 1000 rad/s, evenly
#: spaced on a log axis (a live chart's log axis spans whole decades).
BODE_OMEGA = np.geomspace(1.0, 1000.0, 481)


def bode_omega(joint, omega=BODE_OMEGA) -> np.ndarray:
    """`omega` with the joint's antiresonance and resonance added, sorted.

    Parameters
    ----------
    joint : flexjoint.Joint
    omega : array_like, default :data:`BODE_OMEGA`
        Angular frequencies, rad/s (> 0).

    Returns
    -------
    ndarray
        The sorted, unique frequencies, rad/s, including ``joint.antiresonance``
        and ``joint.natural_frequency``, so the dip and the peak are sampled
        where they are.
    """
    w = np.asarray(omega, dtype=float).reshape(-1)
    return np.unique(np.concatenate([w, [joint.antiresonance, joint.natural_frequency]]))


def bode_plots(joint, omega=BODE_OMEGA) -> list[Plot]:
    """Bode magnitude and phase of the motor coordinate and the load angle per motor torque.

    Parameters
    ----------
    joint : flexjoint.Joint
        A damped joint (``c > 0``): without damping the peak and the dip are
        infinite.
    omega : array_like, default :data:`BODE_OMEGA`
        Angular frequencies, rad/s (> 0); the antiresonance and the resonance
        are added (:func:`bode_omega`).

    Returns
    -------
    list of Plot
        Top: ``theta_mag`` and ``q_mag``, ``20 log10 |G|`` of
        :func:`flexjoint.frequency_response` (dB re 1 rad/(N m)), with markers
        ``antiresonance`` and ``resonance`` on the motor's curve, the vertical
        limits from 20 dB under the motor's curve to above the peaks. Bottom:
        ``theta_phase`` and ``q_phase``, its continuous phase (deg).
    """
    if not joint.c > 0.0:
        raise ValueError(f"c (N m s/rad) must be greater than 0 for a Bode plot (without "
                         f"damping the peak is infinite), got {joint.c!r}")
    w = bode_omega(joint, omega)
    fr = frequency_response(joint, w)
    marks = frequency_response(joint, [joint.antiresonance, joint.natural_frequency])
    at = marks.magnitude_db("theta")
    theta_db, q_db = fr.magnitude_db("theta"), fr.magnitude_db("q")
    # From 20 dB under the motor's curve to just above the peaks: the load's steep tail may
    # leave the chart at the bottom, the dip and the peak keep their room.
    limits = (10.0 * math.floor((float(theta_db.min()) - 20.0) / 10.0),
              10.0 * math.ceil((max(float(theta_db.max()), float(q_db.max())) + 5.0) / 10.0))
    magnitude = Plot([
        Curve("theta_mag", "motor θ/u", w, theta_db, "motor"),
        Curve("q_mag", "load q/u", w, q_db, "load"),
        Curve("antiresonance", "antiresonance ωa = √(k/Jl)", joint.antiresonance, at[0],
              "black", marker="v"),
        Curve("resonance", "resonance ωn = √(k/μ)", joint.natural_frequency, at[1],
              "vermillion", marker="^")],
        "Frequency ω (rad/s)", "Magnitude (dB)", xscale="log", ylim=limits)
    phase = Plot([
        Curve("theta_phase", "motor θ/u", w, fr.phase_deg("theta"), "motor"),
        Curve("q_phase", "load q/u", w, fr.phase_deg("q"), "load")],
        "Frequency ω (rad/s)", "Phase (deg)", xscale="log")
    return [magnitude, phase]


def _joint_numbers(joint) -> str:
    return f"k = {short(joint.k)} N m/rad, c = {short(joint.c)} N m s/rad"


def bode_description(joint, plots_: Sequence[Plot]) -> str:
    """The one-line description of :func:`bode_plots` for `joint`.

    Parameters
    ----------
    joint : flexjoint.Joint
    plots_ : sequence of Plot
        What :func:`bode_plots` returned for `joint` (its markers and the
        motor's phase are quoted).

    Returns
    -------
    str
    """
    curves = {c.key: c for p in plots_ for c in p.curves}
    dip, peak = float(curves["antiresonance"].y), float(curves["resonance"].y)
    top = float(np.max(curves["theta_phase"].y))
    low = float(np.min(curves["q_phase"].y))
    return (f"Bode plot of θ and q per N m of motor torque ({_joint_numbers(joint)}): θ/u "
            f"dips to {fmt(dip, 1)} dB at the antiresonance {fmt(joint.antiresonance, 3)} "
            f"rad/s and reaches {fmt(peak, 1)} dB at the resonance "
            f"{fmt(joint.natural_frequency, 3)} rad/s; q/u shares the resonance but has no dip. "
            f"θ's phase climbs to {fmt(top, 1)}° between them and never leaves -180° to 0°, "
            f"while q's falls past -180° to {fmt(low, 1)}°.")


def bode_figure(joint, omega=BODE_OMEGA) -> Chart:
    """Lesson 8: the Bode plot of the motor coordinate and the load angle.

    Parameters
    ----------
    joint : flexjoint.Joint
        A damped joint (``c > 0``).
    omega : array_like, default :data:`BODE_OMEGA`
        Angular frequencies, rad/s.

    Returns
    -------
    Chart
        Magnitude (dB) and phase (deg) against frequency (rad/s, log axis);
        see :func:`bode_plots`.
    """
    chart_plots = bode_plots(joint, omega)
    return chart(chart_plots, bode_description(joint, chart_plots), height=5.6)


#: Colours of the curves of a few damping values in one figure.
_DAMPING_COLORS = ("sky_blue", "bluish_green", "reddish_purple", "orange")


def load_per_motor_figure(k=8.0, dampings=(0.05, 0.2, 0.5), omega=BODE_OMEGA) -> Chart:
    """Lesson 8: the load's motion per motor motion, for a few dampings.

    Parameters
    ----------
    k : float, default 8.0
        Stiffness, N m/rad (course inertias).
    dampings : sequence of float, default (0.05, 0.2, 0.5)
        Coupling dampings, N m s/rad (> 0), at most four.
    omega : array_like, default :data:`BODE_OMEGA`
        Angular frequencies, rad/s.

    Returns
    -------
    Chart
        ``|q/theta|`` (rad/rad, log axis) against frequency (rad/s, log
        axis), one curve per damping (keys ``c0``, ``c1``, ...), the dashed
        line ``|q/theta| = 1`` and a dotted line at the antiresonance.
    """
    if not 1 <= len(dampings) <= len(_DAMPING_COLORS):
        raise ValueError(f"dampings (N m s/rad) must hold 1 to {len(_DAMPING_COLORS)} values, "
                         f"got {dampings!r}")
    joints = [Joint(k=k, c=c) for c in dampings]
    wa = joints[0].antiresonance
    w = bode_omega(joints[0], omega)
    curves = [Curve(f"c{i}", f"c = {short(j.c)} N m s/rad", w, load_per_motor(j, w), color)
              for i, (j, color) in enumerate(zip(joints, _DAMPING_COLORS))]
    curves.append(Curve("follows", "load follows the motor: |q/θ| = 1", w, 1.0, "black",
                        dashed=True))
    peaks = [fmt(float(load_per_motor(j, wa)), 2) for j in joints]
    desc = (f"Load angle per motor angle at k = {short(k)} N m/rad: about 1 well below the "
            f"antiresonance ωa = {fmt(wa, 3)} rad/s (dotted), where it rises to "
            f"{', '.join(peaks[:-1])} and {peaks[-1]} for c = "
            f"{', '.join(short(c) for c in dampings[:-1])} and {short(dampings[-1])} N m s/rad; "
            f"above ωa the load falls behind the motor.")
    return chart([Plot(curves, "Frequency ω (rad/s)", "Load per motor motion |q/θ| (rad/rad)",
                       xscale="log", yscale="log", cursor=wa,
                       cursor_label="antiresonance ωa")], desc, height=3.8)


def servo_move_figure(move: ServoMove) -> Chart:
    """Lesson 8: the motor arrives and stands still while the load swings on.

    Parameters
    ----------
    move : ServoMove
        From :func:`servo_move`.

    Returns
    -------
    Chart
        Top: motor coordinate, load angle and the dashed target (rad); bottom:
        the servo's motor torque (N m); against time (s), a dotted line where
        the motor arrives.
    """
    t, T = move.t, move.duration
    after = t >= T
    swing = float(np.max(np.abs(move.q[after] - move.distance))) if after.any() else 0.0
    angles = Plot([Curve("target", "Target", t, move.distance, "reference", dashed=True),
                   Curve("theta", "Motor coordinate θ (encoder)", t, move.theta, "motor"),
                   Curve("q", "Load angle q", t, move.q, "load")],
                  "Time (s)", "Angle (rad)", cursor=T, cursor_label="motor arrives")
    torque = Plot([Curve("torque", "Motor torque u of the servo", t, move.torque, "motor_work")],
                  "Time (s)", "Torque (N m)", cursor=T)
    j = move.joint
    zeta_a = j.c / (2.0 * math.sqrt(j.k * j.Jl))     # the load on the spring, motor held
    ring = (f"at {fmt(j.antiresonance_hz * math.sqrt(1.0 - zeta_a ** 2), 2)} Hz, just below the "
            f"antiresonance {fmt(j.antiresonance_hz, 2)} Hz," if zeta_a < 1.0 else
            "without swinging back,")
    desc = (f"A motor servo moves θ by {short(move.distance)} rad in {short(T)} s and holds it: "
            f"the encoder reads the target from {short(T)} s on, while the load still swings up "
            f"to {fmt(np.degrees(swing), 1)}° about it {ring} and the servo's torque swings "
            f"with it.")
    return chart([angles, torque], desc)


def panel_view(k=8.0, c=0.2, ratio=4.0, *, Jl=0.08) -> View:
    """Lesson 8's panel: the Bode plot of the motor coordinate and the load angle.

    Parameters
    ----------
    k : float, default 8.0
        Stiffness, N m/rad.
    c : float, default 0.2
        Coupling damping, N m s/rad (> 0).
    ratio : float, default 4.0
        Load over motor inertia ``Jl/Jm``, dimensionless; ``Jm = Jl/ratio``.
    Jl : float, default 0.08
        Load inertia, kg m^2 (kept fixed, so the antiresonance moves with k only).

    Returns
    -------
    View
        :func:`flexjoint.lessons.encoder.bode_plots`; readouts of the resonance and the
        antiresonance (rad/s and Hz), their ratio, the damping ratio and how
        far the load moves per motor motion at the antiresonance.
    """
    ratio = positive(ratio, "ratio", "Jl/Jm, dimensionless")
    Jl = positive(Jl, "Jl", "kg m^2")
    joint = Joint(k=k, c=c, Jm=Jl / ratio, Jl=Jl)
    chart_plots = bode_plots(joint)
    wa, wn = joint.antiresonance, joint.natural_frequency
    follow = float(load_per_motor(joint, wa))
    readouts = [
        ("Resonance ωn = √(k/μ) (rad/s)", fmt(wn)),
        ("Resonance fn (Hz)", fmt(joint.natural_frequency_hz)),
        ("Antiresonance ωa = √(k/Jl) (rad/s)", fmt(wa)),
        ("Antiresonance fa (Hz)", fmt(joint.antiresonance_hz)),
        ("ωn/ωa = √(1 + Jl/Jm)", fmt(wn / wa, 4)),
        ("Motor inertia Jm (kg m²)", fmt(joint.Jm)),
        ("Damping ratio ζ", fmt(joint.damping_ratio)),
        ("Load per motor motion |q/θ| at ωa", fmt(follow, 3)),
    ]
    note = (f"Near {fmt(wa, 2)} rad/s a torque barely moves the motor but swings the load "
            f"{fmt(follow, 2)} times as far: a loop closed on the motor encoder cannot see "
            f"or steady the load there.")
    return View(chart_plots, bode_description(joint, chart_plots), readouts, note)


def panel(k=8.0, c=0.2, ratio=4.0) -> LivePanel:
    """Lesson 8: sliders for ``k``, ``c`` and ``Jl/Jm`` over the motor's and the load's Bode plot.

    Parameters
    ----------
    k : float, default 8.0
        Initial stiffness, N m/rad, in [1, 32].
    c : float, default 0.2
        Initial damping, N m s/rad, in [0.01, 1].
    ratio : float, default 4.0
        Initial ``Jl/Jm``, in [0.25, 16].

    Returns
    -------
    LivePanel
        Controls ``k``, ``c`` and ``ratio``; view :func:`panel_view`.
    """
    controls = {"k": slider("k", k, 1.0, 32.0, 0.5, "N m/rad"),
                "c": slider("c", c, 0.01, 1.0, 0.01, "N m s/rad"),
                "ratio": slider("Jl/Jm", ratio, 0.25, 16.0, 0.25)}
    return live_panel(panel_view, controls, plot_height=200,
                      title="What a torque does to the motor and to the load")
