"""Lesson 07, ``notebooks/07_lab.ipynb``: the whole interactive experiment in one widget.

(About 700 lines, one module on purpose: the lab is one experiment, and its
controls, its state and its widget change together; the state half is what a
test drives without a browser.) Two layers, so the logic can be tested
without a browser:

* :class:`LabState` -- plain Python and numpy. It holds the controls
  (stiffness, damping, initial twist and speeds, torques, replay time),
  solves the experiment exactly on a one-second grid and returns the chart
  series, the readouts at the replay time and the static figure.
* :class:`Lab` -- the sliders, preset buttons, three charts and readouts in
  one :class:`flexjoint.view.live.LiveView` (drawn in the browser with uPlot, the
  view the lessons' panels use too), all driven by one :class:`LabState`.

A parameter change starts a new experiment: the kernel solves 1001 instants
exactly and sends the curves as float32 bytes in one message. Moving the
replay time only recomputes the readouts at that instant. Signs, units and
symbols follow ``docs/conventions.md``.

>>> state = LabState()
>>> print(fmt(state.readouts()["twist"]))
-0.061727
"""

from __future__ import annotations

import html
from dataclasses import dataclass, fields, replace

import numpy as np

from ..core.energy import cumulative_damper_loss
from ..core.exact import DEFAULT_QUADRATURE_STEP, solve
from ..core.model import Joint
from ..core.presets import DEFAULT_PRESET, PRESETS, RESET_TIME
from ..core.readouts import READOUT_KEYS, fmt, readouts, status
from ..view.style import COLORS

__all__ = ["Control", "CONTROLS", "DURATION", "GRID", "CHART_STRIDE", "Settings", "LabState",
           "readout_html", "status_html", "lab_chart", "lab_figure", "STATIC_NOTE", "INTRO", "Lab"]

#: Length of every lab experiment, s.
DURATION = 1.0
#: The instants at which the experiment is solved, s: shape (1001,).
GRID = np.linspace(0.0, DURATION, 1001)
#: Every CHART_STRIDE-th instant of GRID is sent to the browser (2 ms apart:
#: still ~70 points per period at k = 32, and fewer bytes per message).
CHART_STRIDE = 2


@dataclass(frozen=True)
class Control:
    """One slider of the lab.

    Attributes
    ----------
    name : str
        Field of :class:`Settings` it sets.
    label : str
        Text beside the slider, with the unit.
    unit : str
        SI unit of the value.
    low, high, step : float
        Range and step of the slider, in `unit`.
    decimals : int
        Decimals shown beside the slider.
    """

    name: str
    label: str
    unit: str
    low: float
    high: float
    step: float
    decimals: int


#: The lab's sliders, in display order. Damping reaches 1.5 N m s/rad so it
#: crosses critical damping (0.7155 at k = 8, 1.0119 at k = 16).
CONTROLS: tuple[Control, ...] = (
    Control("k", "Stiffness k", "N m/rad", 1.0, 32.0, 0.5, 1),
    Control("c", "Coupling damping c", "N m s/rad", 0.0, 1.5, 0.01, 2),
    Control("twist", "Initial twist", "rad", -0.2, 0.2, 0.0025, 4),
    Control("u", "Reflected motor torque u", "N m", -1.0, 1.0, 0.05, 2),
    Control("load", "Signed load torque \N{GREEK SMALL LETTER TAU}l", "N m", -1.0, 1.0, 0.05, 2),
    Control("theta_dot0", "Initial motor speed", "rad/s", -5.0, 5.0, 0.1, 1),
    Control("q_dot0", "Initial load speed", "rad/s", -5.0, 5.0, 0.1, 1),
    Control("time", "Replay time", "s", 0.0, DURATION, 0.01, 2),
)
_CONTROL = {ctl.name: ctl for ctl in CONTROLS}


@dataclass(frozen=True)
class Settings:
    """Everything the lab's controls set.

    The load starts at angle 0 and the motor coordinate at ``twist``
    (``theta0 = twist``, ``q0 = 0``); the inertias are the course defaults
    ``Jm = 0.02`` and ``Jl = 0.08`` kg m^2.

    Attributes
    ----------
    k : float
        Stiffness, N m/rad.
    c : float
        Coupling damping, N m s/rad.
    twist : float
        Initial twist, rad.
    u : float
        Reflected motor torque, N m.
    load : float
        Signed load torque, N m (applies ``-load`` to the load).
    theta_dot0, q_dot0 : float
        Initial motor and load speeds, rad/s.
    time : float
        Replay time at which the readouts are taken, s (0 to 1).
    """

    k: float = DEFAULT_PRESET.k
    c: float = DEFAULT_PRESET.c
    twist: float = DEFAULT_PRESET.twist
    u: float = DEFAULT_PRESET.u
    load: float = DEFAULT_PRESET.load
    theta_dot0: float = 0.0
    q_dot0: float = 0.0
    time: float = RESET_TIME

    def __post_init__(self):
        for f in fields(self):
            ctl = _CONTROL[f.name]
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating,
                                                                 np.integer)):
                raise TypeError(f"{f.name} ({ctl.unit}) must be a real number, "
                                f"got {value!r}")
            if not ctl.low <= float(value) <= ctl.high:
                raise ValueError(f"{f.name} ({ctl.unit}) must lie in the lab's range "
                                 f"[{ctl.low}, {ctl.high}], got {value!r}")
            object.__setattr__(self, f.name, float(value))

    @property
    def experiment(self) -> tuple:
        """The settings that define the experiment (all but the replay time)."""
        return (self.k, self.c, self.twist, self.u, self.load, self.theta_dot0, self.q_dot0)


#: The charts: (key, title, vertical label, series); each series is
#: (key, legend label, colour name in style.COLORS, dashed).
PANELS = (
    ("twist", "Spring twist", "Twist (rad)", (
        ("twist", "Spring twist \N{GREEK SMALL LETTER DELTA} = \N{GREEK SMALL LETTER THETA} "
         "\N{MINUS SIGN} q", "twist", False),
        ("twist_eq", "Relative-equilibrium twist", "reference", True),
    )),
    ("angles", "Motor and load angles", "Angle (rad)", (
        ("theta", "Motor coordinate \N{GREEK SMALL LETTER THETA} (joint side)", "motor", False),
        ("q", "Load angle q", "load", False),
    )),
    ("energy", "Stored energy and the work done", "Energy (J)", (
        ("stored", "Stored energy", "stored", False),
        ("loss", "Cumulative damper loss", "loss", False),
        ("motor_work", "Motor input work", "motor_work", False),
        ("load_work", "Signed load work", "load_work", True),
    )),
)

#: One-line text description of each chart; ``{t}`` is the replay time.
DESCRIPTIONS = {
    "twist": "Green: the spring twist, motor coordinate less load angle, over one second. "
             "Dashed vermillion: the twist at which the spring would balance the constant "
             "torques, even while the joint as a whole keeps accelerating. The black line "
             "is the replay time, {t} s.",
    "angles": "Blue: the motor angle as seen through the gear. Orange: the load angle. "
              "Both share one positive sense and one zero and are never wrapped, so they "
              "may drift apart. The black line is the replay time, {t} s.",
    "energy": "Blue: energy held in the joint (kinetic plus spring). Vermillion: energy the "
              "damper has taken so far. Purple: work of the motor torque; dashed orange: "
              "signed load work. Motor work less load work is always the stored-energy gain "
              "plus the loss. The black line is the replay time, {t} s.",
}


class LabState:
    """The lab's model: settings, the solved experiment, charts and readouts.

    Parameters
    ----------
    settings : Settings, optional
        Starting controls; defaults to the free release at 0.10 s.

    Attributes
    ----------
    settings : Settings
        Current controls.
    response : Response
        Exact response on :data:`GRID` for the current experiment.

    Examples
    --------
    >>> s = LabState()
    >>> s.apply_preset("damped")
    >>> print(fmt(s.readouts()["twist"]), fmt(s.readouts()["transmitted_torque"]))
    -0.016094 -0.337821
    """

    def __init__(self, settings: Settings | None = None):
        self.settings = Settings() if settings is None else settings
        self._solved_for = None
        self._solve()

    # -- changing the controls ---------------------------------------------------
    def update(self, **changes) -> bool:
        """Change some controls.

        Parameters
        ----------
        **changes : float
            Fields of :class:`Settings` (k in N m/rad, c in N m s/rad, twist
            in rad, u and load in N m, theta_dot0 and q_dot0 in rad/s, time
            in s).

        Returns
        -------
        bool
            True when the experiment changed (a new solve was made), False
            when only the replay time moved.

        Raises
        ------
        ValueError, TypeError
            An unknown control, or a value outside the lab's range; the
            message names the control and its unit.
        """
        unknown = set(changes) - {f.name for f in fields(Settings)}
        if unknown:
            raise ValueError(f"unknown lab control(s) {sorted(unknown)}; known: "
                             f"{', '.join(f.name for f in fields(Settings))}")
        self.settings = replace(self.settings, **changes)
        return self._solve()

    def apply_preset(self, name: str) -> None:
        """Load a preset of :data:`flexjoint.PRESETS`; the replay time is kept.

        Parameters
        ----------
        name : str
            ``free``, ``damped``, ``balanced``, ``held`` or ``accelerate``.
        """
        p = PRESETS.get(name)
        if p is None:
            raise ValueError(f"preset must be one of {', '.join(PRESETS)}; got {name!r}")
        self.settings = Settings(k=p.k, c=p.c, twist=p.twist, u=p.u, load=p.load,
                                 theta_dot0=0.0, q_dot0=0.0, time=self.settings.time)
        self._solve()

    def reset(self) -> None:
        """Restore the free release read at 0.10 s."""
        self.settings = Settings()
        self._solve()

    def _solve(self) -> bool:
        s = self.settings
        if self._solved_for == s.experiment:
            return False
        self.joint = Joint(k=s.k, c=s.c)
        self.response = solve(self.joint, GRID, theta0=s.twist, theta_dot0=s.theta_dot0,
                              q_dot0=s.q_dot0, u=s.u, load=s.load)
        self._series = None
        self._solved_for = s.experiment
        return True

    # -- what the lab shows --------------------------------------------------------
    @property
    def preset_name(self) -> str | None:
        """Name of the preset the experiment equals, or None."""
        s = self.settings
        for name, p in PRESETS.items():
            if (p.k, p.c, p.twist, p.u, p.load, 0.0, 0.0) == s.experiment:
                return name
        return None

    def series(self) -> dict:
        """Chart curves on :data:`GRID`, each an ndarray of shape (1001,).

        Returns
        -------
        dict
            ``twist``, ``twist_eq`` (rad), ``theta``, ``q`` (rad), ``stored``,
            ``loss`` (cumulative damper loss), ``motor_work``, ``load_work`` (J).
        """
        if self._series is None:
            r = self.response
            self._series = {
                "twist": r.twist,
                "twist_eq": np.full(GRID.shape, r.relative_equilibrium_twist),
                "theta": r.theta,
                "q": r.q,
                "stored": r.stored_energy,
                "loss": cumulative_damper_loss(r),
                "motor_work": r.motor_work,
                "load_work": r.load_work,
            }
        return self._series

    def plots(self, stride: int = 1) -> list:
        """The three charts' curves as :class:`flexjoint.view.chart.Plot` declarations.

        Parameters
        ----------
        stride : int, default 1
            Take every `stride`-th instant of :data:`GRID` (the live lab sends
            every :data:`CHART_STRIDE`-th).

        Returns
        -------
        list of flexjoint.view.chart.Plot
            Twist (rad), angles (rad) and energy (J) against time (s), in
            :data:`PANELS` order, each with the replay-time cursor.
        """
        from ..view.chart import Curve, Plot

        s = self.series()
        t = GRID[::stride]
        t0 = self.settings.time
        return [Plot([Curve(skey, label, t, s[skey][::stride], colour, dashed=dashed)
                      for skey, label, colour, dashed in series], "Time (s)", ylabel,
                     cursor=t0, cursor_label=f"Replay time {fmt(t0, 2)} s")
                for _key, _title, ylabel, series in PANELS]

    def at_cursor(self):
        """The experiment evaluated at the replay time (a scalar-time Response)."""
        return self.response(self.settings.time)

    def readouts(self) -> dict:
        """:func:`flexjoint.readouts` at the replay time (SI units)."""
        return readouts(self.at_cursor())

    def status(self) -> str:
        """The plain-language sentence on the regime and the mean angle."""
        return status(self.response)

    def regime_text(self) -> str:
        """One line naming the damping regime, the ratio and critical damping."""
        j = self.joint
        return (f"Regime: {j.regime} (damping ratio {fmt(j.damping_ratio, 3)}; critical "
                f"damping at this stiffness {fmt(j.critical_damping, 4)} N m s/rad)")

    def report(self) -> str:
        """Every readout at the replay time as plain text (what the lab shows)."""
        values = self.readouts()
        lines = [f"Readouts at {fmt(self.settings.time, 2)} s"]
        for key, label, unit in _READOUT_ROWS:
            lines.append(f"  {label + (f' ({unit})' if unit else ''):<40} {fmt(values[key]):>12}")
        lines.append(f"Energy and work at {fmt(self.settings.time, 2)} s (J)")
        for key, label in _ENERGY_ROWS:
            lines.append(f"  {label:<40} {fmt(values[key]):>12}")
        lines.append(self.regime_text())
        lines.append(values["status"])
        return "\n".join(lines)

    def description(self) -> str:
        """One sentence saying what the static charts of this state show."""
        s = self.settings
        text = (f"Twist (with its dashed relative equilibrium), motor and load angles, and "
                f"stored energy, damper loss and work over one second for k = {s.k:g} N m/rad, "
                f"c = {s.c:g} N m s/rad, initial twist {s.twist:g} rad, u = {s.u:g} N m and "
                f"load torque {s.load:g} N m; the dotted black line marks the replay time "
                f"{fmt(s.time, 2)} s.")
        # Energy curves that stay at 0 J hide under each other: name them.
        series = self.series()
        energy = [(label, np.max(np.abs(series[key]))) for key, label, _, _ in PANELS[2][3]]
        zero = [label.lower() for label, peak in energy if peak == 0.0]
        if len(zero) > 1:
            text += (f" The {', '.join(zero[:-1])} and {zero[-1]} are zero throughout and "
                     f"overlap along 0 J.")
        return text

    def figure(self):
        """The three charts as a static figure with its description.

        Returns
        -------
        flexjoint.view.chart.Chart
            :func:`lab_chart`; in a notebook it shows the PNG followed by
            :meth:`description`.
        """
        return lab_chart(self)

    def static_view(self):
        """The figure's description and :meth:`report` as static output.

        Returns
        -------
        flexjoint.view.live.StaticView
            Displays as HTML in an element of class ``fj-static-view``, which
            the live view's CSS hides wherever the live lab is running (Voila,
            JupyterLab with a kernel); on GitHub and nbviewer it shows. It
            names the lab's builder (``flexjoint.lessons.lab:Lab``) and its
            slider values, so the static site (:mod:`flexjoint.site`) mounts
            the live lab in its place.
        """
        from ..view.live import StaticView

        values = {name: getattr(self.settings, name) for name in _LAYOUT}
        return StaticView(STATIC_NOTE, self.description(), self.report(),
                          source=f"{__name__}:Lab", values=values)


#: The friendly line shown with the lab's static copy (GitHub, nbviewer, nbconvert).
STATIC_NOTE = ("The lab's controls work when this notebook runs in Jupyter or as a Voila "
               "page; without a running notebook, the figure above and these readouts show "
               "its starting state.")


#: Readouts the lab shows: (key, label, unit), labels and units from
#: :data:`flexjoint.core.readouts.READOUT_KEYS`; the lab's Simpson step is fixed, so
#: the damper-loss label names it.
_READOUT_ROWS = tuple(
    (key, READOUT_KEYS[key][0] + (f" {fmt(DEFAULT_QUADRATURE_STEP, 3)} s"
                                  if key == "damper_loss" else ""), READOUT_KEYS[key][1])
    for key in ("theta", "q", "theta_dot", "q_dot", "twist", "transmitted_torque",
                "spring_torque", "damper_torque", "relative_equilibrium_twist",
                "common_acceleration", "natural_frequency_hz", "damped_frequency_hz",
                "damping_ratio", "stored_energy", "damper_loss", "energy_residual"))
#: The energy table (J).
_ENERGY_ROWS = tuple((key, READOUT_KEYS[key][0]) for key in (
    "kinetic_energy", "spring_energy", "initial_energy", "motor_work", "load_work"))


def readout_html(state: LabState) -> str:
    """The readouts, energy table and status sentence as an HTML fragment.

    Every value sits in an element with ``data-key`` set to its
    :func:`flexjoint.readouts` key, so a test can read what a student sees.

    Parameters
    ----------
    state : LabState

    Returns
    -------
    str
    """
    values = state.readouts()
    t = fmt(state.settings.time, 2)
    cells = "".join(
        f'<div class="fj-readout" aria-atomic="true"><span class="fj-label">{html.escape(label)}'
        f'{f" ({html.escape(unit)})" if unit else ""}</span>'
        f'<span class="fj-value" data-key="{key}">{fmt(values[key])}</span></div>'
        for key, label, unit in _READOUT_ROWS)
    rows = "".join(
        f'<tr aria-atomic="true"><th scope="row">{label}</th><td data-key="{key}">'
        f'{fmt(values[key])}</td></tr>'
        for key, label in _ENERGY_ROWS)
    regime = state.joint.regime
    return (
        f'<div class="fj-readouts" data-time="{t}">'
        f'<h4>Readouts at {t} s</h4><div class="fj-grid">{cells}</div>'
        f'<p class="fj-status" data-key="status" data-regime="{regime}">'
        f'{html.escape(values["status"])}</p>'
        f'<h4>Energy and work at {t} s (J)</h4><table class="fj-energy">{rows}</table>'
        '<p class="fj-note">The ledger closes: the motor\'s work, less the signed load work, '
        'is what the joint gained in stored energy plus what the damper took. A negative '
        'signed load work is energy handed in by the load. The loss is summed on its own by '
        'Simpson\'s rule on 0.002 s intervals, so the residual measures that rule and '
        'rounding, nothing else.</p></div>')


def status_html(state: LabState) -> str:
    """The regime line above the lab's buttons, as HTML (marked by the regime's colour).

    Parameters
    ----------
    state : LabState

    Returns
    -------
    str
    """
    regime = state.joint.regime
    return (f'<p class="fj-regime-line" data-regime="{regime}" '
            f'style="border-left:6px solid {COLORS[regime]};padding-left:6px">'
            f'{html.escape(state.regime_text())}</p>')


def panel_view(**values):
    """What the lab shows for these control values: the twin of ``lab.js``'s ``panelView``.

    Parameters
    ----------
    **values : float
        Fields of :class:`Settings` (k in N m/rad, c in N m s/rad, twist in rad,
        u and load in N m, theta_dot0 and q_dot0 in rad/s, time in s); the
        others keep their defaults.

    Returns
    -------
    flexjoint.view.panel.View
        The three charts at every :data:`CHART_STRIDE`-th instant, the
        description, and the lab's own readouts HTML (:func:`readout_html`) and
        regime line (:func:`status_html`).

    Raises
    ------
    ValueError, TypeError
        A value outside the lab's range (the message names the control and its unit).
    """
    from ..view.panel import View

    state = LabState()
    state.update(**values)
    return View(state.plots(CHART_STRIDE), state.description(), [],
                readouts_html=readout_html(state), status_html=status_html(state))


def lab_chart(state: LabState):
    """The lab's three charts in the course chart style, for saved notebooks.

    Built with :func:`flexjoint.view.chart.chart`: legends above each axes, the
    course colours, and the replay time as a dotted black line in every legend.

    Parameters
    ----------
    state : LabState

    Returns
    -------
    flexjoint.view.chart.Chart
        Three stacked plots (twist in rad, angles in rad, energy in J) over
        0-1 s, described by :meth:`LabState.description`.
    """
    from ..view.chart import chart

    return chart(state.plots(), state.description())


def lab_figure(state: LabState):
    """The figure of :func:`lab_chart` (matplotlib, Agg, no pyplot).

    Parameters
    ----------
    state : LabState

    Returns
    -------
    matplotlib.figure.Figure
        Three stacked axes (twist, angles, energy) over 0-1 s with the
        dotted replay-time line, legends above the axes and labelled axes.
    """
    return lab_chart(state).figure


# -- the live lab ------------------------------------------------------------------

#: The lab's heading and introduction (the Voila page's first words: no cells or kernels).
INTRO = (
    "<p>Let a twisted spring go, or switch on constant torques, then follow the two angles "
    "and the torque that the spring and damper pass to the load. The motor side "
    "(0.02 kg m\N{SUPERSCRIPT TWO}, seen through the gear) and the load "
    "(0.08 kg m\N{SUPERSCRIPT TWO}) share one positive sense and one zero; every run starts "
    "with the load at 0 and the motor coordinate at the initial twist. Any slider but the "
    "replay time solves a fresh one-second run; the replay time moves only the cursor and "
    "the readouts. Move a slider with the mouse or, once it has focus, with the arrow keys; "
    "hover over a chart to read its curves at one instant.</p>")
#: Slider order on the page, row by row: experiment on the left, torques and speeds right.
_LAYOUT = ("k", "u", "c", "load", "twist", "theta_dot0", "time", "q_dot0")


def _slider(ctl: Control):
    from ..view.live import Slider

    return Slider(name=ctl.name, label=f"{ctl.label} ({ctl.unit})", unit=ctl.unit,
                  value=0.0, min=ctl.low, max=ctl.high, step=ctl.step, decimals=ctl.decimals)


def _preset_values(name: str) -> dict:
    """The slider values a preset button sets (it keeps the replay time)."""
    p = PRESETS[name]
    return {"k": p.k, "c": p.c, "twist": p.twist, "u": p.u, "load": p.load, "theta_dot0": 0.0,
            "q_dot0": 0.0}


def _lab_spec() -> dict:
    from ..view.live import plot_spec

    plots = LabState().plots(CHART_STRIDE)
    return {
        "layout": "lab", "title": "Flexible-joint lab", "intro": INTRO, "columns": 2,
        "controls": [_slider(_CONTROL[name]).spec() for name in _LAYOUT],
        "view": "lab",
        "buttons": [{"name": name, "label": p.title, "title": f"Preset: {p.title}",
                     "values": _preset_values(name)} for name, p in PRESETS.items()]
                   + [{"name": "reset", "label": "Reset", "title": "Free release at 0.10 s",
                       "values": {name: getattr(Settings(), name) for name in _LAYOUT}}],
        "buttons_label": "Preset experiments",
        "plots": [plot_spec(plot, key, title=title, description=DESCRIPTIONS[key],
                            cursor_label="Replay time")
                  for plot, (key, title, _ylabel, _series) in zip(plots, PANELS)],
        "chart_width": 600, "plot_height": 150, "cursor_color": COLORS["cursor"],
        "readouts_label": "Lab readouts",
    }


class Lab:
    """The interactive flexible-joint lab (sliders, presets, charts, readouts).

    One :class:`flexjoint.view.live.LiveView`, the browser-drawn view the lessons'
    panels use too, driven by one :class:`LabState`.

    Parameters
    ----------
    settings : Settings, optional
        Starting controls; defaults to the free release at 0.10 s.

    Attributes
    ----------
    state : LabState
        The model behind the view; always matches the sliders.
    widget : flexjoint.view.live.LiveView
        What the browser shows (``values``, ``readouts``, ``status``, ``frame``).
    sliders : dict of str to flexjoint.view.live.ControlHandle
        One per :data:`CONTROLS` entry, keyed by its name; setting
        ``.value`` does what a drag does.
    buttons : dict of str to flexjoint.view.live.ButtonHandle
        The preset buttons keyed by preset name, plus ``reset``.

    Examples
    --------
    >>> lab = Lab()
    >>> lab.buttons["damped"].click()
    >>> print(fmt(lab.state.readouts()["twist"]))
    -0.016094
    """

    def __init__(self, settings: Settings | None = None):
        from ..view.live import ButtonHandle, ControlHandle
        from .browser import CourseView

        self.state = LabState(settings)
        self.widget = CourseView(spec=_lab_spec(), values=self._values())
        self.widget.add_class("fj-lab")
        self.sliders = {ctl.name: ControlHandle(self.widget, _slider(ctl)) for ctl in CONTROLS}
        self.buttons = {name: ButtonHandle(self.widget, name) for name in (*PRESETS, "reset")}
        self.widget.observe(self._on_values, names="values")

    def _values(self) -> dict:
        s = self.state.settings
        return {name: getattr(s, name) for name in _LAYOUT}

    def __repr__(self):
        s = self.state.settings
        return (f"Lab(k={s.k:g}, c={s.c:g}, twist={s.twist:g}, u={s.u:g}, load={s.load:g}, "
                f"theta_dot0={s.theta_dot0:g}, q_dot0={s.q_dot0:g}, time={s.time:g})")

    # -- following the controls ------------------------------------------------------------
    def _on_values(self, change):
        """The browser (or code) moved the controls: the state follows.

        The browser has already drawn them (``lab.js``); values the lab refuses,
        which only a tampered page sends, leave the state as it was.
        """
        from ..view.live import CANNOT_COMPUTE

        try:
            self.state.update(**change["new"])
        except CANNOT_COMPUTE:
            pass

    def apply_preset(self, name: str) -> None:
        """Load a preset (keeping the replay time), as its button does.

        Parameters
        ----------
        name : str
            A key of :data:`flexjoint.PRESETS` (``free``, ``damped``,
            ``balanced``, ``held``, ``accelerate``).
        """
        if name not in PRESETS:
            raise ValueError(f"preset must be one of {', '.join(PRESETS)}; got {name!r}")
        self.buttons[name].click()

    def reset(self) -> None:
        """Restore the free release at 0.10 s, as the Reset button does."""
        self.buttons["reset"].click()

    def report(self) -> str:
        """Plain-text readouts of the current state (see :meth:`LabState.report`)."""
        return self.state.report()

    def figure(self):
        """Static figure of the current charts (see :meth:`LabState.figure`)."""
        return self.state.figure()

    def static_view(self):
        """Description and readouts of the current state (see :meth:`LabState.static_view`)."""
        return self.state.static_view()

    def _repr_mimebundle_(self, include=None, exclude=None):
        """The widget view, plus the static figure as ``image/png`` for pages without a kernel.

        A front end with a widget manager (JupyterLab, Voila) draws the live
        lab; GitHub, nbviewer and ``nbconvert --to html`` show the PNG (with
        its description as ``alt`` text). The ``text/plain`` is :func:`repr`,
        stable for strict nbval.
        """
        from ..view.live import static_bundle

        return static_bundle(self.widget, self.state.figure(), repr(self))

    def _ipython_display_(self):
        from IPython.display import display

        data, metadata = self._repr_mimebundle_()
        display(data, metadata=metadata, raw=True)
        display(self.static_view())
