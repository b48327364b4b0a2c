"""Helpers for the exercise and grading tests: make submissions from the sheets."""

from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[2]
SOLUTIONS = ROOT / "solutions"
EXERCISES = ROOT / "exercises"


def need_bwrap():
    """Skip without bubblewrap, unless FLEXJOINT_REQUIRE_SANDBOX=1 (CI) makes it a failure."""
    import os
    import shutil

    if shutil.which("bwrap") is None:
        if os.environ.get("FLEXJOINT_REQUIRE_SANDBOX") == "1":
            pytest.fail("bwrap is not on the PATH; FLEXJOINT_REQUIRE_SANDBOX=1 requires the "
                        "sandboxed grading tests")
        pytest.skip("bwrap (bubblewrap) is not installed")


def read(path):
    return nbformat.read(path, as_version=4)


def with_cells(nb, *sources, at=None):
    """A copy of `nb` with code cells added (at the end, or before cell index `at`)."""
    nb = copy.deepcopy(nb)
    cells = [nbformat.v4.new_code_cell(s) for s in sources]
    if at is None:
        nb.cells.extend(cells)
    else:
        nb.cells[at:at] = cells
    return nb


def write(nb, path):
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path


def flexjoint(*args, cwd=ROOT, timeout=600):
    """Run ``python -m flexjoint ARGS``; return the CompletedProcess."""
    return subprocess.run([sys.executable, "-m", "flexjoint", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="session")
def fjx():
    """The helpers above, for tests and module-scoped fixtures."""
    import types

    return types.SimpleNamespace(read=read, with_cells=with_cells, write=write,
                                 flexjoint=flexjoint, need_bwrap=need_bwrap, ROOT=ROOT,
                                 SOLUTIONS=SOLUTIONS, EXERCISES=EXERCISES)
