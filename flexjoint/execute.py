"""``python -m flexjoint execute``: run notebooks top to bottom and save them with their outputs.

The lessons and the solution masters are stored executed, so that they read on GitHub and
nbviewer without a kernel, and strict ``pytest --nbval`` compares a fresh run with what is
stored. This command writes what such a run gives and nothing that changes from one run to
the next: no execution timestamps and no widget state (the live views are drawn by the
widget front end or by the static site, never from saved state). Each notebook runs in a
fresh ``python3`` kernel with its own folder as the working directory, as nbval runs it.

After changing a lesson module (a figure, a panel's readouts, a description), execute the
lessons that use it; after changing a master in ``solutions/``, execute it and then run
``python -m flexjoint build-exercises`` for the student copies.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .core.validate import UsageError

__all__ = ["add_arguments", "run", "execute"]

#: What ``execute`` runs when given no paths: every lesson and every solution master.
DEFAULT_FOLDERS = ("notebooks", "solutions")


def add_arguments(parser):
    """Add the ``execute`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        Gets ``PATH...`` (notebooks or folders of them; default ``notebooks``
        and ``solutions``), ``--jobs`` and ``--timeout``.
    """
    parser.add_argument("paths", nargs="*", metavar="PATH",
                        help="notebooks or folders of notebooks (default: notebooks solutions)")
    parser.add_argument("--jobs", type=int, default=2, metavar="N",
                        help="notebooks run at once (default 2)")
    parser.add_argument("--timeout", type=float, default=300.0, metavar="S",
                        help="longest a cell may run, s (default 300)")


def notebooks(paths) -> list[Path]:
    """The notebooks that `paths` name, in order, each once.

    Parameters
    ----------
    paths : sequence of str or Path
        ``.ipynb`` files, or folders whose ``*.ipynb`` files are meant.

    Returns
    -------
    list of Path

    Raises
    ------
    UsageError
        For a path that is neither, naming it.
    """
    found: list[Path] = []
    for path in map(Path, paths):
        if path.is_dir():
            found += sorted(path.glob("*.ipynb"))
        elif path.suffix == ".ipynb" and path.is_file():
            found.append(path)
        else:
            raise UsageError(f"PATH: {path} is not a notebook (.ipynb) or a folder of them")
    return list(dict.fromkeys(p.resolve() for p in found))


def execute(path, timeout: float = 300.0) -> None:
    """Run one notebook in a fresh kernel and save it with its outputs, in place.

    Parameters
    ----------
    path : str or Path
        The notebook; it runs in its own folder.
    timeout : float, default 300.0
        Longest a cell may run, s.

    Raises
    ------
    nbclient.exceptions.CellExecutionError
        When a cell raises; the file is then left as it was.
    """
    import nbformat
    from nbclient import NotebookClient

    path = Path(path)
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=timeout, kernel_name="python3", record_timing=False,
                   store_widget_state=False, resources={"metadata": {"path": str(path.parent)}}
                   ).execute()
    nb.metadata.pop("widgets", None)
    nbformat.write(nb, path)


def run(args) -> int:
    """Execute the notebooks that ``args.paths`` name, ``args.jobs`` at a time.

    Parameters
    ----------
    args : argparse.Namespace
        ``paths``, ``jobs`` and ``timeout``, as :func:`add_arguments` defines.

    Returns
    -------
    int
        0 when every notebook ran, 1 when one raised (each failure is printed
        with the notebook's name; the others are still executed and saved).
    """
    if args.jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {args.jobs}")
    if not args.timeout > 0:
        raise UsageError(f"--timeout (s) must be positive, got {args.timeout}")
    todo = notebooks(args.paths or [p for p in DEFAULT_FOLDERS if Path(p).is_dir()])
    if not todo:
        raise UsageError("PATH: no notebooks to execute")

    def one(path):
        try:
            execute(path, args.timeout)
            return path, None
        except Exception as exc:  # a cell's error: report it, keep the others going
            return path, exc

    failed = 0
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for path, exc in pool.map(one, todo):
            if exc is None:
                print(f"executed {path.name}")
            else:
                failed += 1
                name = getattr(exc, "ename", None) or type(exc).__name__
                value = getattr(exc, "evalue", None) or str(exc)
                print(f"FAILED {path.name}: {name}: {value}")
    return 1 if failed else 0
