"""Live slider panels for the lessons: sliders, charts drawn in the browser, readouts.

A lesson's panel is one *view function* ``view(**values) -> View``: it takes
the slider values (keyword arguments named like the lesson's symbols) and
returns what to draw (a list of :class:`flexjoint.plots.Plot`), a one-line
description, and the readouts as ``(label with unit, formatted value)``
pairs, all computed by :mod:`flexjoint`. :class:`LivePanel` wires it to
sliders (:func:`slider`, :func:`choice`) in one
:class:`flexjoint.live.LiveView`, the browser-drawn view the lab uses too:

- on a slider move the browser sends the values; the kernel calls the view
  function and sends the readouts, then every curve as float32 bytes in one
  message, which the browser draws with uPlot (no PNG is rendered per move);
- :meth:`LivePanel.set` does the same from code, so tests need no browser;
- displayed, a panel leaves its static figure (PNG with ``alt`` text) beside
  the widget view and, after it, its description and readouts in a block
  the live view hides: GitHub, nbviewer and nbconvert show the starting
  state, JupyterLab and Voila the live panel alone. Strict nbval compares
  the words.

Notebook pattern (one cell)::

    panel = widgets.twist_panel()
    panel

``docs/lab-internals.md`` shows how to build a new panel. Imports anywidget
and matplotlib only when a panel is built; ``import flexjoint`` imports
neither this module nor matplotlib.
"""

from __future__ import annotations

import functools
import html
import math
import re
from dataclasses import replace
from typing import Callable, NamedTuple, Sequence

import numpy as np

from . import plots
from .exact import solve
from .identify import identify_ringdown
from .model import Joint, motor_torque, reflect_rotor_inertia, rotor_angle, static_hold
from .numeric import simulate
from .piecewise import solve_piecewise
from .plots import Chart, Plot
from .presets import preset
from .readouts import fmt, order_bound, status
from .shaping import residual_vibration
from .style import REGIME_LINESTYLES

__all__ = ["View", "LivePanel", "Snapshot", "Table", "table", "slider", "choice",
           "readout_text", "readout_html", "STATIC_NOTE",
           "release_view", "release_panel", "GEAR_ROTOR_INERTIA", "gear_view", "gear_panel",
           "hold_view", "hold_panel", "modal_view", "modal_panel",
           "encoder_view", "encoder_panel", "RINGDOWN_NOISE_SEED", "RINGDOWN_RATE",
           "ringdown_measurement", "ringdown_view", "ringdown_panel", "SHAPER_CHOICES",
           "SHAPING_K_RANGE", "shaping_view", "shaping_panel"]

#: The friendly line shown with a panel's static copy (GitHub, nbviewer, nbconvert).
STATIC_NOTE = ("The sliders move when this notebook runs in Jupyter; without a running "
               "notebook, the figure above and these readouts show the panel's starting state.")


class View(NamedTuple):
    """What a panel shows for one set of slider values.

    Parameters
    ----------
    plots : sequence of flexjoint.plots.Plot
        The chart declaration (same curve keys for every value).
    description : str
        One-line description of the chart.
    readouts : sequence of (str, str)
        ``(label with unit, formatted value)``, e.g.
        ``("Static twist (rad)", "0.062500")``; values formatted with
        :func:`flexjoint.fmt`.
    note : str, default ""
        An optional sentence under the readouts (e.g. the regime).
    """

    plots: Sequence[Plot]
    description: str
    readouts: Sequence[tuple[str, str]]
    note: str = ""


def readout_text(view: View) -> str:
    """The readouts of `view` as an aligned plain-text table (plus the note).

    Parameters
    ----------
    view : View
        Its ``readouts`` and ``note`` are used.

    Returns
    -------
    str
        One line per readout, labels left-aligned and values right-aligned,
        then the note (if any) on a line of its own.
    """
    width = max((len(label) for label, _ in view.readouts), default=0)
    lines = [f"{label:<{width}}  {value:>12}" for label, value in view.readouts]
    if view.note:
        lines.append(view.note)
    return "\n".join(lines)


def readout_html(view: View) -> str:
    """The readouts of `view` as a small HTML table (plus the note).

    Parameters
    ----------
    view : View
        Its ``readouts`` and ``note`` are used (HTML-escaped).

    Returns
    -------
    str
        A ``<table class="fj-readout-table">`` of row headers (labels) and
        value cells, then the note as a ``<p>``.
    """
    rows = "".join(
        f'<tr aria-atomic="true"><th scope="row">{html.escape(label)}</th>'
        f'<td>{html.escape(value)}</td></tr>'
        for label, value in view.readouts)
    note = f'<p class="fj-readout-note">{html.escape(view.note)}</p>' if view.note else ""
    return f'<table class="fj-readout-table">{rows}</table>{note}'


class Snapshot:
    """A panel's state as static output: the chart, then the readouts as text.

    Displays as the chart's PNG + description and a text/plain (and HTML)
    readout table, all deterministic.

    Parameters
    ----------
    chart : flexjoint.plots.Chart
        A fresh chart of the view (not the live panel's own).
    view : View
        The view whose readouts are shown.
    """

    def __init__(self, chart: Chart, view: View):
        self.chart = chart
        self.view = view

    def __repr__(self) -> str:
        return f"{self.chart.description}\n{readout_text(self.view)}"

    def _ipython_display_(self):
        from IPython.display import display

        self.chart._ipython_display_()
        display({"text/plain": readout_text(self.view),
                 "text/html": readout_html(self.view)}, raw=True)


class Table:
    """A small table of numbers as static output: aligned plain text.

    Made by :func:`table`; displays as its text (``text/plain``), which is
    deterministic, so strict nbval compares it.

    Parameters
    ----------
    headers : sequence of str
        Column headings, with units in parentheses.
    rows : sequence of sequence of str
        The formatted cells, one sequence per row.
    """

    def __init__(self, headers: Sequence[str], rows: Sequence[Sequence[str]]):
        self.headers = list(headers)
        self.rows = [list(row) for row in rows]

    def __repr__(self) -> str:
        widths = [max([len(h)] + [len(r[i]) for r in self.rows])
                  for i, h in enumerate(self.headers)]
        left = [all(not _NUMBER.match(r[i]) for r in self.rows if r[i])
                for i in range(len(self.headers))]

        def line(cells):
            return "   ".join(c.ljust(w) if lft else c.rjust(w)
                              for c, w, lft in zip(cells, widths, left)).rstrip()

        return "\n".join([line(self.headers)] + [line(r) for r in self.rows])

    __str__ = __repr__


_NUMBER = re.compile(r"^[-+<=\d.]")
_FIXED = re.compile(r"^\.(\d+)f$")


def _cell(value, spec: str) -> str:
    if isinstance(value, str):
        return value
    value = float(value)
    if math.isnan(value):
        return ""
    if spec == "bound":
        return order_bound(value)
    fixed = _FIXED.match(spec)
    return fmt(value, int(fixed.group(1))) if fixed else format(value, spec)


def table(columns) -> Table:
    """Lay out columns of numbers (a study, a comparison) as an aligned text table.

    Parameters
    ----------
    columns : sequence of (str, sequence, str)
        ``(heading with unit, values, format)`` per column, all columns of
        the same length. `format` is a Python format spec (``".3e"``; a fixed
        ``".Nf"`` goes through :func:`flexjoint.fmt`, so no ``-0.000``),
        ``"bound"`` for an order-of-magnitude bound such as ``< 1e-12``
        (:func:`flexjoint.readouts.order_bound`), or ``""`` for text. A NaN
        is an empty cell (e.g. the first ratio of a study, which has nothing
        to compare with).

    Returns
    -------
    Table

    Raises
    ------
    ValueError
        No columns, or columns of different lengths.
    """
    columns = [(str(head), list(values), spec) for head, values, spec in columns]
    if not columns:
        raise ValueError("columns must hold at least one (heading, values, format) entry")
    lengths = {len(values) for _, values, _ in columns}
    if len(lengths) != 1:
        raise ValueError(f"columns must all have the same length, got lengths "
                         f"{[len(v) for _, v, _ in columns]}")
    rows = [[_cell(values[i], spec) for _, values, spec in columns]
            for i in range(lengths.pop())]
    return Table([head for head, _, _ in columns], rows)


def _decimals(step: float) -> int:
    return len(f"{step:.10f}".rstrip("0").split(".")[1])


def slider(name: str, value: float, min: float, max: float, step: float, unit: str = "",
           *, decimals: int | None = None, box: bool = False):
    """A labelled slider for one parameter of a panel.

    Parameters
    ----------
    name : str
        The symbol shown, e.g. ``"k"``; the label is ``"k (N m/rad)"``.
    value, min, max, step : float
        In the parameter's unit.
    unit : str, default ""
        Unit shown after the name, e.g. ``"N m/rad"``; also read out by a
        screen reader with the value (``aria-valuetext``).
    decimals : int, optional
        Decimals shown (default: from `step`).
    box : bool, default False
        Also show a box to type the value in (a second Tab stop).

    Returns
    -------
    flexjoint.live.Slider

    Raises
    ------
    ValueError
        `value` outside ``[min, max]``.
    """
    from .live import Slider

    if not min <= value <= max:
        raise ValueError(f"{name} ({unit}) slider value must lie in [{min}, {max}], got {value}")
    label = f"{name} ({unit})" if unit else name
    return Slider(name=name, label=label, unit=unit, value=float(value), min=float(min),
                  max=float(max), step=float(step),
                  decimals=_decimals(step) if decimals is None else int(decimals), box=box)


def choice(name: str, value: float, options: Sequence[float], unit: str = "",
           labels: Sequence[str] | None = None):
    """A slider over a few values, each read out as its label (e.g. ``0.005 s``).

    Parameters
    ----------
    name : str
        The symbol shown, e.g. ``"h"``.
    value : float
        Starting value, one of `options`, in `unit`.
    options : sequence of float
        The values offered, in slider order, in `unit`.
    unit : str, default ""
        Their unit.
    labels : sequence of str, optional
        What the slider shows (and a screen reader reads) for each option,
        e.g. ``("none", "ZV", "ZVD")`` for a choice that is not a number;
        default: the values, as ``0.005``.

    Returns
    -------
    flexjoint.live.Slider

    Raises
    ------
    ValueError
        `value` not among `options`, or `labels` not one per option.
    """
    from .live import Slider

    label = f"{name} ({unit})" if unit else name
    values = [float(v) for v in options]
    if value not in values:
        raise ValueError(f"{label} must be one of {tuple(options)}, got {value!r}")
    shown = [f"{v:g}" for v in values] if labels is None else [str(x) for x in labels]
    if len(shown) != len(values):
        raise ValueError(f"{label}: labels must give one label per option, got {len(shown)} "
                         f"labels for {len(values)} options")
    return Slider(name=name, label=label, unit=unit, value=float(value), min=min(values),
                  max=max(values), step=0.0, decimals=0, options=tuple(zip(shown, values)))


#: Height of one stacked plot in a panel, px, by the number of plots.
_PLOT_HEIGHT = {1: 230, 2: 160, 3: 130}


class LivePanel:
    """Sliders, charts drawn in the browser, and readouts: one lesson panel.

    Parameters
    ----------
    view : callable
        ``view(**values) -> View``; called with one keyword per control.
    controls : dict of str to flexjoint.live.Slider
        The sliders by keyword name (from :func:`slider` or :func:`choice`).
    title : str, optional
        Heading shown above the sliders.
    chart_width : int, default 540
        Width of the charts, px.
    plot_height : int, optional
        Height of each stacked plot, px (default: from the number of plots,
        so the panel fits a laptop screen).

    Attributes
    ----------
    controls : dict of str to flexjoint.live.ControlHandle
        Read ``controls["k"].value``; setting it does what a drag does.
    widget : flexjoint.live.LiveView
        The browser view (its ``values``, ``readouts`` and ``frame`` are what
        the student sees).
    current : View
        The view of the current values.

    Notes
    -----
    Each change costs one call of `view` and one message of float32 curves;
    the browser keeps one change in flight, so a burst of key presses ends
    on the final value.
    """

    def __init__(self, view: Callable[..., View], controls: dict, *, title: str = "",
                 chart_width: int = 540, plot_height: int | None = None):
        from .live import ControlHandle, LiveView

        self._view = view
        self._title = title
        self._width = int(chart_width)
        self._height = plot_height
        self.sliders = {key: replace(s, name=key) for key, s in controls.items()}
        values = {key: s.value for key, s in self.sliders.items()}
        self.current = view(**values)
        self.widget = LiveView(spec=self._spec(self.current), values=values,
                               readouts=readout_html(self.current))
        self.widget.add_class("fj-panel")
        self.controls = {key: ControlHandle(self.widget, s) for key, s in self.sliders.items()}
        self.widget.show(self.current.plots, self.current.description)
        self.widget.observe(self._on_values, names="values")
        self.widget.look_ahead(lambda values: (readout_html(self._view(**values)), ""))

    def _spec(self, view: View) -> dict:
        from .live import plot_spec

        n = len(view.plots)
        return {"layout": "panel", "title": self._title,
                "controls": [s.spec() for s in self.sliders.values()],
                "columns": 2 if len(self.sliders) > 1 else 1,
                "plots": [plot_spec(p, f"plot{i}") for i, p in enumerate(view.plots)],
                "chart_width": self._width,
                "plot_height": self._height or _PLOT_HEIGHT.get(n, 120),
                "readouts_label": f"Readouts: {self._title}" if self._title else "Readouts"}

    @property
    def values(self) -> dict:
        """Current control values by keyword name."""
        return dict(self.widget.values)

    def _on_values(self, change=None):
        self.refresh()

    def refresh(self) -> None:
        """Recompute the view for the current values and send readouts, then curves."""
        from .live import CANNOT_COMPUTE

        try:
            view = self._view(**self.values)
        except CANNOT_COMPUTE as err:        # say so, keep the chart
            self.widget.refuse(err)
            return
        self.current = view
        self.widget.readouts = readout_html(view)
        spec = self._spec(view)
        if spec != self.widget.spec:          # e.g. the regime's colour and line style
            self.widget.spec = spec
        self.widget.show(view.plots, view.description)

    def set(self, **values) -> None:
        """Move controls to `values` (by keyword) and update once.

        Each value is checked against its control first, with the error the
        constructor gives (:func:`slider`): a slider never clamps a value
        from code silently.

        Parameters
        ----------
        **values
            New control values by keyword name (e.g. ``k=16.0``), in the
            controls' units.

        Raises
        ------
        ValueError
            A name that is not one of the controls, or a value outside the
            slider's range (or not among its options).
        TypeError
            A value that is not a real number.
        """
        unknown = set(values) - set(self.sliders)
        if unknown:
            raise ValueError(f"unknown control(s) {', '.join(sorted(unknown))}; "
                             f"this panel has {', '.join(self.sliders)}")
        checked = {name: self.sliders[name].check(value) for name, value in values.items()}
        self.widget.values = {**self.widget.values, **checked}

    def readout_values(self) -> dict:
        """The current readouts as ``{label: formatted value}``."""
        return dict(self.current.readouts)

    def figure(self) -> Chart:
        """The current state as a static figure (matplotlib), described."""
        return plots.chart(self.current.plots, self.current.description)

    def snapshot(self) -> "Snapshot":
        """The current state as deterministic static output (chart + readouts)."""
        return Snapshot(self.figure(), self.current)

    def static_view(self):
        """The friendly note, description and readouts, hidden while the panel runs.

        Returns
        -------
        flexjoint.live.StaticView
        """
        from .live import StaticView

        return StaticView(STATIC_NOTE, self.current.description, readout_text(self.current),
                          readout_html(self.current))

    def __repr__(self) -> str:
        names = ", ".join(f"{n} = {v:g}" for n, v in self.values.items())
        return f"LivePanel({names})"

    def _repr_mimebundle_(self, include=None, exclude=None):
        from .live import static_bundle

        return static_bundle(self.widget, self.figure(), self.current.description)

    def _ipython_display_(self):
        from IPython.display import display

        data, metadata = self._repr_mimebundle_()
        display(data, metadata=metadata, raw=True)
        display(self.static_view())


# --- lessons 0-3 ------------------------------------------------------------------
# One view function (values -> View) and one panel builder per lesson.

def release_view(twist: float = 0.1, time: float = 0.1, k: float = 8.0) -> View:
    """Lesson 0: the free release, read at a chosen instant.

    Parameters
    ----------
    twist : float, default 0.1
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``, at rest).
    time : float, default 0.1
        Readout instant, s (the chart's cursor).
    k : float, default 8.0
        Stiffness, N m/rad (no damping, default inertias).

    Returns
    -------
    View
        Twist and angle plots over one second; readouts at `time`.
    """
    r = solve(Joint(k=k), plots.time_grid(), theta0=twist)
    at = r(time)
    return View(
        [plots.twist_plot(r, cursor=time), plots.angle_plot(r, cursor=time)],
        f"Free release from a {fmt(twist, 3)} rad twist; the dotted line marks the readout "
        f"time {fmt(time, 2)} s, where the twist is {fmt(at.twist)} rad.",
        [("Motor coordinate θ (rad)", fmt(at.theta)), ("Load angle q (rad)", fmt(at.q)),
         ("Twist δ (rad)", fmt(at.twist)),
         ("Transmitted torque (N m)", fmt(at.transmitted_torque)),
         ("Stored energy (J)", fmt(at.stored_energy))])


def release_panel() -> LivePanel:
    """Lesson 0's panel: sliders for the initial twist and the readout time."""
    return LivePanel(release_view, {
        "twist": slider("initial twist", 0.1, -0.2, 0.2, 0.01, "rad"),
        "time": slider("readout time", 0.1, 0.0, 1.0, 0.01, "s")},
        title="Free release: move the sliders and watch the readouts follow")


#: Rotor inertia of lesson 1's gear panel, kg m^2 (gives Jm = 0.02 at N = 10).
GEAR_ROTOR_INERTIA = 2.0e-4


def gear_view(N: float = 10.0, *, J_rotor: float = GEAR_ROTOR_INERTIA, u: float = 0.5,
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
    Jm = reflect_rotor_inertia(J_rotor, N)
    joint = Joint(k=k, Jm=Jm)
    ratios = np.linspace(1.0, 40.0, 157)
    top = Plot([
        plots.Curve("inertia", "Jm = N² J_rotor", ratios, ratios ** 2 * J_rotor, "motor"),
        plots.Curve("load_inertia", "Load inertia Jl", ratios, joint.Jl, "load", dashed=True),
        plots.Curve("now", "Chosen N", N, Jm, "black", marker="o")],
        "Gear ratio N (rotor turns per joint turn)", "Inertia (kg m²)")
    r = solve(joint, plots.time_grid(0.5), theta0=twist)
    bottom = plots.angle_plot(r)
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


def gear_panel() -> LivePanel:
    """Lesson 1's panel: a gear-ratio slider."""
    return LivePanel(gear_view, {"N": slider("N", 10.0, 1.0, 40.0, 0.5, "gear ratio")},
                     title="Gear reflection: the rotor behind an ideal gear of ratio N")


def hold_view(load: float = 0.5, k: float = 8.0, *, c: float = 0.2) -> View:
    """Lesson 2: the static hold and the balanced-torques start from zero twist.

    Parameters
    ----------
    load : float, default 0.5
        Signed load torque, N m; the motor applies ``u = load``.
    k : float, default 8.0
        Stiffness, N m/rad.
    c : float, default 0.2
        Coupling damping, N m s/rad.

    Returns
    -------
    View
        Twist of the start from rest at zero twist against its equilibrium
        (top) and the two angles (bottom); readouts of the static hold.
    """
    joint = Joint(k=k, c=c)
    hold = static_hold(joint, load)
    r = solve(joint, plots.time_grid(), u=load, load=load)
    peak = float(r.twist[np.argmax(np.abs(r.twist))])
    ratio = fmt(peak / hold.twist, 3) if hold.twist != 0 else "n/a"
    return View(
        [plots.twist_plot(r), plots.angle_plot(r)],
        f"Balanced torques of {fmt(load, 2)} N m applied to an untwisted joint at k = "
        f"{fmt(k, 1)} N m/rad: the twist overshoots to {fmt(peak, 4)} rad before settling "
        f"at the static twist {fmt(hold.twist, 5)} rad.",
        [("Holding motor torque u (N m)", fmt(hold.u)),
         ("Static twist δ = τl/k (rad)", fmt(hold.twist)),
         ("Static twist (degrees)", fmt(np.degrees(hold.twist), 3)),
         ("Spring energy at the hold (J)", fmt(hold.spring_energy)),
         ("Peak twist from zero twist (rad)", fmt(peak)),
         ("Peak / static twist", ratio),
         ("Twist at 0.1 s from zero twist (rad)", fmt(r(0.1).twist))])


def hold_panel() -> LivePanel:
    """Lesson 2's panel: sliders for the load torque and the stiffness."""
    return LivePanel(hold_view, {
        "load": slider("load τl", 0.5, -1.0, 1.0, 0.05, "N m"),
        "k": slider("k", 8.0, 2.0, 32.0, 0.5, "N m/rad")},
        title="Twist under load: hold it still, or start from zero twist")


def modal_view(k: float = 8.0, u: float = 0.0, load: float = 0.0, *,
               twist: float = 0.1) -> View:
    """Lesson 3: the two coordinates and the two modal coordinates.

    Parameters
    ----------
    k : float, default 8.0
        Stiffness, N m/rad (no damping, default inertias).
    u : float, default 0.0
        Reflected motor torque, N m.
    load : float, default 0.0
        Signed load torque, N m.
    twist : float, default 0.1
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``, at rest).

    Returns
    -------
    View
        Top: theta, q and their mean angle alpha (rad). Bottom: the twist delta
        and its centre delta_eq on their own axis, so a shift of delta_eq shows.
        Readouts of the modal quantities.
    """
    joint = Joint(k=k)
    r = solve(joint, plots.time_grid(), theta0=twist, u=u, load=load)
    half = r(joint.period / 2)
    return View(
        plots.modal_plots(r),
        f"Top: θ and q with their mean angle α, which moves with acceleration "
        f"{fmt(r.common_acceleration, 3)} rad/s²; bottom: the twist δ oscillates at "
        f"{fmt(joint.natural_frequency_hz, 3)} Hz about its centre δ_eq = "
        f"{fmt(r.relative_equilibrium_twist, 4)} rad.",
        [("Reduced inertia μ (kg m²)", fmt(joint.reduced_inertia)),
         ("Natural frequency ωn (rad/s)", fmt(joint.natural_frequency)),
         ("Natural frequency (Hz)", fmt(joint.natural_frequency_hz)),
         ("Period (s)", fmt(joint.period)),
         ("Initial mean angle α (rad)", fmt(r(0.0).mean_angle)),
         ("Relative equilibrium δ_eq (rad)", fmt(r.relative_equilibrium_twist)),
         ("Common acceleration (rad/s²)", fmt(r.common_acceleration)),
         ("θ after half a period (rad)", fmt(half.theta)),
         ("q after half a period (rad)", fmt(half.q))])


def modal_panel() -> LivePanel:
    """Lesson 3's panel: sliders for k, u and the load torque."""
    return LivePanel(modal_view, {
        "k": slider("k", 8.0, 2.0, 32.0, 0.5, "N m/rad"),
        "u": slider("u", 0.0, -1.0, 1.0, 0.05, "N m"),
        "load": slider("load τl", 0.0, -1.0, 1.0, 0.05, "N m")},
        title="Two coordinates, two modes: common motion and twist")


# --- lessons 4-6 (L2) ---
# Panels of lessons 4 (damping), 5 (energy) and 6 (RK4 step). Each view
# function computes everything it shows with flexjoint; the panel only wires
# it to sliders. The ``*_view`` functions are public so tests can call them.


def damping_view(k=8.0, c=0.2, twist=0.1) -> View:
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
    joint = Joint(k=k, c=c)
    t = plots.LESSON_TIMES
    r = solve(joint, t, theta0=twist)
    free = solve(joint.replace(c=0.0), t, theta0=twist)
    reach = 1.05 * abs(twist)
    regime = joint.regime
    chart_plots = [plots.Plot(
        [plots.Curve("twist", f"twist, {regime}", t, r.twist, regime,
                     linestyle=REGIME_LINESTYLES[regime]),
         plots.Curve("undamped", "undamped, same k", t, free.twist, "undamped",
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


def damping_panel(k=8.0, c=0.2) -> LivePanel:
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
        Controls ``k`` and ``c``; view :func:`damping_view`.
    """
    controls = {"k": slider("k", k, 1.0, 32.0, 0.5, "N m/rad"),
                "c": slider("c", c, 0.0, 3.0, 0.01, "N m s/rad")}
    return LivePanel(damping_view, controls, title="Damping regimes of the released twist")


def energy_view(c=0.2, time=0.1, twist=0.1) -> View:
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
    joint = Joint(k=8.0, c=c)
    t = plots.LESSON_TIMES
    r = solve(joint, t, theta0=twist)
    top = 1.05 * float(r.initial_energy)
    chart_plots = [plots.Plot(
        [plots.Curve("kinetic", "kinetic", t, r.kinetic_energy, "kinetic"),
         plots.Curve("spring", "spring", t, r.spring_energy, "spring"),
         plots.Curve("loss", "damper loss", t, r.damper_loss, "loss"),
         plots.Curve("total", "stored + loss", t, r.stored_energy + r.damper_loss, "black",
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
        ("Energy balance residual (J)", f"{float(at.energy_residual):.2e}"),
    ]
    note = ("No damper, no external torque: the stored energy never changes."
            if c == 0.0 else
            f"Stored energy plus damper loss: {fmt(at.stored_energy + at.damper_loss)} J, "
            f"the initial {fmt(at.initial_energy)} J up to the Simpson residual.")
    return View(chart_plots, description, readouts, note)


def energy_panel(c=0.2, time=0.1) -> LivePanel:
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
        Controls ``c`` and ``time``; view :func:`energy_view`.
    """
    controls = {"c": slider("c", c, 0.0, 1.5, 0.01, "N m s/rad"),
                "time": slider("time", time, 0.0, 1.0, 0.01, "s")}
    return LivePanel(energy_view, controls, title="Energy ledger of the free release")


def _decades(values) -> tuple[float, float]:
    """Whole decades around the positive `values` (log-axis limits that never clip them)."""
    positive = np.asarray(values, dtype=float)
    positive = positive[positive > 0]
    if positive.size == 0:
        return (1e-16, 1.0)
    lo = 10.0 ** math.floor(math.log10(positive.min()))
    hi = 10.0 ** math.ceil(math.log10(positive.max()))
    return (lo, hi if hi > lo else 10 * lo)


#: RK4 steps offered by lesson 6's slider, s (whole divisions of 0.1 s and 0.5 s).
RK4_PANEL_STEPS = (0.02, 0.01, 0.005, 0.0025, 0.002, 0.001, 0.0005, 0.00025, 0.0001)


def rk4_step_view(h=0.005, duration=0.5) -> View:
    """Lesson 6's panel: RK4's twist error for one step, against the exact solution.

    The experiment is the free release (k = 8 N m/rad, 0.1 rad, at rest).

    Parameters
    ----------
    h : float, default 0.005
        RK4 step, s; `duration` and 0.1 s must be whole numbers of steps.
    duration : float, default 0.5
        Length of the run, s.

    Returns
    -------
    View
        |RK4 - exact| twist (rad, log scale) against time (s); readouts of the
        RK4 and exact twist at 0.1 s, their difference, the largest error of
        the run and the factor by which halving `h` shrinks it.
    """
    p = preset("free")
    run = simulate(p.joint, duration, h=h, theta0=p.twist)
    half = simulate(p.joint, duration, h=h / 2, theta0=p.twist)
    t = run.t
    exact = p.solve(t)
    error = np.abs(run.twist - exact.twist)
    worst = float(error.max())
    worst_half = float(np.abs(half.twist - p.solve(half.t).twist).max())
    i = int(round(0.1 / h))
    later = t > 0.0
    chart_plots = [plots.Plot(
        [plots.Curve("error", "|RK4 − exact| twist", t[later], error[later], "twist")],
        "Time (s)", "Twist error (rad)", yscale="log", cursor=0.1,
        ylim=_decades(error[later]))]
    description = (f"Twist error of RK4 with h = {h:g} s ({run.t.size - 1} steps) on the free "
                   f"release: the largest over {duration:g} s is {worst:.2e} rad.")
    readouts = [
        ("RK4 twist δ at 0.1 s (rad)", fmt(run.twist[i])),
        ("Exact twist δ at 0.1 s (rad)", fmt(exact.twist[i])),
        ("Error at 0.1 s (rad)", f"{error[i]:.2e}"),
        (f"Largest error over {duration:g} s (rad)", f"{worst:.2e}"),
        ("Error shrinks when h is halved by", f"{worst / worst_half:.1f}x"),
    ]
    return View(chart_plots, description, readouts,
                "Fourth order: halving the step should divide the error by about 16.")


def rk4_step_panel(h=0.005) -> LivePanel:
    """Lesson 6: a slider over RK4 steps showing the error against the exact twist.

    Parameters
    ----------
    h : float, default 0.005
        Initial step, s; one of :data:`RK4_PANEL_STEPS`.

    Returns
    -------
    LivePanel
        Control ``h`` (a :func:`choice` slider read out as ``0.005 s``); view
        :func:`rk4_step_view`.
    """
    if h not in RK4_PANEL_STEPS:
        raise ValueError(f"h (s) must be one of {RK4_PANEL_STEPS}, got {h!r}")
    return LivePanel(rk4_step_view, {"h": choice("h", h, RK4_PANEL_STEPS, "s")},
                     title="RK4 step and its error")


# --- lessons 8-10 ---
# Panels of lessons 8 (what the encoder sees), 9 (identification from a ring-down) and
# 10 (moving without ringing). As above, each view function computes what it shows with
# flexjoint; the panel builders only wire it to sliders.


def encoder_view(k=8.0, c=0.2, ratio=4.0, *, Jl=0.08) -> View:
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
        :func:`flexjoint.plots.bode_plots`; readouts of the resonance and the
        antiresonance (rad/s and Hz), their ratio, the damping ratio and how
        far the load moves per motor motion at the antiresonance.
    """
    joint = Joint(k=k, c=c, Jm=Jl / ratio, Jl=Jl)
    chart_plots = plots.bode_plots(joint)
    wa, wn = joint.antiresonance, joint.natural_frequency
    follow = float(plots.load_per_motor(joint, wa))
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
    return View(chart_plots, plots.bode_description(joint, chart_plots), readouts, note)


def encoder_panel(k=8.0, c=0.2, ratio=4.0) -> LivePanel:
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
        Controls ``k``, ``c`` and ``ratio``; view :func:`encoder_view`.
    """
    controls = {"k": slider("k", k, 1.0, 32.0, 0.5, "N m/rad"),
                "c": slider("c", c, 0.01, 1.0, 0.01, "N m s/rad"),
                "ratio": slider("Jl/Jm", ratio, 0.25, 16.0, 0.25)}
    return LivePanel(encoder_view, controls, plot_height=200,
                     title="What a torque does to the motor and to the load")


#: Seed of lesson 9's encoder noise (the lesson's tap test draws the same numbers).
RINGDOWN_NOISE_SEED = 9
#: Sample rate of lesson 9's encoders, Hz.
RINGDOWN_RATE = 1000


def ringdown_measurement(joint, noise, duration=1.0, *, seed=RINGDOWN_NOISE_SEED):
    """Lesson 9's tap test, measured: sample times and the noisy twist.

    The joint is at rest when a tap gives the load :data:`flexjoint.plots.TAP_SPEED`;
    both encoders sample at :data:`RINGDOWN_RATE` and add Gaussian noise,
    ``noise * numpy.random.default_rng(seed).standard_normal((2, n))`` (first
    row on the motor, second on the load), as the lesson's cell does.

    Parameters
    ----------
    joint : flexjoint.Joint
        The true joint.
    noise : float
        Standard deviation of each encoder's noise, rad (>= 0).
    duration : float, default 1.0
        Length of the record, s.
    seed : int, default :data:`RINGDOWN_NOISE_SEED`
        Seed of the noise generator.

    Returns
    -------
    t : ndarray, shape (n,)
        Sample times, s.
    twist : ndarray, shape (n,)
        Measured motor coordinate minus measured load angle, rad.
    """
    t = np.linspace(0.0, float(duration), int(round(float(duration) * RINGDOWN_RATE)) + 1)
    true = solve(joint, t, q_dot0=plots.TAP_SPEED)
    n = float(noise) * np.random.default_rng(seed).standard_normal((2, t.size))
    return t, (true.theta + n[0]) - (true.q + n[1])


def ringdown_view(noise=0.5, duration=1.0, c=0.2, *, k=8.0) -> View:
    """Lesson 9's panel: identify k and c from a noisy tap test.

    Parameters
    ----------
    noise : float, default 0.5
        Standard deviation of each encoder's noise, mrad.
    duration : float, default 1.0
        Length of the record, s.
    c : float, default 0.2
        True coupling damping, N m s/rad (underdamped at `k`).
    k : float, default 8.0
        True stiffness, N m/rad (course inertias).

    Returns
    -------
    View
        :func:`flexjoint.plots.ringdown_fit_plot` of the measured twist;
        readouts of the fit (k, c, their errors, the log decrement and the
        damped frequency) and of the turning points' estimates alone. When
        :func:`flexjoint.identify_ringdown` refuses the trace, the fit's
        curves are empty, its readouts are dashes and the note says why.
    """
    joint = Joint(k=k, c=c)
    t, twist = ringdown_measurement(joint, 1e-3 * noise, duration)
    try:
        fit = identify_ringdown(t, twist, Jm=joint.Jm, Jl=joint.Jl)
    except ValueError as err:
        fit, reason = None, str(err).removeprefix("twist (rad): ")
    zeta = joint.damping_ratio
    truth = 2.0 * math.pi * zeta / math.sqrt(1.0 - zeta ** 2)
    setting = (f"Tap test at k = {k:g} N m/rad, c = {c:g} N m s/rad, {noise:g} mrad of noise "
               f"on each encoder, {duration:g} s recorded")
    if fit is None:
        blank = fmt(None)
        readouts = [("Turning points used", blank), ("Log decrement δ_log, fit", blank),
                    ("δ_log of the true joint", fmt(truth)),
                    ("Damped frequency fd, fit (Hz)", blank),
                    ("Stiffness k, fit (N m/rad)", blank), ("Error of k (%)", blank),
                    ("Damping c, fit (N m s/rad)", blank), ("Error of c (%)", blank),
                    ("k from the turning points (N m/rad)", blank),
                    ("c from the turning points (N m s/rad)", blank)]
        return View([plots.ringdown_fit_plot(t, twist)],
                    f"{setting}: the fit refuses the trace, so only the measured twist is drawn.",
                    readouts, f"The fit refused the trace: {reason}.")
    k_hand, c_hand = plots.decrement_estimate(fit.log_decrement_initial,
                                              fit.damped_frequency_initial,
                                              joint.reduced_inertia)
    readouts = [
        ("Turning points used", str(fit.n_peaks)),
        ("Log decrement δ_log, fit", fmt(fit.log_decrement, 4)),
        ("δ_log of the true joint", fmt(truth)),
        ("Damped frequency fd, fit (Hz)", fmt(fit.damped_frequency / (2.0 * math.pi), 4)),
        ("Stiffness k, fit (N m/rad)", fmt(fit.k, 4)),
        ("Error of k (%)", fmt(100.0 * (fit.k / k - 1.0), 2)),
        ("Damping c, fit (N m s/rad)", fmt(fit.c, 4)),
        ("Error of c (%)", fmt(100.0 * (fit.c / c - 1.0), 2)),
        ("k from the turning points (N m/rad)", fmt(k_hand, 4)),
        ("c from the turning points (N m s/rad)", fmt(c_hand, 4)),
    ]
    return View([plots.ringdown_fit_plot(t, twist, fit)],
                f"{setting}: the least-squares decay gives k = {fmt(fit.k, 3)} N m/rad and "
                f"c = {fmt(fit.c, 4)} N m s/rad from {fit.n_peaks} turning points and every "
                f"sample.",
                readouts,
                f"The fit misses the true joint by {fmt(100 * abs(fit.k / k - 1), 2)} % in k and "
                f"{fmt(100 * abs(fit.c / c - 1), 2)} % in c.")


def ringdown_panel(noise=0.5, duration=1.0, c=0.2) -> LivePanel:
    """Lesson 9: sliders for the noise, the record length and the true damping.

    Parameters
    ----------
    noise : float, default 0.5
        Initial noise of each encoder, mrad, in [0, 5].
    duration : float, default 1.0
        Initial record length, s, in [0.2, 2].
    c : float, default 0.2
        Initial true damping, N m s/rad, in [0.02, 0.6].

    Returns
    -------
    LivePanel
        Controls ``noise``, ``duration`` and ``c``; view :func:`ringdown_view`.
    """
    controls = {"noise": slider("noise", noise, 0.0, 5.0, 0.1, "mrad"),
                "duration": slider("record length", duration, 0.2, 2.0, 0.05, "s"),
                "c": slider("true c", c, 0.02, 0.6, 0.01, "N m s/rad")}
    return LivePanel(ringdown_view, controls, title="Identify k and c from a noisy tap test")


#: The shaper kinds of lesson 10's panel, in slider order, and what the slider shows.
SHAPER_CHOICES = (("none", "none"), ("zv", "ZV"), ("zvd", "ZVD"))
#: Stiffnesses lesson 10's sliders offer, N m/rad (both the assumed and the true one).
SHAPING_K_RANGE = (2.0, 32.0)


@functools.lru_cache(maxsize=64)
def _sensitivity_curves(k_assumed: float, c: float) -> Plot:
    """The sensitivity plot over every true stiffness the panel offers (cached per design)."""
    lo, hi = SHAPING_K_RANGE
    ratios = np.linspace(lo / k_assumed, hi / k_assumed, 121)
    return plots.sensitivity_plot(Joint(k=k_assumed, c=c), ratios, against="stiffness")


def shaping_view(k_assumed=8.0, k_true=8.0, kind=1.0, *, c=0.2, u=1.0) -> View:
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
        bottom: :func:`flexjoint.plots.sensitivity_plot` of both shapers
        against every true stiffness the panel offers, this setting marked. Readouts of the shaper, the delay and the residual vibration.
    """
    name, label = SHAPER_CHOICES[int(kind)]
    assumed, true = Joint(k=k_assumed, c=c), Joint(k=k_true, c=c)
    segments = plots.shaped_step(assumed, name, u)
    plain_segments = [(0.0, float(u))]
    t = plots.LESSON_TIMES
    shaped = solve_piecewise(true, t, segments)
    plain = solve_piecewise(true, t, plain_segments)
    R, R0 = residual_vibration(true, segments), residual_vibration(true, plain_segments)
    eq = float(shaped.relative_equilibrium_twist[-1])
    color, style = plots.SHAPER_STYLES[name][1:]
    legend = "plain step (no shaper)" if name == "none" else f"{label}-shaped step"
    twist_plot = Plot([
        plots.Curve("plain", "plain step", t, plain.twist, "reddish_purple",
                    linestyle=(0, (1, 1.5))),
        plots.Curve("shaped", legend, t, shaped.twist, color, linestyle=style),
        plots.Curve("equilibrium", "equilibrium twist", t, eq, "reference", dashed=True)],
        "Time (s)", "Twist (rad)")
    torque_plot = Plot([plots.Curve("command", legend, t, shaped.u, color, linestyle=style)],
                       "Time (s)", "Torque u (N m)")
    ratio = k_true / k_assumed
    base = _sensitivity_curves(float(k_assumed), float(c))
    sensitivity = base._replace(curves=[*base.curves, plots.sensitivity_mark(k_true, R / R0)])
    settle = plots.settling_time(t, shaped.twist, eq)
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


def shaping_panel(k_assumed=8.0, k_true=8.0, kind="zv") -> LivePanel:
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
        slider read out as ``none``, ``ZV`` or ``ZVD``); view :func:`shaping_view`.
    """
    names = [n for n, _ in SHAPER_CHOICES]
    if kind not in names:
        raise ValueError(f"kind must be one of {', '.join(map(repr, names))}, got {kind!r}")
    lo, hi = SHAPING_K_RANGE
    controls = {"k_assumed": slider("assumed k", k_assumed, lo, hi, 0.5, "N m/rad"),
                "k_true": slider("true k", k_true, lo, hi, 0.5, "N m/rad"),
                "kind": choice("shaper", float(names.index(kind)), range(len(names)),
                               labels=[label for _, label in SHAPER_CHOICES])}
    return LivePanel(shaping_view, controls, title="Shape a torque step for a stiffness")
