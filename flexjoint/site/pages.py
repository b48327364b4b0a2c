"""The site's pages and files: each lesson's page, the contents page, and writing them all.

:func:`render_lesson` puts one lesson's cells together (markdown through
:mod:`.equations`, code and outputs through :mod:`.outputs`) between its
navigation links; :func:`build_site` writes every page with the course bundle,
``site.js``, ``site.css`` (with the code highlighting's styles), ``live.css``
and uPlot's CSS and licence into the output folder. May import: the site's
:mod:`.outputs`, :mod:`.equations` and :mod:`.records`;
:mod:`flexjoint.core.validate`; the lessons' bundle and the view's files
(lazily) and pygments (lazily).
"""

from __future__ import annotations

import html
from pathlib import Path

from ..core.validate import UsageError
from .equations import markdown_html
from .outputs import _code_html, _outputs_html
from .records import Lesson, Page

__all__ = ["SITE_JS", "SITE_CSS", "render_lesson", "build_site"]

_HERE = Path(__file__).parent
#: The site's own script and styles, copied beside the pages.
SITE_JS = _HERE / "site.js"
SITE_CSS = _HERE / "site.css"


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
        From :func:`flexjoint.site.command.find_lessons`, in order.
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
    from ..lessons.browser import course_js
    from ..view.live import UPLOT_JS

    try:
        pages = [render_lesson(lesson, lessons) for lesson in lessons]
    except ValueError as exc:
        raise UsageError(f"--notebooks: {exc}") from None
    vendor = UPLOT_JS.parent
    files = {"index.html": _index(lessons), "flexjoint.js": course_js(),
             "site.js": SITE_JS.read_text(encoding="utf-8"), "site.css": _site_css(),
             "live.css": (_HERE.parent / "view" / "live.css").read_text(encoding="utf-8"),
             "uPlot.min.css": (vendor / "uPlot.min.css").read_text(encoding="utf-8"),
             "uPlot.LICENSE": (vendor / "uPlot.LICENSE").read_text(encoding="utf-8")}
    files.update({lesson.page: page.html for lesson, page in zip(lessons, pages)})
    try:
        for name, text in files.items():
            (out / name).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"--out: cannot write {out / name}: {exc.strerror or exc}") from None
    return pages
