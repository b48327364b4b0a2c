"""The course's chart machinery: described matplotlib charts that update in place.

Every figure is a :class:`Chart`: a :class:`matplotlib.figure.Figure` (made
without pyplot, so no global figure state is left behind) together with a
one-line ``description`` in words. In a notebook a chart shows as its PNG
followed by its description; the PNG's ``text/plain`` is the description
too, and its ``alt`` text: the bundle carries the PNG twice, as ``image/png``
(GitHub, nbviewer) and as an ``<img alt="...">`` in ``text/html``
(:func:`png_html`), the form JupyterLab, Voila and ``nbconvert --to html``
prefer and the only one whose ``alt`` they show (they ignore the ``alt`` in
the output's metadata). Strict nbval compares the words, not the pixels: it
skips ``image/png``, and ``tests/nbval-sanitize.cfg`` blanks the PNG inside
the ``text/html``.

Most charts are declared, not drawn: a list of :class:`Plot` (one per axes,
stacked vertically), each holding :class:`Curve` objects, goes to
:func:`chart`. The same declaration with new data goes to
:meth:`Chart.update`, which changes the lines' data in place. The live
views (:mod:`flexjoint.view.live`) draw the same declarations in the browser.
The lessons' figures are built on it in :mod:`flexjoint.lessons`.

Conventions for every figure (``docs/conventions.md``): axis labels carry
their unit in parentheses, every drawn quantity is in the legend, colours
come from :mod:`flexjoint.view.style` (Okabe-Ito, colour-blind safe).

Importing this module imports matplotlib; ``import flexjoint`` does not.
"""

from __future__ import annotations

import base64
import html
import io
import math
from typing import NamedTuple, Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .style import COLORS, DASHED, hex_color

__all__ = ["DPI", "WIDTH", "PANEL_HEIGHT", "Curve", "Plot", "new_figure", "finish_axes",
           "png_html", "Chart", "chart"]

#: Resolution of every PNG, dots per inch.
DPI = 100
#: Figure width, inches (640 px at :data:`DPI`).
WIDTH = 6.4
#: Height of one stacked axes, inches (the figure grows with the number of plots).
PANEL_HEIGHT = 2.6
#: Left margin, figure fraction: at least room for tick labels such as -0.025
#: and the y label (:func:`chart` widens it further when its labels need it).
_MARGINS = dict(left=0.14, right=0.97)
_LEGEND = dict(loc="lower left", bbox_to_anchor=(0.0, 1.01), frameon=False,
               fontsize="small", borderaxespad=0.2, handlelength=2.2)
#: Room above an axes for one legend row, and for each further row, inches.
_LEGEND_ROOM, _LEGEND_ROW = 0.35, 0.22
#: Space kept left of the y tick labels and y label, pixels.
_LABEL_PAD = 6


class Curve(NamedTuple):
    """One line (or marker) of a :class:`Plot`.

    Parameters
    ----------
    key : str
        Identifier used by :meth:`Chart.update` and in ``Chart.lines``;
        unique within a chart.
    label : str
        Legend text.
    x, y : float or array_like
        Data, broadcast against each other (a scalar ``y`` with an array
        ``x`` draws a horizontal reference line). Units are those of the
        plot's axis labels.
    color : str
        A key of :data:`flexjoint.view.style.COLORS` or of
        :data:`flexjoint.view.style.OKABE_ITO`, or a hex colour.
    dashed : bool, default False
        Draw with :data:`flexjoint.view.style.DASHED` (reference curves).
    marker : str, optional
        A matplotlib marker (``"o"``) to draw points instead of a line.
    linestyle : str or tuple, optional
        A matplotlib line style that overrides `dashed` (e.g. one of
        :data:`flexjoint.view.style.REGIME_LINESTYLES`).
    """

    key: str
    label: str
    x: object
    y: object
    color: str = "motor"
    dashed: bool = False
    marker: str | None = None
    linestyle: object = None


class Plot(NamedTuple):
    """One axes of a :func:`chart`.

    Parameters
    ----------
    curves : sequence of Curve
    xlabel, ylabel : str
        Axis labels with the unit in parentheses, e.g. ``"Twist (rad)"``.
    xscale, yscale : {"linear", "log"}, default "linear"
    cursor : float, optional
        Draw a thin vertical line at this x (e.g. the readout time, s).
    ylim : (float, float), optional
        Fixed vertical limits; otherwise the limits follow the data.
    cursor_label : str, optional
        Legend entry for the cursor line (none by default).
    """

    curves: Sequence[Curve]
    xlabel: str
    ylabel: str
    xscale: str = "linear"
    yscale: str = "linear"
    cursor: float | None = None
    ylim: tuple[float, float] | None = None
    cursor_label: str | None = None


def png_html(png: str, alt: str) -> str:
    """A PNG as an HTML ``<img>`` with its alt text, for a display bundle's ``text/html``.

    JupyterLab prefers ``text/html`` to ``image/png`` (and keeps ``src`` and
    ``alt`` through its sanitizer), so the figure it shows has an alt text;
    ``nbconvert --to html`` and Voila pick it too.

    Parameters
    ----------
    png : str
        The PNG, base64-encoded (as in ``image/png``).
    alt : str
        The figure's one-line description.

    Returns
    -------
    str
        ``<img src="data:image/png;base64,..." alt="...">``, `alt` HTML-escaped.
    """
    return f'<img src="data:image/png;base64,{png}" alt="{html.escape(alt)}">'


def _one_line(description) -> str:
    if not isinstance(description, str) or not description.strip():
        raise ValueError("description must be a non-empty one-line string, "
                         f"got {description!r}")
    if "\n" in description.strip():
        raise ValueError(f"description must be one line, got {description!r}")
    return description.strip()


def new_figure(nrows: int = 1, *, height: float | None = None, sharex: bool = True):
    """A pyplot-free figure with `nrows` stacked axes and fixed margins.

    The layout is fixed once here (no constrained layout), so redrawing the
    figure after changing line data costs only the drawing.

    Parameters
    ----------
    nrows : int, default 1
        Number of axes, stacked vertically.
    height : float, optional
        Figure height, inches; defaults to ``nrows * PANEL_HEIGHT`` plus room
        for the legends.
    sharex : bool, default True
        Share the x axis between the stacked axes.

    Returns
    -------
    figure : matplotlib.figure.Figure
        Size :data:`WIDTH` by `height` inches at :data:`DPI`.
    axes : list of matplotlib.axes.Axes
        Length `nrows`, top to bottom.
    """
    if not isinstance(nrows, int) or nrows < 1:
        raise ValueError(f"nrows (number of axes) must be a positive integer, got {nrows!r}")
    height = nrows * PANEL_HEIGHT + 0.3 if height is None else float(height)
    fig = Figure(figsize=(WIDTH, height), dpi=DPI)
    FigureCanvasAgg(fig)   # the one canvas every measurement and render uses
    axes = fig.subplots(nrows, 1, sharex=sharex, squeeze=False)[:, 0].tolist()
    bottom = 0.55 / height
    top = 1.0 - 0.35 / height
    fig.subplots_adjust(bottom=bottom, top=top, hspace=0.95 / PANEL_HEIGHT, **_MARGINS)
    return fig, axes


def _renderer(fig):
    """The Agg renderer of `fig` (attaching an Agg canvas if it has none)."""
    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    return canvas.get_renderer()


def _legend(ax) -> int:
    """Put the legend above `ax` in the fewest rows that fit its width; return the rows."""
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return 0
    renderer = _renderer(ax.figure)
    for rows in range(1, len(handles) + 1):
        ncols = -(-len(handles) // rows)
        drawn = ax.legend(handles, labels, ncols=ncols, **_LEGEND)
        if drawn.get_window_extent(renderer).width <= ax.bbox.width:
            break
    return -(-len(handles) // ncols)


def _fit_layout(fig) -> None:
    """Widen the left margin for the y labels, then make room for every legend's rows.

    The layout is computed once, when a chart is built; :meth:`Chart.update`
    keeps it.
    """
    axes = fig.axes
    renderer = _renderer(fig)
    width = fig.bbox.width
    need = max(ax.bbox.x0 - ax.yaxis.get_tightbbox(renderer).x0 for ax in axes) + _LABEL_PAD
    fig.subplots_adjust(left=max(_MARGINS["left"], need / width))
    rows = [max(1, _legend(ax)) if ax.get_legend() is not None else 1 for ax in axes]
    height = fig.get_figheight()
    params = fig.subplotpars
    top = 1.0 - (_LEGEND_ROOM + _LEGEND_ROW * (rows[0] - 1)) / height
    n = len(axes)
    if n == 1:
        fig.subplots_adjust(top=top)
        return
    # Gaps between axes: the one-row gap of new_figure, plus the extra legend rows.
    base = 0.95 / PANEL_HEIGHT
    avail = (top - params.bottom) * height
    gap = base * avail / (n + (n - 1) * base) + _LEGEND_ROW * (max(rows[1:]) - 1)
    axes_height = (avail - (n - 1) * gap) / n
    fig.subplots_adjust(top=top, hspace=gap / axes_height)
    # Where the labels under an axes are taller than that allowance, widen the gaps until no
    # legend touches the axes above it.
    for _ in range(3):
        overlap = max((ax.get_legend().get_window_extent(renderer).y1 + _LABEL_PAD
                       - above.get_tightbbox(renderer).y0
                       for above, ax in zip(axes, axes[1:]) if ax.get_legend() is not None),
                      default=0.0)
        if overlap <= 0.0:
            break
        gap += overlap / fig.dpi
        axes_height = (avail - (n - 1) * gap) / n
        fig.subplots_adjust(hspace=gap / axes_height)


def finish_axes(ax, xlabel: str, ylabel: str, *, legend: bool = True) -> None:
    """Label an axes, add a light grid and the legend above it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    xlabel, ylabel : str
        Labels with units in parentheses, e.g. ``"Time (s)"``.
    legend : bool, default True
        Draw the legend of every labelled artist above the axes, in as few
        rows as fit the axes' width.
    """
    for name, text in (("xlabel", xlabel), ("ylabel", ylabel)):
        if not isinstance(text, str) or "(" not in text or not text.rstrip().endswith(")"):
            raise ValueError(f"{name} must name the quantity and its unit in parentheses, "
                             f"e.g. 'Twist (rad)', got {text!r}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    ax.set_axisbelow(True)
    if legend:
        _legend(ax)


class Chart:
    """A figure and the one-line description that always travels with it.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        Made without pyplot (see :func:`new_figure`).
    description : str
        One sentence saying what the figure shows, in words.
    lines : dict of str to matplotlib.lines.Line2D, optional
        The updatable lines by :attr:`Curve.key` (filled by :func:`chart`).

    Attributes
    ----------
    figure, description, lines
    axes : list of matplotlib.axes.Axes
        The figure's axes, top to bottom.

    Notes
    -----
    In IPython a chart displays as two outputs: the PNG (whose
    ``text/plain`` and ``alt`` text -- in the output's metadata and in the
    ``<img>`` of its ``text/html`` -- are the description) and the
    description as text.
    :meth:`_repr_mimebundle_` gives the first of them to other front ends.
    """

    def __init__(self, figure, description: str, lines: dict | None = None):
        self.figure = figure
        self.description = _one_line(description)
        self.lines = dict(lines or {})
        self._cursors: list = []
        # One Agg canvas, reused by every render (new_figure attaches it).
        self._canvas = (figure.canvas if isinstance(figure.canvas, FigureCanvasAgg)
                        else FigureCanvasAgg(figure))

    @property
    def axes(self):
        return list(self.figure.axes)

    def png(self, *, fast: bool = False) -> bytes:
        """The figure as PNG bytes at the figure's size and :data:`DPI`, no metadata.

        Draws on the chart's own Agg canvas (no new canvas per render).

        Parameters
        ----------
        fast : bool, default False
            Encode with light compression (what a live panel uses on every
            slider move); the default compresses harder for saved notebooks.

        Returns
        -------
        bytes
        """
        from PIL import Image

        self._canvas.draw()
        buf = io.BytesIO()
        image = Image.frombuffer("RGBA", self._canvas.get_width_height(),
                                 self._canvas.buffer_rgba())
        if fast:
            image.save(buf, format="png", compress_level=1)
        else:
            image.convert("RGB").save(buf, format="png", compress_level=6)
        return buf.getvalue()

    def save(self, path) -> None:
        """Write the PNG (:meth:`png`, saved-notebook compression) to `path`.

        Parameters
        ----------
        path : str or os.PathLike
            The file to write (overwritten).
        """
        with open(path, "wb") as fh:
            fh.write(self.png())

    def update(self, plots: Sequence[Plot], description: str | None = None) -> None:
        """Change the lines' data in place (no new figure, no new artists).

        Parameters
        ----------
        plots : sequence of Plot
            The same declaration that built the chart (same number of plots
            and curve keys), with new data. Labels, colours and scales are
            kept from the first build; data, cursors and limits change.
        description : str, optional
            A new one-line description.

        Raises
        ------
        ValueError
            A curve key the chart does not have, or a different number of plots.
        """
        if len(plots) != len(self.figure.axes):
            raise ValueError(f"plots must have {len(self.figure.axes)} entries "
                             f"(one per axes), got {len(plots)}")
        for ax, plot, cursor in zip(self.figure.axes, plots, self._cursors):
            for curve in plot.curves:
                if curve.key not in self.lines:
                    raise ValueError(f"curve key {curve.key!r} is not in this chart; "
                                     f"known keys: {', '.join(self.lines)}")
                self.lines[curve.key].set_data(*_xy(curve))
            if cursor is not None and plot.cursor is not None:
                cursor.set_xdata([plot.cursor, plot.cursor])
            _limits(ax, plot)
        if description is not None:
            self.description = _one_line(description)

    def __repr__(self) -> str:
        return f"Chart: {self.description}"

    def _repr_mimebundle_(self, include=None, exclude=None):
        """The PNG and its description: ``(data, metadata)``, the description also as ``alt``.

        ``image/png``, the same PNG in an ``<img alt>`` as ``text/html``
        (:func:`png_html`) and the description as ``text/plain``; the
        metadata gives ``image/png`` its ``alt`` too.
        """
        png = base64.b64encode(self.png()).decode("ascii")
        return ({"image/png": png, "text/html": png_html(png, self.description),
                 "text/plain": self.description},
                {"image/png": {"alt": self.description}})

    def _ipython_display_(self):
        from IPython.display import display

        data, metadata = self._repr_mimebundle_()
        display(data, metadata=metadata, raw=True)
        display({"text/markdown": self.description, "text/plain": self.description},
                raw=True)


def _xy(curve: Curve):
    x, y = np.broadcast_arrays(np.asarray(curve.x, dtype=float),
                               np.asarray(curve.y, dtype=float))
    return np.atleast_1d(x), np.atleast_1d(y)


def _limits(ax, plot: Plot) -> None:
    ax.relim()
    ax.autoscale_view()
    if plot.ylim is not None:
        ax.set_ylim(*plot.ylim)


def _log_tick(value, _pos=None) -> str:
    """A decade of a log axis as the live charts write it: ``1``, ``100``, ``0.01``, ``1e-7``."""
    if not value > 0:
        return ""
    if abs(math.log10(value)) < 3:
        return f"{value:g}"
    mantissa, exponent = f"{value:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _log_formatter():
    from matplotlib.ticker import FuncFormatter

    return FuncFormatter(_log_tick)


def chart(plots: Sequence[Plot], description: str, *, height: float | None = None) -> Chart:
    """Draw stacked line plots as a described :class:`Chart`.

    Parameters
    ----------
    plots : sequence of Plot
        One per axes, top to bottom; they share the x axis when all have the
        same x label and scale.
    description : str
        One-line description of the figure in words.
    height : float, optional
        Figure height, inches (default from :func:`new_figure`).

    Returns
    -------
    Chart
        ``Chart.lines`` maps every curve key to its line.

    Raises
    ------
    ValueError
        Duplicate curve keys, an unknown colour, a label without its unit,
        or an empty description.
    """
    if isinstance(plots, Plot):
        plots = [plots]
    description = _one_line(description)
    same_x = len({(p.xlabel, p.xscale) for p in plots}) == 1
    fig, axes = new_figure(len(plots), height=height, sharex=same_x)
    lines = {}
    cursors = []
    for ax, plot in zip(axes, plots):
        ax.set_xscale(plot.xscale)
        ax.set_yscale(plot.yscale)
        for axis, scale in ((ax.xaxis, plot.xscale), (ax.yaxis, plot.yscale)):
            if scale == "log":
                axis.set_major_formatter(_log_formatter())
        for curve in plot.curves:
            if curve.key in lines:
                raise ValueError(f"curve key {curve.key!r} appears twice in one chart")
            x, y = _xy(curve)
            style = dict(color=hex_color(curve.color), label=curve.label)
            if curve.marker:
                style.update(marker=curve.marker, linestyle="none", markersize=7)
            else:
                style.update(linewidth=1.8, linestyle=curve.linestyle if curve.linestyle
                             is not None else DASHED if curve.dashed else "-")
            (lines[curve.key],) = ax.plot(x, y, **style)
        cursors.append(None if plot.cursor is None else ax.axvline(
            plot.cursor, color=COLORS["cursor"], linewidth=0.8, linestyle=":",
            label=plot.cursor_label or "_cursor"))
        finish_axes(ax, plot.xlabel, plot.ylabel)
        _limits(ax, plot)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=True)
    _fit_layout(fig)
    out = Chart(fig, description, lines)
    out._cursors = cursors
    return out
