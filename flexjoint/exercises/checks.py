"""Checking answers: the one-line check in a notebook, and the scorer the grader uses.

(About 800 lines, one job: judging an answer. Each kind of answer -- a number, a
choice, a function, a figure or a text -- has its evaluator beside the key it is judged
against, and the notebook's check and the grader go through the same functions, so what
counts as right is read in one file.)

:func:`evaluate` decides one answer against one question and returns a
:class:`Verdict` -- ``correct``, ``wrong`` (with the matching hint, or a
plain "not yet") or ``unanswered``. It never raises for a bad answer: a
string, ``None``, ``...``, an array, a function that raises or returns
nonsense all get a sentence, not a traceback.

What a question's answer is checked against, for one variant, is a
:class:`Key` (:func:`make_key`): the expected value, the inputs of a function
question and its expected outputs, and the wrong answers of the classic
mistakes with their hints -- all computed once, before any answer is seen.
The batch grader computes every key of a class before it runs the first
notebook, so no submission can change how another is scored.

Both the in-notebook check and the grader read an answer the same way
(:mod:`flexjoint.exercises.answers`): a live value is first made plain, exactly as the
grader receives it from the student's kernel, so the two always agree.

In a notebook a sheet's first cell makes a :class:`Checker`::

    from flexjoint.checks import Checker
    check = Checker("02_twist_under_load", seed=0)

(``flexjoint.checks`` is the path every issued sheet uses; it names this module's
:class:`Checker`) and a check cell is just ``check("hold_twist")``: it reads the variable
``hold_twist`` from the notebook and prints one line. The batch grader
(:mod:`flexjoint.grading`) uses the same :func:`evaluate`, in its own
process, on values it reads out of the student's kernel.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import re
import sys
import weakref
from dataclasses import dataclass
from fractions import Fraction

from .answers import (
    MISSING,
    Figure,
    Function,
    Opaque,
    Raised,
    as_number,
    as_vector,
    describe,
    plain,
)
from .answers import number_text as _num
from .calls import CALL_LIMIT, call_outputs, timeout_text
from .questions import Question
from .questions import sheet as _sheet

__all__ = ["Verdict", "Key", "make_key", "Raised", "Opaque", "MISSING", "NEAR", "evaluate",
           "form_verdict", "describe", "Checker", "FEEDBACK", "STATES", "round_points",
           "points_text"]

#: States of a verdict. ``recorded``: the answer is well formed and is graded at hand-in
#: (what ``check()`` says where it gives no verdict, see :class:`Checker`). ``partial``:
#: partly right, for part of the points (:attr:`Question.partial`). ``manual``: an answer a
#: person marks (a ``manual`` question), not scored here.
CORRECT, WRONG, UNANSWERED, RECORDED = "correct", "wrong", "unanswered", "recorded"
PARTIAL, MANUAL = "partial", "manual"
STATES = (CORRECT, PARTIAL, WRONG, UNANSWERED, RECORDED, MANUAL)

#: What :class:`Checker` gives: ``"full"`` (a verdict with hints, for practice; choice
#: questions are only recorded) or ``"form"`` (only whether each answer is well formed).
FEEDBACK = ("full", "form")

#: A wrong number within this relative distance of the expected one (but outside the
#: question's tolerance) gets "close — give more digits".
NEAR = 0.02


def round_points(x):
    """Points as the grades show them: an int when whole, else rounded to 0.01.

    Parameters
    ----------
    x : int, float or Fraction

    Returns
    -------
    int or float

    Examples
    --------
    >>> round_points(2.0), round_points(0.1 + 0.2), round_points(Fraction(4, 3))
    (2, 0.3, 1.33)
    """
    y = round(float(x), 2)
    return int(y) if y.is_integer() else y


def points_text(x) -> str:
    """Points as text: ``"2"``, ``"1.5"``, ``"1.33"``.

    Parameters
    ----------
    x : int, float or Fraction

    Returns
    -------
    str
    """
    return str(round_points(x))


def _share(points, right: int, n: int):
    """``points · right / n`` rounded down to 0.01 point (exactly, in fractions)."""
    return round_points(Fraction(math.floor(Fraction(points) * right * 100 / n), 100))


@dataclass(frozen=True)
class Verdict:
    """The outcome of checking one answer.

    Attributes
    ----------
    state : {"correct", "partial", "wrong", "unanswered", "recorded", "manual"}
    points : int or float
        Points earned: the question's points when correct, part of them when partly
        right (:attr:`Question.partial`, to 0.01 point), else 0 (also for an answer
        a person marks: the grader leaves it to mark).
    max_points : int
    message : str
        The reason, in one sentence: a hint, or what was wrong with the value.
    shown : str
        The student's value, as quoted in the feedback.
    """

    state: str
    points: int
    max_points: int
    message: str
    shown: str

    def line(self, qid: str) -> str:
        """The one-line check output for question `qid`.

        Parameters
        ----------
        qid : str
            The question id shown at the start of the line.

        Returns
        -------
        str
            ``"✓ qid: correct (...)"``, ``"◐ qid: partly right, 1.6/2 points — ..."``,
            ``"✗ qid: not yet — ..."`` or ``"… qid: not answered yet — ..."``.
        """
        if self.state == CORRECT:
            return f"✓ {qid}: correct ({self.shown})"
        if self.state == PARTIAL:
            return (f"◐ {qid}: partly right, {points_text(self.points)}/{self.max_points} "
                    f"point{'s' if self.max_points != 1 else ''} — {self.message}")
        if self.state == MANUAL:
            return f"• {qid}: marked by hand ({self.shown}) — {self.message}"
        if self.state == UNANSWERED:
            return f"… {qid}: not answered yet — {self.message}"
        if self.state == RECORDED:
            return f"• {qid}: recorded ({self.shown}) — {self.message}"
        return f"✗ {qid}: not yet — {self.message}"


def _unit(q: Question) -> str:
    """The unit after a quoted number (none for a function returning several quantities)."""
    return f" {q.unit}" if q.unit and "," not in q.unit else ""


def _close(x, ref, q: Question) -> bool:
    """Whether `x` (a float or list of floats) matches `ref` within the question's tolerance."""
    if isinstance(ref, list) or isinstance(x, list):
        return (isinstance(x, list) and isinstance(ref, list) and len(x) == len(ref)
                and all(_close(a, b, q) for a, b in zip(x, ref)))
    return abs(x - ref) <= q.atol + q.rtol * abs(ref)


def _norm_choice(value, q: Question):
    """The option a (plain) choice answer names (or a synonym of it), or None."""
    if isinstance(value, list) and len(value) == 1 and isinstance(value[0], str):
        value = value[0]
    if isinstance(value, str):
        def key(text):  # case, spaces, "-" and "_" do not matter
            return re.sub(r"[^\w.]", "", text.lower())

        names = [(c, c) for c in q.choices] + list(q.synonyms)
        return next((option for word, option in names if key(word) == key(value)), None)
    x, _ = as_number(value)
    if x is not None:
        for c in q.choices:
            try:
                if math.isclose(float(c), x, rel_tol=1e-12):
                    return c
            except ValueError:
                continue
    return None


def _fmt_hint(message: str, params: dict) -> str:
    try:
        return message.format(**params)
    except (KeyError, IndexError, ValueError):
        return message


def _round_figures(x: float, n: int) -> float:
    return float(f"{x:.{n - 1}e}")


def _auto_hints(q: Question, expected: float):
    """Mistakes recognised for every number question: degrees, Hz (frequencies only) and
    the sign (the answer rounded to 2 or 3 significant figures is :func:`_rounded`)."""
    out = []
    if q.unit == "rad":
        out.append((expected * 180.0 / math.pi,
                    "That looks like degrees; the course works in radians (multiply "
                    "degrees by π/180)."))
    if q.frequency:
        out.append((expected / (2.0 * math.pi),
                    "That looks like Hz (cycles per second); angular frequency in rad/s "
                    "is 2π times the frequency in Hz."))
    out.append((-expected, "The sign is flipped; check the sign conventions "
                           "(docs/conventions.md)."))
    return out


def _reference(value):
    """A model-computed value as a plain float or list of floats."""
    v = plain(value)
    if isinstance(v, list):
        out, problem = as_vector(v, None)
        if problem:
            raise ValueError(f"reference output {describe(v)}: {problem}")
        return out
    x, problem = as_number(v)
    if problem:
        raise ValueError(f"reference value {describe(v)}: {problem}")
    return x


def _rounded(q: Question, expected: float) -> tuple:
    """The answer rounded to 2 or 3 significant figures, where the question asks for more:
    answers the check calls close (they get "close — give more digits")."""
    if q.rtol <= 0 or expected == 0.0:
        return ()
    return tuple(_round_figures(expected, n) for n in (3, 2) if n < q.figures)


@dataclass(frozen=True)
class Key:
    """What one question's answer is checked against, for one variant.

    Made by :func:`make_key` from the model before any answer is seen; the
    grader makes every key of a class before it runs the first notebook.

    Attributes
    ----------
    qid : str
        The question id.
    expected : float, str or tuple
        The answer: a float (number question), one of the options (choice),
        or the expected output for each input (function question; each a
        float or a list of floats).
    inputs : tuple of tuple
        A function question's argument tuples (empty otherwise).
    hints : tuple of (wrong, message)
        The classic mistakes, in the order they are tried: the wrong answer
        (like `expected`; for a function, one output per input, None where the
        mistaken formula does not apply) and the sentence the student reads.
    close : tuple of float
        A number question's answer rounded to 2 or 3 significant figures (where it
        asks for more), tried after the hints: "close — give more digits".
    parts : tuple of Part
        The parts a function question's calls are scored in
        (:meth:`Question.parts`; empty: all or nothing).
    """

    qid: str
    expected: object
    inputs: tuple = ()
    hints: tuple = ()
    close: tuple = ()
    parts: tuple = ()


def make_key(q: Question, params: dict) -> Key:
    """Compute question `q`'s :class:`Key` for a variant's parameters.

    Parameters
    ----------
    q : Question
    params : dict
        The variant's parameters (:meth:`flexjoint.exercises.questions.Sheet.params`).

    Returns
    -------
    Key
    """
    def wrong_of(hint):
        try:
            return hint.wrong(params)
        except Exception:  # a mistake that does not apply to these numbers
            return None

    if q.kind == "number":
        expected = _reference(q.expected(params))
        hints = []
        for h in q.hints:
            w = wrong_of(h)
            try:
                w = _reference(w)
            except (ValueError, TypeError):
                continue
            hints.append((w, _fmt_hint(h.message, params)))
        hints += _auto_hints(q, expected)
        return Key(q.id, expected, (), tuple(hints), _rounded(q, expected))
    if q.kind == "manual":  # the model answer the marker reads
        return Key(q.id, str(q.expected(params)))
    if q.kind == "choice":
        hints = tuple((wrong_of(h), _fmt_hint(h.message, params)) for h in q.hints)
        return Key(q.id, q.expected(params), (), hints)
    inputs = tuple(q.call_inputs(params))
    ref = q.expected(params)
    expected = tuple(_reference(ref(*args)) for args in inputs)
    hints = []
    for h in q.hints:
        f = wrong_of(h)
        outs = []
        for args in inputs:
            try:
                outs.append(_reference(f(*args)))
            except Exception:
                outs.append(None)
        hints.append((tuple(outs), _fmt_hint(h.message, params)))
    return Key(q.id, expected, inputs, tuple(hints), parts=q.parts(len(inputs)))


def _shown_outputs(outputs) -> str:
    """The outputs as quoted in the feedback, up to the first call that raised."""
    shown = []
    for o in outputs:
        if isinstance(o, Raised):
            return ("returned " + "; ".join(shown) + "; then " if shown else "") + describe(o)
        shown.append(describe(o))
    return "returned " + "; ".join(shown)


def _args_text(args) -> str:
    return ", ".join(describe(a) if not isinstance(a, (list, tuple)) else describe(list(a))
                     for a in args)


def _call_problem(q, key, i, out):
    """Why call `i` of a function question is wrong (a sentence), or None when it is right."""
    args, want = key.inputs[i], key.expected[i]
    call = f"{q.id}({_args_text(args)})"
    if isinstance(out, Raised):
        return f"{call} raised {out.text}"
    got, problem = as_vector(out, len(want)) if isinstance(want, list) else as_number(out)
    if problem:
        return f"{call}: {problem}"
    if _close(got, want, q):
        return None
    for wrong, message in key.hints:
        if wrong[i] is not None and _close(got, wrong[i], q):
            return f"{call} returned {describe(out)}: {message}"
    return f"{call} returned {describe(out)}{_unit(q)}, which is not right"


def _evaluate_function(q, key, value, outputs):
    """(state, message, points) of a function answer: every checked call, scored by part."""
    if value is MISSING:
        return UNANSWERED, f"define the function {q.signature}", 0
    if outputs is None:
        if value is None or value is Ellipsis:
            return UNANSWERED, f"define the function {q.signature}", 0
        if isinstance(value, Function):
            return WRONG, "the grader got no output from this function", 0
        return WRONG, f"{q.id} should be a function {q.signature}, got {describe(value)}", 0
    if len(outputs) != len(key.inputs):
        return WRONG, "the grader got no output for some calls of this function", 0
    if all(o is None or o is Ellipsis for o in outputs):
        return UNANSWERED, "the function returns nothing yet; write its body", 0
    wrong = {}
    for i, out in enumerate(outputs):
        problem = _call_problem(q, key, i, out)
        if problem is not None:
            wrong[i] = problem
            if not key.parts:  # all or nothing: the first wrong call says why
                break
    if not wrong:
        return CORRECT, "", q.points
    first = wrong[min(wrong)]
    n = len(key.inputs)
    if not key.parts or len(wrong) == n:
        return WRONG, first, 0
    more = len(wrong) - 1
    tail = f" (and {more} more wrong call{'s' if more != 1 else ''})" if more else ""
    if isinstance(q.partial, str):  # PER_CALL, the one text a function's partial may be
        return (PARTIAL, f"{n - len(wrong)} of {n} calls right; wrong: {first}{tail}",
                _share(q.points, n - len(wrong), n))
    right = [part for part in key.parts if not wrong.keys() & set(part.calls)]
    if not right:
        return WRONG, first, 0
    failed = next(part for part in key.parts if part not in right)
    problem = wrong[min(wrong.keys() & set(failed.calls))]
    return (PARTIAL, f"{len(right)} of {len(key.parts)} parts right ("
            + "; ".join(part.name for part in right) + f"); wrong: {failed.name}: {problem}",
            round_points(sum(part.points for part in right)))


def _evaluate_number(q, key, value):
    """(state, message, shown, points) of a number answer."""
    x, problem = as_number(value)
    if problem:
        return WRONG, problem, describe(value), 0
    shown = f"{_num(x)}{_unit(q)}"
    if _close(x, key.expected, q):
        return CORRECT, "", shown, q.points
    for wrong, text in key.hints:
        if not _close(wrong, key.expected, q) and _close(x, wrong, q):
            return WRONG, f"{shown}: {text}", shown, 0
    if any(_close(x, r, q) for r in key.close) or (
            q.rtol > 0 and abs(x - key.expected) <= q.atol + NEAR * abs(key.expected)):
        text = f"{shown}: close — give more digits; this answer is checked {q.precision}"
        if q.partial:
            earns = (f"{text}; a close answer earns {points_text(q.partial)} of {q.points} "
                     f"point{'s' if q.points != 1 else ''}")
            return PARTIAL, earns, shown, round_points(q.partial)
        return WRONG, text, shown, 0
    return WRONG, f"{shown} is not right", shown, 0


def _is_figure(value) -> bool:
    """Whether a (live or kept) answer is a figure: a :class:`Figure`, or has ``savefig``."""
    if isinstance(value, Figure):
        return True
    return callable(getattr(value, "savefig", None)) or \
        callable(getattr(getattr(value, "figure", None), "savefig", None))


def _evaluate_manual(q, value):
    """(state, message, shown) of an answer a person marks: left to mark when it is one."""
    if value is MISSING or value is None or value is Ellipsis or \
            (isinstance(value, str) and not value.strip()):
        what = "your answer in quotes" if q.manual == "text" else "your figure"
        return (UNANSWERED, (f"{q.id} is not defined; " if value is MISSING else "")
                + f"replace the ... with {what}", "not answered")
    if q.manual == "text":
        if isinstance(value, str):
            n = getattr(value, "length", len(value))
            return (MANUAL, f"a text of {n} character{'s' if n != 1 else ''}; a person marks it",
                    describe(value))
        return (WRONG, f"{q.id} should be your answer as text in quotes, got {describe(value)}",
                describe(value))
    if _is_figure(value):
        return MANUAL, "a figure; a person marks it", "a figure"
    if isinstance(value, Opaque) and value.type == "figure":  # the grader could not keep it
        why = (f"a figure the grader could not keep ({value.repr}); a person marks it from "
               "the notebook")
        return MANUAL, why, "a figure, not kept"
    why = f"{q.id} should be a matplotlib figure (fig, ax = plt.subplots() … {q.id} = fig)"
    return WRONG, f"{why}, got {describe(value)}", describe(value)


def evaluate(q: Question, params: dict, value, outputs=None, key: Key | None = None) -> Verdict:
    """Check one answer; never raises for a bad answer.

    Parameters
    ----------
    q : Question
    params : dict
        The sheet's parameters for the student's variant.
    value : object
        The student's answer: any Python object (it is read as the grader
        reads it, see :func:`flexjoint.exercises.answers.plain`), :data:`MISSING` when
        the name is not defined. For a function question, the function itself
        (it is called on the question's inputs) ...
    outputs : list, optional
        ... or, from the grader, what the function returned on each input
        (values or :class:`Raised`), computed inside the student's kernel.
    key : Key, optional
        The question's key for these parameters; computed here when omitted.

    Returns
    -------
    Verdict
    """
    points = 0
    try:
        key = key if key is not None else make_key(q, params)
        if q.kind == "manual":
            state, msg, shown = _evaluate_manual(
                q, value if _is_figure(value) or isinstance(value, str) else plain(value))
            return Verdict(state, 0, q.points, msg, shown)
        if q.kind == "function" and outputs is None and callable(value) \
                and not isinstance(value, Function):
            outputs = call_outputs(key.inputs, value)
        value = plain(value)
        if outputs is not None:
            outputs = [o if isinstance(o, Raised) else plain(o) for o in outputs]
        shown = describe(value)
        if q.kind == "function":
            state, msg, points = _evaluate_function(q, key, value, outputs)
            if outputs is not None and value is not MISSING:
                shown = _shown_outputs(outputs)
        elif value is MISSING or value is None or value is Ellipsis:
            what = "a number" if q.kind == "number" else "one of the options"
            state = UNANSWERED
            msg = (f"{q.id} is not defined; " if value is MISSING else "") + \
                f"replace the ... with {what}"
        elif q.kind == "choice":
            choice = _norm_choice(value, q)
            if choice is None:
                state, msg = WRONG, (f"{shown} is not one of the options: "
                                     + ", ".join(repr(c) for c in q.choices))
            elif choice == key.expected:
                state, msg, points = CORRECT, "", q.points
            else:
                state = WRONG
                msg = next((text for wrong, text in key.hints if wrong == choice),
                           f"{choice!r} is not the answer")
        else:
            state, msg, shown, points = _evaluate_number(q, key, value)
    except Exception as exc:  # a bug or a hostile value: still one line
        state, msg, shown = WRONG, f"could not check this answer ({type(exc).__name__}: {exc})", "?"
        points = 0
    if state == UNANSWERED and value is not MISSING:
        shown = "not answered"
    return Verdict(state, points if state in (CORRECT, PARTIAL) else 0, q.points, msg, shown)


def _arity(signature: str) -> int:
    inside = signature[signature.index("(") + 1:signature.rindex(")")]
    return len([a for a in inside.split(",") if a.strip()])


def form_verdict(q, value) -> Verdict:
    """Whether an answer is well formed, without saying whether it is right.

    A number with the question's unit, one of the options, a function taking
    the question's arguments: ``recorded`` (0 points here; it is graded at
    hand-in). Nothing here uses the key, so it reveals nothing about it.

    Parameters
    ----------
    q : Question
    value : object
        The answer (:data:`MISSING` when the name is not defined).

    Returns
    -------
    Verdict
    """
    later = "it is graded when you hand the sheet in"
    try:
        if q.kind == "manual":
            state, msg, shown = _evaluate_manual(
                q, value if _is_figure(value) or isinstance(value, str) else plain(value))
            if state == MANUAL:
                n = len(value) if isinstance(value, str) else 0
                shown = (f"a text of {n} character{'s' if n != 1 else ''}"
                         if q.manual == "text" else "a figure")
                return Verdict(RECORDED, 0, q.points, "a person marks it after you hand the "
                               "sheet in", shown)
            return Verdict(state, 0, q.points, msg, shown)
        if q.kind == "function":
            if value is MISSING or value is None or value is Ellipsis:
                return Verdict(UNANSWERED, 0, q.points, f"define the function {q.signature}",
                               "not answered")
            if not callable(value):
                return Verdict(WRONG, 0, q.points, f"{q.id} should be a function {q.signature}, "
                               f"got {describe(plain(value))}", describe(plain(value)))
            try:
                inspect.signature(value).bind(*range(_arity(q.signature)))
            except TypeError:
                return Verdict(WRONG, 0, q.points, f"{q.id} should take the arguments of "
                               f"{q.signature}", describe(value))
            except ValueError:  # no signature to read (a builtin): the grader will see
                pass
            return Verdict(RECORDED, 0, q.points, f"a function {q.signature}; {later}",
                           describe(value))
        v = plain(value)
        if value is MISSING or v is None or v is Ellipsis:
            what = "a number" if q.kind == "number" else "one of the options"
            return Verdict(UNANSWERED, 0, q.points,
                           (f"{q.id} is not defined; " if value is MISSING else "")
                           + f"replace the ... with {what}", "not answered")
        if q.kind == "choice":
            choice = _norm_choice(v, q)
            if choice is None:
                return Verdict(WRONG, 0, q.points, f"{describe(v)} is not one of the options: "
                               + ", ".join(repr(c) for c in q.choices), describe(v))
            return Verdict(RECORDED, 0, q.points,
                           f"one of the options; choice answers are never marked here, {later}",
                           repr(choice))
        x, problem = as_number(v)
        if problem:
            return Verdict(WRONG, 0, q.points, problem, describe(v))
        return Verdict(RECORDED, 0, q.points, f"a number{_unit(q) and ' in' + _unit(q)}; {later}",
                       f"{_num(x)}{_unit(q)}")
    except Exception as exc:  # a hostile value: still one line
        return Verdict(WRONG, 0, q.points,
                       f"could not read this answer ({type(exc).__name__}: {exc})", "?")


class Checker:
    """The in-notebook check of one sheet variant.

    Parameters
    ----------
    sheet_id : str
        A sheet of :data:`flexjoint.exercises.questions.SHEETS`.
    variant : int, default 0
        The variant written by ``build-exercises`` (0: the standard numbers).
    call_limit : float or None, default :data:`CALL_LIMIT`
        Seconds each call of a student's function may take (None: no limit).
    seed : int, optional
        The older name of `variant` (sheets issued before it was renamed).
    feedback : {"full", "form"}, default "full"
        ``"full"``: a verdict with hints (for practice), except for choice
        questions, whose options one could otherwise try one by one: those are
        only *recorded*. ``"form"`` (assessed sheets, ``build-exercises --feedback
        form``): every answer is only checked to be well formed. A kernel whose
        package holds no key (the grader's) is always ``"form"``.

    In a Jupyter kernel the checker also refuses the package calls that would
    hand the sheet its answers (:mod:`flexjoint.exercises.lookups`).

    Examples
    --------
    >>> check = Checker("02_twist_under_load")
    >>> hold_twist = 0.0625
    >>> check("hold_twist", hold_twist)
    ✓ hold_twist: correct (0.0625 rad)
    """

    def __init__(self, sheet_id: str, variant: int = 0, call_limit: float | None = CALL_LIMIT,
                 *, seed: int | None = None, feedback: str = "full"):
        if feedback not in FEEDBACK:
            raise ValueError(f"feedback must be one of {FEEDBACK}, got {feedback!r}")
        self.sheet = _sheet(sheet_id)
        self.variant = variant if seed is None else seed
        self.keyless = bool(getattr(self.sheet, "keyless", False))
        self.feedback = "form" if self.keyless else feedback
        if self.feedback == "form" and not self.keyless:
            # an assessed sheet: the checker keeps what each question asks for, not its answer
            from ._keyless import keyless

            self.sheet, self.keyless = keyless(self.sheet), True
        # the setup cell's numbers only: a variant's hidden draws stay with the grader
        self.params = {} if self.feedback == "form" else self.sheet.public(self.variant)
        self.call_limit = call_limit
        self._keys = {}
        self._slow = weakref.WeakSet()  # functions that ran out of time: not called again
        if _in_kernel():
            from . import lookups

            lookups.install(self.sheet.id)

    def __repr__(self):
        return f"Checker({self.sheet.id!r}, variant={self.variant})"

    def key(self, qid: str) -> Key:
        """Question `qid`'s :class:`Key` for this variant (computed once).

        Parameters
        ----------
        qid : str
            A question id of the sheet.

        Returns
        -------
        Key
        """
        if self.feedback == "form":
            raise LookupError("this sheet's key stays with the grader")
        if qid not in self._keys:
            self._keys[qid] = make_key(self.sheet.question(qid), self.params)
        return self._keys[qid]

    def _outputs(self, key: Key, func):
        """What `func` returns on the key's inputs; a function that once ran out of time is
        not called again (so ``summary()`` does not wait for it a second time)."""
        try:
            slow = func in self._slow
        except TypeError:  # not weak-referenceable, so never recorded
            slow = False
        if slow:
            return [Raised(timeout_text(self.call_limit))] * len(key.inputs)
        out = call_outputs(key.inputs, func, self.call_limit)
        if any(isinstance(o, Raised) and o.text.startswith("TimeoutError") for o in out):
            try:
                self._slow.add(func)
            except TypeError:
                pass
        return out

    def verdict(self, qid: str, *value, namespace=None) -> Verdict:
        """The :class:`Verdict` for question `qid` (value given, or read by name).

        A function answer is called on the question's inputs, each call limited
        to ``call_limit`` seconds (see :func:`flexjoint.exercises.calls.time_limit`).

        Parameters
        ----------
        qid : str
            The question id, which is also the answer's variable name.
        *value : object, optional
            The answer; when omitted it is read from `namespace` by name.
        namespace : dict, optional
            Where to look the answer up by `qid` (e.g. a notebook's globals);
            an empty namespace (the answer is missing) by default.

        Returns
        -------
        Verdict
        """
        q = self.sheet.question(qid)
        if value:
            v = value[0]
        else:
            ns = namespace if namespace is not None else {}
            v = ns.get(qid, MISSING)
        if self.feedback == "form":
            return form_verdict(q, v)
        key = self.key(qid)
        if q.kind == "function" and callable(v):
            verdict = evaluate(q, self.params, v, self._outputs(key, v), key=key)
            return dataclasses.replace(verdict, shown=describe(v))
        return evaluate(q, self.params, v, key=key)

    def __call__(self, qid: str, *value) -> None:
        """Show one line: correct, not yet (with a hint) or not answered yet.

        In a notebook the line is shown as coloured feedback
        (:func:`flexjoint.view.verdict.feedback`: green, red or grey, its text the
        same line); elsewhere it is printed.

        Parameters
        ----------
        qid : str
            The question id, which is also the answer's variable name.
        *value : object, optional
            The answer; by default the notebook variable named `qid` is read.
        """
        try:
            ns = inspect.currentframe().f_back.f_globals
            _show(self._shown(qid, *value, namespace=ns).line(qid))
        except KeyError as exc:
            _show(f"? {qid}: {exc.args[0]}")

    def _shown(self, qid, *value, namespace=None) -> Verdict:
        """What the student sees: a choice question's answer is only recorded."""
        q = self.sheet.question(qid)
        if q.kind in ("choice", "manual") and self.feedback == "full":
            return form_verdict(q, value[0] if value else namespace.get(qid, MISSING))
        return self.verdict(qid, *value, namespace=namespace)

    def summary(self) -> None:
        """Show every question's line with its points, and the points so far."""
        ns = inspect.currentframe().f_back.f_globals
        total, later = 0, 0
        for q in self.sheet.questions:
            v = self._shown(q.id, namespace=ns)
            total += v.points
            if v.state == RECORDED:
                later += q.points
                _show(v.line(q.id), f"?/{q.points}  ")
            else:
                _show(v.line(q.id), f"{points_text(v.points)}/{q.points}  ")
        rest = (f" (and {later} point{'' if later == 1 else 's'} graded at hand-in)"
                if later else "")
        print(f"Score so far: {points_text(total)}/{self.sheet.max_score}{rest}")


def _in_kernel() -> bool:
    """Whether this runs in an IPython kernel (a notebook, or the grader's kernel)."""
    shell = sys.modules.get("IPython")
    try:
        ip = shell.get_ipython() if shell is not None else None
    except Exception:
        return False
    return ip is not None and type(ip).__name__ != "TerminalInteractiveShell"


def _show(line: str, points: str = "") -> None:
    """Display `line` as coloured feedback in IPython, else print it (after `points`)."""
    try:
        from IPython import get_ipython
    except ImportError:
        get_ipython = None
    if get_ipython is None or get_ipython() is None:
        print(points + line)
        return
    from IPython.display import display

    from ..view.verdict import feedback

    display(feedback(line, prefix=points))
