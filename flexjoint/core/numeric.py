"""Classical fourth-order Runge-Kutta integration of the two original equations.

An independent numerical check of :func:`flexjoint.solve`: it integrates
``Jm*theta'' = u - tau_s`` and ``Jl*q'' = tau_s - load`` directly, with a
fixed step, and knows nothing of the modal decomposition.

Also here, for lesson 6: :func:`rk4_study` (RK4's error as the step
shrinks), :func:`fitted_order` (the observed order of convergence) and
:func:`solve_ivp_state`, a second independent reference by scipy's DOP853
(scipy is imported only when it is called).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from . import validate
from .exact import solve
from .model import Joint, rates, require_joint

__all__ = ["simulate", "Trajectory", "DEFAULT_STEP", "RK4_STEP_COUNTS", "rk4_study",
           "fitted_order", "solve_ivp_state"]

#: Default RK4 step, s (the seed lesson's).
DEFAULT_STEP = 1e-4
#: Most steps one :func:`simulate` call takes (it loops in Python).
MAX_STEPS = 10_000_000
#: RK4 is stable for an undamped oscillator while ``h*omega_n <= 2*sqrt(2)``.
RK4_STABILITY_LIMIT = 2.0 * math.sqrt(2.0)


@dataclass(frozen=True)
class Trajectory:
    """An RK4 trajectory on a uniform time grid.

    Attributes
    ----------
    joint : Joint
    t : ndarray, shape (n + 1,)
        Grid times ``0, h, ..., duration``, s.
    state : ndarray, shape (4, n + 1)
        ``[theta, q, theta_dot, q_dot]`` at each grid time (rad, rad/s).
    u, load : float
        The constant torques, N m.
    h : float
        The step, s.
    """

    joint: Joint
    t: np.ndarray
    state: np.ndarray
    u: float
    load: float
    h: float

    @property
    def final(self) -> np.ndarray:
        """State at the last grid time, shape (4,)."""
        return self.state[:, -1]

    @property
    def twist(self) -> np.ndarray:
        """``theta - q`` at each grid time, rad, shape (n + 1,)."""
        return self.state[0] - self.state[1]

    @property
    def transmitted_torque(self) -> np.ndarray:
        """Coupling torque on the load at each grid time, N m, shape (n + 1,)."""
        s = self.state
        return self.joint.coupling_torque(s[0] - s[1], s[2] - s[3])

    @property
    def stored_energy(self) -> np.ndarray:
        """Kinetic plus spring energy at each grid time, J, shape (n + 1,)."""
        s, j = self.state, self.joint
        return 0.5 * (j.Jm * s[2] ** 2 + j.Jl * s[3] ** 2 + j.k * (s[0] - s[1]) ** 2)


def simulate(joint: Joint, duration, *, theta0=0.0, q0=0.0, theta_dot0=0.0,
             q_dot0=0.0, u=0.0, load=0.0, h=DEFAULT_STEP) -> Trajectory:
    """Integrate the flexible joint with classical RK4 and a fixed step.

    Parameters
    ----------
    joint : Joint
        Stiffness, damping and inertias (``docs/conventions.md``).
    duration : float
        End time, s (>= 0); must be a whole number of steps `h`.
    theta0, q0 : float, default 0.0
        Initial motor coordinate and load angle, rad.
    theta_dot0, q_dot0 : float, default 0.0
        Initial speeds, rad/s.
    u, load : float, default 0.0
        Constant reflected motor torque and signed load torque, N m.
    h : float, default 1e-4
        Step, s (> 0).

    Returns
    -------
    Trajectory
        The grid and the state at every step; ``.final`` is the state at
        `duration`, shape (4,).

    Raises
    ------
    ValueError
        A bad input, or `duration` not a whole number of steps.

    Examples
    --------
    >>> tr = simulate(Joint(k=8), 0.1, theta0=0.1)
    >>> print(f"{tr.twist[-1]:.6f}")
    -0.061727
    """
    duration = validate.nonnegative(duration, "duration", "s")
    h = validate.positive(h, "h", "s")
    require_joint(joint)
    steps = round(duration / h)
    if not math.isclose(steps * h, duration, rel_tol=0.0, abs_tol=1e-12 + 1e-9 * h):
        raise ValueError(
            f"duration (s) must be a whole number of steps h = {h!r} s, got {duration!r}")
    if steps > MAX_STEPS:
        raise ValueError(
            f"duration (s) = {duration!r} with h = {h!r} s needs {steps:,} RK4 steps (at most "
            f"{MAX_STEPS:,}); use a shorter duration or a longer step h (s)")
    if h * joint.natural_frequency > RK4_STABILITY_LIMIT:
        warnings.warn(
            f"h (s) = {h!r} is beyond RK4's stability limit for this joint "
            f"(h*omega_n = {h * joint.natural_frequency:.3g} > {RK4_STABILITY_LIMIT:.3g}): "
            f"the numerical twist will grow without bound; use h < "
            f"{RK4_STABILITY_LIMIT / joint.natural_frequency:.3g} s", RuntimeWarning,
            stacklevel=2)
    y = np.array([validate.real(theta0, "theta0", "rad"), validate.real(q0, "q0", "rad"),
                  validate.real(theta_dot0, "theta_dot0", "rad/s"),
                  validate.real(q_dot0, "q_dot0", "rad/s")])
    u = validate.real(u, "u", "N m")
    load = validate.real(load, "load", "N m")
    return Trajectory(joint, h * np.arange(steps + 1), _rk4(joint, y, u, load, h, steps), u,
                      load, h)


def _rk4(joint, y, u, load, h, steps):
    """The states of `steps` classical RK4 steps from `y`, shape (4, steps + 1).

    The four states are Python floats: the same IEEE operations, in the same order, as the
    vector form ``y + (h/6) (k1 + 2 k2 + 2 k3 + k4)`` with ``k = rates(y)`` (so the same
    numbers to the last bit), without numpy's per-call cost on four-element arrays.
    """
    k, c, Jm, Jl = joint.k, joint.c, joint.Jm, joint.Jl
    half, sixth = 0.5 * h, h / 6.0
    th, q, w, v = (float(x) for x in y)
    rows = [(th, q, w, v)]
    for _ in range(steps):
        tau = k * (th - q) + c * (w - v)
        a1, b1 = (u - tau) / Jm, (tau - load) / Jl                  # k1 = [w, v, a1, b1]
        th2, q2, w2, v2 = th + half * w, q + half * v, w + half * a1, v + half * b1
        tau = k * (th2 - q2) + c * (w2 - v2)
        a2, b2 = (u - tau) / Jm, (tau - load) / Jl                  # k2 = [w2, v2, a2, b2]
        th3, q3, w3, v3 = th + half * w2, q + half * v2, w + half * a2, v + half * b2
        tau = k * (th3 - q3) + c * (w3 - v3)
        a3, b3 = (u - tau) / Jm, (tau - load) / Jl                  # k3 = [w3, v3, a3, b3]
        th4, q4, w4, v4 = th + h * w3, q + h * v3, w + h * a3, v + h * b3
        tau = k * (th4 - q4) + c * (w4 - v4)
        a4, b4 = (u - tau) / Jm, (tau - load) / Jl                  # k4 = [w4, v4, a4, b4]
        th = th + sixth * (w + 2.0 * w2 + 2.0 * w3 + w4)
        q = q + sixth * (v + 2.0 * v2 + 2.0 * v3 + v4)
        w = w + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        v = v + sixth * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
        rows.append((th, q, w, v))
    return np.array(rows).T


def _ratios(error):
    """Previous |error| over this one, per entry (``nan`` for the first)."""
    error = np.abs(np.asarray(error, dtype=float))
    out = np.full(error.shape, np.nan)
    out[1:] = error[:-1] / error[1:]
    return out


def fitted_order(step, error, points=4) -> float:
    """Observed order of convergence: slope of log|error| against log step.

    Parameters
    ----------
    step, error : array_like, shape (n,)
        Steps (s) and errors (any unit), n >= 2.
    points : int, default 4
        Fit only the `points` smallest steps, where the error is in its
        asymptotic range (the coarsest steps are not yet).

    Returns
    -------
    float
        The slope; 4 for RK4 and for Simpson's rule.

    Examples
    --------
    >>> h = np.array([0.1, 0.05, 0.025])
    >>> print(f"{fitted_order(h, 3 * h ** 4):.6f}")
    4.000000
    """
    step, error = np.asarray(step, dtype=float), np.asarray(error, dtype=float)
    if step.size < 2 or step.shape != error.shape:
        raise ValueError(f"step (s) and error need the same length >= 2, got shapes "
                         f"{step.shape} and {error.shape}")
    keep = np.argsort(step)[:max(2, points)]
    return float(np.polyfit(np.log(step[keep]), np.log(np.abs(error[keep])), 1)[0])


#: RK4 step counts of the lesson-6 study (each doubling the last).
RK4_STEP_COUNTS = (10, 20, 40, 80, 160, 320)


def rk4_study(joint, duration=0.1, counts=RK4_STEP_COUNTS, **initial) -> dict:
    """RK4's error at `duration` against the exact solution, for several steps.

    Parameters
    ----------
    joint : flexjoint.Joint
    duration : float, default 0.1
        End time, s; a whole number of every step.
    counts : sequence of int, default :data:`RK4_STEP_COUNTS`
        Numbers of RK4 steps over `duration`; the step is ``duration / n``.
    **initial
        ``theta0, q0`` (rad), ``theta_dot0, q_dot0`` (rad/s), ``u, load`` (N m),
        as for :func:`simulate`.

    Returns
    -------
    dict of ndarray, each shape (len(counts),)
        ``step`` (s); ``twist``, the RK4 twist at `duration` (rad);
        ``twist_error`` and ``q_error``, |RK4 - exact| of the twist and of
        the load angle (rad); ``ratio``, previous twist error / this one
        (``nan`` for the first).
    """
    steps = float(duration) / np.asarray(counts, dtype=float)
    exact = solve(joint, duration, **initial)
    finals = np.array([simulate(joint, duration, h=h, **initial).final for h in steps])
    twist = finals[:, 0] - finals[:, 1]
    twist_error = np.abs(twist - float(exact.twist))
    return {"step": steps, "twist": twist,
            "twist_error": twist_error, "q_error": np.abs(finals[:, 1] - float(exact.q)),
            "ratio": _ratios(twist_error)}


def solve_ivp_state(joint, t, *, theta0=0.0, q0=0.0, theta_dot0=0.0, q_dot0=0.0, u=0.0,
                    load=0.0, rtol=1e-12, atol=1e-14):
    """The state by :func:`scipy.integrate.solve_ivp` (DOP853) of the original equations.

    An independent reference: scipy's adaptive eighth-order Runge-Kutta
    applied to :func:`flexjoint.rates`. Imports scipy when called.

    Parameters
    ----------
    joint : flexjoint.Joint
    t : array_like, shape (n,)
        Increasing times, s (>= 0).
    theta0, q0 : float, default 0.0
        Initial angles, rad.
    theta_dot0, q_dot0 : float, default 0.0
        Initial speeds, rad/s.
    u, load : float, default 0.0
        Constant torques, N m.
    rtol, atol : float, default 1e-12, 1e-14
        Tolerances passed to ``solve_ivp``.

    Returns
    -------
    ndarray, shape (4, n)
        ``[theta, q, theta_dot, q_dot]`` at `t`.
    """
    from scipy.integrate import solve_ivp

    t = np.atleast_1d(np.asarray(t, dtype=float))
    start = [theta0, q0, theta_dot0, q_dot0]
    sol = solve_ivp(lambda _, y: rates(joint, y, u, load), (0.0, float(t[-1])), start,
                    method="DOP853", t_eval=t, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    return sol.y
