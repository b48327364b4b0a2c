"""A motor that follows a planned path exactly, and the load that hangs on its spring.

Lesson 08's servo move: an ideal (infinitely stiff) position servo on the motor
encoder makes ``theta`` follow a rest-to-rest path whatever the spring does, so
the load is driven through the spring alone. :func:`servo_move` solves that
exactly with :func:`flexjoint.solve_piecewise`. Conventions (signs, units,
shapes): ``docs/conventions.md``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .piecewise import solve_piecewise

__all__ = ["ServoMove", "servo_move"]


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
