"""Exact response of the flexible joint to constant torques, from any initial state.

(About 750 lines, one module on purpose: the solution's engine is about 250
of them; the rest is :class:`Response`, one documented property per field,
which is the result object every lesson reads.)

The front function is :func:`solve`; it returns a :class:`Response` whose
fields are computed lazily, so asking for the twist of a million instants
does not pay for any energy term.

How it works (see ``docs/conventions.md`` for the symbols). With
``J = Jm + Jl`` and ``mu = Jm*Jl/J`` the model splits into two decoupled
parts:

* the inertia-weighted mean angle ``alpha = (Jm*theta + Jl*q)/J`` moves with
  constant acceleration ``(u - load)/J``;
* the twist obeys ``mu*twist'' + c*twist' + k*twist = (Jl*u + Jm*load)/J``,
  a damped oscillator about ``twist_eq = (Jl*u + Jm*load)/(J*k)``.

With ``x = twist - twist_eq``, ``sigma = c/(2 mu)`` and ``omega_n**2 = k/mu``,
every regime is written as ``x(t) = E(t) * (x0*C(t) + (v0 + sigma*x0)*S(t))``
with bounded factors:

=============  ==========================  ===============================
regime         ``E(t)``                    ``C``, ``S``
=============  ==========================  ===============================
underdamped    ``exp(-sigma t)``           ``cos(wd t)``, ``sin(wd t)/wd``
critical /     ``exp(-s1 t)``,             ``1 + m/2``, ``-m/(2 gamma)``
overdamped     ``s1 = omega_n**2/(sigma    with ``m = expm1(-2 gamma t)``
               + gamma)``                  (``S = t`` when ``gamma = 0``)
=============  ==========================  ===============================

Everything is computed as a change since ``t = 0`` from two functions,
``P = E*C - 1`` (formed from ``expm1`` and ``C - 1``, so it keeps its
relative accuracy at small ``t``) and ``Q = E*S``::

    x(t)  - x0 = x0*P + (v0 + sigma*x0)*Q
    x'(t) - v0 = v0*P - (sigma*v0 + omega_n**2*x0)*Q

Both vanish exactly at ``t = 0``, so the response is exact there. ``P`` and
``Q`` are fixed combinations of two or three basis rows chosen to cost few
numpy calls (``_TwistMode.basis``: ``[E - 1, T**2 G, T G]`` with ``T =
tan(wd t/2)`` when the twist oscillates), computed once per response and
shared by every field. The response is linear in the inputs ``[theta0, q0,
theta_dot0, q_dot0, twist0, twist_rate0, x0, u, load]`` (each term taken from
its own input: ``x0 = 0`` gives exactly no oscillation), so one small
matrix-vector product with a map the joint keeps gives an experiment's
coefficients; one matrix product of those with the rows ``[1, t, (t**2),
*basis]`` then gives the four states, the twist, the transmitted torque and
three root-weighted states whose squares sum to the stored energy.
No factor grows with time, so heavy damping and long times neither overflow
nor lose accuracy, and both branches tend to
``exp(-sigma t)(x0 + ...t)`` as ``zeta -> 1``: the response is continuous
across critical damping.
"""

from __future__ import annotations

import math
from functools import cached_property, lru_cache

import numpy as np

from . import validate
from .model import Joint, require_joint

__all__ = ["solve", "Response", "DEFAULT_QUADRATURE_STEP"]


class _cached(cached_property):
    """:class:`functools.cached_property` without the per-descriptor lock of Python 3.11.

    The fields are pure functions of the experiment and the times, so two
    threads computing one at once get the same value; skipping the lock
    saves about 0.3 us per field (a 1001-point state costs about 30 us).
    """

    def __get__(self, instance, owner=None):
        if instance is None:
            return self
        value = instance.__dict__[self.attrname] = self.func(instance)
        return value


#: Longest Simpson interval used for the lab-style damper-loss ledger, s.
DEFAULT_QUADRATURE_STEP = 0.002
_minimum, _maximum = np.minimum.reduce, np.maximum.reduce
_ONE = np.array(1.0)
#: Keyword inputs of :func:`solve` besides the joint and the times.
_INPUTS = ("theta0", "q0", "theta_dot0", "q_dot0", "u", "load", "quadrature_step")


class _TwistMode:
    """The relative (twist) oscillator, with its regime-specific basis."""

    def __init__(self, joint: Joint):
        mu = joint.reduced_inertia
        self.wn = joint.natural_frequency
        self.wn2 = joint.k / mu
        self.sigma = joint.c / (2.0 * mu)
        self.wd = joint.damped_frequency  # nan unless the twist oscillates
        self.oscillatory = not math.isnan(self.wd)
        if self.oscillatory:
            self.gamma = 0.0
            # Eigenvalues -sigma +- i wd: both of modulus omega_n.
            self.rates = (self.wn, self.wn)
            mix = ((1.0, -2.0, 0.0), (0.0, 0.0, 2.0 / self.wd))
        else:
            self.wd = 0.0
            self.gamma = math.sqrt((self.sigma - self.wn) * (self.sigma + self.wn))
            self.s1 = self.wn2 / (self.sigma + self.gamma)  # slow rate, stable form
            self.s2 = self.sigma + self.gamma  # fast rate
            self.rates = (self.s1, self.s2)
            mix = ((1.0, 0.0), (0.0, 1.0)) if self.gamma == 0.0 else (
                (1.0, 0.5), (0.0, -0.5 / self.gamma))
        # The constants of basis() as 0-d arrays: a ufunc takes those faster
        # than Python floats (about 0.6 us a call), with the same result.
        self._rate = np.array(-self.s1 if not self.oscillatory else -self.sigma)
        self._half_wd = np.array(0.5 * self.wd)
        self._fast = np.array(-2.0 * self.gamma)
        #: ``[P, Q] = mix @ basis``, shape (2, size): see :meth:`basis`.
        self.mix = np.array(mix)
        self.size = len(mix[0])
        #: ``[1, t, t**2, P, Q] = fold[3] @ [1, t, t**2, *basis]``, shape (5, 3 + size);
        #: ``fold[2]`` for the rows ``[1, t, *basis]`` (no ``t**2``), shape (5, 2 + size).
        full = np.zeros((5, 3 + self.size))
        full[:3, :3] = np.eye(3)
        full[3:, 3:] = self.mix
        self.fold = {3: full, 2: np.delete(full, 2, axis=1)}
        #: ``sqrt([Jm, Jl, k] / 2)``: the stored energy is the sum of the squares
        #: of these times ``[theta_dot, q_dot, twist]``.
        self.root_weights = tuple(math.sqrt(0.5 * v) for v in (joint.Jm, joint.Jl, joint.k))
        # The response is linear in the inputs [theta0, q0, theta_dot0, q_dot0,
        # twist0, twist_rate0, x0, u, load]: column i of this map is the
        # coefficient matrix (raveled) of the unit input i, so an experiment's
        # coefficients are one matrix-vector product (_Experiment.coefficients).
        # All nine unit inputs go through the formula at once, as the rows of
        # the identity (every new stiffness in the lab builds a mode).
        columns = np.broadcast_arrays(*_coefficient_rows(joint, self, *np.eye(9)))
        base = np.array(columns).reshape(10, 5, 9)  # [row, 1 t t**2 P Q, input]
        self.response_map = {poly: np.einsum("rbi,bk->rki", base, fold).reshape(-1, 9)
                             for poly, fold in self.fold.items()}

    def basis(self, t, out):
        """Fill the rows of `out` (shape ``(nb, n)``) with the basis at times `t` (shape (n,)).

        ``P`` and ``Q`` are the fixed combinations :attr:`mix` of these rows,
        chosen so that each row costs few ufunc calls and none cancels:

        * oscillatory: ``[E - 1, T**2 G, T G]`` with ``T = tan(wd t/2)`` and
          ``G = E/(1 + T**2)``; then ``P = (E - 1) - 2 T**2 G`` (as ``C - 1 =
          -2T**2/(1 + T**2)``) and ``Q = (2/wd) T G`` (as ``sin = 2T/(1 + T**2)``).
          numpy vectorises ``tan`` with SIMD but evaluates float64 ``cos`` and
          ``sin`` one element at a time, hence the half-angle form;
        * critical: ``[E - 1, E t]``;
        * overdamped: ``[E - 1, E m]`` with ``m = expm1(-2 gamma t)``.

        ``E - 1`` comes from ``expm1``, so ``P`` keeps its relative accuracy
        where it is tiny.
        """
        rate, one = self._rate, _ONE
        if self.oscillatory:
            Em1, T2G, TG = out[0], out[1], out[2]  # (indexing is cheaper than unpacking)
            np.multiply(t, rate, Em1)
            np.expm1(Em1, Em1)
            T = np.tan(np.multiply(t, self._half_wd, TG), TG)
            T2 = np.multiply(T, T, T2G)
            G = np.add(T2, one)
            np.divide(np.add(Em1, one), G, G)
            np.multiply(T2, G, T2G)
            np.multiply(T, G, TG)
            return out
        Em1, R = out[0], out[1]
        np.expm1(np.multiply(t, rate, Em1), Em1)
        if self.gamma == 0.0:
            np.multiply(np.add(Em1, one, R), t, R)
        else:
            np.expm1(np.multiply(t, self._fast, R), R)
            np.multiply(R, np.add(Em1, one), R)
        return out

    def basis_at(self, t):
        """The basis at times `t` of any shape, shape ``(size, t.size)``."""
        flat = np.asarray(t, dtype=float).reshape(-1)
        return self.basis(flat, np.empty((self.size, flat.size)))


def _coefficient_rows(joint, mode, theta0, q0, theta_dot0, q_dot0, twist0, twist_rate0, x0, u,
                      load):
    """The ten coefficient rows of one experiment in the rows ``[1, t, t**2, P, Q]``.

    Returns 50 floats, row by row: theta, q, theta_dot, q_dot, the twist
    ``theta - q``, the transmitted torque ``k*twist + c*twist_rate``,
    ``sqrt(Jm/2) theta_dot``, ``sqrt(Jl/2) q_dot``, ``sqrt(k/2) twist`` (the
    stored energy is the sum of their squares) and the twist rate
    ``theta_dot - q_dot``, from the split into the
    mean angle ``alpha`` (constant acceleration) and the twist oscillator
    (module docstring): ``theta = alpha + motor_share*twist``, ``q = alpha -
    load_share*twist``. The twist, its rate and its offset from the relative
    equilibrium ``x0 = twist0 - (Jl*u + Jm*load)/(J*k)`` are inputs of their
    own (computed by the caller), used wherever they appear: so a common
    rotation gives exactly zero twist terms, and a start at the equilibrium
    exactly no oscillation.
    """
    J = joint.total_inertia
    a = (u - load) / J
    ad = (joint.Jm * theta_dot0 + joint.Jl * q_dot0) / J
    v0 = twist_rate0
    tq, rq = v0 + mode.sigma * x0, mode.sigma * v0 + mode.wn2 * x0
    ms, ls, k, c, tw0, ha = joint.motor_share, joint.load_share, joint.k, joint.c, twist0, 0.5 * a
    r0, r1, r2 = mode.root_weights
    msv, msr, lsv, lsr = ms * v0, ms * rq, ls * v0, ls * rq
    return (theta0, ad, ha, ms * x0, ms * tq,
            q0, ad, ha, -ls * x0, -ls * tq,
            theta_dot0, a, 0.0, msv, -msr,
            q_dot0, a, 0.0, -lsv, lsr,
            tw0, 0.0, 0.0, x0, tq,
            k * tw0 + c * v0, 0.0, 0.0, k * x0 + c * v0, k * tq - c * rq,
            r0 * theta_dot0, r0 * a, 0.0, r0 * msv, -r0 * msr,
            r1 * q_dot0, r1 * a, 0.0, -r1 * lsv, r1 * lsr,
            r2 * tw0, 0.0, 0.0, r2 * x0, r2 * tq,
            v0, 0.0, 0.0, v0, -rq)


@lru_cache(maxsize=64)
def _twist_mode(joint: Joint) -> _TwistMode:
    """The twist mode of a joint (immutable, so experiments on one joint share it)."""
    return _TwistMode(joint)


class _Experiment:
    """A joint, an initial state and constant torques: everything but the times."""

    def __init__(self, joint, theta0, q0, theta_dot0, q_dot0, u, load, quadrature_step):
        self.joint = require_joint(joint)
        if not (type(theta0) is type(q0) is type(theta_dot0) is type(q_dot0) is type(u)
                is type(load) is float
                and math.isfinite(theta0 + q0 + theta_dot0 + q_dot0 + u + load)):
            # anything but six finite floats (the usual case): check and convert each
            theta0 = validate.real(theta0, "theta0", "rad")
            q0 = validate.real(q0, "q0", "rad")
            theta_dot0 = validate.real(theta_dot0, "theta_dot0", "rad/s")
            q_dot0 = validate.real(q_dot0, "q_dot0", "rad/s")
            u = validate.real(u, "u", "N m")
            load = validate.real(load, "load", "N m")
        self.theta0, self.q0, self.theta_dot0, self.q_dot0 = theta0, q0, theta_dot0, q_dot0
        self.u, self.load = u, load
        self.quadrature_step = validate.positive(quadrature_step, "quadrature_step", "s")

        J = joint.total_inertia
        self.mode = _twist_mode(joint)
        self.common_acceleration = (self.u - self.load) / J
        self.relative_equilibrium_twist = (joint.Jl * self.u + joint.Jm * self.load) / (J * joint.k)
        self.alpha0 = (joint.Jm * self.theta0 + joint.Jl * self.q0) / J
        self.alpha_dot0 = (joint.Jm * self.theta_dot0 + joint.Jl * self.q_dot0) / J
        self.twist0 = self.theta0 - self.q0
        self.twist_rate0 = self.theta_dot0 - self.q_dot0
        self.x0 = self.twist0 - self.relative_equilibrium_twist
        self.v0 = self.twist_rate0
        #: Polynomial rows of the product, ``[1, t]`` or ``[1, t, t**2]``: the
        #: ``t**2`` row only under a net torque (it has zero coefficients otherwise).
        self.poly = 3 if self.common_acceleration else 2

    #: Latest time already shown to stay inside floating-point range, s.
    checked_until = 0.0

    def check_range(self, T):
        """Refuse an experiment whose response would overflow by time `T` (s).

        Uses bounds that hold in every regime (``|E| <= 1``, ``|C| <= 1``,
        ``|S| <= t``), so finite results are guaranteed up to `T`.
        """
        j, m = self.joint, self.mode
        ax0, av0 = abs(self.x0), abs(self.v0)
        twist = abs(self.twist0) + abs(self.relative_equilibrium_twist) + ax0 + (
            av0 + m.sigma * ax0) * T
        rate = av0 * (1.0 + m.sigma * T) + m.wn2 * ax0 * T
        a = abs(self.common_acceleration)
        angle = (abs(self.theta0) + abs(self.q0) + abs(self.alpha_dot0) * T + a * T * T
                 + twist)
        speed = abs(self.alpha_dot0) + a * T + rate
        energy = (j.total_inertia * speed * speed + j.k * twist * twist
                  + (abs(self.u) + abs(self.load)) * angle + j.c * rate * rate * T)
        if not energy < 1e300:  # also catches inf and nan
            raise ValueError(
                f"the response would leave floating-point range by t = {T!r} s: reduce the "
                "torques u and load (N m), the initial speeds (rad/s) or angles (rad), or "
                "the time t (s)")
        self.checked_until = T

    @_cached
    def change_weights(self):
        """Weights on the mode's basis of the twist's and the twist rate's change since t = 0.

        Shape (2, nb): ``twist - twist0 = change_weights[0] @ basis`` and
        ``twist_rate - twist_rate0 = change_weights[1] @ basis`` (both exactly
        0 at ``t = 0``, where the basis vanishes).
        """
        return self.coefficients[4::5, self.poly:]  # the twist and twist-rate rows

    def twist_rate_at(self, t):
        """Twist rate at times `t` (any shape), rad/s (used by the quadratures)."""
        t = np.asarray(t, dtype=float)
        change = np.dot(self.change_weights[1], self.mode.basis_at(t))
        return self.twist_rate0 + change.reshape(t.shape)

    @_cached
    def coefficients(self):
        """``coefficients @ [1, t, (t**2), *basis]``: the rows of :attr:`Response._products`.

        Shape (10, poly + nb): ``poly`` polynomial rows (:attr:`poly`) and the
        ``nb`` rows of the mode's basis (:meth:`_TwistMode.basis`). The rows
        are theta, q, theta_dot, q_dot, the twist ``theta - q``, the
        transmitted torque ``k*twist + c*twist_rate``, ``sqrt(Jm/2)
        theta_dot``, ``sqrt(Jl/2) q_dot``, ``sqrt(k/2) twist`` (the stored
        energy is the sum of their squares) and the twist rate: all linear in
        the same rows, so the lab's torque and energy come out of the one
        matrix product (of the first nine) that gives the state. They are
        linear in the inputs too: one product of the joint's
        :attr:`_TwistMode.response_map` (which has the mode's mix ``[P, Q] =
        mix @ basis`` folded in) with ``[theta0, q0,
        theta_dot0, q_dot0, twist0, twist_rate0, x0, u, load]``, ``x0`` the
        twist's offset from the relative equilibrium.
        """
        inputs = np.array((self.theta0, self.q0, self.theta_dot0, self.q_dot0, self.twist0,
                           self.twist_rate0, self.x0, self.u, self.load))
        return np.dot(self.mode.response_map[self.poly], inputs).reshape(10, -1)

    @_cached
    def initial_energy(self):
        """Stored energy at ``t = 0``, J.

        The sum of the squares of the root-weighted rows at ``t = 0`` (the
        first column of :attr:`coefficients`, as every basis row vanishes
        there), in the order :attr:`Response.stored_energy` adds them: the
        two are equal at ``t = 0``, exactly.
        """
        e0, e1, e2 = self.coefficients[6:9, 0].tolist()
        return e0 * e0 + e1 * e1 + e2 * e2


class Response:
    """The exact response of one experiment at an array of times.

    Created by :func:`solve`. Every field is computed on first access and
    then cached. Array fields have the shape of the times passed to
    :func:`solve` (a scalar time gives 0-d values); angles in rad, speeds in
    rad/s, torques in N m, energies and work in J (``docs/conventions.md``).

    Calling the response, ``r(t_new)``, returns the same experiment evaluated
    at other times (scalar or any array shape).

    Parameters
    ----------
    experiment : _Experiment
        Internal: the joint, initial state and torques, as built by
        :func:`solve` (use :func:`solve` rather than this constructor).
    t : float or array_like
        Times, s; any shape, all finite and >= 0.

    Attributes
    ----------
    joint : Joint
        The parameters of the experiment.
    t : ndarray, shape S
        Times, s (``S`` is the shape passed to :func:`solve`).
    theta, q : ndarray, shape S
        Motor coordinate (joint side) and load angle, rad.
    theta_dot, q_dot : ndarray, shape S
        Motor and load speeds, rad/s.
    state : ndarray, shape (4,) + S
        ``[theta, q, theta_dot, q_dot]`` stacked along the first axis.
    theta_ddot, q_ddot : ndarray, shape S
        Accelerations, rad/s^2.
    twist, twist_rate : ndarray, shape S
        ``theta - q`` (rad) and ``theta_dot - q_dot`` (rad/s).
    mean_angle, mean_speed : ndarray, shape S
        ``alpha = (Jm*theta + Jl*q)/(Jm + Jl)`` (rad) and its rate (rad/s).
    spring_torque, damper_torque, transmitted_torque : ndarray, shape S
        ``k*twist``, ``c*twist_rate`` and their sum (torque on the load), N m.
    kinetic_energy, spring_energy, stored_energy : ndarray, shape S
        ``(Jm*theta_dot**2 + Jl*q_dot**2)/2``, ``k*twist**2/2`` and their sum, J.
    initial_energy : float
        Stored energy at ``t = 0``, J.
    motor_work : ndarray, shape S
        ``u * (theta - theta0)``, J: work of the reflected motor torque.
    load_work : ndarray, shape S
        ``load * (q - q0)``, J: signed load work (negative when the load
        supplies energy).
    damper_loss : ndarray, shape S
        Energy dissipated by the damper, ``integral of c*twist_rate**2``, J,
        by composite Simpson quadrature with even interval counts and
        intervals no longer than ``quadrature_step`` (the lab's ledger).
    damper_loss_exact : ndarray, shape S
        The same integral by composite Gauss-Legendre quadrature of the exact
        twist rate (accurate to ~1e-13 relative), independent of the energy
        balance.
    energy_residual : ndarray, shape S
        ``motor_work - load_work - (stored_energy - initial_energy) -
        damper_loss``, J. Zero for a perfect ledger; here it measures the
        Simpson quadrature error.
    relative_equilibrium_twist : float
        ``(Jl*u + Jm*load) / ((Jm + Jl)*k)``, rad.
    common_acceleration : float
        ``(u - load) / (Jm + Jl)``, rad/s^2.
    theta0, q0, theta_dot0, q_dot0, u, load, quadrature_step : float
        The inputs of :func:`solve`.
    """

    def __init__(self, experiment: _Experiment, t):
        self._x = experiment
        if type(t) is np.ndarray and t.dtype == np.float64 and t.size:
            # the usual case, without validate's conversions (same checks, same result)
            lo, latest = float(_minimum(t, axis=None)), float(_maximum(t, axis=None))
            if not 0.0 <= lo <= latest < math.inf:
                validate.times_range(t, "t", "s")  # raises the named error
            self.t = t
        else:
            self.t, latest = validate.times_range(t, "t", "s")
        if latest > experiment.checked_until:
            experiment.check_range(latest)

    def __call__(self, t) -> "Response":
        """Return this experiment evaluated at other times.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, all finite and >= 0.

        Returns
        -------
        Response
            Same joint, initial state and torques; fields of the shape of `t`.
        """
        return Response(self._x, t)

    def replace(self, **changes) -> "Response":
        """Return the same experiment with some of its inputs changed.

        Every input not named keeps its value; the result is validated and
        solved afresh, exactly as :func:`solve` would.

        Parameters
        ----------
        **changes
            Any of ``t`` (s; float or array_like), ``joint``
            (:class:`flexjoint.Joint`), ``theta0``, ``q0`` (rad),
            ``theta_dot0``, ``q_dot0`` (rad/s), ``u``, ``load`` (N m) and
            ``quadrature_step`` (s), as for :func:`solve`.

        Returns
        -------
        Response
            Fields of the shape of the new (or the same) `t`.

        Raises
        ------
        TypeError
            A name that is not one of the inputs above.

        Examples
        --------
        >>> r = solve(Joint(k=8), 0.1, theta0=0.1)
        >>> print(f"{r.replace(u=0.5).theta0:.1f} {r.replace(u=0.5).u:.1f}")
        0.1 0.5
        """
        unknown = sorted(set(changes) - {"t", "joint", *_INPUTS})
        if unknown:
            raise TypeError(f"replace() got unknown input(s) {', '.join(unknown)}; "
                            f"it takes t, joint, {', '.join(_INPUTS)}")
        x = self._x
        inputs = {name: changes.get(name, getattr(x, name)) for name in _INPUTS}
        return solve(changes.get("joint", x.joint), changes.get("t", self.t), **inputs)

    def __repr__(self):
        x = self._x
        return (f"Response({x.joint!r}, t.shape={self.t.shape}, theta0={x.theta0!r}, "
                f"q0={x.q0!r}, theta_dot0={x.theta_dot0!r}, q_dot0={x.q_dot0!r}, "
                f"u={x.u!r}, load={x.load!r})")

    # -- inputs and scalars ------------------------------------------------------
    joint = property(lambda self: self._x.joint)
    theta0 = property(lambda self: self._x.theta0)
    q0 = property(lambda self: self._x.q0)
    theta_dot0 = property(lambda self: self._x.theta_dot0)
    q_dot0 = property(lambda self: self._x.q_dot0)
    u = property(lambda self: self._x.u)
    load = property(lambda self: self._x.load)
    quadrature_step = property(lambda self: self._x.quadrature_step)
    relative_equilibrium_twist = property(lambda self: self._x.relative_equilibrium_twist)
    common_acceleration = property(lambda self: self._x.common_acceleration)
    initial_energy = property(lambda self: self._x.initial_energy)

    # -- kinematics --------------------------------------------------------------
    def _shaped(self, flat):
        """A row of length ``t.size`` in the shape of ``t`` (a float for a scalar ``t``)."""
        return flat if self.t.ndim == 1 else flat.reshape(self.t.shape)[()]

    @_cached
    def _rows(self):
        """``[1, t, (t**2), *basis]`` at the flattened times, shape (poly + nb, n).

        The mode's basis (the last ``nb`` rows, :meth:`_TwistMode.basis`) is
        filled here and shared by every field; the polynomial rows
        (:attr:`_Experiment.poly`) only when the state is asked for
        (:attr:`_products`), so the twist alone skips them.
        """
        flat, x = self.t.reshape(-1), self._x
        rows = np.empty((x.poly + x.mode.size, flat.size))
        x.mode.basis(flat, rows[x.poly:])
        return rows

    @_cached
    def _products(self):
        """``coefficients @ rows``, shape (9, n): see :attr:`_Experiment.coefficients`.

        Rows: theta, q, theta_dot, q_dot, twist, tau_s and the three
        root-weighted states whose squares sum to the stored energy.
        """
        rows, flat = self._rows, self.t.reshape(-1)
        rows[0].fill(1.0)
        rows[1] = flat
        if self._x.poly == 3:
            np.multiply(flat, flat, rows[2])
        return np.dot(self._x.coefficients[:9], rows)

    @_cached
    def _twist_change(self):
        x = self._x
        return np.dot(x.change_weights[0], self._rows[x.poly:]).reshape(self.t.shape)

    @_cached
    def _twist_rate_change(self):
        x = self._x
        return np.dot(x.change_weights[1], self._rows[x.poly:]).reshape(self.t.shape)

    @_cached
    def _state(self):
        return self._products[:4].reshape((4,) + self.t.shape)

    @_cached
    def _mean_change(self):
        x, t = self._x, self.t
        return t * (x.alpha_dot0 + 0.5 * x.common_acceleration * t)

    @_cached
    def _mean_speed_change(self):
        return self._x.common_acceleration * self.t

    @_cached
    def twist(self):
        """Twist ``theta - q``, rad, shape of ``t``."""
        return (self._x.twist0 + self._twist_change)[()]

    @_cached
    def twist_rate(self):
        """Twist rate ``theta_dot - q_dot``, rad/s, shape of ``t``."""
        return (self._x.twist_rate0 + self._twist_rate_change)[()]

    @_cached
    def mean_angle(self):
        """Inertia-weighted mean angle ``(Jm*theta + Jl*q)/(Jm + Jl)``, rad, shape of ``t``."""
        return (self._x.alpha0 + self._mean_change)[()]

    @_cached
    def mean_speed(self):
        """Rate of the mean angle, rad/s, shape of ``t``."""
        return (self._x.alpha_dot0 + self._mean_speed_change)[()]

    # The four states come from one matrix product (rows of one array).
    @_cached
    def theta(self):
        """Motor coordinate on the joint side, rad, shape of ``t``."""
        return self._state[0][()]

    @_cached
    def q(self):
        """Load angle, rad, shape of ``t``."""
        return self._state[1][()]

    @_cached
    def theta_dot(self):
        """Motor speed on the joint side, rad/s, shape of ``t``."""
        return self._state[2][()]

    @_cached
    def q_dot(self):
        """Load speed, rad/s, shape of ``t``."""
        return self._state[3][()]

    @property
    def state(self):
        """``[theta, q, theta_dot, q_dot]`` (rad, rad/s), shape ``(4,) + t.shape``; a copy."""
        return self._state.copy()

    @_cached
    def theta_ddot(self):
        """Motor acceleration ``(u - tau_s)/Jm``, rad/s^2, shape of ``t``."""
        return ((self._x.u - self.transmitted_torque) / self._x.joint.Jm)[()]

    @_cached
    def q_ddot(self):
        """Load acceleration ``(tau_s - load)/Jl``, rad/s^2, shape of ``t``."""
        return ((self.transmitted_torque - self._x.load) / self._x.joint.Jl)[()]

    # -- torques -------------------------------------------------------------------
    @_cached
    def spring_torque(self):
        """Spring part of the coupling torque ``k*twist``, N m, shape of ``t``."""
        return self._x.joint.k * self.twist

    @_cached
    def damper_torque(self):
        """Damper part of the coupling torque ``c*twist_rate``, N m, shape of ``t``."""
        return self._x.joint.c * self.twist_rate

    @_cached
    def transmitted_torque(self):
        """Coupling torque on the load (spring + damper), N m, shape of ``t``.

        A row of the matrix product that gives the state (equal to
        ``spring_torque + damper_torque`` up to rounding).
        """
        return self._shaped(self._products[5])

    # -- energy ----------------------------------------------------------------------
    @_cached
    def kinetic_energy(self):
        """``(Jm*theta_dot**2 + Jl*q_dot**2)/2``, J, shape of ``t``."""
        j = self._x.joint
        return 0.5 * (j.Jm * self.theta_dot ** 2 + j.Jl * self.q_dot ** 2)

    @_cached
    def spring_energy(self):
        """``k*twist**2/2``, J, shape of ``t``."""
        return 0.5 * self._x.joint.k * self.twist ** 2

    @_cached
    def stored_energy(self):
        """Kinetic plus spring energy, J, shape of ``t``.

        From the rows of the state's matrix product, in the order of
        :attr:`initial_energy` (so the two are equal at ``t = 0``); equal to
        ``kinetic_energy + spring_energy`` up to rounding.
        """
        # sqrt([Jm, Jl, k]/2) * [theta_dot, q_dot, twist]: rows read by nothing
        # else, so squared and summed in place.
        square = self._products[6:9]
        np.multiply(square, square, square)
        energy = np.add(square[0], square[1], square[0])
        return self._shaped(np.add(energy, square[2], energy))

    @_cached
    def motor_work(self):
        """Work of the reflected motor torque ``u*(theta - theta0)``, J, shape of ``t``."""
        return self._x.u * (self.theta - self._x.theta0)

    @_cached
    def load_work(self):
        """Signed load work ``load*(q - q0)``, J, shape of ``t``."""
        return self._x.load * (self.q - self._x.q0)

    @_cached
    def damper_loss(self):
        """Damper loss by composite Simpson (intervals <= ``quadrature_step``), J."""
        from .quadrature import simpson_damper_loss

        return simpson_damper_loss(self._x.joint.c, self._x.twist_rate_at, self.t,
                                   self._x.quadrature_step)

    @_cached
    def damper_loss_exact(self):
        """Damper loss by composite Gauss-Legendre of the exact twist rate, J, shape of ``t``."""
        from .quadrature import exact_damper_loss

        return exact_damper_loss(self._x.joint.c, self._x.twist_rate_at, self.t,
                                 self._x.mode.rates)

    @_cached
    def energy_residual(self):
        """``motor_work - load_work - (stored - initial) - damper_loss``, J, shape of ``t``."""
        return (self.motor_work - self.load_work
                - (self.stored_energy - self._x.initial_energy) - self.damper_loss)

    def energy_residual_with(self, loss):
        """Energy-balance residual for a given damper loss.

        Parameters
        ----------
        loss : float or ndarray
            Damper loss, J, broadcastable to the shape of ``t`` (for example
            :attr:`damper_loss_exact`).

        Returns
        -------
        ndarray
            ``motor_work - load_work - (stored_energy - initial_energy) -
            loss``, J, shape of ``t``.
        """
        return (self.motor_work - self.load_work
                - (self.stored_energy - self._x.initial_energy) - loss)


def solve(joint: Joint, t, *, theta0=0.0, q0=0.0, theta_dot0=0.0, q_dot0=0.0,
          u=0.0, load=0.0, quadrature_step=DEFAULT_QUADRATURE_STEP) -> Response:
    """Exact response of a flexible joint to constant torques.

    Parameters
    ----------
    joint : Joint
        Stiffness, damping and the two inertias.
    t : float or array_like
        Times at which to evaluate, s; any shape, all finite and >= 0.
    theta0, q0 : float, default 0.0
        Initial motor coordinate (joint side) and load angle, rad.
    theta_dot0, q_dot0 : float, default 0.0
        Initial motor and load speeds, rad/s.
    u : float, default 0.0
        Constant reflected motor torque, N m.
    load : float, default 0.0
        Constant signed load torque, N m; a positive value applies ``-load``
        to the load.
    quadrature_step : float, default 0.002
        Longest Simpson interval for :attr:`Response.damper_loss`, s (> 0).

    Returns
    -------
    Response
        Lazily computed fields, each of the shape of `t`; see
        :class:`Response` for the list.

    Raises
    ------
    ValueError, TypeError
        An input is not finite, out of range or not a number; the message
        names the parameter and its unit.

    See Also
    --------
    flexjoint.core.numeric.simulate : RK4 integration of the same equations.
    docs/conventions.md : signs, units, state order and shapes.

    Examples
    --------
    >>> r = solve(Joint(k=8), 0.1, theta0=0.1)
    >>> print(f"{r.theta:.6f} {r.q:.6f} {r.twist:.6f}")
    -0.029382 0.032345 -0.061727
    >>> r([0.0, 0.1]).twist.shape
    (2,)
    """
    x = _Experiment(joint, theta0, q0, theta_dot0, q_dot0, u, load, quadrature_step)
    return Response(x, t)
