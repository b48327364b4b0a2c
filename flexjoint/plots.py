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
from typing import NamedTuple, Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .energy import QUADRATURE_INTERVALS, damper_loss_study
from .exact import solve
from .model import Joint
from .numeric import RK4_STEP_COUNTS, fitted_order, rk4_study, simulate, solve_ivp_state
from .presets import preset
from .readouts import fmt, order_bound
from .style import COLORS, DASHED, REGIME_LINESTYLES, hex_color

__all__ = [
    "DPI", "WIDTH", "PANEL_HEIGHT", "Curve", "Plot", "Chart", "chart",
    "new_figure", "finish_axes", "time_grid", "angle_plot", "twist_plot", "torque_plot",
    "modal_plots", "release_chart", "torque_split_chart", "restart_chart",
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
