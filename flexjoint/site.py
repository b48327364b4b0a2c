"""``python -m flexjoint site --out DIR``: the course as a static site, every panel live, no kernel.

Writes a folder of plain files that any static host serves (GitHub Pages,
Netlify, a university web folder): ``index.html``, the contents, and one page
per lesson of ``notebooks/`` (``03_modal_decomposition.html``), made from the
notebook's **stored outputs** -- nothing is executed:

* markdown cells, their equations turned into MathML at build time
  (`latex2mathml <https://pypi.org/project/latex2mathml/>`_: no MathJax, no
  CDN; an equation it cannot turn into MathML fails the build, naming it);
  links to another lesson point at its page, links to files that are not on
  the site (the exercise sheets, ``docs/``) keep their words only;
* code cells and their outputs: text, tables, figures (every ``<img>`` has
  the figure's description as ``alt``);
* every panel and the lab, live: each static block that names its builder
  (``data-fj-panel="module:function"`` and ``data-fj-values``, written by
  :class:`flexjoint.view.live.StaticView`) is built again here, in Python,
  at those values, and its widget's ``spec`` and ``values`` go into a
  ``<div class="fj-mount" data-fj-state="...">`` where the panel was; the
  page's ``site.js`` calls the course bundle's ``mountAll(document)``, which
  draws each one with the lesson's browser view (:mod:`flexjoint.lessons.browser`).
  The static copy (the PNG and the readouts) stays in the page: ``site.js``
  hides it once the live panel has drawn, so a reader without JavaScript, or
  a panel whose browser view the bundle lacks (which says so), still sees it.

Beside the pages go the course bundle (``flexjoint.js``, :func:`flexjoint.lessons.browser.course_js`),
``site.js``, ``site.css``, ``live.css`` and uPlot's CSS and licence; the
pages load nothing else, from nowhere else. Bad input (an ``--out`` that
cannot be written, a notebook that cannot be read) is a one-line error naming
the option (:class:`flexjoint.core.validate.UsageError`, exit status 2).

May import: the lessons (and through them the view and the core); nbformat,
nbconvert's markdown parser, latex2mathml and pygments. A top-level command
beside ``grading``: nothing in the package imports it.
"""

from __future__ import annotations

import functools
import html
import importlib
import json
import re
import sys
import time
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import urlsplit

from .core.validate import UsageError

__all__ = ["Lesson", "Page", "add_arguments", "run", "find_lessons", "markdown_html", "latex_mathml",
           "build_panel", "render_lesson", "build_site"]

_HERE = Path(__file__).parent
#: The site's own script and styles, copied beside the pages.
SITE_JS = _HERE / "site.js"
SITE_CSS = _HERE / "site.css"
#: A lesson notebook's name: two digits, an underscore, a title.
_LESSON = re.compile(r"^\d\d_[\w-]+\.ipynb$")
#: The only modules a page's ``data-fj-panel`` may name (the site imports them).
_BUILDERS = "flexjoint.lessons."
_WIDGET = "application/vnd.jupyter.widget-view+json"
#: Which of an output's forms the page shows, best first (a widget view is a panel).
_PRIORITY = ("text/html", "text/markdown", "image/svg+xml", "image/png", "image/jpeg", "text/plain")
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
_MISSING_VIEW = ("This panel's sliders do not work on this page yet: the course's browser bundle "
                 "has no view for it. The figure and readouts below show its starting state.")
_NOT_NAMED = ("This panel is shown in its starting state only: its notebook's saved outputs "
              "do not name the panel's builder, so the site cannot make it live.")


@dataclass(frozen=True)
class Lesson:
    """One lesson notebook and the page the site makes of it.

    Attributes
    ----------
    path : pathlib.Path
        The notebook.
    notebook : nbformat.NotebookNode
        Its cells, with their stored outputs.
    title : str
        Its first heading, e.g. ``"03 · Modal decomposition"``.
    """

    path: Path
    notebook: object
    title: str

    @property
    def page(self) -> str:
        """The page's file name, e.g. ``03_modal_decomposition.html``."""
        return self.path.stem + ".html"


@dataclass
class Page:
    """What :func:`render_lesson` made of one lesson.

    Attributes
    ----------
    html : str
        The whole page.
    panels : list of str
        The builder (``module:function``) of each panel mounted live, in page order.
    static : int
        Panels left static (their outputs name no builder).
    equations : int
        Equations turned into MathML.
    """

    html: str
    panels: list = field(default_factory=list)
    static: int = 0
    equations: int = 0


# -- command line ------------------------------------------------------------------
def add_arguments(parser):
    """Add the ``site`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``site`` subparser; gets ``--out`` (required) and ``--notebooks``.
    """
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="folder to write the site into (created if missing; the site's "
                             "files in it are overwritten)")
    parser.add_argument("--notebooks", default="notebooks", metavar="DIR",
                        help="folder of the lesson notebooks, NN_title.ipynb (default notebooks)")


def run(args) -> int:
    """Write the static site: the contents page, a page per lesson, the scripts and styles.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``site`` (see :func:`add_arguments`).

    Returns
    -------
    int
        0. Bad input raises :class:`flexjoint.core.validate.UsageError`.
    """
    start = time.monotonic()
    out = _writable(Path(args.out))
    lessons = find_lessons(Path(args.notebooks))
    pages = build_site(lessons, out)
    live = sum(len(p.panels) for p in pages)
    static = sum(p.static for p in pages)
    size = sum(f.stat().st_size for f in out.iterdir() if f.is_file())
    print(f"wrote {out}: index.html and {len(pages)} lesson pages, {live} live panels"
          f"{f', {static} left static' if static else ''}, "
          f"{sum(p.equations for p in pages)} equations; {size / 1e6:.1f} MB "
          f"in {time.monotonic() - start:.1f} s")
    return 0


def _writable(out: Path) -> Path:
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out: {out} is a file, not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".flexjoint-site-probe"
        probe.write_text("", encoding="utf-8")
        probe.unlink()
    except OSError as exc:
        raise UsageError(f"--out: cannot write to {out}: {exc.strerror or exc}") from None
    return out


def find_lessons(folder: Path) -> list:
    """The lessons of `folder` (``NN_title.ipynb``), in order, read with their outputs.

    Parameters
    ----------
    folder : pathlib.Path
        The notebooks' folder.

    Returns
    -------
    list of Lesson

    Raises
    ------
    flexjoint.core.validate.UsageError
        No such folder, no lesson in it, or a notebook that cannot be read
        (the message names ``--notebooks`` and the file).
    """
    import nbformat

    if not folder.is_dir():
        raise UsageError(f"--notebooks: {folder} is not a folder")
    paths = sorted(p for p in folder.iterdir() if _LESSON.match(p.name))
    if not paths:
        raise UsageError(f"--notebooks: no lesson notebooks (NN_title.ipynb) in {folder}")
    lessons = []
    for path in paths:
        try:
            nb = nbformat.read(path, as_version=4)
        except OSError as exc:
            raise UsageError(f"--notebooks: cannot read {path}: {exc.strerror or exc}") from None
        except Exception as exc:  # not JSON, not a notebook: nbformat's own errors vary
            reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise UsageError(f"--notebooks: {path} is not a readable notebook: {reason}") from None
        lessons.append(Lesson(path, nb, _title(nb, path)))
    return lessons


def _title(nb, path: Path) -> str:
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            found = re.search(r"^#\s+(.+?)\s*#*\s*$", cell.source, re.MULTILINE)
            if found:
                return re.sub(r"[`*_]", "", found.group(1))
    return path.stem.replace("_", " ")


# -- markdown and equations --------------------------------------------------------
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


# -- panels --------------------------------------------------------------------------
class _FirstTag(HTMLParser):
    def __init__(self):
        super().__init__()
        self.attrs = None

    def handle_starttag(self, tag, attrs):
        if self.attrs is None:
            self.attrs = dict(attrs)


def _panel_source(block: str):
    """``(builder, values)`` named by a static block's HTML, or None."""
    if "data-fj-panel" not in block:
        return None
    parser = _FirstTag()
    parser.feed(block)
    attrs = parser.attrs or {}
    if "data-fj-panel" not in attrs:
        return None
    return attrs["data-fj-panel"], json.loads(attrs.get("data-fj-values") or "{}")


def build_panel(source: str, values: dict) -> dict:
    """Build a panel again in Python at `values`: the state its live view mounts from.

    Parameters
    ----------
    source : str
        ``"module:function"`` (a static block's ``data-fj-panel``), a module of
        :mod:`flexjoint.lessons`; the function takes no argument and returns a
        :class:`flexjoint.view.panel.LivePanel` or a :class:`flexjoint.lessons.lab.Lab`.
    values : dict
        Slider values by name (its ``data-fj-values``).

    Returns
    -------
    dict
        ``{"spec": ..., "values": ...}`` of the panel's widget, what live.js's
        ``mount`` takes.

    Raises
    ------
    ValueError
        A builder outside :mod:`flexjoint.lessons`, one that does not exist,
        or values its sliders refuse.
    """
    module_name, _, function = source.partition(":")
    if not module_name.startswith(_BUILDERS) or not function.isidentifier():
        raise ValueError(f"data-fj-panel must name a builder in {_BUILDERS[:-1]}, "
                         f"as module:function, got {source!r}")
    try:
        builder = getattr(importlib.import_module(module_name), function)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"data-fj-panel names {source!r}, which does not exist: {exc}") from None
    try:
        panel = builder()
    except TypeError as exc:          # a function that wants arguments: not a panel builder
        raise ValueError(f"data-fj-panel names {source!r}, which builds no panel: {exc}") from None
    if not hasattr(getattr(panel, "widget", None), "spec"):
        raise ValueError(f"data-fj-panel names {source!r}, which builds no live view "
                         f"(got {type(panel).__name__})")
    if hasattr(panel, "set"):                      # a LivePanel checks every value
        panel.set(**values)
    else:                                          # the lab: its sliders check theirs
        handles = getattr(panel, "sliders", None) or getattr(panel, "controls", {})
        unknown = sorted(set(values) - set(handles))
        if unknown:
            raise ValueError(f"{source} has no control(s) {', '.join(unknown)}")
        for name, value in values.items():
            handles[name].value = value
    return {"spec": panel.widget.spec, "values": dict(panel.widget.values)}


@functools.lru_cache(maxsize=None)
def _panel_state(source: str, values: str) -> str:
    state = build_panel(source, json.loads(values))
    return json.dumps(state, sort_keys=True, allow_nan=False, ensure_ascii=False)


@functools.lru_cache(maxsize=1)
def _registered_views() -> frozenset:
    from .lessons.browser import ENTRY

    return frozenset(re.findall(r"""register\(\s*["'](\w+)["']""",
                                ENTRY.read_text(encoding="utf-8")))


# -- outputs -------------------------------------------------------------------------
def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else str(value)


def _img(data: dict, mime: str, alt: str) -> str:
    return (f'<img src="data:{mime};base64,{_text(data[mime]).strip()}" '
            f'alt="{html.escape(alt)}">')


def _output_html(out, pages: dict, counter: list) -> str:
    kind = out.get("output_type")
    if kind == "stream":
        cls = "fj-stderr" if out.get("name") == "stderr" else "fj-stdout"
        return f'<pre class="fj-output {cls}">{html.escape(_text(out.get("text", "")))}</pre>'
    if kind == "error":
        trace = _ANSI.sub("", "\n".join(out.get("traceback", [])))
        return f'<pre class="fj-output fj-error">{html.escape(trace)}</pre>'
    data = out.get("data", {})
    alt = _alt(out)
    for mime in _PRIORITY:
        if mime not in data:
            continue
        value = _text(data[mime])
        if mime == "text/html":
            return f'<div class="fj-output fj-html">{value}</div>'
        if mime == "text/markdown":
            body, n = markdown_html(value, pages)
            counter[0] += n
            return f'<div class="fj-output fj-markdown">{body}</div>'
        if mime == "image/svg+xml":
            return f'<div class="fj-output fj-figure" role="img" aria-label="{html.escape(alt)}">{value}</div>'
        if mime.startswith("image/"):
            return f'<div class="fj-output fj-figure">{_img(data, mime, alt)}</div>'
        return f'<pre class="fj-output fj-text">{html.escape(value)}</pre>'
    return ""


def _alt(out) -> str:
    meta = out.get("metadata", {})
    for mime in ("image/png", "image/jpeg", "image/svg+xml"):
        alt = meta.get(mime, {}).get("alt") if isinstance(meta.get(mime), dict) else None
        if alt:
            return alt
    return _text(out.get("data", {}).get("text/plain", "")).strip() or "Figure"


def _static_copy(out) -> str:
    """A panel's static figure (from its widget output), with its alt text."""
    if out is None:
        return ""
    data = out.get("data", {})
    if "text/html" in data and "<img" in _text(data["text/html"]):
        return f'<div class="fj-output fj-figure">{_text(data["text/html"])}</div>'
    for mime in ("image/png", "image/jpeg"):
        if mime in data:
            return f'<div class="fj-output fj-figure">{_img(data, mime, _alt(out))}</div>'
    return ""


def _panel_html(widget_out, block_out, page: Page, where: str) -> str:
    block = _text(block_out.data["text/html"]) if block_out is not None else ""
    named = _panel_source(block) if block else None
    static = _static_copy(widget_out) + (f'<div class="fj-output fj-html">{block}</div>' if block else "")
    if named is None:
        page.static += 1
        print(f"site: {where}: a panel whose saved outputs name no builder (data-fj-panel: "
              "its panel() passes no source=, as lessons/browser.py's live_panel does, or the "
              "notebook was saved before); it stays static", file=sys.stderr)
        return (f'<div class="fj-site-panel" data-fj-live="static">'
                f'<p class="fj-site-message">{html.escape(_NOT_NAMED)}</p>'
                f'<div class="fj-site-static">{static}</div></div>')
    source, values = named
    try:
        state = _panel_state(source, json.dumps(values, sort_keys=True))
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{where}: panel {source}: {exc}") from None
    view = json.loads(state)["spec"].get("view")
    if view not in _registered_views():
        needs = f"the browser view {view!r}, which the course bundle does not register" if view \
            else "no browser view (its panel() passes no browser=)"
        print(f"site: {where}: panel {source} has {needs}; the page says so and shows its "
              "static copy", file=sys.stderr)
    page.panels.append(source)
    return (f'<div class="fj-site-panel" data-fj-panel="{html.escape(source)}">'
            f'<div class="fj-mount" data-fj-state="{html.escape(state)}"></div>'
            f'<p class="fj-site-message" hidden>{html.escape(_MISSING_VIEW)}</p>'
            f'<div class="fj-site-static">{static}</div></div>')


def _is_block(out) -> bool:
    return (out.get("output_type") in ("display_data", "execute_result")
            and "fj-static-view" in _text(out.get("data", {}).get("text/html", "")))


def _outputs_html(cell, pages: dict, page: Page, counter: list, where: str) -> str:
    outs = list(cell.get("outputs", []))
    parts, i = [], 0
    while i < len(outs):
        out = outs[i]
        data = out.get("data", {})
        if _WIDGET in data:
            block = outs[i + 1] if i + 1 < len(outs) and _is_block(outs[i + 1]) else None
            parts.append(_panel_html(out, block, page, where))
            i += 2 if block is not None else 1
            continue
        if _is_block(out) and _panel_source(_text(data["text/html"])):
            parts.append(_panel_html(None, out, page, where))
        else:
            parts.append(_output_html(out, pages, counter))
        i += 1
    return "".join(parts)


def _code_html(source: str) -> str:
    from pygments import highlight
    from pygments.formatters import HtmlFormatter
    from pygments.lexers import PythonLexer

    return highlight(source, PythonLexer(), HtmlFormatter(cssclass="highlight"))


# -- pages ---------------------------------------------------------------------------
def render_lesson(lesson: Lesson, lessons: list) -> Page:
    """One lesson as a page: its cells, outputs as stored, panels mounted live.

    Parameters
    ----------
    lesson : Lesson
    lessons : list of Lesson
        All of them, in order (the links between lessons, the previous and next page).

    Returns
    -------
    Page

    Raises
    ------
    ValueError
        An equation that cannot be rendered, or a panel that cannot be built
        (the message names the notebook and the cell).
    """
    pages = {item.path.name: item.page for item in lessons}
    page = Page("")
    counter = [0]
    cells = []
    for n, cell in enumerate(lesson.notebook.cells, 1):
        where = f"{lesson.path.name}, cell {n}"
        try:
            if cell.cell_type == "markdown":
                body, count = markdown_html(cell.source, pages)
                counter[0] += count
                cells.append(f'<section class="fj-cell fj-markdown-cell">{body}</section>')
            elif cell.cell_type == "code":
                outputs = _outputs_html(cell, pages, page, counter, where)
                code = (f'<div class="fj-input" aria-label="Python code">{_code_html(cell.source)}</div>'
                        if cell.source.strip() else "")
                cells.append(f'<section class="fj-cell fj-code-cell">{code}'
                             f'<div class="fj-outputs">{outputs}</div></section>')
        except ValueError as exc:
            message = str(exc)
            raise ValueError(message if message.startswith(lesson.path.name)
                             else f"{where}: {message}") from None
    page.equations = counter[0]
    index = lessons.index(lesson)
    before = lessons[index - 1] if index > 0 else None
    after = lessons[index + 1] if index + 1 < len(lessons) else None
    page.html = _document(lesson.title, _nav(before, after, "Lessons") + '<main id="main">'
                          + "".join(cells) + "</main>" + _nav(before, after, "Lessons, end of page"),
                          scripts=True)
    return page


def _nav(before, after, label: str) -> str:
    links = ['<a href="index.html">Contents</a>']
    if before is not None:
        links.insert(0, f'<a href="{before.page}" rel="prev">← {html.escape(before.title)}</a>')
    if after is not None:
        links.append(f'<a href="{after.page}" rel="next">{html.escape(after.title)} →</a>')
    return f'<nav class="fj-site-nav" aria-label="{label}">{" ".join(links)}</nav>'


def _document(title: str, body: str, scripts: bool) -> str:
    head = ['<meta charset="utf-8">',
            '<meta name="viewport" content="width=device-width, initial-scale=1">',
            f"<title>{html.escape(title)} · flexjoint</title>",
            '<link rel="stylesheet" href="uPlot.min.css">',
            '<link rel="stylesheet" href="live.css">',
            '<link rel="stylesheet" href="site.css">']
    if scripts:
        head.append('<script type="module" src="site.js"></script>')
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n" + "\n".join(head) + "\n</head>\n"
            f"<body>\n{body}\n</body>\n</html>\n")


def _index(lessons: list) -> str:
    items = "".join(f'<li><a href="{item.page}">{html.escape(item.title)}</a></li>'
                    for item in lessons)
    body = ('<main id="main" class="fj-contents"><h1>flexjoint: a course on joint flexibility</h1>'
            "<p>Two inertias, a spring and a damper, solved exactly. Each lesson is the course's "
            "notebook as it was saved, with its figures, its equations and its panels: the "
            "sliders move and the charts and readouts follow, computed in your browser.</p>"
            f'<h2>Lessons</h2><ol class="fj-lessons">{items}</ol>'
            "<p>To change and run the code, open the notebooks in Jupyter (see the course's "
            "README).</p></main>")
    return _document("Contents", body, scripts=False)


def _site_css() -> str:
    from pygments.formatters import HtmlFormatter

    return (SITE_CSS.read_text(encoding="utf-8") + "\n/* Code highlighting (Pygments). */\n"
            + HtmlFormatter(cssclass="highlight").get_style_defs(".highlight") + "\n")


def build_site(lessons: list, out: Path) -> list:
    """Write the contents page, every lesson's page and their scripts and styles into `out`.

    Parameters
    ----------
    lessons : list of Lesson
        From :func:`find_lessons`, in order.
    out : pathlib.Path
        An existing, writable folder.

    Returns
    -------
    list of Page
        One per lesson, in order.

    Raises
    ------
    flexjoint.core.validate.UsageError
        An equation or a panel of a notebook that cannot be rendered (named
        with ``--notebooks``), or a file of `out` that cannot be written
        (named with ``--out``).
    """
    from .lessons.browser import course_js
    from .view.live import UPLOT_JS

    try:
        pages = [render_lesson(lesson, lessons) for lesson in lessons]
    except ValueError as exc:
        raise UsageError(f"--notebooks: {exc}") from None
    vendor = UPLOT_JS.parent
    files = {"index.html": _index(lessons), "flexjoint.js": course_js(),
             "site.js": SITE_JS.read_text(encoding="utf-8"), "site.css": _site_css(),
             "live.css": (_HERE / "view" / "live.css").read_text(encoding="utf-8"),
             "uPlot.min.css": (vendor / "uPlot.min.css").read_text(encoding="utf-8"),
             "uPlot.LICENSE": (vendor / "uPlot.LICENSE").read_text(encoding="utf-8")}
    files.update({lesson.page: page.html for lesson, page in zip(lessons, pages)})
    try:
        for name, text in files.items():
            (out / name).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"--out: cannot write {out / name}: {exc.strerror or exc}") from None
    return pages
