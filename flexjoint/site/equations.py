"""A lesson's markdown as HTML: nbconvert's markdown, its equations as MathML, the site's links.

:func:`latex_mathml` turns one equation into MathML at build time (latex2mathml:
no MathJax, no CDN; an equation it cannot render is a ``ValueError`` quoting
it); :func:`markdown_html` renders a markdown cell with nbconvert's markdown
parser, counting the equations, pointing a link to another lesson at its page
and keeping only the words of a link to a file that is not on the site. May
import: nbconvert's markdown parser and latex2mathml (both lazily) -- nothing
of ``flexjoint``.
"""

from __future__ import annotations

import functools
import html
import re
from pathlib import Path
from urllib.parse import urlsplit

__all__ = ["latex_mathml", "markdown_html"]

#: LaTeX that latex2mathml does not know, said in what it does.
_LATEX_FIXES = ((re.compile(r"\\operatorname\{([^{}]*)\}"), r"\\mathrm{\1}"),
                (re.compile(r"\\(arg|sgn)(?![A-Za-z])"), r"\\mathrm{\1}"))


def latex_mathml(latex: str, display: bool = False) -> str:
    """One equation as MathML (no script, no font download: the browser typesets it).

    Parameters
    ----------
    latex : str
        The equation's LaTeX, without its ``$`` delimiters.
    display : bool, default False
        A displayed equation (its own line) rather than one in the text.

    Returns
    -------
    str
        A ``<math>`` element.

    Raises
    ------
    ValueError
        LaTeX that latex2mathml cannot turn into MathML, or that leaves a
        command it does not know in the result (the message quotes the LaTeX).
    """
    import latex2mathml.converter

    source = latex.strip()
    for pattern, replacement in _LATEX_FIXES:
        source = pattern.sub(replacement, source)
    try:
        mathml = latex2mathml.converter.convert(source, display="block" if display else "inline")
    except Exception as exc:  # the converter raises its own exception types
        raise ValueError(f"cannot render the equation ${latex}$ as MathML: {exc}") from None
    unknown = re.findall(r">\s*(\\[A-Za-z]+)\s*<", mathml)
    if unknown:
        raise ValueError(f"cannot render the equation ${latex}$ as MathML: "
                         f"{', '.join(sorted(set(unknown)))} unknown")
    return mathml


@functools.lru_cache(maxsize=1)
def _renderer_class():
    from nbconvert.filters.markdown_mistune import IPythonRenderer

    class SiteRenderer(IPythonRenderer):
        """nbconvert's markdown renderer, with MathML equations and the site's links."""

        def __init__(self, pages: dict):
            super().__init__(escape=False)
            self.pages = pages
            self.equations = 0

        def inline_math(self, body: str) -> str:
            self.equations += 1
            return latex_mathml(body)

        def block_math(self, body: str) -> str:
            self.equations += 1
            return latex_mathml(body, display=True)

        def latex_environment(self, name: str, body: str) -> str:
            self.equations += 1
            return latex_mathml(f"\\begin{{{name}}}{body}\\end{{{name}}}", display=True)

        def link(self, text: str, url: str, title=None) -> str:
            target = _site_link(url, self.pages)
            if target is None:   # a file that is not on the site: keep the words
                return f'<span class="fj-offsite" title="{html.escape(url)}">{text}</span>'
            return super().link(text, target, title)

    return SiteRenderer


def _site_link(url: str, pages: dict) -> str | None:
    """Where a link of a lesson points on the site, or None if not on it."""
    parts = urlsplit(url)
    if parts.scheme or parts.netloc or url.startswith("#"):
        return url
    name = Path(parts.path).name
    if name in pages and ("/" not in parts.path or parts.path.startswith("./")):
        return pages[name] + (f"#{parts.fragment}" if parts.fragment else "")
    return None


def markdown_html(source: str, pages: dict | None = None) -> tuple:
    """A markdown cell as HTML: nbconvert's markdown, equations as MathML, the site's links.

    Parameters
    ----------
    source : str
        The cell's markdown (raw HTML in it is kept).
    pages : dict of str to str, optional
        Notebook file name -> its page (``{"03_modal_decomposition.ipynb":
        "03_modal_decomposition.html"}``); a relative link to any other file
        keeps its words only.

    Returns
    -------
    html : str
    equations : int
        How many equations were turned into MathML.

    Raises
    ------
    ValueError
        An equation that cannot be rendered (:func:`latex_mathml`).
    """
    from nbconvert.filters.markdown_mistune import MarkdownWithMath

    renderer = _renderer_class()(pages or {})
    out = MarkdownWithMath(renderer=renderer).render(source)
    return out, renderer.equations
