"""Live slider panels for the lessons: sliders, a chart updated in place, readouts.

A lesson's panel is one *view function* ``view(**values) -> View``: it takes
the slider values (keyword arguments named like the lesson's symbols) and
returns what to draw (a list of :class:`flexjoint.plots.Plot`), a one-line
description, and the readouts as ``(label with unit, formatted value)``
pairs, all computed by :mod:`flexjoint`. :class:`LivePanel` wires it to
ipywidgets 8 sliders:

- on a slider move it calls the view function, changes the chart's line data
  in place (:meth:`flexjoint.plots.Chart.update`), re-renders the same
  figure to PNG into an :class:`ipywidgets.Image`, and rewrites the readouts
  (an :class:`ipywidgets.HTML`) as text;
- :meth:`LivePanel.set` does the same from code, so tests need no browser;
- :meth:`LivePanel.snapshot` is the deterministic static output for a
  separate notebook cell (chart + readout text), which strict nbval compares.

Notebook pattern::

    panel = widgets.twist_panel()
    panel                  # this cell shows only the widget
    panel.snapshot()       # next cell: the default state as figure + text

Imports ipywidgets only when a panel is built; ``import flexjoint`` imports
neither this module nor matplotlib.
"""

from __future__ import annotations

import html
import math
import numbers
import re
from typing import Callable, NamedTuple, Sequence

import numpy as np

from . import plots
from .exact import solve
from .model import Joint, motor_torque, reflect_rotor_inertia, rotor_angle, static_hold
from .numeric import simulate
from .plots import Chart, Plot
from .presets import preset
from .readouts import fmt, order_bound, status

__all__ = ["View", "LivePanel", "Snapshot", "Table", "table", "slider", "readout_text",
           "readout_html",
           "release_view", "release_panel", "GEAR_ROTOR_INERTIA", "gear_view", "gear_panel",
           "hold_view", "hold_panel", "modal_view", "modal_panel"]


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
        A ``<table>`` of label and value cells, then the note as a ``<p>``.
    """
    rows = "".join(
        f"<tr><td style='padding:0 1em 0 0'>{html.escape(label)}</td>"
        f"<td style='text-align:right;font-family:monospace'>{html.escape(value)}</td></tr>"
        for label, value in view.readouts)
    note = f"<p>{html.escape(view.note)}</p>" if view.note else ""
    return f"<table>{rows}</table>{note}"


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


def slider(name: str, value: float, min: float, max: float, step: float, unit: str = "",
           *, decimals: int | None = None):
    """A labelled ipywidgets ``FloatSlider`` for one parameter.

    Parameters
    ----------
    name : str
        The symbol shown, e.g. ``"k"``.
    value, min, max, step : float
        In the parameter's unit.
    unit : str, default ""
        Unit shown after the name, e.g. ``"N m/rad"``.
    decimals : int, optional
        Decimals shown in the slider's readout (default: from `step`).

    Returns
    -------
    ipywidgets.FloatSlider
    """
    import ipywidgets

    if not min <= value <= max:
        raise ValueError(f"{name} ({unit}) slider value must lie in [{min}, {max}], got {value}")
    if decimals is None:
        decimals = len(f"{step:.10f}".rstrip("0").split(".")[1])
    label = f"{name} ({unit})" if unit else name
    return ipywidgets.FloatSlider(
        value=value, min=min, max=max, step=step, description=label,
        readout_format=f".{decimals}f", continuous_update=True,
        style={"description_width": "9em"}, layout={"width": "26em"})


def _check_value(control, value) -> None:
    """Raise the constructor's error if `control` would not take `value` as it is."""
    label = control.description
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{label} slider value must be a real number, got {value!r}")
    options = getattr(control, "options", None)
    if options is not None:
        allowed = [v for _, v in options] if options and isinstance(options[0], tuple) \
            else list(options)
        if value not in allowed:
            raise ValueError(f"{label} slider value must be one of {allowed}, got {value!r}")
    elif not control.min <= value <= control.max:
        raise ValueError(f"{label} slider value must lie in [{control.min}, {control.max}], "
                         f"got {value}")


class LivePanel:
    """Sliders, a chart whose lines update in place, and text readouts.

    Parameters
    ----------
    view : callable
        ``view(**values) -> View``; called with one keyword per control.
    controls : dict of str to ipywidgets.ValueWidget
        The sliders (or other value widgets) by keyword name.
    title : str, optional
        Heading shown above the sliders.

    Attributes
    ----------
    controls : dict
    chart : flexjoint.plots.Chart
        The one figure, updated in place on every change.
    image : ipywidgets.Image
        Shows ``chart.png()``.
    readouts : ipywidgets.HTML
        The readout table, rewritten on every change.
    caption : ipywidgets.HTML
        The chart's current description.
    widget : ipywidgets.VBox
        Everything, for display.
    current : View
        The view of the current values.

    Notes
    -----
    Each change costs one call of `view`, one ``set_data`` per line and one
    PNG render of a fixed-size figure with a fixed layout (no constrained
    layout). A burst of slider events is not queued by the front end, so the
    panel ends at the final value.
    """

    def __init__(self, view: Callable[..., View], controls: dict, *, title: str = ""):
        import ipywidgets

        self._view = view
        self.controls = dict(controls)
        self.current = view(**self.values)
        self.chart = plots.chart(self.current.plots, self.current.description)
        self.image = ipywidgets.Image(value=self.chart.png(fast=True), format="png",
                                      layout={"width": f"{int(plots.WIDTH * plots.DPI)}px"})
        self.caption = ipywidgets.HTML(self._caption_html())
        self.readouts = ipywidgets.HTML(readout_html(self.current))
        head = [ipywidgets.HTML(f"<b>{html.escape(title)}</b>")] if title else []
        self.widget = ipywidgets.VBox(
            head + [ipywidgets.VBox(list(self.controls.values())), self.image,
                    self.caption, self.readouts])
        self._muted = False
        for control in self.controls.values():
            control.observe(self._on_change, names="value")

    @property
    def values(self) -> dict:
        """Current control values by keyword name."""
        return {name: control.value for name, control in self.controls.items()}

    def _caption_html(self) -> str:
        return f"<i>{html.escape(self.chart.description)}</i>"

    def _on_change(self, change=None):
        if not self._muted:
            self.refresh()

    def refresh(self) -> None:
        """Recompute the view for the current values and update chart and text."""
        try:
            view = self._view(**self.values)
        except (ValueError, TypeError) as err:   # out-of-range input: say so, keep the chart
            self.readouts.value = f"<p><b>Cannot compute:</b> {html.escape(str(err))}</p>"
            return
        self.current = view
        self.chart.update(view.plots, view.description)
        self.image.value = self.chart.png(fast=True)
        self.caption.value = self._caption_html()
        self.readouts.value = readout_html(view)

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
        unknown = set(values) - set(self.controls)
        if unknown:
            raise ValueError(f"unknown control(s) {', '.join(sorted(unknown))}; "
                             f"this panel has {', '.join(self.controls)}")
        for name, value in values.items():
            _check_value(self.controls[name], value)
        self._muted = True
        try:
            for name, value in values.items():
                self.controls[name].value = value
        finally:
            self._muted = False
        self.refresh()

    def readout_values(self) -> dict:
        """The current readouts as ``{label: formatted value}``."""
        return dict(self.current.readouts)

    def snapshot(self) -> Snapshot:
        """The current state as deterministic static output (chart + readouts)."""
        return Snapshot(plots.chart(self.current.plots, self.current.description),
                        self.current)

    def __repr__(self) -> str:
        names = ", ".join(f"{n} = {v}" for n, v in self.values.items())
        return f"LivePanel({names})"

    def _repr_mimebundle_(self, include=None, exclude=None):
        bundle = self.widget._repr_mimebundle_(include=include, exclude=exclude) or {}
        bundle["text/plain"] = repr(self)
        return bundle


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
         (f"Rotor torque for u = {fmt(u, 2)} N m (N m)", fmt(tau)),
         (f"Rotor speed at a motor speed of {fmt(theta_dot, 2)} rad/s (rad/s)", fmt(phi_dot)),
         ("Rotor kinetic energy (J)", fmt(0.5 * J_rotor * phi_dot ** 2)),
         ("Joint-side kinetic energy (J)", fmt(0.5 * Jm * theta_dot ** 2)),
         ("Rotor power (W)", fmt(tau * phi_dot)),
         ("Joint-side power (W)", fmt(u * theta_dot)),
         ("Twist natural frequency (Hz)", fmt(joint.natural_frequency_hz))])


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
        Top: theta and q. Bottom: alpha, delta and delta_eq. Readouts of the
        modal quantities.
    """
    joint = Joint(k=k)
    r = solve(joint, plots.time_grid(), theta0=twist, u=u, load=load)
    half = r(joint.period / 2)
    return View(
        plots.modal_plots(r),
        f"θ and q (top) mix two simple motions (bottom): the mean angle α moves with "
        f"acceleration {fmt(r.common_acceleration, 3)} rad/s² and the twist δ oscillates "
        f"at {fmt(joint.natural_frequency_hz, 3)} Hz about {fmt(r.relative_equilibrium_twist, 4)} rad.",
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
        Twist (rad) against time (s) with the undamped release dashed behind
        it; readouts of zeta, the critical damping, the natural frequency and
        the twist at 0.1 s; the note is :func:`flexjoint.status`.
    """
    joint = Joint(k=k, c=c)
    t = plots.LESSON_TIMES
    r = solve(joint, t, theta0=twist)
    free = solve(joint.replace(c=0.0), t, theta0=twist)
    reach = 1.05 * abs(twist)
    chart_plots = [plots.Plot(
        [plots.Curve("twist", "twist", t, r.twist, "twist"),
         plots.Curve("undamped", "undamped, same k", t, free.twist, "reference", dashed=True)],
        "Time (s)", "Twist (rad)", cursor=0.1, ylim=(-reach, reach))]
    at = r(0.1)
    description = (f"Twist released from {twist:g} rad with k = {k:g} N m/rad and "
                   f"c = {c:g} N m s/rad: {joint.regime} (ζ = "
                   f"{fmt(joint.damping_ratio, 3)}), with the undamped swing dashed.")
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
        "Time (s)", "Twist error (rad)", yscale="log", cursor=0.1, ylim=(1e-16, 1e-1))]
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
        Control ``h`` (an ipywidgets ``SelectionSlider``); view :func:`rk4_step_view`.
    """
    import ipywidgets

    if h not in RK4_PANEL_STEPS:
        raise ValueError(f"h (s) must be one of {RK4_PANEL_STEPS}, got {h!r}")
    control = ipywidgets.SelectionSlider(
        options=[(f"{s:g}", s) for s in RK4_PANEL_STEPS], value=h, description="h (s)",
        continuous_update=True, style={"description_width": "9em"}, layout={"width": "26em"})
    return LivePanel(rk4_step_view, {"h": control}, title="RK4 step and its error")
