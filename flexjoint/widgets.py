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
from typing import Callable, NamedTuple, Sequence

from . import plots
from .plots import Chart, Plot

__all__ = ["View", "LivePanel", "Snapshot", "slider", "readout_text", "readout_html"]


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
    """The readouts of `view` as an aligned plain-text table (plus the note)."""
    width = max((len(label) for label, _ in view.readouts), default=0)
    lines = [f"{label:<{width}}  {value:>12}" for label, value in view.readouts]
    if view.note:
        lines.append(view.note)
    return "\n".join(lines)


def readout_html(view: View) -> str:
    """The readouts of `view` as a small HTML table (plus the note)."""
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
        self.image = ipywidgets.Image(value=self.chart.png(), format="png",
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
        self.image.value = self.chart.png()
        self.caption.value = self._caption_html()
        self.readouts.value = readout_html(view)

    def set(self, **values) -> None:
        """Move controls to `values` (by keyword) and update once.

        Raises
        ------
        ValueError
            A name that is not one of the controls.
        """
        unknown = set(values) - set(self.controls)
        if unknown:
            raise ValueError(f"unknown control(s) {', '.join(sorted(unknown))}; "
                             f"this panel has {', '.join(self.controls)}")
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


# --- lessons 4-6 (L2) ---
