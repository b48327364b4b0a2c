"""Energy accounting: the damper-loss integral by two independent quadratures.

The stored energy of the joint is ``E = Jm*theta_dot**2/2 + Jl*q_dot**2/2 +
k*twist**2/2`` and, for constant torques,

    E(t) - E(0) = u*(theta - theta0) - load*(q - q0) - integral_0^t c*twist_rate**2

(``docs/conventions.md``). The states come from the exact solution; the loss
integral is computed here from the exact twist rate, never from the balance,
so the balance is a genuine check:

* :func:`simpson_damper_loss` -- the lab's ledger: composite Simpson with an
  even number of intervals no longer than ``h``. Its error falls as ``h**4``.
* :func:`exact_damper_loss` -- composite 10-point Gauss-Legendre on panels
  sized to the twist mode's rates (geometrically growing from the fast rate
  near ``t = 0`` to the slow rate), accurate to about 1e-13 relative.

Both take the twist rate as a callable so they can be used with any motion.
:func:`damper_loss_study` (lesson 5) compares them as Simpson's interval
shrinks.
"""

from __future__ import annotations

import math

import numpy as np

from . import _checks
from .numeric import _ratios

__all__ = ["simpson_damper_loss", "cumulative_damper_loss", "exact_damper_loss", "simpson_intervals",
           "energy_ledger", "QUADRATURE_INTERVALS", "damper_loss_study"]

_GL_ORDER = 10
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(_GL_ORDER)
#: Largest ``|rate| * panel length`` for a Gauss-Legendre panel (of c*x'**2,
#: whose exponents have modulus up to twice the mode's rates).
_PANEL_REACH = 4.0
_CHUNK = 1 << 21  # nodes evaluated per batch, bounds memory
#: Most integrand evaluations one damper-loss call may make (bounds time and memory).
MAX_QUADRATURE_NODES = 50_000_000


def simpson_intervals(t, h):
    """Number of Simpson intervals used on ``[0, t]``: even, each no longer than `h`.

    Parameters
    ----------
    t : float or array_like
        End times, s (>= 0).
    h : float
        Longest interval, s (> 0).

    Returns
    -------
    ndarray of int
        Same shape as `t`; 0 where ``t == 0``.
    """
    t = np.asarray(t, dtype=float)
    # The tiny relative slack keeps 0.1/0.002 at 50 intervals despite rounding.
    n = np.ceil(t / h * (1.0 - 1e-12)).astype(np.int64)
    n += n % 2
    return n


def simpson_damper_loss(c, twist_rate, t, h=0.002):
    """Damper loss ``integral_0^t c*twist_rate(s)**2 ds`` by composite Simpson, J.

    Parameters
    ----------
    c : float
        Coupling damping, N m s/rad (>= 0).
    twist_rate : callable
        ``twist_rate(s) -> ndarray`` in rad/s for an array of times `s` (s).
    t : float or array_like
        Upper limits, s; any shape, >= 0.
    h : float, default 0.002
        Longest interval, s (> 0). Each limit uses the smallest even number of
        equal intervals not longer than `h`.

    Returns
    -------
    float or ndarray
        Loss in J with the shape of `t`.
    """
    c = _checks.nonnegative(c, "c", "N m s/rad")
    h = _checks.positive(h, "quadrature_step", "s")
    t = _checks.times(t)
    out = np.zeros(t.shape)
    if c == 0.0 or t.size == 0:
        return out[()]
    flat_t = t.ravel()
    n_all = simpson_intervals(flat_t, h)
    total = int(n_all.sum()) + n_all.size
    if total > MAX_QUADRATURE_NODES:
        raise ValueError(
            f"quadrature_step (s) = {h!r} is too short for times up to {float(flat_t.max())!r}"
            f" s: Simpson's rule would evaluate {total:,} points (at most "
            f"{MAX_QUADRATURE_NODES:,}); use a longer quadrature_step or fewer/shorter times")
    flat = out.ravel()
    # Group limits that share an interval count: one 2-D evaluation per group.
    for n in np.unique(n_all):
        if n == 0:
            continue
        idx = np.flatnonzero(n_all == n)
        w = np.ones(n + 1)
        w[1:-1:2] = 4.0
        w[2:-1:2] = 2.0
        frac = np.arange(n + 1) / n
        rows = max(1, _CHUNK // (n + 1))
        for start in range(0, idx.size, rows):
            part = idx[start:start + rows]
            tt = flat_t[part]
            nodes = tt[:, None] * frac[None, :]
            f = twist_rate(nodes)
            flat[part] = (f * f) @ w * (tt / (3.0 * n))
    return (c * out)[()]


def cumulative_damper_loss(response, substeps: int = 2):
    """Damper loss from 0 to every instant of an evenly spaced response, J.

    Each grid interval is split into `substeps` Simpson panels of two
    sub-intervals each, evaluated from the exact twist rate, and the panel
    sums are accumulated: one vectorised pass, cheap enough (~0.1 ms for
    1001 instants) to redo on every parameter change.

    Parameters
    ----------
    response : Response
        Exact response on evenly spaced times starting at 0 (shape (n,)).
    substeps : int, default 2
        Simpson panels per grid interval.

    Returns
    -------
    ndarray, shape (n,)
        ``integral_0^t c*twist_rate**2``, J; 0 at ``t = 0``.

    Raises
    ------
    ValueError
        The times are not evenly spaced from 0.
    """
    t = np.asarray(response.t, dtype=float)
    if t.ndim != 1 or t.size < 2 or t[0] != 0.0 or not np.allclose(np.diff(t), t[1] - t[0]):
        raise ValueError("cumulative_damper_loss needs evenly spaced times t (s) from 0")
    c = response.joint.c
    if c == 0.0:
        return np.zeros(t.shape)
    n_panels = 2 * substeps
    fine = np.linspace(0.0, t[-1], (t.size - 1) * n_panels + 1)
    rate = np.asarray(response(fine).twist_rate)
    power = c * rate * rate
    h = fine[1] - fine[0]
    # Simpson on each pair of fine intervals, then summed per grid interval.
    pairs = (power[:-1:2] + 4.0 * power[1::2] + power[2::2]) * (h / 3.0)
    per_interval = pairs.reshape(t.size - 1, substeps).sum(axis=1)
    return np.concatenate([[0.0], np.cumsum(per_interval)])


def _panel_edges(t_max, rates):
    """Panel edges on ``[0, t_max]``: doubling from the fast scale to the slow one."""
    slow, fast = min(rates), max(rates)
    longest = _PANEL_REACH / (2.0 * slow)
    shortest = min(longest, _PANEL_REACH / (2.0 * fast))
    # Geometric part: 0, L, 2L, 4L, ... while the next panel stays <= longest.
    n_geo = int(math.floor(math.log2(longest / shortest))) + 1 if longest > shortest else 1
    geo = np.concatenate([[0.0], shortest * 2.0 ** np.arange(n_geo)])
    geo = geo[geo < t_max]
    start = geo[-1]
    n_uni = int(math.ceil((t_max - start) / longest))
    if n_uni * _GL_ORDER > MAX_QUADRATURE_NODES:
        raise ValueError(
            f"t (s) up to {t_max!r} is too long for the exact damper loss of this joint: "
            f"{n_uni:,} quadrature panels of {longest:.3g} s would be needed (at most "
            f"{MAX_QUADRATURE_NODES // _GL_ORDER:,}); use shorter times")
    uni = start + longest * np.arange(1, n_uni + 1)
    edges = np.concatenate([geo, uni])
    edges[-1] = max(edges[-1], t_max)
    return edges


def _gauss(func, a, b):
    """10-point Gauss-Legendre of `func` over each ``[a_i, b_i]`` (1-D arrays)."""
    out = np.empty(a.shape)
    rows = max(1, _CHUNK // _GL_ORDER)
    for s in range(0, a.size, rows):
        aa, bb = a[s:s + rows], b[s:s + rows]
        half = 0.5 * (bb - aa)
        nodes = (0.5 * (aa + bb))[:, None] + half[:, None] * _GL_NODES[None, :]
        out[s:s + rows] = (func(nodes) @ _GL_WEIGHTS) * half
    return out


def exact_damper_loss(c, twist_rate, t, rates):
    """Damper loss ``integral_0^t c*twist_rate(s)**2 ds`` to near machine precision, J.

    Composite 10-point Gauss-Legendre quadrature. Panels start at the time
    scale of the fastest decay or oscillation and double in length until they
    reach the slowest one, so a stiff overdamped mode costs only a few dozen
    extra panels.

    Parameters
    ----------
    c : float
        Coupling damping, N m s/rad (>= 0).
    twist_rate : callable
        ``twist_rate(s) -> ndarray`` in rad/s for an array of times `s` (s);
        must be smooth (the exact solution is).
    t : float or array_like
        Upper limits, s; any shape, >= 0.
    rates : tuple of float
        ``(slow, fast)`` moduli of the twist mode's exponents, 1/s (> 0).

    Returns
    -------
    float or ndarray
        Loss in J with the shape of `t`.
    """
    c = _checks.nonnegative(c, "c", "N m s/rad")
    t = _checks.times(t)
    if c == 0.0 or t.size == 0 or not np.any(t > 0):
        return np.zeros(t.shape)[()]

    def power(s):
        r = twist_rate(s)
        return r * r

    flat = t.ravel()
    edges = _panel_edges(float(flat.max()), rates)
    cumulative = np.concatenate([[0.0], np.cumsum(_gauss(power, edges[:-1], edges[1:]))])
    k = np.clip(np.searchsorted(edges, flat, side="right") - 1, 0, edges.size - 2)
    start = edges[k]
    partial = _gauss(power, start, flat)  # a zero-length panel gives 0
    return (c * (cumulative[k] + partial)).reshape(t.shape)[()]


def energy_ledger(response):
    """The lab's energy table for a response, as a dict of floats or arrays (J).

    Parameters
    ----------
    response : flexjoint.Response
        Any response from :func:`flexjoint.solve`.

    Returns
    -------
    dict
        ``kinetic_energy``, ``spring_energy``, ``stored_energy``,
        ``initial_energy``, ``motor_work``, ``load_work``, ``damper_loss``
        (Simpson), ``damper_loss_exact`` and ``energy_residual``, each J with
        the shape of ``response.t`` (``initial_energy`` is a float).
    """
    names = ("kinetic_energy", "spring_energy", "stored_energy", "initial_energy",
             "motor_work", "load_work", "damper_loss", "damper_loss_exact",
             "energy_residual")
    from .exact import Response

    if not isinstance(response, Response):
        raise TypeError(f"response must be a flexjoint.Response (from flexjoint.solve), got "
                        f"{type(response).__name__}")
    return {n: getattr(response, n) for n in names}


#: Simpson interval counts of the lesson-5 study (each even, each doubling the last).
QUADRATURE_INTERVALS = (4, 8, 16, 32, 64, 128)


def damper_loss_study(response, intervals=QUADRATURE_INTERVALS) -> dict:
    """Simpson's damper loss against the exact one as the interval shrinks.

    Parameters
    ----------
    response : flexjoint.Response
        The experiment, evaluated at one time ``t`` (s, > 0).
    intervals : sequence of int, default :data:`QUADRATURE_INTERVALS`
        Even numbers of Simpson intervals on ``[0, t]``; the interval is
        ``t / n`` (passed as ``quadrature_step``).

    Returns
    -------
    dict of ndarray, each shape (len(intervals),)
        ``step``, the Simpson interval (s); ``simpson`` and ``exact`` damper
        loss (J); ``residual``, the energy-balance residual with Simpson's
        loss (J); ``ratio``, previous |residual| / this one (``nan`` first).
    """
    if np.ndim(response.t) != 0 or float(response.t) <= 0.0:
        raise ValueError(f"response must be at one time t (s) > 0, got t = {response.t!r}")
    counts = np.asarray(intervals)
    if counts.ndim != 1 or counts.size < 2 or np.any(counts < 2) or np.any(counts % 2):
        raise ValueError(f"intervals must be at least two even counts >= 2, got {intervals!r}")
    t = float(response.t)
    runs = [response.replace(quadrature_step=t / n) for n in counts]
    residual = np.array([float(r.energy_residual) for r in runs])
    return {"step": t / counts.astype(float),
            "simpson": np.array([float(r.damper_loss) for r in runs]),
            "exact": np.array([float(r.damper_loss_exact) for r in runs]),
            "residual": residual, "ratio": _ratios(residual)}
