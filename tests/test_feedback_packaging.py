"""The check-feedback presentation helper, and the package's declared dependencies.

``feedback(line)`` keeps the check line's words as its text (what nbval and the
grader compare) and adds coloured HTML. The ``course`` extra must list every
third-party distribution the package imports, so ``pip install 'flexjoint[course]'``
(how a hub administrator installs it) gives a lab that imports.
"""

from __future__ import annotations

import ast
import re
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path

import pytest

from flexjoint.view.verdict import Feedback, feedback

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("line, verdict, colour", [
    ("✓ correct", "correct", "#0b5d1e"),
    ("◐ coupling_torque: partly right, 1/2 points — 1 of 2 parts right", "partial", "#6b4300"),
    ("✗ not yet — the load torque enters with a minus sign", "not-yet", "#8a1c00"),
    ("… not answered yet", "unanswered", "#3b3b3b"),
    ("something else", "note", "#3b3b3b"),
])
def test_feedback_keeps_the_words_and_adds_colour(line, verdict, colour):
    f = feedback(line)
    assert isinstance(f, Feedback) and f.verdict == verdict
    assert repr(f) == str(f) == line                      # text/plain: the line unchanged
    page = f._repr_html_()
    assert f"fj-feedback-{verdict}" in page and f"color:{colour}" in page
    assert 'role="status"' in page
    words = re.sub(r"<[^>]+>", "", page).replace("&#x27;", "'")
    assert words.split() == line.split()                  # the sign and every word are kept


def test_feedback_escapes_html_in_hints():
    page = feedback("✗ not yet — use <b> x < 1 & y").\
        _repr_html_()
    assert "<b> x" not in page and "&lt;b&gt; x &lt; 1 &amp; y" in page


def _third_party_imports() -> set[str]:
    mods = set()
    for path in (ROOT / "flexjoint").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                mods |= {alias.name.split(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                mods.add(node.module.split(".")[0])
    return {m for m in mods if m not in sys.stdlib_module_names and m != "flexjoint"}


def _name(requirement: str) -> str:
    return re.split(r"[<>=!~\[; ]", requirement, maxsplit=1)[0].lower().replace("_", "-")


def test_the_course_extra_lists_every_third_party_import():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    declared = {_name(r) for r in project["dependencies"]}
    declared |= {_name(r) for r in project["optional-dependencies"]["course"]}
    owners = packages_distributions()
    missing = {}
    for module in sorted(_third_party_imports()):
        dists = {d.lower().replace("_", "-") for d in owners.get(module, [module])}
        if not dists & declared:
            missing[module] = sorted(dists)
    assert missing == {}, f"add to pyproject.toml's course extra: {missing}"
    assert {"anywidget", "numpy"} <= declared


def test_environment_pins_every_declared_distribution():
    pins = {_name(line) for line in (ROOT / "environment.txt").read_text().splitlines()
            if line and not line.startswith(("#", "-e"))}
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    wanted = {_name(r) for r in project["dependencies"] + project["optional-dependencies"]["course"]}
    assert wanted - pins == set()
