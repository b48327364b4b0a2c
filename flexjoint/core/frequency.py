"""Frequency response of the flexible joint to a harmonic motor torque.

The front function is :func:`frequency_response`. For ``u = exp(j*omega*t)``
(load torque 0) the harmonic solution is ``theta = G_theta(j omega) *
exp(j omega t)`` and likewise for ``q`` and the twist, with the transfer
functions of the two equations of motion (``J = Jm + Jl``, ``s = j*omega``)::

    D(s)       = Jm*Jl*s**2 + c*J*s + k*J
    theta / u  = (Jl*s**2 + c*s + k) / (s**2 * D(s))
    q / u      = (c*s + k)           / (s**2 * D(s))
    twist / u  = Jl / D(s)                       (= theta/u - q/u)

``D`` vanishes at the twist mode's poles (the resonance near ``omega_n``);
the factor ``s**2`` is the rigid-body double integrator of the whole joint;
the numerator of ``theta/u`` vanishes near the motor-side antiresonance
``sqrt(k/Jl)`` (:attr:`flexjoint.Joint.antiresonance`).

"Steady state" means the part of the motion at the forcing frequency: the
rigid-body part of a transient (a constant angle and speed of the whole
joint) never decays, but it is not at the forcing frequency.

``omega = 0`` is the rigid-body pole: a constant torque accelerates the
joint without bound, so ``theta`` and ``q`` are infinite there: their limits
as ``omega -> 0+``, ``-inf - 0j`` and ``-inf + 0j`` (the real part goes as
``-1/(J omega**2)``, the imaginary part to 0 from below and from above), so
the magnitude is ``inf`` and ``np.angle`` gives the limit of the phase. The
twist stays finite: ``Jl/(k J)`` rad per N m, the static twist that a
constant motor torque holds.

:func:`load_per_motor` is ``|q/theta|``, how far the load moves per radian of
motor motion (lesson 08): about 1 well below the antiresonance, large at it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import validate
from .model import Joint, require_joint

__all__ = ["frequency_response", "FrequencyResponse", "OUTPUTS", "load_per_motor"]

#: The responses :func:`frequency_response` returns, each per N m of motor torque.
OUTPUTS = ("theta", "q", "twist")


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Steady-state response of a joint to the motor torque ``u = exp(j omega t)``.

    Returned by :func:`frequency_response`; the arrays are read-only. Each
    complex value is the amplitude and phase of the response per N m of
    motor torque: the motion is ``Re(theta * exp(j omega t))`` for the torque
    ``Re(exp(j omega t)) = cos(omega t)`` N m.

    Attributes
    ----------
    joint : Joint
        The joint whose response this is.
    omega : ndarray of float, shape S
        Angular frequencies, rad/s (``S`` is the shape passed in).
    theta : ndarray of complex, shape S
        Motor coordinate per motor torque, rad/(N m); ``-inf - 0j`` at
        ``omega = 0`` (the rigid-body pole).
    q : ndarray of complex, shape S
        Load angle per motor torque, rad/(N m); ``-inf + 0j`` at ``omega = 0``.
    twist : ndarray of complex, shape S
        ``theta - q`` per motor torque, rad/(N m), computed as ``Jl/D``
        (no cancellation); ``Jl/(k J)`` at ``omega = 0``.

    Notes
    -----
    Without damping the response is real and unbounded at the resonance: if
    ``omega`` hits it exactly, ``theta``, ``q`` and ``twist`` are
    ``inf + 0j`` there.
    """

    joint: Joint
    omega: np.ndarray
    theta: np.ndarray
    q: np.ndarray
    twist: np.ndarray

    def _values(self, output):
        if output not in OUTPUTS:
            raise ValueError(f"output must be one of {', '.join(map(repr, OUTPUTS))}, "
                             f"got {output!r}")
        return getattr(self, output)

    def magnitude(self, output: str = "theta"):
        """Magnitude ``|G(j omega)|`` of one response, rad/(N m).

        Parameters
        ----------
        output : {"theta", "q", "twist"}, default "theta"
            Which response.

        Returns
        -------
        ndarray, shape S
            ``inf`` for ``theta`` and ``q`` at ``omega = 0``.
        """
        return np.abs(self._values(output))

    def magnitude_db(self, output: str = "theta"):
        """Magnitude in decibels, ``20*log10(|G| / (1 rad/(N m)))``, dB.

        Parameters
        ----------
        output : {"theta", "q", "twist"}, default "theta"
            Which response.

        Returns
        -------
        ndarray, shape S
            ``+inf`` where the magnitude is infinite, ``-inf`` where it is 0
            (an undamped antiresonance hit exactly).
        """
        with np.errstate(divide="ignore"):
            return 20.0 * np.log10(self.magnitude(output))

    def phase(self, output: str = "theta", *, unwrapped: bool = False):
        """Phase of one response relative to the torque, rad.

        Parameters
        ----------
        output : {"theta", "q", "twist"}, default "theta"
            Which response.
        unwrapped : bool, default False
            ``False``: the principal value in ``(-pi, pi]`` (``np.angle``).
            ``True``: the continuous phase of a Bode plot, the sum of the
            phases of the transfer function's factors (no unwrapping of
            samples, so it does not depend on how `omega` is sampled or
            ordered): ``theta`` and ``q`` start at ``-pi`` as ``omega -> 0``
            (the double integrator); ``theta`` rises to 0 past the
            antiresonance and falls back to ``-pi`` past the resonance;
            ``q`` ends at ``-3 pi/2`` with damping (``-2 pi`` without);
            ``twist`` falls from 0 to ``-pi``.

        Returns
        -------
        ndarray, shape S
        """
        values = self._values(output)
        if not unwrapped:
            return np.angle(values)
        j = self.joint
        # Angles of the factors (scaling both arguments of arctan2 leaves the angle).
        a, b, cc, _ = _powers(j, self.omega)
        J = j.total_inertia
        den = np.arctan2(j.c * J * b, j.k * J * a - j.Jm * j.Jl * cc)
        if output == "twist":
            return -den
        num = (np.arctan2(j.c * b, j.k * a - j.Jl * cc) if output == "theta"
               else np.arctan2(j.c * b, j.k * a))
        return num - np.pi - den

    def phase_deg(self, output: str = "theta"):
        """Continuous (unwrapped) phase of one response, degrees.

        Parameters
        ----------
        output : {"theta", "q", "twist"}, default "theta"
            Which response.

        Returns
        -------
        ndarray, shape S
            ``np.degrees(self.phase(output, unwrapped=True))``: ``theta``
            starts at -180 degrees, ``twist`` at 0.
        """
        return np.degrees(self.phase(output, unwrapped=True))


def frequency_response(joint: Joint, omega) -> FrequencyResponse:
    """Exact steady-state response of a joint to a harmonic motor torque.

    Parameters
    ----------
    joint : Joint
        Stiffness, damping and the two inertias.
    omega : float or array_like
        Angular frequencies of the torque ``u = exp(j omega t)``, rad/s; any
        shape ``S``, all finite and >= 0 (the load torque is 0).

    Returns
    -------
    FrequencyResponse
        Complex ``theta``, ``q`` and ``twist`` per N m (rad/(N m)), shape
        ``S``, with helpers for magnitude (also in dB) and phase (rad, or
        unwrapped degrees).

    Raises
    ------
    ValueError, TypeError
        `omega` is negative, not finite or not a number; the message names
        it and its unit.

    See Also
    --------
    flexjoint.Joint.antiresonance, flexjoint.Joint.damped_frequency

    Examples
    --------
    >>> j = Joint(k=8.0, c=0.2)
    >>> fr = frequency_response(j, [0.0, j.antiresonance, j.natural_frequency])
    >>> print(fr.magnitude("twist").round(4))  # rad/(N m); Jl/(k J) = 0.1 at omega = 0
    [0.1    0.1193 0.1789]
    >>> print(fr.magnitude("theta")[0], fr.phase_deg("theta").round(1))
    inf [-180.  -107.4  -98. ]
    """
    require_joint(joint)
    w = validate.values(omega, "omega", "rad/s")
    if w.size and w.min() < 0.0:
        raise ValueError(f"omega (rad/s) must be 0 or greater, got {float(w.min())!r}")
    theta, q, twist = _transfer(joint, w.reshape(-1))
    return FrequencyResponse(joint, _frozen(w), *(_frozen(v.reshape(w.shape))
                                                  for v in (theta, q, twist)))


def _frozen(a):
    a = np.array(a)
    a.setflags(write=False)
    return a


def _powers(j: Joint, w):
    """``(a, b, cc, g)``: the factors of ``1, omega, omega**2``, and ``1/omega**2``.

    ``(1, omega, omega**2)`` up to the resonance; above it all three are
    divided by ``omega**2``, ``(1/omega**2, 1/omega, 1)``, so no term
    overflows for any finite omega. ``g`` is ``inf`` at ``omega = 0``.
    """
    high = w > j.natural_frequency
    with np.errstate(divide="ignore", over="ignore", under="ignore"):
        r = 1.0 / np.where(high, w, 1.0)
        r2 = r * r
        return (np.where(high, r2, 1.0), np.where(high, r, w), np.where(high, 1.0, w * w),
                np.where(high, r2, 1.0 / (w * w)))


def _transfer(j: Joint, w):
    """``(theta, q, twist)`` per N m at 1-d frequencies `w` (rad/s, finite, >= 0).

    Below the resonance the polynomials are evaluated as written; above it,
    numerator and denominator are both divided by ``omega**2`` (coefficients
    ``a, b, cc`` multiply ``1, omega, omega**2``), so no term overflows for
    any finite omega and none underflows to a meaningless 0/0.
    """
    J, JmJl = j.total_inertia, j.Jm * j.Jl
    a, b, cc, g = _powers(j, w)
    with np.errstate(divide="ignore", over="ignore", under="ignore", invalid="ignore"):
        den = (j.k * J * a - JmJl * cc) + 1j * (j.c * J * b)
        resonant = den == 0  # undamped, at the resonance exactly
        den[resonant] = 1.0
        twist = j.Jl * a / den
        out = []
        for num in ((j.k * a - j.Jl * cc) + 1j * (j.c * b), j.k * a + 1j * (j.c * b)):
            ratio = num / den
            value = np.empty_like(ratio)  # times -1/omega**2, parts apart (no 0 * inf)
            value.real = -ratio.real * g
            value.imag = -ratio.imag * g
            out.append(value)
        rigid = ~np.isfinite(g)  # omega = 0, or so small that 1/omega**2 overflows
        out[0][rigid] = complex(-np.inf, -0.0)  # the limits as omega -> 0+ (signed zeros
        out[1][rigid] = complex(-np.inf, 0.0)   # as the imaginary parts approach 0)
    for v in (*out, twist):
        v[resonant] = complex(np.inf, 0.0)
    return out[0], out[1], twist


def load_per_motor(joint, omega) -> np.ndarray:
    """``|q/theta|``: how far the load moves per radian of motor motion, at each frequency.

    Parameters
    ----------
    joint : flexjoint.Joint
    omega : array_like
        Angular frequencies, rad/s (> 0).

    Returns
    -------
    ndarray
        ``|G_q / G_theta|`` of :func:`flexjoint.frequency_response`, rad/rad,
        which is ``|(c s + k) / (Jl s**2 + c s + k)|`` at ``s = j omega``.
    """
    fr = frequency_response(joint, omega)
    return np.abs(fr.q / fr.theta)
