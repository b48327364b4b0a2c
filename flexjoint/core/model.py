"""The two-inertia flexible joint: parameters, coupling torque, equations of motion.

Everything here follows the course conventions (``docs/conventions.md``):
SI units, both coordinates on the joint side of the gear, state order
``[theta, q, theta_dot, q_dot]``, twist ``theta - q``, and a positive signed
load ``load`` applying the physical torque ``-load`` to the load inertia.

The model::

    tau_s     = k * twist + c * twist_rate          (coupling torque, on the load)
    Jm * theta_ddot = u - tau_s
    Jl * q_ddot     = tau_s - load
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np

from . import validate

__all__ = [
    "Joint",
    "CRITICAL_TOLERANCE",
    "reflect_rotor_inertia",
    "reflect_motor_torque",
    "reflected_angle",
    "rotor_angle",
    "motor_torque",
    "CouplingTorque",
    "coupling_torque",
    "rates",
    "initial_accelerations",
    "StaticHold",
    "static_hold",
]

#: Relative distance from ``zeta == 1`` inside which :attr:`Joint.regime`
#: reports ``"critical"``. The response itself is continuous across
#: ``zeta = 1``; this only decides the name shown to a student.
CRITICAL_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Joint:
    """A motor inertia and a load inertia joined by a torsional spring and damper.

    Immutable and validated on construction. Use :meth:`replace` to get a
    joint with some parameters changed.

    Parameters
    ----------
    k : float
        Torsional stiffness of the coupling, N m/rad. Must be > 0.
    c : float, default 0.0
        Coupling damping (acts on the relative speed only), N m s/rad.
        Must be >= 0.
    Jm : float, default 0.02
        Motor inertia reflected to the joint side (``N**2 * J_rotor``),
        kg m^2. Must be > 0.
    Jl : float, default 0.08
        Load inertia, kg m^2. Must be > 0.

    Raises
    ------
    ValueError
        A parameter is not finite or out of range; the message names the
        parameter, its unit and the value.
    TypeError
        A parameter is not a real number.

    See Also
    --------
    docs/conventions.md : signs, units and coordinates used throughout.

    Examples
    --------
    >>> j = Joint(k=8.0, c=0.2)
    >>> round(j.damping_ratio, 6), j.regime
    (0.279508, 'underdamped')
    """

    k: float
    c: float = 0.0
    Jm: float = 0.02
    Jl: float = 0.08

    def __post_init__(self):
        object.__setattr__(self, "k", validate.positive(self.k, "k", "N m/rad"))
        object.__setattr__(self, "c", validate.nonnegative(self.c, "c", "N m s/rad"))
        object.__setattr__(self, "Jm", validate.positive(self.Jm, "Jm", "kg m^2"))
        object.__setattr__(self, "Jl", validate.positive(self.Jl, "Jl", "kg m^2"))
        # Finite inputs can still overflow or underflow the derived rates
        # (Jm = 1e-320, c = 1e300): refuse them here rather than return NaN later.
        derived = (self.reduced_inertia, self.natural_frequency, self.critical_damping,
                   self.damping_ratio, (self.c / self.reduced_inertia) ** 2 * 0.25
                   if self.c < 1e150 else math.inf)
        if not all(math.isfinite(v) for v in derived) or not all(derived[:3]):
            raise ValueError(
                f"k (N m/rad) = {self.k!r}, c (N m s/rad) = {self.c!r}, Jm (kg m^2) = "
                f"{self.Jm!r} and Jl (kg m^2) = {self.Jl!r} are too extreme together: the "
                "natural frequency or damping ratio is not a finite, nonzero float")

    def replace(self, **changes) -> "Joint":
        """Return a new validated joint with the given parameters changed.

        Parameters
        ----------
        **changes : float
            Any of ``k`` (N m/rad), ``c`` (N m s/rad), ``Jm``, ``Jl`` (kg m^2).

        Returns
        -------
        Joint
        """
        return replace(self, **changes)

    # -- derived quantities -------------------------------------------------
    @property
    def total_inertia(self) -> float:
        """``Jm + Jl``, kg m^2: the inertia of the common (rigid) motion."""
        return self.Jm + self.Jl

    @property
    def reduced_inertia(self) -> float:
        """``mu = Jm*Jl/(Jm + Jl)``, kg m^2: the inertia of the twist mode."""
        return self.Jm * self.Jl / (self.Jm + self.Jl)

    @property
    def motor_share(self) -> float:
        """``Jl/(Jm + Jl)``, dimensionless: ``theta = alpha + motor_share * twist``."""
        return self.Jl / (self.Jm + self.Jl)

    @property
    def load_share(self) -> float:
        """``Jm/(Jm + Jl)``, dimensionless: ``q = alpha - load_share * twist``."""
        return self.Jm / (self.Jm + self.Jl)

    @property
    def natural_frequency(self) -> float:
        """Undamped angular natural frequency of the twist, ``sqrt(k/mu)``, rad/s."""
        return math.sqrt(self.k / self.reduced_inertia)

    @property
    def natural_frequency_hz(self) -> float:
        """Undamped natural frequency of the twist, Hz (cycles per second)."""
        return self.natural_frequency / (2.0 * math.pi)

    @property
    def period(self) -> float:
        """Undamped period of the twist oscillation, ``2*pi/omega_n``, s."""
        return 2.0 * math.pi / self.natural_frequency

    @property
    def critical_damping(self) -> float:
        """Coupling damping that makes ``zeta = 1``, ``2*sqrt(k*mu)``, N m s/rad."""
        return 2.0 * math.sqrt(self.k * self.reduced_inertia)

    @property
    def damping_ratio(self) -> float:
        """``zeta = c / (2*sqrt(k*mu))``, dimensionless."""
        return self.c / self.critical_damping

    @property
    def damped_frequency(self) -> float:
        """Angular frequency of the free twist oscillation, ``omega_n*sqrt(1 - zeta**2)``, rad/s.

        Equal to :attr:`natural_frequency` without damping; ``nan`` when the
        twist does not oscillate (``zeta >= 1``: critical or overdamped).
        Computed as ``sqrt((omega_n - sigma)*(omega_n + sigma))`` with
        ``sigma = c/(2 mu)``, the decay rate, exactly as the solver does, so it
        is ``nan`` precisely when :func:`flexjoint.solve` treats the twist as
        non-oscillating.
        """
        wn = self.natural_frequency
        sigma = self.c / (2.0 * self.reduced_inertia)
        wd2 = (wn - sigma) * (wn + sigma)
        return math.sqrt(wd2) if wd2 > 0.0 else math.nan

    @property
    def damped_frequency_hz(self) -> float:
        """Frequency of the free twist oscillation, Hz; ``nan`` when ``zeta >= 1``."""
        return self.damped_frequency / (2.0 * math.pi)

    @property
    def antiresonance(self) -> float:
        """Motor-side antiresonance ``sqrt(k/Jl)``, rad/s.

        The frequency at which a torque on the motor barely moves the motor
        (exactly not at all without damping): the load alone swings on the
        spring against a motor that stands still.
        """
        return math.sqrt(self.k / self.Jl)

    @property
    def antiresonance_hz(self) -> float:
        """Motor-side antiresonance ``sqrt(k/Jl)/(2 pi)``, Hz."""
        return self.antiresonance / (2.0 * math.pi)

    @property
    def regime(self) -> str:
        """Name of the damping regime of the twist mode.

        One of ``"undamped"`` (``c == 0``), ``"underdamped"`` (``0 < zeta < 1``),
        ``"critical"`` (``zeta == 1`` within :data:`CRITICAL_TOLERANCE`) or
        ``"overdamped"`` (``zeta > 1``).
        """
        zeta = self.damping_ratio
        if self.c == 0.0:
            return "undamped"
        if abs(zeta - 1.0) <= CRITICAL_TOLERANCE:
            return "critical"
        return "underdamped" if zeta < 1.0 else "overdamped"

    # -- the coupling ---------------------------------------------------------
    def spring_torque(self, twist):
        """Spring part of the coupling torque, ``k * twist``, N m.

        Parameters
        ----------
        twist : float or array_like
            ``theta - q``, rad. Any shape.

        Returns
        -------
        float or ndarray
            Same shape as `twist`.
        """
        return self.k * validate.values(twist, "twist", "rad")[()]

    def damper_torque(self, twist_rate):
        """Damper part of the coupling torque, ``c * twist_rate``, N m.

        Parameters
        ----------
        twist_rate : float or array_like
            ``theta_dot - q_dot``, rad/s. Any shape.

        Returns
        -------
        float or ndarray
            Same shape as `twist_rate`.
        """
        return self.c * validate.values(twist_rate, "twist_rate", "rad/s")[()]

    def coupling_torque(self, twist, twist_rate=0.0):
        """Total torque the coupling applies to the load, N m.

        The same torque acts with the opposite sign on the motor inertia.

        Parameters
        ----------
        twist : float or array_like
            ``theta - q``, rad.
        twist_rate : float or array_like, default 0.0
            ``theta_dot - q_dot``, rad/s. Broadcast against `twist`.

        Returns
        -------
        float or ndarray
            ``k*twist + c*twist_rate``, broadcast shape of the inputs.
        """
        return self.spring_torque(twist) + self.damper_torque(twist_rate)


# -- gear reflection -----------------------------------------------------------
def _ratio(N) -> float:
    return validate.positive(N, "N", "gear ratio, dimensionless")


def reflect_rotor_inertia(J_rotor, N):
    """Rotor inertia seen on the joint side of an ideal gear, ``N**2 * J_rotor``.

    Parameters
    ----------
    J_rotor : float
        Physical rotor inertia, kg m^2. Must be > 0.
    N : float
        Gear ratio (rotor turns per joint turn), dimensionless. Must be > 0.

    Returns
    -------
    float
        ``Jm``, kg m^2.
    """
    N = _ratio(N)
    Jm = N * N * validate.positive(J_rotor, "J_rotor", "kg m^2")
    if not 0.0 < Jm < math.inf:
        raise ValueError(f"N (gear ratio) = {N!r} and J_rotor (kg m^2) = {J_rotor!r} give a "
                         f"reflected inertia outside floating-point range")
    return Jm


def reflect_motor_torque(tau_motor, N):
    """Rotor torque seen on the joint side, ``u = N * tau_motor``, N m.

    Parameters
    ----------
    tau_motor : float or array_like
        Physical motor torque at the rotor, N m.
    N : float
        Gear ratio, dimensionless, > 0.

    Returns
    -------
    float or ndarray
        ``u``, N m, same shape as `tau_motor`.
    """
    return _ratio(N) * np.asarray(tau_motor, dtype=float)[()]


def reflected_angle(phi, N):
    """Joint-side motor coordinate from the rotor angle, ``theta = phi / N``, rad.

    Parameters
    ----------
    phi : float or array_like
        Physical rotor angle, rad.
    N : float
        Gear ratio, dimensionless, > 0.

    Returns
    -------
    float or ndarray
        ``theta``, rad, same shape as `phi`.
    """
    return np.asarray(phi, dtype=float)[()] / _ratio(N)


def rotor_angle(theta, N):
    """Physical rotor angle from the joint-side coordinate, ``phi = N * theta``, rad.

    Parameters
    ----------
    theta : float or array_like
        Motor coordinate on the joint side, rad.
    N : float
        Gear ratio, dimensionless, > 0.

    Returns
    -------
    float or ndarray
        ``phi``, rad, same shape as `theta`.
    """
    return _ratio(N) * np.asarray(theta, dtype=float)[()]


def motor_torque(u, N):
    """Physical rotor torque from the reflected torque, ``tau_motor = u / N``, N m.

    Parameters
    ----------
    u : float or array_like
        Reflected motor torque on the joint side, N m.
    N : float
        Gear ratio, dimensionless, > 0.

    Returns
    -------
    float or ndarray
        ``tau_motor``, N m, same shape as `u`.
    """
    return np.asarray(u, dtype=float)[()] / _ratio(N)


# -- equations of motion ---------------------------------------------------------
class CouplingTorque(NamedTuple):
    """Coupling torque on the load split into its parts, N m each.

    Attributes
    ----------
    spring : float or ndarray
        ``k * twist``, N m.
    damper : float or ndarray
        ``c * twist_rate``, N m.
    total : float or ndarray
        ``spring + damper``, the torque on the load, N m (``-total`` acts on
        the motor).
    """

    spring: float
    damper: float
    total: float


def coupling_torque(joint: Joint, twist, twist_rate=0.0) -> CouplingTorque:
    """Spring, damper and total coupling torque on the load, N m.

    Parameters
    ----------
    joint : Joint
        Stiffness ``k`` (N m/rad) and damping ``c`` (N m s/rad) are used.
    twist : float or array_like
        ``theta - q``, rad.
    twist_rate : float or array_like, default 0.0
        ``theta_dot - q_dot``, rad/s.

    Returns
    -------
    CouplingTorque
        ``(spring, damper, total)``, each N m with the broadcast shape.

    Examples
    --------
    >>> tau = coupling_torque(Joint(k=8, c=0.2), 0.05, -1.0)
    >>> print(tau.spring, tau.damper, tau.total)
    0.4 -0.2 0.2
    """
    require_joint(joint)
    spring = joint.spring_torque(twist)
    damper = joint.damper_torque(twist_rate)
    return CouplingTorque(spring, damper, spring + damper)


def rates(joint: Joint, state, u=0.0, load=0.0):
    """Time derivative of the state for constant torques.

    Parameters
    ----------
    joint : Joint
    state : array_like, shape (4, ...)
        ``[theta, q, theta_dot, q_dot]`` in rad and rad/s; trailing axes
        (any number) are independent states.
    u : float, default 0.0
        Reflected motor torque, N m.
    load : float, default 0.0
        Signed load torque, N m (applies ``-load`` to the load).

    Returns
    -------
    ndarray, shape (4, ...)
        ``[theta_dot, q_dot, theta_ddot, q_ddot]`` in rad/s and rad/s^2.
    """
    require_joint(joint)
    s = validate.values(state, "state", "rad and rad/s")
    if s.shape[:1] != (4,):
        raise ValueError(
            f"state must have shape (4, ...) ordered [theta, q, theta_dot, q_dot], "
            f"got shape {s.shape}"
        )
    return _rates(joint, s, validate.real(u, "u", "N m"), validate.real(load, "load", "N m"))


def require_joint(joint, name: str = "joint") -> Joint:
    """Return `joint` if it is a :class:`Joint`, else raise a TypeError naming `name`.

    Parameters
    ----------
    joint : object
        The value to check.
    name : str, default "joint"
        The parameter name used in the message.

    Returns
    -------
    Joint
    """
    if not isinstance(joint, Joint):
        raise TypeError(f"{name} must be a flexjoint.Joint (e.g. Joint(k=8.0)), got "
                        f"{joint!r} of type {type(joint).__name__}")
    return joint


def _rates(joint: Joint, s, u: float, load: float):
    """:func:`rates` without validation, for integrators' inner loops."""
    tau = joint.k * (s[0] - s[1]) + joint.c * (s[2] - s[3])
    return np.stack([s[2], s[3], (u - tau) / joint.Jm, (tau - load) / joint.Jl])


def initial_accelerations(joint: Joint, theta0=0.0, q0=0.0, theta_dot0=0.0,
                          q_dot0=0.0, u=0.0, load=0.0):
    """Accelerations ``(theta_ddot, q_ddot)`` at a given state, rad/s^2.

    Parameters
    ----------
    joint : Joint
    theta0, q0 : float
        Motor coordinate and load angle, rad.
    theta_dot0, q_dot0 : float
        Motor and load speeds, rad/s.
    u : float
        Reflected motor torque, N m.
    load : float
        Signed load torque, N m.

    Returns
    -------
    tuple of float
        ``(theta_ddot, q_ddot)``, rad/s^2.

    Examples
    --------
    >>> initial_accelerations(Joint(k=8), theta0=0.1)
    (-40.0, 10.0)
    """
    require_joint(joint)
    names = ("theta0", "q0", "theta_dot0", "q_dot0")
    units = ("rad", "rad", "rad/s", "rad/s")
    vals = [validate.real(v, n, un) for v, n, un in
            zip((theta0, q0, theta_dot0, q_dot0), names, units)]
    d = rates(joint, vals, u, load)
    return float(d[2]), float(d[3])


class StaticHold(NamedTuple):
    """The equilibrium that holds a constant load still.

    Attributes
    ----------
    u : float
        Reflected motor torque needed, N m (equal to the load).
    twist : float
        Spring twist needed, ``load / k``, rad.
    spring_energy : float
        Energy stored in the spring, ``load**2 / (2k)``, J.
    """

    u: float
    twist: float
    spring_energy: float


def static_hold(joint: Joint, load) -> StaticHold:
    """Motor torque, twist and spring energy that hold a load at rest.

    At rest both accelerations vanish, so ``u = tau_s = load`` and
    ``twist = load / k``.

    Parameters
    ----------
    joint : Joint
    load : float
        Signed load torque, N m.

    Returns
    -------
    StaticHold

    Examples
    --------
    >>> static_hold(Joint(k=8), 0.5)
    StaticHold(u=0.5, twist=0.0625, spring_energy=0.015625)
    """
    require_joint(joint)
    load = validate.real(load, "load", "N m")
    twist = load / joint.k
    return StaticHold(load, twist, 0.5 * joint.k * twist * twist)
