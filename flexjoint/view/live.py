"""The live view shared by the lessons' panels and the lab, drawn in the browser.

One anywidget, :class:`LiveView`, shows a whole interactive figure: a title,
labelled sliders, optional buttons, stacked charts and readouts. The kernel
computes; the browser draws:

* the charts are declared with :class:`flexjoint.view.chart.Plot` and
  :class:`flexjoint.view.chart.Curve` (the same declarations the static figures
  use) and drawn with `uPlot <https://github.com/leeoniya/uPlot>`_ on
  canvases (vendored in ``flexjoint/vendor``; linear or log axes, several
  stacked plots with one synchronised hover cursor that shows the values at
  a time, dashed or marker series, a dotted vertical cursor line);
* the curves travel as float32 bytes in one message (:func:`pack`);
* the sliders are native ``<input type="range">`` elements, each with its
  ``<label>``, an ``aria-valuetext`` holding the formatted value and unit
  (or the option's label) and one Tab stop; the readouts sit in an
  ``aria-live="polite"`` region, updated in place (only the text that
  changed is rewritten, so a screen reader announces the changed rows --
  each row is ``aria-atomic``, read with its label -- not the whole box);
* one change is in flight at a time: the browser sends the slider values
  with a sequence number (``request``) and sends the latest values only
  after the kernel has answered (``frame["ack"]``), so a burst of key presses
  ends on the final value and never queues;
* a key press need not wait for the kernel to see its readouts: when a
  slider gains focus, and after each answer, the kernel sends the readouts
  one step either side along the focused (or last moved) slider
  (``ahead``, see :meth:`LiveView.look_ahead`), and the browser shows them
  in the same frame as the key press. The kernel's own answer follows and is
  what stays.

:class:`flexjoint.view.panel.LivePanel` (the lessons) and
:class:`flexjoint.lessons.lab.Lab` (the lab) build on it; ``docs/lab-internals.md``
shows how to build a panel. Without a kernel (GitHub, nbviewer, nbconvert) a
live view is replaced by its static figure: :func:`static_bundle` puts the
PNG beside the widget view, and :class:`StaticView` holds the description and
readouts in a block that ``live.css`` hides wherever the live view runs.

Importing this module imports anywidget (and matplotlib, through
:mod:`flexjoint.view.chart`); ``import flexjoint`` does not.
"""

from __future__ import annotations

import base64
import html
import math
import numbers
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import anywidget
import numpy as np
import traitlets

from .chart import Plot
from .style import DASHED, hex_color

__all__ = ["UPLOT_VERSION", "CANNOT_COMPUTE", "Slider", "ControlHandle", "ButtonHandle",
           "LiveView", "neighbours", "plot_spec", "pack", "unpack", "static_bundle", "StaticView",
           "STATIC_CLASS", "NOTEBOOK_ONLY_CLASS"]

#: Version of the vendored uPlot (``flexjoint/vendor/uPlot.iife.min.js``).
UPLOT_VERSION = "1.6.32"
#: What a view raises for slider values it cannot compute: the lab and the panels
#: answer it with "Cannot compute" (:meth:`LiveView.refuse`), the look-ahead leaves
#: such values out.
CANNOT_COMPUTE = (ValueError, TypeError, ArithmeticError)
#: Class of the static copy's HTML; ``live.css`` hides it once a live view runs.
STATIC_CLASS = "fj-static-view"
#: Class of notebook-only text (cells, kernels, links to sheets); hidden on a Voila page.
NOTEBOOK_ONLY_CLASS = "fj-notebook-only"

_HERE = Path(__file__).parent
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
        """Press the button (runs the view's button handler)."""
        self._view._on_custom_msg(self._view, {"event": "button", "name": self.name}, [])


class LiveView(anywidget.AnyWidget):
    """Sliders, buttons, stacked uPlot charts and readouts in one browser view.

    Parameters
    ----------
    **kwargs
        Initial trait values (``spec``, ``values``, ``readouts``, ...), as for
        any anywidget.

    Attributes
    ----------
    spec : dict
        Layout: ``title``, ``intro`` (HTML), ``controls`` (:meth:`Slider.spec`),
        ``columns``, ``buttons`` (``name``, ``label``, ``title``), ``plots``
        (:func:`plot_spec`), ``chart_width`` and ``plot_height`` (px),
        ``layout`` (``"panel"`` or ``"lab"``).
    values : dict
        Slider values by name; the browser writes it on every move.
    request : int
        Sequence number of the browser's latest ``values``.
    data : bytes
        Little-endian float32 curves (:func:`pack`).
    frame : dict
        ``index``, ``cursors``, ``limits`` (from :func:`pack`), ``description``
        (one line), ``ack`` (the ``request`` answered) and ``serial`` (one more
        on every frame, so each one is sent and redrawn).
    readouts, status : str
        HTML of the readouts and of a status line.
    ahead : dict
        ``{"name": slider, "entries": [{"values", "readouts", "status"}, ...]}``:
        the readouts and status one step either side along one slider
        (:meth:`look_ahead`); ``{}`` until a slider gains focus or moves.

    Notes
    -----
    The text repr is stable (no memory address), for strict nbval.
    """

    _esm = ((_HERE / "vendor" / "uPlot.iife.min.js").read_text(encoding="utf-8") + "\n"
            + (_HERE / "live.js").read_text(encoding="utf-8"))
    _css = ((_HERE / "vendor" / "uPlot.min.css").read_text(encoding="utf-8") + "\n"
            + (_HERE / "live.css").read_text(encoding="utf-8"))
    spec = traitlets.Dict().tag(sync=True)
    values = traitlets.Dict().tag(sync=True)
    request = traitlets.Int(0).tag(sync=True)
    data = traitlets.Bytes(b"").tag(sync=True)
    frame = traitlets.Dict().tag(sync=True)
    readouts = traitlets.Unicode("").tag(sync=True)
    status = traitlets.Unicode("").tag(sync=True)
    ahead = traitlets.Dict().tag(sync=True)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._on_button: Callable[[str], None] | None = None
        self._answer: Callable[[dict], tuple[str, str]] | None = None
        self._focus: str | None = None        # the slider looked ahead along
        self._shown_values = dict(self.values)
        self.on_msg(self._on_custom_msg)

    def on_button(self, callback: Callable[[str], None]) -> None:
        """Call ``callback(name)`` when a button of the spec is pressed.

        Parameters
        ----------
        callback : callable
            Takes the button's name.
        """
        self._on_button = callback

    def look_ahead(self, answer: Callable[[dict], tuple[str, str]]) -> None:
        """Send the readouts one key press away, so the browser need not wait for them.

        Whenever a slider gains focus (the browser says so) and after each
        :meth:`show`, the view calls `answer` for the values one step either
        side of the current ones along that slider -- the slider last moved
        on its own, else the one in focus (:func:`neighbours`) -- and sends
        the results as ``ahead``. A key press that lands on one of them shows
        its readouts at once; the kernel's answer to the press follows and
        replaces them.

        Parameters
        ----------
        answer : callable
            ``answer(values) -> (readouts_html, status_html)`` for a full
            ``{name: value}`` dict of slider values, exactly what the view
            would show for them. Raise one of :data:`CANNOT_COMPUTE` where
            they cannot be computed; that neighbour is left out.
        """
        self._answer = answer

    def _send_ahead(self) -> None:
        if self._answer is None or self._focus is None:
            return
        control = next((c for c in self.spec.get("controls", []) if c["name"] == self._focus),
                       None)
        if control is None or self._focus not in self.values:
            return
        values = dict(self.values)
        value = values[self._focus]
        if isinstance(value, bool) or not isinstance(value, numbers.Real) \
                or not math.isfinite(value):
            return                           # a value the view refused: nothing to look at
        try:
            steps = neighbours(control, value)
        except CANNOT_COMPUTE:                  # e.g. far outside the range
            return
        entries = []
        for near in steps:
            moved = {**values, self._focus: near}
            try:
                readouts, status = self._answer(moved)
            except CANNOT_COMPUTE:
                continue
            entries.append({"values": moved, "readouts": readouts, "status": status})
        self.ahead = {"name": self._focus, "entries": entries}

    def _on_custom_msg(self, _widget, content, _buffers):
        if not isinstance(content, dict):
            return
        if content.get("event") == "button" and self._on_button:
            self._on_button(str(content.get("name")))
        elif content.get("event") == "focus":
            name = content.get("name")
            names = [c["name"] for c in self.spec.get("controls", [])]
            if isinstance(name, str) and name in names and name in self.values:
                self._focus = name
                self._send_ahead()

    def show(self, plots: Sequence[Plot], description: str, *, ack: int | None = None) -> None:
        """Send new curves, cursors, limits and description in one message.

        Parameters
        ----------
        plots : sequence of flexjoint.view.chart.Plot
            The same plots and curve keys as the spec, with new data.
        description : str
            One line saying what the charts show now.
        ack : int, optional
            The ``request`` this answers (default: the latest).
        """
        data, index, cursors, limits = pack(plots)
        with self.hold_sync():
            if data != self.data:
                self.data = data
            self.frame = {"index": index, "cursors": cursors, "limits": limits,
                          "description": description,
                          "ack": self.request if ack is None else int(ack),
                          "serial": self._next_serial()}
        moved = [n for n, v in self.values.items() if self._shown_values.get(n) != v]
        self._shown_values = dict(self.values)
        if len(moved) == 1:
            self._focus = moved[0]
        self._send_ahead()

    def acknowledge(self) -> None:
        """Answer the latest ``request`` without new curves (e.g. after an error)."""
        self.frame = {**self.frame, "ack": self.request, "serial": self._next_serial()}

    def refuse(self, err: Exception) -> None:
        """Answer the latest ``request`` with "Cannot compute" and `err`'s message.

        The charts keep the last curves that could be computed.

        Parameters
        ----------
        err : Exception
            One of :data:`CANNOT_COMPUTE`; its message names the slider and its unit.
        """
        self.readouts = f"<p><b>Cannot compute:</b> {html.escape(str(err))}</p>"
        self.acknowledge()

    def _next_serial(self) -> int:
        # Every frame differs from the last, so it is always sent: new curves under an
        # unchanged index and description (Reset after moving only a speed), or a second
        # view's request number equal to the one answered last, still reach the browser.
        return int(self.frame.get("serial", 0)) + 1

    def __repr__(self) -> str:
        return f"LiveView(plots={[p.get('key') for p in self.spec.get('plots', [])]})"


def neighbours(control: dict, value: float) -> list:
    """The values one key press (ArrowRight, then ArrowLeft) moves a slider to.

    Made as ``live.js`` makes them from the browser's stepped value: the
    next step of the range, clamped to it and rounded to the slider's
    decimals plus two; for a choice slider, the options beside `value`.

    Parameters
    ----------
    control : dict
        One slider of a spec (:meth:`Slider.spec`): ``min``, ``max``,
        ``step``, ``decimals``, or ``options`` and ``values``.
    value : float
        The slider's value now, in its unit.

    Returns
    -------
    list of float
        Up, then down; none where the slider is at that end, has no step,
        or `value` is not one of its options.
    """
    if control.get("options"):
        options = list(control["values"])
        if value not in options:
            return []
        i = options.index(value)
        return [options[j] for j in (i + 1, i - 1) if 0 <= j < len(options)]
    low, high, step = control["min"], control["max"], control["step"]
    if not step > 0:
        return []
    n = round((value - low) / step)
    out = []
    for m in (n + 1, n - 1):
        moved = round(min(high, max(low, low + m * step)), int(control["decimals"]) + 2)
        if moved != value and moved not in out:
            out.append(moved)
    return out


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


def pack(plots: Sequence[Plot]):
    """The curves of `plots` as float32 bytes and where each starts.

    Each curve's x and y are broadcast against each other; an x array that
    several curves share is sent once.

    Parameters
    ----------
    plots : sequence of flexjoint.view.chart.Plot

    Returns
    -------
    data : bytes
        Little-endian float32.
    index : list of list of [int, int, int]
        Per plot, per curve: offset of x, offset of y (in floats) and length.
    cursors : list of float or None
        Per plot, the cursor's x (``Plot.cursor``).
    limits : list of [float, float] or None
        Per plot, fixed vertical limits (``Plot.ylim``).
    """
    chunks, index, seen, offset = [], [], {}, 0
    for plot in plots:
        cols = []
        for curve in plot.curves:
            x, y = np.broadcast_arrays(np.asarray(curve.x, dtype=float),
                                       np.asarray(curve.y, dtype=float))
            x32 = np.atleast_1d(x).astype("<f4")
            y32 = np.atleast_1d(y).astype("<f4")
            key = x32.tobytes()
            if key not in seen:
                seen[key] = offset
                chunks.append(key)
                offset += x32.size
            cols.append([seen[key], offset, int(y32.size)])
            chunks.append(y32.tobytes())
            offset += y32.size
        index.append(cols)
    cursors = [None if p.cursor is None else float(p.cursor) for p in plots]
    limits = [None if p.ylim is None else [float(p.ylim[0]), float(p.ylim[1])] for p in plots]
    return b"".join(chunks), index, cursors, limits


def unpack(data: bytes, index) -> list:
    """The curves :func:`pack` packed, as the browser reads them.

    Parameters
    ----------
    data : bytes
        From :func:`pack`.
    index : list
        From :func:`pack`.

    Returns
    -------
    list of list of (ndarray, ndarray)
        Per plot, per curve: ``(x, y)`` as float32 arrays.
    """
    values = np.frombuffer(data, dtype="<f4")
    return [[(values[xo:xo + n], values[yo:yo + n]) for xo, yo, n in cols] for cols in index]


def static_bundle(widget, chart, text: str):
    """A widget's display bundle plus its static figure, for pages without a kernel.

    A front end with a widget manager (JupyterLab, Voila) draws the live
    widget; GitHub, nbviewer and ``nbconvert --to html`` show the PNG, whose
    ``alt`` text (output metadata) is the chart's description.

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
        ``application/vnd.jupyter.widget-view+json``, ``image/png`` and ``text/plain``.
    metadata : dict
        ``{"image/png": {"alt": chart.description}}``.
    """
    bundle = widget._repr_mimebundle_() or {}
    data = dict(bundle[0] if isinstance(bundle, tuple) else bundle)
    data["image/png"] = base64.b64encode(chart.png()).decode("ascii")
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

    Notes
    -----
    Its ``text/plain`` and ``text/html`` are deterministic (strict nbval
    compares both). The HTML sits in a ``<div class="fj-static-view">``:
    ``live.css``, which the page loads only when a live view exists, hides
    it, so a running panel is not followed by a stale copy.
    """

    def __init__(self, note: str, description: str, text: str, body: str | None = None):
        self.note = note
        self.description = description
        self.text = text
        self.body = f"<pre>{html.escape(text)}</pre>" if body is None else body

    def __repr__(self) -> str:
        return "\n".join(filter(None, [self.note, self.description, self.text]))

    def _repr_mimebundle_(self, include=None, exclude=None):
        body = (f'<div class="{STATIC_CLASS}"><p><i>{html.escape(self.note)}</i></p>'
                f'<p>{html.escape(self.description)}</p>{self.body}</div>')
        return {"text/plain": repr(self), "text/html": body}

