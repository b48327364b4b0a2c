"""Live slider panels: sliders, charts drawn in the browser, readouts.

A panel is one *view function* ``view(**values) -> View``: it takes the
slider values (keyword arguments named like the lesson's symbols) and
returns what to draw (a list of :class:`flexjoint.view.chart.Plot`), a
one-line description, and the readouts as ``(label with unit, formatted
value)`` pairs, all computed by the core. :class:`LivePanel` wires it to
sliders (:func:`slider`, :func:`choice`) in one
:class:`flexjoint.view.live.LiveView`, the browser-drawn view the lab uses too:

- on a slider move the browser sends the values; the kernel calls the view
  function and sends the readouts, then every curve as float32 bytes in one
  message, which the browser draws with uPlot (no PNG is rendered per move);
- :meth:`LivePanel.set` does the same from code, so tests need no browser;
- displayed, a panel leaves its static figure (PNG with ``alt`` text) beside
  the widget view and, after it, its description and readouts in a block
  the live view hides: GitHub, nbviewer and nbconvert show the starting
  state, JupyterLab and Voila the live panel alone. Strict nbval compares
  the words.

Each lesson's panel and view function live in its module of
:mod:`flexjoint.lessons` (``panel()`` and ``panel_view(**values)``); in a
notebook, one cell::

    panel = modal.panel()
    panel

``docs/lab-internals.md`` shows how to build a new panel. Imports anywidget
and matplotlib only when a panel is built; ``import flexjoint`` imports
neither this module nor matplotlib.
"""

from __future__ import annotations

import html
import math
import re
from dataclasses import replace
from typing import Callable, NamedTuple, Sequence

from ..core.readouts import fmt, order_bound
from .chart import Chart, Plot, chart

__all__ = ["STATIC_NOTE", "View", "readout_text", "readout_html", "Snapshot", "Table", "table",
           "slider", "choice", "LivePanel"]

#: The friendly line shown with a panel's static copy (GitHub, nbviewer, nbconvert).
STATIC_NOTE = ("The sliders move when this notebook runs in Jupyter; without a running "
               "notebook, the figure above and these readouts show the panel's starting state.")


class View(NamedTuple):
    """What a panel shows for one set of slider values.

    Parameters
    ----------
    plots : sequence of flexjoint.view.chart.Plot
        The chart declaration (same curve keys for every value).
    description : str
        One-line description of the chart.
    readouts : sequence of (str, str)
        ``(label with unit, formatted value)``, e.g.
        ``("Static twist (rad)", "0.062500")``; values formatted with
        :func:`flexjoint.fmt`.
    note : str, default ""
        An optional sentence under the readouts (e.g. the regime).
    readouts_html : str, default ""
        The readouts' own HTML, shown instead of :func:`readout_html`'s table
        (the lab has two tables).
    status_html : str, default ""
        HTML of a status line beside the controls (the lab's regime line).
    """

    plots: Sequence[Plot]
    description: str
    readouts: Sequence[tuple[str, str]]
    note: str = ""
    readouts_html: str = ""
    status_html: str = ""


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
        value cells, then the note as a ``<p>``; or ``view.readouts_html``
        when the view has its own.
    """
    if view.readouts_html:
        return view.readouts_html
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
    chart : flexjoint.view.chart.Chart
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
        (:func:`flexjoint.core.readouts.order_bound`), or ``""`` for text. A NaN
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
    flexjoint.view.live.Slider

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
    flexjoint.view.live.Slider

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
    """Sliders, charts and readouts computed and drawn in the browser: one lesson panel.

    Parameters
    ----------
    view : callable
        ``view(**values) -> View``; called with one keyword per control. Its
        browser twin -- the function the browser calls on every slider move --
        is `browser`.
    controls : dict of str to flexjoint.view.live.Slider
        The sliders by keyword name (from :func:`slider` or :func:`choice`).
    title : str, optional
        Heading shown above the sliders.
    chart_width : int, default 540
        Width of the charts, px (at most: they narrow to leave room for the
        readouts beside them).
    plot_height : int, optional
        Height of each stacked plot, px (default: from the number of plots,
        so the panel fits a laptop screen).
    browser : str, optional
        Name of the browser view (the lesson module's ``panelView``, registered
        under the module's name); without it the browser draws the starting
        state it was given and says that it has no view to compute more.
    widget : type, optional
        The anywidget class (default :class:`flexjoint.view.live.LiveView`);
        it must ship the browser view (:class:`flexjoint.lessons.browser.CourseView`).
    table : dict, optional
        Data the browser view looks its answers up in (a numerical study
        computed once, in Python, for every value of the sliders).
    source : str, optional
        ``"module:function"`` that builds this panel, so a page without a
        kernel can build it again (:mod:`flexjoint.site`).

    Attributes
    ----------
    controls : dict of str to flexjoint.view.live.ControlHandle
        Read ``controls["k"].value``; setting it does what a drag does.
    widget : flexjoint.view.live.LiveView
        The browser view (its ``values`` are what the student set).
    current : View
        The Python view of the current values (computed when asked for).

    Notes
    -----
    A slider move costs the kernel nothing but the new ``values``: the browser
    computes and draws. Python computes :attr:`current` only when code asks
    (``readout_values``, ``snapshot``, the static figure).
    """

    def __init__(self, view: Callable[..., View], controls: dict, *, title: str = "",
                 chart_width: int = 540, plot_height: int | None = None,
                 browser: str | None = None, widget: type | None = None,
                 table: dict | None = None, source: str | None = None):
        from .live import ControlHandle, LiveView

        self._view = view
        self._title = title
        self._width = int(chart_width)
        self._height = plot_height
        self._browser, self._table, self.source = browser, table, source
        self.sliders = {key: replace(s, name=key) for key, s in controls.items()}
        values = {key: s.value for key, s in self.sliders.items()}
        self._current = (values, view(**values))
        self.widget = (widget or LiveView)(spec=self._spec(self._current[1]), values=values)
        self.widget.add_class("fj-panel")
        self.controls = {key: ControlHandle(self.widget, s) for key, s in self.sliders.items()}

    @property
    def current(self) -> View:
        """The Python view of the current slider values."""
        values = self.values
        if self._current[0] != values:
            self._current = (values, self._view(**values))
        return self._current[1]

    def _spec(self, view: View) -> dict:
        from .live import plot_spec

        n = len(view.plots)
        extra = {"view": self._browser} if self._browser else {}
        if self._table is not None:
            extra["table"] = self._table
        return {**extra, "layout": "panel", "title": self._title,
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
        return chart(self.current.plots, self.current.description)

    def snapshot(self) -> "Snapshot":
        """The current state as deterministic static output (chart + readouts)."""
        return Snapshot(self.figure(), self.current)

    def static_view(self):
        """The friendly note, description and readouts, hidden while the panel runs.

        Returns
        -------
        flexjoint.view.live.StaticView
        """
        from .live import StaticView

        return StaticView(STATIC_NOTE, self.current.description, readout_text(self.current),
                          readout_html(self.current), source=self.source, values=self.values)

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
