"""What a question and a sheet are: :class:`Question`, :class:`Hint`, :class:`Sheet`.

(About 630 lines: the two classes every sheet's module builds on, with the few helpers
their definitions use, as the sheets' modules beside it read them.)

A :class:`Sheet` is one lesson's exercise sheet: its parameters (the
standard numbers are variant 0), how a per-student variant draws them, the
numbers its setup cell shows, and its :class:`Question` objects. A question
knows its id (also the name of the variable or function the student
defines), its points, unit and tolerance, how to compute the expected
answer from the sheet's parameters, and the classic mistakes it recognises
(:class:`Hint`).

Every number a question's text states is one of the setup cell's
parameters (a placeholder such as ``{k:g}``), so a variant always shows its
own numbers, and the expected answers are computed from exactly the values
the setup cell shows. Signs, units and symbols follow ``docs/conventions.md``.
"""

from __future__ import annotations

import hashlib
import math
import zlib
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

__all__ = ["Hint", "Part", "Question", "Sheet", "seed_for", "KINDS", "MANUAL_FORMS", "PER_CALL",
           "DATA_FIGURES", "flipped", "doubled", "TOTAL_NOT_REDUCED", "COURSE_INERTIAS",
           "INERTIA_RANGES", "same_dynamics", "inertia_scale"]

#: The kinds of answer a question takes. ``manual``: marked by a person (free text, or a
#: figure the student makes); the automatic grade leaves it to mark.
KINDS = ("number", "choice", "function", "manual")

#: What the student hands in for a ``manual`` question (:attr:`Question.manual`).
MANUAL_FORMS = ("text", "figure")

#: :attr:`Question.partial` of a function question whose points are split evenly over its
#: checked calls.
PER_CALL = "calls"

#: Significant figures of measured data in a setup cell (a sheet's :attr:`Sheet.data`).
DATA_FIGURES = 6

#: The course's inertias ``(Jm, Jl)``, kg m²: every lesson's, and variant 0 of every sheet.
COURSE_INERTIAS = (0.02, 0.08)

#: Grids ``(low, high, step)`` on which a sheet's variants may draw the inertias, kg m²
#: (a sheet lists them in its :attr:`Sheet.ranges`). The load is always the heavier side,
#: ``Jl/Jm >= 1.25``, so no mistake that swaps the two goes unnoticed.
INERTIA_RANGES = dict(Jm=(0.010, 0.040, 0.002), Jl=(0.050, 0.160, 0.005))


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
        What the student reads when the answer matches `wrong`; formatted
        with the sheet's parameters.
    """

    wrong: Callable[[dict], Any]
    message: str


@dataclass(frozen=True)
class Part:
    """A part of a function question: some of its checked calls, worth points of their own.

    The part earns its points when the student's function is right on every one of its
    calls (see :attr:`Question.partial`).

    Attributes
    ----------
    name : str
        What the part checks, as the student reads it (``"the spring alone (c·δ̇ = 0)"``).
    calls : tuple of int
        Indices (0-based) into the question's ``inputs(params)``.
    points : float
        Points of the part; a question's parts add up to its points.
    """

    name: str
    calls: tuple
    points: float


@dataclass(frozen=True)
class Question:
    """One graded question.

    Attributes
    ----------
    id : str
        Unique in the bank; the name of the variable (or function) that holds
        the student's answer in the notebook. Kept once published:
        gradebooks refer to it.
    points : int
        Points for a correct answer (all or nothing unless `partial` says otherwise; the
        feedback says why).
    kind : {"number", "choice", "function", "manual"}
        ``manual``: marked by a person (``python -m flexjoint manual``); see `manual`.
    text : str or callable
        Markdown template, formatted with the sheet's parameters
        (``str.format(**params)``), or ``text(params) -> str`` when the
        wording itself depends on the variant. Numbers come from placeholders
        only, never typed in.
    expected : callable
        ``expected(params)``: the answer -- a float (number), one of `choices`
        (choice), a reference function (function), or for a manual question the
        model answer the marker reads (a rubric, text).
    unit : str
        SI unit of a number answer or of a function's return value ("" for
        dimensionless).
    rtol, atol : float
        Relative and absolute tolerance: ``|x - expected| <= atol + rtol*|expected|``.
    hints : tuple of Hint
        Recognised mistakes, tried in order after the answer is found wrong.
    choices : tuple of str
        The options of a choice question.
    synonyms : tuple of (str, str)
        Other words the lessons use for an option, e.g. ``("critically
        damped", "critical")``; they count as that option.
    frequency : bool
        The answer is a frequency in rad/s: a value 2π times too small gets
        the "that looks like Hz" hint.
    signature : str
        ``name(arg, ...)`` of a function question.
    returns : str
        What a function question's function returns (for the placeholder).
    inputs : callable
        ``inputs(params)`` -> list of argument tuples a function question is
        checked on (JSON-friendly numbers and lists only).
    partial : None, str, tuple of Part or float
        Partial credit; None (the default): all or nothing. A function question:
        :data:`PER_CALL` splits its points evenly over the checked calls (right on 4
        of 5 calls earns 4/5 of them, rounded down to 0.01 point), or a tuple of
        :class:`Part` gives each part's points when every call of the part is right
        (the parts cover every call once). A number question: the points (fewer than
        `points`) an answer in the "close" band earns -- outside the tolerance but
        within :data:`flexjoint.exercises.checks.NEAR`, or the answer rounded to 2-3
        figures: the answers the check calls "close -- give more digits".
    manual : {"", "text", "figure"}
        What the student hands in for a ``manual`` question: text in quotes, or a
        matplotlib figure (the grader keeps it as a PNG).
    """

    id: str
    points: int
    kind: str
    text: Any
    expected: Callable[[dict], Any]
    unit: str = ""
    rtol: float = 1e-3
    atol: float = 1e-9
    hints: tuple = ()
    choices: tuple = ()
    synonyms: tuple = ()
    frequency: bool = False
    signature: str = ""
    returns: str = ""
    inputs: Callable[[dict], list] | None = None
    partial: Any = None
    manual: str = ""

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
        if any(option not in self.choices for _, option in self.synonyms):
            raise ValueError(f"question {self.id}: a synonym names an option it does not have")
        if (self.kind == "manual") != bool(self.manual) or \
                (self.manual and self.manual not in MANUAL_FORMS):
            raise ValueError(f"question {self.id}: a manual question needs manual= one of "
                             f"{MANUAL_FORMS}, and only a manual question has it")
        self._check_partial()

    def _check_partial(self):
        """Refuse a `partial` that does not fit the question's kind or its points."""
        p = self.partial
        if p is None:
            return
        if self.kind == "function":
            if p == PER_CALL:
                return
            if (isinstance(p, tuple) and p and all(isinstance(x, Part) for x in p)
                    and all(x.points > 0 and x.calls for x in p)
                    and math.isclose(sum(x.points for x in p), self.points)):
                return
            raise ValueError(f"question {self.id}: partial must be {PER_CALL!r} or Parts whose "
                             f"points add up to {self.points}")
        if self.kind == "number" and isinstance(p, (int, float)) and not isinstance(p, bool) \
                and 0 < p < self.points and self.rtol > 0:
            return
        raise ValueError(f"question {self.id}: partial credit is for function questions "
                         "(per call or per part) and number questions with a relative "
                         "tolerance (points for a close answer, fewer than the question's)")

    def parts(self, n_calls: int) -> tuple:
        """The parts a function question's calls are scored in (empty: all or nothing).

        Parameters
        ----------
        n_calls : int
            How many calls the question is checked on (``len(call_inputs(params))``).

        Returns
        -------
        tuple of Part
            With :data:`PER_CALL`, one part per call worth ``points / n_calls``.

        Raises
        ------
        ValueError
            Declared parts that do not cover each of the `n_calls` calls exactly once.
        """
        if self.kind != "function" or self.partial is None:
            return ()
        if self.partial == PER_CALL:
            return tuple(Part(f"call {i + 1}", (i,), self.points / n_calls)
                         for i in range(n_calls))
        covered = sorted(i for part in self.partial for i in part.calls)
        if covered != list(range(n_calls)):
            raise ValueError(f"question {self.id}: its parts must cover each of its {n_calls} "
                             f"calls once, they cover {covered}")
        return self.partial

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
            return f"to {self.figures} significant figures (within {100 * self.rtol:g} %)"
        if self.atol <= 1e-6:
            return "exactly"
        return f"to within ±{self.atol:g}"

    @property
    def figures(self) -> int:
        """Significant figures that always meet a relative tolerance (0 without one).

        Returns
        -------
        int
        """
        if self.rtol <= 0:
            return 0
        return math.ceil(math.log10(5.0 / self.rtol) - 1e-9)

    def body(self, params: dict) -> str:
        """The question's own text for these parameters (without the answer line).

        Parameters
        ----------
        params : dict
            The sheet's parameters (see :meth:`Sheet.params`).

        Returns
        -------
        str
        """
        return self.text(params) if callable(self.text) else self.text.format(**params)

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
        unit = f", {self.unit}" if self.unit and self.kind == "number" else ""
        pts = f"{self.points} point{'s' if self.points != 1 else ''}"
        if self.kind == "manual":
            pts += ", marked by hand"
        if self.kind == "manual" and self.manual == "figure":
            where = (f"Make the figure with matplotlib and store it in `{self.id}` (e.g. `fig, "
                     f"ax = plt.subplots()` … `{self.id} = fig`); a person marks it after you "
                     "hand the sheet in")
        elif self.kind == "manual":
            where = (f"Write your answer as text in quotes in `{self.id}` (a few sentences); a "
                     "person marks it after you hand the sheet in")
        elif self.kind == "function":
            where = f"Write the function `{self.signature}`"
            if self.unit:
                where += f"; it returns {self.unit}"
        elif self.kind == "choice":
            opts = ", ".join(f'`"{c}"`' for c in self.choices)
            where = f"Store one of {opts} in `{self.id}`"
        else:
            where = (f"Store the number in `{self.id}`" + (f" (in {self.unit})" if self.unit else "")
                     + f", {self.precision}")
        return f"**`{self.id}`** ({pts}{unit}). {self.body(params)}\n\n{where}."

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
        Parameter -> value: the standard numbers (variant 0).
    ranges : dict
        Parameter -> ``(low, high, step)``: a variant draws each on this grid.
    info : dict
        Parameter -> ``(unit, description)``: the numbers the setup cell
        shows, in this order. A question's text may state only these.
    questions : tuple of Question
    derived : callable
        ``derived(params)`` -> dict of parameters that follow from the others
        (e.g. the doubled stiffness).
    variant : callable, optional
        ``variant(params, rng) -> dict`` of changes a variant makes after the
        grid draws, for draws that depend on each other (e.g. a damping
        coefficient chosen for a damping regime); ``rng`` is the variant's
        :class:`numpy.random.Generator`. Not used for variant 0.
    scaled : tuple of str
        Stiffnesses and damping coefficients whose grid in :attr:`ranges` is meant for
        :data:`COURSE_INERTIAS`: a variant that draws the inertias too scales them with
        :func:`same_dynamics` (after the grid draws, before :attr:`variant`), so its ωn and
        ζ span what the grids span with the course inertias.
    data : callable, optional
        ``data(params, rng) -> dict`` of measured samples (name -> sequence
        of floats, e.g. a noisy ring-down trace) that the setup cell shows
        as lists; each value is rounded to :data:`DATA_FIGURES` significant
        figures first, so the answers are computed from exactly what the
        student sees. ``rng`` is seeded by the variant (variant 0 too).
    """

    id: str
    title: str
    lesson: str
    defaults: dict
    ranges: dict
    info: dict
    questions: tuple
    derived: Callable[[dict], dict] = field(default=_no_derived)
    variant: Callable | None = None
    scaled: tuple = ()
    data: Callable | None = None

    def params(self, seed: int = 0) -> dict:
        """The sheet's parameters for a variant.

        Parameters
        ----------
        seed : int, default 0
            The variant: 0 gives the standard numbers; any other integer
            draws each ranged parameter on its grid, reproducibly (see
            :func:`seed_for`).

        Returns
        -------
        dict
            Parameter -> float, including the derived ones, and the measured
            data (name -> tuple of floats, as shown).
        """
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
        p = dict(self.defaults)
        if seed:
            rng = np.random.default_rng([int(seed), zlib.crc32(self.id.encode())])
            for name in sorted(self.ranges):
                lo, step, n = _grid(*self.ranges[name])
                p[name] = round(lo + step * int(rng.integers(0, n + 1)), 10)
            p.update(same_dynamics(p, self.scaled) if self.scaled else {})
            if self.variant is not None:
                p.update({k: round(float(v), 10) for k, v in self.variant(dict(p), rng).items()})
        p.update(self.derived(p))
        if self.data is not None:
            rng = np.random.default_rng([int(seed), zlib.crc32(self.id.encode()), 1])
            p.update({name: tuple(float(f"{float(x):.{DATA_FIGURES}g}") for x in values)
                      for name, values in self.data(dict(p), rng).items()})
        return p

    def public(self, seed: int = 0) -> dict:
        """The parameters a student's own kernel may hold: what the setup cell shows.

        The numbers and measured data of :attr:`info`, and what :attr:`derived`
        makes of them; not a variant's hidden draws (sheet 09's joint, whose trace
        the setup cell shows). Every question computes its answer, hints and text
        from these alone (``tests/exercises/test_integrity.py``), so a practice
        :class:`~flexjoint.exercises.checks.Checker` needs nothing else.

        Parameters
        ----------
        seed : int, default 0
            The variant.

        Returns
        -------
        dict
        """
        p = self.shown(seed)
        p.update(self.derived(dict(p)))
        return p

    def shown(self, seed: int = 0) -> dict:
        """The numbers the setup cell shows for a variant (the :attr:`info` entries).

        Parameters
        ----------
        seed : int, default 0
            The variant.

        Returns
        -------
        dict
            Name -> float, or tuple of floats for measured data.
        """
        p = self.params(seed)
        return {name: p[name] for name in self.info}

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
        """Sum of the questions' points (those a person marks too)."""
        return sum(q.points for q in self.questions)

    @property
    def manual(self) -> tuple:
        """The questions a person marks (``kind == "manual"``), in order."""
        return tuple(q for q in self.questions if q.kind == "manual")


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


def same_dynamics(p: dict, names=("k",)) -> dict:
    """Stiffness (and damping) scaled with a variant's inertias, so its dynamics stay the course's.

    A variant that draws the inertias (:data:`INERTIA_RANGES`) draws the stiffness and
    damping on grids meant for the course inertias; scaled by μ/μ₀ (μ = Jm Jl/(Jm + Jl),
    μ₀ the course's), the natural frequency ωn = √(k/μ) and the damping ratio
    ζ = c/(2√(kμ)) span exactly what they span with the course inertias, so what a sheet
    says about them (stable, underdamped, an order near 4, ...) still holds.

    Parameters
    ----------
    p : dict
        The variant's drawn parameters, with ``Jm`` and ``Jl`` (kg m²) and each of `names`.
    names : tuple of str, default ("k",)
        The stiffnesses (N m/rad) and damping coefficients (N m s/rad) to scale.

    Returns
    -------
    dict
        Name -> scaled value, rounded to 0.01 N m/rad (a stiffness) or 0.001 N m s/rad (a
        name starting with ``c``).

    Examples
    --------
    >>> same_dynamics({"Jm": 0.02, "Jl": 0.08, "k": 8.0})
    {'k': 8.0}
    >>> same_dynamics({"Jm": 0.04, "Jl": 0.16, "k": 8.0, "c": 0.2}, ("k", "c"))
    {'k': 16.0, 'c': 0.4}
    """
    scale = inertia_scale(p)
    return {n: round(p[n] * scale, 3 if n.startswith("c") else 2) for n in names}


def inertia_scale(p: dict) -> float:
    """μ/μ₀: a variant's reduced inertia over the course's (:data:`COURSE_INERTIAS`).

    Parameters
    ----------
    p : dict
        Parameters with ``Jm`` and ``Jl``, kg m².

    Returns
    -------
    float

    Examples
    --------
    >>> inertia_scale({"Jm": 0.02, "Jl": 0.08})
    1.0
    """
    jm, jl = COURSE_INERTIAS
    return (p["Jm"] * p["Jl"] / (p["Jm"] + p["Jl"])) / (jm * jl / (jm + jl))


# -- mistakes several sheets recognise ------------------------------------------------------
def flipped(f, what="sign"):
    """A hint for the answer with its sign flipped.

    Parameters
    ----------
    f : callable
        ``f(params)``: the right answer.
    what : str
        What is flipped, for the message.

    Returns
    -------
    Hint
    """
    return Hint(lambda p: -f(p), f"The {what} is flipped. Check the sign conventions: "
                                 "positive twist gives positive torque on the load, and a "
                                 "positive load parameter τl is the torque −τl on the load.")


def doubled(f):
    """A hint for an energy twice too large (the ½ left out).

    Parameters
    ----------
    f : callable
        ``f(params)``: the right energy, J.

    Returns
    -------
    Hint
    """
    return Hint(lambda p: 2.0 * f(p), "That is twice the answer: each energy term has a "
                                      "factor ½ (E = ½ k δ², ½ J ω²).")


#: Hint text for the total inertia used where the reduced inertia belongs.
TOTAL_NOT_REDUCED = ("You used the total inertia J = Jm + Jl; that moves the mean angle. The "
                     "twist mode has the reduced inertia μ = Jm Jl/(Jm + Jl).")
