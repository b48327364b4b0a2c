"""The damper-loss integral ``integral_0^t c*twist_rate(s)**2 ds`` by two independent quadratures.

Used by :class:`flexjoint.Response` (its ``damper_loss`` and
``damper_loss_exact``) and by :mod:`flexjoint.core.energy`; both take the twist
rate as a callable so they work for any motion:

* :func:`simpson_damper_loss` -- the lab's ledger: composite Simpson with an
  even number of intervals no longer than ``h``. Its error falls as ``h**4``.
* :func:`exact_damper_loss` -- composite 10-point Gauss-Legendre on panels
  sized to the twist mode's rates (geometrically growing from the fast rate
  near ``t = 0`` to the slow rate), accurate to about 1e-13 relative.

Units and signs: ``docs/conventions.md``.
"""

from __future__ import annotations

import math

import numpy as np

from . import validate

__all__ = ["simpson_damper_loss", "exact_damper_loss", "simpson_intervals", "MAX_QUADRATURE_NODES"]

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
    c = validate.nonnegative(c, "c", "N m s/rad")
    h = validate.positive(h, "quadrature_step", "s")
    t = validate.times(t)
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
    c = validate.nonnegative(c, "c", "N m s/rad")
    t = validate.times(t)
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
