"""How the suite is split over pytest-xdist's workers (``-n auto --dist loadgroup``).

Every test gets an ``xdist_group``; a group runs on one worker, in order:

* each notebook is one group: nbval runs its cells in order in one kernel;
* every other test file is its own group, so a module-scoped fixture (a graded class,
  a sheet's variants) is built once, on one worker;
* all browser tests are one group, so they share one JupyterLab, one Voila and one
  Chromium (session fixtures in ``tests/browser/conftest.py``).

Grading tests run beside each other: each batch claims sandbox user ids no other batch
holds (``flexjoint.grading.sandbox.claim_uids``), so one batch's process bombs and
leftover-process checks never reach another.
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


def group_of(path: Path) -> str:
    """The xdist group of a test collected from `path`."""
    rel = path.resolve().relative_to(ROOT)
    if rel.parts[:2] == ("tests", "browser"):
        return "browser"
    return rel.as_posix()


@pytest.hookimpl(tryfirst=True)  # before xdist reads the marks
def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.get_closest_marker("xdist_group") is None:
            item.add_marker(pytest.mark.xdist_group(group_of(Path(str(item.fspath)))))
