"""The browser modules keep the rules the bundler relies on, and the package's layers.

Every ``.js`` module of ``flexjoint/core``, ``flexjoint/view`` and ``flexjoint/lessons``
(the vendored uPlot aside):

* starts with a comment naming what it is the twin of: a Python module beside it
  (``// Twin of flexjoint/core/exact.py``), or numpy's or Python's own functions;
* imports only at the top, as ``import { a, b as c } from "./x.js";`` from modules that
  exist and export those names, each name used, with no circle
  (:func:`flexjoint.view.bundle.module_graph` is the authority: it bundles them);
* exports only ``export function|const|let|class NAME``, each with a JSDoc comment;
* follows the layers the Python does: a core module imports only core modules, a view
  module view and core ones, a lesson module any of the three;
* touches no DOM and no global (window, document, globalThis, process, require, self),
  except the live view itself (``view/live.js``), which draws.

The Gauss-Legendre constants are numpy's, exactly.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from jsrun import run_js

from flexjoint.view.bundle import module_graph

PACKAGE = Path(__file__).resolve().parents[2] / "flexjoint"
LAYERS = {"core": {"core"}, "view": {"view", "core"}, "lessons": {"lessons", "view", "core"}}
MODULES = sorted(p for layer in LAYERS for p in (PACKAGE / layer).glob("*.js"))
DRAWS = {PACKAGE / "view" / "live.js"}
IMPORT = re.compile(r'^import \{ ([^}]*) \} from "(\.{1,2}/[\w/-]+\.js)";$')
EXPORT = re.compile(r"^export (?:function|const|let|class) ([A-Za-z_$][\w$]*)")
FORBIDDEN = re.compile(r"\b(window|document|globalThis|process|require|self)\b\s*[.(\[]"
                       r"|\bexport\s+default\b|\bexport\s*\{|\bexport\s*\*|\bimport\s*\(")


def _code_lines(path):
    """Lines of `path` without comments and string literals (a template literal keeps its
    ``${...}`` expressions); good enough for these files."""
    text = path.read_text(encoding="utf-8")
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    out = []
    for line in text.split("\n"):
        line = re.sub(r"//.*$", "", line)
        line = re.sub(r"`(?:\\.|[^`\\])*`",
                      lambda m: " ".join(["\"\"", *re.findall(r"\$\{([^}]*)\}", m.group(0))]), line)
        line = re.sub(r'"(?:\\.|[^"\\])*"|\'(?:\\.|[^\'\\])*\'', '""', line)
        out.append(line)
    return out


def test_there_are_modules():
    names = {p.relative_to(PACKAGE).as_posix() for p in MODULES}
    assert {"core/exact.js", "core/readouts.js", "view/live.js", "lessons/views.js"} <= names


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.relative_to(PACKAGE).as_posix())
def test_each_module_says_what_it_is_the_twin_of(path):
    first = path.read_text(encoding="utf-8").split("\n", 1)[0]
    assert first.startswith("//"), f"{path.name} must start with a comment"
    named = re.findall(r"flexjoint/([\w/]+\.py)", first)
    if named:
        twin = PACKAGE / named[0]
        assert twin.exists(), f"{path.name} names {named[0]}, which does not exist"
        assert twin.parent == path.parent, f"{path.name} and its twin {named[0]} sit apart"
    else:
        assert re.search(r"\b(numpy|Python)\b", first), \
            f"{path.name}'s first line names no Python module (nor numpy's or Python's own)"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.relative_to(PACKAGE).as_posix())
def test_imports_exports_layers_and_globals(path):
    lines = path.read_text(encoding="utf-8").split("\n")
    problems, imported = [], []
    layer = path.parent.name
    for i, line in enumerate(lines):
        if line.startswith("import"):
            m = IMPORT.match(line)
            if m is None:
                problems.append(f"{i + 1}: not an 'import {{ a, b as c }} from \"./x.js\";' line")
                continue
            source = (path.parent / m.group(2)).resolve()
            if source.parent.name not in LAYERS[layer]:
                problems.append(f"{i + 1}: a {layer} module imports {source.parent.name}/"
                                f"{source.name}, a layer above it")
            imported += [part.split(" as ")[-1].strip() for part in m.group(1).split(",")]
        if line.startswith("export"):
            m = EXPORT.match(line)
            if m is None:
                problems.append(f"{i + 1}: an export other than function/const/let/class")
            elif not lines[i - 1].rstrip().endswith("*/"):
                problems.append(f"{i + 1}: export {m.group(1)} has no JSDoc comment")
    code = _code_lines(path)
    body = "\n".join(line for line in code if not line.startswith("import "))
    unused = [n for n in imported if not re.search(rf"(?<![\w$.]){re.escape(n)}(?![\w$])", body)]
    if unused:
        problems.append(f"imports {unused} and never uses them")
    if path not in DRAWS:
        problems += [f"{i + 1}: {line.strip()}" for i, line in enumerate(code)
                     if FORBIDDEN.search(line)]
    assert not problems, f"{path.relative_to(PACKAGE)}:\n" + "\n".join(problems)


def test_the_bundler_orders_every_module_with_no_circle():
    entries = [p for p in MODULES]
    for entry in entries:
        order = [m.path for m in module_graph(entry)]
        assert order[-1] == entry.resolve() and len(order) == len(set(order))


def test_gauss_legendre_constants_are_numpys():
    results, _ = run_js([{"op": "glRule"}])
    nodes, weights = np.polynomial.legendre.leggauss(10)
    assert np.array_equal(results[0]["ok"]["nodes"], nodes)
    assert np.array_equal(results[0]["ok"]["weights"], weights)
