"""The flexible-joint lab: the whole interactive experiment in one widget.

Two layers, so the logic can be tested without a browser:

* :class:`LabState` -- plain Python and numpy. It holds the controls
  (stiffness, damping, initial twist and speeds, torques, replay time),
  solves the experiment exactly on a one-second grid and returns the chart
  series, the readouts at the replay time and the static figure.
* :class:`Lab` -- an ``ipywidgets.VBox`` of sliders, preset buttons, a
  :class:`LabChart` (an anywidget that draws the three charts on a canvas in
  the browser) and HTML readouts, all driven by one :class:`LabState`.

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
from pathlib import Path

import numpy as np

from .energy import cumulative_damper_loss
from .exact import DEFAULT_QUADRATURE_STEP, solve
from .model import Joint
from .presets import DEFAULT_PRESET, PRESETS, RESET_TIME
from .readouts import READOUT_KEYS, fmt, readouts, status
from .style import COLORS

__all__ = ["Control", "CONTROLS", "DURATION", "GRID", "CHART_STRIDE", "Settings", "LabState",
           "readout_html", "lab_chart", "lab_figure", "StaticView",
           "STATIC_CLASS", "LabChart", "Lab"]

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

    def chart_bytes(self) -> bytes:
        """The curves of :meth:`series` at ``GRID[::CHART_STRIDE]``, in :data:`PANELS`
        order, as little-endian float32 bytes."""
        s = self.series()
        order = [key for _, _, _, ser in PANELS for key, *_ in ser]
        return np.concatenate([s[key][::CHART_STRIDE] for key in order]).astype("<f4").tobytes()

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
        flexjoint.plots.Chart
            :func:`lab_chart`; in a notebook it shows the PNG followed by
            :meth:`description`.
        """
        return lab_chart(self)

    def static_view(self) -> "StaticView":
        """The figure's description and :meth:`report` as static output.

        Returns
        -------
        StaticView
            Displays as HTML in an element of class ``fj-static-view``, which
            the lab's CSS hides wherever the live lab is running (Voila,
            JupyterLab with a kernel); on GitHub and nbviewer it shows.
        """
        return StaticView(self.description(), self.report())


#: Class of the static copy's HTML; ``lab.css`` hides it once the live lab runs.
STATIC_CLASS = "fj-static-view"


class StaticView:
    """The lab's description and readouts for reading without a kernel.

    Parameters
    ----------
    description : str
        One sentence on what the lab's static figure shows.
    report : str
        The readouts as plain text (:meth:`LabState.report`).

    Notes
    -----
    Its ``text/plain`` and ``text/html`` are deterministic (strict nbval
    compares both). The HTML sits in a ``<div class="fj-static-view">``:
    ``lab.css``, which the page loads only when a live :class:`LabChart`
    exists, hides it, so a running lab is not followed by a stale copy.
    """

    def __init__(self, description: str, report: str):
        self.description = description
        self.report = report

    def __repr__(self) -> str:
        return f"{self.description}\n{self.report}"

    def _repr_mimebundle_(self, include=None, exclude=None):
        body = (f'<div class="{STATIC_CLASS}"><p><b>Without a kernel</b> the figure above '
                f'stands in for the live lab. {html.escape(self.description)}</p>'
                f'<pre>{html.escape(self.report)}</pre></div>')
        return {"text/plain": repr(self), "text/html": body}


#: Readouts the lab shows: (key, label, unit), labels and units from
#: :data:`flexjoint.readouts.READOUT_KEYS`; the lab's Simpson step is fixed, so
#: the damper-loss label names it.
_READOUT_ROWS = tuple(
    (key, READOUT_KEYS[key][0] + (f" {fmt(DEFAULT_QUADRATURE_STEP, 3)} s"
                                  if key == "damper_loss" else ""), READOUT_KEYS[key][1])
    for key in ("theta", "q", "theta_dot", "q_dot", "twist", "transmitted_torque",
                "spring_torque", "damper_torque", "relative_equilibrium_twist",
                "common_acceleration", "natural_frequency_hz", "damping_ratio",
                "stored_energy", "damper_loss", "energy_residual"))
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
        f'<div class="fj-readout"><span class="fj-label">{html.escape(label)}'
        f'{f" ({html.escape(unit)})" if unit else ""}</span>'
        f'<span class="fj-value" data-key="{key}">{fmt(values[key])}</span></div>'
        for key, label, unit in _READOUT_ROWS)
    rows = "".join(
        f'<tr><th scope="row">{label}</th><td data-key="{key}">{fmt(values[key])}</td></tr>'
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


def lab_chart(state: LabState):
    """The lab's three charts in the course chart style, for saved notebooks.

    Built with :func:`flexjoint.plots.chart`: legends above each axes, the
    course colours, and the replay time as a dotted black line in every legend.

    Parameters
    ----------
    state : LabState

    Returns
    -------
    flexjoint.plots.Chart
        Three stacked plots (twist in rad, angles in rad, energy in J) over
        0-1 s, described by :meth:`LabState.description`.
    """
    from .plots import Curve, Plot, chart

    s = state.series()
    t0 = state.settings.time
    plots = [Plot([Curve(skey, label, GRID, s[skey], colour, dashed=dashed)
                   for skey, label, colour, dashed in series], "Time (s)", ylabel,
                  cursor=t0, cursor_label=f"Replay time {fmt(t0, 2)} s")
             for _key, _title, ylabel, series in PANELS]
    return chart(plots, state.description())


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


# -- widgets -----------------------------------------------------------------------
import anywidget  # noqa: E402  (widget layer: heavy imports only below this line)
import ipywidgets as w  # noqa: E402
import traitlets  # noqa: E402

_HERE = Path(__file__).parent


def _chart_spec() -> dict:
    return {
        "n": int(GRID[::CHART_STRIDE].size), "t_end": DURATION, "xlabel": "Time (s)",
        "cursor_color": COLORS["cursor"],
        "panels": [
            {"key": key, "title": title, "ylabel": ylabel, "description": DESCRIPTIONS[key],
             "series": [{"key": sk, "label": label, "color": COLORS[col], "dashed": dashed}
                        for sk, label, col, dashed in series]}
            for key, title, ylabel, series in PANELS],
    }


class LabChart(anywidget.AnyWidget):
    """The lab's three charts, drawn on canvases in the browser.

    The curves arrive as one float32 buffer (series in :data:`PANELS` order,
    each of ``spec["n"]`` points over ``[0, spec["t_end"]]`` s); each chart
    picks its own vertical scale. Its text repr is stable (no address), so a
    saved notebook passes strict nbval.

    Attributes
    ----------
    spec : dict
        Titles, axis labels, legend entries, colours and descriptions.
    data : bytes
        Little-endian float32 curves, SI units.
    cursor : float
        Replay time, s.
    """

    _esm = (_HERE / "lab.js").read_text(encoding="utf-8")
    _css = (_HERE / "lab.css").read_text(encoding="utf-8")
    spec = traitlets.Dict().tag(sync=True)
    data = traitlets.Bytes(b"").tag(sync=True)
    cursor = traitlets.Float(RESET_TIME).tag(sync=True)

    def __repr__(self):
        return f"LabChart(panels={[p['key'] for p in self.spec.get('panels', [])]})"


class Lab(w.VBox):
    """The interactive flexible-joint lab (sliders, presets, charts, readouts).

    Parameters
    ----------
    settings : Settings, optional
        Starting controls; defaults to the free release at 0.10 s.
    **kwargs
        Passed on to :class:`ipywidgets.VBox` (e.g. ``layout``).

    Attributes
    ----------
    state : LabState
        The model behind the widgets; always matches the sliders.
    sliders : dict of str to ipywidgets.FloatSlider
        One per :data:`CONTROLS` entry, keyed by its name.
    buttons : dict of str to ipywidgets.Button
        The preset buttons keyed by preset name, plus ``reset``.
    chart : LabChart
    readout : ipywidgets.HTML
    regime : ipywidgets.HTML
        The live damping-regime line.

    Examples
    --------
    >>> lab = Lab()
    >>> lab.buttons["damped"].click()
    >>> print(fmt(lab.state.readouts()["twist"]))
    -0.016094
    """

    def __init__(self, settings: Settings | None = None, **kwargs):
        self.state = LabState(settings)
        self._quiet = False
        s = self.state.settings
        self.sliders = {}
        for ctl in CONTROLS:
            slider = w.FloatSlider(
                value=getattr(s, ctl.name), min=ctl.low, max=ctl.high, step=ctl.step,
                description=f"{ctl.label} ({ctl.unit})", readout_format=f".{ctl.decimals}f",
                continuous_update=True, style={"description_width": "17em"},
                layout=w.Layout(width="100%"))
            slider.add_class(f"fj-slider-{ctl.name}")
            slider.observe(self._on_slider, names="value")
            self.sliders[ctl.name] = slider
        self.buttons = {}
        for name, p in PRESETS.items():
            b = w.Button(description=p.title, tooltip=f"Preset: {p.title}",
                         layout=w.Layout(width="auto"))
            b.add_class(f"fj-preset-{name}")
            b.on_click(lambda _b, name=name: self.apply_preset(name))
            self.buttons[name] = b
        reset = w.Button(description="Reset", tooltip="Free release at 0.10 s",
                         layout=w.Layout(width="auto"))
        reset.add_class("fj-reset")
        reset.on_click(lambda _b: self.reset())
        self.buttons["reset"] = reset
        self.chart = LabChart(spec=_chart_spec(), data=self.state.chart_bytes(),
                              cursor=s.time)
        self.readout = w.HTML()
        self.readout.add_class("fj-readout-box")
        self.regime = w.HTML()
        self.regime.add_class("fj-regime")
        self._refresh_text()
        header = w.HTML(
            "<h3>Flexible-joint lab</h3><p>Let a twisted spring go, or switch on constant "
            "torques, then follow the two angles and the torque that the spring and damper "
            "pass to the load. The motor side (0.02 kg m\N{SUPERSCRIPT TWO}, seen through "
            "the gear) and the load (0.08 kg m\N{SUPERSCRIPT TWO}) share one positive sense "
            "and one zero; every run starts with the load at 0 and the motor coordinate at "
            "the initial twist. Any slider but the replay time solves a fresh one-second "
            "run; the replay time moves only the cursor and the readouts.</p>")
        # Row by row: experiment settings on the left, torques and speeds on the right.
        names = ["k", "u", "c", "load", "twist", "theta_dot0", "time", "q_dot0"]
        controls = w.GridBox(
            [self.sliders[n] for n in names],
            layout=w.Layout(grid_template_columns="repeat(2, minmax(28em, 1fr))",
                            grid_gap="2px 16px", width="100%"))
        presets = w.HBox(list(self.buttons.values()), layout=w.Layout(flex_flow="row wrap"))
        self.chart.layout = w.Layout(flex="0 1 600px", min_width="300px")
        self.readout.layout = w.Layout(flex="1 1 22em", min_width="20em")
        body = w.HBox([self.chart, self.readout],
                      layout=w.Layout(flex_flow="row wrap", align_items="flex-start"))
        super().__init__([header, controls, self.regime, presets, body], **kwargs)
        self.add_class("fj-lab")

    def __repr__(self):
        s = self.state.settings
        return (f"Lab(k={s.k:g}, c={s.c:g}, twist={s.twist:g}, u={s.u:g}, load={s.load:g}, "
                f"theta_dot0={s.theta_dot0:g}, q_dot0={s.q_dot0:g}, time={s.time:g})")

    # -- reacting to the controls -----------------------------------------------------
    def _on_slider(self, change):
        if self._quiet:
            return
        name = next(n for n, sl in self.sliders.items() if sl is change["owner"])
        self.state.update(**{name: change["new"]})
        self._push()

    def _push(self):
        """Send the state to the browser: readouts first (small), then the chart
        data and cursor together in one message, then the regime line."""
        self.readout.value = readout_html(self.state)
        with self.chart.hold_sync():
            self.chart.cursor = self.state.settings.time
            data = self.state.chart_bytes()
            if data != self.chart.data:
                self.chart.data = data
        self._refresh_regime()

    def _refresh_text(self):
        self.readout.value = readout_html(self.state)
        self._refresh_regime()

    def _refresh_regime(self):
        regime = self.state.joint.regime
        self.regime.value = (f'<p class="fj-regime-line" data-regime="{regime}" '
                             f'style="border-left:6px solid {COLORS[regime]};padding-left:6px">'
                             f'{html.escape(self.state.regime_text())}</p>')

    def _sync_sliders(self):
        self._quiet = True
        try:
            s = self.state.settings
            for name, slider in self.sliders.items():
                slider.value = getattr(s, name)
        finally:
            self._quiet = False
        self._push()

    def apply_preset(self, name: str) -> None:
        """Load a preset (keeping the replay time) and update every view.

        Parameters
        ----------
        name : str
            A key of :data:`flexjoint.PRESETS` (``free``, ``damped``,
            ``balanced``, ``held``, ``accelerate``).
        """
        self.state.apply_preset(name)
        self._sync_sliders()

    def reset(self) -> None:
        """Restore the free release at 0.10 s and update every view."""
        self.state.reset()
        self._sync_sliders()

    def report(self) -> str:
        """Plain-text readouts of the current state (see :meth:`LabState.report`)."""
        return self.state.report()

    def figure(self):
        """Static figure of the current charts (see :meth:`LabState.figure`)."""
        return self.state.figure()

    def static_view(self) -> StaticView:
        """Description and readouts of the current state (see :meth:`LabState.static_view`)."""
        return self.state.static_view()

    def _repr_mimebundle_(self, include=None, exclude=None):
        """The widget view, plus the static figure as ``image/png`` for pages without a kernel.

        A front end with a widget manager (JupyterLab, Voila) draws the live
        widget; GitHub, nbviewer and ``nbconvert --to html`` show the PNG.
        The ``text/plain`` is :func:`repr`, stable for strict nbval.
        """
        import base64

        bundle = super()._repr_mimebundle_(include=include, exclude=exclude) or {}
        bundle["image/png"] = base64.b64encode(self.state.figure().png()).decode("ascii")
        bundle["text/plain"] = repr(self)
        return bundle
