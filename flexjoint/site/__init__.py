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

One module per job: the command line (:mod:`.command`: the options, reading
the lessons), markdown and equations (:mod:`.equations`), a code cell's
outputs and the panels built again (:mod:`.outputs`), the pages and the files
written (:mod:`.pages`), and the records they pass each other, a
:class:`Lesson` and a :class:`Page` (:mod:`.records`); ``site.js`` and
``site.css`` sit beside them. This package re-exports their public names.
"""

from .command import add_arguments, find_lessons, run
from .equations import latex_mathml, markdown_html
from .outputs import build_panel
from .pages import build_site, render_lesson
from .records import Lesson, Page

__all__ = ["Lesson", "Page", "add_arguments", "run", "find_lessons", "markdown_html", "latex_mathml",
           "build_panel", "render_lesson", "build_site"]
