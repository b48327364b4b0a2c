"""``python -m flexjoint``: command-line tools for instructors and scripts.

Subcommands are registered in :data:`COMMANDS` as ``name -> module``; each
module provides ``add_arguments(parser)`` and ``run(args) -> int`` and is
imported only when its subcommand is used, so ``readouts`` stays fast. A
``module:NAME`` entry names an object of the module that has the two (so one
module can serve several subcommands).

Every input error prints one line on stderr that names the parameter and
exits with status 2; no traceback reaches the user. Output piped into a
reader that stops early (``python -m flexjoint readouts | head -1``) ends
quietly with status 1, as the Python documentation's note on SIGPIPE does.
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import re
import sys

from .core import validate
from .core.validate import UsageError

__all__ = ["main", "COMMANDS", "UsageError"]

#: Subcommand name -> (module implementing it, one-line help).
COMMANDS: dict[str, tuple[str, str]] = {
    "readouts": ("flexjoint.cli", "print the lab's readouts for one experiment"),
    "build-exercises": ("flexjoint.exercises.sheets", "write the student sheets (exercises/) from solutions/"),
    "grade": ("flexjoint.grading.batch", "grade submitted sheets in fresh kernels and write a CSV"),
    "key": ("flexjoint.grading.key", "write the instructor's answer key of each student's variant"),
    "export": ("flexjoint.grading.export", "turn a grades CSV into a gradebook (Canvas or plain)"),
    "report": ("flexjoint.grading.report", "item analysis of a grades CSV: an HTML report and a CSV row per question"),
    "manual": ("flexjoint.grading.marking", "mark by hand: write a marking sheet (CSV, or a local "
               "HTML page) of the answers a person marks, and merge the marks into the grades"),
    "site": ("flexjoint.site", "write the course as a static site (every panel live, no kernel)"),
    "execute": ("flexjoint.execute", "run notebooks and save them with their outputs (for strict nbval)"),
}


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse only reads "-1" or "-.5" as a value; also take "-1e-3",
        # "-inf" and "-nan", so "--u -1e-3" works and "--k -inf" is checked.
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)

    def error(self, message):  # one line, no usage dump
        raise UsageError(message)


# -- readouts --------------------------------------------------------------------
#: option -> (attribute, unit, check)
_NUMBERS = {
    "--k": ("k", "N m/rad", validate.positive),
    "--c": ("c", "N m s/rad", validate.nonnegative),
    "--jm": ("Jm", "kg m^2", validate.positive),
    "--jl": ("Jl", "kg m^2", validate.positive),
    "--theta0": ("theta0", "rad", validate.real),
    "--q0": ("q0", "rad", validate.real),
    "--twist": ("twist", "rad", validate.real),
    "--theta-dot0": ("theta_dot0", "rad/s", validate.real),
    "--q-dot0": ("q_dot0", "rad/s", validate.real),
    "--u": ("u", "N m", validate.real),
    "--load": ("load", "N m", validate.real),
    "--time": ("time", "s", validate.nonnegative),
    "--quadrature-step": ("quadrature_step", "s", validate.positive),
}


def add_arguments(parser):
    """Add the ``readouts`` options to a subcommand parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``readouts`` subparser; gets ``--preset``, one option per number
        (SI units, see ``docs/conventions.md``) and ``--json``.
    """
    from .core.presets import PRESETS

    parser.add_argument("--preset", default="free", metavar="NAME",
                        help=f"start from a preset: {', '.join(PRESETS)} (default free)")
    for opt, (dest, unit, _) in _NUMBERS.items():
        extra = " (sets theta0 = q0 + twist)" if dest == "twist" else ""
        parser.add_argument(opt, dest=dest, metavar="X", help=f"{dest} in {unit}{extra}")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def _number(opt, text):
    dest, unit, check = _NUMBERS[opt]
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"{opt} ({unit}) must be a number, got {text!r}") from None
    try:
        return check(value, opt, unit)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def run(args) -> int:
    """Print the readouts of the experiment the options describe.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options of ``readouts``; unset numbers come from the preset.

    Returns
    -------
    int
        0. Bad input raises :class:`UsageError` (printed by :func:`main`).
    """
    from .core.exact import solve
    from .core.model import Joint
    from .core.presets import preset
    from .core.readouts import format_readouts, readouts

    try:
        base = preset(args.preset)
    except ValueError as exc:
        raise UsageError(f"--preset: {exc}") from None
    given = {_NUMBERS[o][0]: _number(o, getattr(args, _NUMBERS[o][0]))
             for o in _NUMBERS if getattr(args, _NUMBERS[o][0]) is not None}
    q0 = given.get("q0", 0.0)
    if "twist" in given and "theta0" in given:
        raise UsageError("--twist (rad) and --theta0 (rad) both set theta0; give one")
    theta0 = given.get("theta0", q0 + given.get("twist", base.twist))
    joint = Joint(k=given.get("k", base.k), c=given.get("c", base.c),
                  Jm=given.get("Jm", 0.02), Jl=given.get("Jl", 0.08))
    time = given.get("time", base.time)
    r = solve(joint, time, theta0=theta0, q0=q0,
              theta_dot0=given.get("theta_dot0", 0.0), q_dot0=given.get("q_dot0", 0.0),
              u=given.get("u", base.u), load=given.get("load", base.load),
              quadrature_step=given.get("quadrature_step", 0.002))
    values = readouts(r)
    if args.json:
        print(json.dumps(values, indent=2))
    else:
        print(format_readouts(values, time))
    return 0


# -- entry point -------------------------------------------------------------------
def main(argv=None) -> int:
    """Run the command line; return the exit status.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; defaults to ``sys.argv[1:]``.

    Returns
    -------
    int
        0 on success, 2 on bad input, 1 when stdout was closed early (a
        broken pipe), or the subcommand's own status.
    """
    try:
        try:
            return _main(argv)
        finally:
            sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
    except BrokenPipeError:
        _stdout_to_devnull()
        return 1


def _stdout_to_devnull() -> None:
    """Point stdout at the null device, so Python's final flush cannot fail again."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # not a real file (e.g. StringIO)
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, fd)
    os.close(devnull)




def _main(argv) -> int:
    parser = _Parser(prog="python -m flexjoint",
                     description="Tools for the flexjoint course.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    modules = {}
    argv = sys.argv[1:] if argv is None else list(argv)
    for name, (module, help_) in COMMANDS.items():
        p = sub.add_parser(name, help=help_, description=help_)
        p.error = parser.error  # keep one-line errors in subcommands too
        # Import a subcommand's module only when it is the one being run.
        if argv[:1] == [name]:
            modules[name] = importlib.import_module(module)
            modules[name].add_arguments(p)
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        return int(modules[args.command].run(args) or 0)
    except UsageError as exc:
        print(f"python -m flexjoint {argv[0] if argv else ''}: error: {exc}".replace("  ", " "),
              file=sys.stderr)
        return 2
    except (ValueError, TypeError) as exc:  # a validated model input
        print(f"python -m flexjoint {argv[0] if argv else ''}: error: {exc}", file=sys.stderr)
        return 2
