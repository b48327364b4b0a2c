"""How the suite is split over pytest-xdist's workers (``-n auto --dist loadgroup``).

Every test gets an ``xdist_group``; a group runs on one worker, in order:

* each notebook is one group: nbval runs its cells in order in one kernel;
* every other test file is its own group, so a module-scoped fixture (a graded class,
  a sheet's variants) is built once, on one worker;
* all browser tests are one group, so they share one JupyterLab, one Voila and one
  Chromium (session fixtures in ``tests/browser/conftest.py`` and ``tests/conftest.py``):
  those in ``tests/browser`` and any other test that asks for the ``browser`` fixture
  (Playwright's sync API runs once per process, so a second Chromium cannot start beside
  the session's).

Grading tests run beside each other: each batch claims sandbox user ids no other batch
holds (``flexjoint.grading.sandbox.claim_uids``), so one batch's process bombs and
leftover-process checks never reach another.

Groups are handed out longest first (``--no-loadscope-reorder`` keeps the order set here;
xdist's own order is by number of tests, which put a few long grading runs last and left
one worker waiting for the other): the browser group, then every group with a test marked
``slow``, then the rest, each in collection order. The many short groups at the end even
out the workers' finishing times.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent

# One BLAS thread per process (the workers, their kernels and graders inherit it): with two
# workers on two cores, OpenBLAS's spinning second thread made small linear-algebra tests
# (scipy's expm, least squares) ten times slower. Results do not depend on it.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")


def pytest_configure(config):
    """Read addopts' ``--nbval-sanitize-with`` file from the repository, whatever the folder."""
    name = getattr(config.option, "nbval_sanitize_with", None)
    if name and not Path(name).is_absolute() and not Path(name).exists():
        config.option.nbval_sanitize_with = str(ROOT / name)


def pytest_xdist_auto_num_workers(config):
    """``-n auto``: one worker more than the cores this process may run on.

    Part of the suite waits rather than computes (a kernel past its timeout, the pauses a
    hostile submission needs, a JupyterLab page loading): with a worker per core, that
    core sat idle (60 of 683 core-seconds on 2 cores); the extra worker fills the gaps.
    """
    return len(os.sched_getaffinity(0)) + 1


def group_of(path: Path, fixtures=()) -> str:
    """The xdist group of a test collected from `path` that uses `fixtures`."""
    rel = path.resolve().relative_to(ROOT)
    if rel.parts[:2] == ("tests", "browser") or "browser" in fixtures:
        return "browser"
    return rel.as_posix()


def _group(item) -> str:
    mark = item.get_closest_marker("xdist_group")
    return mark.kwargs.get("name", mark.args[0] if mark.args else "") if mark else ""


@pytest.hookimpl(tryfirst=True)  # before xdist reads the marks
def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.get_closest_marker("xdist_group") is None:
            item.add_marker(pytest.mark.xdist_group(
                group_of(Path(str(item.fspath)), getattr(item, "fixturenames", ()))))
    rank, first = {}, {}
    for i, item in enumerate(items):
        group = _group(item)
        first.setdefault(group, i)
        slow = 0 if group == "browser" else 1 if item.get_closest_marker("slow") else 2
        rank[group] = min(rank.get(group, 2), slow)
    # stable: a group's tests keep their order (a notebook's cells run in order)
    items.sort(key=lambda item: (rank[_group(item)], first[_group(item)]))
