"""PD position control of the flexible joint, with the motor or the load encoder (lesson 11).

The front function is :func:`pd_loop`; :func:`critical_bandwidth`,
:func:`root_locus` and :func:`held_load` answer the lesson's questions about
it. Symbols and units are those of ``docs/conventions.md``; the load torque
is 0 throughout.

**The law.** The motor torque is ``u = Kp (r - y) - Kd y'`` for a reference
angle ``r`` (rad) and the measured angle ``y``: ``y = theta`` with the motor
encoder (``sensor="motor"``, collocated: sensor and torque on the same
inertia) or ``y = q`` with the load encoder (``sensor="load"``,
non-collocated). The derivative acts on the measurement, not the error, so a
step of ``r`` makes a step of torque, not an impulse. The gains are tuned as
for a rigid body of inertia ``J = Jm + Jl`` (:func:`pd_gains`): ``Kp = J
omega_b**2``, ``Kd = 2 zeta J omega_b``, so that a rigid joint would have
two poles of natural frequency ``omega_b`` (the target bandwidth, rad/s) and
damping ratio ``zeta`` (0.7 by default).

**The closed loop.** With ``s`` the Laplace variable, the equations of
motion give (frequency.py derives the same)::

    D(s)   = Jm Jl s**2 + c J s + k J
    theta/u = N_theta / (s**2 D),   N_theta = Jl s**2 + c s + k
    q/u     = N_q     / (s**2 D),   N_q     = c s + k

and with ``u = Kp r - (Kp + Kd s) y``, ``y/u = N_y / (s**2 D)``::

    characteristic polynomial   Delta(s) = s**2 D(s) + (Kd s + Kp) N_y(s)
    theta/r = Kp N_theta / Delta,   q/r = Kp N_q / Delta,
    twist/r = Kp Jl s**2 / Delta,   u/r = Kp s**2 D / Delta

(:func:`characteristic_polynomial`, highest power first). Both ``theta/r``
and ``q/r`` are 1 at ``s = 0``: the loop ends at ``theta = q = r``.

**Stability and the held load** (:mod:`flexjoint.core.stability`): the motor loop is
stable at every gain, the load loop only below :func:`critical_bandwidth`, and a stiff
motor loop leaves the load swinging as :func:`held_load`.

**Exact step response** (:mod:`flexjoint.core.loop_response`): :meth:`PDLoop.step`
evaluates the closed loop from rest under a constant reference by the matrix exponential
of its augmented 5x5 state matrix (:mod:`flexjoint.core.expm`): no integrator, no
tolerance, any times.

**The browser twin** is ``core/control.js``: the same gains, polynomial, poles (its own
root finder, ``core/polynomial.js``, polished the same way), critical bandwidth and step
response, for lesson 11's panel.

Examples
--------
>>> from flexjoint import Joint
>>> j = Joint(k=8.0, c=0.2)
>>> loop = pd_loop(j, 5.0, sensor="load")
>>> print(loop.Kp, round(loop.Kd, 6), loop.stable)
2.5 0.7 True
>>> print(f"{critical_bandwidth(j, 'load'):.6f}", critical_bandwidth(j, "motor"))
9.051750 inf
>>> print(f"{loop.step(1.0).q:.6f}")  # rad, for a 1 rad step: the load overshoots
1.035968
"""

from __future__ import annotations

import math
from functools import cached_property
from itertools import permutations
from typing import NamedTuple

import numpy as np

from . import validate
from .loop_response import OUTPUTS, LoopFrequencyResponse, StepResponse, _crossing
from .model import Joint, require_joint
from .stability import (
    DEFAULT_ZETA,
    SENSORS,
    HeldLoad,
    _sensor,
    _zeta,
    critical_bandwidth,
    held_load,
)

__all__ = ["SENSORS", "DEFAULT_ZETA", "PDGains", "pd_gains", "characteristic_polynomial",
           "pd_loop", "PDLoop", "HeldLoad", "held_load", "critical_bandwidth", "root_locus",
           "OUTPUTS", "StepResponse", "LoopFrequencyResponse"]

class PDGains(NamedTuple):
    """The gains of the rigid-body tuning.

    Attributes
    ----------
    Kp : float
        Proportional gain ``J omega_b**2``, N m/rad.
    Kd : float
        Derivative gain ``2 zeta J omega_b``, N m s/rad.
    """

    Kp: float
    Kd: float


def pd_gains(joint: Joint, bandwidth, zeta=DEFAULT_ZETA) -> PDGains:
    """PD gains that give a rigid body of inertia ``Jm + Jl`` the bandwidth `bandwidth`.

    Parameters
    ----------
    joint : Joint
        Only the total inertia ``J = Jm + Jl`` (kg m^2) is used.
    bandwidth : float
        Target bandwidth ``omega_b``, rad/s, > 0: the natural frequency of
        the rigid loop's two poles.
    zeta : float, default 0.7
        Their damping ratio, dimensionless, > 0.

    Returns
    -------
    PDGains
        ``(Kp, Kd)`` = ``(J omega_b**2, 2 zeta J omega_b)`` in N m/rad and
        N m s/rad.

    Raises
    ------
    ValueError, TypeError
        `bandwidth` or `zeta` is not a positive finite number, or the gains
        leave floating-point range; the message names it and its unit.

    Examples
    --------
    >>> pd_gains(Joint(k=8.0), 10.0)
    PDGains(Kp=10.0, Kd=1.4)
    """
    require_joint(joint)
    wb = validate.positive(bandwidth, "bandwidth", "rad/s")
    z = _zeta(zeta)
    J = joint.total_inertia
    Kp, Kd = J * wb * wb, 2.0 * z * J * wb
    if not (0.0 < Kp < math.inf and 0.0 < Kd < math.inf):
        raise ValueError(f"bandwidth (rad/s) = {bandwidth!r} with zeta = {zeta!r} gives gains "
                         f"Kp = {Kp!r} N m/rad, Kd = {Kd!r} N m s/rad outside floating-point "
                         "range")
    return PDGains(Kp, Kd)


def characteristic_polynomial(joint: Joint, Kp, Kd, sensor="motor") -> np.ndarray:
    """Coefficients of the closed loop's characteristic polynomial, highest power first.

    ``Delta(s) = s**2 D(s) + (Kd s + Kp) N_y(s)`` with ``D = Jm Jl s**2 +
    c J s + k J`` and ``N_y = Jl s**2 + c s + k`` (motor encoder) or ``c s +
    k`` (load encoder); see the module docstring.

    Parameters
    ----------
    joint : Joint
        Stiffness (N m/rad), damping (N m s/rad) and inertias (kg m^2).
    Kp : float
        Proportional gain, N m/rad, > 0.
    Kd : float
        Derivative gain, N m s/rad, >= 0.
    sensor : {"motor", "load"}, default "motor"
        The encoder the loop reads.

    Returns
    -------
    ndarray, shape (5,)
        ``[a4, a3, a2, a1, a0]``, the coefficients of ``s**4 .. s**0``:
        ``a4 = Jm Jl`` (kg^2 m^4), ..., ``a0 = Kp k`` (N^2 m^2/rad^2); each
        term ``a_i s**i`` has the units of ``a0``.

    Raises
    ------
    ValueError, TypeError
        A gain is out of range or not a number, `sensor` is unknown, or a
        coefficient leaves floating-point range.

    Examples
    --------
    >>> characteristic_polynomial(Joint(k=8.0, c=0.2), 10.0, 1.4, "load")
    array([1.60e-03, 2.00e-02, 1.08e+00, 1.32e+01, 8.00e+01])
    """
    require_joint(joint)
    Kp = validate.positive(Kp, "Kp", "N m/rad")
    Kd = validate.nonnegative(Kd, "Kd", "N m s/rad")
    return _coefficients(joint, Kp, Kd, _sensor(sensor))


def _coefficients(j: Joint, Kp, Kd, sensor):
    k, c, Jm, Jl, J = j.k, j.c, j.Jm, j.Jl, j.total_inertia
    if sensor == "motor":
        a = [Jm * Jl, c * J + Kd * Jl, k * J + Kp * Jl + Kd * c, Kp * c + Kd * k, Kp * k]
    else:
        a = [Jm * Jl, c * J, k * J + Kd * c, Kd * k + Kp * c, Kp * k]
    a = np.array(a)
    if not (np.all(np.isfinite(a)) and a[-1] > 0.0):
        raise ValueError(f"the gains Kp = {Kp!r} N m/rad, Kd = {Kd!r} N m s/rad are too extreme "
                         f"for {j!r}: the characteristic polynomial leaves floating-point range")
    return a


def _state_matrix(j: Joint, Kp, Kd, sensor):
    """Closed-loop ``A`` (4x4) and ``b`` (4,) of ``x' = A x + b r``, ``x = [theta, q, theta_dot, q_dot]``."""
    k, c, Jm, Jl = j.k, j.c, j.Jm, j.Jl
    if sensor == "motor":
        motor = [-(k + Kp) / Jm, k / Jm, -(c + Kd) / Jm, c / Jm]
    else:
        motor = [-k / Jm, (k - Kp) / Jm, -c / Jm, (c - Kd) / Jm]
    A = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], motor,
                  [k / Jl, -k / Jl, c / Jl, -c / Jl]])
    return A, np.array([0.0, 0.0, Kp / Jm, 0.0])


def _speed_scale(A) -> float:
    """A power of two near ``sqrt(max |stiffness block|)``, 1/s: the speeds are divided by it.

    ``[theta, q, theta_dot/w, q_dot/w]`` makes the state matrix's blocks of
    one size (an exact similarity, as ``w`` is a power of two), which helps
    both the eigenvalues and the exponential.
    """
    return math.ldexp(1.0, round(0.5 * math.log2(float(np.abs(A[2:, :2]).max()))))


def _sorted(p):
    """Poles in the documented order: by modulus, then imaginary part, then real part."""
    return p[np.lexsort((p.real, p.imag, np.abs(p)))]


def _poles(A, a):
    """Eigenvalues of ``A`` (balanced), each polished by Newton's method on the quartic `a`.

    The eigenvalues are good to about ``eps * |A|``, which for a slow pole
    beside fast ones is a large relative error; a few Newton steps on the
    characteristic polynomial (kept only while they shrink its value) make
    each pole good to about ``eps`` relative to itself. Conjugate pairs stay
    exactly conjugate and real poles real (the arithmetic is symmetric).
    """
    w = _speed_scale(A)
    S = np.array([1.0, 1.0, w, w])
    p = np.linalg.eigvals(A * (S[None, :] / S[:, None])).astype(complex)
    scale = float(np.abs(p).max())
    z = p / scale
    b = a * scale ** np.arange(4, -1, -1)  # Delta(scale z) / scale**0, highest first
    b = b / np.abs(b).max()
    db = np.polyder(b)
    value = np.abs(np.polyval(b, z))
    for _ in range(4):
        step = np.polyval(b, z) / np.polyval(db, z)
        new = z - np.where(np.isfinite(step), step, 0.0)
        new_value = np.abs(np.polyval(b, new))
        better = new_value < value
        if not better.any():
            break
        z = np.where(better, new, z)
        value = np.where(better, new_value, value)
    return _sorted(z * scale)


class PDLoop:
    """A flexible joint under PD position control with one encoder.

    Created by :func:`pd_loop`. Units as in ``docs/conventions.md``.

    Parameters
    ----------
    joint : Joint
        The joint.
    bandwidth : float
        Target bandwidth of the rigid-body tuning, rad/s.
    sensor : {"motor", "load"}
        The encoder the loop reads.
    zeta : float
        Damping ratio of the tuning, dimensionless.

    Attributes
    ----------
    joint : Joint
        The joint.
    sensor : str
        ``"motor"`` (``y = theta``) or ``"load"`` (``y = q``).
    bandwidth : float
        Target bandwidth ``omega_b``, rad/s.
    zeta : float
        Damping ratio of the tuning, dimensionless.
    Kp : float
        ``J omega_b**2``, N m/rad.
    Kd : float
        ``2 zeta J omega_b``, N m s/rad.
    characteristic : ndarray, shape (5,)
        Coefficients of ``Delta(s) = s**2 D + (Kd s + Kp) N_y``, highest
        power first (:func:`characteristic_polynomial`).
    state_matrix : ndarray, shape (4, 4)
        ``A`` of ``x' = A x + b r``, ``x = [theta, q, theta_dot, q_dot]``,
        1/s and 1/s^2.
    input_matrix : ndarray, shape (4,)
        ``b`` of the same equation, ``[0, 0, Kp/Jm, 0]``, 1/s^2.
    poles : ndarray of complex, shape (4,)
        Closed-loop poles, 1/s: the eigenvalues of ``A`` polished as roots
        of the characteristic polynomial (Newton), sorted by modulus,
        then by imaginary part (so a conjugate pair is ``p, conj(p)`` with
        the negative imaginary part first), then by real part.
    critical_bandwidth : float
        :func:`critical_bandwidth` of the joint, sensor and tuning, rad/s
        (``inf`` for the motor encoder, ``0.0`` for the load encoder without
        damping).
    stable : bool
        ``bandwidth < critical_bandwidth(joint, sensor, zeta)``: every pole in
        the open left half-plane, decided by the Routh-Hurwitz test in closed
        form (:mod:`flexjoint.core.stability`), not by the computed poles, so
        a loop just below the critical bandwidth is stable however close
        its poles come to the imaginary axis (and the browser twin decides
        alike).
    held : HeldLoad
        The oscillator of the load against a held motor (:func:`held_load`).
    load_pole : complex
        The closed-loop pole nearest to ``held.pole``, 1/s: with the motor
        encoder it tends to it as ``omega_b`` grows.
    load_pole_frequency : float
        ``|load_pole|``, rad/s (tends to the antiresonance ``sqrt(k/Jl)``).
    load_pole_damping : float
        ``-Re(load_pole)/|load_pole|``, dimensionless (tends to ``zeta_a``).
    load_bandwidth : float
        ``-3 dB`` bandwidth of ``|q/r|``, rad/s (:meth:`bandwidth`); ``nan``
        when the loop is not stable.
    """

    def __init__(self, joint, bandwidth, sensor, zeta):
        self.joint = require_joint(joint)
        self.sensor = _sensor(sensor)
        self.Kp, self.Kd = pd_gains(joint, bandwidth, zeta)
        self.bandwidth = float(bandwidth)
        self.zeta = float(zeta)
        self.characteristic = _coefficients(joint, self.Kp, self.Kd, self.sensor)
        self.state_matrix, self.input_matrix = _state_matrix(joint, self.Kp, self.Kd,
                                                             self.sensor)
        for a in (self.characteristic, self.state_matrix, self.input_matrix):
            a.setflags(write=False)
        if not np.all(np.isfinite(self.state_matrix)):
            raise ValueError(f"bandwidth (rad/s) = {bandwidth!r} is too large for {joint!r}: "
                             "the closed-loop state matrix leaves floating-point range")
        self.poles = _poles(self.state_matrix, self.characteristic)
        self.poles.setflags(write=False)
        p = self.poles
        self.critical_bandwidth = critical_bandwidth(joint, self.sensor, self.zeta)
        self.stable = self.bandwidth < self.critical_bandwidth
        self.held = held_load(joint)
        self.load_pole = complex(p[np.argmin(np.abs(p - self.held.pole))])
        self.load_pole_frequency = abs(self.load_pole)
        self.load_pole_damping = -self.load_pole.real / self.load_pole_frequency

    def __repr__(self):
        return (f"PDLoop({self.joint!r}, bandwidth={self.bandwidth!r}, sensor={self.sensor!r}, "
                f"zeta={self.zeta!r})")

    @cached_property
    def _w0(self):
        """Largest pole modulus, rad/s: the frequency scale of the loop."""
        return float(np.abs(self.poles).max())

    @cached_property
    def _scaled(self):
        """``(A_s, b_s, w)``: the state matrix with the speeds divided by ``w`` (1/s)."""
        A, b = self.state_matrix, self.input_matrix
        w = _speed_scale(A)
        S = np.array([1.0, 1.0, w, w])
        return A * (S[None, :] / S[:, None]), b / S, w

    def step(self, t, r=1.0) -> StepResponse:
        """Exact response to a reference step `r` at ``t = 0``, from rest at 0.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, finite and >= 0.
        r : float, default 1.0
            The reference after the step, rad.

        Returns
        -------
        StepResponse
            States, twist and torque of the shape of `t`.

        Raises
        ------
        ValueError
            An input is invalid, or the loop is unstable and its response
            overflows by the latest time.

        Examples
        --------
        >>> loop = pd_loop(Joint(k=8.0, c=0.2), 20.0, "motor")
        >>> print(loop.step([0.0, 2.0]).q.round(6))
        [0.       0.972293]
        """
        return StepResponse(self, t, r)

    def frequency_response(self, omega) -> LoopFrequencyResponse:
        """The closed loop's transfer functions from the reference at ``s = j omega``.

        Parameters
        ----------
        omega : float or array_like
            Angular frequencies, rad/s; any shape, finite and >= 0.

        Returns
        -------
        LoopFrequencyResponse
            Complex ``theta``, ``q``, ``twist`` (per rad) and ``u`` (N m per
            rad), with magnitude, dB and continuous phase helpers.
        """
        return LoopFrequencyResponse(self, omega)

    def bandwidth_of(self, output="q") -> float:
        """``-3 dB`` bandwidth of ``|theta/r|`` or ``|q/r|``, rad/s.

        The lowest frequency at which the magnitude falls through
        ``1/sqrt(2)`` (both start at 1 at ``omega = 0``). It is a root of the
        polynomial ``2 |Kp N(j omega)|**2 - |Delta(j omega)|**2`` in
        ``omega**2``: the candidates come from its roots, the first one at
        which ``|G| - 1/sqrt(2)`` changes sign is refined by bisection to
        adjacent floats. A frequency where the magnitude only touches
        ``1/sqrt(2)`` does not count.

        Parameters
        ----------
        output : {"q", "theta"}, default "q"
            Which response.

        Returns
        -------
        float
            rad/s; ``nan`` when the loop is not stable (no steady state).
        """
        if output not in ("q", "theta"):
            raise ValueError(f"output must be 'q' or 'theta' (the responses that start at 1), "
                             f"got {output!r}")
        if not self.stable:
            return math.nan
        return _crossing(self, output)

    @cached_property
    def load_bandwidth(self):
        """``-3 dB`` bandwidth of ``|q/r|``, rad/s; ``nan`` when the loop is not stable."""
        return self.bandwidth_of("q")


def pd_loop(joint: Joint, bandwidth, sensor="motor", zeta=DEFAULT_ZETA) -> PDLoop:
    """A flexible joint under PD control ``u = Kp (r - y) - Kd y'`` tuned for a bandwidth.

    Parameters
    ----------
    joint : Joint
        Stiffness, damping and the two inertias.
    bandwidth : float
        Target bandwidth ``omega_b``, rad/s, > 0: ``Kp = J omega_b**2``,
        ``Kd = 2 zeta J omega_b`` with ``J = Jm + Jl``.
    sensor : {"motor", "load"}, default "motor"
        ``"motor"``: ``y = theta`` (collocated); ``"load"``: ``y = q``.
    zeta : float, default 0.7
        Damping ratio of the rigid-body tuning, dimensionless, > 0.

    Returns
    -------
    PDLoop
        Gains, characteristic polynomial, poles, ``stable``, the held-load
        pole and bandwidth, and the exact step and frequency responses.

    Raises
    ------
    ValueError, TypeError
        An input is not a positive finite number, `sensor` is unknown, or
        the loop's numbers leave floating-point range; the message names the
        parameter and its unit.

    See Also
    --------
    critical_bandwidth, root_locus, held_load

    Examples
    --------
    >>> loop = pd_loop(Joint(k=8.0, c=0.2), 100.0)
    >>> print(f"{loop.load_pole_frequency:.4f} {loop.load_pole_damping:.4f}")  # vs 10, 0.125
    9.9606 0.1241
    >>> print(f"{loop.load_bandwidth:.4f} {held_load(loop.joint).bandwidth:.4f}")  # rad/s
    15.5517 15.7090
    """
    return PDLoop(joint, bandwidth, sensor, zeta)


def root_locus(joint: Joint, bandwidths, sensor="motor", zeta=DEFAULT_ZETA) -> np.ndarray:
    """Closed-loop poles over an array of bandwidths, continued branch by branch.

    Parameters
    ----------
    joint : Joint
        Stiffness, damping and the two inertias.
    bandwidths : array_like, shape (n,)
        Target bandwidths ``omega_b``, rad/s, each > 0; pass them in
        increasing order for continuous branches.
    sensor : {"motor", "load"}, default "motor"
        The encoder the loop reads.
    zeta : float, default 0.7
        Damping ratio of the rigid-body tuning, dimensionless, > 0.

    Returns
    -------
    ndarray of complex, shape (n, 4)
        Row ``i`` holds the poles (1/s) at ``bandwidths[i]``: row 0 in the
        order of :attr:`PDLoop.poles`, every later row permuted to continue
        the branches of the row before it (of the 24 orders, the one with
        the least sum of squared distances), so ``out[:, m]`` is one branch
        to draw as a line.

    Raises
    ------
    ValueError, TypeError
        A bandwidth is not positive and finite, `bandwidths` is not 1-d, or
        another input is invalid.

    Examples
    --------
    >>> loci = root_locus(Joint(k=8.0, c=0.2), [1.0, 2.0, 4.0], "load")
    >>> loci.shape
    (3, 4)
    """
    require_joint(joint)
    sensor = _sensor(sensor)
    z = _zeta(zeta)
    w = validate.values(bandwidths, "bandwidths", "rad/s")
    if w.ndim != 1:
        raise ValueError(f"bandwidths (rad/s) must be a 1-d array, got shape {w.shape}")
    if w.size and w.min() <= 0.0:
        raise ValueError(f"bandwidths (rad/s) must be greater than 0, got {float(w.min())!r}")
    out = np.empty((w.size, 4), dtype=complex)
    orders = np.array(list(permutations(range(4))))
    for i, wb in enumerate(w):
        p = pd_loop(joint, float(wb), sensor, z).poles
        if i:
            cost = (np.abs(p[orders] - out[i - 1]) ** 2).sum(axis=1)
            p = p[orders[int(np.argmin(cost))]]
        out[i] = p
    return out
