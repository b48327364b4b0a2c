"""One ES module made of the course's browser modules, for anywidget and the static site.

The browser side of the course is written as small ES modules, each the twin of a
Python module and named like it (``core/exact.js`` beside ``core/exact.py``), so that
Node runs and tests them one by one. anywidget takes a single module's source
(``_esm``), and a static page should load one file, so :func:`bundle` joins an entry
module and everything it imports into one module.

The modules keep two rules, which is all this needs to understand:

* imports stand at the top of a file, one per line, as
  ``import { a, b as c } from "./x.js";`` (a relative path);
* exports are ``export function``, ``export const``, ``export let`` or
  ``export class`` -- no default export, no ``export { ... }`` lists.

Each module becomes a function that runs its code and returns its exports, called
once, in an order where every module comes after those it imports; an import
becomes ``const { a, b: c } = <that module>;``. Module-level names stay private to
their module, as in ES modules. The entry's exports are the bundle's exports. Any
other import or export form, or a circle of imports, is refused with the file's
name. Text put before the modules (``prelude``: the vendored uPlot, which defines
``uPlot``) is in scope for all of them.
"""

from __future__ import annotations

import re
from pathlib import Path

__all__ = ["bundle", "module_graph", "BundleError"]

_IMPORT = re.compile(r"^import\s*\{([^}]*)\}\s*from\s*\"(\.{1,2}/[^\"]+\.js)\";\s*$")
_EXPORT = re.compile(r"^export\s+(async\s+function\*?|function\*?|const|let|class)\s+([A-Za-z_$][\w$]*)")
_EXPORT_DESTRUCTURE = re.compile(r"^export\s+(const|let)\s*\{")


class BundleError(ValueError):
    """A browser module breaks the rules :func:`bundle` relies on; the message names it."""


class _Module:
    def __init__(self, path: Path):
        self.path = path
        self.imports: list[tuple[Path, list[tuple[str, str]]]] = []
        self.exports: list[str] = []
        body, head_done = [], False
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            stripped = line.strip()
            if stripped.startswith("import ") or stripped.startswith("import{"):
                m = _IMPORT.match(stripped)
                if m is None or head_done:
                    where = "after the first line of code" if m else "in a form other than " \
                        "'import { a, b as c } from \"./x.js\";'"
                    raise BundleError(f"{path}:{n}: an import {where}")
                names = []
                for part in m.group(1).split(","):
                    part = part.strip()
                    if not part:
                        continue
                    name, _, alias = (x.strip() for x in part.partition(" as "))
                    names.append((name, alias or name))
                self.imports.append(((path.parent / m.group(2)).resolve(), names))
                body.append("")
                continue
            if stripped and not stripped.startswith("//"):
                head_done = True
            if stripped.startswith("export"):
                m = _EXPORT.match(stripped)
                if m is None or _EXPORT_DESTRUCTURE.match(stripped):
                    raise BundleError(f"{path}:{n}: an export other than 'export function|const|"
                                      "let|class NAME'")
                self.exports.append(m.group(2))
                line = line.replace("export ", "", 1)
            body.append(line)
        self.body = "\n".join(body)


def module_graph(entry: Path) -> list[_Module]:
    """`entry` and every module it imports, each after the modules it imports.

    Parameters
    ----------
    entry : Path
        The entry module.

    Returns
    -------
    list
        Parsed modules in dependency order, the entry last.

    Raises
    ------
    BundleError
        A module breaks the rules, is missing, or the imports form a circle.
    """
    order, state, modules = [], {}, {}

    def visit(path: Path, chain: tuple):
        if state.get(path) == "done":
            return
        if state.get(path) == "open":
            circle = " -> ".join(p.name for p in (*chain, path))
            raise BundleError(f"the browser modules import each other in a circle: {circle}")
        if not path.is_file():
            raise BundleError(f"{chain[-1] if chain else path}: imports {path}, which is missing")
        state[path] = "open"
        module = modules[path] = _Module(path)
        for dep, names in module.imports:
            visit(dep, (*chain, path))
            exported = set(modules[dep].exports)
            missing = [n for n, _ in names if n not in exported]
            if missing:
                raise BundleError(f"{path}: imports {', '.join(missing)} from {dep.name}, which "
                                  "does not export it")
        state[path] = "done"
        order.append(module)

    visit(Path(entry).resolve(), ())
    return order


def bundle(entry: Path, *, prelude: str = "", root: Path | None = None) -> str:
    """The source of one ES module holding `entry` and all it imports.

    Parameters
    ----------
    entry : Path
        The entry module; its exports are the bundle's (as ``export const``).
    prelude : str, default ""
        Source put first, in scope for every module (e.g. a vendored library).
    root : Path, optional
        Folder that module names in the bundle's comments are relative to.

    Returns
    -------
    str

    Raises
    ------
    BundleError
        As :func:`module_graph`.
    """
    modules = module_graph(Path(entry))
    ids = {m.path: f"__fj_{i}" for i, m in enumerate(modules)}
    parts = [prelude.rstrip() + "\n"] if prelude else []
    for m in modules:
        name = m.path.relative_to(root) if root else m.path.name
        imports = "".join(
            f"const {{ {', '.join(n if n == a else f'{n}: {a}' for n, a in names)} }} = "
            f"{ids[dep]};\n" for dep, names in m.imports)
        parts.append(f"// ---- {name}\nconst {ids[m.path]} = (() => {{\n{imports}{m.body}\n"
                     f"return {{ {', '.join(m.exports)} }};\n}})();\n")
    names = modules[-1].exports
    if names:
        parts.append(f"export const {{ {', '.join(names)} }} = {ids[modules[-1].path]};\n")
    return "\n".join(parts)
