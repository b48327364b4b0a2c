"""Exact response of the flexible joint to piecewise-constant torques.

The front function is :func:`solve_piecewise`. The torques ``u`` and
``load`` are constant on each segment ``[start_i, start_(i+1))``; the last
segment lasts for ever. Segment ``i`` is one constant-torque experiment of
:func:`flexjoint.solve`, started from the state in which segment ``i - 1``
ends, so every instant is evaluated in closed form from the segment it falls
in: no time stepping, no error that grows with the number of samples.

It lives beside :mod:`flexjoint.core.exact` rather than inside it: a torque
history made of steps (a shaped command, a bang-bang move, a load that
comes and goes) is a sequence of the experiments ``exact`` solves, and
composing them does not touch ``exact``'s inner loop. :mod:`flexjoint.core.shaping`
uses it to measure what an input shaper leaves behind.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from . import validate
from .exact import DEFAULT_QUADRATURE_STEP, Response, _Experiment
from .model import Joint, require_joint

__all__ = ["solve_piecewise", "PiecewiseResponse", "segment_table"]

def _field(name: str, doc: str, cumulative: bool = False):
    """A cached field gathered from the segments' :class:`flexjoint.Response` objects.

    A `cumulative` field (work, loss) counts from ``t = 0``: each segment's
    own value, which starts at 0 at its start, plus the total of the
    segments before it.
    """
    def get(self):
        return self._gather(name, self._ends(name) if cumulative else None)

    get.__doc__ = f"{doc}, shape of ``t``."
    return cached_property(get)


def segment_table(segments) -> np.ndarray:
    """Validate a piecewise-constant torque history; return it as an array.

    Parameters
    ----------
    segments : sequence of tuple
        ``(start, u)`` or ``(start, u, load)`` per segment: the time it
        starts, s, and the constant reflected motor torque and signed load
        torque on it, N m (``load`` 0 when omitted). Starts must be finite,
        strictly increasing and the first one 0; the last segment lasts for
        ever.

    Returns
    -------
    ndarray, shape (n, 3)
        Rows ``[start, u, load]``.

    Raises
    ------
    ValueError, TypeError
        The message names ``segments[i]`` and the unit of the bad entry.

    Examples
    --------
    >>> segment_table([(0.0, 0.5), (0.1, 1.0, 0.2)])
    array([[0. , 0.5, 0. ],
           [0.1, 1. , 0.2]])
    """
    if isinstance(segments, (str, bytes)) or not hasattr(segments, "__len__"):
        raise TypeError(f"segments must be a sequence of (start s, u N m[, load N m]) tuples, "
                        f"got {segments!r}")
    if len(segments) == 0:
        raise ValueError("segments must hold at least one (start s, u N m[, load N m]) tuple, "
                         "starting at 0 s")
    rows = []
    for i, seg in enumerate(segments):
        if isinstance(seg, (str, bytes)) or not hasattr(seg, "__len__") or len(seg) not in (2, 3):
            raise TypeError(f"segments[{i}] must be (start s, u N m) or (start s, u N m, "
                            f"load N m), got {seg!r}")
        start = validate.nonnegative(seg[0], f"segments[{i}] start", "s")
        u = validate.real(seg[1], f"segments[{i}] u", "N m")
        load = validate.real(seg[2], f"segments[{i}] load", "N m") if len(seg) == 3 else 0.0
        if i == 0 and start != 0.0:
            raise ValueError(f"segments[0] start (s) must be 0 (the experiment starts at "
                             f"t = 0), got {seg[0]!r}")
        if rows and start <= rows[-1][0]:
            raise ValueError(f"segments[{i}] start (s) must be later than segments[{i - 1}]'s "
                             f"{rows[-1][0]!r}, got {seg[0]!r}")
        rows.append((start, u, load))
    return np.array(rows)


class PiecewiseResponse:
    """The exact response to piecewise-constant torques at an array of times.

    Created by :func:`solve_piecewise`. Fields are computed on first access
    and cached; array fields have the shape ``S`` of the times (a scalar
    time gives 0-d values). At a segment's start the new torques already
    act (the torques are continuous from the right); the state is
    continuous, the accelerations jump. Units as in ``docs/conventions.md``.

    Calling the response, ``r(t_new)``, evaluates the same history at other
    times.

    Parameters
    ----------
    pieces : tuple of _Experiment
        Internal: one constant-torque experiment per segment, each started
        from the previous one's end state (use :func:`solve_piecewise`).
    table : ndarray, shape (n, 3)
        Internal: rows ``[start, u, load]``.
    t : float or array_like
        Times, s; any shape, finite and >= 0.

    Attributes
    ----------
    joint : Joint
        The parameters of the joint.
    t : ndarray, shape S
        Times, s.
    starts : ndarray, shape (n,)
        Start of each segment, s (the first is 0).
    segment : ndarray of int, shape S
        Index of the segment each time falls in.
    segment_states : ndarray, shape (4, n)
        ``[theta, q, theta_dot, q_dot]`` at each segment's start (rad, rad/s).
    u, load : ndarray, shape S
        The torques in effect at each time, N m.
    theta, q : ndarray, shape S
        Motor coordinate (joint side) and load angle, rad.
    theta_dot, q_dot : ndarray, shape S
        Motor and load speeds, rad/s.
    state : ndarray, shape (4,) + S
        ``[theta, q, theta_dot, q_dot]`` stacked along the first axis.
    theta_ddot, q_ddot : ndarray, shape S
        Accelerations under the torques in effect, rad/s^2.
    twist, twist_rate : ndarray, shape S
        ``theta - q`` (rad) and ``theta_dot - q_dot`` (rad/s).
    mean_angle, mean_speed : ndarray, shape S
        Inertia-weighted mean angle (rad) and its rate (rad/s).
    spring_torque, damper_torque, transmitted_torque : ndarray, shape S
        ``k*twist``, ``c*twist_rate`` and their sum (torque on the load), N m.
    kinetic_energy, spring_energy, stored_energy : ndarray, shape S
        As for :class:`flexjoint.Response`, J.
    relative_equilibrium_twist : ndarray, shape S
        The twist the segment in effect would settle to, rad.
    common_acceleration : ndarray, shape S
        ``(u - load)/(Jm + Jl)`` of the segment in effect, rad/s^2.
    motor_work, load_work : ndarray, shape S
        Work of the motor torque and signed load work since ``t = 0``,
        summed over the segments, J.
    damper_loss_exact : ndarray, shape S
        Energy dissipated since ``t = 0`` (Gauss-Legendre of the exact twist
        rate, segment by segment), J.
    initial_energy : float
        Stored energy at ``t = 0``, J.
    energy_residual : ndarray, shape S
        ``motor_work - load_work - (stored_energy - initial_energy) -
        damper_loss_exact``, J: zero up to rounding and quadrature error.
    """

    def __init__(self, pieces, table, t):
        self._pieces = pieces
        self._table = table
        self.t = validate.times(t, "t", "s")
        self.segment = (np.searchsorted(table[:, 0], self.t, side="right") - 1)[()]
        # One Response per segment hit, at its local times (checks the range now).
        flat, times = np.asarray(self.segment).reshape(-1), self.t.reshape(-1)
        self._groups = []
        for i in np.unique(flat):
            where = np.flatnonzero(flat == i)
            self._groups.append((i, where, Response(pieces[i], times[where] - table[i, 0])))

    def __call__(self, t) -> "PiecewiseResponse":
        """Return the same torque history evaluated at other times.

        Parameters
        ----------
        t : float or array_like
            Times, s; any shape, finite and >= 0.

        Returns
        -------
        PiecewiseResponse
        """
        return PiecewiseResponse(self._pieces, self._table, t)

    def __repr__(self):
        return (f"PiecewiseResponse({self.joint!r}, t.shape={self.t.shape}, "
                f"segments={[tuple(map(float, row)) for row in self._table]})")

    joint = property(lambda self: self._pieces[0].joint)
    starts = property(lambda self: self._table[:, 0].copy())
    initial_energy = property(lambda self: self._pieces[0].initial_energy)

    @property
    def segment_states(self):
        """``[theta, q, theta_dot, q_dot]`` at each segment's start, shape (4, n); a copy."""
        return np.array([[p.theta0, p.q0, p.theta_dot0, p.q_dot0] for p in self._pieces]).T

    def _gather(self, name, offsets=None):
        out = np.empty(self.t.size)
        for i, where, r in self._groups:
            out[where] = getattr(r, name)
            if offsets is not None:
                out[where] += offsets[i]
        return out.reshape(self.t.shape)[()]

    def _ends(self, name):
        """``name`` accumulated up to each segment's start, shape (n,)."""
        steps = [float(getattr(Response(p, end - start), name)) for p, start, end in
                 zip(self._pieces[:-1], self._table[:-1, 0], self._table[1:, 0])]
        return np.concatenate([[0.0], np.cumsum(steps)])

    theta = _field("theta", "Motor coordinate on the joint side, rad")
    q = _field("q", "Load angle, rad")
    theta_dot = _field("theta_dot", "Motor speed on the joint side, rad/s")
    q_dot = _field("q_dot", "Load speed, rad/s")
    twist = _field("twist", "Twist ``theta - q``, rad")
    twist_rate = _field("twist_rate", "Twist rate ``theta_dot - q_dot``, rad/s")
    mean_angle = _field("mean_angle", "Inertia-weighted mean angle, rad")
    mean_speed = _field("mean_speed", "Rate of the mean angle, rad/s")
    theta_ddot = _field("theta_ddot", "Motor acceleration ``(u - tau_s)/Jm``, rad/s^2")
    q_ddot = _field("q_ddot", "Load acceleration ``(tau_s - load)/Jl``, rad/s^2")
    spring_torque = _field("spring_torque", "Spring torque ``k*twist``, N m")
    damper_torque = _field("damper_torque", "Damper torque ``c*twist_rate``, N m")
    transmitted_torque = _field("transmitted_torque", "Coupling torque on the load, N m")
    kinetic_energy = _field("kinetic_energy", "Kinetic energy, J")
    spring_energy = _field("spring_energy", "Spring energy ``k*twist**2/2``, J")
    stored_energy = _field("stored_energy", "Kinetic plus spring energy, J")
    relative_equilibrium_twist = _field(
        "relative_equilibrium_twist", "Equilibrium twist of the segment in effect, rad")
    common_acceleration = _field(
        "common_acceleration", "``(u - load)/(Jm + Jl)`` of the segment in effect, rad/s^2")
    motor_work = _field("motor_work", "Work of the motor torque since t = 0, J",
                        cumulative=True)
    load_work = _field("load_work", "Signed load work since t = 0, J", cumulative=True)
    damper_loss_exact = _field("damper_loss_exact", "Damper loss since t = 0 (Gauss-Legendre), J",
                               cumulative=True)

    @cached_property
    def u(self):
        """Reflected motor torque in effect, N m, shape of ``t``."""
        return self._table[:, 1][self.segment][()]

    @cached_property
    def load(self):
        """Signed load torque in effect, N m, shape of ``t``."""
        return self._table[:, 2][self.segment][()]

    @property
    def state(self):
        """``[theta, q, theta_dot, q_dot]`` (rad, rad/s), shape ``(4,) + t.shape``."""
        return np.stack([np.asarray(getattr(self, n)) for n in ("theta", "q", "theta_dot",
                                                                  "q_dot")])

    @cached_property
    def energy_residual(self):
        """``motor_work - load_work - (stored - initial) - damper_loss_exact``, J."""
        return (self.motor_work - self.load_work - (self.stored_energy - self.initial_energy)
                - self.damper_loss_exact)


def solve_piecewise(joint: Joint, t, segments, *, theta0=0.0, q0=0.0, theta_dot0=0.0,
                    q_dot0=0.0) -> PiecewiseResponse:
    """Exact response of a flexible joint to piecewise-constant torques.

    Parameters
    ----------
    joint : Joint
        Stiffness, damping and the two inertias.
    t : float or array_like
        Times at which to evaluate, s; any shape, all finite and >= 0.
    segments : sequence of tuple
        ``(start, u)`` or ``(start, u, load)``: from ``start`` (s) on, the
        reflected motor torque ``u`` and the signed load torque ``load``
        (N m; 0 when omitted) are constant until the next start. The first
        start is 0, starts increase strictly, the last segment lasts for ever.
        :meth:`flexjoint.core.shaping.Shaper.shape_step` writes one.
    theta0, q0 : float, default 0.0
        Initial motor coordinate (joint side) and load angle, rad.
    theta_dot0, q_dot0 : float, default 0.0
        Initial motor and load speeds, rad/s.

    Returns
    -------
    PiecewiseResponse
        Lazily computed fields of the shape of `t`: the states, twist,
        torques, energies and the work and loss since ``t = 0``.

    Raises
    ------
    ValueError, TypeError
        An input is not finite, out of range or not a number, or the
        segments are malformed; the message names the parameter and its
        unit.

    See Also
    --------
    flexjoint.solve : one segment (constant torques).

    Examples
    --------
    >>> r = solve_piecewise(Joint(k=8.0, c=0.2), [0.05, 0.5], [(0.0, 1.0), (0.1, 0.0)])
    >>> print(r.u, r.twist.round(6))
    [1. 0.] [ 0.046378 -0.001354]
    """
    require_joint(joint)
    table = segment_table(segments)
    state = [validate.real(v, n, un) for v, n, un in
             zip((theta0, q0, theta_dot0, q_dot0), ("theta0", "q0", "theta_dot0", "q_dot0"),
                 ("rad", "rad", "rad/s", "rad/s"))]
    pieces = []
    for i, (start, u, load) in enumerate(table):
        if pieces:  # start where the previous segment ends
            end = Response(pieces[-1], start - table[i - 1, 0])
            state = [float(v) for v in end.state]
        pieces.append(_Experiment(joint, *state, u, load, DEFAULT_QUADRATURE_STEP))
    return PiecewiseResponse(tuple(pieces), table, t)
