"""The question bank of the graded exercise sheets: every question, defined once.

A :class:`Sheet` is one lesson's exercise sheet. It holds the sheet's
parameters (the seed lesson's numbers by default), the ranges a per-student
variant may draw them from, and its :class:`Question` objects. A question
knows its id (which is also the name of the variable or function the student
defines), its points, its unit, its tolerance, how to compute the expected
answer **from the model** for any parameters, and the classic mistakes it
recognises (:class:`Hint`).

Nothing here stores an answer: ``question.expected(params)`` calls the
flexjoint model every time, so a variant with other numbers gets its own
expected values. Signs, units and symbols follow ``docs/conventions.md``.

>>> sheet = SHEETS["02_twist_under_load"]
>>> p = sheet.params()              # the seed lesson's numbers
>>> sheet.question("hold_twist").expected(p)
0.0625
>>> sheet.params(seed_for("ada"))["load"] != p["load"] or True
True
"""

from __future__ import annotations

import hashlib
import math
import zlib
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .exact import solve
from .model import Joint, initial_accelerations, static_hold
from .numeric import simulate

__all__ = ["Hint", "Question", "Sheet", "SHEETS", "sheet", "seed_for", "KINDS"]

#: The kinds of answer a question takes.
KINDS = ("number", "choice", "function")

#: Course inertias, kg m² (the lab fixes them; variants do not change them).
JM, JL = 0.02, 0.08


def _joint(p, **changes):
    """The course joint (``Jm = JM``, ``Jl = JL``, no damping) at the variant's ``k``.

    `changes` override any of its parameters, e.g. ``c=p["c"]``.
    """
    return Joint(**{"k": p["k"], "Jm": JM, "Jl": JL, **changes})


@dataclass(frozen=True)
class Hint:
    """A classic mistake a question recognises.

    Attributes
    ----------
    wrong : callable
        ``wrong(params)`` returns the answer a student who makes this mistake
        gives: a number (or a choice string) for number and choice questions,
        a function of the question's arguments for function questions.
    message : str
        What the student reads when the answer matches `wrong`.
    """

    wrong: Callable[[dict], Any]
    message: str


@dataclass(frozen=True)
class Question:
    """One graded question.

    Attributes
    ----------
    id : str
        Unique in the bank; the name of the variable (or function) that holds
        the student's answer in the notebook.
    points : int
        Points for a correct answer (all or nothing; the feedback says why).
    kind : {"number", "choice", "function"}
    text : str
        Markdown template, formatted with the sheet's parameters
        (``str.format(**params)``).
    expected : callable
        ``expected(params)``: the answer computed from the model -- a float
        (number), one of `choices` (choice) or a reference function (function).
    unit : str
        SI unit of a number answer or of a function's return value ("" for
        dimensionless).
    rtol, atol : float
        Relative and absolute tolerance: ``|x - expected| <= atol + rtol*|expected|``.
    hints : tuple of Hint
        Recognised mistakes, tried in order after the answer is found wrong.
    choices : tuple of str
        The options of a choice question.
    signature : str
        ``name(arg, ...)`` of a function question.
    returns : str
        What a function question's function returns (for the placeholder).
    inputs : callable
        ``inputs(params)`` -> list of argument tuples a function question is
        checked on (JSON-friendly numbers and lists only).
    """

    id: str
    points: int
    kind: str
    text: str
    expected: Callable[[dict], Any]
    unit: str = ""
    rtol: float = 1e-3
    atol: float = 1e-9
    hints: tuple = ()
    choices: tuple = ()
    signature: str = ""
    returns: str = ""
    inputs: Callable[[dict], list] | None = None

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"question {self.id}: kind must be one of {KINDS}, got {self.kind!r}")
        if not self.id.isidentifier():
            raise ValueError(f"question id must be a Python name, got {self.id!r}")
        if self.kind == "function" and (not self.signature.startswith(self.id + "(")
                                        or self.inputs is None):
            raise ValueError(f"function question {self.id} needs a signature and inputs")
        if self.kind == "choice" and not self.choices:
            raise ValueError(f"choice question {self.id} needs choices")

    @property
    def precision(self) -> str:
        """How precisely a number answer is checked, in words.

        Returns
        -------
        str
            E.g. ``"to 4 significant figures (within 0.1 %)"`` for the default
            ``rtol = 1e-3``, ``"exactly"`` or ``"to within ±0.05"``; ``""`` for
            choice and function questions.
        """
        if self.kind != "number":
            return ""
        if self.rtol > 0:
            # n figures are always within rtol when half a unit in the n-th figure,
            # relative to the smallest mantissa (1.000...), is: 5 * 10**-n <= rtol
            figures = math.ceil(math.log10(5.0 / self.rtol) - 1e-9)
            return f"to {figures} significant figures (within {100 * self.rtol:g} %)"
        if self.atol <= 1e-6:
            return "exactly"
        return f"to within ±{self.atol:g}"

    def render(self, params: dict) -> str:
        """The question's Markdown for these parameters.

        Parameters
        ----------
        params : dict
            The sheet's parameters (see :meth:`Sheet.params`).

        Returns
        -------
        str
        """
        body = self.text.format(**params)
        unit = f", {self.unit}" if self.unit and self.kind == "number" else ""
        pts = f"{self.points} point{'s' if self.points != 1 else ''}"
        if self.kind == "function":
            where = f"Write the function `{self.signature}`"
            if self.unit:
                where += f"; it returns {self.unit}"
        elif self.kind == "choice":
            opts = ", ".join(f'`"{c}"`' for c in self.choices)
            where = f"Store one of {opts} in `{self.id}`"
        else:
            where = (f"Store the number in `{self.id}`" + (f" (in {self.unit})" if self.unit else "")
                     + f", {self.precision}")
        return f"**`{self.id}`** ({pts}{unit}). {body}\n\n{where}."

    def call_inputs(self, params: dict) -> list:
        """Argument tuples a function question is checked on (empty otherwise).

        Parameters
        ----------
        params : dict
            The variant's parameters, from :meth:`Sheet.params`.

        Returns
        -------
        list of tuple
            One tuple of arguments per call; ``[]`` for other kinds of question.
        """
        if self.kind != "function":
            return []
        return [tuple(args) for args in self.inputs(params)]


def _grid(lo, hi, step):
    n = int(round((hi - lo) / step))
    return lo, step, n


def _no_derived(params: dict) -> dict:
    """The default of :attr:`Sheet.derived`: no parameter follows from the others.

    Parameters
    ----------
    params : dict
        The variant's drawn parameters.

    Returns
    -------
    dict
        Empty.
    """
    return {}


@dataclass(frozen=True)
class Sheet:
    """One lesson's exercise sheet.

    Attributes
    ----------
    id : str
        The sheet id; also the file name stem in ``solutions/`` and ``exercises/``.
    title : str
    lesson : str
        The lesson notebook the sheet practises.
    defaults : dict
        Parameter -> value: the seed lesson's numbers (variant seed 0).
    ranges : dict
        Parameter -> ``(low, high, step)``: a variant draws each on this grid.
    info : dict
        Parameter -> ``(unit, description)`` for the parameter cell.
    derived : callable
        ``derived(params)`` -> dict of parameters that follow from the others
        (e.g. the doubled stiffness).
    questions : tuple of Question
    """

    id: str
    title: str
    lesson: str
    defaults: dict
    ranges: dict
    info: dict
    questions: tuple
    derived: Callable[[dict], dict] = field(default=_no_derived)

    def params(self, seed: int = 0) -> dict:
        """The sheet's parameters for a variant.

        Parameters
        ----------
        seed : int, default 0
            0 gives the seed lesson's numbers; any other integer draws each
            ranged parameter on its grid, reproducibly (see :func:`seed_for`).

        Returns
        -------
        dict
            Parameter -> float, including the derived ones.
        """
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
        p = dict(self.defaults)
        if seed:
            rng = np.random.default_rng([int(seed), zlib.crc32(self.id.encode())])
            for name in sorted(self.ranges):
                lo, step, n = _grid(*self.ranges[name])
                p[name] = round(lo + step * int(rng.integers(0, n + 1)), 10)
        p.update(self.derived(p))
        return p

    def question(self, qid: str) -> Question:
        """The question with id `qid`.

        Parameters
        ----------
        qid : str
            A question id of this sheet (also the answer's variable name).

        Returns
        -------
        Question

        Raises
        ------
        KeyError
            An unknown id; the message lists the sheet's ids.
        """
        for q in self.questions:
            if q.id == qid:
                return q
        raise KeyError(f"sheet {self.id} has no question {qid!r}; "
                       f"it has {', '.join(q.id for q in self.questions)}")

    @property
    def max_score(self) -> int:
        """Sum of the questions' points."""
        return sum(q.points for q in self.questions)


def seed_for(student: str) -> int:
    """The variant seed of a student id: a stable, non-zero 48-bit integer.

    Parameters
    ----------
    student : str
        The id in the roster (case and surrounding spaces ignored).

    Returns
    -------
    int
    """
    digest = hashlib.sha256(str(student).strip().lower().encode()).hexdigest()
    return int(digest[:12], 16) or 1


# -- shared mistakes -------------------------------------------------------------
def _flip(f, what="sign"):
    return Hint(lambda p: -f(p), f"The {what} is flipped. Check the sign conventions: "
                                 "positive twist gives positive torque on the load, and a "
                                 "positive load parameter is the torque -load on the load.")


def _half(f):
    return Hint(lambda p: 2.0 * f(p), "That is twice the answer: the energy has a factor "
                                      "1/2 (E = k twist² / 2).")


# -- 01 coupling -------------------------------------------------------------------
def _tau(p):
    return p["k"] * p["twist"] + p["c"] * p["twist_rate"]


_coupling_inputs = lambda p: [  # noqa: E731
    (p["k"], p["c"], p["twist"], p["twist_rate"]),
    (8.0, 0.2, 0.05, -1.0),
    (12.0, 0.0, -0.03, 2.0),
    (5.0, 0.5, 0.0, 0.4),
    (16.0, 0.1, 0.02, 0.0),
]

COUPLING = Sheet(
    id="01_coupling",
    title="Two coordinates and the coupling",
    lesson="notebooks/01_coupling.ipynb",
    defaults=dict(N=10.0, J_rotor=0.0002, k=8.0, c=0.2, twist=0.05, twist_rate=-1.0),
    ranges=dict(N=(5.0, 20.0, 1.0), J_rotor=(0.0001, 0.0004, 0.00005),
                k=(5.0, 16.0, 0.5), c=(0.1, 0.4, 0.05), twist=(0.02, 0.08, 0.005),
                twist_rate=(-1.5, -0.5, 0.1)),
    info=dict(N=("", "gear ratio, rotor turns per joint turn"),
              J_rotor=("kg m²", "physical rotor inertia"),
              k=("N m/rad", "stiffness"), c=("N m s/rad", "coupling damping"),
              twist=("rad", "twist theta - q"), twist_rate=("rad/s", "twist rate")),
    questions=(
        Question(
            "Jm_reflected", 1, "number",
            "A rotor of inertia J_rotor = {J_rotor:g} kg m² drives the joint through an "
            "ideal gear of ratio N = {N:g}. What inertia Jm does the motor have on the "
            "joint side?",
            lambda p: p["N"] ** 2 * p["J_rotor"], unit="kg m²",
            hints=(Hint(lambda p: p["N"] * p["J_rotor"],
                        "You multiplied by N once; reflected inertia grows with N² "
                        "(kinetic energy is preserved)."),
                   Hint(lambda p: p["J_rotor"] / p["N"] ** 2,
                        "You divided by N²; seen from the slow joint side, the rotor "
                        "inertia is multiplied by N²."))),
        Question(
            "tau_spring", 1, "number",
            "With k = {k:g} N m/rad and twist δ = {twist:g} rad, what torque does the "
            "spring apply to the load?",
            lambda p: p["k"] * p["twist"], unit="N m", hints=(_flip(lambda p: p["k"] * p["twist"]),)),
        Question(
            "tau_total", 1, "number",
            "Add the damper: c = {c:g} N m s/rad and twist rate δ̇ = {twist_rate:g} rad/s. "
            "What total torque does the coupling transmit to the load?",
            _tau, unit="N m",
            hints=(Hint(lambda p: p["k"] * p["twist"] - p["c"] * p["twist_rate"],
                        "The damper's sign is flipped: τs = kδ + cδ̇, and a negative "
                        "twist rate gives a negative damper torque."),
                   Hint(lambda p: p["k"] * p["twist"],
                        "That is the spring part only; add the damper torque cδ̇."),
                   _flip(_tau))),
        Question(
            "theta_ddot", 1, "number",
            "With no motor torque and no load (u = 0, load = 0), Jm = 0.02 and Jl = 0.08 kg m², "
            "what is the motor's acceleration at this instant?",
            lambda p: -_tau(p) / JM, unit="rad/s²",
            hints=(Hint(lambda p: -_tau(p) / JL, "You divided by Jl: the motor equation is "
                                                  "Jm θ̈ = u − τs."),
                   Hint(lambda p: _tau(p) / JM, "The sign is flipped: the coupling torque "
                                                "pushes the motor back (Jm θ̈ = u − τs)."))),
        Question(
            "q_ddot", 1, "number",
            "And the load's acceleration?",
            lambda p: _tau(p) / JL, unit="rad/s²",
            hints=(Hint(lambda p: _tau(p) / JM, "You divided by Jm: the load equation is "
                                                "Jl q̈ = τs − load."),
                   Hint(lambda p: -_tau(p) / JL, "The sign is flipped: the coupling torque "
                                                 "pushes the load forward (Jl q̈ = τs − load)."))),
        Question(
            "coupling_torque", 2, "function",
            "Write the coupling law as a function of stiffness, damping, twist and twist rate. "
            "It is checked on several inputs, including yours (k = {k:g}, c = {c:g}, "
            "δ = {twist:g}, δ̇ = {twist_rate:g}).",
            lambda p: (lambda k, c, twist, twist_rate: k * twist + c * twist_rate),
            unit="N m", signature="coupling_torque(k, c, twist, twist_rate)",
            returns="the torque the coupling applies to the load, in N m",
            inputs=_coupling_inputs,
            hints=(Hint(lambda p: (lambda k, c, d, r: k * d - c * r),
                        "The damper's sign is flipped: τs = k·twist + c·twist_rate."),
                   Hint(lambda p: (lambda k, c, d, r: k * d),
                        "The damper term c·twist_rate is missing."),
                   Hint(lambda p: (lambda k, c, d, r: -(k * d + c * r)),
                        "The sign is flipped: this is the torque on the motor, not on the load."))),
    ),
)


# -- 02 twist under load -------------------------------------------------------------
def _hold(p, k=None):
    return static_hold(_joint(p, k=p["k"] if k is None else k), p["load"])


def _balanced_peak(p):
    j = _joint(p)
    return float(solve(j, j.period / 2, u=p["load"], load=p["load"]).twist)


TWIST = Sheet(
    id="02_twist_under_load",
    title="Twist under load",
    lesson="notebooks/02_twist_under_load.ipynb",
    defaults=dict(load=0.5, k=8.0),
    ranges=dict(load=(0.3, 0.8, 0.05), k=(5.0, 12.0, 0.5)),
    info=dict(load=("N m", "signed load torque (the load feels -load)"),
              k=("N m/rad", "stiffness"), k2=("N m/rad", "the doubled stiffness")),
    derived=lambda p: {"k2": 2.0 * p["k"]},
    questions=(
        Question(
            "hold_u", 1, "number",
            "The joint holds a load τl = {load:g} N m at rest, with k = {k:g} N m/rad. What "
            "reflected motor torque u does the hold need?",
            lambda p: _hold(p).u, unit="N m",
            hints=(Hint(lambda p: -_hold(p).u,
                        "The sign of τl is flipped: a positive load parameter applies −τl to "
                        "the load, so the motor must supply +τl through the spring."),)),
        Question(
            "hold_twist", 1, "number",
            "What twist does the spring need to hold it?",
            lambda p: _hold(p).twist, unit="rad",
            hints=(Hint(lambda p: -_hold(p).twist,
                        "The sign of τl is flipped: the spring must push the load forward, so "
                        "the twist θ − q is positive for a positive load parameter."),
                   Hint(lambda p: p["load"] * p["k"], "You multiplied by k; twist = τl / k."))),
        Question(
            "hold_energy", 1, "number",
            "How much energy does the twisted spring store?",
            lambda p: _hold(p).spring_energy, unit="J",
            hints=(_half(lambda p: _hold(p).spring_energy),
                   Hint(lambda p: 0.5 * p["k"] * _hold(p).twist,
                        "The twist is not squared: E = k δ² / 2."))),
        Question(
            "stiff_twist", 1, "number",
            "Now double the stiffness to k2 = {k2:g} N m/rad, same load. What twist holds it?",
            lambda p: _hold(p, p["k2"]).twist, unit="rad",
            hints=(Hint(lambda p: _hold(p).twist, "That is the twist at k = {k:g}; use the "
                                                  "doubled stiffness."),)),
        Question(
            "stiff_energy", 1, "number",
            "And the spring energy at k2 = {k2:g} N m/rad?",
            lambda p: _hold(p, p["k2"]).spring_energy, unit="J",
            hints=(_half(lambda p: _hold(p, p["k2"]).spring_energy),
                   Hint(lambda p: _hold(p).spring_energy,
                        "That is the energy at the old stiffness."))),
        Question(
            "stiff_effect", 1, "choice",
            "At a fixed load, what does doubling the stiffness do to the hold's twist and "
            "spring energy?",
            lambda p: ("both halve" if math.isclose(
                _hold(p, p["k2"]).spring_energy / _hold(p).spring_energy, 0.5) else "neither"),
            choices=("both halve", "twist halves, energy quarters", "both double", "neither"),
            hints=(Hint(lambda p: "twist halves, energy quarters",
                        "E = k δ²/2 and k doubled as well: 2k (δ/2)²/2 is half the old "
                        "energy."),)),
        Question(
            "balanced_peak", 1, "number",
            "Start untwisted and at rest, with balanced torques u = τl = {load:g} N m and no "
            "damping (k = {k:g} N m/rad). What is the largest twist the joint reaches?",
            _balanced_peak, unit="rad",
            hints=(Hint(lambda p: _hold(p).twist,
                        "That is the equilibrium twist; starting from zero the undamped twist "
                        "overshoots it, to twice as far."),)),
    ),
)


# -- 03 modal decomposition ------------------------------------------------------------
def _free(p, t):
    return solve(_joint(p), t, theta0=p["theta0"])


def _half_period(p):
    return _free(p, _joint(p).period / 2)


def _swapped_half(p):
    """Reconstruction with the inertia weights swapped (a classic mistake)."""
    r = _half_period(p)
    alpha = float(r.mean_angle)
    d = float(r.twist)
    return alpha + JM / (JM + JL) * d, alpha - JL / (JM + JL) * d


MODAL = Sheet(
    id="03_modal",
    title="Common motion and elastic oscillation",
    lesson="notebooks/03_modal.ipynb",
    defaults=dict(theta0=0.1, k=8.0, u=0.5),
    ranges=dict(theta0=(0.05, 0.15, 0.01), k=(5.0, 16.0, 0.5), u=(0.3, 0.8, 0.05)),
    info=dict(theta0=("rad", "initial motor coordinate (q0 = 0, both at rest)"),
              k=("N m/rad", "stiffness"), u=("N m", "motor torque for the last two questions")),
    questions=(
        Question(
            "release_theta_ddot", 1, "number",
            "Release the spring: Jm = 0.02, Jl = 0.08 kg m², k = {k:g} N m/rad, no damping or "
            "external torques, θ = {theta0:g} rad, q = 0, both at rest. What is the motor's "
            "initial acceleration?",
            lambda p: initial_accelerations(_joint(p), theta0=p["theta0"])[0],
            unit="rad/s²",
            hints=(Hint(lambda p: -p["k"] * p["theta0"] / JL,
                        "You divided by Jl; the motor equation is Jm θ̈ = u − τs."),
                   Hint(lambda p: p["k"] * p["theta0"] / JM,
                        "The sign is flipped: the twisted spring pulls the motor back."))),
        Question(
            "release_q_ddot", 1, "number",
            "And the load's initial acceleration?",
            lambda p: initial_accelerations(_joint(p), theta0=p["theta0"])[1],
            unit="rad/s²",
            hints=(Hint(lambda p: p["k"] * p["theta0"] / JM,
                        "You divided by Jm; the load equation is Jl q̈ = τs − load."),
                   Hint(lambda p: -p["k"] * p["theta0"] / JL,
                        "The sign is flipped: the twisted spring pushes the load forward."))),
        Question(
            "release_energy", 1, "number",
            "What is the total energy of the release? (It stays constant without damping.)",
            lambda p: float(_free(p, 0.0).initial_energy), unit="J",
            hints=(_half(lambda p: float(_free(p, 0.0).initial_energy)),)),
        Question(
            "omega_n", 1, "number",
            "What is the angular natural frequency ωn of the twist?",
            lambda p: _joint(p).natural_frequency, unit="rad/s",
            hints=(Hint(lambda p: math.sqrt(p["k"] / JM),
                        "You used Jm; the twist oscillates with the reduced inertia "
                        "μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: math.sqrt(p["k"] / (JM + JL)),
                        "You used Jm + Jl; the twist oscillates with the reduced inertia "
                        "μ = Jm Jl/(Jm + Jl)."))),
        Question(
            "period", 1, "number",
            "What is the period of the elastic oscillation?",
            lambda p: _joint(p).period, unit="s",
            hints=(Hint(lambda p: 1.0 / _joint(p).natural_frequency,
                        "That is 1/ωn; the period is 2π/ωn (ωn is in rad/s)."),
                   Hint(lambda p: _joint(p).natural_frequency_hz,
                        "That is the frequency in Hz, not the period."))),
        Question(
            "half_theta", 1, "number",
            "Where is the motor after half an elastic period?",
            lambda p: float(_half_period(p).theta), unit="rad",
            hints=(Hint(lambda p: _swapped_half(p)[0],
                        "The Jm and Jl weights are swapped: θ = α + Jl/(Jm + Jl)·δ — the "
                        "light motor swings the most."),
                   Hint(lambda p: float(_half_period(p).twist) * JL / (JM + JL),
                        "You left out the mean angle α, which stays at its initial value."))),
        Question(
            "half_q", 1, "number",
            "Where is the load after half an elastic period?",
            lambda p: float(_half_period(p).q), unit="rad",
            hints=(Hint(lambda p: _swapped_half(p)[1],
                        "The Jm and Jl weights are swapped: q = α − Jm/(Jm + Jl)·δ."),
                   Hint(lambda p: -float(_half_period(p).twist) * JM / (JM + JL),
                        "You left out the mean angle α, which stays at its initial value."))),
        Question(
            "fixed_quantity", 1, "choice",
            "Which quantity stays fixed during this free release?",
            lambda p: ("mean angle" if np.ptp(_free(p, np.linspace(0, 1, 11)).mean_angle) < 1e-12
                       else "none"),
            choices=("motor angle", "load angle", "twist", "mean angle", "none")),
        Question(
            "twist_eq", 1, "number",
            "Now apply a constant motor torque u = {u:g} N m with no load (still k = {k:g} "
            "N m/rad). About which twist does the joint oscillate?",
            lambda p: float(solve(_joint(p), 0.0,
                                  u=p["u"]).relative_equilibrium_twist),
            unit="rad",
            hints=(Hint(lambda p: p["u"] / p["k"],
                        "u/k is the twist of a static hold; here the whole joint accelerates, "
                        "so only the share Jl/(Jm + Jl) of u twists the spring."),
                   Hint(lambda p: JM * p["u"] / ((JM + JL) * p["k"]),
                        "The Jm and Jl weights are swapped: δ_eq = Jl u / ((Jm + Jl) k)."))),
        Question(
            "common_acc", 1, "number",
            "And the common (mean) acceleration?",
            lambda p: float(solve(_joint(p), 0.0,
                                  u=p["u"]).common_acceleration),
            unit="rad/s²",
            hints=(Hint(lambda p: p["u"] / JM,
                        "You divided by Jm; the mean angle moves with the total inertia Jm + Jl."),
                   Hint(lambda p: p["u"] / (JM * JL / (JM + JL)),
                        "You divided by μ; the mean angle moves with the total inertia Jm + Jl."))),
    ),
)


# -- 04 damping --------------------------------------------------------------------
def _joint4(p, c=None):
    return _joint(p, c=p["c"] if c is None else c)


_TOTAL_NOT_REDUCED = ("You used the total inertia J = Jm + Jl; that moves the mean angle. The "
                      "twist mode has the reduced inertia μ = Jm Jl/(Jm + Jl).")

_regimes = ("undamped", "underdamped", "critical", "overdamped")
_regime_hints = (
    Hint(lambda p: "overdamped" if _joint4(p).damping_ratio < 1 else "underdamped",
         "Compare ζ = c / (2√(kμ)) with 1: below 1 the twist oscillates (underdamped), "
         "above 1 it creeps back without oscillating (overdamped)."),
)

DAMPING = Sheet(
    id="04_damping",
    title="Damping regimes",
    lesson="notebooks/04_damping.ipynb",
    defaults=dict(k=8.0, c=0.2, c2=1.5, spin=2.0),
    ranges=dict(k=(5.0, 16.0, 0.5), c=(0.1, 0.5, 0.05), c2=(1.1, 2.0, 0.1), spin=(1.0, 3.0, 0.5)),
    info=dict(k=("N m/rad", "stiffness"), c=("N m s/rad", "coupling damping"),
              c2=("N m s/rad", "a heavier damper"), spin=("rad/s", "common speed")),
    questions=(
        Question(
            "zeta", 1, "number",
            "With k = {k:g} N m/rad, c = {c:g} N m s/rad, Jm = 0.02 and Jl = 0.08 kg m², what "
            "is the damping ratio ζ of the twist?",
            lambda p: _joint4(p).damping_ratio,
            hints=(Hint(lambda p: 2 * _joint4(p).damping_ratio,
                        "The factor 2 is missing: ζ = c / (2√(kμ))."),
                   Hint(lambda p: p["c"] / (2 * math.sqrt(p["k"] * JM)),
                        "You used Jm; the twist mode has the reduced inertia μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: p["c"] / (2 * math.sqrt(p["k"] * (JM + JL))),
                        _TOTAL_NOT_REDUCED))),
        Question(
            "c_critical", 1, "number",
            "Which damping coefficient makes the twist critically damped?",
            lambda p: _joint4(p).critical_damping, unit="N m s/rad",
            hints=(Hint(lambda p: _joint4(p).critical_damping / 2,
                        "The factor 2 is missing: c_crit = 2√(kμ)."),
                   Hint(lambda p: 2 * math.sqrt(p["k"] * JM),
                        "You used Jm; use the reduced inertia μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: 2 * math.sqrt(p["k"] * (JM + JL)), _TOTAL_NOT_REDUCED))),
        Question(
            "regime", 1, "choice",
            "Name the damping regime at c = {c:g} N m s/rad.",
            lambda p: _joint4(p).regime, choices=_regimes, hints=_regime_hints),
        Question(
            "regime_c2", 1, "choice",
            "Name the regime with the heavier damper c = {c2:g} N m s/rad.",
            lambda p: _joint4(p, p["c2"]).regime, choices=_regimes,
            hints=(Hint(lambda p: "underdamped" if _joint4(p, p["c2"]).damping_ratio > 1
                        else "overdamped",
                        "Compare ζ = c / (2√(kμ)) with 1 for this damper."),)),
        Question(
            "damping_ratio", 2, "function",
            "Write the damping ratio as a function of the four parameters.",
            lambda p: (lambda k, c, Jm, Jl: Joint(k=k, c=c, Jm=Jm, Jl=Jl).damping_ratio),
            signature="damping_ratio(k, c, Jm, Jl)", returns="zeta, dimensionless",
            inputs=lambda p: [(p["k"], p["c"], JM, JL), (8.0, 0.2, 0.02, 0.08),
                              (16.0, 1.0, 0.05, 0.05), (2.0, 0.0, 0.1, 0.3), (9.0, 3.0, 0.01, 0.2)],
            hints=(Hint(lambda p: (lambda k, c, Jm, Jl: c / math.sqrt(k * Jm * Jl / (Jm + Jl))),
                        "The factor 2 is missing: ζ = c / (2√(kμ))."),
                   Hint(lambda p: (lambda k, c, Jm, Jl: c / (2 * math.sqrt(k * Jm))),
                        "You used Jm; use μ = Jm Jl/(Jm + Jl)."),
                   Hint(lambda p: (lambda k, c, Jm, Jl: c / (2 * math.sqrt(k * (Jm + Jl)))),
                        _TOTAL_NOT_REDUCED))),
        Question(
            "spin_speed", 1, "number",
            "Both inertias spin together at {spin:g} rad/s with no twist and no external "
            "torque, damper c = {c:g} N m s/rad. What is the motor speed one second later?",
            lambda p: float(solve(_joint4(p), 1.0, theta_dot0=p["spin"], q_dot0=p["spin"]).theta_dot),
            unit="rad/s",
            hints=(Hint(lambda p: 0.0,
                        "The damper acts on the twist rate θ̇ − q̇ only; a common rotation has "
                        "none, so nothing brakes it."),)),
    ),
)


# -- 05 energy ---------------------------------------------------------------------
def _damped(p, t=None, h=0.002):
    j = _joint(p, c=p["c"])
    return solve(j, p["time"] if t is None else t, theta0=p["theta0"], quadrature_step=h)


def _simpson_ratio(p):
    exact = float(_damped(p).damper_loss_exact)
    e1 = float(_damped(p, h=p["h1"]).damper_loss) - exact
    e2 = float(_damped(p, h=p["h1"] / 2).damper_loss) - exact
    return e1 / e2


def _accel(p):
    return solve(Joint(k=8.0, c=0.2, Jm=JM, Jl=JL), 1.0, u=p["u"])


ENERGY = Sheet(
    id="05_energy",
    title="Energy and work",
    lesson="notebooks/05_energy.ipynb",
    defaults=dict(k=8.0, c=0.2, theta0=0.1, time=0.1, h1=0.01, u=0.5),
    ranges=dict(k=(5.0, 16.0, 0.5), c=(0.1, 0.4, 0.05), theta0=(0.05, 0.15, 0.01),
                u=(0.3, 0.8, 0.05)),
    info=dict(k=("N m/rad", "stiffness"), c=("N m s/rad", "coupling damping"),
              theta0=("rad", "initial twist (q0 = 0, both at rest)"),
              time=("s", "reading time"), h1=("s", "coarse Simpson interval"),
              u=("N m", "motor torque of the last question")),
    questions=(
        Question(
            "initial_energy", 1, "number",
            "A damped release starts with θ = {theta0:g} rad, q = 0, both at rest, "
            "k = {k:g} N m/rad, c = {c:g} N m s/rad. What energy is stored at the start?",
            lambda p: float(_damped(p, 0.0).initial_energy), unit="J",
            hints=(_half(lambda p: float(_damped(p, 0.0).initial_energy)),)),
        Question(
            "stored_at_t", 1, "number",
            "How much energy is still stored at t = {time:g} s?",
            lambda p: float(_damped(p).stored_energy), unit="J",
            hints=(Hint(lambda p: float(_damped(p).damper_loss_exact),
                        "That is the energy the damper has removed, not what is left."),
                   Hint(lambda p: float(_damped(p).initial_energy),
                        "That is the initial energy; the damper has removed some since."))),
        Question(
            "loss_at_t", 1, "number",
            "How much energy has the damper removed by t = {time:g} s?",
            lambda p: float(_damped(p).damper_loss_exact), unit="J",
            hints=(Hint(lambda p: float(_damped(p).stored_energy),
                        "That is the energy still stored, not the loss."),)),
        Question(
            "simpson_ratio", 1, "number",
            "Estimate the damper loss at t = {time:g} s with composite Simpson, once with "
            "intervals h = {h1:g} s and once with h/2. Divide the first error (Simpson − "
            "exact) by the second. What ratio do you get?",
            _simpson_ratio, rtol=1e-2,
            hints=(Hint(lambda p: 1.0 / _simpson_ratio(p),
                        "That is the inverse: divide the error at h by the error at h/2."),
                   Hint(lambda p: 16.0,
                        "16 = 2⁴ is the ratio the theory predicts for Simpson's rule; compute "
                        "the ratio from your two measured errors."))),
        Question(
            "stored_energy", 2, "function",
            "Write the stored energy (kinetic plus spring) as a function of the inertias, the "
            "stiffness, both speeds and the twist.",
            lambda p: (lambda Jm, Jl, k, theta_dot, q_dot, twist:
                       0.5 * (Jm * theta_dot ** 2 + Jl * q_dot ** 2 + k * twist ** 2)),
            unit="J", signature="stored_energy(Jm, Jl, k, theta_dot, q_dot, twist)",
            returns="the stored energy, in J",
            inputs=lambda p: [(JM, JL, p["k"], 0.0, 0.0, p["theta0"]), (0.02, 0.08, 8.0, 1.0, -0.5, 0.1),
                              (0.05, 0.01, 12.0, -2.0, 3.0, -0.04), (0.02, 0.08, 8.0, 2.0, 2.0, 0.0)],
            hints=(Hint(lambda p: (lambda Jm, Jl, k, a, b, d: Jm * a ** 2 + Jl * b ** 2 + k * d ** 2),
                        "Each term is missing its factor 1/2."),
                   Hint(lambda p: (lambda Jm, Jl, k, a, b, d: 0.5 * (Jm * a ** 2 + Jl * b ** 2)),
                        "The spring energy k·twist²/2 is missing."))),
        Question(
            "accel_motor_work", 1, "number",
            "The 'accelerate' experiment: k = 8 N m/rad, c = 0.2 N m s/rad, start untwisted "
            "at rest, motor torque u = {u:g} N m, no load. How much work has the motor done "
            "after 1 s?",
            lambda p: float(_accel(p).motor_work), unit="J",
            hints=(Hint(lambda p: p["u"] * float(_accel(p).q),
                        "You used the load angle; motor work is u times the motor "
                        "coordinate's travel θ − θ0."),
                   Hint(lambda p: float(_accel(p).stored_energy),
                        "That is the stored energy; the motor also paid for the damper loss."))),
    ),
)


# -- 06 numerical check --------------------------------------------------------------
def _rk4_twist(p, h):
    return float(simulate(_joint(p), p["duration"], theta0=p["theta0"], h=h).twist[-1])


def _exact_twist(p):
    return float(solve(_joint(p), p["duration"], theta0=p["theta0"]).twist)


def _error(p, h):
    return abs(_rk4_twist(p, h) - _exact_twist(p))


_steps = ("0.01", "0.005", "0.0025", "0.001")


def _largest_fine_step(p):
    for h in _steps:
        if _error(p, float(h)) < p["tolerance"]:
            return h
    return "none"


def _rk4_reference(k, c, state, h):
    j = Joint(k=k, c=c, Jm=JM, Jl=JL)
    theta, q, w, v = (float(x) for x in state)
    return simulate(j, h, theta0=theta, q0=q, theta_dot0=w, q_dot0=v, h=h).final.tolist()


def _euler(k, c, state, h):
    theta, q, w, v = state
    tau = k * (theta - q) + c * (w - v)
    return [theta + h * w, q + h * v, w - h * tau / JM, v + h * tau / JL]


NUMERIC = Sheet(
    id="06_numerical_check",
    title="The numerical check",
    lesson="notebooks/06_numerical_check.ipynb",
    defaults=dict(k=8.0, theta0=0.1, duration=0.1, h=0.01, h_fine=0.0001, tolerance=1e-7),
    ranges=dict(k=(5.0, 16.0, 0.5), theta0=(0.05, 0.15, 0.01)),
    info=dict(k=("N m/rad", "stiffness"), theta0=("rad", "initial twist (q0 = 0, both at rest)"),
              duration=("s", "length of the run"), h=("s", "coarse RK4 step"),
              h_fine=("s", "the seed program's step"), tolerance=("rad", "twist error allowed")),
    questions=(
        Question(
            "steps_needed", 1, "number",
            "How many RK4 steps of h = {h_fine:g} s cover a run of {duration:g} s?",
            lambda p: float(simulate(_joint(p), p["duration"], theta0=p["theta0"],
                                     h=p["h_fine"]).t.size - 1),
            rtol=0.0, atol=1e-9,
            hints=(Hint(lambda p: p["duration"] / p["h_fine"] + 1,
                        "That counts the grid points t = 0, h, …, T; there is one step fewer."),)),
        Question(
            "rk4_step", 2, "function",
            "Write one classical RK4 step of the flexible joint (Jm = 0.02, Jl = 0.08 kg m², "
            "no motor torque, no load): take the state [θ, q, θ̇, q̇] and return the state "
            "h seconds later.",
            lambda p: _rk4_reference, unit="rad, rad/s",
            signature="rk4_step(k, c, state, h)", returns="the new state [theta, q, theta_dot, q_dot]",
            rtol=1e-7, atol=1e-12,
            inputs=lambda p: [(p["k"], 0.0, [p["theta0"], 0.0, 0.0, 0.0], p["h"]),
                              (8.0, 0.2, [0.1, 0.0, 0.0, 0.0], 0.01),
                              (12.0, 0.5, [0.3, -0.1, 1.0, -2.0], 0.005),
                              (5.0, 0.0, [0.0, 0.0, 1.0, 1.0], 0.02)],
            hints=(Hint(lambda p: _euler,
                        "That is one explicit Euler step; RK4 averages four slopes with "
                        "weights 1, 2, 2, 1 (divided by 6)."),)),
        Question(
            "rk4_error", 1, "number",
            "Run RK4 with h = {h:g} s from θ = {theta0:g} rad, q = 0 at rest, k = {k:g} N m/rad, "
            "no damping, for {duration:g} s. By how much does its twist differ from the exact "
            "solution's (absolute value)?",
            lambda p: _error(p, p["h"]), unit="rad", rtol=1e-2, atol=1e-12),
        Question(
            "order", 1, "number",
            "Halve the step to h/2 and measure the error again. Estimate the order of the "
            "method, p = log2(error at h / error at h/2).",
            lambda p: math.log2(_error(p, p["h"]) / _error(p, p["h"] / 2)), rtol=0.0, atol=0.05,
            hints=(Hint(lambda p: _error(p, p["h"]) / _error(p, p["h"] / 2),
                        "That is the error ratio itself; the order is its base-2 logarithm."),
                   Hint(lambda p: 4.0,
                        "4 is the order the theory predicts for RK4; compute p from your two "
                        "measured errors."))),
        Question(
            "fine_enough", 1, "choice",
            "Of the steps 0.01, 0.005, 0.0025 and 0.001 s, which is the largest whose twist "
            "error after {duration:g} s is below {tolerance:g} rad?",
            _largest_fine_step, choices=_steps + ("none",),
            hints=(Hint(lambda p: "0.001", "0.001 s is fine enough, but a larger step is too."),)),
    ),
)

#: Every sheet, by id, in lesson order.
SHEETS: dict[str, Sheet] = {s.id: s for s in (COUPLING, TWIST, MODAL, DAMPING, ENERGY, NUMERIC)}


def _check_bank():
    seen = {}
    for s in SHEETS.values():
        for q in s.questions:
            if q.id in seen:
                raise ValueError(f"question id {q.id} is used by {seen[q.id]} and {s.id}")
            seen[q.id] = s.id


_check_bank()


def sheet(sheet_id: str) -> Sheet:
    """The sheet with this id.

    Parameters
    ----------
    sheet_id : str
        A key of :data:`SHEETS`, e.g. ``"01_coupling"``.

    Returns
    -------
    Sheet

    Raises
    ------
    ValueError
        An unknown id; the message lists the known ones.
    """
    try:
        return SHEETS[sheet_id]
    except (KeyError, TypeError):
        raise ValueError(f"unknown sheet {sheet_id!r}; known sheets: {', '.join(SHEETS)}") from None
