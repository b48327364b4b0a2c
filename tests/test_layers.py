"""The package's layers hold: core <- view <- exercises <- grading <- cli, no import circles.

The contract lives in ``pyproject.toml`` ([tool.importlinter]); import-linter
reads every import statement, the lazy ones inside functions included.
"""

from __future__ import annotations

import pkgutil
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import flexjoint
import flexjoint.site

ROOT = Path(__file__).resolve().parents[1]


def _contracts():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]


def test_the_import_contracts_are_kept():
    exe = shutil.which("lint-imports", path=str(Path(sys.executable).parent))
    assert exe, "import-linter is not installed (it is in environment.txt)"
    r = subprocess.run([exe, "--no-cache"], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "0 broken" in r.stdout


def test_every_module_has_its_place_in_the_layers():
    layers = next(c for c in _contracts() if c["type"] == "layers")["layers"]
    placed = {m.strip() for layer in layers for m in re.split(r"[|:]", layer)}
    standalone = {m for c in _contracts() if c["type"] == "forbidden" for m in c["source_modules"]}
    modules = {info.name for info in pkgutil.walk_packages(flexjoint.__path__, "flexjoint.")}

    def has_place(name):  # a subpackage's modules share its layer
        parts = name.split(".")
        return any(".".join(parts[:i]) in placed | standalone for i in range(2, len(parts) + 1))

    assert {m for m in modules if not has_place(m)} == set(), \
        "add these modules to a layer in pyproject.toml"
    assert placed - modules == set(), "these layers name modules that do not exist"


def test_every_module_of_the_site_has_its_place_in_the_site_layers():
    contract = next(c for c in _contracts() if c.get("containers") == ["flexjoint.site"])
    placed = {m.strip() for layer in contract["layers"] for m in re.split(r"[|:]", layer)}
    modules = {info.name for info in pkgutil.iter_modules(flexjoint.site.__path__)}
    assert modules - placed == set(), "add these modules of flexjoint/site/ to its layers in pyproject.toml"
    assert placed - modules == set(), "the site's layers name modules that do not exist"


#: A module this long says at its top why it is one module: "(About N lines, ...)".
LONG = 600


def test_every_long_module_says_why_it_is_one_module():
    import ast

    unexplained = []
    for path in sorted((ROOT / "flexjoint").rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        lines = text.count("\n")
        if lines <= LONG:
            continue
        doc = ast.get_docstring(ast.parse(text)) or ""
        said = re.search(r"\(About (\d[\d,]*) lines\b", doc)
        if not said or abs(int(said.group(1).replace(",", "")) - lines) > 100:
            unexplained.append(f"{path.relative_to(ROOT)} ({lines} lines)")
    assert unexplained == [], f"modules over {LONG} lines without their reason: {unexplained}"
