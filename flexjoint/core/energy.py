"""Energy accounting: the ledger, the cumulative damper loss and the lesson-5 quadrature study.

The stored energy of the joint is ``E = Jm*theta_dot**2/2 + Jl*q_dot**2/2 +
k*twist**2/2`` and, for constant torques,

    E(t) - E(0) = u*(theta - theta0) - load*(q - q0) - integral_0^t c*twist_rate**2

(``docs/conventions.md``). The states come from the exact solution; the loss
integral is computed here from the exact twist rate, never from the balance,
so the balance is a genuine check:

the two quadratures of :mod:`flexjoint.core.quadrature` (composite Simpson, the
lab's ledger; composite Gauss-Legendre, near machine precision).
:func:`cumulative_damper_loss` gives the loss at every instant of a response
for the lab's charts, and :func:`damper_loss_study` (lesson 5) compares the
two quadratures as Simpson's interval shrinks.
"""

from __future__ import annotations

import numpy as np

from .exact import Response
from .numeric import _ratios

__all__ = ["cumulative_damper_loss", "energy_ledger", "QUADRATURE_INTERVALS", "damper_loss_study"]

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
