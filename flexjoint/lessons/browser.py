"""The course in the browser: one ES module with every lesson's browser view, and its widget.

Each lesson with a panel has a browser view beside its Python module
(``lessons/modal.js`` beside ``lessons/modal.py``): ``panelView(values)``, the twin
of ``panel_view(**values)``, which the browser calls on every slider move
(``tests/js`` holds the two to the same numbers and words). ``lessons/views.js``
registers them under their modules' names; :func:`course_js` bundles it, with the
live view and the vendored uPlot, into one ES module (:mod:`flexjoint.view.bundle`),
which :class:`CourseView` ships to JupyterLab and Voila and :mod:`flexjoint.site`
copies beside its pages. :func:`live_panel` is how a lesson builds its panel on it.

May import: the view layer (and through it the core).
"""

from __future__ import annotations

import functools
from pathlib import Path

from ..view.bundle import bundle
from ..view.live import UPLOT_JS, LiveView
from ..view.panel import LivePanel

__all__ = ["ENTRY", "course_js", "CourseView", "live_panel"]

#: The bundle's entry module.
ENTRY = Path(__file__).with_name("views.js")


@functools.lru_cache(maxsize=1)
def course_js() -> str:
    """The course's browser module: uPlot, the live view and every lesson's browser view.

    Returns
    -------
    str
        ES module source exporting ``render`` (anywidget's entry), ``mount`` and
        ``mountAll`` (a page without a kernel).
    """
    return bundle(ENTRY, prelude=UPLOT_JS.read_text(encoding="utf-8"),
                  root=ENTRY.parent.parent)


class CourseView(LiveView):
    """The live view with every lesson's browser view (:func:`course_js`)."""

    _esm = course_js()


def live_panel(view, controls: dict, **options) -> LivePanel:
    """A lesson's panel, computed in the browser by its view's twin.

    The browser view is the ``panelView`` of the ``.js`` module beside `view`'s
    module (registered under that module's name), and the panel names its
    builder, ``<module>:panel``, for pages without a kernel.

    Parameters
    ----------
    view : callable
        The lesson's ``panel_view(**values) -> View``.
    controls : dict of str to flexjoint.view.live.Slider
        The sliders by keyword name.
    **options
        Further :class:`flexjoint.view.panel.LivePanel` options (``title``,
        ``plot_height``, ``table``, ...).

    Returns
    -------
    flexjoint.view.panel.LivePanel
    """
    module = view.__module__
    return LivePanel(view, controls, browser=module.rsplit(".", 1)[-1], widget=CourseView,
                     source=f"{module}:panel", **options)
