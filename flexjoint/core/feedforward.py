"""Plan a rest-to-rest move the flexible joint can follow: flat feedforward (lesson 12).

The front functions are :func:`flat_feedforward` and, for comparison,
:func:`rigid_feedforward`; both return a :class:`Feedforward` plan whose
:meth:`~Feedforward.response` is the exact motion of a joint (the one
planned for, or a "true" one that differs from it) under the planned torque.
Symbols and units are those of ``docs/conventions.md``; the load torque is 0.

**The flat output.** With ``J = Jm + Jl`` the joint's transfer functions
are ``q/u = (c s + k)/(s**2 D)`` and ``theta/u = (Jl s**2 + c s + k)/(s**2
D)``, ``D = Jm Jl s**2 + c J s + k J``. Define ``y`` by ``u = (s**2 D / k)
y``; then every state is a combination of ``y`` and its derivatives::

    q       = y + (c/k) y'
    theta   = y + (c/k) y' + (Jl/k) y''          (twist = (Jl/k) y'')
    u       = J y'' + (c J / k) y''' + (Jm Jl / k) y''''

Check against the equations: the twist is ``(Jl/k) y''``, so the coupling
torque is ``k twist + c twist' = Jl (y'' + (c/k) y''') = Jl q''``, the load
equation; and ``Jm theta'' + Jl q'' = J y'' + (c J/k) y''' + (Jm Jl/k)
y'''' = u``, the sum of the two equations. (With damping the load is not
``y`` itself: it leads it by ``(c/k) y'``.)

**The path.** ``y(t) = D_move s(t/T)`` with the 9th-order polynomial
``s(tau) = 126 tau**5 - 420 tau**6 + 540 tau**7 - 315 tau**8 + 70 tau**9``,
the one with ``s(0) = 0``, ``s(1) = 1`` and its 1st to 4th derivatives 0 at
both ends. So ``u`` is continuous (0 at both ends) and at ``T`` the planned
joint is at rest at ``theta = q = D_move``: nothing is left to ring. The
rigid plan ``u = J y''`` ignores the spring and leaves the twist swinging.
The derivatives of ``s`` are evaluated about the nearer end, as ``s(tau) =
1 - s(1 - tau)`` (the path is symmetric), so those the boundary conditions
set to 0 are exactly 0 at both ends.

**The exact response** of any joint to such a torque (a polynomial of degree
7 in ``t`` on ``[0, T]``, 0 after) uses the modal split of
:mod:`flexjoint.core.exact`. Write the torque as ``u = D_move (g2 s'' + g3
s''' + g4 s'''')`` in the derivatives of the path (``g3 = g4 = 0`` for the
rigid plan). The mean angle ``alpha`` is ``u/J`` integrated twice, ``(T**2
D_move/J) (g2 s + g3 s' + g4 s'')``: exact, and at rest at ``D_move
J_plan/J`` after ``T``. The twist is the planned twist (flat: ``twist_m =
(Jl/k) y''`` of the plan's joint; rigid: ``twist_m = 0``) plus a difference
``e`` that starts at rest and obeys the twist equation of the joint that
moves, ``mu e'' + c e' + k e = rho2 s'' + rho3 s''' + rho4 s''''``, whose
right side, ``(Jl/J) u - (mu twist_m'' + c twist_m' + k twist_m)``, vanishes
when that joint is the plan's and the plan is flat. On ``[0, T]``:

* ``e = e_p + e_h``. The particular solution ``e_p`` is the right side
  through ``1/(k + c p + mu p**2) = b0 + b1 p + ...`` (``p`` the time
  derivative; the series ends, the right side being a polynomial), so a
  combination ``sum gamma_m s^(m)``, ``m = 2 .. 9``, of the path's own
  derivatives; ``e_h`` is the free twist (:func:`flexjoint.solve`) that
  starts at ``-e_p(0)``, ``-e_p'(0)``. It is what the browser computes too
  (``core/feedforward.js``). Its terms grow like ``(omega_n T)**-7`` while
  the twist does not, so it is used while ``T min(omega_n, k/c) >= 3``
  (:data:`SERIES_FROM`; there the rounding stays below about 1e-12 of the
  twist's size);
* shorter moves solve one linear system with the right side's generator
  (``z_n = tau**n``, ``z_n' = n z_(n-1)``: 10 states in the scaled time
  ``tau = t/T``) by its matrix exponential (:mod:`flexjoint.core.expm`).

After ``T`` the twist is free and :func:`flexjoint.solve` continues it from
its state at ``T``. No integrator, no tolerance, any times; on the plan's
own joint the flat plan leaves a twist of rounding size.

**What a move leaves** (:class:`MoveOutcome`). After ``T`` the torque is 0,
the mean angle keeps the speed it has at ``T`` (0 for both plans: the
torque's impulse is 0) and the twist rings freely::

    twist(t) = R exp(-sigma (t - T)) cos(omega_d (t - T) - phi),
    R = sqrt(x**2 + ((v + sigma x)/omega_d)**2)

with ``x`` and ``v`` the twist and its rate at ``T``, ``sigma = c/(2 mu)``
and ``omega_d`` of the joint that moves: the residual vibration of
``docs/conventions.md`` (what :func:`flexjoint.residual_vibration` measures
for stepped torques). The load rings with amplitude ``(Jm/J) R`` about its
final angle. With only the stiffness wrong, ``k_true = r k``, the flat
plan leaves exactly ``|r - 1|`` times the rigid plan's ``R``.

(About 600 lines: the module docstring and one documented property per
field of the result objects are half of them.)

Examples
--------
>>> from flexjoint import Joint
>>> model = Joint(k=8.0, c=0.2)
>>> flat = flat_feedforward(model, 0.5, 0.3)
>>> rigid = rigid_feedforward(model, 0.5, 0.3)
>>> flat.outcome().residual_twist < 1e-15  # rad: nothing left but rounding
True
>>> print(f"{rigid.outcome().residual_twist:.6f}")  # rad
0.656966
>>> print(f"{flat.outcome(model.replace(k=9.6)).residual_twist:.6f}")  # k 20 % higher
0.117024
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from . import validate
from .expm import expm
from .exact import solve
from .model import Joint, require_joint

__all__ = ["KINDS", "PATH", "SERIES_FROM", "flat_feedforward", "rigid_feedforward",
           "Feedforward", "MoveResponse", "MoveOutcome"]

_P = np.polynomial.polynomial
#: The plans: ``"flat"`` (exact inverse of the flexible joint) and ``"rigid"`` (``u = J y''``).
KINDS = ("flat", "rigid")
#: Coefficients of the normalised path ``s(tau)``, lowest power first (``tau**0 .. tau**9``).
PATH = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 126.0, -420.0, 540.0, -315.0, 70.0])
PATH.setflags(write=False)
#: ``s, s', ..., s^(9)``, lowest power first: integer coefficients, exact in floats.
_DERIVATIVES = tuple(_P.polyder(PATH, m) if m else PATH.copy() for m in range(10))
#: The response uses the series solution while ``T min(omega_n, k/c)`` is at least this
#: (module docstring), the matrix exponential below it.
SERIES_FROM = 3.0
#: Intervals of ``[0, 1]`` on which :class:`Feedforward` looks for the torque's extrema.
_PEAK_GRID = 256


def _power(x, n):
    """``x**n`` for a small integer ``n`` as ``n`` products (as the browser computes it)."""
    out = 1.0
    for _ in range(n):
        out = out * x
    return out


def _s(m, tau):
    """``s^(m)(tau)`` for `tau` in [0, 1] (any shape), evaluated about the nearer end.

    ``s(tau) = 1 - s(1 - tau)``, so ``s^(m)(tau) = (-1)**(m + 1) s^(m)(1 - tau)``
    for ``m >= 1``; ``1 - tau`` is exact for ``tau >= 1/2``. ``s^(10) = 0``.
    """
    tau = np.asarray(tau, dtype=float)
    if m >= 10:
        return np.zeros(tau.shape)
    near = tau > 0.5
    x = np.where(near, 1.0 - tau, tau)
    v = _P.polyval(x, _DERIVATIVES[m])
    if m == 0:
        return np.where(near, 1.0 - v, v)
    return np.where(near, -v, v) if m % 2 == 0 else v


def _combine(gains, shift, tau):
    """``sum_n gains[n] s^(n - shift)(tau)`` over ``n = 2, 3, 4`` (gains in that order)."""
    out = np.zeros(np.shape(tau))
    for n, g in zip((2, 3, 4), gains):
        if g:
            out = out + g * _s(n - shift, tau)
    return out


def _monomial(gains):
    """``sum_n gains[n] s^(n)`` as 8 coefficients in ``tau``, lowest power first."""
    out = np.zeros(8)
    for n, g in zip((2, 3, 4), gains):
        d = _DERIVATIVES[n] * g
        out[:d.size] += d
    return out


class MoveOutcome(NamedTuple):
    """What a move leaves behind on one joint.

    Attributes
    ----------
    joint : Joint
        The joint that moved.
    end_state : ndarray, shape (4,)
        ``[theta, q, theta_dot, q_dot]`` at ``t = T`` (rad, rad/s).
    load_error : float
        ``q(T) - D``: the load's error when the move should be done, rad.
    final_angle : float
        The mean angle ``alpha`` at ``T``, rad: where the load's oscillation
        is centred afterwards (``D`` when the joint's total inertia is the
        planned one; the mean speed after ``T`` is 0).
    residual_twist : float
        ``R``, rad: amplitude of the free twist oscillation after ``T``
        (module docstring); ``nan`` when that joint's twist does not
        oscillate (``zeta >= 1``).
    residual_load : float
        ``(Jm/J) R``, rad: amplitude of the load's oscillation about
        `final_angle`; ``nan`` when `residual_twist` is.
    peak_torque : float
        ``max |u|`` over the move, N m (the plan's, the same for every joint).
    """

    joint: Joint
    end_state: np.ndarray
    load_error: float
    final_angle: float
    residual_twist: float
    residual_load: float
    peak_torque: float


class _Motion:
    """The exact motion of one joint under one plan's torque, from rest at 0."""

    def __init__(self, plan, joint: Joint):
        self.plan, self.joint = plan, joint
        T, D = plan.duration, plan.distance
        J, mu, wn = joint.total_inertia, joint.reduced_inertia, joint.natural_frequency
        self.sigma = joint.c / (2.0 * mu)
        g = plan._gains
        # alpha = (T**2 D/J) sum g_n s^(n-2), alpha_dot = (T D/J) sum g_n s^(n-1)
        self._alpha = tuple(v * (T * T * D / J) for v in g)
        self._alpha_rate = tuple(v * (T * D / J) for v in g)
        # The planned twist twist_m = A s''(tau): flat, A = Jl D/(k T**2) of the plan's joint;
        # rigid, 0 (its plan has no twist; a flat reference would only cancel the response).
        model = plan.joint
        self._A = A = model.Jl * D / (model.k * T * T) if plan.kind == "flat" else 0.0
        # Right side of mu e'' + c e' + k e, per s'', s''', s'''' (N m).
        share = joint.Jl / J
        rho = (share * D * g[0] - joint.k * A, share * D * g[1] - joint.c * A / T,
               share * D * g[2] - mu * A / (T * T))
        rate = wn if joint.c == 0.0 else min(wn, joint.k / joint.c)
        self.series = T * rate >= SERIES_FROM
        with np.errstate(over="ignore", invalid="ignore"):
            self._series(rho) if self.series else self._generator(rho)
        end = self._twist_inside(np.array([T]))
        self.end_twist, self.end_twist_rate = float(end[0][0]), float(end[1][0])
        if not (math.isfinite(self.end_twist) and math.isfinite(self.end_twist_rate)):
            raise ValueError(f"{joint!r} and the plan (distance {D!r} rad, duration {T!r} s) "
                             "give a twist outside floating-point range")

    def _series(self, rho):
        """``e_p = sum gamma_m s^(m)`` and the free twist ``e_h`` that cancels it at 0."""
        j, T = self.joint, self.plan.duration
        k, cT, mT = j.k, j.c / T, j.reduced_inertia / (T * T)
        b = [1.0 / k, -(cT * (1.0 / k)) / k]   # 1/(k + c p + mu p**2), p = d/dt = (1/T) d/dtau
        for _ in range(6):
            b.append(-(cT * b[-1] + mT * b[-2]) / k)
        self._gamma = gamma = [0.0] * 10      # gamma[m], m = 2 .. 9
        for m in range(2, 10):
            total = 0.0
            for n, r in zip((2, 3, 4), rho):
                if 0 <= m - n <= 7:
                    total = total + r * b[m - n]
            gamma[m] = total
        zero = np.zeros(1)
        x0, v0 = self._particular(zero)
        self._free = solve(j, 0.0, theta0=-float(x0[0]), theta_dot0=-float(v0[0]))

    def _particular(self, tau):
        """``[e_p, e_p']`` (rad, rad/s) at scaled times `tau` (1-d, in [0, 1])."""
        e, rate = np.zeros(tau.shape), np.zeros(tau.shape)
        for m in range(2, 10):
            g = self._gamma[m]
            e = e + g * _s(m, tau)
            rate = rate + g * _s(m + 1, tau)
        return e, rate / self.plan.duration

    def _generator(self, rho):
        """``e`` on [0, T]: state ``[e, e_dot/wn, z_0 .. z_7]``, time ``tau``."""
        j, T = self.joint, self.plan.duration
        wn, mu = j.natural_frequency, j.reduced_inertia
        w = wn * T
        M = np.zeros((10, 10))
        M[0, 1], M[1, 0], M[1, 1] = w, -w, -2.0 * self.sigma * T
        M[1, 2:] = _monomial(rho) * (T / (wn * mu))
        M[np.arange(3, 10), np.arange(2, 9)] = np.arange(1.0, 8.0)
        if not np.all(np.isfinite(M)):
            raise ValueError(f"{j!r} and the plan (distance {self.plan.distance!r} rad, duration "
                             f"{T!r} s) give a twist equation outside floating-point range")
        self._M, self._wn = M, wn

    def _twist_inside(self, t):
        """``[twist, twist_rate]`` at times `t` (1-d, in [0, T]), rad and rad/s."""
        T, A = self.plan.duration, self._A
        tau = t / T
        if self.series:
            e, rate = self._particular(tau)
            free = self._free(t)
            e, rate = e + free.twist, rate + free.twist_rate
        else:
            z = expm(self._M[None] * tau[:, None, None])[:, :2, 2].T
            e, rate = z[0], self._wn * z[1]
        return A * _s(2, tau) + e, A * _s(3, tau) / T + rate

    def states(self, t):
        """``(theta, q, theta_dot, q_dot, twist, twist_rate)`` at times `t` (1-d, >= 0)."""
        T, j = self.plan.duration, self.joint
        inside = t <= T
        twist, rate = np.empty(t.shape), np.empty(t.shape)
        alpha, alpha_dot = np.empty(t.shape), np.empty(t.shape)
        tau = t[inside] / T
        twist[inside], rate[inside] = self._twist_inside(t[inside])
        alpha[inside] = _combine(self._alpha, 2, tau)
        alpha_dot[inside] = _combine(self._alpha_rate, 1, tau)
        after = ~inside
        if after.any():
            free = solve(j, t[after] - T, theta0=self.end_twist, theta_dot0=self.end_twist_rate)
            twist[after], rate[after] = free.twist, free.twist_rate
            alpha[after], alpha_dot[after] = self.final_angle, 0.0
        ms, ls = j.motor_share, j.load_share
        return (alpha + ms * twist, alpha - ls * twist, alpha_dot + ms * rate,
                alpha_dot - ls * rate, twist, rate)

    @property
    def final_angle(self):
        """``alpha(T)``, rad; the mean speed at ``T`` is exactly 0 (``s'(1) = s''(1) = 0``)."""
        return float(_combine(self._alpha, 2, 1.0))

    def outcome(self) -> MoveOutcome:
        j, plan = self.joint, self.plan
        theta, q, theta_dot, q_dot, _, _ = self.states(np.array([plan.duration]))
        end = np.array([theta[0], q[0], theta_dot[0], q_dot[0]])
        end.setflags(write=False)
        wd = j.damped_frequency
        x, v = self.end_twist, self.end_twist_rate
        R = math.hypot(x, (v + self.sigma * x) / wd) if not math.isnan(wd) else math.nan
        return MoveOutcome(j, end, float(q[0] - plan.distance), self.final_angle, R,
                           j.load_share * R, plan.peak_torque)


class MoveResponse:
    """The exact motion of a joint under a plan's torque, from rest at 0.

    Created by :meth:`Feedforward.response`. Arrays have the shape ``S`` of
    the times; a scalar time gives 0-d values that behave as floats.
    Calling it, ``resp(t_new)``, evaluates the same motion at other times.

    Parameters
    ----------
    motion : _Motion
        Internal: the plan and the joint that moves (use
        :meth:`Feedforward.response`).
    t : float or array_like
        Times, s; any shape, finite and >= 0.

    Attributes
    ----------
    plan : Feedforward
        The plan whose torque drives the joint.
    joint : Joint
        The joint that moves (the plan's or a "true" one).
    t : ndarray, shape S
        Times, s.
    theta, q : ndarray, shape S
        Motor coordinate (joint side) and load angle, rad.
    theta_dot, q_dot : ndarray, shape S
        Motor and load speeds, rad/s.
    state : ndarray, shape (4,) + S
        ``[theta, q, theta_dot, q_dot]`` stacked along the first axis.
    twist, twist_rate : ndarray, shape S
        ``theta - q`` (rad) and ``theta_dot - q_dot`` (rad/s), computed as
        quantities of their own (no subtraction of the two angles).
    u : ndarray, shape S
        The plan's torque, N m (0 after ``T``).
    load_error : ndarray, shape S
        ``q - D``, rad (``-D`` at the start).
    outcome : MoveOutcome
        End state, load error at ``T``, residual twist, peak torque.
    """

    def __init__(self, motion, t):
        self._m = motion
        self.t = validate.times(t, "t", "s")
        values = motion.states(self.t.reshape(-1))
        self._x = np.array(values).reshape((6,) + self.t.shape)

    def __call__(self, t) -> "MoveResponse":
        """Return the same motion evaluated at other times.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, finite and >= 0.

        Returns
        -------
        MoveResponse
        """
        return MoveResponse(self._m, t)

    def __repr__(self):
        return f"MoveResponse({self.plan!r}, joint={self.joint!r}, t.shape={self.t.shape})"

    plan = property(lambda self: self._m.plan, doc="The plan, :class:`Feedforward`.")
    joint = property(lambda self: self._m.joint, doc="The joint that moves.")
    theta = property(lambda self: self._x[0][()], doc="Motor coordinate, rad, shape of ``t``.")
    q = property(lambda self: self._x[1][()], doc="Load angle, rad, shape of ``t``.")
    theta_dot = property(lambda self: self._x[2][()], doc="Motor speed, rad/s, shape of ``t``.")
    q_dot = property(lambda self: self._x[3][()], doc="Load speed, rad/s, shape of ``t``.")
    twist = property(lambda self: self._x[4][()], doc="Twist ``theta - q``, rad, shape of ``t``.")
    twist_rate = property(lambda self: self._x[5][()],
                          doc="Twist rate ``theta_dot - q_dot``, rad/s, shape of ``t``.")

    @property
    def state(self):
        """``[theta, q, theta_dot, q_dot]`` (rad, rad/s), shape ``(4,) + t.shape``; a copy."""
        return self._x[:4].copy()

    @property
    def u(self):
        """The plan's torque at ``t``, N m, shape of ``t``."""
        return self._m.plan.torque(self.t)

    @property
    def load_error(self):
        """``q - D``, rad, shape of ``t``."""
        return (self._x[1] - self._m.plan.distance)[()]

    @property
    def outcome(self) -> MoveOutcome:
        """What the move leaves on this joint (:class:`MoveOutcome`)."""
        return self._m.outcome()


class Feedforward:
    """A planned rest-to-rest move of the load and the torque that makes it.

    Created by :func:`flat_feedforward` or :func:`rigid_feedforward`. The
    path ``y`` and the torque ``u`` are callables of time: before ``t = 0``
    everything is at rest at 0, after ``T`` at rest at ``D`` (``u`` is 0
    outside ``[0, T]``).

    Parameters
    ----------
    joint : Joint
        The joint the plan is made for (the model).
    distance : float
        ``D``, rad.
    duration : float
        ``T``, s.
    kind : {"flat", "rigid"}
        Which torque.

    Attributes
    ----------
    joint : Joint
        The model joint the plan is made for.
    kind : str
        ``"flat"`` or ``"rigid"``.
    distance : float
        ``D``, rad (any sign).
    duration : float
        ``T``, s.
    coefficients : ndarray, shape (8,)
        The torque on ``[0, T]`` as a polynomial in ``tau = t/T``, N m,
        lowest power first (read-only; the torque itself is evaluated in the
        path's derivatives, about the nearer end).
    peak_torque : float
        ``max |u|`` over the move, N m: the largest ``|u|`` at the roots of
        ``du/dtau`` (each sign change of it on a grid of 256 intervals of
        ``[0, 1]``, bisected to the last bit; ``u`` is 0 at both ends),
        exact up to rounding. The browser finds it the same way.
    """

    def __init__(self, joint, distance, duration, kind):
        self.joint = require_joint(joint)
        self.distance = validate.real(distance, "distance", "rad")
        self.duration = validate.positive(duration, "duration", "s")
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {', '.join(map(repr, KINDS))}, got {kind!r}")
        self.kind = kind
        j, D, T = joint, self.distance, self.duration
        J = j.total_inertia
        with np.errstate(over="ignore", invalid="ignore"):
            g = (J / _power(T, 2), j.c * J / (j.k * _power(T, 3)),
                 j.Jm * j.Jl / (j.k * _power(T, 4)))
            # u = D (g2 s'' + g3 s''' + g4 s''''), N m per rad
            self._gains = g if kind == "flat" else (g[0], 0.0, 0.0)
            u = _monomial(self._gains) * D
        if not (np.all(np.isfinite(u)) and all(math.isfinite(v) for v in self._gains)):
            raise ValueError(f"distance (rad) = {distance!r} in duration (s) = {duration!r} "
                             f"needs a torque outside floating-point range")
        self.coefficients = u
        self.coefficients.setflags(write=False)
        self.peak_torque = self._peak()

    def _peak(self):
        """``max |u|`` on [0, 1]: bisect every sign change of ``du/dtau`` on a grid."""
        slope = lambda tau: _combine(self._gains, -1, tau)  # noqa: E731 (du/dtau per D)
        grid = np.linspace(0.0, 1.0, _PEAK_GRID + 1)
        f = slope(grid)
        change = np.flatnonzero(f[:-1] * f[1:] < 0.0)
        lo, hi, flo = grid[change], grid[change + 1], f[change]
        for _ in range(80):   # the bracket halves each time: 2**-80 < one float's spacing
            mid = 0.5 * (lo + hi)
            if np.all((mid == lo) | (mid == hi)):
                break   # every bracket is two adjacent floats: more halving changes nothing
            fm = slope(mid)
            left = (fm < 0.0) == (flo < 0.0)   # the root is right of mid
            lo, flo = np.where(left, mid, lo), np.where(left, fm, flo)
            hi = np.where(left, hi, mid)
        candidates = np.concatenate([grid[f == 0.0], lo, hi])
        if candidates.size == 0:
            return 0.0
        return float(np.abs(self._torque(candidates)).max())

    def __repr__(self):
        return (f"Feedforward({self.joint!r}, distance={self.distance!r}, "
                f"duration={self.duration!r}, kind={self.kind!r})")

    def _tau(self, t):
        t = validate.values(t, "t", "s")
        return t, np.clip(t / self.duration, 0.0, 1.0)

    def _torque(self, tau):
        """The torque at scaled times `tau` in [0, 1], N m."""
        return self.distance * _combine(self._gains, 0, np.asarray(tau, dtype=float))

    def path(self, t, order=0):
        """The flat output ``y`` or one of its derivatives at times `t`.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, finite (before 0 and after ``T`` too).
        order : {0, 1, 2, 3, 4}, default 0
            Which derivative: ``y`` (rad), ``y'`` (rad/s), ... ``y''''``
            (rad/s^4).

        Returns
        -------
        float or ndarray
            Shape of `t`. ``y`` is 0 before 0 and ``D`` after ``T``; the
            derivatives are 0 outside ``[0, T]`` (and continuous there).
        """
        if isinstance(order, bool) or order not in (0, 1, 2, 3, 4):
            raise ValueError(f"order must be 0, 1, 2, 3 or 4 (which derivative of y), got "
                             f"{order!r}")
        t, tau = self._tau(t)
        value = _s(order, tau) * (self.distance / _power(self.duration, order))
        if order:
            value = np.where((t > 0.0) & (t < self.duration), value, 0.0)
        return value[()]

    def torque(self, t):
        """The planned motor torque ``u`` at times `t`, N m.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, finite (0 before 0 and after ``T``).

        Returns
        -------
        float or ndarray
            Shape of `t`.
        """
        t, tau = self._tau(t)
        return np.where((t > 0.0) & (t < self.duration), self._torque(tau), 0.0)[()]

    def planned_state(self, t):
        """The motion the plan expects of its model joint, ``[theta, q, theta_dot, q_dot]``.

        Flat: ``q = y + (c/k) y'``, ``theta = q + (Jl/k) y''`` and their
        rates, the model's exact motion. Rigid: ``theta = q = y``, the
        motion of a rigid joint.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, finite.

        Returns
        -------
        ndarray, shape (4,) + shape of `t`
            rad and rad/s.
        """
        y = [np.asarray(self.path(t, n)) for n in range(4)]
        if self.kind == "rigid":
            return np.stack([y[0], y[0], y[1], y[1]])
        j = self.joint
        a, b = j.c / j.k, j.Jl / j.k
        q, q_dot = y[0] + a * y[1], y[1] + a * y[2]
        return np.stack([q + b * y[2], q, q_dot + b * y[3], q_dot])

    def _motion(self, joint):
        return _Motion(self, self.joint if joint is None else require_joint(joint))

    def response(self, t, joint=None) -> MoveResponse:
        """Exact motion of a joint under this plan's torque, from rest at 0.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, finite and >= 0.
        joint : Joint, optional
            The joint that moves (the "true" joint); the plan's own by
            default.

        Returns
        -------
        MoveResponse
            States, twist and torque of the shape of `t`, and the
            :class:`MoveOutcome`.

        Examples
        --------
        >>> plan = flat_feedforward(Joint(k=8.0, c=0.2), 0.5, 0.3)
        >>> print(plan.response([0.15, 0.3]).q.round(6))
        [0.352539 0.5     ]
        """
        return MoveResponse(self._motion(joint), t)

    def outcome(self, joint=None) -> MoveOutcome:
        """What the move leaves on a joint: load error at ``T``, residual twist, peak torque.

        Parameters
        ----------
        joint : Joint, optional
            The joint that moves; the plan's own by default.

        Returns
        -------
        MoveOutcome
        """
        return self._motion(joint).outcome()


def flat_feedforward(joint: Joint, distance, duration) -> Feedforward:
    """Torque that moves the joint's load by `distance` in `duration` and leaves it at rest.

    The exact inverse along the flat output ``y`` (module docstring): ``u =
    J y'' + (c J/k) y''' + (Jm Jl/k) y''''``, ``y`` the 9th-order rest-to-rest
    polynomial.

    Parameters
    ----------
    joint : Joint
        The model the plan is made for.
    distance : float
        ``D``, rad (any sign; 0 gives no move).
    duration : float
        ``T``, s, > 0.

    Returns
    -------
    Feedforward
        Path, torque, peak torque and the exact response of any joint.

    Raises
    ------
    ValueError, TypeError
        An input is not a finite number or out of range, or the torque
        leaves floating-point range; the message names the parameter and
        its unit.

    See Also
    --------
    rigid_feedforward

    Examples
    --------
    >>> plan = flat_feedforward(Joint(k=8.0, c=0.2), 0.5, 0.6)
    >>> print(f"{plan.peak_torque:.6f}")  # N m
    1.021666
    """
    return Feedforward(joint, distance, duration, "flat")


def rigid_feedforward(joint: Joint, distance, duration) -> Feedforward:
    """Torque ``u = J y''`` that would move a rigid joint along the same path.

    Parameters
    ----------
    joint : Joint
        The model; only ``J = Jm + Jl`` (kg m^2) shapes the torque.
    distance : float
        ``D``, rad.
    duration : float
        ``T``, s, > 0.

    Returns
    -------
    Feedforward
        With ``kind = "rigid"``.

    Raises
    ------
    ValueError, TypeError
        As for :func:`flat_feedforward`.

    Examples
    --------
    >>> plan = rigid_feedforward(Joint(k=8.0, c=0.2), 0.5, 0.6)
    >>> print(f"{plan.peak_torque:.6f}")  # N m
    1.301663
    """
    return Feedforward(joint, distance, duration, "rigid")
