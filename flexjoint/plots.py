"""Figures of the course: described matplotlib charts that update in place.

Every figure is a :class:`Chart`: a :class:`matplotlib.figure.Figure` (made
without pyplot, so no global figure state is left behind) together with a
one-line ``description`` in words. In a notebook a chart shows as its PNG
followed by its description; the PNG's ``text/plain`` is the description
too, so strict nbval compares the words, not the pixels.

Most charts are declared, not drawn: a list of :class:`Plot` (one per axes,
stacked vertically), each holding :class:`Curve` objects, goes to
:func:`chart`. The same declaration with new data goes to
:meth:`Chart.update`, which changes the lines' data in place; this is what
the live panels of :mod:`flexjoint.widgets` do on every slider move.

Conventions for every figure (``docs/conventions.md``): axis labels carry
their unit in parentheses, every drawn quantity is in the legend, colours
come from :mod:`flexjoint.style` (Okabe-Ito, colour-blind safe).

Importing this module imports matplotlib; ``import flexjoint`` does not.
"""

from __future__ import annotations

import base64
import io
import math
from typing import NamedTuple, Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .energy import QUADRATURE_INTERVALS, damper_loss_study
from .exact import solve
from .frequency import frequency_response
from .identify import identify_ringdown
from .model import Joint
from .numeric import RK4_STEP_COUNTS, fitted_order, rk4_study, simulate, solve_ivp_state
from .piecewise import solve_piecewise
from .presets import preset
from .readouts import fmt, order_bound
from .shaping import residual_vibration, shaper, shaper_sensitivity
from .style import COLORS, DASHED, REGIME_LINESTYLES, hex_color

__all__ = [
    "DPI", "WIDTH", "PANEL_HEIGHT", "Curve", "Plot", "Chart", "chart",
    "new_figure", "finish_axes", "time_grid", "angle_plot", "twist_plot", "torque_plot",
    "modal_plots", "release_chart", "torque_split_chart", "restart_chart",
    "BODE_OMEGA", "bode_omega", "bode_plots", "bode_description", "bode_figure",
    "load_per_motor", "load_per_motor_figure", "ServoMove", "servo_move", "servo_move_figure",
    "ringdown_traces_figure", "ringdown_fit_plot", "ringdown_fit_figure", "decrement_estimate",
    "TAP_SPEED", "ringdown_noise_study", "SHAPER_STYLES", "shaped_step", "settling_time",
    "shaped_steps_figure", "tolerance_band", "SENSITIVITY_RATIOS", "sensitivity_plot",
    "sensitivity_mark", "sensitivity_figure",
]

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
        A key of :data:`flexjoint.style.COLORS` or of
        :data:`flexjoint.style.OKABE_ITO`, or a hex colour.
    dashed : bool, default False
        Draw with :data:`flexjoint.style.DASHED` (reference curves).
    marker : str, optional
        A matplotlib marker (``"o"``) to draw points instead of a line.
    linestyle : str or tuple, optional
        A matplotlib line style that overrides `dashed` (e.g. one of
        :data:`flexjoint.style.REGIME_LINESTYLES`).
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
    ``text/plain`` and ``alt`` text, in the output's metadata, are the
    description) and the description as text.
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
        """The PNG and its description: ``(data, metadata)``, the description also as ``alt``."""
        return ({"image/png": base64.b64encode(self.png()).decode("ascii"),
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


# --- lessons 0-3 ------------------------------------------------------------------
# Building blocks shared by the lessons' static charts and live panels: each
# ``*_plot`` turns a Response (evaluated on a time grid) into one Plot.

def time_grid(duration: float = 1.0, points: int = 501) -> np.ndarray:
    """Evenly spaced times ``0 .. duration`` for the course's charts, s.

    Parameters
    ----------
    duration : float, default 1.0
        Last time, s (> 0).
    points : int, default 501
        Number of samples (2 ms apart for the default one second).

    Returns
    -------
    ndarray, shape (points,)
    """
    if not duration > 0:
        raise ValueError(f"duration (s) must be greater than 0, got {duration!r}")
    return np.linspace(0.0, float(duration), int(points))


def _over_time(r, ylabel: str, cursor, curves) -> Plot:
    """Fields of the Response `r` against its times, as one :class:`Plot`.

    `curves` holds ``(key, legend, field of r, colour, dashed)`` per curve.
    """
    return Plot([Curve(key, label, r.t, getattr(r, field), color, dashed=dashed)
                 for key, label, field, color, dashed in curves],
                "Time (s)", ylabel, cursor=cursor)


def angle_plot(r, *, cursor: float | None = None, mean: bool = True) -> Plot:
    """Motor coordinate and load angle (and optionally the mean angle) against time.

    Parameters
    ----------
    r : flexjoint.Response
        Evaluated on a 1-D time grid, s.
    cursor : float, optional
        Time marked by a dotted vertical line, s.
    mean : bool, default True
        Add the inertia-weighted mean angle alpha as a dashed curve.

    Returns
    -------
    Plot
        Curve keys ``theta``, ``q`` and (if `mean`) ``mean``; angles in rad.
    """
    curves = [("theta", "Motor coordinate θ (joint side)", "theta", "motor", False),
              ("q", "Load angle q", "q", "load", False)]
    if mean:
        curves.append(("mean", "Mean angle α", "mean_angle", "mean", True))
    return _over_time(r, "Angle (rad)", cursor, curves)


def twist_plot(r, *, cursor: float | None = None) -> Plot:
    """Twist and its relative-equilibrium reference against time.

    Parameters
    ----------
    r : flexjoint.Response
        Evaluated on a 1-D time grid, s.
    cursor : float, optional
        Time marked by a dotted vertical line, s.

    Returns
    -------
    Plot
        Curve keys ``twist`` and ``equilibrium`` (dashed); twist in rad.
    """
    return _over_time(r, "Twist (rad)", cursor, [
        ("twist", "Twist δ = θ − q", "twist", "twist", False),
        ("equilibrium", "Relative equilibrium δ_eq", "relative_equilibrium_twist", "reference",
         True)])


def torque_plot(r, *, cursor: float | None = None) -> Plot:
    """Spring, damper and transmitted torque on the load against time.

    Parameters
    ----------
    r : flexjoint.Response
        Evaluated on a 1-D time grid, s.
    cursor : float, optional
        Time marked by a dotted vertical line, s.

    Returns
    -------
    Plot
        Curve keys ``spring``, ``damper``, ``transmitted``; torques in N m.
    """
    return _over_time(r, "Torque on the load (N m)", cursor, [
        ("spring", "Spring kδ", "spring_torque", "spring", False),
        ("damper", "Damper cδ̇", "damper_torque", "loss", True),
        ("transmitted", "Transmitted τs", "transmitted_torque", "stored", False)])


def modal_plots(r, *, cursor: float | None = None) -> list[Plot]:
    """The two coordinates with their mean (top) and the twist about its centre (bottom).

    The mean angle shares the angles' axis and the twist has its own, so a
    running-away alpha never squeezes the twist's oscillation or hides a shift
    of its centre.

    Parameters
    ----------
    r : flexjoint.Response
        Evaluated on a 1-D time grid, s.
    cursor : float, optional
        Time marked by a dotted vertical line, s.

    Returns
    -------
    list of Plot
        Top: keys ``theta``, ``q`` and ``mean`` (alpha, dashed), in rad.
        Bottom: keys ``twist`` and ``equilibrium`` (delta_eq, dashed), in rad.
    """
    return [angle_plot(r, cursor=cursor, mean=True),
            _over_time(r, "Twist (rad)", cursor, [
                ("twist", "Twist δ", "twist", "twist", False),
                ("equilibrium", "Centre of the twist δ_eq", "relative_equilibrium_twist",
                 "reference", True)])]


def release_chart(twist: float = 0.1, k: float = 8.0, *, time: float = 0.1,
                  duration: float = 1.0) -> Chart:
    """The free release: twist (top) and the two angles around the mean (bottom).

    Parameters
    ----------
    twist : float, default 0.1
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``, both at rest).
    k : float, default 8.0
        Stiffness, N m/rad (no damping, default inertias).
    time : float, default 0.1
        Time marked by the cursor, s.
    duration : float, default 1.0
        Length of the response, s.

    Returns
    -------
    Chart
    """
    r = solve(Joint(k=k), time_grid(duration), theta0=twist)
    alpha = float(r.mean_angle[0])
    return chart([twist_plot(r, cursor=time), angle_plot(r, cursor=time)],
                 f"Free release from a {fmt(twist, 3)} rad twist at k = {fmt(k, 1)} N m/rad: "
                 f"the twist swings between ±{fmt(abs(twist), 3)} rad while θ and q move in "
                 f"opposite directions around the fixed mean angle {fmt(alpha, 3)} rad.")


def torque_split_chart(k: float = 8.0, c: float = 0.2, twist: float = 0.1, *,
                       time: float = 0.1, duration: float = 1.0) -> Chart:
    """Spring and damper parts of the transmitted torque in a damped release.

    Parameters
    ----------
    k : float, default 8.0
        Stiffness, N m/rad.
    c : float, default 0.2
        Coupling damping, N m s/rad.
    twist : float, default 0.1
        Initial twist, rad.
    time : float, default 0.1
        Time marked by the cursor, s.
    duration : float, default 1.0
        Length of the response, s.

    Returns
    -------
    Chart
    """
    r = solve(Joint(k=k, c=c), time_grid(duration), theta0=twist)
    at = r(time)
    return chart([torque_plot(r, cursor=time)],
                 f"Damped release (k = {fmt(k, 1)} N m/rad, c = {fmt(c, 2)} N m s/rad): the "
                 f"transmitted torque is the spring part plus the damper part; at t = "
                 f"{fmt(time, 2)} s they are {fmt(at.spring_torque)} and "
                 f"{fmt(at.damper_torque)} N m.")


def restart_chart(load: float = 0.5, k_old: float = 8.0, k_new: float = 16.0, *,
                  c: float = 0.2, duration: float = 1.0) -> Chart:
    """Why an old twist is not an equilibrium after the stiffness changes.

    Both experiments hold `load` with ``u = load`` and start at rest with the
    twist ``load / k_old`` that holds it at `k_old`.

    Parameters
    ----------
    load : float, default 0.5
        Signed load torque, N m (also the motor torque ``u``).
    k_old, k_new : float, default 8.0, 16.0
        Stiffness the initial twist was set for, and the new stiffness, N m/rad.
    c : float, default 0.2
        Coupling damping, N m s/rad.
    duration : float, default 1.0
        Length of the response, s.

    Returns
    -------
    Chart
    """
    t = time_grid(duration)
    old_twist = load / k_old
    held = solve(Joint(k=k_old, c=c), t, theta0=old_twist, u=load, load=load)
    moved = solve(Joint(k=k_new, c=c), t, theta0=old_twist, u=load, load=load)
    return chart([Plot([
        Curve("held", f"k = {fmt(k_old, 0)}: held", t, held.twist, "twist"),
        Curve("moved", f"k = {fmt(k_new, 0)}, same twist", t, moved.twist, "reddish_purple"),
        Curve("new_equilibrium", f"Equilibrium at k = {fmt(k_new, 0)}", t,
              moved.relative_equilibrium_twist, "reference", dashed=True)],
        "Time (s)", "Twist (rad)")],
        f"Starting from the {fmt(old_twist, 4)} rad twist that holds {fmt(load, 2)} N m at "
        f"k = {fmt(k_old, 0)}, the joint stays put; at k = {fmt(k_new, 0)} the same twist "
        f"rings down towards the new equilibrium {fmt(moved.relative_equilibrium_twist, 5)} rad.")


# --- lessons 4-6 (L2) ---
# Lessons 4 (damping regimes), 5 (energy and work) and 6 (numerical check).
# Every builder computes what it draws with flexjoint and writes its one-line
# description from the same numbers.


#: Times the figures of lessons 4 and 5 draw: 0 to 1 s every 1 ms, s.
LESSON_TIMES = np.linspace(0.0, 1.0, 1001)


def damping_cases(joint):
    """The four damping values lesson 4 compares, at the stiffness of `joint`.

    Parameters
    ----------
    joint : flexjoint.Joint
        Its ``k`` (N m/rad) and inertias are kept; ``c`` is replaced.

    Returns
    -------
    list of flexjoint.Joint
        Undamped (``c = 0``), underdamped (the seed's ``c = 0.2`` N m s/rad,
        or ``0.3*c_crit`` when 0.2 is not below critical), critical
        (``c = c_crit``) and overdamped (``c = 2.5*c_crit``), in that order.
    """
    crit = joint.critical_damping
    under = 0.2 if 0.2 < crit else 0.3 * crit
    return [joint.replace(c=c) for c in (0.0, under, crit, 2.5 * crit)]


def _regime_label(joint):
    return f"{joint.regime}, ζ = {fmt(joint.damping_ratio, 2)}"


def _num(value) -> str:
    """A parameter the caller chose, written as briefly as it was given (``8``, ``0.2``)."""
    return f"{float(value):g}"


def damping_regimes_figure(k=8.0, twist=0.1, t=LESSON_TIMES) -> Chart:
    """Lesson 4: one released twist in the four damping regimes, on one axes.

    Parameters
    ----------
    k : float, default 8.0
        Stiffness, N m/rad (course inertias ``Jm = 0.02``, ``Jl = 0.08`` kg m^2).
    twist : float, default 0.1
        Initial twist, rad (``theta0 = twist``, ``q0 = 0``, both at rest, no torques).
    t : array_like, shape (n,), default :data:`LESSON_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Twist (rad) against time (s), one curve per joint of
        :func:`damping_cases`; the curve keys are the regime names.
    """
    joints = damping_cases(Joint(k=k))
    curves = [Curve(j.regime, _regime_label(j), t, solve(j, t, theta0=twist).twist, j.regime,
                    linestyle=REGIME_LINESTYLES[j.regime])
              for j in joints]
    desc = (f"Twist after releasing {_num(twist)} rad at k = {_num(k)} N m/rad with four "
            f"dampers: c = 0 swings forever, c = {fmt(joints[1].c, 3)} N m s/rad swings inside "
            f"a shrinking envelope, the critical c = {fmt(joints[2].c)} N m s/rad returns "
            f"fastest without crossing zero, and c = {fmt(joints[3].c, 3)} N m s/rad creeps "
            f"back more slowly.")
    return chart([Plot(curves, "Time (s)", "Twist (rad)")], desc, height=3.6)


def common_rotation_figure(joint, spin=1.0, twist=0.1, t=LESSON_TIMES) -> Chart:
    """Lesson 4: the damper stops the twist but not the common rotation.

    Top: both sides start at speed `spin` with an initial `twist` and no
    external torque; the two speeds merge but keep turning at `spin`.
    Bottom: the free release (zero initial speeds) settles at its mean angle.

    Parameters
    ----------
    joint : flexjoint.Joint
        Use a damped joint (``c > 0``) to see the settling.
    spin : float, default 1.0
        Initial speed of both inertias, rad/s.
    twist : float, default 0.1
        Initial twist of both experiments, rad (``theta0 = twist``, ``q0 = 0``).
    t : array_like, shape (n,), default :data:`LESSON_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Two stacked plots: speeds (rad/s) and angles (rad) against time (s).
    """
    moving = solve(joint, t, theta0=twist, theta_dot0=spin, q_dot0=spin)
    still = solve(joint, t, theta0=twist)
    speeds = Plot([Curve("theta_dot", "Motor speed θ̇", t, moving.theta_dot, "motor"),
                   Curve("q_dot", "Load speed q̇", t, moving.q_dot, "load"),
                   Curve("mean_speed", "Mean speed α̇", t, moving.mean_speed, "mean",
                         dashed=True)],
                  "Time (s)", "Speed (rad/s)")
    angles = Plot([Curve("theta", "Motor coordinate θ", t, still.theta, "motor"),
                   Curve("q", "Load angle q", t, still.q, "load"),
                   Curve("mean_angle", "Mean angle α", t, still.mean_angle, "mean", dashed=True)],
                  "Time (s)", "Angle (rad)")
    desc = (f"With c = {_num(joint.c)} N m s/rad: top, both sides spun at {_num(spin)} rad/s "
            f"merge and keep turning at {fmt(moving.mean_speed[-1], 3)} rad/s; bottom, the "
            f"free release of {_num(twist)} rad settles with both angles at the mean angle "
            f"{fmt(still.mean_angle[-1])} rad.")
    return chart([speeds, angles], desc)


def stiffness_figure(stiffnesses=(8.0, 32.0), twist=0.1, t=LESSON_TIMES) -> Chart:
    """Lesson 4: a stiffer spring released from the same twist is faster, not smaller.

    Parameters
    ----------
    stiffnesses : pair of float, default (8.0, 32.0)
        The two stiffnesses, N m/rad (undamped, course inertias).
    twist : float, default 0.1
        Initial twist, rad, the same for both.
    t : array_like, shape (n,), default :data:`LESSON_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Top: twist (rad); bottom: spring energy (J); against time (s).
    """
    if len(stiffnesses) != 2:
        raise ValueError(f"stiffnesses (N m/rad) must be two values, got {stiffnesses!r}")
    soft, stiff = (solve(Joint(k=k), t, theta0=twist) for k in stiffnesses)
    names = [f"k = {_num(r.joint.k)} N m/rad" for r in (soft, stiff)]
    twist_plot = Plot([Curve("soft", names[0], t, soft.twist, "twist"),
                       Curve("stiff", names[1], t, stiff.twist, "reddish_purple")],
                      "Time (s)", "Twist (rad)")
    energy_plot = Plot([Curve("soft_energy", names[0], t, soft.spring_energy, "twist"),
                        Curve("stiff_energy", names[1], t, stiff.spring_energy,
                              "reddish_purple")],
                       "Time (s)", "Spring energy (J)")
    desc = (f"Both springs start at {_num(twist)} rad and swing back to the same "
            f"{fmt(max(soft.twist.min(), stiff.twist.min()), 3)} rad, but the stiffer "
            f"one at {fmt(stiff.joint.natural_frequency_hz, 3)} Hz instead of "
            f"{fmt(soft.joint.natural_frequency_hz, 3)} Hz, starting with "
            f"{fmt(stiff.initial_energy, 3)} J of spring energy instead of "
            f"{fmt(soft.initial_energy, 3)} J.")
    return chart([twist_plot, energy_plot], desc)


#: Ledger entries drawn by :func:`energy_ledger_figure`: (field, legend, colour).
LEDGER_CURVES = (
    ("kinetic_energy", "kinetic", "kinetic"),
    ("spring_energy", "spring", "spring"),
    ("damper_loss", "damper loss", "loss"),
    ("motor_work", "motor work", "motor_work"),
    ("load_work", "signed load work", "load_work"),
)


#: Names of the ledger curves in a figure's description.
_LEDGER_NAMES = {"kinetic_energy": "kinetic energy", "spring_energy": "spring energy",
                 "damper_loss": "damper loss", "motor_work": "motor work",
                 "load_work": "signed load work", "balance": "dashed balance"}
#: A ledger curve whose largest magnitude is below this share of the largest
#: curve's is described as lying along 0 J.
_NEAR_ZERO = 0.01


def ledger_plot(response, cursor=None) -> Plot:
    """The energy ledger of `response` over its times, as a :class:`Plot`.

    Parameters
    ----------
    response : flexjoint.Response
        Evaluated at a 1-D array of times, s.
    cursor : float, optional
        Replay time to mark, s.

    Returns
    -------
    Plot
        Curves keyed by the :data:`LEDGER_CURVES` fields (J) plus ``"balance"``:
        stored energy + damper loss + signed load work - motor work, which
        the ledger says stays equal to the initial energy (dashed).
    """
    t = response.t
    curves = [Curve(key, label, t, getattr(response, key), color)
              for key, label, color in LEDGER_CURVES]
    balance = (response.stored_energy + response.damper_loss + response.load_work
               - response.motor_work)
    curves.append(Curve("balance", "stored + loss + load work − motor work", t, balance,
                        "black", dashed=True))
    return Plot(curves, "Time (s)", "Energy (J)", cursor=cursor)


def energy_ledger_figure(response, cursor=None) -> Chart:
    """Lesson 5: every entry of the energy ledger against time, and its balance.

    Parameters
    ----------
    response : flexjoint.Response
        Evaluated at a 1-D array of times, s (e.g. :data:`LESSON_TIMES`).
    cursor : float, optional
        A time to mark, s.

    Returns
    -------
    Chart
        One plot, energy (J) against time (s); see :func:`ledger_plot`.
    """
    plot = ledger_plot(response, cursor)
    end = response(float(response.t[-1]))
    desc = (f"Energy ledger over {fmt(end.t, 1)} s for c = {_num(response.joint.c)} N m s/rad, "
            f"u = {_num(response.u)} N m, τl = {_num(response.load)} N m: at the end the joint "
            f"stores {fmt(end.stored_energy)} J, the damper has taken {fmt(end.damper_loss)} J, "
            f"the motor has done {fmt(end.motor_work)} J and the signed load work is "
            f"{fmt(end.load_work)} J; the dashed balance stays at the initial "
            f"{fmt(end.initial_energy)} J.")
    # Curves that never leave the neighbourhood of 0 J lie on top of each other: say so.
    peaks = {c.key: float(np.max(np.abs(np.asarray(c.y, dtype=float)))) for c in plot.curves}
    near = _NEAR_ZERO * max(peaks.values())
    flat = [c.key for c in plot.curves if peaks[c.key] <= near]
    if len(flat) > 1:
        names = [_LEDGER_NAMES[key] for key in flat]
        largest = max(peaks[key] for key in flat)
        where = "are zero" if largest == 0.0 else f"stay within {fmt(largest)} J of zero"
        desc += (f" The {', '.join(names[:-1])} and {names[-1]} {where} throughout, so their "
                 f"curves overlap along 0 J.")
    return chart([plot], desc, height=3.8)


def _order_reference(x, y, order=4):
    """``y`` of a line of slope `order` on log-log axes through the smallest-x point."""
    x = np.asarray(x, dtype=float)
    i = int(np.argmin(x))
    return abs(y[i]) * (x / x[i]) ** order


def damper_loss_convergence_figure(response, intervals=QUADRATURE_INTERVALS) -> Chart:
    """Lesson 5: the energy residual against the Simpson interval, log-log.

    Parameters
    ----------
    response : flexjoint.Response
        At one time, s (e.g. the damped preset at 0.1 s).
    intervals : sequence of int, default :data:`flexjoint.energy.QUADRATURE_INTERVALS`
        Even Simpson interval counts on ``[0, t]``.

    Returns
    -------
    Chart
        |residual| and |Simpson - exact loss| (J) against the interval (s) on
        log-log axes, with a dashed slope-4 reference.
    """
    study = damper_loss_study(response, intervals)
    h = study["step"]
    curves = [Curve("residual", "|energy residual|", h, np.abs(study["residual"]), "stored",
                    marker="o"),
              Curve("error", "|Simpson − exact loss|", h,
                    np.abs(study["simpson"] - study["exact"]), "loss", marker="x"),
              Curve("slope4", "slope 4", h, _order_reference(h, study["residual"]), "black",
                    dashed=True)]
    desc = (f"Energy residual at t = {fmt(response.t, 3)} s against the Simpson interval on "
            f"log-log axes: it falls along a slope of {fmt(fitted_order(h, study['residual']), 2)}"
            f" (the last halving divides it by {fmt(study['ratio'][-1], 1)}) and matches the "
            f"Simpson-minus-exact loss error point for point.")
    return chart([Plot(curves, "Simpson interval h (s)", "Error (J)", xscale="log",
                       yscale="log")], desc, height=3.4)


def rk4_convergence_figure(joint, duration=0.1, counts=RK4_STEP_COUNTS, **initial) -> Chart:
    """Lesson 6: RK4's error against its step on log-log axes.

    Parameters
    ----------
    joint : flexjoint.Joint
    duration : float, default 0.1
        End time, s.
    counts : sequence of int, default :data:`flexjoint.numeric.RK4_STEP_COUNTS`
        Numbers of RK4 steps over `duration`.
    **initial
        Initial state and torques, as for :func:`flexjoint.simulate`.

    Returns
    -------
    Chart
        Twist and load-angle errors at `duration` (rad) against the step (s),
        with a dashed slope-4 reference.
    """
    study = rk4_study(joint, duration, counts, **initial)
    h = study["step"]
    curves = [Curve("twist_error", "twist error", h, study["twist_error"], "twist", marker="o"),
              Curve("q_error", "load angle error", h, study["q_error"], "load", marker="x"),
              Curve("slope4", "slope 4", h, _order_reference(h, study["twist_error"]), "black",
                    dashed=True)]
    desc = (f"RK4 error at t = {_num(duration)} s against the exact solution, on log-log axes: "
            f"the twist error falls along a slope of "
            f"{fmt(fitted_order(h, study['twist_error']), 2)}, and the last halving of the "
            f"step divides it by {fmt(study['ratio'][-1], 1)} (fourth order predicts 16).")
    return chart([Plot(curves, "RK4 step h (s)", f"Error at {_num(duration)} s (rad)",
                       xscale="log", yscale="log")], desc, height=3.4)


def agreement_figure(preset_name="damped", duration=1.0, h=1e-4) -> Chart:
    """Lesson 6: RK4, scipy's solve_ivp and the exact twist of one preset.

    Parameters
    ----------
    preset_name : str, default "damped"
        A key of :data:`flexjoint.PRESETS`.
    duration : float, default 1.0
        End time, s (a whole number of steps `h`).
    h : float, default 1e-4
        RK4 step, s.

    Returns
    -------
    Chart
        Top: the exact twist (rad) with RK4 and solve_ivp points; bottom: the
        largest |RK4 - exact| and |solve_ivp - exact| twist so far (rad), log scale.
    """
    p = preset(preset_name)
    initial = dict(theta0=p.twist, u=p.u, load=p.load)
    rk4 = simulate(p.joint, duration, h=h, **initial)
    t = rk4.t
    exact = p.solve(t)
    ivp = solve_ivp_state(p.joint, t, **initial)
    ivp_twist = ivp[0] - ivp[1]
    every = max(1, (t.size - 1) // 40)
    # Largest difference so far: a readable envelope of round-off-sized noise.
    worst_rk4 = np.maximum.accumulate(np.abs(rk4.twist - exact.twist))
    worst_ivp = np.maximum.accumulate(np.abs(ivp_twist - exact.twist))
    later = t >= 10 * h
    top = Plot([Curve("exact", "exact", t, exact.twist, "twist"),
                Curve("rk4", "RK4", t[::every], rk4.twist[::every], "load", marker="o"),
                Curve("ivp", "solve_ivp", t[::every], ivp_twist[::every], "mean", marker="x")],
               "Time (s)", "Twist (rad)")
    bottom = Plot([Curve("d_rk4", "RK4", t[later], worst_rk4[later], "load"),
                   Curve("d_ivp", "solve_ivp", t[later], worst_ivp[later], "mean")],
                  "Time (s)", "Largest |difference| (rad)", yscale="log")
    desc = (f"{p.title} over {_num(duration)} s: RK4 with h = {_num(h)} s and scipy's "
            f"solve_ivp lie on the exact twist (top); the largest differences so far (bottom) "
            f"stay {order_bound(worst_rk4[-1])} rad and {order_bound(worst_ivp[-1])} rad.")
    return chart([top, bottom], desc)


# --- lessons 8-10 ---
# Lessons 8 (what the encoder sees), 9 (identifying the joint from a ring-down) and
# 10 (moving without ringing). The builders compute with the frequency response, the
# piecewise solver, the ring-down fit and the shapers of the core; each description
# quotes the numbers the builder computed.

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
    return f"k = {_num(joint.k)} N m/rad, c = {_num(joint.c)} N m s/rad"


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
            f"{fmt(joint.natural_frequency, 3)} rad/s; q/u shares the peak but has no dip. "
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


def load_per_motor(joint, omega) -> np.ndarray:
    """``|q/theta|``: how far the load moves per radian of motor motion, at each frequency.

    Parameters
    ----------
    joint : flexjoint.Joint
    omega : array_like
        Angular frequencies, rad/s (> 0).

    Returns
    -------
    ndarray
        ``|G_q / G_theta|`` of :func:`flexjoint.frequency_response`, rad/rad,
        which is ``|(c s + k) / (Jl s**2 + c s + k)|`` at ``s = j omega``.
    """
    fr = frequency_response(joint, omega)
    return np.abs(fr.q / fr.theta)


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
    curves = [Curve(f"c{i}", f"c = {_num(j.c)} N m s/rad", w, load_per_motor(j, w), color)
              for i, (j, color) in enumerate(zip(joints, _DAMPING_COLORS))]
    curves.append(Curve("follows", "load follows the motor: |q/θ| = 1", w, 1.0, "black",
                        dashed=True))
    peaks = [fmt(float(load_per_motor(j, wa)), 2) for j in joints]
    desc = (f"Load angle per motor angle at k = {_num(k)} N m/rad: about 1 well below the "
            f"antiresonance ωa = {fmt(wa, 3)} rad/s (dotted), where it rises to "
            f"{', '.join(peaks[:-1])} and {peaks[-1]} for c = "
            f"{', '.join(_num(c) for c in dampings[:-1])} and {_num(dampings[-1])} N m s/rad; "
            f"above ωa the load falls behind the motor.")
    return chart([Plot(curves, "Frequency ω (rad/s)", "Load per motor motion |q/θ| (rad/rad)",
                       xscale="log", yscale="log", cursor=wa,
                       cursor_label="antiresonance ωa")], desc, height=3.8)


class ServoMove(NamedTuple):
    """A move of the motor along a planned path, held exactly by an ideal servo.

    Made by :func:`servo_move`.

    Attributes
    ----------
    joint : flexjoint.Joint
    distance : float
        Motor travel, rad.
    duration : float
        Time the motor takes, s; it stays at `distance` afterwards.
    t : ndarray, shape (n,)
        Times, s.
    theta, q, twist : ndarray, shape (n,)
        Motor coordinate (the planned path), load angle and twist, rad.
    theta_ddot : ndarray, shape (n,)
        The planned motor acceleration, rad/s^2.
    torque : ndarray, shape (n,)
        Motor torque the servo must apply, ``Jm theta_ddot + k twist + c twist_rate``, N m.
    """

    joint: object
    distance: float
    duration: float
    t: np.ndarray
    theta: np.ndarray
    q: np.ndarray
    twist: np.ndarray
    theta_ddot: np.ndarray
    torque: np.ndarray


def servo_move(joint, distance=0.5, duration=0.3, t=None) -> ServoMove:
    """The load behind a motor that follows a rest-to-rest path exactly.

    The motor accelerates at ``a = 4 distance / duration**2`` for half the
    move, brakes at ``-a`` for the other half and then stands still at
    `distance`: an ideal (infinitely stiff) position servo on the motor
    encoder makes ``theta`` follow this path whatever the spring does. The
    load then hangs on the spring alone, ``Jl q'' = k (theta - q) + c
    (theta' - q')``, so the twist obeys ``Jl twist'' + c twist' + k twist =
    Jl theta''``: the twist equation of a joint whose reduced inertia is
    ``Jl`` (two inertias of ``2 Jl``) under the torque ``2 Jl theta''``,
    which :func:`flexjoint.solve_piecewise` solves exactly, segment by
    segment.

    Parameters
    ----------
    joint : flexjoint.Joint
        Its ``k``, ``c``, ``Jm`` and ``Jl``; ``Jm`` only sets the servo's torque.
    distance : float, default 0.5
        Motor travel, rad.
    duration : float, default 0.3
        Length of the move, s (> 0).
    t : array_like, shape (n,), optional
        Times, s (default 0 to 1.5 s every 1 ms).

    Returns
    -------
    ServoMove
    """
    duration = float(duration)
    if not duration > 0.0:
        raise ValueError(f"duration (s) must be greater than 0, got {duration!r}")
    t = np.linspace(0.0, 1.5, 1501) if t is None else np.asarray(t, dtype=float)
    a = 4.0 * float(distance) / duration ** 2
    half = duration / 2.0
    theta = np.where(t < half, 0.5 * a * t ** 2,
                     np.where(t < duration, distance - 0.5 * a * (duration - t) ** 2, distance))
    theta_ddot = np.where(t < half, a, np.where(t < duration, -a, 0.0))
    held = joint.replace(Jm=2.0 * joint.Jl, Jl=2.0 * joint.Jl)   # reduced inertia Jl
    r = solve_piecewise(held, t, [(0.0, 2.0 * joint.Jl * a), (half, -2.0 * joint.Jl * a),
                                  (duration, 0.0)])
    twist = np.asarray(r.twist)
    torque = joint.Jm * theta_ddot + joint.k * twist + joint.c * np.asarray(r.twist_rate)
    return ServoMove(joint, float(distance), duration, t, theta, theta - twist, twist,
                     theta_ddot, torque)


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
    desc = (f"A motor servo moves θ by {_num(move.distance)} rad in {_num(T)} s and holds it: "
            f"the encoder reads the target from {_num(T)} s on, while the load still swings up "
            f"to {fmt(np.degrees(swing), 1)}° about it {ring} and the servo's torque swings "
            f"with it.")
    return chart([angles, torque], desc)


def ringdown_traces_figure(t, theta, q, *, Jm=0.02, Jl=0.08) -> Chart:
    """Lesson 9: what the two encoders record in a ring-down, and their difference.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, s.
    theta, q : array_like, shape (n,)
        Measured motor coordinate and load angle, rad.
    Jm, Jl : float, default 0.02, 0.08
        Inertias, kg m^2 (for the mean angle).

    Returns
    -------
    Chart
        Top: ``theta``, ``q`` and their mean angle (dashed), rad; bottom: the
        twist ``theta - q``, rad; against time (s).
    """
    t = np.asarray(t, dtype=float)
    theta, q = np.asarray(theta, dtype=float), np.asarray(q, dtype=float)
    alpha = (Jm * theta + Jl * q) / (Jm + Jl)
    twist = theta - q
    slope = float(np.polyfit(t, alpha, 1)[0])
    angles = Plot([Curve("theta", "Motor encoder θ", t, theta, "motor"),
                   Curve("q", "Load encoder q", t, q, "load"),
                   Curve("mean", "Mean angle α", t, alpha, "mean", dashed=True)],
                  "Time (s)", "Angle (rad)")
    twist_plot = Plot([Curve("twist", "Twist δ = θ − q", t, twist, "twist")],
                      "Time (s)", "Twist (rad)")
    desc = (f"Both encoders climb with the mean angle, which turns at {fmt(slope, 3)} rad/s, "
            f"and the swing rides on that ramp; their difference, the twist, swings about "
            f"{fmt(float(np.mean(twist[t >= 0.8 * t[-1]])), 3)} rad and dies away within "
            f"{fmt(float(t[-1]), 1)} s.")
    return chart([angles, twist_plot], desc)


def _envelope(fit, t):
    sigma = fit.zeta * fit.natural_frequency
    return fit.amplitude * np.exp(-sigma * (np.asarray(t, dtype=float) - fit.t0))


def ringdown_fit_plot(t, twist, fit=None) -> Plot:
    """A measured twist with its fitted decay, envelope and the turning points used.

    Parameters
    ----------
    t, twist : array_like, shape (n,)
        Sample times (s) and measured twist (rad).
    fit : flexjoint.RingdownFit, optional
        The fit of this trace; without it the fit's curves are empty (a
        live panel keeps its curve keys when a fit is refused).

    Returns
    -------
    Plot
        Curve keys ``measured``, ``fit`` (dashed), ``upper`` and ``lower``
        (the envelope ``offset +- A exp(-sigma t)``, dashed) and ``turns``
        (markers); twist in rad against time in s.
    """
    t, twist = np.asarray(t, dtype=float), np.asarray(twist, dtype=float)
    empty = np.empty(0)
    if fit is None:
        fitted = upper = lower = tx = ty = empty
        ft = empty
    else:
        ft = t
        fitted = fit.decay(t)
        env = _envelope(fit, t)
        upper, lower = fit.offset + env, fit.offset - env
        tx, ty = t[fit.peaks], twist[fit.peaks]
    return Plot([Curve("measured", "measured twist", t, twist, "twist"),
                 Curve("fit", "least-squares decay", ft, fitted, "black", dashed=True),
                 Curve("upper", "envelope offset + A e^(−σt)", ft, upper, "vermillion",
                       linestyle=(0, (1.5, 1.5))),
                 Curve("lower", "envelope offset − A e^(−σt)", ft, lower, "vermillion",
                       linestyle=(0, (1.5, 1.5))),
                 Curve("turns", "turning points used", tx, ty, "reddish_purple", marker="o")],
                "Time (s)", "Twist (rad)")


def ringdown_fit_figure(t, twist, fit) -> Chart:
    """Lesson 9: the least-squares decay of :func:`flexjoint.identify_ringdown` on a trace.

    Parameters
    ----------
    t, twist : array_like, shape (n,)
        Sample times (s) and measured twist (rad), the trace `fit` was made from.
    fit : flexjoint.RingdownFit

    Returns
    -------
    Chart
        See :func:`ringdown_fit_plot`.
    """
    desc = (f"The measured twist with the least-squares decay through every sample: "
            f"k = {fmt(fit.k, 3)} N m/rad, c = {fmt(fit.c, 4)} N m s/rad (ζ = "
            f"{fmt(fit.zeta, 4)}), inside the envelope A e^(−σt) with σ = "
            f"{fmt(fit.zeta * fit.natural_frequency, 3)} 1/s; the {fit.n_peaks} marked turning "
            f"points gave the starting log decrement.")
    return chart([ringdown_fit_plot(t, twist, fit)], desc, height=3.8)


def decrement_estimate(log_decrement, damped_frequency, reduced_inertia):
    """Stiffness and damping from a log decrement and a damped frequency (the hand method).

    ``zeta = delta / sqrt(4 pi**2 + delta**2)`` inverts ``delta = 2 pi zeta /
    sqrt(1 - zeta**2)``; then ``omega_n = omega_d / sqrt(1 - zeta**2)``,
    ``k = mu omega_n**2`` and ``c = 2 zeta sqrt(k mu)``.

    Parameters
    ----------
    log_decrement : float
        ``ln`` of the ratio of two peaks one damped period apart, dimensionless.
    damped_frequency : float
        ``2 pi / Td``, rad/s.
    reduced_inertia : float
        ``mu = Jm Jl / (Jm + Jl)``, kg m^2.

    Returns
    -------
    (float, float)
        ``k`` (N m/rad) and ``c`` (N m s/rad).
    """
    delta = float(log_decrement)
    zeta = delta / math.sqrt(4.0 * math.pi ** 2 + delta ** 2)
    wn = float(damped_frequency) / math.sqrt(1.0 - zeta ** 2)
    k = reduced_inertia * wn ** 2
    return k, 2.0 * zeta * math.sqrt(k * reduced_inertia)


#: A tap on the load: the load's speed just after it, rad/s (lesson 9's ring-down).
TAP_SPEED = 2.0


def ringdown_noise_study(joint, noise_levels, *, t=None, draws=20, seed=0,
                         tap_speed=TAP_SPEED) -> dict:
    """How the identified stiffness and damping degrade as encoder noise grows.

    For each noise level, `draws` tap tests (the joint at rest, the load
    struck to `tap_speed`) are measured by two encoders that each add
    Gaussian noise of that standard deviation; the twist ``theta - q`` goes
    to :func:`flexjoint.identify_ringdown`. The noise comes from
    ``numpy.random.default_rng(seed + i)`` for draw ``i``: the same numbers
    at every level, scaled.

    Parameters
    ----------
    joint : flexjoint.Joint
        The true joint.
    noise_levels : sequence of float
        Standard deviation of each encoder's noise, rad (>= 0).
    t : array_like, shape (n,), optional
        Sample times, s (default 0 to 1 s at 1 kHz).
    draws : int, default 20
        Noisy traces per level.
    seed : int, default 0
        First seed of the noise generators.
    tap_speed : float, default :data:`TAP_SPEED`
        Load speed just after the tap, rad/s.

    Returns
    -------
    dict of ndarray
        ``noise`` (rad); ``refused`` (how many traces the fit refused);
        root-mean-square relative errors (dimensionless) of the accepted
        fits, ``nan`` when all were refused: ``k_hand`` and ``c_hand`` (the
        log decrement and spacing of the turning points alone,
        :func:`decrement_estimate`), ``k_fit`` and ``c_fit`` (the
        least-squares fit).
    """
    t = np.linspace(0.0, 1.0, 1001) if t is None else np.asarray(t, dtype=float)
    true = solve(joint, t, q_dot0=tap_speed)
    mu = joint.reduced_inertia
    noise = [np.random.default_rng(seed + i).standard_normal((2, t.size)) for i in range(draws)]
    rows = []
    for level in noise_levels:
        errors, refused = [], 0
        for n in noise:
            twist = (true.theta + level * n[0]) - (true.q + level * n[1])
            try:
                fit = identify_ringdown(t, twist, Jm=joint.Jm, Jl=joint.Jl)
            except ValueError:
                refused += 1
                continue
            k_hand, c_hand = decrement_estimate(fit.log_decrement_initial,
                                                fit.damped_frequency_initial, mu)
            errors.append([k_hand / joint.k - 1, c_hand / joint.c - 1,
                           fit.k / joint.k - 1, fit.c / joint.c - 1])
        rms = (np.sqrt(np.mean(np.square(errors), axis=0)) if errors
               else np.full(4, np.nan))
        rows.append([float(level), refused, *rms])
    cols = np.array(rows, dtype=float).T
    return {"noise": cols[0], "refused": cols[1].astype(int), "k_hand": cols[2],
            "c_hand": cols[3], "k_fit": cols[4], "c_fit": cols[5]}


#: How lessons 10's figures draw each shaper: (legend, colour, line style).
SHAPER_STYLES = {"none": ("plain step", "reddish_purple", "-"),
                 "zv": ("ZV", "blue", "-"),
                 "zvd": ("ZVD", "bluish_green", (0, (7, 2.5)))}


def shaped_step(joint, kind, u=1.0) -> list:
    """The torque segments of a step of `u`, plain or shaped for `joint`.

    Parameters
    ----------
    joint : flexjoint.Joint
        The joint the shaper is designed for.
    kind : {"none", "zv", "zvd"}
        ``"none"`` is the plain step.
    u : float, default 1.0
        Size of the step, N m.

    Returns
    -------
    list of (float, float)
        ``(start s, torque N m)`` for :func:`flexjoint.solve_piecewise`.
    """
    if kind == "none":
        return [(0.0, float(u))]
    return shaper(joint, kind).shape_step(u)


def settling_time(t, twist, equilibrium, band=0.05) -> float:
    """When the twist enters, for good, a band of ``+-band*|equilibrium|`` about it, s.

    Parameters
    ----------
    t, twist : array_like, shape (n,)
        Times (s) and twist (rad).
    equilibrium : float
        The twist it settles to, rad (not 0).
    band : float, default 0.05
        Half-width of the band as a share of ``|equilibrium|``.

    Returns
    -------
    float
        The first sample time after the last one outside the band, s (``t[0]``
        if it never leaves it, ``inf`` if it is still outside at the end).
    """
    t, twist = np.asarray(t, dtype=float), np.asarray(twist, dtype=float)
    outside = np.flatnonzero(np.abs(twist - equilibrium) > band * abs(equilibrium))
    if outside.size == 0:
        return float(t[0])
    last = int(outside[-1])
    return float(t[last + 1]) if last + 1 < t.size else math.inf


#: A residual vibration below this, rad, is rounding: described as no ringing.
_NO_RINGING = 1e-12


def shaped_steps_figure(joint, u=1.0, kinds=("none", "zv", "zvd"), t=LESSON_TIMES) -> Chart:
    """Lesson 10: the twist after a plain and a shaped torque step, and the torques.

    Parameters
    ----------
    joint : flexjoint.Joint
        Underdamped; the shapers are designed for it and drive it.
    u : float, default 1.0
        Size of the step, N m.
    kinds : sequence of {"none", "zv", "zvd"}, default all three
        Which commands to draw.
    t : array_like, shape (n,), default :data:`LESSON_TIMES`
        Times, s.

    Returns
    -------
    Chart
        Top: the twist of each command (keys ``twist_<kind>``) and the dashed
        equilibrium twist, rad; bottom: the torques (``torque_<kind>``), N m;
        against time (s).
    """
    twists, torques, said = [], [], []
    for kind in kinds:
        label, color, style = SHAPER_STYLES[kind]
        segments = shaped_step(joint, kind, u)
        r = solve_piecewise(joint, t, segments)
        twists.append(Curve(f"twist_{kind}", label, t, r.twist, color, linestyle=style))
        torques.append(Curve(f"torque_{kind}", label, t, r.u, color, linestyle=style))
        R = residual_vibration(joint, segments)
        left = f"{fmt(R, 4)} rad of ringing" if R >= _NO_RINGING else "no ringing"
        said.append(f"the plain step leaves {left}" if kind == "none" else
                    f"{label}, complete at {fmt(segments[-1][0], 4)} s, leaves {left}")
        eq = float(r.relative_equilibrium_twist[-1])
    twists.append(Curve("equilibrium", "equilibrium twist", t, eq, "reference", dashed=True))
    desc = (f"Twist after a {_num(u)} N m torque step at k = {_num(joint.k)} N m/rad, c = "
            f"{_num(joint.c)} N m s/rad (top) and the torques (bottom): about the equilibrium "
            f"{fmt(eq, 4)} rad, {'; '.join(said)}.")
    return chart([Plot(twists, "Time (s)", "Twist (rad)"),
                  Plot(torques, "Time (s)", "Motor torque u (N m)")], desc)


def tolerance_band(ratios, values, limit=0.05):
    """The run of stiffness ratios around 1 over which a sensitivity stays within `limit`.

    Parameters
    ----------
    ratios : array_like, shape (n,)
        Increasing true-over-assumed stiffness ratios, dimensionless.
    values : array_like, shape (n,)
        Residual vibration relative to the plain step at each ratio.
    limit : float, default 0.05
        Largest acceptable relative vibration.

    Returns
    -------
    (float, float)
        The smallest and largest ratio of the contiguous run within `limit`
        that contains the ratio nearest 1.

    Raises
    ------
    ValueError
        The value nearest ratio 1 is already above `limit`.
    """
    r, v = np.asarray(ratios, dtype=float), np.asarray(values, dtype=float)
    i = int(np.argmin(np.abs(r - 1.0)))
    if v[i] > limit:
        raise ValueError(f"values exceed limit {limit} at the ratio nearest 1 ({r[i]!r})")
    lo = hi = i
    while lo > 0 and v[lo - 1] <= limit:
        lo -= 1
    while hi < r.size - 1 and v[hi + 1] <= limit:
        hi += 1
    return float(r[lo]), float(r[hi])


#: True-over-assumed stiffness ratios of lesson 10's sensitivity figure.
SENSITIVITY_RATIOS = np.linspace(0.4, 1.8, 281)


def sensitivity_plot(joint, ratios=SENSITIVITY_RATIOS, *, limit=0.05, against="ratio",
                     mark=None) -> Plot:
    """Residual vibration of ZV and ZVD relative to the plain step, against the stiffness error.

    Parameters
    ----------
    joint : flexjoint.Joint
        The joint the shapers are designed for (the assumed one).
    ratios : array_like, default :data:`SENSITIVITY_RATIOS`
        True over assumed stiffness, dimensionless (every true joint
        underdamped).
    limit : float, default 0.05
        A tolerance drawn as a dashed line, as a share of the plain step's vibration.
    against : {"ratio", "stiffness"}, default "ratio"
        The x axis: the ratio itself, or the true stiffness ``ratio * joint.k``
        (N m/rad) with short labels that fit a small live chart.
    mark : (float, float), optional
        A point ``(x, relative vibration)`` to mark, `x` in the unit of the x
        axis (a live panel's current setting).

    Returns
    -------
    Plot
        Keys ``zv``, ``zvd`` (in % of the plain step), ``limit`` and, with
        `mark`, ``now``.
    """
    if against not in ("ratio", "stiffness"):
        raise ValueError(f"against must be 'ratio' or 'stiffness', got {against!r}")
    r = np.asarray(ratios, dtype=float)
    x = r if against == "ratio" else r * joint.k
    curves = [Curve(kind, f"{SHAPER_STYLES[kind][0]} shaper", x,
                    100.0 * shaper_sensitivity(joint, kind, r), SHAPER_STYLES[kind][1],
                    linestyle=SHAPER_STYLES[kind][2]) for kind in ("zv", "zvd")]
    curves.append(Curve("limit", f"{_num(100 * limit)} % of the plain step's", x,
                        100.0 * limit, "vermillion", dashed=True))
    if mark is not None:
        curves.append(sensitivity_mark(*mark))
    if against == "ratio":
        return Plot(curves, "True / assumed stiffness (ratio)",
                    "Residual vibration (% of plain step)")
    return Plot(curves, "True stiffness k (N m/rad)", "Vibration (%)")


def sensitivity_mark(x, value) -> Curve:
    """The marker of one setting on :func:`sensitivity_plot`.

    Parameters
    ----------
    x : float
        Where on the x axis: the stiffness ratio (dimensionless) or the true
        stiffness (N m/rad), as the plot's `against`.
    value : float
        Residual vibration relative to the plain step, as a share (drawn in %).

    Returns
    -------
    Curve
        Key ``now``.
    """
    return Curve("now", "this setting", float(x), 100.0 * float(value), "black", marker="o")


def sensitivity_figure(joint, ratios=SENSITIVITY_RATIOS, limit=0.05) -> Chart:
    """Lesson 10: how much vibration ZV and ZVD leave when the stiffness is wrong.

    Parameters
    ----------
    joint : flexjoint.Joint
        The joint the shapers are designed for.
    ratios : array_like, default :data:`SENSITIVITY_RATIOS`
        True over assumed stiffness, increasing, dimensionless.
    limit : float, default 0.05
        The tolerance drawn and quoted, as a share of the plain step's vibration.

    Returns
    -------
    Chart
        See :func:`sensitivity_plot`.
    """
    plot = sensitivity_plot(joint, ratios, limit=limit)
    bands = {c.key: tolerance_band(c.x, np.asarray(c.y) / 100.0, limit)
             for c in plot.curves if c.key in ("zv", "zvd")}
    desc = (f"Residual vibration of a shaped step relative to the plain step when the true "
            f"stiffness differs from the assumed {_num(joint.k)} N m/rad: both vanish at ratio "
            f"1; ZV stays below {_num(100 * limit)} % from {fmt(bands['zv'][0], 3)} to "
            f"{fmt(bands['zv'][1], 3)}, ZVD from {fmt(bands['zvd'][0], 3)} to "
            f"{fmt(bands['zvd'][1], 3)}.")
    return chart([plot], desc, height=3.8)
