"""The closed loop's exact step response and its frequency response (lesson 11).

:class:`StepResponse` and :class:`LoopFrequencyResponse` are what
:meth:`flexjoint.core.control.PDLoop.step` and
:meth:`~flexjoint.core.control.PDLoop.frequency_response` return; they read the
loop's gains, polynomial, poles and state matrix from the
:class:`~flexjoint.core.control.PDLoop` they are given. The transfer functions
from the reference (``s`` the Laplace variable, ``Delta`` the characteristic
polynomial of :mod:`flexjoint.core.control`)::

    theta/r = Kp N_theta / Delta,   q/r = Kp N_q / Delta,
    twist/r = Kp Jl s**2 / Delta,   u/r = Kp s**2 D / Delta

The step response is the matrix exponential of the closed loop's augmented
state matrix (:mod:`flexjoint.core.expm`): no integrator, no tolerance, any
times. Its browser twin is ``core/control.js`` (the step response) over
``core/expm.js``. Symbols and units: ``docs/conventions.md``.
"""

from __future__ import annotations

import math

import numpy as np

from . import validate
from .expm import expm
from .stability import _bisect

__all__ = ["OUTPUTS", "StepResponse", "LoopFrequencyResponse"]

#: Largest 1-norm of ``A t`` (6 squarings of the Pade step) for which the step response
#: is the augmented exponential's last column; beyond it, the rest state less the decay.
_EARLY = 5.371920351148152 * 64
#: Outputs of the closed loop's frequency response, each per rad of reference.
OUTPUTS = ("theta", "q", "twist", "u")


def _numerator(j, Kp, output):
    """``Kp`` times the numerator of ``output / r``, highest power first."""
    if output == "theta":
        return Kp * np.array([j.Jl, j.c, j.k])
    if output == "q":
        return Kp * (np.array([j.c, j.k]) if j.c > 0.0 else np.array([j.k]))
    if output == "twist":
        return Kp * np.array([j.Jl, 0.0, 0.0])
    J = j.total_inertia
    return Kp * np.array([j.Jm * j.Jl, j.c * J, j.k * J, 0.0, 0.0])


def _zeros(j, output):
    """Zeros of ``output / r``, complex array."""
    if output == "theta":
        return np.roots([j.Jl, j.c, j.k]).astype(complex)
    if output == "q":
        return np.array([-j.k / j.c], dtype=complex) if j.c > 0.0 else np.zeros(0, complex)
    if output == "twist":
        return np.zeros(2, complex)
    J = j.total_inertia
    return np.concatenate([np.zeros(2, complex),
                           np.roots([j.Jm * j.Jl, j.c * J, j.k * J]).astype(complex)])


def _rational(num, den, s, w0):
    """``num(s)/den(s)`` at complex `s` (1-d), without overflow: above ``|s| = w0`` both over ``s**4``."""
    out = np.empty(s.shape, dtype=complex)
    big = np.abs(s) > w0
    small = ~big
    out[small] = np.polyval(num, s[small]) / np.polyval(den, s[small])
    if big.any():
        r = 1.0 / s[big]
        deg = len(num) - 1
        out[big] = (np.polyval(num[::-1], r) * r ** (len(den) - 1 - deg)
                    / np.polyval(den[::-1], r))
    return out


def _arg(w, roots):
    """Continuous angles of ``j w - root`` summed over `roots`, rad, at frequencies `w` (1-d)."""
    total = np.zeros(w.shape)
    for z in roots:
        if z == 0:
            total += 0.5 * np.pi  # j w for w > 0 (its limit at w = 0)
        elif z.real <= 0.0:
            total += np.arctan2(w - z.imag, -z.real + 0.0)
        else:
            total += np.pi + np.arctan2(z.imag - w, z.real)
    return total


class StepResponse:
    """The exact closed-loop response to a step of the reference, from rest.

    Created by :meth:`PDLoop.step`. Before the step (at ``t = 0``) the joint
    rests at ``theta = q = 0``; from ``t = 0`` on the reference is `r`
    (the torque jumps to ``Kp r`` at ``t = 0``: right-continuous). Arrays
    have the shape ``S`` of the times; a scalar time gives 0-d values that
    behave as floats. Calling it, ``resp(t_new)``, evaluates the same step at
    other times.

    Parameters
    ----------
    loop : PDLoop
        The closed loop.
    t : float or array_like
        Times, s; any shape, finite and >= 0.
    r : float
        Reference step, rad.

    Attributes
    ----------
    loop : PDLoop
        The closed loop.
    r : float
        The reference step, rad.
    t : ndarray, shape S
        Times, s.
    theta, q : ndarray, shape S
        Motor coordinate (joint side) and load angle, rad.
    theta_dot, q_dot : ndarray, shape S
        Motor and load speeds, rad/s.
    state : ndarray, shape (4,) + S
        ``[theta, q, theta_dot, q_dot]`` stacked along the first axis.
    twist, twist_rate : ndarray, shape S
        ``theta - q`` (rad) and ``theta_dot - q_dot`` (rad/s).
    u : ndarray, shape S
        Motor torque of the law, ``Kp (r - y) - Kd y'``, N m.
    load_error : ndarray, shape S
        ``q - r``, rad.
    """

    def __init__(self, loop, t, r):
        self.loop = loop
        self.r = validate.real(r, "r", "rad")
        self.t = validate.times(t, "t", "s")
        flat = self.t.reshape(-1)
        if flat.size and self.r != 0.0:
            A, b, w = loop._scaled
            x = np.empty((4, flat.size))
            # Early: the last column of exp([[A, b r], [0, 0]] t), the state itself (no
            # cancellation at small t). Later (more than 6 squarings, where their rounding
            # would add up): x = x_ss - exp(A t) x_ss, x_ss = [r, r, 0, 0] the rest state.
            early = np.abs(A).sum(axis=0).max() * flat <= _EARLY
            if early.any():
                te = flat[early]
                M = np.zeros((te.size, 5, 5))
                M[:, :4, :4] = A[None] * te[:, None, None]
                M[:, :4, 4] = (b * self.r)[None] * te[:, None]
                x[:, early] = expm(M)[:, :4, 4].T
            if not early.all():
                tl = flat[~early]
                rest = np.array([self.r, self.r, 0.0, 0.0])
                with np.errstate(over="ignore", invalid="ignore"):
                    x[:, ~early] = rest[:, None] - (expm(A[None] * tl[:, None, None])
                                                    @ rest).T
            x *= np.array([1.0, 1.0, w, w])[:, None]
            if not np.all(np.isfinite(x)):
                raise ValueError(f"t (s): the unstable loop's response leaves floating-point "
                                 f"range by t = {float(flat.max())!r} s; ask for earlier times")
        else:
            x = np.zeros((4, flat.size))
        self._x = x.reshape((4,) + self.t.shape)

    def __call__(self, t) -> "StepResponse":
        """Return the same step evaluated at other times.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, finite and >= 0.

        Returns
        -------
        StepResponse
        """
        return StepResponse(self.loop, t, self.r)

    def __repr__(self):
        return f"StepResponse({self.loop!r}, t.shape={self.t.shape}, r={self.r!r})"

    theta = property(lambda self: self._x[0][()], doc="Motor coordinate, rad, shape of ``t``.")
    q = property(lambda self: self._x[1][()], doc="Load angle, rad, shape of ``t``.")
    theta_dot = property(lambda self: self._x[2][()], doc="Motor speed, rad/s, shape of ``t``.")
    q_dot = property(lambda self: self._x[3][()], doc="Load speed, rad/s, shape of ``t``.")

    @property
    def state(self):
        """``[theta, q, theta_dot, q_dot]`` (rad, rad/s), shape ``(4,) + t.shape``; a copy."""
        return self._x.copy()

    @property
    def twist(self):
        """``theta - q``, rad, shape of ``t``."""
        return (self._x[0] - self._x[1])[()]

    @property
    def twist_rate(self):
        """``theta_dot - q_dot``, rad/s, shape of ``t``."""
        return (self._x[2] - self._x[3])[()]

    @property
    def u(self):
        """Motor torque ``Kp (r - y) - Kd y'``, N m, shape of ``t``."""
        i = 0 if self.loop.sensor == "motor" else 1
        return (self.loop.Kp * (self.r - self._x[i]) - self.loop.Kd * self._x[i + 2])[()]

    @property
    def load_error(self):
        """``q - r``, rad, shape of ``t``."""
        return (self._x[1] - self.r)[()]


class LoopFrequencyResponse:
    """Steady-state response of the closed loop to the reference ``r = exp(j omega t)``.

    Created by :meth:`PDLoop.frequency_response`: each complex value is the
    transfer function of the module docstring at ``s = j omega``, the motion
    ``Re(G exp(j omega t))`` for ``r = cos(omega t)`` rad once the transient
    has died out, which it does only when the loop is stable (for an
    unstable loop the values are still the transfer function, but no steady
    state exists). Arrays are read-only.

    Parameters
    ----------
    loop : PDLoop
        The closed loop.
    omega : float or array_like
        Angular frequencies, rad/s; any shape ``S``, finite and >= 0.

    Attributes
    ----------
    loop : PDLoop
        The closed loop.
    omega : ndarray, shape S
        Angular frequencies, rad/s.
    theta, q : ndarray of complex, shape S
        ``theta/r`` and ``q/r``, rad/rad; both 1 at ``omega = 0``.
    twist : ndarray of complex, shape S
        ``(theta - q)/r``, rad/rad; 0 at ``omega = 0``.
    u : ndarray of complex, shape S
        Motor torque per reference, ``u/r``, N m/rad; 0 at ``omega = 0``.
    """

    def __init__(self, loop, omega):
        w = validate.values(omega, "omega", "rad/s")
        if w.size and w.min() < 0.0:
            raise ValueError(f"omega (rad/s) must be 0 or greater, got {float(w.min())!r}")
        self.loop = loop
        self.omega = w
        self.omega.setflags(write=False)
        s = 1j * w.reshape(-1)
        w0 = loop._w0
        for name in OUTPUTS:
            v = _rational(_numerator(loop.joint, loop.Kp, name), loop.characteristic, s, w0)
            v = v.reshape(w.shape)
            v.setflags(write=False)
            setattr(self, name, v)

    def _values(self, output):
        if output not in OUTPUTS:
            raise ValueError(f"output must be one of {', '.join(map(repr, OUTPUTS))}, "
                             f"got {output!r}")
        return getattr(self, output)

    def magnitude(self, output="q"):
        """Magnitude ``|G(j omega)|`` of one response.

        Parameters
        ----------
        output : {"theta", "q", "twist", "u"}, default "q"
            Which response (rad/rad, or N m/rad for ``u``).

        Returns
        -------
        ndarray, shape S
        """
        return np.abs(self._values(output))

    def magnitude_db(self, output="q"):
        """Magnitude in decibels, ``20 log10 |G|``, dB (of rad/rad, or of N m/rad for ``u``).

        Parameters
        ----------
        output : {"theta", "q", "twist", "u"}, default "q"
            Which response.

        Returns
        -------
        ndarray, shape S
            ``-inf`` where the magnitude is 0.
        """
        with np.errstate(divide="ignore"):
            return 20.0 * np.log10(self.magnitude(output))

    def phase_deg(self, output="q"):
        """Continuous (Bode) phase of one response, degrees.

        The sum of the angles of the transfer function's factors, ``sum
        arg(j omega - zero) - sum arg(j omega - pole)``, so it does not
        depend on how `omega` is sampled. It starts at 0 for ``theta`` and
        ``q`` (at 180 degrees for ``twist`` and ``u``, which start as ``s**2``)
        and jumps by 180 degrees only where an undamped zero sits on the
        axis (``theta`` at the antiresonance when ``c = 0``).

        Parameters
        ----------
        output : {"theta", "q", "twist", "u"}, default "q"
            Which response.

        Returns
        -------
        ndarray, shape S
        """
        self._values(output)
        w = self.omega.reshape(-1)
        phase = _arg(w, _zeros(self.loop.joint, output)) - _arg(w, self.loop.poles)
        return np.degrees(phase).reshape(self.omega.shape)


def _squared_magnitude(p, w0):
    """``|p(j w0 sqrt(xi))|**2`` as a polynomial in ``xi`` (lowest power first)."""
    P = np.polynomial.polynomial
    low = np.asarray(p, dtype=float)[::-1] * w0 ** np.arange(len(p))
    even = np.zeros((len(p) + 1) // 2)
    odd = np.zeros(max(len(p) // 2, 1))
    for i, v in enumerate(low):
        sign = -1.0 if (i // 2) % 2 else 1.0
        if i % 2 == 0:
            even[i // 2] = sign * v
        else:
            odd[i // 2] = sign * v
    return P.polyadd(P.polymul(even, even), P.polymulx(P.polymul(odd, odd)))


def _crossing(loop, output) -> float:
    num = _numerator(loop.joint, loop.Kp, output)
    den = loop.characteristic
    w0 = loop._w0
    scale = float(np.abs(den).max() * w0 ** 4)

    def h(w):  # |G(j w)|**2 - 1/2, positive below the crossing
        g = _rational(num, den, np.array([1j * w]), w0)[0]
        return (g.real * g.real + g.imag * g.imag) - 0.5

    f = np.polynomial.polynomial.polysub(2.0 * _squared_magnitude(num / scale, w0),
                                         _squared_magnitude(den / scale, w0))
    roots = np.polynomial.polynomial.polyroots(f)
    real = np.sort(roots.real[(np.abs(roots.imag) <= 1e-5 * np.abs(roots)) & (roots.real > 0)])
    for xi in real:
        w = w0 * math.sqrt(xi)
        for spread in (1e-9, 1e-6, 1e-3):
            lo, hi = w * (1.0 - spread), w * (1.0 + spread)
            if h(lo) > 0.0 >= h(hi):
                return _bisect(h, lo, hi)
    # Not reached in practice (f(0) > 0 > f(inf) makes a real root): scan, then bisect.
    grid = w0 * np.logspace(-12, 6, 20001)
    values = np.array([h(w) for w in grid])
    i = int(np.flatnonzero(values <= 0.0)[0])
    return _bisect(h, grid[i - 1], grid[i])
