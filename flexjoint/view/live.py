"""The live view shared by the lessons' panels and the lab: it computes in the browser.

One anywidget, :class:`LiveView`, shows a whole interactive figure: a title,
labelled sliders, optional buttons, stacked charts and readouts. The browser
computes: each panel has a browser view, the twin of its Python view function
(``lessons/modal.js`` beside ``lessons/modal.py``), which ``live.js`` calls on
every slider event and draws in the same frame -- nothing waits for the kernel,
so a remote hub is as fast as a local one, and a page with no kernel at all
still moves. The kernel learns the values (the ``values`` trait): ``panel.set``
and ``panel.current`` work from code, and Python stays the reference that the
browser views are tested against (``tests/js``).

* the charts are declared with :class:`flexjoint.view.chart.Plot` and
  :class:`flexjoint.view.chart.Curve` in both languages (the same fields) and
  drawn with `uPlot <https://github.com/leeoniya/uPlot>`_ on canvases
  (vendored in ``flexjoint/view/vendor``; linear or log axes, several stacked
  plots with one synchronised hover cursor, dashed or marker series, a dotted
  vertical cursor line); :func:`plot_spec` says how, and ``live.js``'s
  ``plotSpec`` is its twin;
* the sliders are native ``<input type="range">`` elements, each with its
  ``<label>``, an ``aria-valuetext`` holding the formatted value and unit (or
  the option's label) and one Tab stop; the readouts sit in an
  ``aria-live="polite"`` region, updated in place (only the text that changed
  is rewritten, so a screen reader announces the changed rows);
* buttons (the lab's presets) carry the values they set, so a click is
  answered in the browser too.

The browser side is one ES module made by :mod:`flexjoint.view.bundle` from
``live.js`` and the views; the widget class that ships the course's views is
:class:`flexjoint.lessons.browser.CourseView`. :class:`flexjoint.view.panel.LivePanel`
(the lessons) and :class:`flexjoint.lessons.lab.Lab` (the lab) build on it;
``docs/lab-internals.md`` shows how to build a panel. Without a kernel or a
widget manager (GitHub, nbviewer, nbconvert) a live view is replaced by its
static figure: :func:`static_bundle` puts the PNG beside the widget view, and
:class:`StaticView` holds the description and readouts in a block that
``live.css`` hides wherever the live view runs (and the static site mounts the
live view from, :mod:`flexjoint.site`).

Importing this module imports anywidget (and matplotlib, through
:mod:`flexjoint.view.chart`); ``import flexjoint`` does not.
"""

from __future__ import annotations

import base64
import html
import json
import numbers
from dataclasses import dataclass
from pathlib import Path

import anywidget
import traitlets

from .bundle import bundle
from .chart import Plot, png_html
from .style import DASHED, hex_color

__all__ = ["UPLOT_VERSION", "CANNOT_COMPUTE", "Slider", "ControlHandle", "ButtonHandle",
           "LiveView", "plot_spec", "static_bundle", "StaticView", "STATIC_CLASS",
           "NOTEBOOK_ONLY_CLASS", "UPLOT_JS", "LIVE_CSS"]

#: Version of the vendored uPlot (``flexjoint/vendor/uPlot.iife.min.js``).
UPLOT_VERSION = "1.6.32"
#: What a view raises for slider values it cannot compute (the browser says "Cannot
#: compute" and the message; from code, :meth:`flexjoint.view.panel.LivePanel.set`
#: refuses such values before they reach a view).
CANNOT_COMPUTE = (ValueError, TypeError, ArithmeticError)
#: Class of the static copy's HTML; ``live.css`` hides it once a live view runs.
STATIC_CLASS = "fj-static-view"
#: Class of notebook-only text (cells, kernels, links to sheets); hidden on a Voila page.
NOTEBOOK_ONLY_CLASS = "fj-notebook-only"

_HERE = Path(__file__).parent
#: The vendored uPlot (defines ``uPlot``), put before the modules of every bundle.
UPLOT_JS = _HERE / "vendor" / "uPlot.iife.min.js"
#: The live view's styles, after uPlot's.
LIVE_CSS = ((_HERE / "vendor" / "uPlot.min.css").read_text(encoding="utf-8") + "\n"
            + (_HERE / "live.css").read_text(encoding="utf-8"))
#: Pixels of one matplotlib dash unit on the canvas (matplotlib counts in line widths).
_DASH_SCALE = 2.0


@dataclass(frozen=True)
class Slider:
    """One slider of a live view: a number in a range, or one of a few options.

    Made by :func:`flexjoint.view.panel.slider` or :func:`flexjoint.view.panel.choice`.

    Attributes
    ----------
    name : str
        Keyword the value is passed as (e.g. ``"k"``).
    label : str
        Visible label and accessible name, with the unit, e.g. ``"k (N m/rad)"``.
    unit : str
        Unit of the value (read out in ``aria-valuetext``), or ``""``.
    value : float
        Starting value, in `unit`.
    min, max, step : float
        Range and step, in `unit` (for options: the smallest and largest option, 0).
    decimals : int
        Decimals of the shown value.
    options : tuple of (str, float)
        ``(label, value)`` pairs of a choice slider; empty for a range.
    box : bool
        Also show a box to type the value in (a second Tab stop).
    """

    name: str
    label: str
    unit: str
    value: float
    min: float
    max: float
    step: float
    decimals: int = 2
    options: tuple = ()
    box: bool = False

    @property
    def description(self) -> str:
        """The label (what an error message names)."""
        return self.label

    def check(self, value) -> float:
        """`value` as a float if this slider can take it exactly; raise otherwise.

        Parameters
        ----------
        value : float
            A candidate value, in the slider's unit.

        Returns
        -------
        float

        Raises
        ------
        TypeError
            Not a real number.
        ValueError
            Outside the range (a slider never clamps), NaN, or not one of the options.
        """
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise TypeError(f"{self.label} slider value must be a real number, got {value!r}")
        if self.options:
            allowed = [v for _, v in self.options]
            if value not in allowed:
                raise ValueError(f"{self.label} slider value must be one of {allowed}, "
                                 f"got {value!r}")
        elif not self.min <= value <= self.max:
            raise ValueError(f"{self.label} slider value must lie in [{self.min}, {self.max}], "
                             f"got {value}")
        return float(value)

    def spec(self) -> dict:
        """What the browser needs to draw this slider (JSON-ready)."""
        out = {"name": self.name, "label": self.label, "unit": self.unit, "min": self.min,
               "max": self.max, "step": self.step, "decimals": self.decimals, "box": self.box}
        if self.options:
            out["options"] = [label for label, _ in self.options]
            out["values"] = [value for _, value in self.options]
        return out


class ControlHandle:
    """A slider of a live view as code sees it: read ``.value``, or set it as a drag would.

    Setting ``.value`` writes the view's ``values`` exactly as the browser
    does, so the same kernel code answers it.

    Parameters
    ----------
    view : LiveView
    slider : Slider
    """

    def __init__(self, view: "LiveView", slider: Slider):
        self._view = view
        self.slider = slider

    @property
    def value(self) -> float:
        """The slider's current value, in its unit."""
        return self._view.values[self.slider.name]

    @value.setter
    def value(self, value) -> None:
        self._view.values = {**self._view.values, self.slider.name: self.slider.check(value)}

    @property
    def description(self) -> str:
        """The slider's label."""
        return self.slider.label

    def __repr__(self) -> str:
        return f"ControlHandle({self.slider.name} = {self.value:g})"


class ButtonHandle:
    """A button of a live view as code sees it: ``.click()`` does what a click does.

    Parameters
    ----------
    view : LiveView
    name : str
        The button's name in the view's spec.
    """

    def __init__(self, view: "LiveView", name: str):
        self._view = view
        self.name = name

    def click(self) -> None:
        """Press the button: the values it carries (its spec's ``values``) go to the sliders."""
        button = next(b for b in self._view.spec.get("buttons", []) if b["name"] == self.name)
        self._view.values = {**self._view.values, **button.get("values", {})}


class LiveView(anywidget.AnyWidget):
    """Sliders, buttons, stacked uPlot charts and readouts, computed and drawn in the browser.

    This class ships the live view alone (``live.js``), which draws a spec
    and calls the browser view the spec names; a subclass ships the views
    too (:class:`flexjoint.lessons.browser.CourseView`, the course's).

    Parameters
    ----------
    **kwargs
        Initial trait values (``spec``, ``values``), as for any anywidget.

    Attributes
    ----------
    spec : dict
        Layout: ``title``, ``intro`` (HTML), ``controls`` (:meth:`Slider.spec`),
        ``columns``, ``buttons`` (``name``, ``label``, ``title`` and ``values``,
        the slider values a click sets), ``plots`` (:func:`plot_spec`: the
        titles, per-plot descriptions and cursor labels the browser keeps),
        ``chart_width`` and ``plot_height`` (px), ``layout`` (``"panel"`` or
        ``"lab"``); ``view``, the name of the browser view that computes what
        to draw, and ``table``, data such a view looks its answers up in.
    values : dict
        Slider values by name: the browser writes it on every move, code with
        :class:`ControlHandle` and :class:`ButtonHandle`.

    Notes
    -----
    The text repr is stable (no memory address), for strict nbval.
    """

    _esm = bundle(_HERE / "live.js", prelude=UPLOT_JS.read_text(encoding="utf-8"))
    _css = LIVE_CSS
    spec = traitlets.Dict().tag(sync=True)
    values = traitlets.Dict().tag(sync=True)

    def __repr__(self) -> str:
        return f"LiveView(plots={[p.get('key') for p in self.spec.get('plots', [])]})"


def _dash(curve) -> list | None:
    style = curve.linestyle
    if style is None:
        style = DASHED if curve.dashed else "-"
    if isinstance(style, tuple):
        return [round(_DASH_SCALE * float(d), 1) for d in style[1]]
    return None if style in ("-", "solid") else [2 * _DASH_SCALE, 2 * _DASH_SCALE]


def plot_spec(plot: Plot, key: str, *, title: str = "", description: str = "",
              cursor_label: str = "") -> dict:
    """How the browser draws one :class:`flexjoint.view.chart.Plot` (JSON-ready).

    Parameters
    ----------
    plot : flexjoint.view.chart.Plot
        Its labels, scales and curves' labels, colours, dashes and markers are used.
    key : str
        Identifier of the plot in the page (``data-plot``).
    title : str, default ""
        A heading above the plot.
    description : str, default ""
        A one-line description of this plot alone; ``{t}`` is replaced by the
        cursor's position.
    cursor_label : str, default ""
        A legend entry for the dotted cursor line (e.g. ``"Replay time"``).

    Returns
    -------
    dict
    """
    return {"key": key, "title": title, "xlabel": plot.xlabel, "ylabel": plot.ylabel,
            "xscale": plot.xscale, "yscale": plot.yscale, "description": description,
            "cursor_label": cursor_label or plot.cursor_label or "",
            "series": [{"key": c.key, "label": c.label, "color": hex_color(c.color),
                        "dash": _dash(c), "marker": bool(c.marker)} for c in plot.curves]}


def static_bundle(widget, chart, text: str):
    """A widget's display bundle plus its static figure, for pages without a kernel.

    A front end with a widget manager (JupyterLab, Voila) draws the live
    widget; GitHub and nbviewer show the PNG, whose ``alt`` text (output
    metadata) is the chart's description; ``nbconvert --to html`` and
    JupyterLab without a kernel (an untrusted notebook: no widget) show the
    same PNG as an ``<img alt>`` (``text/html``, :func:`flexjoint.view.chart.png_html`),
    the only ``alt`` they show.

    Parameters
    ----------
    widget : ipywidgets.Widget
        The live view.
    chart : flexjoint.view.chart.Chart
        Its static figure.
    text : str
        The ``text/plain`` (one stable line, for strict nbval).

    Returns
    -------
    data : dict
        ``application/vnd.jupyter.widget-view+json``, ``image/png``, ``text/html``
        (the PNG in an ``<img>`` with its ``alt``) and ``text/plain``.
    metadata : dict
        ``{"image/png": {"alt": chart.description}}``.
    """
    bundle = widget._repr_mimebundle_() or {}
    data = dict(bundle[0] if isinstance(bundle, tuple) else bundle)
    data["image/png"] = base64.b64encode(chart.png()).decode("ascii")
    data["text/html"] = png_html(data["image/png"], chart.description)
    data["text/plain"] = text
    return data, {"image/png": {"alt": chart.description}}


class StaticView:
    """A live view's words for reading without a kernel: a note, the description, readouts.

    Parameters
    ----------
    note : str
        One friendly line saying that this is the starting state.
    description : str
        What the static figure above shows.
    text : str
        The readouts as plain text.
    body : str, optional
        The readouts as HTML (default: `text` in a ``<pre>``).
    source : str, optional
        ``"module:function"`` that builds the live view (its panel builder).
    values : dict, optional
        The slider values it shows, by name.

    Notes
    -----
    Its ``text/plain`` and ``text/html`` are deterministic (strict nbval
    compares both). The HTML sits in a ``<div class="fj-static-view">``:
    ``live.css``, which the page loads only when a live view exists, hides
    it, so a running panel is not followed by a stale copy. With `source`
    and `values` the block says which panel it stands for
    (``data-fj-panel``, ``data-fj-values`` as JSON), so the static site can
    build that panel again in Python and mount it live in the page
    (:mod:`flexjoint.site`).
    """

    def __init__(self, note: str, description: str, text: str, body: str | None = None,
                 source: str | None = None, values: dict | None = None):
        self.note = note
        self.description = description
        self.text = text
        self.body = f"<pre>{html.escape(text)}</pre>" if body is None else body
        self.source, self.values = source, values

    def __repr__(self) -> str:
        return "\n".join(filter(None, [self.note, self.description, self.text]))

    def _repr_mimebundle_(self, include=None, exclude=None):
        which = ""
        if self.source:
            which = (f' data-fj-panel="{html.escape(self.source)}" data-fj-values="'
                     f'{html.escape(json.dumps(self.values or {}, sort_keys=True))}"')
        body = (f'<div class="{STATIC_CLASS}"{which}><p><i>{html.escape(self.note)}</i></p>'
                f'<p>{html.escape(self.description)}</p>{self.body}</div>')
        return {"text/plain": repr(self), "text/html": body}
