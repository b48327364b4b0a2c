"""Input validation shared by every public function.

Every check raises :class:`ValueError` (or :class:`TypeError` for a value
that is not a number at all) whose message names the parameter, its unit
and the offending value, so that a student reads *what* is wrong, not a
traceback from deep inside numpy.
"""

from __future__ import annotations

import math
from numbers import Real

import numpy as np

__all__ = ["real", "positive", "nonnegative", "times", "values", "UsageError"]


class UsageError(Exception):
    """Bad command-line input; the message is printed as one line (exit status 2).

    Raised by the subcommands' ``run(args)`` functions and printed by
    :func:`flexjoint.cli.main` (also importable as ``flexjoint.cli.UsageError``).
    """


def _fmt(value) -> str:
    return repr(value)


def _label(name: str, unit: str) -> str:
    return f"{name} ({unit})" if unit else name


def real(value, name: str, unit: str = "") -> float:
    """Return `value` as a finite float or raise a message naming `name`.

    Parameters
    ----------
    value : object
        A real number: a Python or numpy number, or a 0-d array.
    name : str
        The parameter's name, as the message shows it (e.g. ``"k"``).
    unit : str, default ""
        Its unit, shown in parentheses after the name (``""``: none).

    Returns
    -------
    float

    Raises
    ------
    TypeError
        `value` is not a real number (a bool, ``None``, a string, ...).
    ValueError
        `value` is NaN or infinite.
    """
    if type(value) is float and -math.inf < value < math.inf:  # the usual case, fast
        return value
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        if isinstance(value, np.ndarray) and value.shape == ():
            return real(value.item(), name, unit)
        raise TypeError(
            f"{_label(name, unit)} must be a real number, got {_fmt(value)} "
            f"of type {type(value).__name__}"
        )
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{_label(name, unit)} must be finite, got {_fmt(value)}")
    return v


def positive(value, name: str, unit: str = "") -> float:
    """Return `value` as a finite float > 0 or raise a message naming `name`.

    Parameters
    ----------
    value : object
        A real number, as for :func:`real`.
    name : str
        The parameter's name, as the message shows it (e.g. ``"k"``).
    unit : str, default ""
        Its unit, shown in parentheses after the name (``""``: none).

    Returns
    -------
    float

    Raises
    ------
    TypeError
        `value` is not a real number (a bool, ``None``, a string, ...).
    ValueError
        `value` is not finite, or not greater than 0.
    """
    v = real(value, name, unit)
    if v <= 0.0:
        raise ValueError(f"{_label(name, unit)} must be greater than 0, got {_fmt(value)}")
    return v


def nonnegative(value, name: str, unit: str = "") -> float:
    """Return `value` as a finite float >= 0 or raise a message naming `name`.

    Parameters
    ----------
    value : object
        A real number, as for :func:`real`.
    name : str
        The parameter's name, as the message shows it (e.g. ``"k"``).
    unit : str, default ""
        Its unit, shown in parentheses after the name (``""``: none).

    Returns
    -------
    float

    Raises
    ------
    TypeError
        `value` is not a real number (a bool, ``None``, a string, ...).
    ValueError
        `value` is not finite, or negative.
    """
    v = real(value, name, unit)
    if v < 0.0:
        raise ValueError(f"{_label(name, unit)} must be 0 or greater, got {_fmt(value)}")
    return v


def values(x, name: str, unit: str = "") -> np.ndarray:
    """Return `x` (a number or an array of numbers) as a finite float array.

    The shape is kept (a scalar gives a 0-d array). Booleans, ``None``,
    strings and other objects are refused rather than coerced, and so are
    NaN and infinities; the message names `name` and its `unit`.

    Parameters
    ----------
    x : object
        A number or an array-like of real numbers.
    name : str
        The parameter's name, as the message shows it (e.g. ``"k"``).
    unit : str, default ""
        Its unit, shown in parentheses after the name (``""``: none).

    Returns
    -------
    ndarray
        Same shape as `x`, float.

    Raises
    ------
    TypeError
        `x` holds something that is not a real number.
    ValueError
        `x` holds NaN or an infinity.
    """
    return _values_range(x, name, unit)[0]


def _values_range(x, name, unit):
    """:func:`values` plus the array's minimum and maximum (0.0 when empty)."""
    try:
        raw = np.asarray(x)
        if raw.dtype.kind not in "iuf":  # bool, None, str, object, complex, dates
            raise TypeError
        arr = raw.astype(float, copy=False)
    except (TypeError, ValueError):
        raise TypeError(
            f"{_label(name, unit)} must be a number or an array of numbers, got {x!r}"
        ) from None
    lo, hi = (float(arr.min()), float(arr.max())) if arr.size else (0.0, 0.0)
    if not (-math.inf < lo and hi < math.inf):  # NaN fails both
        raise ValueError(
            f"{_label(name, unit)} must be finite, got {arr[~np.isfinite(arr)].flat[0]!r}")
    return arr, lo, hi


def times(t, name: str = "t", unit: str = "s") -> np.ndarray:
    """Return `t` as a float array of finite, non-negative times.

    Accepts a scalar or any array-like of real numbers; the shape is kept (a
    scalar gives a 0-d array). ``None``, booleans, strings and other objects
    are refused rather than turned into numbers.

    Parameters
    ----------
    t : object
        Times, a number or an array-like of real numbers.
    name : str, default "t"
        The parameter's name, as the message shows it (e.g. ``"k"``).
    unit : str, default "s"
        Its unit, shown in parentheses after the name (``""``: none).

    Returns
    -------
    ndarray
        Same shape as `t`, float.

    Raises
    ------
    TypeError
        `t` holds something that is not a real number.
    ValueError
        `t` holds NaN, an infinity or a negative time.
    """
    return times_range(t, name, unit)[0]


def times_range(t, name: str = "t", unit: str = "s"):
    """:func:`times` plus the latest time (0.0 for an empty array).

    Parameters
    ----------
    t : object
        Times, as for :func:`times`.
    name : str, default "t"
        The parameter's name, as the message shows it (e.g. ``"k"``).
    unit : str, default "s"
        Its unit, shown in parentheses after the name (``""``: none).

    Returns
    -------
    t : ndarray
        Same shape as `t`, float.
    latest : float
        The largest time (0.0 when `t` is empty).

    Raises
    ------
    TypeError, ValueError
        As :func:`times`.
    """
    arr, lo, hi = _values_range(t, name, unit)
    if lo < 0.0:
        raise ValueError(
            f"{_label(name, unit)} must be 0 or greater (the experiment starts at "
            f"t = 0), got minimum {lo!r}"
        )
    return arr, hi
