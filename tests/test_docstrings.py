"""Every public function, class and method of flexjoint has a numpydoc docstring.

Written generally (in the spirit of python-control's docstring test): it walks
every public submodule of :mod:`flexjoint`, so modules added later are covered
too. For each public function or method it checks that the docstring has a
summary and a ``Parameters`` section naming every parameter of the signature,
and nothing that is not in it. A class's constructor parameters may be
documented under ``Parameters`` or, for record types (dataclasses, named
tuples), ``Attributes``; a public property needs its own docstring or an entry
in the class's ``Attributes``. A module that cannot be imported because an
optional dependency is missing is skipped; any other import error fails.

The core modules' doctests run here as well (``--doctest-modules`` is not on
by default).
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import pkgutil
import re
from functools import cached_property

import pytest

import flexjoint

#: Third-party packages a submodule may need that the core does not.
OPTIONAL = {"matplotlib", "ipywidgets", "scipy", "IPython", "ipympl", "anywidget", "nbclient",
            "nbformat", "nbconvert", "playwright", "voila", "jupyterlab", "traitlets", "pandas"}
CORE = ("flexjoint", "flexjoint.core.model", "flexjoint.core.exact", "flexjoint.core.energy",
        "flexjoint.core.numeric", "flexjoint.core.presets", "flexjoint.core.readouts", "flexjoint.cli")
ENTRY = re.compile(r"^(\*{0,2}\w+(?:\s*,\s*\*{0,2}\w+)*)\s*(?::.*)?$")


def public_module_names():
    names = ["flexjoint"]
    for info in pkgutil.walk_packages(flexjoint.__path__, "flexjoint."):
        if not any(part.startswith("_") for part in info.name.split(".")[1:]):
            names.append(info.name)
    return names


def import_or_skip(name):
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name and exc.name.split(".")[0] in OPTIONAL:
            pytest.skip(f"{name} needs the optional package {exc.name}")
        raise


def sections(doc):
    """``{section title: [entry names]}`` of a numpydoc docstring."""
    lines = doc.splitlines()
    out, current = {}, None
    for i, line in enumerate(lines):
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if line.strip() and set(nxt.strip()) == {"-"} and len(nxt.strip()) >= 3:
            current = out.setdefault(line.strip(), [])
            continue
        if current is None or set(line.strip()) == {"-"} or not line.strip():
            continue
        if not line.startswith((" ", "\t")):
            m = ENTRY.match(line.strip())
            if m:
                current.extend(n.strip().lstrip("*") for n in m.group(1).split(","))
    return out


def signature_names(func, skip_first):
    try:
        params = list(inspect.signature(func).parameters.values())
    except (TypeError, ValueError):  # no introspectable signature
        return []
    if skip_first and params and params[0].name in ("self", "cls"):
        params = params[1:]
    return [p.name for p in params]


def public_objects(module):
    """(qualified name, object) of the public functions and classes a module defines.

    Re-exports are checked where they are defined (the walk reaches every
    public module; :func:`test_top_level_api_is_defined_in_walked_modules`
    makes sure of it).
    """
    names = set(getattr(module, "__all__", ())) | {n for n in vars(module) if not n.startswith("_")}
    for name in sorted(names):
        obj = getattr(module, name, None)
        if (inspect.isfunction(obj) or inspect.isclass(obj)) \
                and getattr(obj, "__module__", None) == module.__name__:
            yield f"{obj.__module__}.{obj.__qualname__}", obj


def check_function(qualname, func, problems, is_method=False, documented=None):
    doc = inspect.getdoc(func) if documented is None else documented
    if not doc or not doc.strip():
        problems.append(f"{qualname}: no docstring")
        return
    wanted = signature_names(func, skip_first=is_method)
    if not wanted:
        return
    found = sections(doc)
    named = set(found.get("Parameters", [])) | set(found.get("Other Parameters", []))
    if documented is not None:  # a class: record fields may be its Attributes
        named |= set(found.get("Attributes", []))
    if "Parameters" not in found and documented is None:
        problems.append(f"{qualname}: no Parameters section for {wanted}")
        return
    missing = [n for n in wanted if n not in named]
    if missing:
        problems.append(f"{qualname}: parameters not documented: {missing}")
    extra = sorted(set(found.get("Parameters", [])) - set(wanted))
    if extra:
        problems.append(f"{qualname}: documents parameters it does not take: {extra}")


def check_class(qualname, cls, problems):
    doc = inspect.getdoc(cls) or ""
    if not doc.strip() or cls.__doc__ is None:
        problems.append(f"{qualname}: no docstring")
        return
    own_init = "__init__" in vars(cls) or "__new__" in vars(cls)
    if own_init:
        init_doc = inspect.getdoc(vars(cls).get("__init__")) if "__init__" in vars(cls) else None
        found = sections(doc)
        init_found = sections(init_doc or "")
        names = (set(found.get("Parameters", [])) | set(found.get("Attributes", []))
                 | set(found.get("Other Parameters", [])) | set(init_found.get("Parameters", [])))
        missing = [n for n in signature_names(cls, skip_first=False) if n not in names]
        if missing:
            problems.append(f"{qualname}: constructor parameters not documented: {missing}")
    attributes = set(sections(doc).get("Attributes", []))
    for name, member in vars(cls).items():
        if name.startswith("_") and name != "__call__":
            continue
        if isinstance(member, (property, cached_property)):
            getter = member.fget if isinstance(member, property) else member.func
            if not (getter.__doc__ or "").strip() and name not in attributes:
                problems.append(f"{qualname}.{name}: property without docstring or Attributes entry")
            continue
        func = member.__func__ if isinstance(member, (staticmethod, classmethod)) else member
        if inspect.isfunction(func):
            check_function(f"{qualname}.{name}", func, problems,
                           is_method=not isinstance(member, staticmethod))


#: Gaps found in modules outside the core when this test was written, reported
#: to their authors. Listed one by one so that any NEW gap fails; delete an
#: entry once its docstring is fixed (a stale entry fails too).
KNOWN_GAPS: set = set()


def owner(qualname):
    """The walked module a qualified name belongs to (the longest matching prefix)."""
    return max((m for m in public_module_names() if qualname.startswith(m + ".")), key=len)


@pytest.mark.parametrize("name", public_module_names())
def test_public_api_has_numpydoc_docstrings(name):
    module = import_or_skip(name)
    problems = []
    if not (module.__doc__ or "").strip():
        problems.append(f"{name}: no module docstring")
    for qualname, obj in public_objects(module):
        if inspect.isclass(obj):
            check_class(qualname, obj, problems)
        else:
            check_function(qualname, obj, problems)
    known = {q for q in KNOWN_GAPS if owner(q) == name}
    new = [p for p in problems if p.split(":")[0] not in known]
    assert not new, "\n".join(new)
    fixed = known - {p.split(":")[0] for p in problems}
    assert not fixed, f"fixed, remove from KNOWN_GAPS: {sorted(fixed)}"
    assert name not in CORE or not problems, "\n".join(problems)


def test_top_level_api_is_defined_in_walked_modules():
    walked = set(public_module_names())
    for name in flexjoint.__all__:
        obj = getattr(flexjoint, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            assert obj.__module__ in walked, (name, obj.__module__)


def test_the_walk_sees_the_core_and_the_checker_catches_omissions():
    assert set(CORE) <= set(public_module_names())

    def sample(a, b, *rest, flag=False, **extra):
        """Do something.

        Parameters
        ----------
        a, b : float
            Numbers.
        *rest : float
        extra : dict
        """

    problems = []
    check_function("sample", sample, problems)
    assert problems == ["sample: parameters not documented: ['flag']"]


@pytest.mark.parametrize("name", CORE)
def test_core_doctests_pass(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
                             verbose=False, report=False)
    assert result.failed == 0, f"{result.failed} doctest(s) failed in {name}"
