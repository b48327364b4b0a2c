"""Calling a student's function: never raising, never hanging, never printing.

:func:`call_outputs` calls a function on each of a question's inputs, each
call under :func:`time_limit` (``SIGALRM`` in a kernel's main thread) with its
printing swallowed; the in-notebook check uses it, and the grader's own call
cell does the same inside the grading kernel.
"""

from __future__ import annotations

import contextlib
import io
import signal
import threading
import time

from .answers import Raised, plain

__all__ = ["CALL_LIMIT", "CallTimeout", "time_limit", "call_outputs", "timeout_text"]

#: Seconds one call of a student's function may take in a check (see :func:`time_limit`).
CALL_LIMIT = 2.0


def timeout_text(limit) -> str:
    """What a call that ran out of time reads as: ``TimeoutError: did not return within ...``.

    Parameters
    ----------
    limit : float
        The limit it ran out of, s.

    Returns
    -------
    str
    """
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
        raise CallTimeout(timeout_text(seconds).split(": ", 1)[1]) from None
    finally:
        armed[0] = False
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer > 0:  # give an outer timer back what it has left
            signal.setitimer(signal.ITIMER_REAL, max(outer - (time.monotonic() - start), 1e-3))


def call_outputs(inputs, func, limit: float | None = CALL_LIMIT) -> list:
    """Call a student's function on each input; never raises, never hangs.

    Each call runs under :func:`time_limit` with its output to stdout thrown
    away (a ``print`` in the function would show the check's inputs), on
    fresh copies of list arguments. After a call that runs out of time the
    remaining inputs are not tried.

    Parameters
    ----------
    inputs : sequence of tuple
        Argument tuples (a :class:`flexjoint.exercises.checks.Key`'s ``inputs``).
    func : callable
        The student's function.
    limit : float or None, default :data:`CALL_LIMIT`
        Seconds per call; None: no limit.

    Returns
    -------
    list
        One entry per input: the returned value made plain
        (:func:`flexjoint.exercises.answers.plain`), or :class:`Raised`.
    """
    out = []
    for args in inputs:
        try:
            with contextlib.redirect_stdout(io.StringIO()), time_limit(limit):
                value = func(*[list(a) if isinstance(a, (list, tuple)) else a for a in args])
            out.append(plain(value))
        except CallTimeout as exc:
            out.append(Raised(f"TimeoutError: {exc}"))
            out += [out[-1]] * (len(inputs) - len(out))
            break
        except Exception as exc:  # the student's code: report, never propagate
            out.append(Raised(f"{type(exc).__name__}: {str(exc)[:80]}"))
    return out
