"""Text a student controls, made safe for each place the grader writes it.

A submission's file name, the student id in its metadata, a value's
``repr``, an exception message, a line of its source: the grader copies
such text into feedback Markdown (which is also turned into HTML), onto the
instructor's terminal and into CSV files a spreadsheet opens. None of it is
trusted as text:

* :func:`markdown_text` -- for feedback: no raw HTML (``<``, ``>``, ``&``
  become entities), no inline Markdown (emphasis, code, links, images,
  strikethrough, table cells are backslash-escaped), nothing that starts a
  Markdown block (it is escaped where the text begins, and the text never
  holds a line break), no control or invisible format characters (each is
  shown by name: ``␛``, ``␊``, ``⟨U+202E⟩``), no math (``$`` and ``\\`` are
  shown as their full-width forms ``＄`` and ``＼``, so MathJax in JupyterLab
  never typesets it), and at most :data:`FIELD_LIMIT` characters, with a
  note saying how much was cut.
* :func:`html_text` -- for an HTML page (``report``, ``manual``): ``&``, ``<``, ``>``
  and both quotes become entities (so it is inert in text and in an attribute),
  control and invisible format characters are shown by name as in the feedback
  (line breaks and tabs kept where asked, for a student's own text in a ``<pre>``),
  and at most a given number of characters is kept, with a note saying how much was cut.
* :func:`plain_text` -- a student's own text (an answer a person marks) as written, for a
  CSV cell: line breaks and tabs kept, every other control or format character named,
  cut with a note.
* :func:`terminal_text` -- for the terminal: control and format characters
  (escape sequences, bell, backspace, bidirectional overrides) and bytes of
  a file name that are not UTF-8 are shown as ``\\x1b``, ``\\u202e``, ...
* :func:`csv_cell` -- for every CSV cell: a text that a spreadsheet would
  evaluate as a formula (it starts with ``=``, ``+``, ``-``, ``@``, a tab, a
  carriage return or a line feed, or their full-width forms) gets a leading
  ``'``, as the OWASP guidance on CSV injection recommends; numbers (also
  ``-2.5`` written as text) stay numbers. :func:`csv_value` undoes it when
  the package reads its own CSVs back.
* :func:`path_text` -- a file name as text: bytes that are not UTF-8 are
  written ``\\xNN`` (a backslash as ``\\\\``, so two files never share one text).
* :func:`shell_word` -- a file name as a word a POSIX shell reads back as
  that exact name (``$'...'`` quoting where it holds control characters or
  bytes that are not UTF-8).
"""

from __future__ import annotations

import html
import os
import re
import shlex

__all__ = ["FIELD_LIMIT", "UNSAFE", "markdown_text", "html_text", "plain_text", "terminal_text",
           "csv_cell", "csv_value", "path_text", "shell_word"]


#: Most characters of one student-controlled field in the feedback; the rest is cut, with a note.
FIELD_LIMIT = 300

#: Characters never copied as they are: controls (Cc), invisible format characters (Cf: soft
#: hyphen, zero-width and bidirectional marks, ...), line and paragraph separators (Zl, Zp)
#: and lone surrogates (Cs: how Python holds a file name's bytes that are not UTF-8).
#: tests/exercises/test_untrusted_text.py checks it against :mod:`unicodedata`.
UNSAFE = re.compile(
    "[\x00-\x1f\x7f-\x9f\u00ad\u0600-\u0605\u061c\u06dd\u070f\u0890\u0891\u08e2\u180e"
    "\u200b-\u200f\u2028-\u202e\u2060-\u2064\u2066-\u206f\ufeff\ufff9-\ufffb\ud800-\udfff"
    "\U000110bd\U000110cd\U00013430-\U0001343f\U0001bca0-\U0001bca3\U0001d173-\U0001d17a"
    "\U000e0001\U000e0020-\U000e007f]")

#: Characters a spreadsheet reads as the start of a formula (OWASP), and their full-width forms.
_FORMULA = "=+-@\t\r\n\uff1d\uff0b\uff0d\uff20"
_NEUTRALISE = re.compile(f"'*[{re.escape(_FORMULA)}]")
_NEUTRALISED = re.compile(f"'+[{re.escape(_FORMULA)}]")
_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")

#: Markdown: HTML's three, then every character inline Markdown gives a meaning (``$`` and
#: ``\`` become full-width: a backslash escape would still leave MathJax a ``\(`` or a ``$``).
_MARKDOWN = {"&": "&amp;", "<": "&lt;", ">": "&gt;", "\\": "\uff3c", "$": "\uff04",
             **{c: "\\" + c for c in "*_`[]~|"}}
_MARKDOWN_TABLE = str.maketrans(_MARKDOWN)
#: What would start a Markdown block at the start of a line: a heading, a list item, a rule or
#: a setext underline (``>``, ``*``, ``_``, ``|`` and ``` ` ``` are escaped everywhere). The group
#: is the character to escape; ``-0.5`` starts no block and stays as it is.
_BLOCK_START = re.compile(r" *(?:(#)#{0,5}(?: |$)|([-+])(?: |$)|\d{1,9}([.)])(?: |$)|([-=])[-= ]*$)")


def _named(ch: str) -> str:
    """How the feedback shows one unsafe character: a control picture, or its code point."""
    o = ord(ch)
    if o < 0x20:
        return chr(0x2400 + o)  # ␀ … ␟
    if o == 0x7F:
        return "\u2421"  # ␡
    if 0xDC80 <= o <= 0xDCFF:
        return f"⟨0x{o - 0xDC00:02X}⟩"  # a byte of a file name that is not UTF-8
    return f"⟨U+{o:04X}⟩"


def _escaped(ch: str) -> str:
    """How the terminal shows one unsafe character: a Python-style escape."""
    o = ord(ch)
    if 0xDC80 <= o <= 0xDCFF:
        return f"\\x{o - 0xDC00:02x}"
    if o < 0x100:
        return f"\\x{o:02x}"
    return f"\\u{o:04x}" if o < 0x10000 else f"\\U{o:08x}"


def markdown_text(value, limit: int = FIELD_LIMIT) -> str:
    """Student-controlled text as inert Markdown: shown as written, never read as markup.

    Parameters
    ----------
    value : object
        The text (anything else is turned into text with ``str``).
    limit : int, default :data:`FIELD_LIMIT`
        Most characters kept; a longer text is cut and says how much.

    Returns
    -------
    str
        One line of Markdown that renders as the text itself (also inside a
        table cell, and as HTML with raw HTML allowed).
    """
    return _limited(value, limit, _markdown)


def _markdown(text: str) -> str:
    text = UNSAFE.sub(lambda m: _named(m.group()), text).translate(_MARKDOWN_TABLE)
    start = _BLOCK_START.match(text)
    if start:  # escape the character that would make it a block (the "." of "1.")
        i = next(start.start(g) for g in range(1, 5) if start.group(g))
        text = f"{text[:i]}\\{text[i:]}"
    return text


def _limited(value, limit: int, safe) -> str:
    """`value` as text, cut at `limit` characters (saying how much), made safe by `safe`."""
    text = value if isinstance(value, str) else str(value)
    cut = len(text) - limit
    text = safe(text[:limit] if cut > 0 else text)
    if cut > 0:
        text += f" … (cut: {cut} more character{'s' if cut != 1 else ''})"
    return text


def _shown(text: str, lines: bool = False) -> str:
    """Every unsafe character named; with `lines`, line breaks (as ``\\n``) and tabs kept."""
    if lines:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return UNSAFE.sub(lambda m: m.group() if lines and m.group() in "\n\t" else _named(m.group()),
                      text)


def html_text(value, limit: int = FIELD_LIMIT, lines: bool = False) -> str:
    """Student-controlled text for an HTML page: shown as written, never read as markup.

    Parameters
    ----------
    value : object
        The text (anything else is turned into text with ``str``).
    limit : int, default :data:`FIELD_LIMIT`
        Most characters kept; a longer text is cut and says how much.
    lines : bool, default False
        Keep line breaks and tabs (a text shown in a ``<pre>``); otherwise they are
        named like every other control character.

    Returns
    -------
    str
        Safe in an element's text and in a quoted attribute value.

    Examples
    --------
    >>> html_text('<img src=x onerror="alert(1)">\u202e')
    '&lt;img src=x onerror=&quot;alert(1)&quot;&gt;⟨U+202E⟩'
    """
    return _limited(value, limit, lambda text: html.escape(_shown(text, lines), quote=True))


def plain_text(value, limit: int = FIELD_LIMIT) -> str:
    """A student's own text as written: line breaks and tabs kept, other unsafe characters named.

    Parameters
    ----------
    value : object
        The text (anything else is turned into text with ``str``).
    limit : int, default :data:`FIELD_LIMIT`
        Most characters kept; a longer text is cut and says how much.

    Returns
    -------
    str
        No escape sequence, bidirectional override or line separator is copied (``␛``,
        ``⟨U+202E⟩``); ``\\r\\n`` and ``\\r`` become ``\\n``.

    Examples
    --------
    >>> plain_text("two\\r\\nlines\\x1b[31m")
    'two\\nlines␛[31m'
    """
    return _limited(value, limit, lambda text: _shown(text, lines=True))


def terminal_text(value) -> str:
    """Text for the terminal with every control and format character escaped.

    Parameters
    ----------
    value : object
        The text (anything else is turned into text with ``str``).

    Returns
    -------
    str
        Printable text: no escape sequence, bell, backspace, line break or
        bidirectional override reaches the terminal, and a file name's bytes
        that are not UTF-8 show as ``\\xNN``.
    """
    text = value if isinstance(value, str) else str(value)
    return UNSAFE.sub(lambda m: _escaped(m.group()), text)


def csv_cell(value):
    """A CSV cell that no spreadsheet evaluates: formula-like text gets a leading ``'``.

    Parameters
    ----------
    value : object
        The cell. Only text is changed; numbers (and text that is a plain
        decimal number, like ``-2.5``) are kept as they are.

    Returns
    -------
    object
        `value`, or ``"'" + value`` when it starts with ``=``, ``+``, ``-``,
        ``@``, a tab, a carriage return or a line feed (or their full-width
        forms), after any quotes (so :func:`csv_value` can undo it exactly).
    """
    if isinstance(value, str) and _NEUTRALISE.match(value) and not _NUMBER.fullmatch(value):
        return "'" + value
    return value


def csv_value(text: str) -> str:
    """Undo :func:`csv_cell` for a cell read back from a CSV the package wrote.

    Parameters
    ----------
    text : str

    Returns
    -------
    str
    """
    return text[1:] if isinstance(text, str) and _NEUTRALISED.match(text) else text


def path_text(path) -> str:
    """A file name as text, one text per name: undecodable bytes as ``\\xNN``, ``\\`` as ``\\\\``.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    str
        The name itself when it is UTF-8 without backslashes (nearly always).
    """
    raw = os.fsencode(path)
    if b"\\" not in raw:
        try:
            return raw.decode("utf-8")
        except UnicodeDecodeError:
            pass
    return raw.replace(b"\\", b"\\\\").decode("utf-8", "backslashreplace")


def shell_word(path) -> str:
    """A file name quoted for a POSIX shell (bash, zsh): it reads back as the same bytes.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    str
        :func:`shlex.quote` of the name, or ``$'...'`` with ``\\xNN`` escapes
        when the name holds control characters or bytes that are not UTF-8.
    """
    raw = os.fsencode(path)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = None
    if text is not None and not UNSAFE.search(text):
        return shlex.quote(text)
    out = []
    for b in raw:
        out.append(f"\\x{b:02x}" if b < 0x20 or b >= 0x7F or b in b"'\\" else chr(b))
    return "$'" + "".join(out) + "'"
