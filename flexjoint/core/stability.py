"""Which PD loops on the flexible joint are stable, and what a stiff motor loop leaves (lesson 11).

The loop is ``u = Kp (r - y) - Kd y'`` tuned as a rigid body, ``Kp = J omega_b**2``,
``Kd = 2 zeta J omega_b`` (:mod:`flexjoint.core.control`), with the motor encoder
(``y = theta``) or the load encoder (``y = q``); its characteristic polynomial is
``s**2 D(s) + (Kd s + Kp) N_y(s)``. Symbols and units: ``docs/conventions.md``.

**Stability.** The motor loop is stable for every gain: ``Kp`` and ``Kd``
act as a spring and a damper from the motor to the ground, so the energy
``E + Kp (theta - r)**2 / 2`` falls as ``-Kd theta_dot**2 - c twist_rate**2``,
and it can only stop falling at rest at ``theta = q = r`` (LaSalle), even
with ``c = 0``. The load loop is stable only below a critical bandwidth
(:func:`critical_bandwidth`). Its quartic ``a4 s**4 + ... + a0`` has
positive coefficients when ``c > 0``, and by the Routh-Hurwitz (Lienard-
Chipart) test it is stable exactly when ``H3 = a1 (a3 a2 - a4 a1) - a3**2
a0 > 0``. With ``x = omega_b / omega_a``, ``omega_a = sqrt(k/Jl)`` (the
antiresonance), ``zeta_a = c / (2 sqrt(k Jl))`` and ``rho = Jm / J``, ``H3``
is a positive multiple of the cubic::

    P(x) = zeta zeta_a + zeta**2 (4 zeta_a**2 - rho) x
           + 2 zeta zeta_a (2 zeta_a**2 - rho) x**2 - rho zeta_a**2 x**3

``P(0) > 0`` and the leading coefficient is negative; the coefficients
change sign exactly once whatever the signs of the middle two, so (Descartes)
``P`` has exactly one positive root ``x_c``: the loop is stable for
``omega_b < omega_a x_c`` and unstable above it. For light damping ``x_c ~
zeta_a / (zeta rho)``, i.e. ``omega_c ~ c / (2 zeta mu)``. Without damping
``P(x) = -rho zeta**2 x < 0``: the load loop is unstable at every gain (the
quartic has no ``s**3`` term, so its roots sum to zero, and they are not all
on the imaginary axis because the ``s`` term ``Kd k`` is not zero).

**The held load.** As ``omega_b`` grows with the motor encoder, the motor is
clamped to ``r`` and two poles tend to the roots of ``N_theta``, ``Jl s**2 +
c s + k``: the load swinging on the spring against a motor held still, an
oscillator of natural frequency ``omega_a`` and damping ratio ``zeta_a``
(:func:`held_load`). Its poles do not move with the gains (the distance
falls as ``1/omega_b**2``), so the load's bandwidth (``-3 dB`` of ``|q/r|``)
stops growing: it tends to the bandwidth of ``(c s + k)/(Jl s**2 + c s + k)``,
``omega_a sqrt(1 + 2 zeta_a**2 + sqrt((1 + 2 zeta_a**2)**2 + 1))``.

Both are closed forms here, so the browser twin (``core/control.js``) computes the same
numbers with the same operations.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from . import validate
from .model import Joint, require_joint

__all__ = ["SENSORS", "DEFAULT_ZETA", "HeldLoad", "held_load", "critical_bandwidth"]

#: The encoders a loop can read: ``"motor"`` (``y = theta``) or ``"load"`` (``y = q``).
SENSORS = ("motor", "load")
#: Damping ratio ``zeta`` of the rigid-body tuning when none is given, dimensionless.
DEFAULT_ZETA = 0.7


def _sensor(sensor) -> str:
    if not isinstance(sensor, str) or sensor not in SENSORS:
        raise ValueError(f"sensor must be one of {', '.join(map(repr, SENSORS))} (the encoder "
                         f"the loop reads), got {sensor!r}")
    return sensor


def _zeta(zeta) -> float:
    return validate.positive(zeta, "zeta", "damping ratio of the tuning, dimensionless")


def _bisect(f, lo, hi):
    """Bisect ``f`` (``f(lo) > 0 >= f(hi)``) until `lo` and `hi` are adjacent floats."""
    while True:
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            return hi
        if f(mid) > 0.0:
            lo = mid
        else:
            hi = mid


class HeldLoad(NamedTuple):
    """The load swinging on the spring against a motor held still.

    Its equation is ``Jl q'' + c q' + k q = c theta' + k theta`` with
    ``theta`` fixed: what a stiff motor-side loop leaves of the load.

    Attributes
    ----------
    antiresonance : float
        Natural frequency ``omega_a = sqrt(k/Jl)``, rad/s.
    damping_ratio : float
        ``zeta_a = c / (2 sqrt(k Jl))``, dimensionless.
    pole : complex
        The root of ``Jl s**2 + c s + k`` with the larger imaginary part,
        ``-zeta_a omega_a + j omega_a sqrt(1 - zeta_a**2)``, 1/s (the slower
        real root when ``zeta_a >= 1``).
    bandwidth : float
        ``-3 dB`` frequency of ``(c s + k)/(Jl s**2 + c s + k)``,
        ``omega_a sqrt(1 + 2 zeta_a**2 + sqrt((1 + 2 zeta_a**2)**2 + 1))``,
        rad/s: the limit of the load's bandwidth under a motor-side loop as
        ``omega_b`` grows.
    """

    antiresonance: float
    damping_ratio: float
    pole: complex
    bandwidth: float


def held_load(joint: Joint) -> HeldLoad:
    """The oscillator a stiff motor-encoder loop leaves: the load against a held motor.

    Parameters
    ----------
    joint : Joint
        Stiffness ``k`` (N m/rad), damping ``c`` (N m s/rad) and load inertia
        ``Jl`` (kg m^2) are used.

    Returns
    -------
    HeldLoad
        ``antiresonance`` (rad/s), ``damping_ratio``, ``pole`` (1/s) and
        ``bandwidth`` (rad/s).

    Examples
    --------
    >>> h = held_load(Joint(k=8.0, c=0.2))
    >>> print(h.antiresonance, h.damping_ratio, f"{h.bandwidth:.6f}")
    10.0 0.125 15.709012
    """
    require_joint(joint)
    wa = joint.antiresonance
    za = joint.c / (2.0 * math.sqrt(joint.k * joint.Jl))
    if za < 1.0:
        pole = complex(-za * wa, wa * math.sqrt((1.0 - za) * (1.0 + za)))
    else:  # the slower real root, as omega_a**2 / (the faster one)
        pole = complex(-wa / (za + math.sqrt((za - 1.0) * (za + 1.0))), 0.0)
    g = 1.0 + 2.0 * za * za
    return HeldLoad(wa, za, pole, wa * math.sqrt(g + math.hypot(g, 1.0)))


def _routh_cubic(joint: Joint, zeta):
    """Coefficients (lowest first) of ``P(x)``, ``x = omega_b/omega_a``: stable where ``P > 0``."""
    za = joint.c / (2.0 * math.sqrt(joint.k * joint.Jl))
    rho = joint.Jm / joint.total_inertia
    z = zeta
    return (z * za, z * z * (4.0 * za * za - rho), 2.0 * z * za * (2.0 * za * za - rho),
            -rho * za * za)


def critical_bandwidth(joint: Joint, sensor, zeta=DEFAULT_ZETA) -> float:
    """The bandwidth above which the PD loop is unstable, rad/s.

    Parameters
    ----------
    joint : Joint
        Stiffness, damping and the two inertias.
    sensor : {"motor", "load"}
        The encoder the loop reads.
    zeta : float, default 0.7
        Damping ratio of the rigid-body tuning, dimensionless, > 0.

    Returns
    -------
    float
        * ``"motor"``: ``inf``, as the collocated loop is stable at every
          gain (module docstring), with or without damping;
        * ``"load"`` with ``c = 0``: ``0.0``, as it is unstable at every
          gain;
        * ``"load"`` with ``c > 0``: ``omega_a x_c``, rad/s, with ``x_c`` the
          one positive root of the Routh-Hurwitz cubic ``P(x)`` of the module
          docstring, found by bisection to adjacent floats (a relative
          accuracy of a few 1e-16 on the cubic as evaluated). The loop is
          stable for every bandwidth below it and unstable above it.

    Raises
    ------
    ValueError, TypeError
        `sensor` is unknown or `zeta` is not a positive finite number.

    Examples
    --------
    >>> j = Joint(k=8.0, c=0.2)
    >>> print(f"{critical_bandwidth(j, 'load'):.6f}", critical_bandwidth(j.replace(c=0), "load"))
    9.051750 0.0
    """
    require_joint(joint)
    sensor = _sensor(sensor)
    z = _zeta(zeta)
    if sensor == "motor":
        return math.inf
    if joint.c == 0.0:
        return 0.0
    coefficients = _routh_cubic(joint, z)

    def P(x):
        return ((coefficients[3] * x + coefficients[2]) * x + coefficients[1]) * x + coefficients[0]

    # P(0) > 0 > P(inf) with one positive root: bracket it by doubling or halving from 1.
    lo = hi = 1.0
    if P(1.0) > 0.0:
        while P(hi) > 0.0:
            lo, hi = hi, 2.0 * hi
    else:
        while P(lo) <= 0.0:
            lo, hi = 0.5 * lo, lo
    return joint.antiresonance * _bisect(P, lo, hi)
