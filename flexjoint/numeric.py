"""Classical fourth-order Runge-Kutta integration of the two original equations.

An independent numerical check of :func:`flexjoint.solve`: it integrates
``Jm*theta'' = u - tau_s`` and ``Jl*q'' = tau_s - load`` directly, with a
fixed step, and knows nothing of the modal decomposition.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _checks
from .model import Joint, _rates

__all__ = ["simulate", "Trajectory", "DEFAULT_STEP"]

#: Default RK4 step, s (the seed lesson's).
DEFAULT_STEP = 1e-4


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
    duration = _checks.nonnegative(duration, "duration", "s")
    h = _checks.positive(h, "h", "s")
    steps = round(duration / h)
    if not math.isclose(steps * h, duration, rel_tol=0.0, abs_tol=1e-12 + 1e-9 * h):
        raise ValueError(
            f"duration (s) must be a whole number of steps h = {h!r} s, got {duration!r}")
    y = np.array([_checks.real(theta0, "theta0", "rad"), _checks.real(q0, "q0", "rad"),
                  _checks.real(theta_dot0, "theta_dot0", "rad/s"),
                  _checks.real(q_dot0, "q_dot0", "rad/s")])
    u = _checks.real(u, "u", "N m")
    load = _checks.real(load, "load", "N m")
    out = np.empty((4, steps + 1))
    out[:, 0] = y
    half = 0.5 * h
    for i in range(steps):
        k1 = _rates(joint, y, u, load)
        k2 = _rates(joint, y + half * k1, u, load)
        k3 = _rates(joint, y + half * k2, u, load)
        k4 = _rates(joint, y + h * k3, u, load)
        y = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        out[:, i + 1] = y
    return Trajectory(joint, h * np.arange(steps + 1), out, u, load, h)
