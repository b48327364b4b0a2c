"""The ``site`` subcommand's command line: its options, reading the lessons, the summary line.

:func:`add_arguments` and :func:`run` are what :mod:`flexjoint.cli` calls for
``python -m flexjoint site``; :func:`find_lessons` reads the lesson notebooks
(``NN_title.ipynb``) of ``--notebooks`` with their stored outputs. Bad input
(an ``--out`` that cannot be written, a notebook that cannot be read) is a
:class:`flexjoint.core.validate.UsageError` naming the option. May import: the
site's :mod:`.pages` (and :mod:`.records`), :mod:`flexjoint.core.validate`, and
nbformat (lazily).
"""

from __future__ import annotations

import re
import time
from pathlib import Path

from ..core.validate import UsageError
from .pages import build_site
from .records import Lesson

__all__ = ["add_arguments", "run", "find_lessons"]

#: A lesson notebook's name: two digits, an underscore, a title.
_LESSON = re.compile(r"^\d\d_[\w-]+\.ipynb$")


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
