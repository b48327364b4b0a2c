"""How a sheet's check line looks: coloured HTML in a notebook, the same words as text.

:func:`feedback` turns the one line that ``check(...)`` prints today
(``✓ correct``, ``◐ partly right``, ``✗ not yet — <hint>``, ``… not answered
yet``, ``close — give more digits``) into an object that displays as a small
coloured block -- green for correct, amber for partly right, red for not yet,
grey for not answered -- with the sign kept, so the colour is never the only
cue. Its ``text/plain`` (and ``repr``/``str``) is the line unchanged, so strict
nbval and the grader see exactly the words they see now.

Presentation only: it imports nothing of the exercises layer, and
:mod:`flexjoint.checks` may call it (``return feedback(line)`` instead of
``print(line)``).
"""

from __future__ import annotations

import html

from .style import OKABE_ITO

__all__ = ["Feedback", "feedback", "VERDICT_STYLES"]

#: (first sign of the line, verdict, text colour, background, border) -- colours with
#: at least 4.5:1 contrast on their background; the border carries the Okabe-Ito hue.
VERDICT_STYLES = (
    ("✓", "correct", "#0b5d1e", "#e8f5ec", OKABE_ITO["bluish_green"]),
    ("◐", "partial", "#6b4300", "#fdf3dc", OKABE_ITO["orange"]),
    ("✗", "not-yet", "#8a1c00", "#fdece6", OKABE_ITO["vermillion"]),
    ("…", "unanswered", "#3b3b3b", "#f1f1f1", "#767676"),
)


class Feedback:
    """One check line, shown as coloured HTML; its text is the line itself.

    Parameters
    ----------
    line : str
        The verdict line as ``check(...)`` prints it, starting with ``✓``, ``◐``,
        ``✗`` or ``…`` (anything else is shown as a grey note).
    prefix : str, optional
        Text before the line, e.g. the points ``"1/1  "`` of a summary row.

    Attributes
    ----------
    line : str
        The prefix and the line, as text.
    verdict : str
        ``"correct"``, ``"partial"``, ``"not-yet"``, ``"unanswered"`` or ``"note"``.
    """

    def __init__(self, line: str, prefix: str = ""):
        verdict_line = str(line).rstrip("\n")
        self.prefix = str(prefix)
        self.line = self.prefix + verdict_line
        self._verdict_line = verdict_line
        start = verdict_line.lstrip()[:1]
        style = next((s for s in VERDICT_STYLES if s[0] == start), None)
        self.verdict = style[1] if style else "note"
        self._colours = (style or next(s for s in VERDICT_STYLES if s[0] == "…"))[2:]

    def __repr__(self) -> str:
        return self.line

    __str__ = __repr__

    def _repr_html_(self) -> str:
        text, background, border = self._colours
        sign, _, rest = self._verdict_line.lstrip().partition(" ")
        if self.verdict == "note":
            sign, rest = "", self._verdict_line
        points = (f'<span style="font-variant-numeric:tabular-nums">'
                  f'{html.escape(self.prefix.strip())}</span> ' if self.prefix.strip() else "")
        return (f'<div class="fj-feedback fj-feedback-{self.verdict}" role="status" '
                f'style="color:{text};background:{background};border-left:5px solid {border};'
                f'padding:4px 8px;margin:2px 0;font-family:inherit">' + points
                + (f'<b aria-hidden="true">{html.escape(sign)}</b> ' if sign else "")
                + f'{html.escape(rest)}</div>')


def feedback(line: str, prefix: str = "") -> Feedback:
    """The check line `line` as coloured feedback (text unchanged).

    Parameters
    ----------
    line : str
        ``"✓ correct"``, ``"✗ not yet — <hint>"``, ``"… not answered yet"`` or
        any other one-line message.
    prefix : str, optional
        Text before the line, such as a summary row's points ``"1/1  "``.

    Returns
    -------
    Feedback
        Displays as HTML (green, red or grey, the sign kept); its
        ``text/plain`` is `line`.

    Examples
    --------
    >>> feedback("✓ correct")
    ✓ correct
    """
    return Feedback(line, prefix)
