"""The grader's own cells, run in the student's kernel after the student's cells.

:func:`values_cell` reads each answer **by name** and :func:`call_cell`
calls a student's function on the grader's inputs (each call limited in
time); both print what they found, encoded by :mod:`flexjoint.exercises._encode`
(whose source the grader passes in), behind a random token that the worker
looks for. Nothing here imports the package inside the kernel.
"""

from __future__ import annotations

__all__ = ["FIGURE_SECONDS", "values_cell", "call_cell"]


def _prelude(encoder: str) -> str:
    """Source shared by the grader's cells: the encoder in a private namespace, a time-up signal."""
    return f'''    import io, signal, sys
    ns = {{"__name__": "flexjoint_grader_encode"}}
    exec({encoder!r}, ns)
    class TimeUp(BaseException):
        pass
    def alarm(signum, frame):
        raise TimeUp
'''


#: Seconds a figure answer may take to draw itself as a PNG (other answers get 1 s).
FIGURE_SECONDS = 3.0


def values_cell(token: str, names: list[str], encoder: str, manual: dict | None = None,
                figure_text: int | None = None) -> str:
    """Source of the grader's cell that reads each answer by name and prints it behind `token`.

    Each answer gets at most 1 s to describe itself (a hostile ``__float__``
    costs only itself); a figure :data:`FIGURE_SECONDS` to draw itself.

    Parameters
    ----------
    token : str
        The random marker the worker looks for in the cell's output.
    names : list of str
        The question ids: the variables (and functions) to read.
    encoder : str
        Source text of :mod:`flexjoint.exercises._encode`, run in a private namespace.
    manual : dict, optional
        Question id -> ``"text"`` or ``"figure"`` for the questions a person marks:
        read with ``encode_manual`` (a longer text, a figure as a PNG).
    figure_text : int, optional
        Most base64 characters of each figure's PNG (the encoder's default when None).

    Returns
    -------
    str
        Python source for one cell.
    """
    manual = dict(manual or {})
    return f'''
def __fj_grader_values():
{_prelude(encoder)}    g = globals()
    out = {{}}
    previous = signal.signal(signal.SIGALRM, alarm)
    try:
        for name in {names!r}:
            if name not in g:
                out[name] = {{"t": "missing"}}
                continue
            form = {manual!r}.get(name)
            limit = {FIGURE_SECONDS!r} if form == "figure" else 1.0
            try:
                signal.setitimer(signal.ITIMER_REAL, limit)
                out[name] = (ns["encode_manual"](g[name], form, {figure_text!r} if form == "figure"
                                                 else None)
                             if form else ns["encode"](g[name]))
            except TimeUp:
                out[name] = {{"t": "other", "type": "figure" if form == "figure" else "?",
                             "repr": "took more than %g s to read" % limit}}
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
    finally:
        signal.signal(signal.SIGALRM, previous)
    print({token!r} + ns["dumps"](out))
__fj_grader_values()
del __fj_grader_values
'''


def call_cell(token: str, name: str, inputs: list, limit: float, encoder: str) -> str:
    """Source of the grader's cell that calls the student's function `name` on each input.

    Parameters
    ----------
    token : str
        The random marker the worker looks for in the cell's output.
    name : str
        The function question's id (the function's name).
    inputs : list of list
        The argument lists of the checked calls.
    limit : float
        Seconds each call may take; the first call over it ends the calls.
    encoder : str
        Source text of :mod:`flexjoint.exercises._encode`.

    Returns
    -------
    str
        Python source for one cell; what the function prints is swallowed.
    """
    return f'''
def __fj_grader_calls(name, inputs, limit):
{_prelude(encoder)}    f = globals().get(name)
    out = []
    if callable(f):
        previous = signal.signal(signal.SIGALRM, alarm)
        stdout = sys.stdout
        try:
            for args in inputs:
                sys.stdout = io.StringIO()
                try:
                    signal.setitimer(signal.ITIMER_REAL, limit)
                    value = f(*args)
                    signal.setitimer(signal.ITIMER_REAL, 0)
                    out.append({{"ok": ns["encode"](value)}})
                except TimeUp:
                    out.append({{"raised": "TimeoutError: did not return within %g s "
                                           "(an endless loop?)" % limit}})
                    break
                except Exception as exc:
                    signal.setitimer(signal.ITIMER_REAL, 0)
                    out.append({{"raised": (type(exc).__name__ + ": " + str(exc))[:120]}})
                finally:
                    sys.stdout = stdout
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
        out += [out[-1]] * (len(inputs) - len(out))
    print({token!r} + ns["dumps"](out))
__fj_grader_calls({name!r}, {inputs!r}, {float(limit)!r})
del __fj_grader_calls
'''
