"""What a student's answer *is*: one reading for the in-notebook check and the batch grader.

An answer travels as :func:`flexjoint.exercises._encode.encode` describes it: in a
notebook the check encodes the value itself; the grader encodes it inside the
student's kernel and sends the JSON text out. :func:`decode` turns that
description back into a plain value -- a float, a complex, a bool, a string,
a (nested) list, None, Ellipsis, :data:`MISSING`, a :class:`Function`
stand-in or an :class:`Opaque` -- and :func:`plain` is the round trip for a
live object. Everything downstream (:func:`as_number`, :func:`as_vector`,
:func:`describe`) sees only plain values, so the two paths cannot disagree
about whether ``Fraction(1, 16)``, ``Decimal("0.0625")``, ``0.0625 + 0j``,
``np.longdouble(0.0625)`` or ``[[[0.0625]]]`` is the number 0.0625.

:func:`decode` also validates: anything but the documented shapes (wrong
types, unknown tags, too deep, too many items) becomes an :class:`Opaque`
value, never an exception.
"""

from __future__ import annotations

import base64
import binascii
import math
import re
from dataclasses import dataclass

from . import _encode

__all__ = ["MISSING", "Raised", "Opaque", "Function", "Text", "Figure", "decode", "decode_manual",
           "plain", "as_number", "as_vector", "describe", "number_text"]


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
    """A value that is not a number, text, list or function (or could not be read).

    Parameters
    ----------
    type : str
        The name of the value's type.
    repr : str
        Its ``repr``, cut short.
    """

    type: str
    repr: str


class Function:
    """Stands for a function that lives in the student's kernel (the grader never calls it).

    Parameters
    ----------
    name : str
        The function's ``__name__``.
    """

    def __init__(self, name: str):
        self.__name__ = name

    def __call__(self, *args):
        """Refuse: the function can only be called in the student's kernel.

        Parameters
        ----------
        *args : object
            Ignored.

        Raises
        ------
        RuntimeError
            Always.
        """
        raise RuntimeError("the student's function is evaluated in its own kernel")

    def __repr__(self):
        return f"Function({self.__name__!r})"


class Text(str):
    """A text answer as the grader keeps it (at most ``MANUAL_TEXT`` characters, see
    :mod:`flexjoint.exercises._encode`).

    Parameters
    ----------
    text : str
        The text kept.
    length : int, optional
        How long the student's text was (``len(text)`` by default).
    """

    def __new__(cls, text: str, length: int | None = None):
        self = super().__new__(cls, text)
        self.length = max(len(self), length if type(length) is int else 0)
        return self


@dataclass(frozen=True)
class Figure:
    """A figure the student made, as the grader keeps it.

    Parameters
    ----------
    png : str
        The PNG file, base64 (checked: only base64 characters, a PNG signature).
    """

    png: str


_BASE64 = re.compile(r"(?:[A-Za-z0-9+/]{4})*(?:[A-Za-z0-9+/]{2}==|[A-Za-z0-9+/]{3}=)?")

_WORDS = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}


def _real(x):
    if type(x) in (int, float):
        return float(x)
    if isinstance(x, str) and x in _WORDS:
        return _WORDS[x]
    raise ValueError("not a number")


def decode(e):
    """The plain value an encoded answer describes.

    Parameters
    ----------
    e : object
        Parsed JSON of :func:`flexjoint.exercises._encode.encode`'s output, as it came
        from a kernel: it is not trusted.

    Returns
    -------
    object
        float, complex, bool, str, list, None, Ellipsis, :data:`MISSING`,
        :class:`Function` or :class:`Opaque`. Never raises.
    """
    return _decode(e, 0, [_encode.MAX_ITEMS + 1])


def _decode(e, depth: int, budget: list):
    budget[0] -= 1
    try:
        if budget[0] < 0 or depth > _encode.MAX_DEPTH or not isinstance(e, dict):
            raise ValueError("malformed")
        t = e.get("t")
        if t == "num":
            return _real(e["v"])
        if t == "complex":
            return complex(_real(e["re"]), _real(e["im"]))
        if t == "bool" and type(e.get("v")) is bool:
            return e["v"]
        if t == "str" and isinstance(e.get("v"), str):
            return e["v"][:_encode.MAX_TEXT]
        if t == "none":
            return None
        if t == "ellipsis":
            return Ellipsis
        if t == "missing":
            return MISSING
        if t == "list" and isinstance(e.get("v"), list):
            return [_decode(x, depth + 1, budget) for x in e["v"]]
        if t == "function":
            return Function(str(e.get("name", "?"))[:60])
        if t == "other":
            return Opaque(str(e.get("type", "?"))[:60], str(e.get("repr", ""))[:100])
    except (KeyError, TypeError, ValueError):
        pass
    return Opaque("invalid", "an answer the grader could not read")


def decode_manual(e, form: str):
    """The plain value of an answer a person marks, as it came from a kernel.

    Parameters
    ----------
    e : object
        Parsed JSON of :func:`flexjoint.exercises._encode.encode_manual`'s output (not trusted).
    form : {"text", "figure"}
        What the question asks for.

    Returns
    -------
    object
        A :class:`Text` (at most ``MANUAL_TEXT`` characters) for a text, a
        :class:`Figure` for a readable PNG, an :class:`Opaque` ``figure`` for a figure
        that was not kept (its ``repr`` says why), else as :func:`decode`. Never raises.
    """
    if not isinstance(e, dict):
        return decode(e)
    if form == "text" and e.get("t") == "str" and isinstance(e.get("v"), str):
        return Text(e["v"][:_encode.MANUAL_TEXT], e.get("n"))
    if form == "figure" and e.get("t") == "figure":
        png = e.get("png")
        try:
            if (isinstance(png, str) and len(png) <= _encode.FIGURE_TEXT and _BASE64.fullmatch(png)
                    and base64.b64decode(png[:16])[:8] == _encode.PNG_SIGNATURE):
                return Figure(png)
        except (binascii.Error, ValueError):
            pass
        return Opaque("figure", "a figure the grader could not read")
    if form == "figure" and e.get("t") == "other" and e.get("type") == "figure":
        return Opaque("figure", str(e.get("repr", ""))[:100])
    return decode(e)


def plain(value):
    """The plain value the grader would see for `value` (the round trip through the encoding).

    Parameters
    ----------
    value : object
        A live answer in the notebook, or a value that is plain already.

    Returns
    -------
    object
        As :func:`decode`; :data:`MISSING`, :class:`Raised`, :class:`Opaque`
        and :class:`Function` pass through unchanged.
    """
    if value is MISSING or isinstance(value, (Raised, Opaque, Function, Text, Figure)):
        return value
    return decode(_encode.encode(value))


def number_text(x: float) -> str:
    """A number for messages: 6 significant digits, never ``-0``.

    Parameters
    ----------
    x : float

    Returns
    -------
    str
    """
    if isinstance(x, float) and not math.isfinite(x):
        return repr(x)
    s = f"{x:.6g}"
    return "0" if s in ("-0", "0") else s


def _leaves(value) -> list:
    out, todo = [], [value]
    while todo:
        v = todo.pop()
        if isinstance(v, list):
            todo.extend(reversed(v))
        else:
            out.append(v)
    return out


def _a(word: str) -> str:
    return ("an " if word[:1].lower() in "aeiou" else "a ") + word


def describe(value) -> str:
    """A short, safe description of a plain answer (for messages and feedback).

    Parameters
    ----------
    value : object
        A plain value (see :func:`plain`), :class:`Raised` or a live object
        (it is made plain first).

    Returns
    -------
    str
        A short text (strings and reprs cut to 60 characters); never raises.
    """
    value = plain(value)
    if value is MISSING:
        return "not defined"
    if value is Ellipsis:
        return "not answered"
    if value is None:
        return "None"
    if isinstance(value, Raised):
        return f"raised {value.text}"
    if isinstance(value, Opaque):
        return f"{_a(value.type)}: {value.repr[:60]}" if value.type != "array" else value.repr
    if isinstance(value, Function):
        return f"a function {value.__name__}"
    if isinstance(value, Figure):
        return "a figure"
    if isinstance(value, str):
        return repr(value[:60])
    if isinstance(value, bool):
        return repr(value)
    if isinstance(value, float):
        return number_text(value)
    if isinstance(value, complex):
        return f"the complex number {number_text(value.real)}{'+' if value.imag >= 0 else '-'}" \
               f"{number_text(abs(value.imag))}j"
    if isinstance(value, list):
        leaves = _leaves(value)
        if all(isinstance(x, (float, complex)) and not isinstance(x, bool) for x in leaves) \
                and len(leaves) <= 6:
            return "[" + ", ".join(describe(x) for x in leaves) + "]"
        return f"a list of {len(leaves)} items"
    return _a(type(value).__name__)


def as_number(value):
    """The real number a plain answer stands for, or why it is not one.

    Real numbers of any kind, complex numbers with zero imaginary part and
    one-item lists of any nesting count as that number.

    Parameters
    ----------
    value : object
        A plain value (see :func:`plain`).

    Returns
    -------
    (float or None, str or None)
        ``(x, None)`` for a finite number, else ``(None, reason)``.
    """
    if isinstance(value, list):
        leaves = _leaves(value)
        if len(leaves) != 1:
            return None, f"expected one number, got {describe(value)}"
        value = leaves[0]
    if isinstance(value, bool):
        return None, f"expected a number, got the boolean {value!r}"
    if isinstance(value, str):
        return None, f"expected a number, got the text {value[:40]!r} (drop the quotes)"
    if isinstance(value, complex):
        if value.imag != 0:
            return None, f"expected a real number, got {describe(value)}"
        value = value.real
    if not isinstance(value, float):
        return None, f"expected a number, got {describe(value)}"
    if not math.isfinite(value):
        return None, f"your value is {value!r}; expected a finite number"
    return value, None


def as_vector(value, n: int | None):
    """`n` real numbers from a plain answer (a list of any nesting), or why not.

    Parameters
    ----------
    value : object
        A plain value (see :func:`plain`).
    n : int or None
        How many numbers are expected (None: any number of them).

    Returns
    -------
    (list of float or None, str or None)
    """
    if not isinstance(value, list):
        return None, f"expected {n or 'several'} numbers, got {describe(value)}"
    leaves = _leaves(value)
    if n is not None and len(leaves) != n:
        return None, f"expected {n} numbers, got {len(leaves)}"
    out = []
    for leaf in leaves:
        x, problem = as_number(leaf)
        if problem:
            return None, ("the result contains a non-finite number" if "finite" in problem
                          else problem)
        out.append(x)
    return out, None
