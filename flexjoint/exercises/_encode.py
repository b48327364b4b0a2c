"""How an answer leaves the student's kernel: a bounded, JSON-safe description of any value.

This module is self-contained on purpose (standard library only, no flexjoint
imports): the batch grader sends its *source text* into the student's kernel
and runs it there, after the student's cells, so nothing the notebook
imported or patched in ``flexjoint`` (or ``json``) changes how an answer is
read. The in-notebook check (:mod:`flexjoint.checks`) imports the same
:func:`encode`, so both see an answer exactly alike.

An encoded value is a dict with a type tag ``"t"``:

========== ==================================================================
``num``    a real number: ``v`` is a float, or ``"nan"``/``"inf"``/``"-inf"``
``complex``  ``re`` and ``im``, each like ``num``'s ``v``
``bool``   ``v``
``str``    ``v`` (at most :data:`MAX_TEXT` characters) and its length ``n``
``list``   ``v``: the items, encoded (lists, tuples, arrays)
``none``, ``ellipsis``
``function``  ``name``
``figure``  ``png``: the PNG of a figure, base64 (only from :func:`encode_manual`)
``other``  ``type`` and ``repr`` (cut short), for anything else or too large
========== ==================================================================

Numbers are recognised by what they are, not by their class: ``int``,
``float``, :class:`fractions.Fraction`, :class:`decimal.Decimal`, numpy scalars
of any precision (``np.longdouble`` too) and ``complex``. Arrays and nested
sequences become lists, at most :data:`MAX_ITEMS` items in all.
"""

import math

#: Longest text kept of a string answer.
MAX_TEXT = 200
#: Most items (numbers and lists, at any depth) described of one answer.
MAX_ITEMS = 1000
#: Deepest nesting of lists kept.
MAX_DEPTH = 32
#: Longest text kept of an answer a person marks (:func:`encode_manual`).
MANUAL_TEXT = 5000
#: Most characters (base64) of a figure's PNG kept, unless the grader asks for fewer.
FIGURE_TEXT = 256 * 1024
#: Longest side of a figure's PNG, pixels.
FIGURE_PIXELS = 1000
#: The first bytes of every PNG file.
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _float(x):
    """A finite float, or the words JSON can carry for the others."""
    x = float(x)
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def _other(v):
    try:
        text = repr(v)[:100]
    except Exception:
        text = "?"
    return {"t": "other", "type": type(v).__name__[:60], "repr": text}


def _scalar(v):
    """The encoding of a number-like scalar, or None if `v` is not one."""
    if isinstance(v, bool) or type(v).__name__ in ("bool_", "bool"):
        return {"t": "bool", "v": bool(v)}
    if isinstance(v, (int, float)):
        return {"t": "num", "v": _float(v)}
    if isinstance(v, complex) or type(v).__name__.startswith("complex"):
        return {"t": "complex", "re": _float(v.real), "im": _float(v.imag)}
    name = type(v).__name__
    if name in ("Fraction", "Decimal") or (hasattr(v, "dtype") and getattr(v, "shape", None) == ()):
        kind = getattr(getattr(v, "dtype", None), "kind", "f")
        if kind == "c":
            return {"t": "complex", "re": _float(v.real), "im": _float(v.imag)}
        if kind == "b":
            return {"t": "bool", "v": bool(v)}
        if kind in "fiu":
            return {"t": "num", "v": _float(v)}
    if hasattr(type(v), "__float__") and not hasattr(v, "__len__") and not callable(v):
        return {"t": "num", "v": _float(v)}  # another library's real number (sympy, mpmath...)
    return None


def encode(v, _budget=None, _depth=0):
    """A JSON-safe, bounded description of `v` (see the module docstring).

    Parameters
    ----------
    v : object
        Any value a notebook may hold.

    Returns
    -------
    dict
        Never raises: a value that misbehaves is described as ``other``.
    """
    budget = [MAX_ITEMS] if _budget is None else _budget
    budget[0] -= 1  # every node counts, so no nesting can make the description large
    try:
        if v is None:
            return {"t": "none"}
        if v is Ellipsis:
            return {"t": "ellipsis"}
        if isinstance(v, str):
            return {"t": "str", "v": v[:MAX_TEXT], "n": len(v)}
        number = _scalar(v)
        if number is not None:
            return number
        if callable(v) and not hasattr(v, "__len__"):
            return {"t": "function", "name": str(getattr(v, "__name__", "?"))[:60]}
        if hasattr(v, "tolist") and hasattr(v, "shape") and hasattr(v, "size"):
            if int(v.size) > budget[0]:
                shape = tuple(int(n) for n in v.shape)
                return {"t": "other", "type": "array", "repr": f"an array of shape {shape}"}
            v = v.tolist()
            if not isinstance(v, list):  # a 0-d array: its one item
                return encode(v, budget, _depth)
        if isinstance(v, (list, tuple)):
            if _depth >= MAX_DEPTH or len(v) > budget[0]:
                return {"t": "other", "type": type(v).__name__,
                        "repr": f"a {type(v).__name__} of {len(v)} items (too large to check)"}
            return {"t": "list", "v": [encode(x, budget, _depth + 1) for x in v]}
    except Exception:
        pass
    return _other(v)


def encode_manual(v, form, limit=None):
    """The answer to a question a person marks: its text, or its figure as a PNG.

    Parameters
    ----------
    v : object
        The value the notebook holds under the question's name.
    form : {"text", "figure"}
        What the question asks for.
    limit : int, optional
        Most characters kept: of the text (default :data:`MANUAL_TEXT`), or of the
        figure's base64 PNG (default :data:`FIGURE_TEXT`).

    Returns
    -------
    dict
        ``str`` (``v`` cut to `limit`, ``n`` the full length) for a text;
        ``figure`` (``png``) for anything with a ``savefig`` method (a matplotlib
        figure, ``plt``) or a ``figure`` that has one (axes), drawn at most
        :data:`FIGURE_PIXELS` pixels wide and high; ``other`` when the figure cannot
        be drawn or is too large; otherwise as :func:`encode`. Never raises.
    """
    try:
        if form == "text" and isinstance(v, str):
            keep = MANUAL_TEXT if limit is None else limit
            return {"t": "str", "v": str.__getitem__(v, slice(0, keep)), "n": str.__len__(v)}
        if form == "figure" and v is not None and v is not Ellipsis:
            fig = v if callable(getattr(v, "savefig", None)) else getattr(v, "figure", None)
            if callable(getattr(fig, "savefig", None)):
                return _figure(fig, FIGURE_TEXT if limit is None else limit)
    except Exception:
        return {"t": "other", "type": "figure", "repr": "the figure could not be drawn"}
    return encode(v)


def _figure(fig, limit):
    """A figure drawn as a PNG, base64 (or why it is not kept)."""
    import base64
    import io

    dpi = 100.0
    try:
        width, height = (float(x) for x in fig.get_size_inches())
        dpi = min(dpi, FIGURE_PIXELS / max(width, height))
    except Exception:  # no size to read (plt itself): its default size at 100 dpi
        pass
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    data = buf.getvalue()
    if not isinstance(data, bytes) or data[:8] != PNG_SIGNATURE:
        return {"t": "other", "type": "figure", "repr": "the figure did not draw as a PNG"}
    text = base64.b64encode(data).decode("ascii")
    if len(text) > limit:
        return {"t": "other", "type": "figure",
                "repr": "a PNG of %d KB, more than the grader keeps (%d KB)"
                        % (len(data) >> 10, (limit * 3 // 4) >> 10)}
    return {"t": "figure", "png": text}


def _text(s):
    out = ['"']
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or 0xD800 <= ord(ch) <= 0xDFFF:
            out.append("\\u%04x" % ord(ch))
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def dumps(x):
    """JSON text of an encoded value (dicts, lists, str, float, int, bool, None).

    Written here rather than taken from :mod:`json` so that a notebook that
    patched ``json.dumps`` cannot change what the grader receives.

    Parameters
    ----------
    x : object
        Made of dicts with string keys, lists, strings, finite numbers,
        booleans and None.

    Returns
    -------
    str
    """
    if x is None:
        return "null"
    if x is True:
        return "true"
    if x is False:
        return "false"
    if type(x) is int:
        return str(x)
    if type(x) is float:
        return repr(x) if math.isfinite(x) else "null"
    if type(x) is str:
        return _text(x)
    if type(x) is dict:
        return "{" + ",".join(_text(str(k)) + ":" + dumps(v) for k, v in x.items()) + "}"
    if type(x) in (list, tuple):
        return "[" + ",".join(dumps(v) for v in x) + "]"
    return _text("?")
