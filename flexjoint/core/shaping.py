"""Zero-vibration input shapers: move the joint without leaving it ringing.

A torque step makes the twist oscillate about its new equilibrium. Split
into a few smaller steps, timed half a damped period apart with the right
sizes, the oscillations the steps start cancel: nothing is left after the
last one. With ``K = exp(-zeta pi / sqrt(1 - zeta**2))`` and the damped
period ``Td = 2 pi / omega_d`` (of the joint the shaper is designed for):

====  ==================================  ========================
kind  amplitudes (sum 1)                  times
====  ==================================  ========================
zv    ``[1, K] / (1 + K)``                ``[0, Td/2]``
zvd   ``[1, 2K, K**2] / (1 + K)**2``      ``[0, Td/2, Td]``
====  ==================================  ========================

ZVD takes half a period longer and is far less sensitive to a wrong
stiffness: its residual vibration is flat (zero slope) at the design point.

**Residual vibration** (:func:`residual_vibration`). After the last step of
a piecewise-constant torque history, at ``t_N``, the torques are constant
and the twist oscillates about that segment's equilibrium ``twist_eq``::

    twist(t) - twist_eq = R exp(-sigma (t - t_N)) cos(omega_d (t - t_N) - phi),
    R = sqrt(x**2 + ((v + sigma x)/omega_d)**2)

with ``x = twist - twist_eq`` and ``v = twist_rate`` at ``t_N`` and ``sigma =
c/(2 mu)``. ``R`` (rad), the amplitude left when the command is complete,
is the residual vibration. :func:`shaper_sensitivity` divides the ``R`` of
a shaped step by the ``R`` of the plain step (whose command is complete at
``t = 0``), the usual measure of a shaper (``V`` in the input-shaping
literature).

For lesson 10's figures and panel: :func:`shaped_step` (the torque segments
of a plain or shaped step), :func:`settling_time` (when the twist enters a
band about its equilibrium for good) and :func:`tolerance_band` (the range
of stiffness ratios a shaper tolerates).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import validate
from .model import Joint, require_joint
from .piecewise import solve_piecewise

__all__ = ["shaper", "Shaper", "KINDS", "residual_vibration", "shaper_sensitivity",
           "shaped_step", "settling_time", "tolerance_band"]

#: The shapers :func:`shaper` designs.
KINDS = ("zv", "zvd")


@dataclass(frozen=True, eq=False)
class Shaper:
    """Impulse times and amplitudes of a zero-vibration input shaper.

    Returned by :func:`shaper`; arrays are read-only.

    Attributes
    ----------
    kind : str
        ``"zv"`` or ``"zvd"``.
    times : ndarray, shape (n,)
        Impulse times, s; the first is 0.
    amplitudes : ndarray, shape (n,)
        Impulse amplitudes, dimensionless, positive, summing to 1.
    delay : float
        Time of the last impulse, s: how much longer the shaped command takes.
    damped_frequency : float
        ``omega_d`` the shaper is designed for, rad/s.
    damping_ratio : float
        ``zeta`` the shaper is designed for, dimensionless.
    """

    kind: str
    times: np.ndarray
    amplitudes: np.ndarray
    delay: float
    damped_frequency: float
    damping_ratio: float

    def shape_step(self, u) -> list:
        """A torque step of size `u`, shaped: a staircase of torques.

        Parameters
        ----------
        u : float
            Size of the step, N m (the reflected motor torque reached).

        Returns
        -------
        list of (float, float)
            ``(start time s, torque N m)`` per stair: from each start on, the
            torque is ``u`` times the sum of the amplitudes so far; the last
            stair is exactly `u`. Pass it to
            :func:`flexjoint.solve_piecewise` as its segments.

        Examples
        --------
        >>> zv = shaper(Joint(k=8.0, c=0.2))
        >>> [(round(t, 4), round(tau, 4)) for t, tau in zv.shape_step(1.0)]
        [(0.0, 0.7139), (0.1463, 1.0)]
        """
        u = validate.real(u, "u", "N m")
        levels = u * np.cumsum(self.amplitudes)
        levels[-1] = u
        return [(float(t), float(v)) for t, v in zip(self.times, levels)]


def shaper(joint: Joint, kind: str = "zv") -> Shaper:
    """Design a zero-vibration input shaper for a joint's twist mode.

    Parameters
    ----------
    joint : Joint
        The joint as you believe it to be: its damped frequency and damping
        ratio set the shaper (0 <= zeta < 1).
    kind : {"zv", "zvd"}, default "zv"
        ZV: two impulses, half a damped period long. ZVD: three impulses,
        one damped period long, robust to errors in the frequency.

    Returns
    -------
    Shaper
        ``times`` (s), ``amplitudes`` (sum 1), ``kind``, ``delay`` (s).

    Raises
    ------
    ValueError
        `kind` is not one of :data:`KINDS`, or the joint's twist does not
        oscillate (``zeta >= 1``), so there is no vibration to cancel.

    Examples
    --------
    >>> zv = shaper(Joint(k=8.0, c=0.2))
    >>> print(zv.amplitudes.round(4), zv.times.round(4))
    [0.7139 0.2861] [0.     0.1463]
    """
    require_joint(joint)
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {', '.join(map(repr, KINDS))}, got {kind!r}")
    wd = _oscillating(joint, "joint")
    sigma = joint.c / (2.0 * joint.reduced_inertia)
    K = math.exp(-math.pi * sigma / wd)  # exp(-zeta pi / sqrt(1 - zeta**2))
    half = math.pi / wd  # Td / 2
    if kind == "zv":
        amplitudes, times = np.array([1.0, K]) / (1.0 + K), np.array([0.0, half])
    else:
        amplitudes = np.array([1.0, 2.0 * K, K * K]) / ((1.0 + K) * (1.0 + K))
        times = np.array([0.0, half, 2.0 * half])
    for a in (amplitudes, times):
        a.setflags(write=False)
    return Shaper(kind, times, amplitudes, float(times[-1]), wd, joint.damping_ratio)


def _oscillating(joint: Joint, name: str) -> float:
    """The damped frequency of `joint`, rad/s, or a ValueError naming `name`."""
    wd = joint.damped_frequency
    if math.isnan(wd):
        raise ValueError(
            f"{name}: the damping ratio zeta = {joint.damping_ratio:.6g} (c = {joint.c!r} "
            f"N m s/rad, k = {joint.k!r} N m/rad) is 1 or more, so the twist does not "
            "oscillate: there is no vibration to cancel or measure")
    return wd


def residual_vibration(joint: Joint, segments, *, theta0=0.0, q0=0.0, theta_dot0=0.0,
                       q_dot0=0.0) -> float:
    """Amplitude of the twist oscillation a torque history leaves, rad.

    Parameters
    ----------
    joint : Joint
        The joint the history drives; its twist must oscillate (zeta < 1).
    segments : sequence of tuple
        Piecewise-constant torques, ``(start s, u N m[, load N m])``, as for
        :func:`flexjoint.solve_piecewise`.
    theta0, q0 : float, default 0.0
        Initial angles, rad.
    theta_dot0, q_dot0 : float, default 0.0
        Initial speeds, rad/s.

    Returns
    -------
    float
        ``R = sqrt(x**2 + ((v + sigma x)/omega_d)**2)`` at the start ``t_N``
        of the last segment, with ``x`` the twist less that segment's
        equilibrium twist and ``v`` the twist rate: afterwards the twist is
        ``twist_eq + R exp(-sigma (t - t_N)) cos(omega_d (t - t_N) - phi)``.

    Raises
    ------
    ValueError
        The joint's twist does not oscillate, or an input is invalid.

    Examples
    --------
    >>> j = Joint(k=8.0, c=0.2)
    >>> print(f"{residual_vibration(j, [(0.0, 1.0)]):.6f}")  # twist_eq / sqrt(1 - zeta**2)
    0.104151
    >>> print(residual_vibration(j, shaper(j).shape_step(1.0)) < 1e-15)
    True
    """
    require_joint(joint)
    wd = _oscillating(joint, "joint")
    table_end = solve_piecewise(joint, 0.0, segments, theta0=theta0, q0=q0,
                                theta_dot0=theta_dot0, q_dot0=q_dot0)
    last = table_end.starts[-1]
    end = table_end(last)
    x = float(end.twist) - float(end.relative_equilibrium_twist)
    v = float(end.twist_rate)
    sigma = joint.c / (2.0 * joint.reduced_inertia)
    return math.hypot(x, (v + sigma * x) / wd)


def shaper_sensitivity(joint: Joint, kind: str = "zv", ratios=(0.5, 0.75, 1.0, 1.25, 1.5)):
    """Residual vibration of a shaped step on joints stiffer or softer than assumed.

    The shaper is designed for `joint`; the step it shapes drives a joint
    that differs only in stiffness, ``k_true = ratio * joint.k`` (same
    damping coefficient ``c`` and inertias).

    Parameters
    ----------
    joint : Joint
        The joint the shaper is designed for (zeta < 1).
    kind : {"zv", "zvd"}, default "zv"
        Which shaper.
    ratios : float or array_like, default (0.5, 0.75, 1.0, 1.25, 1.5)
        True stiffness over assumed stiffness, dimensionless, > 0; any
        shape.

    Returns
    -------
    ndarray
        Shape of `ratios`, dimensionless: the :func:`residual_vibration` of
        the shaped step on the true joint divided by that of the plain step
        on the same joint (the same for any step size). 0 at ratio 1 (to
        rounding); ZV's rises much faster away from it than ZVD's.

    Raises
    ------
    ValueError
        A ratio is not finite and positive, or makes a joint whose twist
        does not oscillate; `joint` or `kind` are invalid as for :func:`shaper`.

    Examples
    --------
    >>> j = Joint(k=8.0, c=0.2)
    >>> print(shaper_sensitivity(j, "zv", [0.8, 1.0, 1.2]).round(3))
    [0.103 0.    0.092]
    """
    design = shaper(joint, kind)
    r = validate.values(ratios, "ratios", "true over assumed stiffness, dimensionless")
    if r.size and r.min() <= 0.0:
        raise ValueError(f"ratios (true over assumed stiffness, dimensionless) must be greater "
                         f"than 0, got {float(r.min())!r}")
    steps = design.shape_step(1.0)
    out = np.empty(r.size)
    for i, ratio in enumerate(r.reshape(-1)):
        true = joint.replace(k=float(ratio) * joint.k)
        name = f"ratios: at ratio {float(ratio)!r} the true joint"
        _oscillating(true, name)
        out[i] = residual_vibration(true, steps) / residual_vibration(true, [(0.0, 1.0)])
    return out.reshape(r.shape)[()]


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
