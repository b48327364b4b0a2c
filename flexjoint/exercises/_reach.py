"""What a notebook's code reaches from the ``flexjoint`` package, read without running it.

:func:`reached` follows, cell by cell and statement by statement, which names hold
something that came from the package -- the package or one of its modules
(``import flexjoint as fj``, ``import flexjoint.core.model as m``), or a value got
from it (``j = fj.Joint(k=k)``, ``r = j.replace(c=c2)``, ``for x in (j, r)``,
``from flexjoint import Joint``) -- and reports the names read *on* those:

* ``("fj", name)``: a name of the package's namespace (``fj.static_hold``,
  ``flexjoint.core.exact.solve``, ``from flexjoint import static_hold``, a name
  used after ``from flexjoint import *``);
* ``("attr", name)``: an attribute of a value from the package (``j.damping_ratio``,
  ``fj.Joint.period``, ``getattr(j, "regime")``).

A student's own objects are never followed: ``self.period`` in their own class,
``np.linalg.solve``, the attribute of whatever their own function returns (even
when it was given a joint). The rest -- a name built at run time, a value passed
through the student's own function -- is what the kernel's refusal
(:func:`flexjoint.exercises.lookups.install`) catches; this reading is there for
what a notebook might undo at run time, and it must never flag a correct answer
written in any reasonable form.

A cell that is not Python once IPython's own syntax (``%magic``, ``!cmd``) is
translated raised a SyntaxError without running: it reaches nothing.
"""

from __future__ import annotations

import ast
import re
import sys
from types import ModuleType

__all__ = ["reached", "python_of"]

#: Builtins whose result holds (or is) what they are given.
_PASS = {"list", "tuple", "set", "frozenset", "dict", "sorted", "reversed", "zip", "enumerate",
         "iter", "next", "min", "max", "filter", "map", "vars"}

_MODULE, _VALUE, _STAR = "module", "value", "star"


def python_of(source: str) -> str | None:
    """A cell's source as plain Python (IPython's ``%`` and ``!`` lines translated), or None.

    Parameters
    ----------
    source : str

    Returns
    -------
    str or None
        None when the cell does not parse (it never ran).
    """
    for text in _candidates(source):
        try:
            ast.parse(text)
            return text
        except (SyntaxError, ValueError):
            continue
    return None


def _candidates(source):
    yield source
    try:
        from IPython.core.inputtransformer2 import TransformerManager
    except ImportError:
        # without IPython: a line magic or shell line becomes a call that reads nothing
        yield "\n".join(re.sub(r"^(\s*)[%!].*$", r"\1pass", line) for line in source.split("\n"))
        return
    try:
        yield TransformerManager().transform_cell(source)
    except Exception:  # IPython could not translate it either
        return


def _module(path: str):
    """The package's module at a dotted path if the grader has loaded it, else None.

    Never imports: a cell's ``import`` names what the student wrote, and running it
    here would run in the grader whatever that file holds now (an unsandboxed kernel
    can change it; ``flexjoint.__main__`` is the command line). A module not loaded
    is still the package's: what is read from it counts, only its star names are unknown.
    """
    return sys.modules.get(path)


class _Reader:
    def __init__(self, cell: int, found: set):
        self.cell = cell
        self.found = found

    # -- expressions: the taint of a value, and what it reads on the way ------------------------
    def value(self, node, env):
        if node is None:
            return None
        kind = type(node).__name__
        method = getattr(self, "_" + kind, None)
        if method is not None:
            return method(node, env)
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.expr):
                self.value(child, env)
            elif isinstance(child, ast.comprehension):
                self.value(child.iter, env)
        return None

    def _read(self, kind, name):
        self.found.add((kind, name, self.cell))

    def _Name(self, node, env):
        taint = env.get(node.id)
        if taint is not None and taint[0] == _STAR:
            self._read("fj", node.id)
            return (_VALUE, None)
        return taint

    def _attribute(self, base, attr):
        """The taint of ``base.attr`` for a tainted base, recording the read."""
        if base[0] == _MODULE:
            self._read("fj", attr)
            sub = getattr(base[1], attr, None) if base[1] is not None else None
            return (_MODULE, sub) if isinstance(sub, ModuleType) else (_VALUE, None)
        self._read("attr", attr)
        return (_VALUE, None)

    def _Attribute(self, node, env):
        base = self.value(node.value, env)
        if base is None or not isinstance(node.ctx, ast.Load):
            return None
        return self._attribute(base, node.attr)

    def _Call(self, node, env):
        func = self.value(node.func, env)
        args = [self.value(a, env) for a in node.args]
        kwargs = [self.value(k.value, env) for k in node.keywords]
        if func is not None:
            return (_VALUE, None)
        if isinstance(node.func, ast.Name) and env.get(node.func.id) is None:
            if node.func.id in ("getattr", "hasattr") and len(node.args) >= 2 and args[0] \
                    and isinstance(node.args[1], ast.Constant) and isinstance(node.args[1].value,
                                                                              str):
                return self._attribute(args[0], node.args[1].value)
            if node.func.id in _PASS and any(args + kwargs):
                return (_VALUE, None)
        return None

    def _Subscript(self, node, env):
        base = self.value(node.value, env)
        self.value(node.slice, env)
        return (_VALUE, None) if base is not None else None

    def _any(self, nodes, env):
        taints = [self.value(n, env) for n in nodes]
        return (_VALUE, None) if any(taints) else None

    def _List(self, node, env):
        return self._any(node.elts, env)

    _Tuple = _Set = _List

    def _Dict(self, node, env):
        self._any([k for k in node.keys if k is not None], env)
        return self._any(node.values, env)

    def _IfExp(self, node, env):
        self.value(node.test, env)
        return self._any([node.body, node.orelse], env)

    def _BoolOp(self, node, env):
        return self._any(node.values, env)

    def _Starred(self, node, env):
        return self.value(node.value, env)

    def _Await(self, node, env):
        return self.value(node.value, env)

    def _NamedExpr(self, node, env):
        taint = self.value(node.value, env)
        self.bind(node.target, taint, env)
        return taint

    def _Lambda(self, node, env):
        inner = dict(env)
        for a in _arguments(node.args):
            inner.pop(a, None)
        self.value(node.body, inner)
        return None

    def _comprehension(self, node, env, parts):
        inner = dict(env)
        for gen in node.generators:
            self.bind(gen.target, self.value(gen.iter, inner), inner)
            for cond in gen.ifs:
                self.value(cond, inner)
        return self._any(parts(node), inner)

    def _ListComp(self, node, env):
        return self._comprehension(node, env, lambda n: [n.elt])

    _SetComp = _GeneratorExp = _ListComp

    def _DictComp(self, node, env):
        return self._comprehension(node, env, lambda n: [n.key, n.value])

    # -- statements --------------------------------------------------------------------------
    def bind(self, target, taint, env, value=None):
        if isinstance(target, ast.Name):
            if taint is None:
                env.pop(target.id, None)
            else:
                env[target.id] = taint
        elif isinstance(target, (ast.Tuple, ast.List)):
            elts = getattr(value, "elts", None)
            if elts is not None and len(elts) == len(target.elts) and \
                    not any(isinstance(e, ast.Starred) for e in elts + target.elts):
                for t, v in zip(target.elts, elts):
                    self.bind(t, self.value(v, env), env, v)
            else:
                for t in target.elts:
                    self.bind(t, taint, env)
        elif isinstance(target, ast.Starred):
            self.bind(target.value, taint, env)
        elif isinstance(target, (ast.Attribute, ast.Subscript)):
            self.value(target.value, env)  # j.k = ... reads j, not its attribute
            if isinstance(target, ast.Subscript):
                self.value(target.slice, env)

    def block(self, body, env):
        for stmt in body:
            self.statement(stmt, env)

    def statement(self, node, env):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name == "flexjoint" or a.name.startswith("flexjoint."):
                    if a.asname:
                        env[a.asname] = (_MODULE, _module(a.name))
                    else:
                        env["flexjoint"] = (_MODULE, _module("flexjoint"))
                elif (a.asname or a.name.split(".")[0]) in env:
                    env.pop(a.asname or a.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            ours = not node.level and node.module is not None and \
                (node.module == "flexjoint" or node.module.startswith("flexjoint."))
            module = _module(node.module) if ours else None
            for a in node.names:
                if a.name == "*":
                    if ours and module is not None:
                        for name in getattr(module, "__all__", None) or \
                                [n for n in dir(module) if not n.startswith("_")]:
                            env[name] = (_STAR, None)
                    continue
                name = a.asname or a.name
                if not ours:
                    env.pop(name, None)
                    continue
                self._read("fj", a.name)
                sub = getattr(module, a.name, None) if module is not None else None
                env[name] = (_MODULE, sub) if isinstance(sub, ModuleType) else (_VALUE, None)
        elif isinstance(node, ast.Assign):
            taint = self.value(node.value, env)
            for target in node.targets:
                self.bind(target, taint, env, node.value)
        elif isinstance(node, ast.AnnAssign):
            taint = self.value(node.value, env)
            if node.value is not None:
                self.bind(node.target, taint, env, node.value)
        elif isinstance(node, ast.AugAssign):
            self.value(node.value, env)
            self.bind(node.target, env.get(getattr(node.target, "id", None)), env)
        elif isinstance(node, (ast.For, ast.AsyncFor)):
            self.bind(node.target, self.value(node.iter, env), env)
            self.block(node.body, env)
            self.block(node.orelse, env)
        elif isinstance(node, (ast.With, ast.AsyncWith)):
            for item in node.items:
                taint = self.value(item.context_expr, env)
                if item.optional_vars is not None:
                    self.bind(item.optional_vars, taint, env)
            self.block(node.body, env)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for d in node.decorator_list:
                self.value(d, env)
            for d in node.args.defaults + [d for d in node.args.kw_defaults if d is not None]:
                self.value(d, env)
            inner = dict(env)
            for a in _arguments(node.args):
                inner.pop(a, None)
            self.block(node.body, inner)
            env.pop(node.name, None)  # the student's own function
        elif isinstance(node, ast.ClassDef):
            for d in node.decorator_list + node.keywords:
                self.value(getattr(d, "value", d), env)
            based = self._any(node.bases, env)  # a subclass of the package's class is the package's
            self.block(node.body, dict(env))
            self.bind(ast.Name(node.name, ast.Store()), based, env)
        elif isinstance(node, (ast.Try, getattr(ast, "TryStar", ast.Try))):
            self.block(node.body, env)
            for h in node.handlers:
                self.value(h.type, env)
                if h.name:
                    env.pop(h.name, None)
                self.block(h.body, env)
            self.block(node.orelse, env)
            self.block(node.finalbody, env)
        elif isinstance(node, (ast.If, ast.While)):
            self.value(node.test, env)
            self.block(node.body, env)
            self.block(node.orelse, env)
        elif isinstance(node, ast.Delete):
            for t in node.targets:
                self.bind(t, None, env)
        else:  # Expr, Return, Assert, Raise, Match, ...: read what they evaluate
            for child in ast.iter_child_nodes(node):
                if isinstance(child, ast.expr):
                    self.value(child, env)
                elif isinstance(child, ast.stmt):
                    self.statement(child, env)
                elif type(child).__name__ == "match_case":
                    self.value(child.guard, env)
                    self.block(child.body, env)


def _arguments(args) -> list[str]:
    names = [a.arg for a in args.posonlyargs + args.args + args.kwonlyargs]
    return names + [a.arg for a in (args.vararg, args.kwarg) if a is not None]


def reached(cells) -> set:
    """What a notebook's code cells read from the ``flexjoint`` package.

    Parameters
    ----------
    cells : iterable of (int, str)
        The code cells in order: (cell number, source).

    Returns
    -------
    set of (str, str, int)
        ``(kind, name, cell number)``, `kind` ``"fj"`` (a name of the package's
        namespace) or ``"attr"`` (an attribute of a value from the package).
    """
    found: set = set()
    env: dict = {}
    for number, source in cells:
        text = python_of(source)
        if text is None:
            continue
        _Reader(number, found).block(ast.parse(text).body, env)
    return found
