"""The two records the site's jobs hand each other: a lesson read, and the page made of it.

:class:`Lesson` is one lesson notebook as :func:`flexjoint.site.command.find_lessons`
read it (with its stored outputs and its title); :class:`Page` is what
:func:`flexjoint.site.pages.render_lesson` made of it, the panels it mounted
live, those left static and the equations it turned into MathML, filled in
by :mod:`flexjoint.site.outputs` as it goes. May import: the standard library
only; every other module of the site imports these.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["Lesson", "Page"]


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
    """What :func:`flexjoint.site.pages.render_lesson` made of one lesson.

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
