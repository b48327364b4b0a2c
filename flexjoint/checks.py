"""Checking answers: the one-line check in a notebook, and the scorer the grader uses.

:func:`evaluate` decides one answer against one question and returns a
:class:`Verdict` -- ``correct``, ``wrong`` (with the matching hint, or a
plain "not yet") or ``unanswered``. It never raises for a bad answer: a
string, ``None``, ``...``, an array, a function that raises or returns
nonsense all get a sentence, not a traceback.

In a notebook a sheet's first cell makes a :class:`Checker`::

    from flexjoint.checks import Checker
    check = Checker("02_twist_under_load", seed=0)

and a check cell is just ``check("hold_twist")``: it reads the variable
``hold_twist`` from the notebook and prints one line. The batch grader
(:mod:`flexjoint.grading`) uses the same :func:`evaluate`, in its own
process, on values it reads out of the student's kernel.
"""

from __future__ import annotations

import contextlib
import dataclasses
import inspect
import io
import math
import re
import signal
import threading
import time
import weakref
from dataclasses import dataclass
from numbers import Real

import numpy as np

from .questions import Question, sheet as _sheet

__all__ = ["Verdict", "Raised", "Opaque", "MISSING", "CALL_LIMIT", "NEAR", "evaluate",
           "call_outputs", "time_limit", "CallTimeout", "describe", "Checker"]

#: States of a verdict.
CORRECT, WRONG, UNANSWERED = "correct", "wrong", "unanswered"

#: Seconds one call of a student's function may take in a check (see :func:`time_limit`).
CALL_LIMIT = 2.0

#: A wrong number within this relative distance of the expected one (but outside the
#: question's tolerance) gets "close — give more digits".
NEAR = 0.02


class _Missing:
    def __repr__(self):
        return "MISSING"


#: The answer's name is not defined in the notebook at all.
MISSING = _Missing()


@dataclass(frozen=True)
class Raised:
    """A call of the student's function raised.

    Parameters
    ----------
    text : str
        What it raised, as ``"Type: message"``.
    """

    text: str


@dataclass(frozen=True)
class Opaque:
    """A value the grader could not carry out of the kernel.

    Parameters
    ----------
    type : str
        The name of the value's type.
    repr : str
        Its ``repr``, as the kernel printed it.
    """

    type: str
    repr: str


@dataclass(frozen=True)
class Verdict:
    """The outcome of checking one answer.

    Attributes
    ----------
    state : {"correct", "wrong", "unanswered"}
    points : int
        Points earned (the question's points when correct, else 0).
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
            ``"✓ qid: correct (...)"``, ``"✗ qid: not yet — ..."`` or
            ``"… qid: not answered yet — ..."``.
        """
        if self.state == CORRECT:
            return f"✓ {qid}: correct ({self.shown})"
        if self.state == UNANSWERED:
            return f"… {qid}: not answered yet — {self.message}"
        return f"✗ {qid}: not yet — {self.message}"


def _num(x) -> str:
    """A number for messages: 6 significant digits, never -0."""
    if isinstance(x, float) and (math.isnan(x) or math.isinf(x)):
        return repr(x)
    s = f"{x:.6g}"
    return "0" if s in ("-0", "0") else s


def describe(value) -> str:
    """A short, safe description of any answer value (for messages and feedback).

    Parameters
    ----------
    value : object
        Any answer: a number, an array, a function, :data:`MISSING`,
        :class:`Raised` or :class:`Opaque`.

    Returns
    -------
    str
        A short text (strings and reprs cut to 60 characters); never raises.
    """
    try:
        if value is MISSING:
            return "not defined"
        if value is Ellipsis:
            return "not answered"
        if value is None:
            return "None"
        if isinstance(value, Raised):
            return f"raised {value.text}"
        if isinstance(value, Opaque):
            return f"a {value.type}: {value.repr[:60]}"
        if isinstance(value, str):
            return repr(value[:60])
        if isinstance(value, bool):
            return repr(value)
        if isinstance(value, (Real, np.number)) and not isinstance(value, np.bool_):
            return _num(float(value))
        if callable(value):
            return f"a function {getattr(value, '__name__', '?')}"
        arr = np.asarray(value, dtype=float)
        if arr.ndim == 1 and arr.size <= 6:
            return "[" + ", ".join(_num(float(v)) for v in arr) + "]"
        return f"an array of shape {arr.shape}"
    except Exception:  # a value whose repr or conversion misbehaves
        return f"a {type(value).__name__}"


def _unit(q: Question) -> str:
    return f" {q.unit}" if q.unit and q.unit != "rad, rad/s" else ""


def _as_number(value):
    """``(float, None)`` or ``(None, reason)`` for a scalar answer."""
    if isinstance(value, bool) or isinstance(value, np.bool_):
        return None, f"expected a number, got the boolean {value!r}"
    if isinstance(value, str):
        return None, f"expected a number, got the text {value[:40]!r} (drop the quotes)"
    if isinstance(value, (Raised, Opaque)) or callable(value):
        return None, f"expected a number, got {describe(value)}"
    if isinstance(value, (Real, np.integer, np.floating)):
        x = float(value)
    else:
        try:
            arr = np.asarray(value, dtype=float)
        except Exception:
            return None, f"expected a number, got {describe(value)}"
        if arr.size != 1:
            return None, f"expected one number, got {describe(value)}"
        x = float(arr.reshape(()))
    if not math.isfinite(x):
        return None, f"your value is {x!r}; expected a finite number"
    return x, None


def _as_vector(value, n):
    if isinstance(value, (str, bytes, Raised, Opaque)) or callable(value) or value is None:
        return None, f"expected {n} numbers, got {describe(value)}"
    try:
        arr = np.asarray(value, dtype=float).reshape(-1)
    except Exception:
        return None, f"expected {n} numbers, got {describe(value)}"
    if arr.size != n:
        return None, f"expected {n} numbers, got {arr.size}"
    if not np.all(np.isfinite(arr)):
        return None, "the result contains a non-finite number"
    return arr, None


def _close(x, ref, q: Question) -> bool:
    x, ref = np.asarray(x, dtype=float), np.asarray(ref, dtype=float)
    return bool(x.shape == ref.shape and np.all(np.abs(x - ref) <= q.atol + q.rtol * np.abs(ref)))


def _norm_choice(value, choices):
    """The option a choice answer names, or None."""
    if isinstance(value, str):
        def key(text):  # case, spaces, "-" and "_" do not matter
            return re.sub(r"[^a-z0-9.]", "", text.lower())

        return next((c for c in choices if key(c) == key(value)), None)
    x, _ = _as_number(value)
    if x is not None:
        for c in choices:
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


def _auto_hints(q: Question, expected: float):
    """Mistakes recognised for every number question of a given unit."""
    out = []
    if q.unit == "rad":
        out.append((expected * 180.0 / math.pi,
                    "That looks like degrees; the course works in radians (multiply "
                    "degrees by π/180)."))
    if q.unit == "rad/s":
        out.append((expected / (2.0 * math.pi),
                    "That looks like Hz (cycles per second); angular frequency in rad/s "
                    "is 2π times the frequency in Hz."))
    out.append((-expected, "The sign is flipped; check the sign conventions "
                           "(docs/conventions.md)."))
    return out


def _timeout_text(limit) -> str:
    return f"TimeoutError: did not return within {limit:g} s (an endless loop?)"


class CallTimeout(TimeoutError):
    """The code under :func:`time_limit` ran out of time."""


class _TimeUp(BaseException):
    """Raised inside a student's function when its time is up.

    A BaseException, so that an ``except Exception`` in the student's own code
    does not swallow it.
    """


@contextlib.contextmanager
def time_limit(seconds: float | None):
    """Interrupt the code in the ``with`` block after `seconds` (wall clock).

    Uses ``SIGALRM`` (``signal.setitimer``), so it works in the main thread of
    a POSIX process -- which is where a Jupyter kernel runs cell code.
    Elsewhere (another thread, Windows) the block runs without a limit. The
    previous ``SIGALRM`` handler and any timer already running are restored
    afterwards (an outer timer keeps its remaining time).

    Parameters
    ----------
    seconds : float or None
        The limit, s; None or 0: no limit.

    Yields
    ------
    bool
        Whether the limit is in force.

    Raises
    ------
    CallTimeout
        (a TimeoutError) when the block is still running after `seconds`.
    """
    usable = (seconds and hasattr(signal, "setitimer")
              and threading.current_thread() is threading.main_thread())
    if not usable:
        yield False
        return
    armed = [True]

    def on_alarm(signum, frame):
        if armed[0]:
            raise _TimeUp

    try:
        previous = signal.signal(signal.SIGALRM, on_alarm)
    except (ValueError, OSError):  # signals unavailable here
        yield False
        return
    outer, _ = signal.setitimer(signal.ITIMER_REAL, float(seconds))
    start = time.monotonic()
    try:
        yield True
    except _TimeUp:
        raise CallTimeout(_timeout_text(seconds).split(": ", 1)[1]) from None
    finally:
        armed[0] = False
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer > 0:  # give an outer timer back what it has left
            signal.setitimer(signal.ITIMER_REAL, max(outer - (time.monotonic() - start), 1e-3))


def call_outputs(q: Question, params: dict, func, limit: float | None = CALL_LIMIT) -> list:
    """Call a student's function on the question's inputs; never raises, never hangs.

    Each call runs under :func:`time_limit` with its output to stdout thrown
    away (a ``print`` in the function would show the check's inputs). After
    a call that runs out of time the remaining inputs are not tried.

    Parameters
    ----------
    q : Question
        A function question.
    params : dict
        The sheet's parameters.
    func : callable
        The student's function.
    limit : float or None, default :data:`CALL_LIMIT`
        Seconds per call; None: no limit.

    Returns
    -------
    list
        One entry per input: the returned value, or :class:`Raised`.
    """
    out = []
    inputs = q.call_inputs(params)
    for args in inputs:
        try:
            with contextlib.redirect_stdout(io.StringIO()), time_limit(limit):
                out.append(func(*[list(a) if isinstance(a, (list, tuple)) else a for a in args]))
        except CallTimeout as exc:
            out.append(Raised(f"TimeoutError: {exc}"))
            out += [out[-1]] * (len(inputs) - len(out))
            break
        except Exception as exc:  # the student's code: report, never propagate
            out.append(Raised(f"{type(exc).__name__}: {str(exc)[:80]}"))
    return out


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


def _evaluate_function(q, params, value, outputs):
    if value is MISSING:
        return UNANSWERED, f"define the function {q.signature}"
    if not callable(value) and outputs is None:
        if value is None or value is Ellipsis:
            return UNANSWERED, f"define the function {q.signature}"
        return WRONG, f"{q.id} should be a function {q.signature}, got {describe(value)}"
    if outputs is None:
        outputs = call_outputs(q, params, value)
    inputs = q.call_inputs(params)
    if all(o is None or o is Ellipsis for o in outputs):
        return UNANSWERED, "the function returns nothing yet; write its body"
    ref = q.expected(params)
    vector = len(np.atleast_1d(ref(*inputs[0]))) > 1 if inputs else False
    for args, out in zip(inputs, outputs):
        want = ref(*args)
        got, problem = (_as_vector(out, len(want)) if vector else _as_number(out))
        call = f"{q.id}({_args_text(args)})"
        if isinstance(out, Raised):
            return WRONG, f"{call} raised {out.text}"
        if problem:
            return WRONG, f"{call}: {problem}"
        if _close(got, want, q):
            continue
        for h in q.hints:
            try:
                if _close(got, h.wrong(params)(*args), q):
                    return WRONG, f"{call} returned {describe(out)}: {_fmt_hint(h.message, params)}"
            except Exception:
                continue
        return WRONG, f"{call} returned {describe(out)}{_unit(q)}, which is not right"
    return CORRECT, ""


def evaluate(q: Question, params: dict, value, outputs=None) -> Verdict:
    """Check one answer; never raises for a bad answer.

    Parameters
    ----------
    q : Question
    params : dict
        The sheet's parameters for the student's variant.
    value : object
        The student's answer: any Python object, :data:`MISSING` when the
        name is not defined. For a function question, the function itself
        (it is called on the question's inputs) ...
    outputs : list, optional
        ... or, from the grader, what the function returned on each input
        (values or :class:`Raised`), computed inside the student's kernel.

    Returns
    -------
    Verdict
    """
    shown = describe(value)
    try:
        if q.kind == "function":
            state, msg = _evaluate_function(q, params, value, outputs)
            if outputs is not None and value is not MISSING:
                shown = _shown_outputs(outputs)
        elif value is MISSING or value is None or value is Ellipsis:
            what = "a number" if q.kind == "number" else "one of the options"
            state = UNANSWERED
            msg = (f"{q.id} is not defined; " if value is MISSING else "") + \
                f"replace the ... with {what}"
        elif q.kind == "choice":
            choice = _norm_choice(value, q.choices)
            expected = q.expected(params)
            if choice is None:
                state, msg = WRONG, (f"{shown} is not one of the options: "
                                     + ", ".join(repr(c) for c in q.choices))
            elif choice == expected:
                state, msg = CORRECT, ""
            else:
                state = WRONG
                msg = next((_fmt_hint(h.message, params) for h in q.hints
                            if h.wrong(params) == choice), f"{choice!r} is not the answer")
        else:
            x, problem = _as_number(value)
            if problem:
                state, msg = WRONG, problem
            else:
                expected = float(q.expected(params))
                shown = f"{_num(x)}{_unit(q)}"
                if _close(x, expected, q):
                    state, msg = CORRECT, ""
                else:
                    state, msg = WRONG, f"{_num(x)}{_unit(q)} is not right"
                    candidates = [(h.wrong(params), _fmt_hint(h.message, params)) for h in q.hints]
                    for wrong, text in candidates + _auto_hints(q, expected):
                        if not _close(wrong, expected, q) and _close(x, wrong, q):
                            msg = f"{_num(x)}{_unit(q)}: {text}"
                            break
                    else:
                        if q.rtol > 0 and abs(x - expected) <= q.atol + NEAR * abs(expected):
                            msg = (f"{_num(x)}{_unit(q)}: close — give more digits; this answer "
                                   f"is checked {q.precision}")
    except Exception as exc:  # a bug or a hostile value: still one line
        state, msg = WRONG, f"could not check this answer ({type(exc).__name__}: {exc})"
    if state == UNANSWERED and value is not MISSING:
        shown = "not answered"
    points = q.points if state == CORRECT else 0
    return Verdict(state, points, q.points, msg, shown)


class Checker:
    """The in-notebook check of one sheet variant.

    Parameters
    ----------
    sheet_id : str
        A sheet of :data:`flexjoint.questions.SHEETS`.
    seed : int, default 0
        The variant seed written by ``build-exercises`` (0: the lesson's numbers).
    call_limit : float or None, default :data:`CALL_LIMIT`
        Seconds each call of a student's function may take (None: no limit).

    Examples
    --------
    >>> check = Checker("02_twist_under_load")
    >>> hold_twist = 0.0625
    >>> check("hold_twist", hold_twist)
    ✓ hold_twist: correct (0.0625 rad)
    """

    def __init__(self, sheet_id: str, seed: int = 0, call_limit: float | None = CALL_LIMIT):
        self.sheet = _sheet(sheet_id)
        self.seed = seed
        self.params = self.sheet.params(seed)
        self.call_limit = call_limit
        self._slow = weakref.WeakSet()  # functions that ran out of time: not called again

    def __repr__(self):
        return f"Checker({self.sheet.id!r}, seed={self.seed})"

    def _outputs(self, q: Question, func):
        """What `func` returns on `q`'s inputs; a function that once ran out of time is not
        called again (so ``summary()`` does not wait for it a second time)."""
        try:
            slow = func in self._slow
        except TypeError:  # not weak-referenceable, so never recorded
            slow = False
        if slow:
            return [Raised(_timeout_text(self.call_limit))] * len(q.call_inputs(self.params))
        out = call_outputs(q, self.params, func, self.call_limit)
        if any(isinstance(o, Raised) and o.text.startswith("TimeoutError") for o in out):
            try:
                self._slow.add(func)
            except TypeError:
                pass
        return out

    def verdict(self, qid: str, *value, namespace=None) -> Verdict:
        """The :class:`Verdict` for question `qid` (value given, or read by name).

        A function answer is called on the question's inputs, each call limited
        to ``call_limit`` seconds (see :func:`time_limit`).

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
        if q.kind == "function" and callable(v):
            verdict = evaluate(q, self.params, v, self._outputs(q, v))
            return dataclasses.replace(verdict, shown=describe(v))
        return evaluate(q, self.params, v)

    def __call__(self, qid: str, *value) -> None:
        """Print one line: correct, not yet (with a hint) or not answered yet.

        Parameters
        ----------
        qid : str
            The question id, which is also the answer's variable name.
        *value : object, optional
            The answer; by default the notebook variable named `qid` is read.
        """
        try:
            ns = inspect.currentframe().f_back.f_globals
            print(self.verdict(qid, *value, namespace=ns).line(qid))
        except KeyError as exc:
            print(f"? {qid}: {exc.args[0]}")

    def summary(self) -> None:
        """Print every question's line and the points so far."""
        ns = inspect.currentframe().f_back.f_globals
        total = 0
        for q in self.sheet.questions:
            v = self.verdict(q.id, namespace=ns)
            total += v.points
            print(f"{v.points}/{q.points}  " + v.line(q.id))
        print(f"Score so far: {total}/{self.sheet.max_score}")
